//! The MSL game states (docs/src/architecture/referee.md): PREGAME → stopped/running per part → HALFTIME → … → ENDGAME.
//! A set piece is followed by START; STOP cancels it. Cards and repairs given by the referee are
//! held back and sent at the next state change (the official RefBox shows them at once but the
//! teams act on them when play stops or restarts); a repaired robot's REPAIR_END comes after
//! 20 s of *play* (`repairPenalty_ms` of the official config).

use dynpush_proto::refbox::Command;
use dynpush_proto::Team;
use serde::Serialize;

pub const REPAIR_PENALTY_MS: u64 = 20_000;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Part {
    FirstHalf,
    SecondHalf,
    FirstOvertime,
    SecondOvertime,
    Penalties,
}

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub enum Phase {
    PreGame,
    Stopped,
    /// A set piece was given; play starts on START.
    SetPiece {
        kind: Command,
        team: Option<Team>,
    },
    Running,
    /// Between parts; `part` says which one ended.
    HalfTime,
    EndGame,
}

#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct GameState {
    pub phase: Phase,
    pub part: Part,
    /// Goals of A and B.
    pub score: [u32; 2],
    /// Cards and repairs waiting for the next state change.
    pub pending: Vec<Out>,
    /// Robots out for repair and the play time they have served.
    pub repairs: Vec<(Team, u8, u64)>,
}

impl Default for GameState {
    fn default() -> Self {
        GameState {
            phase: Phase::PreGame,
            part: Part::FirstHalf,
            score: [0, 0],
            pending: Vec::new(),
            repairs: Vec::new(),
        }
    }
}

impl GameState {
    /// The phase as the official RefBox's event log names it: `Pre-Game`, `1st Half`,
    /// `1st Half - STOP`, `Halftime`, `Overtime - 2nd Half`, `Penalties/STOP`, `End Game`, …
    pub fn log_phase(&self) -> String {
        let part = match self.part {
            Part::FirstHalf => "1st Half",
            Part::SecondHalf => "2nd Half",
            Part::FirstOvertime => "Overtime - 1st Half",
            Part::SecondOvertime => "Overtime - 2nd Half",
            Part::Penalties => "Penalties",
        };
        match self.phase {
            Phase::PreGame => "Pre-Game".into(),
            Phase::Running => part.into(),
            Phase::Stopped | Phase::SetPiece { .. } if self.part == Part::Penalties => {
                "Penalties/STOP".into()
            }
            Phase::Stopped | Phase::SetPiece { .. } => format!("{part} - STOP"),
            Phase::HalfTime => match self.part {
                Part::FirstHalf => "Halftime",
                Part::SecondHalf => "Pre-Overtime",
                Part::FirstOvertime => "Overtime - Halftime",
                Part::SecondOvertime | Part::Penalties => "Pre-Penalties",
            }
            .into(),
            Phase::EndGame => "End Game".into(),
        }
    }
}

/// What happens to the game: a referee's command (with the team and robot it names), or play
/// time passing.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    Command {
        command: Command,
        team: Option<Team>,
        robot: Option<u8>,
    },
    Tick {
        dt_ms: u64,
    },
}

impl Change {
    pub fn cmd(command: Command) -> Change {
        Change::Command {
            command,
            team: None,
            robot: None,
        }
    }

    pub fn team(command: Command, team: Team) -> Change {
        Change::Command {
            command,
            team: Some(team),
            robot: None,
        }
    }

    pub fn robot(command: Command, team: Team, robot: u8) -> Change {
        Change::Command {
            command,
            team: Some(team),
            robot: Some(robot),
        }
    }
}

/// A command to send: to both teams (`target: None`) or one.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Out {
    pub command: Command,
    pub target: Option<Team>,
    pub robot: Option<u8>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{command:?} is not allowed now ({reason})")]
pub struct Rejected {
    pub command: Command,
    pub reason: &'static str,
}

fn out(command: Command, target: Option<Team>, robot: Option<u8>) -> Out {
    Out {
        command,
        target,
        robot,
    }
}

fn team_index(t: Team) -> usize {
    match t {
        Team::A => 0,
        Team::B => 1,
    }
}

