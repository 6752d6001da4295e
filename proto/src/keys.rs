//! Zenoh key expressions (DESIGN §8, a contract: the stock tools and other teams rely on them).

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

pub fn sim_world() -> String {
    format!("{PREFIX}/sim/world")
}

pub fn team_share(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/share")
}

pub fn team_referee(team: Team) -> String {
    format!("{PREFIX}/team/{team}/referee")
}

pub fn team_alive(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/alive")
}

pub fn robot_status(team: Team, id: RobotId) -> String {
    format!("{PREFIX}/team/{team}/{id}/status")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_follow_the_design_table() {
        assert_eq!(sim_vision(Team::A, 2), "dynpush/sim/A/2/vision");
        assert_eq!(sim_odom(Team::B, 5), "dynpush/sim/B/5/odom");
        assert_eq!(sim_cmd(Team::A, 1), "dynpush/sim/A/1/cmd");
        assert_eq!(sim_world(), "dynpush/sim/world");
        assert_eq!(team_share(Team::A, 3), "dynpush/team/A/3/share");
        assert_eq!(team_referee(Team::B), "dynpush/team/B/referee");
        assert_eq!(team_alive(Team::A, 4), "dynpush/team/A/4/alive");
        assert_eq!(robot_status(Team::A, 4), "dynpush/team/A/4/status");
    }
}
