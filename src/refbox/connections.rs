//! Who is connected to the RefBox emulator and how each is addressed (docs/src/architecture/referee.md): the first
//! team to connect plays side A, the next B; a team's `targetTeam` is its multicast group from
//! the team table, and a second connection of the same team gets `":1"` after it (the official
//! RefBox's rule). Pure, so the rules are tested without sockets; `dynpush refbox` holds one.

use dynpush_proto::Team;
use thiserror::Error;

/// More base stations than any match has: two teams, each with a spare (and a few tools).
pub const MAX_CONNECTIONS: usize = 8;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    pub id: u64,
    /// The team's name in the team table.
    pub team: String,
    /// Its `targetTeam` on the wire.
    pub target: String,
    pub side: Team,
}

#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum Refusal {
    #[error("already {MAX_CONNECTIONS} connections")]
    TooMany,
}

impl Refusal {
    /// Its name among the emulator's rejection counters.
    pub fn kind(&self) -> &'static str {
        match self {
            Refusal::TooMany => "too_many_connections",
        }
    }
}

#[derive(Debug, Clone, Default)]
pub struct Connections {
    conns: Vec<Connection>,
    next_id: u64,
}

impl Connections {
    /// A base station of `team` (multicast group `multicast`) connects.
    pub fn admit(&mut self, team: &str, multicast: &str) -> Result<Connection, Refusal> {
        if self.conns.len() >= MAX_CONNECTIONS {
            return Err(Refusal::TooMany);
        }
        let same = self.conns.iter().filter(|c| c.team == team).count();
        let target = if same == 0 {
            multicast.to_string()
        } else {
            format!("{multicast}:{same}")
        };
        let side = if self.conns.iter().any(|c| c.side == Team::A) {
            Team::B
        } else {
            Team::A
        };
        let c = Connection {
            id: self.next_id,
            team: team.to_string(),
            target,
            side,
        };
        self.next_id += 1;
        self.conns.push(c.clone());
        Ok(c)
    }

    pub fn leave(&mut self, id: u64) {
        self.conns.retain(|c| c.id != id);
    }

    /// The `targetTeam` of a command for `side` (`None`: both, the empty string); `Err` when no
    /// team plays that side now.
    pub fn target_for(&self, side: Option<Team>) -> Result<String, Team> {
        match side {
            None => Ok(String::new()),
            Some(side) => self
                .conns
                .iter()
                .find(|c| c.side == side)
                .map(|c| c.target.clone())
                .ok_or(side),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.conns.is_empty()
    }

    pub fn iter(&self) -> impl Iterator<Item = &Connection> {
        self.conns.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_in_connection_order_and_a_second_link_of_a_team_gets_a_suffix() {
        let mut c = Connections::default();
        let a = c.admit("localhost", "224.16.32.127").unwrap();
        assert_eq!((a.side, a.target.as_str()), (Team::A, "224.16.32.127"));
        let b = c.admit("localhost", "224.16.32.127").unwrap();
        assert_eq!((b.side, b.target.as_str()), (Team::B, "224.16.32.127:1"));
        assert_eq!(c.target_for(Some(Team::B)), Ok("224.16.32.127:1".into()));
        assert_eq!(c.target_for(None), Ok(String::new()));
        // A leaves: its side is free for the next, B keeps its own.
        c.leave(a.id);
        assert_eq!(c.target_for(Some(Team::A)), Err(Team::A));
        let a2 = c.admit("Tech United", "224.16.32.1").unwrap();
        assert_eq!((a2.side, a2.target.as_str()), (Team::A, "224.16.32.1"));
        assert_ne!(a2.id, a.id);
    }

    #[test]
    fn connections_are_bounded() {
        let mut c = Connections::default();
        for _ in 0..MAX_CONNECTIONS {
            c.admit("t", "g").unwrap();
        }
        assert_eq!(c.admit("t", "g"), Err(Refusal::TooMany));
        c.leave(0);
        assert!(c.admit("t", "g").is_ok());
    }
}
