//! `dynpush match --restart NAME@S`: a child killed (SIGKILL, as a crash or a hand on the power
//! switch would) S seconds into the match and started again with the same command line, the
//! way a team restarts a robot between plays. What a tournament does to a team, in a test.

/// One restart asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct RestartAt {
    /// The child's name in the match: a robot (`A3`), a base station (`basestation-B`), `sim`.
    pub name: String,
    /// Seconds after the match started (the sim up).
    pub at_s: f64,
}

/// `NAME@S`, e.g. `A3@20` or `basestation-B@31.5`.
pub fn parse(s: &str) -> Result<RestartAt, String> {
    let (name, at) = s
        .rsplit_once('@')
        .ok_or_else(|| format!("`{s}`: expected NAME@SECONDS, e.g. A3@20"))?;
    let at_s: f64 = at
        .parse()
        .map_err(|_| format!("`{s}`: `{at}` is not a number of seconds"))?;
    if !(0.0..=86_400.0).contains(&at_s) {
        return Err(format!(
            "`{s}`: the moment must be 0 to 86400 s into the match"
        ));
    }
    if name.is_empty() {
        return Err(format!("`{s}`: no process named"));
    }
    Ok(RestartAt {
        name: name.to_string(),
        at_s,
    })
}

/// Whether a child of this name may be restarted: robots, base stations, the sim server (a new
/// world from the scenario's start; the referee's game goes on), the RefBox emulator (it
/// goes on with the game it keeps in its state file: `refbox --resume`) and the zenoh router
/// of `--zenoh-acl` (every client reconnects by itself).
pub fn restartable(name: &str, robots: &[String]) -> bool {
    robots.iter().any(|r| r == name)
        || matches!(
            name,
            "basestation-A" | "basestation-B" | "sim" | "refbox" | "router"
        )
}

/// The command line a child is started again with: the same, and a RefBox emulator resumes
/// its game.
pub fn again(name: &str, args: &[String]) -> Vec<String> {
    let mut args = args.to_vec();
    if name == "refbox" && !args.iter().any(|a| a == "--resume") {
        args.push("--resume".into());
    }
    args
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_and_a_moment() {
        assert_eq!(
            parse("basestation-B@31.5"),
            Ok(RestartAt {
                name: "basestation-B".into(),
                at_s: 31.5
            })
        );
        for bad in ["A3", "A3@", "@5", "A3@-1", "A3@soon", "A3@1e9"] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_match_s_processes_restart_and_a_refbox_resumes() {
        let robots = vec!["A1".to_string(), "B2".to_string()];
        assert!(restartable("A1", &robots));
        assert!(restartable("basestation-A", &robots));
        assert!(!restartable("A3", &robots));
        assert!(restartable("sim", &robots));
        assert!(restartable("refbox", &robots));
        assert!(restartable("router", &robots));
        assert!(!restartable("recorder", &robots));
        let line = vec!["refbox".to_string(), "--state".into(), "s.json".into()];
        assert_eq!(
            again("refbox", &line).last().map(String::as_str),
            Some("--resume")
        );
        assert_eq!(
            again("refbox", &again("refbox", &line)),
            again("refbox", &line)
        );
        assert_eq!(again("A1", &line), line);
    }
}
