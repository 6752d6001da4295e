//! A team's base station as a pure core: what it makes of each RefBox message (ours or theirs by
//! `targetTeam`, the robot a REPAIR sends out) and the worldstate it sends back from the team's
//! merged worldmodel. `dynpush basestation` is the TCP and zenoh shell around it.

use dynpush_proto::refbox::{
    Command, Message, RefereeFrame, Worldstate, WsBall, WsObstacle, WsRobot,
};
use dynpush_proto::team::{RoleTag, TeamShare};
use dynpush_proto::RobotId;
use std::collections::BTreeMap;

use crate::clock::Micros;
use crate::strategy::{RejoinWatch, RoleAgreement};
use crate::team::{OwnPicture, TeamWorld, TeamWorldView};

#[derive(Debug, Clone, Default)]
pub struct BaseStation {
    /// Our `targetTeam`, from the RefBox's WELCOME (`None` before it).
    target: Option<String>,
    /// The team's shares, merged (docs/src/architecture/worldmodel.md).
    pub team: TeamWorld,
    /// Whether the team agrees on its ball player, as heard on the team channel.
    pub agreement: RoleAgreement,
    /// Robots that came back (a restarted daemon) and how soon the team agreed again.
    pub rejoins: RejoinWatch,
    /// The referee lets play go on (its last command was START).
    play_on: bool,
    /// The last frame that set every robot's mode (`sets_mode`): what a robot that starts in
    /// the middle of a game is told, so it plays on at once instead of standing until the
    /// referee's next command.
    current: Option<RefereeFrame>,
    /// Robots the referee sent off (REPAIR until REPAIR_END, SUBSTITUTION until RESET), with
    /// the frame that did: a robot restarted while off is told that, not the game's mode, so
    /// it does not drive back on before its time.
    off: BTreeMap<RobotId, RefereeFrame>,
}

/// Whether a frame sets the mode of every robot it reaches, whatever that robot was doing:
/// decided by the robots' own rule (`RefereeMode::after`) from play and from a stand, for a
/// robot the frame does not name. START, STOP, the set pieces, a dropped ball and PARK do;
/// GOAL, the cards, a REPAIR or SUBSTITUTION (one robot's business, long over for a robot
/// that starts later) do not.
pub fn sets_mode(frame: &RefereeFrame) -> bool {
    use crate::brain::RefereeMode;
    // A robot id no frame names: the RefBox numbers robots from 1.
    const NOBODY: RobotId = 0;
    let after = |m: RefereeMode| m.after(frame.command, frame.for_us, None, NOBODY);
    after(RefereeMode::Play) != RefereeMode::Play || after(RefereeMode::Stand) != RefereeMode::Stand
}

impl BaseStation {
    /// A new RefBox link: the next WELCOME names us again.
    pub fn reconnected(&mut self) {
        self.target = None;
    }

    pub fn target(&self) -> Option<&str> {
        self.target.as_deref()
    }

    /// What the robots are told of a RefBox message (`None`: nothing, e.g. WELCOME).
    pub fn on_message(&mut self, msg: &Message, now: Micros) -> Option<RefereeFrame> {
        if msg.command == Command::Welcome {
            self.target = Some(msg.target_team.clone());
            return None;
        }
        let for_us = msg.target_team.is_empty() || Some(&msg.target_team) == self.target.as_ref();
        match msg.command {
            Command::Start => self.play_on = true,
            Command::Stop
            | Command::HalfTime
            | Command::EndGame
            | Command::GameOver
            | Command::Reset
            | Command::Park => self.play_on = false,
            _ => {}
        }
        let robot_id = match (msg.command, msg.robot_id, for_us) {
            // REPAIR names no robot on the wire: the team sends out one of its own.
            (Command::Repair, None, true) => repair_pick(&self.team, now),
            (_, id, _) => id,
        };
        let frame = RefereeFrame {
            command: msg.command,
            for_us,
            robot_id,
        };
        if sets_mode(&frame) {
            self.current = Some(frame.clone());
        }
        self.follow_off(&frame);
        Some(frame)
    }

