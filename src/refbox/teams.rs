//! The official RefBox's team table (`msl_teams.json`): which team a base station is, by its
//! source address, and the multicast address that names it in `targetTeam`.

use std::net::IpAddr;
use std::path::Path;

use serde::Deserialize;

#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct TeamEntry {
    #[serde(rename = "Team")]
    pub team: String,
    #[serde(rename = "UnicastAddr")]
    pub unicast: String,
    #[serde(rename = "MulticastAddr")]
    pub multicast: String,
    #[serde(rename = "shortname8", default)]
    pub short_name: String,
    #[serde(rename = "longame24", default)]
    pub long_name: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct TeamTable {
    pub teams: Vec<TeamEntry>,
}

#[derive(Debug, thiserror::Error)]
pub enum TeamTableError {
    #[error("team table {path}: {msg}")]
    Load { path: String, msg: String },
}

/// The official RefBox's table, as shipped in `deploy/refbox/` (a copy of the RefBox's own file).
pub const OFFICIAL_TEAMS: &str = include_str!("../../deploy/refbox/msl_teams.json");

impl TeamTable {
    pub fn official() -> Self {
        Self::parse(OFFICIAL_TEAMS, "built-in msl_teams.json")
            .expect("the built-in team table parses")
    }

    pub fn parse(text: &str, source: &str) -> Result<Self, TeamTableError> {
        let teams: Vec<TeamEntry> =
            serde_json::from_str(text).map_err(|e| TeamTableError::Load {
                path: source.to_string(),
                msg: e.to_string(),
            })?;
        Ok(TeamTable { teams })
    }

    pub fn load(path: &Path) -> Result<Self, TeamTableError> {
        let text = std::fs::read_to_string(path).map_err(|e| TeamTableError::Load {
            path: path.display().to_string(),
            msg: e.to_string(),
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// The team whose `UnicastAddr` pattern (`172.16.33.*`) matches `addr`.
    pub fn lookup(&self, addr: IpAddr) -> Option<&TeamEntry> {
        let IpAddr::V4(v4) = addr else { return None };
        let octets = v4.octets();
        self.teams.iter().find(|t| {
            let parts: Vec<&str> = t.unicast.split('.').collect();
            parts.len() == 4
                && parts
                    .iter()
                    .zip(octets)
                    .all(|(p, o)| *p == "*" || p.parse::<u8>() == Ok(o))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_is_the_localhost_team_of_the_official_table() {
        let t = TeamTable::official();
        let e = t.lookup("127.0.0.1".parse().unwrap()).unwrap();
        assert_eq!(e.team, "localhost");
        assert_eq!(e.multicast, "224.16.32.127");
        assert_eq!(
            t.lookup("127.0.0.9".parse().unwrap()).unwrap().team,
            "localhost"
        );
        assert_eq!(
            t.lookup("172.16.33.4".parse().unwrap()).unwrap().team,
            "5DPO"
        );
        assert!(t.lookup("10.9.8.7".parse().unwrap()).is_none());
        assert!(t.lookup("::1".parse().unwrap()).is_none());
    }

    #[test]
    fn a_broken_table_is_a_clear_error() {
        let e = TeamTable::parse("[{\"Team\": 1}]", "x.json").unwrap_err();
        assert!(e.to_string().starts_with("team table x.json:"), "{e}");
    }
}
