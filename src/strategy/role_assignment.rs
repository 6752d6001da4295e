//! Dynamic role assignment (docs/src/architecture/team-play.md, in the spirit of the MRA team planner): every robot
//! assigns the whole team from its own picture, so the team agrees without a leader.
//!
//! The keeper stays the keeper. The ball player is the robot that reaches the ball first by the
//! motion planner's time (a rolling ball is met on its path, not chased), or the one holding it.
//! The remaining roles go to the rest by the assignment of least total distance to the
//! formation's anchors, found exactly (at most 3! orders). Both choices have hysteresis, and
//! the hysteresis favours the role each robot *claims* in its own share, not the one the
//! assigning robot chose last: every robot then favours the same incumbents, so pictures that
//! differ a little do not lock the team into two different assignments.

use dynpush_proto::RobotId;

use super::TeamRole;
use crate::fusion::BallEstimate;
use crate::geom::Vec2;
use crate::motion::{BangBang1D, MotionLimits};

/// A challenger must reach the ball this much sooner to take the ball player's role.
pub const BALL_PLAYER_MARGIN_S: f64 = 0.5;
/// A robot claiming the ball gives it up to one that does not claim it yet only when that one
/// is this much sooner; otherwise it keeps it until the other's claim is heard (a share
/// period), so a handover leaves the team with two ball players for a moment, never none.
pub const CLAIMER_YIELD_S: f64 = 1.0;
/// An assignment must save this much total distance to replace the current one.
pub const ASSIGNMENT_MARGIN_M: f64 = 1.0;
/// How far ahead the ball's path is searched for an intercept, and in what steps.
const INTERCEPT_HORIZON_S: f64 = 4.0;
const INTERCEPT_STEP_S: f64 = 0.05;

/// A teammate (or the robot itself) as the assigning robot sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Member {
    pub id: RobotId,
    pub pos: Vec2,
    pub vel: Vec2,
    pub holds_ball: bool,
    /// In a push the team agreed to (either side of the handshake engaged): its role is kept
    /// until the push ends.
    pub pushing_as: Option<TeamRole>,
    /// The role it says it plays (its share's; the robot's own current role for itself).
    pub claims: Option<TeamRole>,
}

/// Where and when a robot meets the ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intercept {
    pub t_s: f64,
    pub point: Vec2,
}

