//! The ball player (`attacker_main`): in play, its skill selector over shoot, pass, dribble and
//! the push (`BallPlay`), the push's chance from the team's push; starting the push hands the
//! tick to the passer. While play stands it gets ready for the restart: at ours behind the ball
//! facing the receiver, at theirs goal side of the ball at the distance.

use super::{Planners, RoleContext};
use crate::geom::{Pose2, Vec2};
use crate::play::PlayOutput;
use crate::strategy::action::{PushDirective, TeamAction};
use crate::strategy::ball_play::BallContext;
use crate::strategy::{Situation, TeamRole};

/// The taker waits this far behind the ball until START (it may not touch it before).
const TAKER_BACK_M: f64 = 0.65;

pub fn plan(x: &RoleContext, s: &mut Planners) -> TeamAction {
    let c = x.c;
    if x.ball_free_play() {
        let must_pass = x.read.restart.is_some_and(|r| r.ours);
        // Our restart is a depth pass's best chance: the opponents stand 3 m off the ball until
        // it moves, where in open play they close the pass lane before the pusher is ready. The
        // push is a pass (the pusher touches the ball before the goal), so the restart's rule
        // holds.
        let chance = s.push.ball_player_chance(c, x.frame, x.read.our_set_play);
        let (out, start_push) = play_ball(x, s, must_pass, x.read.opponent_on_ball, chance);
        if start_push {
            return TeamAction::push(PushDirective::Pass);
        }
        return TeamAction::play(out);
    }
    match restart_pose(x) {
        Some(pose) => {
            s.target = Some(pose.pos);
            TeamAction::play(PlayOutput::goto(pose, c.cfg.robot.v_max_mps * 0.8, false))
        }
        None => TeamAction::halt(),
    }
}

/// One tick of the ball player's skills (the keeper's too, with the ball at its feet): its
/// output, and whether it chose the push. `must_pass`: our restart (MSL: no direct goal from
/// it); `push_chance`: the push's chance from here.
pub fn play_ball(
    x: &RoleContext,
    s: &mut Planners,
    must_pass: bool,
    opponent_on_ball: bool,
    push_chance: f64,
) -> (PlayOutput, bool) {
    let c = x.c;
    let keeper = c.cfg.play.team.keeper_id;
    let receivers: Vec<(u8, Vec2)> = c
        .mates
        .iter()
        .filter(|m| Some(m.id) != keeper)
        .map(|m| (m.id, m.pos))
        .collect();
    let bc = BallContext {
        now: c.now,
        cfg: c.cfg,
        params: &c.cfg.play.team,
        pose: c.pose,
        vel: c.vel,
        ball: c.ball,
        held: c.held,
        obstacles: c.obstacles,
        receivers: &receivers,
        attack_goal: x.attack_goal,
        own_goal: x.own_goal,
        opponent_on_ball,
        push_chance: &|| push_chance,
        must_pass,
    };
    let d = s.ball_play.tick(&bc);
    s.target = Some(match d.out.motion {
        crate::play::Motion::Goto { target, .. } => target.pos,
        _ => c.pose.pos,
    });
    (d.out, d.start_push)
}

/// Where the ball player waits for a restart to start; `None` without a ball to wait at.
fn restart_pose(x: &RoleContext) -> Option<Pose2> {
    let c = x.c;
    let b = c.ball_pos()?;
    Some(match x.read.situation {
        Situation::OurRestart(_) => {
            let receiver = c
                .mate_in(TeamRole::AttackerAssist)
                .map_or(x.spots[1], |m| m.pos);
            let dir = (receiver - b).normalized().unwrap_or(Vec2::new(0.0, 1.0));
            Pose2 {
                pos: b - dir * (c.cfg.robot.face_distance_m + TAKER_BACK_M),
                heading_rad: dir.angle(),
            }
        }
        _ => {
            let away = (x.own_goal - b)
                .normalized()
                .unwrap_or(Vec2::new(0.0, -1.0));
            let pos = b + away * x.read.keep_off_m.max(1.3);
            Pose2 {
                pos,
                heading_rad: x.face_ball(pos),
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::action::TeamMotion;
    use crate::strategy::formation::anchors;
    use crate::strategy::input::fixture::{cfg, input, mate};
    use crate::strategy::situation::read;
    use crate::strategy::{Restart, SetPiece, TeamFrame};

    fn goal_pose(a: TeamAction) -> Pose2 {
        match a.motion {
            TeamMotion::Play(PlayOutput {
                motion: crate::play::Motion::Goto { target, .. },
                ..
            }) => target,
            m => panic!("not a goto: {m:?}"),
        }
    }

    #[test]
    fn before_a_restart_the_taker_waits_behind_the_ball_and_the_others_keep_off() {
        let cfg = cfg();
        let frame = TeamFrame::of(cfg.team);
        let ball = Vec2::new(5.75, 0.0);
        let receiver = Vec2::new(3.75, 1.2);
        let mates = [mate(5, receiver, TeamRole::AttackerAssist)];
        let mut c = input(&cfg, Vec2::new(4.0, -2.0), Some(ball), false, &[], &mates);
        c.play_on = false;
        let mut s = Planners::default();
        let plan_for = |c: &crate::strategy::TeamPlayInput, s: &mut Planners| {
            let r = read(c, frame);
            let spots = anchors(frame, &cfg.field, r.situation, ball);
            plan(&RoleContext::new(c, frame, r, spots), s)
        };
        c.restart = Some(Restart::given(SetPiece::ThrowIn, true));
        let ours = goal_pose(plan_for(&c, &mut s));
        let to_receiver = (receiver - ball).normalized().unwrap();
        assert!(
            (ours.pos - (ball - to_receiver * (cfg.robot.face_distance_m + TAKER_BACK_M))).norm()
                < 1e-9
        );
        assert!((ours.heading_rad - to_receiver.angle()).abs() < 1e-9);
        c.restart = Some(Restart::given(SetPiece::ThrowIn, false));
        let theirs = goal_pose(plan_for(&c, &mut s));
        assert!((theirs.pos.distance(ball) - 3.3).abs() < 1e-9, "{theirs:?}");
        assert!(theirs.pos.y < ball.y, "goal side of the ball");
        // No ball seen: nothing to get ready for.
        c.ball = None;
        assert_eq!(plan_for(&c, &mut s).motion, TeamMotion::Halt);
    }
}