    /// Which robots are off, by the robots' own rule (`RefereeMode::after`) played for each
    /// robot a frame names and for each already off.
    fn follow_off(&mut self, frame: &RefereeFrame) {
        use crate::brain::RefereeMode;
        let off_mode = |f: &RefereeFrame, me: RobotId| {
            // The mode the robot is in after the frame that sent it off (from play).
            RefereeMode::Play.after(f.command, f.for_us, f.robot_id, me)
        };
        // Still off while this frame leaves it in the mode it was sent off to.
        self.off.retain(|&me, sent| {
            let off = off_mode(sent, me);
            off.after(frame.command, frame.for_us, frame.robot_id, me) == off
        });
        if let Some(me) = frame.robot_id {
            if matches!(
                off_mode(frame, me),
                RefereeMode::Repair | RefereeMode::LeaveField
            ) {
                self.off.insert(me, frame.clone());
            }
        }
    }

    /// What a robot starting now must be told to be in the referee's current mode (`None`:
    /// nothing has set one yet, and a robot waits for the first START).
    pub fn current(&self) -> Option<&RefereeFrame> {
        self.current.as_ref()
    }

    /// What robot `me` must be told as it starts: the frame that sent it off if the referee
    /// has it off the field, else the game's mode (`current`).
    pub fn current_for(&self, me: RobotId) -> Option<&RefereeFrame> {
        self.off.get(&me).or(self.current.as_ref())
    }

    /// A teammate's share (sequence number `seq`) arrived at `now`.
    pub fn hear(&mut self, robot: RobotId, seq: u32, share: &TeamShare, now: Micros) {
        self.team.hear(robot, share, now);
        self.rejoins.heard(robot, seq, now);
    }

    /// One look at the team's claims, `dt_s` after the last (only team players count: robots
    /// whose shares carry one of the five roles). Sampled at the worldstate rate; a share is up
    /// to a period old, so a handover shows as a sample or two.
    pub fn sample_roles(&mut self, now: Micros, dt_s: f64) {
        let claims: Vec<(RobotId, RoleTag)> = self
            .team
            .fresh_mates(now)
            .map(|(id, s, _)| (id, s.role))
            .collect();
        self.rejoins.look(now, &claims);
        let roles: Vec<RoleTag> = claims.iter().map(|(_, r)| *r).collect();
        if !self.play_on || roles.iter().all(|r| *r == RoleTag::Other) {
            self.agreement.pause();
            return;
        }
        let ball_players = roles
            .iter()
            .filter(|r| **r == RoleTag::AttackerMain)
            .count();
        self.agreement.sample(ball_players, true, dt_s);
    }

    /// The MSL worldstate of the team now.
    pub fn worldstate(&self, team_name: &str, now: Micros) -> Worldstate {
        let shares: Vec<(RobotId, &TeamShare)> = self
            .team
            .fresh_mates(now)
            .map(|(id, s, _)| (id, s))
            .collect();
        worldstate(
            team_name,
            &self.team.view(&OwnPicture::default(), now),
            &shares,
        )
    }
}

/// Which robot goes out for a REPAIR: the highest shirt number not in the push play, else the
/// highest; only robots heard lately count.
pub fn repair_pick(team: &TeamWorld, now: Micros) -> Option<RobotId> {
    let mates: Vec<(RobotId, RoleTag)> = team
        .fresh_mates(now)
        .map(|(id, s, _)| (id, s.role))
        .collect();
    mates
        .iter()
        .rev()
        .find(|(_, role)| *role == RoleTag::Other)
        .or_else(|| mates.last())
        .map(|(id, _)| *id)
}

/// The MSL worldstate (`MSLWMD-schema.json`) of a team from its merged worldmodel.
pub fn worldstate(
    team_name: &str,
    view: &TeamWorldView,
    shares: &[(RobotId, &TeamShare)],
) -> Worldstate {
    let robots = shares
        .iter()
        .map(|(id, s)| WsRobot {
            id: *id,
            pose: s.pose,
            target_pose: s.push.intercept.map_or(s.pose, |p| [p[0], p[1], s.pose[2]]),
            velocity: [s.vel[0], s.vel[1], 0.0],
            intention: format!("{:?}", s.role),
            battery_level: 100.0,
            ball_engaged: u8::from(s.ball.as_ref().is_some_and(|b| b.held)),
        })
        .collect();
    let balls = view
        .ball
        .iter()
        .map(|b| WsBall {
            position: [b.pos.x, b.pos.y, 0.0],
            velocity: [b.vel.x, b.vel.y, 0.0],
            confidence: confidence(b.pos_sigma_m),
        })
        .collect();
    let obstacles = view
        .obstacles
        .iter()
        .map(|o| WsObstacle {
            position: o.pos.to_array(),
            velocity: o.vel.to_array(),
            radius: o.radius_m,
            confidence: confidence(o.pos_sigma_m),
        })
        .collect();
    Worldstate {
        kind: "worldstate".into(),
        team_name: team_name.to_string(),
        intention: "dynamic push".into(),
        robots,
        balls,
        obstacles,
        age_ms: view.mates.iter().map(|m| m.age_ms).fold(0.0, f64::max),
    }
}

