//! What a whole lab run is, written into every part file of it: the scenario's text, what is
//! played, the seed, the faults, the binary that ran it. Two parts belong to one run when their
//! specs hash alike; the hash is over the spec's JSON, fields in their declared order.

use serde::{Deserialize, Serialize};

use crate::bus::Faults;
use crate::config::{Planner, TeamSetup};
use crate::profile::Profile;
use crate::scenario::{ScenarioError, ScenarioFile};

/// Drill trials, or whole refereed games.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunKind {
    Drill {
        trials: u64,
        planner: Planner,
    },
    Match {
        matches: u64,
        half_s: f64,
        /// The first and the second setup (sides swap every other game).
        teams: [TeamSetup; 2],
    },
}

/// One cell of a sweep: which sweep, its index, and the value of every axis there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellSpec {
    /// The sweep's name and the hash of its file.
    pub sweep: String,
    pub index: u64,
    /// How many cells the sweep has.
    pub cells: u64,
    /// Axis key and value, in the sweep's axis order.
    pub values: Vec<(String, String)>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    pub kind: RunKind,
    /// Where the scenario was read from (a name for messages).
    pub source: String,
    /// The scenario file's whole text (a sweep's cell: with its axes' values written in).
    pub scenario_text: String,
    pub seed: u64,
    pub loss: f64,
    pub delay_us: u64,
    pub jitter_us: u64,
    /// Mean length of a run of lost shares (`bus::Faults::burst`; 0: independent loss).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub burst: f64,
    /// The binary that ran it; parts of other builds are not merged.
    pub version: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell: Option<CellSpec>,
    /// Robots whose hardware in the sim has a calibration file's imperfections (`eval
    /// --imperfect A2=FILE`), and whether their brains apply that file (`--calibrated`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hardware: Vec<crate::sim::RobotHardware>,
    /// The first and the second setup's robot profiles (`eval --profile-a/-b`; a drill: team
    /// A's and team B's), laid over what the scenario's own `[profiles]` gives. In a match a
    /// profile follows its setup when the sides swap.
    #[serde(default, skip_serializing_if = "no_profiles")]
    pub profiles: [Option<Profile>; 2],
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn no_profiles(p: &[Option<Profile>; 2]) -> bool {
    p.iter().all(Option::is_none)
}

impl RunSpec {
    pub fn faults(&self) -> Faults {
        Faults {
            loss: self.loss,
            delay_us: self.delay_us,
            jitter_us: self.jitter_us,
            burst: self.burst,
        }
    }

    /// Trials or games in the whole run.
    pub fn total(&self) -> u64 {
        match self.kind {
            RunKind::Drill { trials, .. } => trials,
            RunKind::Match { matches, .. } => matches,
        }
    }

    /// The scenario's name, as its file gives it.
    pub fn scenario_name(&self) -> String {
        self.file().map_or_else(|_| self.source.clone(), |f| f.name)
    }

    /// The first (`k` = 0) or second setup's name, with its profile when it has one
    /// (`dynpush@falcons-2022`).
    pub fn setup_label(&self, k: usize) -> String {
        let name = match &self.kind {
            RunKind::Match { teams, .. } => teams[k].name(),
            RunKind::Drill { planner, .. } => planner.name(),
        };
        match self.profiles[k] {
            Some(p) => format!("{name}@{}", p.name()),
            None => name.to_string(),
        }
    }

    /// The scenario, parsed again from the text the spec carries.
    pub fn file(&self) -> Result<ScenarioFile, ScenarioError> {
        ScenarioFile::parse(&self.source, &self.scenario_text)
    }

    /// The spec's hash, hex: equal for the parts of one run.
    pub fn hash(&self) -> String {
        let json = serde_json::to_vec(self).expect("a spec is plain data");
        blake3::hash(&json).to_hex()[..16].to_string()
    }

    /// What differs between two specs, named by field (`None`: they are the same run).
    pub fn difference(&self, other: &RunSpec) -> Option<String> {
        let (a, b) = (
            serde_json::to_value(self).unwrap_or_default(),
            serde_json::to_value(other).unwrap_or_default(),
        );
        if a == b {
            return None;
        }
        let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else {
            return Some("the whole spec".into());
        };
        let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
        keys.sort();
        keys.dedup();
        let named: Vec<String> = keys
            .into_iter()
            .filter(|k| a.get(*k) != b.get(*k))
            .map(|k| match (a.get(k), b.get(k)) {
                (Some(x), Some(y)) if k != "scenario_text" => format!("{k} {x} vs {y}"),
                _ => format!("{k} differs"),
            })
            .collect();
        Some(named.join(", "))
    }
}
