//! Robot profiles: a real team's published robot figures (top speed, acceleration, turning,
//! actuation delay, kicker, vision rate and latency), each a file in `data/profiles/` with its
//! public source named beside every figure. A profile is laid over the scenario's `[params]`
//! for one team: that team's robots move, see and kick by it in the world, and their brains
//! plan with it (`Scenario::team_params`). The field, the ball, the contact laws and the
//! robots' footprint stay the world's: a profile cannot change the physics, only the robots.

use serde::{Deserialize, Serialize};
use toml::{Table, Value};

use crate::params::{ParamError, WorldParams};

/// The profiles the project carries, by name.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Serialize,
    Deserialize,
    strum::IntoStaticStr,
    strum::EnumString,
    strum::VariantArray,
    strum::VariantNames,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Profile {
    /// dynpush's own figures (the world's defaults).
    Default,
    #[serde(rename = "falcons-2022")]
    #[strum(serialize = "falcons-2022")]
    Falcons2022,
    #[serde(rename = "robotsports-mra")]
    #[strum(serialize = "robotsports-mra")]
    RobotsportsMra,
    #[serde(rename = "cambada-2015")]
    #[strum(serialize = "cambada-2015")]
    Cambada2015,
}

/// What a profile may set, section by section: the robot's drive and sensors, never its
/// footprint (the world's separation and the handler's geometry are one for everybody).
const ALLOWED: [(&str, &[&str]); 4] = [
    (
        "robot",
        &[
            "v_max_mps",
            "a_max_mps2",
            "omega_max_radps",
            "alpha_max_radps2",
            "actuation_delay_ms",
        ],
    ),
    (
        "kicker",
        &[
            "speed_per_effort_mps",
            "speed_offset_mps",
            "max_speed_mps",
            "direction_sigma_deg",
            "speed_sigma_rel",
            "recharge_s",
        ],
    ),
    (
        "vision",
        &[
            "rate_hz",
            "latency_min_ms",
            "latency_max_ms",
            "pose_sigma_m",
            "pose_sigma_deg",
            "ball_across_sigma_m",
            "ball_across_sigma_per_m",
            "ball_along_sigma_m",
            "ball_along_sigma_per_m",
            "range_m",
            "miss_rate",
            "pose_miss_rate",
        ],
    ),
    ("odometry", &["rate_hz", "latency_ms", "vel_sigma_rel"]),
];

impl Profile {
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The profile by its name, or an error listing the names there are.
    pub fn parse(s: &str) -> Result<Profile, String> {
        s.parse().map_err(|_| {
            let names: &[&str] = <Profile as strum::VariantNames>::VARIANTS;
            format!("no robot profile {s:?}; there are {}", names.join(", "))
        })
    }

    /// The profile's file, as the repository has it (sources in its comments).
    pub fn text(self) -> &'static str {
        match self {
            Profile::Default => include_str!("../data/profiles/default.toml"),
            Profile::Falcons2022 => include_str!("../data/profiles/falcons-2022.toml"),
            Profile::RobotsportsMra => include_str!("../data/profiles/robotsports-mra.toml"),
            Profile::Cambada2015 => include_str!("../data/profiles/cambada-2015.toml"),
        }
    }

    /// The team the figures are from, as the file names it.
    pub fn team(self) -> String {
        self.table()
            .ok()
            .and_then(|t| t.get("team").and_then(Value::as_str).map(str::to_owned))
            .unwrap_or_default()
    }

    fn table(self) -> Result<Table, ParamError> {
        let err = |reason: String| ParamError {
            key: "profile",
            reason,
        };
        let t: Table = toml::from_str(self.text()).map_err(|e| err(e.to_string()))?;
        for (section, v) in &t {
            if section == "name" || section == "team" {
                continue;
            }
            let Some((_, keys)) = ALLOWED.iter().find(|(s, _)| s == section) else {
                return Err(err(format!(
                    "{}: a profile cannot set [{section}]",
                    self.name()
                )));
            };
            let Some(body) = v.as_table() else {
                return Err(err(format!("{}: [{section}] is not a table", self.name())));
            };
            if let Some(k) = body.keys().find(|k| !keys.contains(&k.as_str())) {
                return Err(err(format!(
                    "{}: a profile cannot set {section}.{k}",
                    self.name()
                )));
            }
        }
        Ok(t)
    }

    /// `base` with this profile's figures laid over it, checked as a scenario's are.
    pub fn apply(self, base: &WorldParams) -> Result<WorldParams, ParamError> {
        let err = |reason: String| ParamError {
            key: "profile",
            reason,
        };
        let mut merged = match Value::try_from(base).map_err(|e| err(e.to_string()))? {
            Value::Table(t) => t,
            _ => return Err(err("the world's parameters are not a table".into())),
        };
        for (section, v) in self.table()? {
            let (Some(body), Some(Value::Table(into))) = (v.as_table(), merged.get_mut(&section))
            else {
                continue;
            };
            for (k, x) in body {
                into.insert(k.clone(), x.clone());
            }
        }
        let p: WorldParams = Value::Table(merged)
            .try_into()
            .map_err(|e: toml::de::Error| err(format!("{}: {e}", self.name())))?;
        p.validate()?;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use strum::VariantArray;

    #[test]
    fn every_profile_reads_and_checks() {
        for p in Profile::VARIANTS {
            let w = p.apply(&WorldParams::default()).unwrap();
            assert!(!p.team().is_empty(), "{p:?} names its team");
            assert_eq!(w.ball, WorldParams::default().ball, "{p:?} keeps the ball");
            assert_eq!(w.contact, WorldParams::default().contact);
            assert_eq!(
                w.robot.face_distance_m,
                WorldParams::default().robot.face_distance_m
            );
        }
    }

    #[test]
    fn the_default_profile_changes_nothing_and_a_real_one_its_figures() {
        let base = WorldParams::default();
        assert_eq!(Profile::Default.apply(&base).unwrap(), base);
        let f = Profile::Falcons2022.apply(&base).unwrap();
        assert_eq!(f.robot.v_max_mps, 1.8);
        assert_eq!(f.vision.rate_hz, 30.0);
        assert_eq!(f.kicker, base.kicker, "what the file does not set stays");
    }

    #[test]
    fn a_scenario_s_own_params_stay_under_a_profile() {
        let mut base = WorldParams::default();
        base.ball.a_roll_mps2 = 0.4;
        base.vision.noise = false;
        let r = Profile::RobotsportsMra.apply(&base).unwrap();
        assert_eq!(r.ball.a_roll_mps2, 0.4);
        assert!(!r.vision.noise);
        assert_eq!(r.robot.a_max_mps2, 2.0);
    }

    #[test]
    fn names_parse_and_a_wrong_one_lists_them() {
        assert_eq!(Profile::parse("cambada-2015"), Ok(Profile::Cambada2015));
        let e = Profile::parse("tech-united").unwrap_err();
        assert!(e.contains("falcons-2022") && e.contains("default"), "{e}");
    }
}
