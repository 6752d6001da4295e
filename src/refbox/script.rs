//! Timed command scripts for `dynpush refbox --script FILE`: one command per line,
//! `<seconds> <COMMAND> [A|B] [robot]`, `#` starts a comment, times never go backwards.
//!
//! ```text
//! 0.5  FIRST_HALF
//! 1.0  KICKOFF A
//! 3.0  START
//! 30   STOP
//! ```

use dynpush_proto::refbox::Command;
use dynpush_proto::Team;

use super::game::Change;

#[derive(Debug, Clone, PartialEq)]
pub struct ScriptLine {
    pub at_s: f64,
    pub change: Change,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("script line {line}: {msg}")]
pub struct ScriptError {
    pub line: usize,
    pub msg: String,
}

/// The latest a script may send a command: a day, far beyond any match.
pub const MAX_SCRIPT_S: f64 = 86_400.0;
/// More commands than any game has.
pub const MAX_SCRIPT_LINES: usize = 100_000;

pub fn parse_script(text: &str) -> Result<Vec<ScriptLine>, ScriptError> {
    let mut out: Vec<ScriptLine> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        if out.len() >= MAX_SCRIPT_LINES {
            return Err(ScriptError {
                line: i + 1,
                msg: format!("more than {MAX_SCRIPT_LINES} commands"),
            });
        }
        let err = |msg: String| ScriptError { line: i + 1, msg };
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let mut words = line.split_whitespace();
        let at_s: f64 = words
            .next()
            .and_then(|w| w.parse().ok())
            .filter(|t: &f64| t.is_finite() && (0.0..=MAX_SCRIPT_S).contains(t))
            .ok_or_else(|| {
                err(format!(
                    "expected a time in seconds first (0 to {MAX_SCRIPT_S})"
                ))
            })?;
        if out.last().is_some_and(|l| l.at_s > at_s) {
            return Err(err(format!("time {at_s} goes backwards")));
        }
        let word = words
            .next()
            .ok_or_else(|| err("expected a command".into()))?;
        let command =
            Command::parse(word).ok_or_else(|| err(format!("unknown command `{word}`")))?;
        let team = match words.next() {
            None => None,
            Some(w) => {
                Some(Team::parse(w).ok_or_else(|| err(format!("unknown team `{w}` (A or B)")))?)
            }
        };
        let robot = match words.next() {
            None => None,
            Some(w) => Some(w.parse().map_err(|_| err(format!("bad robot id `{w}`")))?),
        };
        if let Some(extra) = words.next() {
            return Err(err(format!("unexpected `{extra}`")));
        }
        out.push(ScriptLine {
            at_s,
            change: Change::Command {
                command,
                team,
                robot,
            },
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_times_commands_teams_and_robots() {
        let s = parse_script("# kickoff\n0.5 FIRST_HALF\n1 kickoff A\n2 SUBSTITUTION B 3 # out\n")
            .unwrap();
        assert_eq!(s.len(), 3);
        assert_eq!(s[1].change, Change::team(Command::Kickoff, Team::A));
        assert_eq!(
            s[2].change,
            Change::robot(Command::Substitution, Team::B, 3)
        );
    }

    #[test]
    fn bad_lines_name_their_number() {
        for (text, line) in [
            ("START", 1),
            ("1 START\n0.5 STOP", 2),
            ("1 JUMP", 1),
            ("\n\n1 KICKOFF C", 3),
            ("1 IS_ALIVE A x", 1),
            ("1 STOP A 1 2", 1),
            ("NaN START", 1),
            ("inf START", 1),
            ("-1 START", 1),
            ("1 START\n1e300 STOP", 2),
        ] {
            assert_eq!(parse_script(text).unwrap_err().line, line, "{text}");
        }
    }
}
