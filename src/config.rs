//! What a robot's brain knows about itself: its hardware's limits and calibrations, and the
//! play's parameters (planner, handshake timeouts, pass and push settings). Below both `play`
//! and `brain`, and importing neither, so the skills and the brain read the same record without
//! an import cycle.

use dynpush_proto::{RobotId, Team};

use crate::clock::Micros;
use crate::field::Field;
use crate::fusion::BallFilterParams;
use crate::geom::Vec2;
use crate::params::{KickerParams, RobotParams, VisionParams, WorldParams};
use crate::push::depth_pass::DepthPassParams;
use crate::push::kick_effort::KickEffortParams;
use serde::{Deserialize, Serialize};

/// What a brain knows about itself: its hardware's limits and calibrations, and the play.
#[derive(Debug, Clone)]
pub struct BrainConfig {
    pub team: Team,
    pub id: RobotId,
    pub field: Field,
    pub robot: RobotParams,
    pub kicker: KickerParams,
    pub ball_radius_m: f64,
    /// The housing's restitution and friction, as calibrated (report §3.2.1: 0.71).
    pub restitution: f64,
    pub friction_mu: f64,
    pub vision_model: VisionParams,
    pub ball_filter: BallFilterParams,
    pub play: PlayParams,
}

impl BrainConfig {
    /// What robot `team`/`id` knows of itself on hardware described by `p` (the lab's world and
    /// the robot agree on it), playing `play`.
    pub fn on_hardware(
        team: Team,
        id: RobotId,
        field: Field,
        p: &WorldParams,
        play: PlayParams,
    ) -> Self {
        BrainConfig {
            team,
            id,
            field,
            robot: p.robot.clone(),
            kicker: p.kicker.clone(),
            ball_radius_m: p.ball.radius_m,
            restitution: p.contact.restitution,
            friction_mu: p.contact.friction_mu,
            vision_model: p.vision.clone(),
            ball_filter: BallFilterParams {
                a_prior_mps2: p.ball.a_roll_mps2,
                ..BallFilterParams::default()
            },
            play,
        }
    }
}

/// Which push planner a robot runs (docs/src/architecture/push.md).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Serialize,
    Deserialize,
    schemars::JsonSchema,
    strum::IntoStaticStr,
    strum::EnumString,
    strum::VariantArray,
    strum::VariantNames,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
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
    Report2014Fixed,
    /// Ours: the real bounce law, the offset at the intercept, the online deceleration
    /// estimate, a run-up along the face normal timed to meet the ball, re-planned every tick.
    Dynpush,
}

impl Planner {
    /// The planner named `s` (the same names as on the command line), with the list of names
    /// in the error.
    pub fn parse(s: &str) -> Result<Planner, String> {
        s.parse().map_err(|_| {
            format!(
                "unknown planner `{s}` (expected one of: {})",
                <Planner as strum::VariantNames>::VARIANTS.join(", ")
            )
        })
    }

    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// The command line's planner names are the same ones.
impl clap::ValueEnum for Planner {
    fn value_variants<'a>() -> &'a [Self] {
        <Planner as strum::VariantArray>::VARIANTS
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.name()))
    }
}

/// What one team of a match plays: its push planner, and whether the push is one of its
/// skills at all. Named on the command line as a planner's name, or `nopush` (the dynpush
/// team play without the depth pass + push).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TeamSetup {
    pub planner: Planner,
    pub push_skill: bool,
}

impl Default for TeamSetup {
    fn default() -> Self {
        TeamSetup {
            planner: Planner::Dynpush,
            push_skill: true,
        }
    }
}

impl TeamSetup {
    pub fn parse(s: &str) -> Result<TeamSetup, String> {
        if s == "nopush" {
            return Ok(TeamSetup {
                planner: Planner::Dynpush,
                push_skill: false,
            });
        }
        Planner::parse(s)
            .map(|planner| TeamSetup {
                planner,
                push_skill: true,
            })
            .map_err(|e| format!("{e}, or nopush"))
    }

    pub fn name(self) -> &'static str {
        if self.push_skill {
            self.planner.name()
        } else {
            "nopush"
        }
    }
}

impl std::fmt::Display for TeamSetup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for TeamSetup {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        TeamSetup::parse(s)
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
    /// The team play's settings (a robot in the `team` role).
    pub team: TeamPlayParams,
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
            team: TeamPlayParams::default(),
        }
    }
}

/// The skill selector's weights at the ball player (report §2.2.2.1: success chance × weight).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SkillWeights {
    pub shoot: f64,
    pub pass: f64,
    pub dribble: f64,
    pub push: f64,
}

/// What a team plays: its skills, their weights, and who keeps goal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TeamPlayParams {
    /// The depth pass + dynamic push is one of the ball player's skills (off: a team that
    /// plays without it, for the lab's comparison).
    pub push_skill: bool,
    pub weights: SkillWeights,
    /// Bonus of the running skill against switching.
    pub skill_hysteresis: f64,
    /// The keeper's robot number (MSL: robot 1 keeps goal); `None`: no keeper.
    pub keeper_id: Option<RobotId>,
}

impl Default for TeamPlayParams {
    fn default() -> Self {
        TeamPlayParams {
            push_skill: true,
            weights: SkillWeights {
                shoot: 1.0,
                pass: 0.75,
                dribble: 0.5,
                push: 0.9,
            },
            skill_hysteresis: 0.1,
            keeper_id: Some(1),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandshakeParams {
    /// A partner not heard for this long is gone.
    pub partner_lost_us: Micros,
    /// Longest wait in `Ready` for the partner.
    pub ready_timeout_us: Micros,
    /// Longest time from agreeing to the pass (positioning, waiting for a clear lane).
    pub engaged_timeout_us: Micros,
    /// Longest push after the pass.
    pub push_timeout_us: Micros,
    /// Pause after an abort before the retry.
    pub abort_hold_us: Micros,
}

impl Default for HandshakeParams {
    fn default() -> Self {
        HandshakeParams {
            // The daemons' liveliness aborts within 300 ms; over the bus alone allow a few
            // lost shares at 10 Hz.
            partner_lost_us: 600_000,
            ready_timeout_us: 4_000_000,
            engaged_timeout_us: 12_000_000,
            push_timeout_us: 6_000_000,
            abort_hold_us: 400_000,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `name()` and the command line's names (clap's, derived) must agree for every planner.
    #[test]
    fn every_planner_parses_back_from_its_name() {
        for p in <Planner as strum::VariantArray>::VARIANTS {
            assert_eq!(Planner::parse(p.name()), Ok(*p));
        }
        assert!(Planner::parse("report2015")
            .unwrap_err()
            .contains("report2014-fixed"));
    }
}
