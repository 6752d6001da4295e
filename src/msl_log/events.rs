//! The RefBox's event log: a few free-text lines (connections, errors, teams dropped), then one
//! line per command sent, `epoch_ms,MM:SS(MM:SS),phase,command_char,description`, e.g.
//! `1467554701428,00:57(00:24),2nd Half - STOP,a,MAGENTA Goal+`. The clock is the game clock
//! of the phase and, in brackets, the running (ball in play) clock; the command is the RefBox's
//! one-character code (upper case for cyan, lower case for magenta where a team is meant).

use dynpush_proto::refbox::Command;
use dynpush_proto::Team;
use serde::Serialize;

use super::Oddities;

/// One command the RefBox sent, as its log line says.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// The line's number in the file (1-based).
    pub line: usize,
    /// Wall-clock milliseconds since the UNIX epoch, as the RefBox's machine had them.
    pub epoch_ms: u64,
    /// The phase's game clock, s.
    pub clock_s: u32,
    /// The running clock (ball in play), s.
    pub running_s: u32,
    /// The RefBox's phase, e.g. `1st Half - STOP`, `Penalties/STOP`.
    pub phase: String,
    pub code: char,
    /// What the code means; `None`: a code this reader does not know (counted).
    pub command: Option<Command>,
    /// The team it is for: cyan is team A in the logs, magenta team B.
    pub team: Option<Team>,
    pub description: String,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct EventLog {
    pub events: Vec<Event>,
    /// Free-text lines: connections, `ERR …`, `Team … dropped`.
    pub notes: Vec<(usize, String)>,
    pub oddities: Oddities,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LogError {
    #[error("line {line}: not an MSL RefBox event log: {why}")]
    NotAnEventLog { line: usize, why: String },
    #[error("line {line}: not an MSL RefBox worldstate log: {why}")]
    NotAWorldstateLog { line: usize, why: String },
}

/// A file with this many lines and no command line among them is not an event log.
const LINES_BEFORE_THE_FIRST_EVENT: usize = 200;

impl EventLog {
    /// Reads an event log. Lines that look like a command but do not parse are counted and
    /// kept out; a file with no command line in its first lines (or any line not text) is an
    /// error naming the line.
    pub fn parse(bytes: &[u8]) -> Result<EventLog, LogError> {
        let mut log = EventLog::default();
        for (k, raw) in bytes.split(|b| *b == b'\n').enumerate() {
            let line = k + 1;
            let Ok(text) = std::str::from_utf8(raw) else {
                return Err(LogError::NotAnEventLog {
                    line,
                    why: "not UTF-8 text".into(),
                });
            };
            let text = text.trim_end_matches('\r');
            if text.trim().is_empty() {
                continue;
            }
            if text.contains('\0') {
                return Err(LogError::NotAnEventLog {
                    line,
                    why: "binary data".into(),
                });
            }
            match parse_event(line, text) {
                Some(Ok(e)) => {
                    if e.command.is_none() {
                        log.oddities.note("unknown_command_code");
                    }
                    if log.events.last().is_some_and(|p| p.epoch_ms > e.epoch_ms) {
                        log.oddities.note("time_went_back");
                    }
                    log.events.push(e);
                }
                Some(Err(())) => log.oddities.note("malformed_event_line"),
                None => {
                    if log.events.is_empty() && line > LINES_BEFORE_THE_FIRST_EVENT {
                        return Err(LogError::NotAnEventLog {
                            line,
                            why: format!(
                                "no `epoch_ms,clock(running),phase,command,description` line in \
                                 the first {LINES_BEFORE_THE_FIRST_EVENT}"
                            ),
                        });
                    }
                    log.notes.push((line, text.to_string()));
                }
            }
        }
        if log.events.is_empty() {
            return Err(LogError::NotAnEventLog {
                line: 1,
                why: "no `epoch_ms,clock(running),phase,command,description` line in it".into(),
            });
        }
        Ok(log)
    }
}

/// `None`: not a command line at all (free text); `Some(Err)`: one that does not parse.
fn parse_event(line: usize, text: &str) -> Option<Result<Event, ()>> {
    let (stamp, rest) = text.split_once(',')?;
    if stamp.len() < 10 || !stamp.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some(event_fields(line, stamp, rest).ok_or(()))
}

fn event_fields(line: usize, stamp: &str, rest: &str) -> Option<Event> {
    let mut f = rest.splitn(4, ',');
    let (clock, phase, code, description) = (f.next()?, f.next()?, f.next()?, f.next()?);
    let mut code_chars = code.chars();
    let code = code_chars.next()?;
    if code_chars.next().is_some() {
        return None;
    }
    let (clock_s, running_s) = clocks(clock)?;
    let (command, team) = decode(code);
    Some(Event {
        line,
        epoch_ms: stamp.parse().ok()?,
        clock_s,
        running_s,
        phase: phase.to_string(),
        code,
        command,
        team,
        description: description.to_string(),
    })
}

/// `MM:SS(MM:SS)` as seconds.
fn clocks(s: &str) -> Option<(u32, u32)> {
    let (game, running) = s.strip_suffix(')')?.split_once('(')?;
    Some((mm_ss(game)?, mm_ss(running)?))
}

fn mm_ss(s: &str) -> Option<u32> {
    let (m, sec) = s.split_once(':')?;
    let (m, sec): (u32, u32) = (m.parse().ok()?, sec.parse().ok()?);
    (sec < 60).then_some(m * 60 + sec)
}

/// The RefBox's one-character codes (its legacy protocol, which its log keeps): upper case the
/// cyan team's (A), lower case the magenta team's (B), where a team is meant; `None` in the
/// team column: a command for both.
const CODES: [(char, Command, Option<Team>); 39] = {
    use Command::*;
    const A: Option<Team> = Some(Team::A);
    const B: Option<Team> = Some(Team::B);
    [
        ('s', Start, None),
        ('S', Stop, None),
        ('N', DropBall, None),
        ('L', Park, None),
        ('1', FirstHalf, None),
        ('2', SecondHalf, None),
        ('3', FirstHalfOvertime, None),
        ('4', SecondHalfOvertime, None),
        ('h', HalfTime, None),
        ('e', EndGame, None),
        ('z', GameOver, None),
        ('Z', Reset, None),
        ('W', Welcome, None),
        ('K', Kickoff, A),
        ('k', Kickoff, B),
        ('F', Freekick, A),
        ('f', Freekick, B),
        ('G', Goalkick, A),
        ('g', Goalkick, B),
        ('T', Throwin, A),
        ('t', Throwin, B),
        ('C', Corner, A),
        ('c', Corner, B),
        ('P', Penalty, A),
        ('p', Penalty, B),
        ('A', Goal, A),
        ('a', Goal, B),
        ('D', Subgoal, A),
        ('d', Subgoal, B),
        ('Y', YellowCard, A),
        ('y', YellowCard, B),
        ('R', RedCard, A),
        ('r', RedCard, B),
        ('B', DoubleYellow, A),
        ('b', DoubleYellow, B),
        ('O', Repair, A),
        ('o', Repair, B),
        ('I', RepairEnd, A),
        ('i', RepairEnd, B),
    ]
};

pub(super) fn decode(code: char) -> (Option<Command>, Option<Team>) {
    CODES
        .iter()
        .find(|(c, ..)| *c == code)
        .map_or((None, None), |(_, cmd, team)| (Some(*cmd), *team))
}

/// The code the RefBox's log writes for `command` to `team`; `None` for the commands the
/// legacy protocol has no code for (SUBSTITUTION, IS_ALIVE) and for a team's command without
/// a team or a both-teams command with one.
pub fn code_of(command: Command, team: Option<Team>) -> Option<char> {
    CODES
        .iter()
        .find(|(_, cmd, t)| *cmd == command && (t.is_none() || *t == team))
        .map(|(c, ..)| *c)
        .filter(|_| command.is_team_specific() == team.is_some())
}

#[cfg(test)]
mod tests {
    use super::*;

    const LOG: &str = "New BaseStation @ 172.16.63.114\n\
        Connection from 172.16.67.10 accepted - Magenta\n\
        1467554092551,04:38(00:00),Pre-Game,K,CYAN Kickoff\n\
        1467554100558,04:46(00:00),1st Half,s,START\n\
        1467554121489,00:20(00:20),1st Half - STOP,S,STOP\n\
        1467554130955,00:30(00:20),1st Half - STOP,t,MAGENTA Throw In, far side\n\
        1467554130000,00:31(00:20),1st Half - STOP,?,Something new\n\
        1467554140000,garbage\n\
        ERR Another team connecting\n";

    #[test]
    fn commands_notes_and_oddities_come_apart() {
        let log = EventLog::parse(LOG.as_bytes()).unwrap();
        assert_eq!(log.events.len(), 5);
        let e = &log.events[0];
        assert_eq!((e.line, e.epoch_ms, e.clock_s), (3, 1_467_554_092_551, 278));
        assert_eq!((e.command, e.team), (Some(Command::Kickoff), Some(Team::A)));
        let t = &log.events[3];
        assert_eq!((t.command, t.team), (Some(Command::Throwin), Some(Team::B)));
        assert_eq!(
            t.description, "MAGENTA Throw In, far side",
            "commas in the text stay"
        );
        assert_eq!((t.clock_s, t.running_s), (30, 20));
        assert_eq!(log.events[4].command, None);
        assert_eq!(log.oddities.get("unknown_command_code"), 1);
        assert_eq!(log.oddities.get("time_went_back"), 1);
        assert_eq!(log.oddities.get("malformed_event_line"), 1);
        assert_eq!(log.notes.len(), 3);
    }

    #[test]
    fn what_is_not_an_event_log_is_refused_with_its_line() {
        let err = EventLog::parse(b"hello\nworld\n").unwrap_err();
        assert!(
            matches!(err, LogError::NotAnEventLog { line: 1, .. }),
            "{err}"
        );
        let err =
            EventLog::parse(b"1467554092551,04:38(00:00),Pre-Game,K,x\n\xff\xfe\n").unwrap_err();
        assert!(
            matches!(err, LogError::NotAnEventLog { line: 2, .. }),
            "{err}"
        );
        let many = "free text\n".repeat(LINES_BEFORE_THE_FIRST_EVENT + 5);
        let err = EventLog::parse(many.as_bytes()).unwrap_err();
        assert!(
            matches!(err, LogError::NotAnEventLog { line, .. } if line == LINES_BEFORE_THE_FIRST_EVENT + 1),
            "{err}"
        );
        assert!(EventLog::parse(b"").is_err());
    }
}
