//! The dynamic push play (report chapter 3): the passer (`attacker_main`) and the pusher
//! (`attacker_assist`), their handshake over the team channel, and the three planner variants.

mod handshake;
mod kick_skill;
mod passer;
mod push_plan;
mod pusher;
mod skill_selector;

pub use handshake::{Handshake, HandshakeParams, PartnerView, PushState};
pub use kick_skill::{fetch_ball, KickPhase, KickSkill};
pub use passer::{PassPlan, Passer};
pub use push_plan::{dynpush_plan, report_plan, PushPlan};
pub use pusher::Pusher;
pub use skill_selector::{Skill, SkillSelector};

use dynpush_proto::team::TeamShare;
use serde::{Deserialize, Serialize};

use crate::clock::Micros;
use crate::fusion::BallEstimate;
use crate::geom::{Circle, FieldVel, Pose2, Vec2};
use crate::push::depth_pass::DepthPassParams;
use crate::push::kick_effort::KickEffortParams;

/// Which push planner a robot runs (DESIGN §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Planner {
    /// The function the report started from: pusher speed from the robot *centre*'s distance
    /// to the intercept (§3.3 "old implementation").
    Report2013,
    /// The report's algorithm as written: speed from the push face's distance, the report's
    /// bounce model (eq. 3.4), a fixed ball deceleration, and the §3.7 offset flaw.
    Report2014,
    /// Diagnostic: `report2014` with only the §3.7 flaw fixed (the offset applied at the
    /// intercept, the report's own future work, §5.1). Not one of the three compared variants;
    /// it shows how much of `report2014`'s result is that one flaw.
    #[serde(rename = "report2014-fixed")]
    Report2014Fixed,
    /// Ours: the real bounce law, the offset at the intercept, the online deceleration
    /// estimate, a run-up along the face normal timed to meet the ball, re-planned every tick.
    Dynpush,
}

impl Planner {
    /// The planner named `s` (the same names as on the command line), with the list of names
    /// in the error.
    pub fn parse(s: &str) -> Result<Planner, String> {
        <Planner as clap::ValueEnum>::from_str(s, false).map_err(|_| {
            let names: Vec<&str> = Planner::value_variants().iter().map(|p| p.name()).collect();
            format!(
                "unknown planner `{s}` (expected one of: {})",
                names.join(", ")
            )
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Planner::Report2013 => "report2013",
            Planner::Report2014 => "report2014",
            Planner::Report2014Fixed => "report2014-fixed",
            Planner::Dynpush => "dynpush",
        }
    }

    fn value_variants() -> &'static [Planner] {
        <Planner as clap::ValueEnum>::value_variants()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct PlayParams {
    pub planner: Planner,
    /// Where the pushed ball should go; `None`: the centre of the attacked goal.
    pub push_target: Option<Vec2>,
    pub kick_effort: KickEffortParams,
    pub depth_pass: DepthPassParams,
    pub handshake: HandshakeParams,
    /// How often a robot shares its state with the team (10 Hz, report §2.2.1).
    pub share_period_us: Micros,
    /// Ball speed at the intercept that `dynpush` plans its passes for.
    pub dynpush_arrival_mps: f64,
    /// Where the report variants wait before the pass, from the intercept toward their start.
    pub report_standoff_m: f64,
}

impl Default for PlayParams {
    fn default() -> Self {
        PlayParams {
            planner: Planner::Dynpush,
            push_target: None,
            kick_effort: KickEffortParams::default(),
            depth_pass: DepthPassParams::default(),
            handshake: HandshakeParams::default(),
            share_period_us: 100_000,
            dynpush_arrival_mps: 2.5,
            report_standoff_m: 1.5,
        }
    }
}

/// Two intercepts closer than this are the same plan: the pusher echoes the passer's, and the
/// passer kicks only when the echo matches.
pub(crate) const SAME_INTERCEPT_M: f64 = 0.05;

/// What the play asks of the motion layer this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    Stop,
    /// Drive there (around obstacles) at most this fast.
    Goto {
        target: Pose2,
        v_max_mps: f64,
    },
    /// A velocity the play computed itself (the push run-up).
    Velocity(FieldVel),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayOutput {
    pub motion: Motion,
    pub handler_on: bool,
    pub kick_effort: f64,
}

impl PlayOutput {
    pub fn stop(handler_on: bool) -> Self {
        PlayOutput {
            motion: Motion::Stop,
            handler_on,
            kick_effort: 0.0,
        }
    }

    pub fn goto(target: Pose2, v_max_mps: f64, handler_on: bool) -> Self {
        PlayOutput {
            motion: Motion::Goto { target, v_max_mps },
            handler_on,
            kick_effort: 0.0,
        }
    }
}

/// Everything a role sees in one tick.
#[derive(Debug, Clone)]
pub struct PlayContext<'a> {
    pub now: Micros,
    pub brain: &'a crate::config::BrainConfig,
    pub pose: Pose2,
    pub vel: FieldVel,
    pub ball: Option<BallEstimate>,
    pub ball_held: bool,
    /// Opponents and other obstacles (teammates removed): centre and radius.
    pub obstacles: &'a [Circle],
    /// The partner's latest share and when it arrived.
    pub partner: Option<(&'a TeamShare, Micros)>,
    pub push_target: Vec2,
}
