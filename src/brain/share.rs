//! What this robot tells its team every share period (docs/src/architecture/worldmodel.md, team-channel.md): its pose, its ball
//! (kept within what receivers accept), its role and push state, and its own obstacle tracks.

use dynpush_proto::team::{
    BallShare, ObstacleShare, PushShare, RoleTag, TeamShare, MAX_SHARED_OBSTACLES,
};

use super::{Brain, Role};
use crate::clock::{elapsed_s, Micros};
use crate::geom::Vec2;
use crate::strategy::TeamRole;

/// Inside what a receiver takes for a position (`Plausible`: within `MAX_POS_M` of the centre).
fn on_the_wire(p: [f64; 2]) -> bool {
    let max = dynpush_proto::plausible::MAX_POS_M;
    p.iter().all(|v| v.is_finite() && v.abs() < max)
}

impl Brain {
    /// What goes in the share: our own tracks (never the merge, which would count a teammate's
    /// sighting twice when it comes back), teammates out, sharpest first.
    pub(super) fn shared_tracks(&self, now: Micros) -> Vec<ObstacleShare> {
        let mut tracks = self.own_tracks_without_mates(now);
        tracks.sort_by(|a, b| a.pos_sigma_m.total_cmp(&b.pos_sigma_m));
        tracks
            .iter()
            .filter(|t| on_the_wire(t.pos.to_array()))
            .take(MAX_SHARED_OBSTACLES)
            .map(|t| {
                ObstacleShare::new(
                    t.pos.to_array(),
                    t.vel
                        .clamp_norm(0.9 * dynpush_proto::plausible::MAX_SPEED_MPS)
                        .to_array(),
                    t.pos_sigma_m,
                    t.radius_m,
                    elapsed_s(now, t.seen_us),
                )
            })
            .collect()
    }

    pub(super) fn share(&self, now: Micros) -> TeamShare {
        let pose = self.fusion.pose(now);
        let target = self.push_target();
        let mut push = match (self.partner_tag(), &self.passer, &self.pusher) {
            (Some(RoleTag::AttackerAssist), Some(p), _) => p.share(target),
            (Some(RoleTag::AttackerMain), _, Some(p)) => p.share(target),
            // No push running: the assist preparing our restart's set play proposes its spot
            // (an intercept in `GoToStart`, attempt 0), which the passer tries first.
            _ => PushShare {
                intercept: self
                    .team_play
                    .as_ref()
                    .and_then(|tp| tp.proposed_push_spot())
                    .map(Vec2::to_array),
                ..PushShare::new(0, 0, target.to_array())
            },
        };
        // A point far off the field (an extrapolated intercept, a kick seen from afar) would
        // cost the whole share at every receiver (`off_field`): it is left out instead.
        push.intercept = push.intercept.filter(|p| on_the_wire(*p));
        push.kick = push.kick.filter(|k| on_the_wire(k.from));
        TeamShare {
            t_us: now,
            pose: pose.to_array(),
            vel: self.fusion.velocity().v_mps.to_array(),
            // Kept inside what receivers accept (`Plausible`): a filter's transient (a speed
            // spike at a bounce, a deceleration estimate below zero) must not cost the whole
            // share.
            ball: self
                .ball(now)
                .filter(|b| on_the_wire(b.pos.to_array()))
                .map(|b| BallShare {
                    pos: b.pos.to_array(),
                    vel: b
                        .vel
                        .clamp_norm(0.9 * dynpush_proto::plausible::MAX_SPEED_MPS)
                        .to_array(),
                    pos_sigma_m: b.pos_sigma_m.min(dynpush_proto::plausible::MAX_SIGMA),
                    vel_sigma_mps: b.vel_sigma_mps.min(dynpush_proto::plausible::MAX_SIGMA),
                    decel_mps2: b.decel_mps2.clamp(0.0, 10.0),
                    held: self.fusion.ball_held,
                }),
            role: match (&self.role, &self.team_play) {
                (Role::AttackerMain, _) => RoleTag::AttackerMain,
                (Role::AttackerAssist, _) => RoleTag::AttackerAssist,
                (Role::Team, Some(tp)) => tp.role.map_or(RoleTag::Other, TeamRole::tag),
                _ => RoleTag::Other,
            },
            push,
            obstacles: self.shared_tracks(now),
        }
    }
}
