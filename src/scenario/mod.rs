//! Scenario files (TOML): the field, the ball, the robots with their roles, obstacles and
//! parameter overrides. A scenario plus an expected outcome is a test; the same file runs in the
//! lab and, later, in a multi-process match.

mod error;
mod parse;

pub use error::ScenarioError;

use dynpush_proto::{RobotId, Team};

use crate::brain::Role;
use crate::config::BrainConfig;
use crate::field::Field;
use crate::geom::{FieldVel, Pose2, Vec2};
use crate::params::WorldParams;
use crate::play::{Planner, PlayParams};
use crate::profile::Profile;
use crate::rng::{SimRng, Stream};

/// A value fixed in the file, or drawn uniformly per run from `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spec<const N: usize> {
    Fixed([f64; N]),
    Range { min: [f64; N], max: [f64; N] },
}

impl<const N: usize> Spec<N> {
    fn draw(&self, rng: &mut SimRng) -> [f64; N] {
        match self {
            Spec::Fixed(v) => *v,
            Spec::Range { min, max } => std::array::from_fn(|i| rng.range(min[i], max[i])),
        }
    }

    /// The corners of the range (the value itself when fixed): a convex region is inside a
    /// convex area when its corners are.
    fn extremes(&self) -> [[f64; N]; 2] {
        match self {
            Spec::Fixed(v) => [*v, *v],
            Spec::Range { min, max } => [*min, *max],
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum RoleSpec {
    Idle,
    Goto { target: Spec<3> },
    Drive { vel: Spec<3> },
    Kick { target: Spec<2>, speed_mps: Spec<1> },
    AttackerMain,
    AttackerAssist,
    Team,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RobotEntry {
    pub team: Team,
    pub id: RobotId,
    pub role: RoleSpec,
    pub pose: Spec<3>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleEntry {
    /// Where each is drawn: a point, or a region.
    pub pos: Spec<2>,
    pub vel: Spec<2>,
    /// How many this entry places per run, drawn uniformly from `[min, max]` (a drill family's
    /// "0–3 defenders in this region"); `(1, 1)` draws nothing for the count.
    pub count: (u32, u32),
    /// Each drawn position keeps this far from the ball, every robot and every obstacle placed
    /// before it (redrawn up to `PLACEMENT_TRIES` times); 0 takes the first draw.
    pub clearance_m: f64,
}

/// Draws of one obstacle's position before the last is kept even if too close: a region too
/// crowded for its clearance still gives a run (and the same run for the same seed).
pub const PLACEMENT_TRIES: u32 = 64;

/// A scenario as the file says it, ranges and all.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioFile {
    /// Where it was read from, for messages.
    pub source: String,
    pub name: String,
    pub field: Field,
    pub duration_s: f64,
    pub seed: u64,
    pub ball_pos: Spec<2>,
    pub ball_vel: Spec<2>,
    pub robots: Vec<RobotEntry>,
    pub obstacles: Vec<ObstacleEntry>,
    pub params: WorldParams,
    /// Team A's and team B's robot profiles (`[profiles]`), laid over `params` for that team.
    pub profiles: [Option<Profile>; 2],
    /// Where pushes go; `None`: the centre of the attacked goal.
    pub push_target: Option<Spec<2>>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RobotSetup {
    pub team: Team,
    pub id: RobotId,
    pub role: Role,
    pub pose: Pose2,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleSetup {
    pub pos: Vec2,
    pub vel: Vec2,
}

/// One run's concrete scenario: every range drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub name: String,
    pub field: Field,
    pub duration_s: f64,
    pub seed: u64,
    pub ball_pos: Vec2,
    pub ball_vel: Vec2,
    pub robots: Vec<RobotSetup>,
    pub obstacles: Vec<ObstacleSetup>,
    /// The world's parameters: the field's, the ball's, the contact laws.
    pub params: WorldParams,
    /// Team A's and team B's hardware: `params` with the team's profile laid over it. Its
    /// robots move, sense and kick by these, and their brains plan with them.
    pub team_params: [WorldParams; 2],
    pub push_target: Option<Vec2>,
}

impl Scenario {
    /// What robot `r`'s brain knows of itself in this run: the scenario's hardware parameters
    /// (the lab's world and the robot agree on them), the planner, and where pushes go. The
    /// lab and the daemon both build their brains from this, and nothing else.
    pub fn brain_config(&self, r: &RobotSetup, planner: Planner) -> BrainConfig {
        BrainConfig::on_hardware(
            r.team,
            r.id,
            self.field,
            self.params_of(r.team),
            PlayParams {
                planner,
                push_target: self.push_target,
                ..PlayParams::default()
            },
        )
    }

    /// Team `team`'s hardware (its profile over the world's parameters).
    pub fn params_of(&self, team: Team) -> &WorldParams {
        &self.team_params[team.index()]
    }

    /// Gives team `team` the robots of `profile` (the lab's `--profile-a`, a sweep's profile
    /// axis), over the world's own parameters.
    pub fn set_profile(
        &mut self,
        team: Team,
        profile: Profile,
    ) -> Result<(), crate::params::ParamError> {
        self.team_params[team.index()] = profile.apply(&self.params)?;
        Ok(())
    }

    /// The robot `team`/`id` and its index in the scenario.
    pub fn robot(&self, team: Team, id: RobotId) -> Option<(usize, &RobotSetup)> {
        self.robots
            .iter()
            .enumerate()
            .find(|(_, r)| r.team == team && r.id == id)
    }
}

impl ScenarioFile {
    pub fn load(path: &std::path::Path) -> Result<Self, ScenarioError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::io(&source, &e))?;
        Self::parse(&source, &text)
    }

    pub fn parse(source: &str, text: &str) -> Result<Self, ScenarioError> {
        parse::parse(source, text)
    }

    /// Draws every range from `seed` in file order, so a seed always gives the same run.
    pub fn resolve(&self, seed: u64) -> Scenario {
        let mut rng = SimRng::new(seed, Stream::Scenario, 0);
        let v2 = |a: [f64; 2]| Vec2::new(a[0], a[1]);
        let ball_pos = v2(self.ball_pos.draw(&mut rng));
        let ball_vel = v2(self.ball_vel.draw(&mut rng));
        let robots: Vec<RobotSetup> = self
            .robots
            .iter()
            .map(|r| {
                let [x, y, h] = r.pose.draw(&mut rng);
                let role = match &r.role {
                    RoleSpec::Idle => Role::Idle,
                    RoleSpec::Goto { target } => {
                        let [tx, ty, th] = target.draw(&mut rng);
                        Role::Goto {
                            target: Pose2::new(tx, ty, th),
                        }
                    }
                    RoleSpec::Drive { vel } => {
                        let [vx, vy, w] = vel.draw(&mut rng);
                        Role::Drive {
                            vel: FieldVel {
                                v_mps: Vec2::new(vx, vy),
                                omega_radps: w,
                            },
                        }
                    }
                    RoleSpec::Kick { target, speed_mps } => Role::Kick {
                        target: v2(target.draw(&mut rng)),
                        speed_mps: speed_mps.draw(&mut rng)[0],
                    },
                    RoleSpec::AttackerMain => Role::AttackerMain,
                    RoleSpec::AttackerAssist => Role::AttackerAssist,
                    RoleSpec::Team => Role::Team,
                };
                RobotSetup {
                    team: r.team,
                    id: r.id,
                    role,
                    pose: Pose2::new(x, y, h),
                }
            })
            .collect();
        let mut obstacles: Vec<ObstacleSetup> = Vec::new();
        for o in &self.obstacles {
            let (lo, hi) = o.count;
            let n = if lo == hi {
                lo
            } else {
                // Uniform over the integers lo..=hi; the min() guards uniform() == 1.
                (lo + (rng.uniform() * f64::from(hi - lo + 1)) as u32).min(hi)
            };
            for _ in 0..n {
                let mut pos = v2(o.pos.draw(&mut rng));
                if o.clearance_m > 0.0 {
                    let clear = |p: Vec2, placed: &[ObstacleSetup]| {
                        p.distance(ball_pos) >= o.clearance_m
                            && robots
                                .iter()
                                .all(|r: &RobotSetup| p.distance(r.pose.pos) >= o.clearance_m)
                            && placed.iter().all(|q| p.distance(q.pos) >= o.clearance_m)
                    };
                    for _ in 1..PLACEMENT_TRIES {
                        if clear(pos, &obstacles) {
                            break;
                        }
                        pos = v2(o.pos.draw(&mut rng));
                    }
                }
                obstacles.push(ObstacleSetup {
                    pos,
                    vel: v2(o.vel.draw(&mut rng)),
                });
            }
        }
        let push_target = self.push_target.as_ref().map(|t| v2(t.draw(&mut rng)));
        Scenario {
            name: self.name.clone(),
            field: self.field,
            duration_s: self.duration_s,
            seed,
            ball_pos,
            ball_vel,
            robots,
            obstacles,
            // Checked when the file was read: a profile that does not apply is a parse error.
            team_params: self.profiles.map(|p| {
                p.and_then(|p| p.apply(&self.params).ok())
                    .unwrap_or_else(|| self.params.clone())
            }),
            params: self.params.clone(),
            push_target,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FAMILY: &str = r#"
duration_s = 1.0
[ball]
pos = [0.0, 0.0]
[[robot]]
team = "A"
id = 1
pose = { min = [-1.0, -1.0, 0.0], max = [1.0, 1.0, 0.0] }
[[obstacle]]
pos = { min = [-2.0, -2.0], max = [2.0, 2.0] }
vel = { min = [-0.5, -0.5], max = [0.5, 0.5] }
count = { min = 0, max = 3 }
clearance_m = 0.9
[[obstacle]]
pos = [3.0, 3.0]
"#;

    #[test]
    fn counted_obstacles_cover_their_range_keep_clear_and_repeat_per_seed() {
        let f = ScenarioFile::parse("family.toml", FAMILY).unwrap();
        let mut seen = [0u32; 4];
        for seed in 0..200 {
            let s = f.resolve(seed);
            let drawn = s.obstacles.len() - 1;
            assert!(drawn <= 3, "{drawn} drawn");
            seen[drawn] += 1;
            // The fixed entry after the counted one is always there, last.
            assert_eq!(s.obstacles.last().unwrap().pos, Vec2::new(3.0, 3.0));
            let placed = &s.obstacles[..drawn];
            for (i, o) in placed.iter().enumerate() {
                assert!(o.pos.x.abs() <= 2.0 && o.pos.y.abs() <= 2.0);
                assert!(o.vel.x.abs() <= 0.5 && o.vel.y.abs() <= 0.5);
                assert!(o.pos.distance(s.ball_pos) >= 0.9, "seed {seed}: {o:?}");
                assert!(o.pos.distance(s.robots[0].pose.pos) >= 0.9);
                for q in &placed[..i] {
                    assert!(o.pos.distance(q.pos) >= 0.9);
                }
            }
            assert_eq!(f.resolve(seed), s, "seed {seed} repeats");
        }
        // Every count from 0 to 3 comes up, roughly a quarter each.
        assert!(seen.iter().all(|&n| n > 25), "{seen:?}");
    }

    #[test]
    fn a_single_obstacle_draws_as_it_always_did() {
        // Position then velocity, nothing for the count: the report drills' seeds still give
        // the runs they gave before counts existed.
        let text = "duration_s = 1.0\n[[obstacle]]\npos = { min = [0.0, 0.0], max = [1.0, 1.0] }\n";
        let f = ScenarioFile::parse("one.toml", text).unwrap();
        let s = f.resolve(5);
        let mut rng = SimRng::new(5, Stream::Scenario, 0);
        let _ball = (
            Spec::Fixed([0.0; 2]).draw(&mut rng),
            Spec::Fixed([0.0; 2]).draw(&mut rng),
        );
        let p = Spec::Range {
            min: [0.0, 0.0],
            max: [1.0, 1.0],
        }
        .draw(&mut rng);
        assert_eq!(s.obstacles.len(), 1);
        assert_eq!(s.obstacles[0].pos, Vec2::new(p[0], p[1]));
    }
}
