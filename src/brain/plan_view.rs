//! What a robot plans, for a person watching (`dynpush view`, report Fig. 2.6): its goal, the
//! way point its goto steers through, the trajectory it expects to drive, and the mu-field of
//! its position plan as a heat map. Read at snapshot rate, never on the tick's path.

use serde::Serialize;

use super::Brain;
use crate::clock::Micros;
use crate::motion::Trajectory2D;

/// Trajectory samples this far apart, seconds, up to `PATH_SAMPLES` of them.
const PATH_STEP_S: f64 = 0.1;
const PATH_SAMPLES: usize = 30;

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PlanView {
    /// The goto's goal: x, y (m), heading (rad), field frame.
    pub target: Option<[f64; 3]>,
    /// The sub-target around obstacles the goto steers through.
    pub via: Option<[f64; 2]>,
    /// The planned trajectory from where the robot is, every 0.1 s.
    pub path: Vec<[f64; 2]>,
    pub mu: Option<MuView>,
}

/// The coarse grid of the last position plan (row-major, y outer) and its best spot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MuView {
    pub role: &'static str,
    pub min: [f64; 2],
    pub step_m: f64,
    pub nx: usize,
    pub ny: usize,
    pub values: Vec<f32>,
    pub best: [f64; 2],
}

impl Brain {
    pub fn plan_view(&self, now: Micros) -> PlanView {
        let mut v = PlanView::default();
        if let Some((target, via, v_max)) = self.goto.goal() {
            let pose = self.fusion.pose(now);
            let vel = self.fusion.velocity();
            let traj =
                Trajectory2D::plan(pose.pos, vel.v_mps, via, v_max, self.goto.limits.a_max_mps2);
            let n = ((traj.duration_s() / PATH_STEP_S).ceil() as usize).min(PATH_SAMPLES);
            v.path = (0..=n)
                .map(|i| traj.sample(i as f64 * PATH_STEP_S).0.to_array())
                .collect();
            v.target = Some([target.pos.x, target.pos.y, target.heading_rad]);
            v.via = Some(via.to_array());
        }
        if let Some((role, plan)) = self.team_play().and_then(|t| t.position_plan()) {
            let g = &plan.coarse;
            v.mu = Some(MuView {
                role: role.name(),
                min: g.min.to_array(),
                step_m: g.step_m,
                nx: g.nx,
                ny: g.ny,
                values: g.values.iter().map(|x| *x as f32).collect(),
                best: plan.target.to_array(),
            });
        }
        v
    }
}