/// The game after `change`, and the commands it sends. A change that is not allowed leaves the
/// state as it was and says why.
pub fn apply(s: &GameState, change: &Change) -> Result<(GameState, Vec<Out>), Rejected> {
    use Command::*;
    let mut n = s.clone();
    let (command, team, robot) = match *change {
        Change::Tick { dt_ms } => {
            let mut sent = Vec::new();
            if s.phase == Phase::Running {
                for r in &mut n.repairs {
                    r.2 += dt_ms;
                }
                for &(t, id, served) in &n.repairs {
                    if served >= REPAIR_PENALTY_MS {
                        sent.push(out(RepairEnd, Some(t), Some(id)));
                    }
                }
                n.repairs.retain(|r| r.2 < REPAIR_PENALTY_MS);
            }
            return Ok((n, sent));
        }
        Change::Command {
            command,
            team,
            robot,
        } => (command, team, robot),
    };
    let reject = |reason| Rejected { command, reason };
    let need_team = || team.ok_or(reject("needs a team"));
    let need_robot = || robot.ok_or(reject("needs a robot id"));
    let stopped = s.phase == Phase::Stopped;
    let mut sent = vec![out(command, None, None)];
    match command {
        Welcome => return Err(reject("WELCOME is sent on connection, not by the referee")),
        Reset => {
            return Ok((GameState::default(), sent));
        }
        FirstHalf if s.phase == Phase::PreGame => {
            n.phase = Phase::Stopped;
            n.part = Part::FirstHalf;
        }
        SecondHalf if s.phase == Phase::HalfTime && s.part == Part::FirstHalf => {
            n.phase = Phase::Stopped;
            n.part = Part::SecondHalf;
        }
        FirstHalfOvertime
            if (stopped || s.phase == Phase::HalfTime) && s.part == Part::SecondHalf =>
        {
            n.phase = Phase::Stopped;
            n.part = Part::FirstOvertime;
        }
        SecondHalfOvertime if s.phase == Phase::HalfTime && s.part == Part::FirstOvertime => {
            n.phase = Phase::Stopped;
            n.part = Part::SecondOvertime;
        }
        HalfTime
            if stopped
                && matches!(
                    s.part,
                    Part::FirstHalf | Part::SecondHalf | Part::FirstOvertime
                ) =>
        {
            n.phase = Phase::HalfTime;
        }
        EndGame | GameOver if stopped || s.phase == Phase::HalfTime => {
            n.phase = Phase::EndGame;
        }
        Kickoff | Freekick | Goalkick | Throwin | Corner | Penalty
            if stopped || (command == Penalty && s.phase == Phase::HalfTime) =>
        {
            let t = need_team()?;
            if command == Penalty && (s.part == Part::SecondOvertime || s.phase == Phase::HalfTime)
            {
                // Penalties after the overtime (or straight after regular time).
                n.part = Part::Penalties;
            }
            n.phase = Phase::SetPiece {
                kind: command,
                team: Some(t),
            };
            sent = vec![out(command, Some(t), None)];
        }
        DropBall if stopped => {
            n.phase = Phase::SetPiece {
                kind: command,
                team: None,
            };
        }
        Start if stopped || matches!(s.phase, Phase::SetPiece { .. }) => {
            n.phase = Phase::Running;
        }
        Stop if matches!(s.phase, Phase::Running | Phase::SetPiece { .. }) => {
            n.phase = Phase::Stopped;
        }
        Goal if stopped => {
            let t = need_team()?;
            n.score[team_index(t)] += 1;
            sent = vec![out(command, Some(t), None)];
        }
        Subgoal if stopped => {
            let t = need_team()?;
            let g = &mut n.score[team_index(t)];
            if *g == 0 {
                return Err(reject("that team has no goal to take back"));
            }
            *g -= 1;
            sent = vec![out(command, Some(t), None)];
        }
        YellowCard | RedCard | DoubleYellow | Repair
            if !matches!(s.phase, Phase::PreGame | Phase::EndGame) =>
        {
            let t = need_team()?;
            n.pending.push(out(command, Some(t), Some(need_robot()?)));
            return Ok((n, Vec::new()));
        }
        RepairEnd => {
            let (t, id) = (need_team()?, need_robot()?);
            let before = n.repairs.len();
            n.repairs.retain(|r| (r.0, r.1) != (t, id));
            if n.repairs.len() == before {
                return Err(reject("that robot is not out for repair"));
            }
            sent = vec![out(command, Some(t), Some(id))];
        }
        Park if s.phase != Phase::Running => {}
        Substitution | IsAlive => {
            sent = vec![out(command, Some(need_team()?), Some(need_robot()?))];
        }
        _ => return Err(reject("not in this game state")),
    }
    if n.phase != s.phase || n.part != s.part {
        for p in std::mem::take(&mut n.pending) {
            if p.command == Repair {
                if let (Some(t), Some(id)) = (p.target, p.robot) {
                    n.repairs.push((t, id, 0));
                }
            }
            sent.push(p);
        }
    }
    Ok((n, sent))
}

