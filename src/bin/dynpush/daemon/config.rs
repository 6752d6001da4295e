//! The robot daemon's options: a TOML file (`--config`) for what a team keeps per robot, and
//! command-line flags that override it.

use std::path::{Path, PathBuf};

use dynpush::bus::Faults;
use dynpush::play::Planner;
use serde::Deserialize;

/// `--config FILE`. Every key is optional; unknown keys are an error (a typo must not be
/// silently ignored on a robot).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfigFile {
    /// Scenario file the robot takes its field, parameters and role from (relative to the config).
    pub scenario: Option<PathBuf>,
    pub seed: Option<u64>,
    pub planner: Option<Planner>,
    /// Team-bus share rate, Hz (docs/src/architecture/overview.md: 10, up to 50).
    pub share_hz: Option<f64>,
    /// Injected loss on the team bus, 0..=1.
    pub loss: Option<f64>,
    /// Injected delay on the team bus, ms (0..=10000).
    pub delay_ms: Option<f64>,
    /// Zenoh config file (relative to the config).
    pub zenoh: Option<PathBuf>,
    /// Where the robot's hardware is: `sim` or `driver`.
    pub hardware: Option<Hardware>,
    /// The robot's calibration file (relative to the config).
    pub calibration: Option<PathBuf>,
}

/// Where a robot's vision, odometry and commands travel (docs/src/architecture/hardware.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Hardware {
    /// The sim server's keys, `dynpush/sim/{team}/{id}/vision|odom|cmd`.
    #[default]
    Sim,
    /// A driver process's keys, `dynpush/hw/{team}/{id}/vision|odom|cmd`: a real robot's
    /// drivers, or the Python reference driver in front of the sim.
    Driver,
}

impl Hardware {
    /// The keys of `team`'s robot `id`: vision, odometry, commands.
    pub fn keys(self, team: dynpush::proto::Team, id: u8) -> [String; 3] {
        use dynpush::proto::keys;
        match self {
            Hardware::Sim => [
                keys::sim_vision(team, id),
                keys::sim_odom(team, id),
                keys::sim_cmd(team, id),
            ],
            Hardware::Driver => [
                keys::hw_vision(team, id),
                keys::hw_odom(team, id),
                keys::hw_cmd(team, id),
            ],
        }
    }
}

impl RobotConfigFile {
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("robot config {}: {e}", path.display()))?;
        let mut cfg: RobotConfigFile =
            toml::from_str(&text).map_err(|e| format!("robot config {}: {e}", path.display()))?;
        cfg.check()
            .map_err(|e| format!("robot config {}: {e}", path.display()))?;
        let base = path.parent().unwrap_or(Path::new("."));
        for p in [&mut cfg.scenario, &mut cfg.zenoh, &mut cfg.calibration]
            .into_iter()
            .flatten()
        {
            if p.is_relative() {
                *p = base.join(&*p);
            }
        }
        Ok(cfg)
    }

    /// Every number in range, named by its key.
    fn check(&self) -> Result<(), String> {
        let bad = |key: &str, v: f64, lo: f64, hi: f64| {
            (!(v.is_finite() && (lo..=hi).contains(&v)))
                .then(|| format!("{key} = {v}: must be within {lo}..={hi}"))
        };
        let problems = [
            self.share_hz.and_then(|v| bad("share_hz", v, 1.0, 50.0)),
            self.loss.and_then(|v| bad("loss", v, 0.0, 1.0)),
            self.delay_ms
                .and_then(|v| bad("delay_ms", v, 0.0, 10_000.0)),
        ];
        match problems.into_iter().flatten().next() {
            Some(p) => Err(p),
            None => Ok(()),
        }
    }

    /// The faults this file asks for (none by default).
    pub fn faults(&self) -> Faults {
        Faults {
            loss: self.loss.unwrap_or(0.0),
            delay_us: self.delay_ms.map_or(0, |ms| (ms * 1000.0).round() as u64),
            ..Faults::default()
        }
    }
}