/// The earliest point on the ball's rolling path (constant deceleration) the robot reaches no
/// later than the ball: straight-line time-optimal bang-bang with the robot's velocity toward
/// the point (the push's trajectory planner along one axis, docs/src/architecture/push.md; the cheap
/// bound the assignment needs).
pub fn intercept(pos: Vec2, vel: Vec2, ball: &BallEstimate, lim: &MotionLimits) -> Intercept {
    let speed = ball.vel.norm();
    let dir = ball.vel.normalized().unwrap_or(Vec2::ZERO);
    let decel = ball.decel_mps2.max(0.05);
    let t_stop = speed / decel;
    let reach = |p: Vec2| {
        let d = p - pos;
        let dist = d.norm();
        let v0 = d.normalized().map_or(0.0, |u| vel.dot(u));
        BangBang1D::plan(0.0, v0, dist, lim.v_max_mps, lim.a_max_mps2).duration_s()
    };
    let n = (INTERCEPT_HORIZON_S / INTERCEPT_STEP_S) as usize;
    for k in 0..=n {
        let t = k as f64 * INTERCEPT_STEP_S;
        let tt = t.min(t_stop);
        let p = ball.pos + dir * (speed * tt - 0.5 * decel * tt * tt);
        let need = reach(p);
        if need <= t || t >= t_stop {
            return Intercept {
                t_s: need.max(t),
                point: p,
            };
        }
    }
    let tt = t_stop;
    let p = ball.pos + dir * (speed * tt - 0.5 * decel * tt * tt);
    Intercept {
        t_s: reach(p).max(INTERCEPT_HORIZON_S),
        point: p,
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct RoleAssigner {
    /// The last assignment, by robot id.
    prev: Vec<(RobotId, TeamRole)>,
}

impl RoleAssigner {
    pub fn role_of(&self, id: RobotId) -> Option<TeamRole> {
        self.prev.iter().find(|(i, _)| *i == id).map(|(_, r)| *r)
    }

    pub fn current(&self) -> &[(RobotId, TeamRole)] {
        &self.prev
    }

    /// Assigns every member; `anchors` are the formation's spots for the roles of
    /// `TeamRole::FIELD_ORDER`, `opponent_has_ball` when an opponent holds it (the ball player
    /// then presses it all the same: it is the robot nearest to the ball).
    #[allow(clippy::too_many_arguments)]
    pub fn assign(
        &mut self,
        self_id: RobotId,
        members: &[Member],
        keeper_id: Option<RobotId>,
        ball: Option<&BallEstimate>,
        anchors: &[Vec2; 3],
        lim: &MotionLimits,
    ) -> &[(RobotId, TeamRole)] {
        let mut out: Vec<(RobotId, TeamRole)> = Vec::with_capacity(members.len());
        let keeper = keeper_id.filter(|k| members.iter().any(|m| m.id == *k));
        if let Some(k) = keeper {
            out.push((k, TeamRole::Keeper));
        }
        let mut field: Vec<&Member> = members.iter().filter(|m| Some(m.id) != keeper).collect();
        field.sort_by_key(|m| m.id);

        // A push the team agreed to keeps its pair.
        for m in &field {
            if let Some(r) = m.pushing_as {
                if !out.iter().any(|(_, o)| *o == r) {
                    out.push((m.id, r));
                }
            }
        }
        let taken = |out: &Vec<(RobotId, TeamRole)>, id: RobotId| out.iter().any(|(i, _)| *i == id);

        if !out.iter().any(|(_, r)| *r == TeamRole::AttackerMain) {
            let holder = field.iter().find(|m| m.holds_ball && !taken(&out, m.id));
            let chosen = match (holder, ball) {
                (Some(h), _) => Some(h.id),
                (None, Some(b)) => {
                    let times: Vec<(RobotId, f64)> = field
                        .iter()
                        .filter(|m| !taken(&out, m.id))
                        .map(|m| (m.id, intercept(m.pos, m.vel, b, lim).t_s))
                        .collect();
                    let best = times
                        .iter()
                        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
                        .copied();
                    // Of the robots claiming the ball, the one nearest to it stays.
                    let incumbent = times
                        .iter()
                        .filter(|(id, _)| {
                            field
                                .iter()
                                .any(|m| m.id == *id && m.claims == Some(TeamRole::AttackerMain))
                        })
                        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
                        .copied();
                    let me_claiming = |id: RobotId| {
                        field
                            .iter()
                            .any(|m| m.id == id && m.claims == Some(TeamRole::AttackerMain))
                    };
                    match (best, incumbent) {
                        (Some(b), Some(i)) if i.1 <= b.1 + BALL_PLAYER_MARGIN_S => Some(i.0),
                        // The incumbent is this robot itself and the challenger has not
                        // claimed yet: keep it unless the challenger is far sooner.
                        (Some(b), Some(i))
                            if i.0 == self_id
                                && me_claiming(i.0)
                                && i.1 <= b.1 + CLAIMER_YIELD_S =>
                        {
                            Some(i.0)
                        }
                        (Some(b), _) => Some(b.0),
                        _ => None,
                    }
                }
                (None, None) => None,
            };
            if let Some(id) = chosen {
                out.push((id, TeamRole::AttackerMain));
            }
        }

        // The rest: least total distance to the anchors, the current assignment favoured.
        let rest: Vec<&Member> = field
            .iter()
            .copied()
            .filter(|m| !taken(&out, m.id))
            .collect();
        let open: Vec<(TeamRole, Vec2)> = TeamRole::FIELD_ORDER
            .iter()
            .zip(anchors)
            .filter(|(r, _)| !out.iter().any(|(_, o)| o == *r))
            .map(|(r, a)| (*r, *a))
            .take(rest.len())
            .collect();
        let mut best: Option<(f64, Vec<usize>)> = None;
        permutations(open.len(), rest.len(), &mut |order| {
            // order[k] = index into `rest` that takes open[k].
            let mut cost = 0.0;
            for (k, &mi) in order.iter().enumerate() {
                let m = rest[mi];
                cost += m.pos.distance(open[k].1);
                if m.claims == Some(open[k].0) {
                    cost -= ASSIGNMENT_MARGIN_M;
                }
            }
            if best.as_ref().is_none_or(|(c, _)| cost < *c - 1e-9) {
                best = Some((cost, order.to_vec()));
            }
        });
        if let Some((_, order)) = best {
            for (k, mi) in order.into_iter().enumerate() {
                out.push((rest[mi].id, open[k].0));
            }
        }
        out.sort_by_key(|(id, _)| *id);
        self.prev = out;
        &self.prev
    }
}

/// Calls `f` with every ordered choice of `k` distinct indices out of `n` (k ≤ n ≤ 4 here).
fn permutations(k: usize, n: usize, f: &mut dyn FnMut(&[usize])) {
    fn go(k: usize, n: usize, cur: &mut Vec<usize>, f: &mut dyn FnMut(&[usize])) {
        if cur.len() == k {
            f(cur);
            return;
        }
        for i in 0..n {
            if !cur.contains(&i) {
                cur.push(i);
                go(k, n, cur, f);
                cur.pop();
            }
        }
    }
    go(k, n, &mut Vec::with_capacity(k), f);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::RobotParams;

    fn lim() -> MotionLimits {
        MotionLimits::from_robot(&RobotParams::default())
    }

    fn ball(pos: Vec2, vel: Vec2) -> BallEstimate {
        BallEstimate {
            pos,
            vel,
            decel_mps2: 0.6,
            pos_sigma_m: 0.02,
            vel_sigma_mps: 0.05,
            t_us: 0,
        }
    }

    fn member(id: RobotId, x: f64, y: f64) -> Member {
        Member {
            id,
            pos: Vec2::new(x, y),
            vel: Vec2::ZERO,
            holds_ball: false,
            pushing_as: None,
            claims: None,
        }
    }

    #[test]
    fn a_rolling_ball_is_met_on_its_path() {
        // Ball rolling at 3 m/s along +x from the origin; a robot 4 m ahead beside the path
        // meets it long before a robot behind it catches up.
        let b = ball(Vec2::ZERO, Vec2::new(3.0, 0.0));
        let ahead = intercept(Vec2::new(4.0, 1.0), Vec2::ZERO, &b, &lim());
        let behind = intercept(Vec2::new(-1.0, 0.0), Vec2::ZERO, &b, &lim());
        assert!(ahead.t_s < behind.t_s, "{ahead:?} vs {behind:?}");
        assert!(ahead.point.x > 2.0 && ahead.point.x < 6.0, "{ahead:?}");
    }

    #[test]
    fn keeper_stays_ball_player_is_nearest_rest_by_least_distance() {
        let mut a = RoleAssigner::default();
        let ms = [
            member(1, 0.0, -8.5),
            member(2, 0.5, 0.5),
            member(3, -3.0, -4.0),
            member(4, 3.0, -4.0),
            member(5, 0.0, 5.0),
        ];
        let anchors = [
            Vec2::new(-3.0, -4.5), // defender main
            Vec2::new(0.0, 5.5),   // attacker assist
            Vec2::new(3.0, -4.5),  // defender assist
        ];
        let b = ball(Vec2::ZERO, Vec2::ZERO);
        let got = a
            .assign(0, &ms, Some(1), Some(&b), &anchors, &lim())
            .to_vec();
        assert_eq!(
            got,
            vec![
                (1, TeamRole::Keeper),
                (2, TeamRole::AttackerMain),
                (3, TeamRole::DefenderMain),
                (4, TeamRole::DefenderAssist),
                (5, TeamRole::AttackerAssist),
            ]
        );
    }

    #[test]
    fn hysteresis_keeps_the_ball_player_against_a_slightly_faster_mate() {
        let mut a = RoleAssigner::default();
        let anchors = [
            Vec2::new(0.0, -4.0),
            Vec2::new(0.0, 4.0),
            Vec2::new(3.0, -4.0),
        ];
        let b = ball(Vec2::ZERO, Vec2::ZERO);
        let first = [member(2, 1.0, 0.0), member(3, 1.2, 0.0)];
        a.assign(0, &first, None, Some(&b), &anchors, &lim());
        assert_eq!(a.role_of(2), Some(TeamRole::AttackerMain));
        // Robot 3 is now a little nearer: 2, claiming the ball, keeps it.
        let mut second = [member(2, 1.2, 0.0), member(3, 1.0, 0.0)];
        second[0].claims = Some(TeamRole::AttackerMain);
        a.assign(0, &second, None, Some(&b), &anchors, &lim());
        assert_eq!(a.role_of(2), Some(TeamRole::AttackerMain));
        // Unless nobody claims it: then the nearest.
        second[0].claims = None;
        a.assign(0, &second, None, Some(&b), &anchors, &lim());
        assert_eq!(a.role_of(3), Some(TeamRole::AttackerMain));
        // Two claim it (a conflict): the nearer of them keeps it, whatever this robot chose.
        second[0].claims = Some(TeamRole::AttackerMain);
        second[1].claims = Some(TeamRole::AttackerMain);
        a.assign(0, &second, None, Some(&b), &anchors, &lim());
        assert_eq!(a.role_of(3), Some(TeamRole::AttackerMain));
        // Much nearer: 3 takes it from a claiming 2.
        let mut third = [member(2, 5.0, 0.0), member(3, 0.5, 0.0)];
        third[0].claims = Some(TeamRole::AttackerMain);
        a.assign(0, &third, None, Some(&b), &anchors, &lim());
        assert_eq!(a.role_of(3), Some(TeamRole::AttackerMain));
    }

    #[test]
    fn holder_and_push_pair_keep_their_roles() {
        let mut a = RoleAssigner::default();
        let anchors = [
            Vec2::new(0.0, -4.0),
            Vec2::new(0.0, 4.0),
            Vec2::new(3.0, -4.0),
        ];
        let b = ball(Vec2::new(0.0, 0.0), Vec2::new(0.0, 3.0));
        let mut ms = [
            member(2, 0.0, 0.3),
            member(3, 5.0, 5.0),
            member(4, 0.0, 2.0),
        ];
        ms[0].pushing_as = Some(TeamRole::AttackerMain);
        ms[1].pushing_as = Some(TeamRole::AttackerAssist);
        a.assign(0, &ms, None, Some(&b), &anchors, &lim());
        assert_eq!(a.role_of(2), Some(TeamRole::AttackerMain));
        assert_eq!(a.role_of(3), Some(TeamRole::AttackerAssist));
        assert_eq!(a.role_of(4), Some(TeamRole::DefenderMain));
        let mut ms = [member(2, 0.0, 0.3), member(3, 5.0, 5.0)];
        ms[1].holds_ball = true;
        a.assign(0, &ms, None, Some(&b), &anchors, &lim());
        assert_eq!(a.role_of(3), Some(TeamRole::AttackerMain));
    }
}
