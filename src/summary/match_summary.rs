//! `dynpush match --json`: what a whole match did, from every process's own summary.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::children::{RecordingSummary, RobotFinal, ViewSummary};
use crate::brain::RefereeMode;
use crate::bus::BusReport;
use crate::config::Planner;
use crate::lab::{Decision, TeamBallFigures};
use crate::refbox::Phase;
use crate::rt::LoopStats;
use crate::strategy::{Rejoin, RoleAgreement};

/// A value for each team.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PerTeam<T> {
    #[serde(rename = "A")]
    pub a: T,
    #[serde(rename = "B")]
    pub b: T,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub enum MatchFormat {
    #[serde(rename = "drill")]
    Drill,
    #[serde(rename = "5v5")]
    FiveVsFive,
}

/// One robot of the match.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RobotSummary {
    pub name: String,
    pub role: String,
    pub roles: BTreeMap<String, f64>,
    pub push_declines: u32,
    pub motion: LoopStats,
    pub bus: BusReport,
    pub aborts: u32,
    pub phase: String,
    pub referee_mode: Option<RefereeMode>,
    pub last_abort: Option<String>,
    /// The public id of the key sealing its team's frames (`None`: it ran without one).
    #[serde(default)]
    pub team_key: Option<String>,
    /// Times its sensor streams fell silent (it stood in its safe state), and whether it
    /// still did at the end.
    #[serde(default)]
    pub sensors: crate::brain::SensorWatchStats,
}

impl RobotSummary {
    /// The robot `name` as its final status has it (`None`: it printed none).
    pub fn of(name: &str, f: Option<RobotFinal>) -> Self {
        let f = f.unwrap_or_default();
        RobotSummary {
            name: name.to_string(),
            role: f.role,
            roles: f.roles,
            push_declines: f.brain.push_declines,
            motion: f.motion,
            bus: f.bus,
            aborts: f.brain.aborts,
            phase: f.brain.phase,
            referee_mode: f.referee_mode,
            last_abort: f.last_abort,
            team_key: f.team_key,
            sensors: f.brain.sensors,
        }
    }
}

/// The referee's side of the match.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RefereeSummary {
    pub commands: Vec<String>,
    pub phase: Option<Phase>,
    pub rejected: BTreeMap<String, u64>,
}

/// The sim server's loop and what it refused.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SimLoopSummary {
    pub world_loop: LoopStats,
    pub world_published: u64,
    pub rejected: u64,
    pub halts: Vec<u32>,
}

/// A child process and how it exited (`None`: killed, or still running).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ChildExit {
    pub name: String,
    pub pid: u32,
    pub exit: Option<i32>,
}

/// A child killed (SIGKILL) and started again with its own command line.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ChildRestart {
    pub name: String,
    /// Seconds after the sim came up.
    pub at_s: f64,
    pub old_pid: u32,
    pub new_pid: u32,
}

/// The machine the match ran on (figures are quoted with it).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MachineInfo {
    pub cpu: String,
    pub cores: usize,
    pub os: String,
}

impl MachineInfo {
    /// This machine: its CPU's model name, the cores this process may use, the OS.
    pub fn this() -> Self {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
            })
            .unwrap_or_else(|| "unknown".into());
        MachineInfo {
            cpu,
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            os: std::env::consts::OS.to_string(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MatchSummary {
    pub scenario: String,
    pub format: MatchFormat,
    /// What each team played (a planner, or `nopush`).
    pub teams: PerTeam<String>,
    /// The half's length of a whole game.
    pub half_s: Option<f64>,
    pub seed: u64,
    /// The drill's push planner.
    pub planner: Planner,
    pub loss: f64,
    /// Mean length of a run of lost shares (`--loss-burst`; 0: independent loss).
    #[serde(default)]
    pub loss_burst: f64,
    pub delay_ms: f64,
    pub team_bus: String,
    /// The robots' network namespaces' prefix (`--netns`).
    pub netns: Option<String>,
    pub rt_priority: Option<i32>,
    /// The sim's zenoh endpoint.
    pub zenoh: String,
    pub view: Option<ViewSummary>,
    pub recording: Option<RecordingSummary>,
    /// Goals the world saw, and the push play's attempts, successes and their outcomes.
    pub goals: u32,
    pub push_attempts: u32,
    pub push_successes: u32,
    pub outcomes: Vec<String>,
    pub decisions: Vec<Decision>,
    pub play_started_s: Option<f64>,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    /// Stopped by Ctrl-C or SIGTERM.
    pub interrupted: bool,
    pub robots: Vec<RobotSummary>,
    /// The referee's score (`None` without a referee).
    pub score: Option<[u32; 2]>,
    pub ball: PerTeam<TeamBallFigures>,
    /// Whether each team agreed on its ball player, as its base station heard it.
    pub role_agreement: BTreeMap<String, RoleAgreement>,
    pub referee: RefereeSummary,
    pub children: Vec<ChildExit>,
    /// Each child's memory and open files, sampled every `--sample-s` while it ran.
    #[serde(default)]
    pub resources: Vec<super::ChildResources>,
    /// Children killed and started again mid-match (`--restart`).
    #[serde(default)]
    pub restarts: Vec<ChildRestart>,
    /// Per team, robots its base station heard come back and how soon the team agreed.
    #[serde(default)]
    pub rejoins: BTreeMap<String, Vec<Rejoin>>,
    /// The zenoh router's refusals (`--zenoh-acl`; `None`: the processes were zenoh peers
    /// without access control).
    #[serde(default)]
    pub zenoh_router: Option<super::RouterSummary>,
    /// The bare 1 kHz sleep loop measured in this process meanwhile: the machine's own
    /// reference for the motion loops' lateness.
    pub bare_loop: LoopStats,
    pub sim: SimLoopSummary,
    pub machine: MachineInfo,
}