/// The schema's `confidence` in [0, 1] from a position σ: 1 for an exact estimate, ½ at 10 cm.
fn confidence(pos_sigma_m: f64) -> f64 {
    (1.0 / (1.0 + 10.0 * pos_sigma_m)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynpush_proto::team::PushShare;

    fn share(role: RoleTag) -> TeamShare {
        TeamShare {
            t_us: 0,
            pose: [0.0; 3],
            vel: [0.0; 2],
            ball: None,
            role,
            push: PushShare::new(0, 0, [0.0, 9.0]),
            obstacles: Vec::new(),
        }
    }

    fn msg(command: Command, target: &str, robot_id: Option<u8>) -> Message {
        Message {
            command,
            target_team: target.into(),
            robot_id,
        }
    }

    #[test]
    fn a_robot_starting_late_is_told_the_last_frame_that_set_the_mode() {
        let mut b = BaseStation::default();
        b.on_message(&msg(Command::Welcome, "T", None), 0);
        assert_eq!(b.current(), None, "nothing said yet: wait for START");
        b.on_message(&msg(Command::Kickoff, "T", None), 0);
        b.on_message(&msg(Command::Start, "", None), 0);
        assert_eq!(b.current().map(|f| f.command), Some(Command::Start));
        // One robot's business and the score change nobody's mode.
        b.on_message(&msg(Command::Repair, "T", Some(3)), 0);
        b.on_message(&msg(Command::YellowCard, "T", Some(2)), 0);
        assert_eq!(b.current().map(|f| f.command), Some(Command::Start));
        b.on_message(&msg(Command::Stop, "", None), 0);
        b.on_message(&msg(Command::Goal, "T", None), 0);
        let theirs = b.on_message(&msg(Command::Kickoff, "U", None), 0).unwrap();
        assert_eq!(b.current(), Some(&theirs));
        assert!(!b.current().unwrap().for_us);
        b.on_message(&msg(Command::Park, "", None), 0);
        assert_eq!(b.current().map(|f| f.command), Some(Command::Park));
    }

    #[test]
    fn a_robot_the_referee_sent_off_is_told_so_until_it_may_come_back() {
        let mut b = BaseStation::default();
        b.on_message(&msg(Command::Welcome, "T", None), 0);
        b.on_message(&msg(Command::Start, "", None), 0);
        b.on_message(&msg(Command::Repair, "T", Some(3)), 0);
        b.on_message(&msg(Command::Substitution, "T", Some(4)), 0);
        // The other team's REPAIR of its own robot 2 is not ours.
        b.on_message(&msg(Command::Repair, "U", Some(2)), 0);
        b.on_message(&msg(Command::Stop, "", None), 0);
        b.on_message(&msg(Command::Start, "", None), 0);
        let told = |b: &BaseStation, me| b.current_for(me).map(|f| f.command);
        assert_eq!(told(&b, 1), Some(Command::Start));
        assert_eq!(told(&b, 2), Some(Command::Start));
        assert_eq!(told(&b, 3), Some(Command::Repair), "in repair: stays off");
        assert_eq!(told(&b, 4), Some(Command::Substitution));
        // REPAIR_END lets the repaired robot back; the substituted one stays off until RESET.
        b.on_message(&msg(Command::RepairEnd, "T", None), 0);
        assert_eq!(told(&b, 3), Some(Command::Start));
        assert_eq!(told(&b, 4), Some(Command::Substitution));
        b.on_message(&msg(Command::Reset, "", None), 0);
        assert_eq!(told(&b, 4), Some(Command::Reset));
    }

    #[test]
    fn welcome_names_us_and_target_team_tells_ours_from_theirs() {
        let mut b = BaseStation::default();
        assert_eq!(
            b.on_message(&msg(Command::Welcome, "224.16.32.127", None), 0),
            None
        );
        assert_eq!(b.target(), Some("224.16.32.127"));
        let ours = b
            .on_message(&msg(Command::Kickoff, "224.16.32.127", None), 0)
            .unwrap();
        assert!(ours.for_us);
        let theirs = b
            .on_message(&msg(Command::Kickoff, "224.16.32.127:1", None), 0)
            .unwrap();
        assert!(!theirs.for_us);
        let both = b.on_message(&msg(Command::Start, "", None), 0).unwrap();
        assert!(both.for_us);
        b.reconnected();
        assert_eq!(b.target(), None);
        assert!(
            !b.on_message(&msg(Command::Kickoff, "224.16.32.127", None), 0)
                .unwrap()
                .for_us
        );
    }

    #[test]
    fn repair_sends_out_the_highest_robot_outside_the_push_play() {
        let mut b = BaseStation::default();
        b.on_message(&msg(Command::Welcome, "T", None), 0);
        assert_eq!(
            b.on_message(&msg(Command::Repair, "T", None), 0)
                .unwrap()
                .robot_id,
            None
        );
        b.team.hear(2, &share(RoleTag::AttackerMain), 0);
        b.team.hear(3, &share(RoleTag::AttackerAssist), 0);
        assert_eq!(
            b.on_message(&msg(Command::Repair, "T", None), 0)
                .unwrap()
                .robot_id,
            Some(3)
        );
        b.team.hear(1, &share(RoleTag::Other), 0);
        b.team.hear(4, &share(RoleTag::Other), 0);
        assert_eq!(
            b.on_message(&msg(Command::Repair, "T", None), 0)
                .unwrap()
                .robot_id,
            Some(4)
        );
        // Theirs: no pick of ours; a robot named on the wire is kept.
        assert_eq!(
            b.on_message(&msg(Command::Repair, "U", None), 0)
                .unwrap()
                .robot_id,
            None
        );
        assert_eq!(
            b.on_message(&msg(Command::Substitution, "T", Some(5)), 0)
                .unwrap()
                .robot_id,
            Some(5)
        );
        // Robots not heard for long do not count.
        assert_eq!(repair_pick(&b.team, 10_000_000), None);
    }

    #[test]
    fn the_worldstate_lists_the_fresh_robots() {
        let mut b = BaseStation::default();
        b.team.hear(2, &share(RoleTag::AttackerMain), 0);
        let mut seeing = share(RoleTag::Other);
        seeing.pose = [-3.0, 0.0, 0.0];
        seeing.obstacles = vec![dynpush_proto::team::ObstacleShare::new(
            [1.0, 1.0],
            [0.5, 0.0],
            0.1,
            0.25,
            0.0,
        )];
        b.team.hear(3, &seeing, 0);
        let ws = b.worldstate("dynpush", 1_000);
        assert_eq!(ws.robots.len(), 2);
        assert_eq!(ws.robots[0].id, 2);
        // The merged obstacles, predicted to now on their velocity.
        assert_eq!(ws.obstacles.len(), 1, "{:?}", ws.obstacles);
        assert!((ws.obstacles[0].position[0] - 1.0005).abs() < 1e-9);
        assert!((ws.obstacles[0].confidence - 0.5).abs() < 0.01);
        assert!(b.worldstate("dynpush", 10_000_000).robots.is_empty());
    }

    #[test]
    fn the_team_channel_shows_when_the_team_disagrees_on_its_ball_player() {
        let mut b = BaseStation::default();
        b.team.hear(2, &share(RoleTag::AttackerMain), 0);
        b.team.hear(3, &share(RoleTag::DefenderMain), 0);
        // Before START nothing counts.
        b.sample_roles(0, 0.1);
        assert_eq!(b.agreement.play_s, 0.0);
        b.on_message(&msg(Command::Start, "", None), 0);
        b.sample_roles(0, 0.1);
        assert_eq!(b.agreement.conflicts, 0);
        // Robot 3 claims the ball too: one conflict, however long it lasts.
        b.team.hear(3, &share(RoleTag::AttackerMain), 0);
        b.sample_roles(0, 0.1);
        b.sample_roles(0, 0.1);
        assert_eq!(b.agreement.conflicts, 1);
        assert!((b.agreement.double_ball_player_s - 0.2).abs() < 1e-9);
        // Settled, then nobody: a second one.
        b.team.hear(3, &share(RoleTag::DefenderMain), 0);
        b.sample_roles(0, 0.1);
        assert_eq!(b.agreement.conflicts, 1);
        b.team.hear(2, &share(RoleTag::DefenderAssist), 0);
        b.team.hear(3, &share(RoleTag::AttackerAssist), 0);
        b.sample_roles(0, 0.1);
        assert_eq!(b.agreement.conflicts, 2);
        assert!((b.agreement.no_ball_player_s - 0.1).abs() < 1e-9);
        assert!((b.agreement.play_s - 0.5).abs() < 1e-9);
    }
}
