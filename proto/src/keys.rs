//! Zenoh key expressions (docs/src/architecture/keys.md, a contract: the stock tools and other teams rely on them).

use crate::envelope::{RobotId, Team};

pub const PREFIX: &str = "dynpush";

pub fn sim_vision(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/sim/{team}/{id}/vision")
}

pub fn sim_odom(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/sim/{team}/{id}/odom")
}

pub fn sim_cmd(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/sim/{team}/{id}/cmd")
}

/// A robot's hardware through a driver process (docs/src/architecture/hardware.md): the same
/// frames as the sim's keys, on keys of their own, so a driver in any language can stand
/// between the daemon and the wheels, the camera and the kicker.
pub fn hw_vision(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/hw/{team}/{id}/vision")
}

pub fn hw_odom(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/hw/{team}/{id}/odom")
}

pub fn hw_cmd(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/hw/{team}/{id}/cmd")
}

pub fn sim_world() -> String {
    format!("{PREFIX}/sim/world")
}

/// The referee's ball placements for restarts (RefBox emulator → sim).
pub fn sim_place() -> String {
    format!("{PREFIX}/sim/place")
}

pub fn team_share(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/share")
}

pub fn team_referee(team: Team) -> String {
    format!("{PREFIX}/team/{team}/referee")
}

/// The worldstate JSON a team's base station sends the RefBox, also published here (a copy,
/// for the view and recordings; the RefBox gets it over its TCP link).
pub fn team_worldstate(team: Team) -> String {
    format!("{PREFIX}/team/{team}/worldstate")
}

pub fn team_alive(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/alive")
}

pub fn robot_status(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/status")
}

/// What a robot's brain took and gave each tick (`robot --trace`; introspection).
pub fn robot_trace(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/trace")
}

/// What a robot's brain was built from, once before its first traced tick.
pub fn robot_boot(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/boot")
}

/// What a robot plans (goal, path, mu-field), JSON at 10 Hz, for the view.
pub fn robot_plan(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/plan")
}

pub fn sim_status() -> String {
    format!("{PREFIX}/sim/status")
}

/// Every robot's commands, for the sim server.
pub fn sim_cmd_all() -> String {
    format!("{PREFIX}/sim/*/*/cmd")
}

/// Every share of `team`'s robots.
pub fn team_share_all(team: Team) -> String {
    format!("{PREFIX}/team/{team}/*/share")
}

/// Every presence token of `team`'s robots.
pub fn team_alive_all(team: Team) -> String {
    format!("{PREFIX}/team/{team}/*/alive")
}

/// The team and robot a per-robot key names (`dynpush/{sim|hw|team}/{team}/{id}/...`), or `None`
/// for any other key. The only place a key is taken apart.
pub fn parse_robot(key: &str) -> Option<(Team, RobotId)> {
    let mut parts = key.split('/');
    if parts.next()? != PREFIX || !matches!(parts.next()?, "sim" | "hw" | "team") {
        return None;
    }
    let team = Team::parse(parts.next()?)?;
    let id = parts.next()?.parse().ok()?;
    parts.next()?;
    Some((team, id))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_robot_keys_parse_back_and_others_do_not() {
        for k in [
            sim_vision(Team::B, 7),
            sim_cmd(Team::B, 7),
            hw_vision(Team::B, 7),
            hw_odom(Team::B, 7),
            hw_cmd(Team::B, 7),
            team_share(Team::B, 7),
            team_alive(Team::B, 7),
            robot_status(Team::B, 7),
            robot_trace(Team::B, 7),
            robot_boot(Team::B, 7),
            robot_plan(Team::B, 7),
        ] {
            assert_eq!(parse_robot(&k), Some((Team::B, 7)), "{k}");
        }
        for k in [
            sim_world(),
            sim_status(),
            team_referee(Team::A),
            "dynpush/team/C/1/share".into(),
            "dynpush/team/A/300/share".into(),
            "other/team/A/1/share".into(),
            "dynpush/team/A/1".into(),
            String::new(),
        ] {
            assert_eq!(parse_robot(&k), None, "{k}");
        }
    }

    #[test]
    fn keys_follow_the_design_table() {
        assert_eq!(sim_vision(Team::A, 2), "dynpush/sim/A/2/vision");
        assert_eq!(sim_odom(Team::B, 5), "dynpush/sim/B/5/odom");
        assert_eq!(sim_cmd(Team::A, 1), "dynpush/sim/A/1/cmd");
        assert_eq!(sim_world(), "dynpush/sim/world");
        assert_eq!(team_share(Team::A, 3), "dynpush/team/A/3/share");
        assert_eq!(team_referee(Team::B), "dynpush/team/B/referee");
        assert_eq!(team_worldstate(Team::A), "dynpush/team/A/worldstate");
        assert_eq!(team_alive(Team::A, 4), "dynpush/team/A/4/alive");
        assert_eq!(robot_status(Team::A, 4), "dynpush/team/A/4/status");
        assert_eq!(sim_status(), "dynpush/sim/status");
        assert_eq!(sim_cmd_all(), "dynpush/sim/*/*/cmd");
        assert_eq!(team_share_all(Team::A), "dynpush/team/A/*/share");
        assert_eq!(team_alive_all(Team::B), "dynpush/team/B/*/alive");
    }
}
