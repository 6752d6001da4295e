//! The team play's third stage: the team's roles, assigned by this robot from its own picture
//! every `ASSIGN_PERIOD_US` (`role_assignment.rs` says how), and the role it plays itself.

use dynpush_proto::RobotId;

use super::formation::Anchors;
use super::role_assignment::{Member, RoleAssigner};
use super::{TeamPlayInput, TeamRole};
use crate::clock::Micros;
use crate::motion::MotionLimits;
use crate::play::PushState;

/// The roles are assigned again this often: the picture of the others changes at the share
/// rate, and a ball player must not change with every frame of its ball.
pub const ASSIGN_PERIOD_US: Micros = 20_000;

#[derive(Debug, Clone, Default)]
pub struct Assignment {
    assigner: RoleAssigner,
    next_us: Micros,
}

impl Assignment {
    /// The team's roles as this robot assigned them last.
    pub fn current(&self) -> &[(RobotId, TeamRole)] {
        self.assigner.current()
    }

    /// The role this robot plays after this tick: assigned again when due (or when it has no
    /// role yet, `playing` being the one it plays now), else kept.
    pub fn tick(
        &mut self,
        c: &TeamPlayInput,
        spots: &Anchors,
        playing: Option<TeamRole>,
    ) -> Option<TeamRole> {
        if c.now < self.next_us && playing.is_some() {
            return playing;
        }
        self.next_us = c.now + ASSIGN_PERIOD_US;
        let members = members(c, playing);
        let lim = MotionLimits::from_robot(&c.cfg.robot);
        // A ball an opponent holds is pressed by the nearest robot: its path is its spot.
        self.assigner.assign(
            c.cfg.id,
            &members,
            c.cfg.play.team.keeper_id,
            c.ball.as_ref(),
            spots,
            &lim,
        );
        self.assigner.role_of(c.cfg.id)
    }
}

/// The team as this robot sees it: the teammates it hears and itself, each with the role it
/// claims and the side of an agreed push it is playing (kept until the push ends).
pub fn members(c: &TeamPlayInput, playing: Option<TeamRole>) -> Vec<Member> {
    let mut members: Vec<Member> = c
        .mates
        .iter()
        .map(|m| Member {
            id: m.id,
            pos: m.pos,
            vel: m.vel,
            holds_ball: m.holds_ball,
            pushing_as: m
                .push_state
                .filter(|s| (PushState::Ready..=PushState::Push).contains(s))
                .and(m.role)
                .filter(|r| matches!(r, TeamRole::AttackerMain | TeamRole::AttackerAssist)),
            claims: m.role,
        })
        .collect();
    members.push(Member {
        id: c.cfg.id,
        pos: c.pose.pos,
        vel: c.vel.v_mps,
        holds_ball: c.held,
        pushing_as: c.pushing,
        claims: playing,
    });
    members
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;
    use crate::strategy::input::fixture::{cfg, input, mate};

    #[test]
    fn a_mate_in_an_agreed_push_keeps_its_side_and_roles_are_assigned_at_their_rate() {
        let cfg = cfg();
        let mut passer = mate(2, Vec2::new(-2.0, -2.0), TeamRole::AttackerMain);
        passer.push_state = Some(PushState::DriveToPosition);
        let mut defender = mate(3, Vec2::new(0.0, -5.0), TeamRole::DefenderMain);
        // A defender's push state says nothing (it plays no side).
        defender.push_state = Some(PushState::Ready);
        let mates = [passer, defender];
        let ball = Some(Vec2::new(-2.0, -1.7));
        let mut c = input(&cfg, Vec2::new(3.0, 3.0), ball, false, &[], &mates);
        let m = members(&c, None);
        assert_eq!(m.len(), 3);
        assert_eq!(m[0].pushing_as, Some(TeamRole::AttackerMain));
        assert_eq!(m[1].pushing_as, None);
        assert_eq!(m[2].id, cfg.id);
        let spots = [
            Vec2::new(0.0, -5.0),
            Vec2::new(3.0, 3.0),
            Vec2::new(-3.0, -3.0),
        ];
        let mut a = Assignment::default();
        let first = a.tick(&c, &spots, None);
        assert!(first.is_some());
        assert_ne!(
            first,
            Some(TeamRole::AttackerMain),
            "the pusher's partner keeps the ball"
        );
        // Within the period the role stands whatever this robot now claims.
        c.now = ASSIGN_PERIOD_US - 1;
        assert_eq!(
            a.tick(&c, &spots, Some(TeamRole::Keeper)),
            Some(TeamRole::Keeper)
        );
        c.now = ASSIGN_PERIOD_US;
        assert_eq!(a.tick(&c, &spots, first), first);
    }
}