#[cfg(test)]
mod tests {
    use super::*;
    use Command::*;

    fn at(phase: Phase, part: Part) -> GameState {
        GameState {
            phase,
            part,
            ..GameState::default()
        }
    }

    fn o(c: Command, t: Option<Team>, r: Option<u8>) -> Out {
        out(c, t, r)
    }

    const A: Option<Team> = Some(Team::A);
    const B: Option<Team> = Some(Team::B);

    #[test]
    fn every_command_in_a_table() {
        use Part::*;
        use Phase::*;
        let sp = |kind, team| SetPiece { kind, team };
        let rows: Vec<(GameState, Change, Phase, Part, Vec<Out>)> = vec![
            (
                at(PreGame, FirstHalf),
                Change::cmd(Command::FirstHalf),
                Stopped,
                FirstHalf,
                vec![o(Command::FirstHalf, None, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::team(Kickoff, Team::A),
                sp(Kickoff, A),
                FirstHalf,
                vec![o(Kickoff, A, None)],
            ),
            (
                at(sp(Kickoff, A), FirstHalf),
                Change::cmd(Start),
                Running,
                FirstHalf,
                vec![o(Start, None, None)],
            ),
            (
                at(sp(Kickoff, A), FirstHalf),
                Change::cmd(Stop),
                Stopped,
                FirstHalf,
                vec![o(Stop, None, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::cmd(Start),
                Running,
                FirstHalf,
                vec![o(Start, None, None)],
            ),
            (
                at(Running, FirstHalf),
                Change::cmd(Stop),
                Stopped,
                FirstHalf,
                vec![o(Stop, None, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::team(Freekick, Team::B),
                sp(Freekick, B),
                FirstHalf,
                vec![o(Freekick, B, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::team(Goalkick, Team::A),
                sp(Goalkick, A),
                FirstHalf,
                vec![o(Goalkick, A, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::team(Throwin, Team::B),
                sp(Throwin, B),
                FirstHalf,
                vec![o(Throwin, B, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::team(Corner, Team::A),
                sp(Corner, A),
                FirstHalf,
                vec![o(Corner, A, None)],
            ),
            (
                at(Stopped, SecondHalf),
                Change::team(Penalty, Team::B),
                sp(Penalty, B),
                SecondHalf,
                vec![o(Penalty, B, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::cmd(DropBall),
                sp(DropBall, None),
                FirstHalf,
                vec![o(DropBall, None, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::cmd(Command::HalfTime),
                HalfTime,
                FirstHalf,
                vec![o(Command::HalfTime, None, None)],
            ),
            (
                at(HalfTime, FirstHalf),
                Change::cmd(Command::SecondHalf),
                Stopped,
                SecondHalf,
                vec![o(Command::SecondHalf, None, None)],
            ),
            (
                at(Stopped, SecondHalf),
                Change::cmd(FirstHalfOvertime),
                Stopped,
                FirstOvertime,
                vec![o(FirstHalfOvertime, None, None)],
            ),
            (
                at(HalfTime, FirstOvertime),
                Change::cmd(SecondHalfOvertime),
                Stopped,
                SecondOvertime,
                vec![o(SecondHalfOvertime, None, None)],
            ),
            (
                at(Stopped, SecondOvertime),
                Change::team(Penalty, Team::A),
                sp(Penalty, A),
                Penalties,
                vec![o(Penalty, A, None)],
            ),
            (
                at(Stopped, SecondHalf),
                Change::cmd(Command::EndGame),
                EndGame,
                SecondHalf,
                vec![o(Command::EndGame, None, None)],
            ),
            (
                at(HalfTime, SecondOvertime),
                Change::cmd(GameOver),
                EndGame,
                SecondOvertime,
                vec![o(GameOver, None, None)],
            ),
            (
                at(Running, SecondHalf),
                Change::cmd(Reset),
                PreGame,
                FirstHalf,
                vec![o(Reset, None, None)],
            ),
            (
                at(Stopped, FirstHalf),
                Change::cmd(Park),
                Stopped,
                FirstHalf,
                vec![o(Park, None, None)],
            ),
            (
                at(Running, FirstHalf),
                Change::robot(Substitution, Team::A, 3),
                Running,
                FirstHalf,
                vec![o(Substitution, A, Some(3))],
            ),
            (
                at(Stopped, FirstHalf),
                Change::robot(IsAlive, Team::B, 5),
                Stopped,
                FirstHalf,
                vec![o(IsAlive, B, Some(5))],
            ),
            // Cards and repairs wait for the next state change.
            (
                at(Running, FirstHalf),
                Change::robot(YellowCard, Team::A, 2),
                Running,
                FirstHalf,
                vec![],
            ),
            (
                at(Running, FirstHalf),
                Change::robot(RedCard, Team::B, 4),
                Running,
                FirstHalf,
                vec![],
            ),
            (
                at(Running, FirstHalf),
                Change::robot(DoubleYellow, Team::B, 4),
                Running,
                FirstHalf,
                vec![],
            ),
            (
                at(Running, FirstHalf),
                Change::robot(Repair, Team::A, 2),
                Running,
                FirstHalf,
                vec![],
            ),
        ];
        for (i, (s, c, phase, part, cmds)) in rows.into_iter().enumerate() {
            let (n, sent) = apply(&s, &c).unwrap_or_else(|e| panic!("row {i}: {e}"));
            assert_eq!((n.phase, n.part), (phase, part), "row {i}: {c:?}");
            assert_eq!(sent, cmds, "row {i}: {c:?}");
        }
    }

    #[test]
    fn goals_count_and_can_be_taken_back() {
        let s = at(Phase::Stopped, Part::FirstHalf);
        let (s, sent) = apply(&s, &Change::team(Goal, Team::B)).unwrap();
        assert_eq!(s.score, [0, 1]);
        assert_eq!(sent, vec![o(Goal, B, None)]);
        let (s, sent) = apply(&s, &Change::team(Subgoal, Team::B)).unwrap();
        assert_eq!(s.score, [0, 0]);
        assert_eq!(sent, vec![o(Subgoal, B, None)]);
        assert!(apply(&s, &Change::team(Subgoal, Team::B)).is_err());
    }

    #[test]
    fn what_is_not_allowed_changes_nothing_and_says_why() {
        let rejects = [
            (at(Phase::PreGame, Part::FirstHalf), Change::cmd(Start)),
            (
                at(Phase::Running, Part::FirstHalf),
                Change::team(Kickoff, Team::A),
            ),
            (at(Phase::Stopped, Part::FirstHalf), Change::cmd(Kickoff)),
            (
                at(Phase::Running, Part::FirstHalf),
                Change::team(Goal, Team::A),
            ),
            (at(Phase::Running, Part::FirstHalf), Change::cmd(HalfTime)),
            (at(Phase::Stopped, Part::FirstHalf), Change::cmd(SecondHalf)),
            (at(Phase::Stopped, Part::FirstHalf), Change::cmd(Welcome)),
            (at(Phase::Running, Part::FirstHalf), Change::cmd(Park)),
            (
                at(Phase::Stopped, Part::FirstHalf),
                Change::team(Substitution, Team::A),
            ),
            (
                at(Phase::Stopped, Part::FirstHalf),
                Change::robot(RepairEnd, Team::A, 1),
            ),
            (
                at(Phase::PreGame, Part::FirstHalf),
                Change::robot(YellowCard, Team::A, 1),
            ),
        ];
        for (s, c) in rejects {
            let e = apply(&s, &c).expect_err(&format!("{c:?} in {:?}", s.phase));
            assert!(!e.reason.is_empty());
        }
    }

    #[test]
    fn deferred_cards_go_out_at_the_next_state_change_and_repair_ends_after_20_s_of_play() {
        let s = at(Phase::Running, Part::FirstHalf);
        let (s, _) = apply(&s, &Change::robot(YellowCard, Team::A, 2)).unwrap();
        let (s, _) = apply(&s, &Change::robot(Repair, Team::B, 3)).unwrap();
        let (s, sent) = apply(&s, &Change::cmd(Stop)).unwrap();
        assert_eq!(
            sent,
            vec![
                o(Stop, None, None),
                o(YellowCard, A, Some(2)),
                o(Repair, B, Some(3))
            ]
        );
        assert!(s.pending.is_empty());
        // Stopped time does not count toward the repair.
        let (s, sent) = apply(&s, &Change::Tick { dt_ms: 60_000 }).unwrap();
        assert!(sent.is_empty());
        let (mut s, _) = apply(&s, &Change::cmd(Start)).unwrap();
        let mut ended = Vec::new();
        for _ in 0..199 {
            let (n, sent) = apply(&s, &Change::Tick { dt_ms: 100 }).unwrap();
            s = n;
            ended.extend(sent);
        }
        assert!(ended.is_empty(), "19.9 s of play is not enough");
        let (s, sent) = apply(&s, &Change::Tick { dt_ms: 100 }).unwrap();
        assert_eq!(sent, vec![o(RepairEnd, B, Some(3))]);
        assert!(s.repairs.is_empty());
    }
}
