//! The robot daemon's options: a TOML file (`--config`) for what a team keeps per robot, and
//! command-line flags that override it.

use std::path::{Path, PathBuf};

use serde::Deserialize;

/// `--config FILE`. Every key is optional; unknown keys are an error (a typo must not be
/// silently ignored on a robot).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfigFile {
    /// Scenario file the robot takes its field, parameters and role from (relative to the config).
    pub scenario: Option<PathBuf>,
    pub seed: Option<u64>,
    pub planner: Option<String>,
    /// Team-bus share rate, Hz (DESIGN §3: 10, up to 50).
    pub share_hz: Option<f64>,
    /// Injected loss on the team bus, 0..=1.
    pub loss: Option<f64>,
    /// Injected delay on the team bus, ms.
    pub delay_ms: Option<u64>,
    /// Zenoh config file (relative to the config).
    pub zenoh: Option<PathBuf>,
}

impl RobotConfigFile {
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("robot config {}: {e}", path.display()))?;
        let mut cfg: RobotConfigFile =
            toml::from_str(&text).map_err(|e| format!("robot config {}: {e}", path.display()))?;
        let base = path.parent().unwrap_or(Path::new("."));
        for p in [&mut cfg.scenario, &mut cfg.zenoh].into_iter().flatten() {
            if p.is_relative() {
                *p = base.join(&*p);
            }
        }
        Ok(cfg)
    }
}
