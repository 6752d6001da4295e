//! The command line's shared flags and the checks every number from a user passes: finite, in
//! range, named in the error (clap prints `invalid value 'X' for '--flag': why` and exits 2).

use clap::Args;
use dynpush::bus::Faults;

/// The one fault model's flags (`bus::Faults`), on every command that injects faults.
#[derive(Args, Debug, Clone, Default)]
pub struct FaultArgs {
    /// Drop this fraction of team messages, 0 to 1 (seeded).
    #[arg(long, value_parser = fraction)]
    pub loss: Option<f64>,
    /// Lose them in bursts: the mean length of a run of lost messages (1 to 1000; a run no
    /// longer than independent loss's own, 1/(1 - loss), is independent loss).
    #[arg(long, value_parser = burst_len)]
    pub loss_burst: Option<f64>,
    /// Delay every team message by this many milliseconds (0 to 10000).
    #[arg(long, alias = "latency-ms", value_parser = delay_ms)]
    pub delay_ms: Option<f64>,
}

impl FaultArgs {
    /// The flags over `base` (a config file's values, or none).
    pub fn faults(&self, base: Faults) -> Faults {
        Faults {
            loss: self.loss.unwrap_or(base.loss),
            burst: self.loss_burst.unwrap_or(base.burst),
            delay_us: self
                .delay_ms
                .map_or(base.delay_us, |ms| (ms * 1000.0).round() as u64),
            ..base
        }
    }
}

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{s}` is not a finite number"));
    }
    Ok(v)
}

pub fn within(s: &str, lo: f64, hi: f64) -> Result<f64, String> {
    let v = number(s)?;
    if !(lo..=hi).contains(&v) {
        return Err(format!("{v} is outside [{lo}, {hi}]"));
    }
    Ok(v)
}

/// A fraction, 0 to 1.
pub fn fraction(s: &str) -> Result<f64, String> {
    within(s, 0.0, 1.0)
}

/// A mean burst length in messages, 1 to 1000.
pub fn burst_len(s: &str) -> Result<f64, String> {
    within(s, 1.0, 1000.0)
}

/// A delay in milliseconds, 0 to 10 s.
pub fn delay_ms(s: &str) -> Result<f64, String> {
    within(s, 0.0, 10_000.0)
}

/// A duration in seconds: more than 0, at most a day.
pub fn duration_s(s: &str) -> Result<f64, String> {
    let v = within(s, 0.0, 86_400.0)?;
    if v <= 0.0 {
        return Err(format!("{v} must be more than 0"));
    }
    Ok(v)
}

/// A non-negative number of seconds, at most a day (a wait, a grace period).
pub fn seconds(s: &str) -> Result<f64, String> {
    within(s, 0.0, 86_400.0)
}

/// A team-bus share rate: 1 to 50 Hz (docs/src/architecture/overview.md).
pub fn share_hz(s: &str) -> Result<f64, String> {
    within(s, 1.0, 50.0)
}

/// A rate in Hz for a loop or a stream: 1 Hz to 1 kHz.
pub fn rate_hz(s: &str) -> Result<f64, String> {
    within(s, 1.0, 1000.0)
}

/// `--imperfect ROBOT=FILE` items (eval, sim): each calibration file read and checked, each
/// robot one of the scenario's; `calibrated`: the robots' brains apply their files.
pub fn imperfect_robots(
    items: &[String],
    calibrated: bool,
    scn: &dynpush::scenario::Scenario,
) -> anyhow::Result<Vec<dynpush::sim::RobotHardware>> {
    let mut out = Vec::new();
    for item in items {
        let bad = |why: String| crate::UsageError(format!("--imperfect {item}: {why}"));
        let (robot, path) = item
            .split_once('=')
            .ok_or_else(|| bad("expected ROBOT=FILE, e.g. A2=cal.toml".into()))?;
        let team = robot.get(..1).and_then(dynpush::proto::Team::parse);
        let id = robot.get(1..).and_then(|s| s.parse::<u8>().ok());
        let (Some(team), Some(id)) = (team, id) else {
            return Err(bad(format!("`{robot}` is not a robot (A2, B5)")).into());
        };
        if scn.robot(team, id).is_none() {
            return Err(bad(format!("the scenario has no robot {robot}")).into());
        }
        let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
        out.push(dynpush::sim::RobotHardware {
            team,
            id,
            imperfections: dynpush::calibration::Calibration::parse(path, &text).map_err(bad)?,
            calibrated,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_from_the_command_line_are_checked() {
        assert_eq!(fraction("0.3"), Ok(0.3));
        for bad in ["NaN", "inf", "-0.1", "1.5", "x", ""] {
            assert!(fraction(bad).is_err(), "{bad}");
        }
        assert!(duration_s("0").is_err());
        assert!(duration_s("1e300").is_err());
        assert!(duration_s("-inf").is_err());
        assert_eq!(duration_s("12.5"), Ok(12.5));
        assert!(delay_ms("10001").is_err());
        assert!(share_hz("0.5").is_err());
        assert!(share_hz("51").is_err());
        assert_eq!(seconds("0"), Ok(0.0));
    }

    #[test]
    fn fault_flags_override_the_base() {
        let base = Faults {
            loss: 0.1,
            delay_us: 5_000,
            jitter_us: 7,
            burst: 0.0,
        };
        let f = FaultArgs {
            loss: None,
            loss_burst: Some(4.0),
            delay_ms: Some(2.5),
        }
        .faults(base);
        assert_eq!(
            f,
            Faults {
                loss: 0.1,
                delay_us: 2_500,
                jitter_us: 7,
                burst: 4.0,
            }
        );
    }
}
