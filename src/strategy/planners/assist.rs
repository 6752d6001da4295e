//! The attacker assist: joins the push the ball player started; at our restart prepared as a
//! set play it waits where the restart's push would go; else it takes its mu-field's spot ahead
//! of the ball, where a depth pass can find it.

use super::position::position;
use super::{Planners, RoleContext};
use crate::play::PlayOutput;
use crate::strategy::action::TeamAction;
use crate::strategy::TeamRole;

pub fn plan(x: &RoleContext, s: &mut Planners) -> TeamAction {
    if x.ball_free_play() {
        if let Some(d) = s.push.join(x.c) {
            return TeamAction::push(d);
        }
    }
    TeamAction::play(wait_or_position(x, s))
}

fn wait_or_position(x: &RoleContext, s: &mut Planners) -> PlayOutput {
    let c = x.c;
    if let Some(wait) = s
        .push
        .set_play_wait(c, x.spots[1], x.frame, x.read.our_set_play)
    {
        s.target = Some(wait.pos);
        return PlayOutput::goto(wait, c.cfg.robot.v_max_mps, false);
    }
    position(x, TeamRole::AttackerAssist, s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;
    use crate::play::PushState;
    use crate::strategy::action::{PushDirective, TeamMotion};
    use crate::strategy::formation::anchors;
    use crate::strategy::input::fixture::{cfg, input, mate};
    use crate::strategy::situation::read;
    use crate::strategy::TeamFrame;

    #[test]
    fn the_assist_joins_a_push_in_play_and_positions_otherwise() {
        let cfg = cfg();
        let frame = TeamFrame::of(cfg.team);
        let ball = Vec2::new(-2.0, -2.0);
        let mut passer = mate(2, ball, TeamRole::AttackerMain);
        passer.push_state = Some(PushState::Ready);
        let mates = [passer];
        let mut c = input(&cfg, Vec2::new(2.5, 3.0), Some(ball), false, &[], &mates);
        let mut s = Planners::default();
        let plan_for = |c: &crate::strategy::TeamPlayInput, s: &mut Planners| {
            let r = read(c, frame);
            let spots = anchors(frame, &cfg.field, r.situation, ball);
            plan(&RoleContext::new(c, frame, r, spots), s)
        };
        let a = plan_for(&c, &mut s);
        assert_eq!(a.push, Some(PushDirective::Push { attempt: 0 }));
        assert_eq!(a.motion, TeamMotion::ByPush);
        // Play stands (a restart of theirs): no push to join, the assist takes its spot.
        c.play_on = false;
        c.restart = Some(crate::strategy::Restart::given(
            crate::strategy::SetPiece::FreeKick,
            false,
        ));
        let a = plan_for(&c, &mut s);
        assert_eq!(a.push, None);
        assert!(matches!(a.motion, TeamMotion::Play(_)));
        assert!(s.position.is_some());
    }
}
