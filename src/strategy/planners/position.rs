//! A robot without the ball takes its role's spot: the best of its mu-field (report §2.3,
//! `positioning.rs`) around the formation's anchor, planned again every `POSITION_PERIOD_US`
//! (a share period: the picture of the others changes at that rate) or when the role changes,
//! and kept out of the circle the referee keeps clear around the ball.

use super::{Planners, RoleContext};
use crate::clock::Micros;
use crate::geom::{Pose2, Vec2};
use crate::play::PlayOutput;
use crate::strategy::formation::outside;
use crate::strategy::positioning::{position_target, PositionField};
use crate::strategy::TeamRole;

const POSITION_PERIOD_US: Micros = 100_000;

pub fn position(x: &RoleContext, role: TeamRole, s: &mut Planners) -> PlayOutput {
    let c = x.c;
    let slot = TeamRole::FIELD_ORDER
        .iter()
        .position(|r| *r == role)
        .unwrap_or(0);
    let due = s
        .position
        .as_ref()
        .is_none_or(|(r, t, _)| *r != role || c.now >= t + POSITION_PERIOD_US);
    if due {
        let ball = c.ball.map_or(Vec2::ZERO, |b| b.pos);
        let mates: Vec<Vec2> = c.mates.iter().map(|m| m.pos).collect();
        let keep_off = x.read.keep_off_m;
        let pf = PositionField {
            role,
            frame: x.frame,
            field: c.cfg.field,
            ball,
            anchor: if keep_off > 0.0 {
                outside(x.spots[slot], ball, keep_off)
            } else {
                x.spots[slot]
            },
            opponents: c.obstacles,
            mates: &mates,
            ball_radius_m: c.cfg.ball_radius_m,
            keep_off_ball_m: keep_off,
        };
        s.position = Some((role, c.now, position_target(&pf)));
    }
    let target = s
        .position
        .as_ref()
        .map_or(x.spots[slot], |(_, _, p)| p.target);
    s.target = Some(target);
    PlayOutput::goto(
        Pose2 {
            pos: target,
            heading_rad: x.face_ball(target),
        },
        c.cfg.robot.v_max_mps,
        false,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::formation::anchors;
    use crate::strategy::input::fixture::{cfg, input};
    use crate::strategy::situation::read;
    use crate::strategy::TeamFrame;

    #[test]
    fn a_spot_is_planned_at_the_share_rate_and_again_for_a_new_role() {
        let cfg = cfg();
        let frame = TeamFrame::of(cfg.team);
        let ball = Vec2::new(0.0, 2.0);
        let mut c = input(&cfg, Vec2::new(0.0, -4.0), Some(ball), false, &[], &[]);
        let mut s = Planners::default();
        let plan_at = |c: &crate::strategy::TeamPlayInput, role, s: &mut Planners| {
            let r = read(c, frame);
            let spots = anchors(frame, &cfg.field, r.situation, ball);
            position(&RoleContext::new(c, frame, r, spots), role, s);
            s.position
                .as_ref()
                .map(|(r, t, p)| (*r, *t, p.target))
                .unwrap()
        };
        let (_, t0, spot) = plan_at(&c, TeamRole::DefenderMain, &mut s);
        assert_eq!(t0, 0);
        assert_eq!(s.target, Some(spot));
        assert!(
            spot.y < ball.y,
            "a defender stands goal side of the ball: {spot:?}"
        );
        c.now = POSITION_PERIOD_US - 1;
        assert_eq!(plan_at(&c, TeamRole::DefenderMain, &mut s).1, 0);
        assert_eq!(plan_at(&c, TeamRole::AttackerAssist, &mut s).1, c.now);
        c.now += POSITION_PERIOD_US;
        let (_, t, assist) = plan_at(&c, TeamRole::AttackerAssist, &mut s);
        assert_eq!(t, c.now);
        assert!(
            assist.y > ball.y,
            "the assist stands ahead of the ball: {assist:?}"
        );
    }
}
