//! Whether a team agrees on its ball player (the team play's one thing that must be unique):
//! sampled over running play, a conflict is two robots acting as `attacker_main`, or none while
//! the ball is free for the team. The lab counts it from every brain's role and the world's
//! truth; a base station from the roles in the shares it hears, and, not knowing who holds the
//! ball, takes it as free whenever play is on.

use serde::Serialize;

#[derive(
    Debug, Clone, Copy, Default, PartialEq, Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct RoleAgreement {
    /// Seconds of play sampled.
    pub play_s: f64,
    /// Times the team fell into a conflict (however long each lasted).
    pub conflicts: u32,
    /// Seconds in a conflict, of either kind.
    pub conflict_s: f64,
    pub double_ball_player_s: f64,
    pub no_ball_player_s: f64,
    #[serde(skip)]
    #[schemars(skip)]
    in_conflict: bool,
}

impl RoleAgreement {
    /// One sample `dt_s` long: `ball_players` robots claim the ball; `ball_free`: nobody of the
    /// other team holds it.
    pub fn sample(&mut self, ball_players: usize, ball_free: bool, dt_s: f64) {
        self.play_s += dt_s;
        let conflict = ball_players > 1 || (ball_players == 0 && ball_free);
        if conflict {
            self.conflict_s += dt_s;
            if ball_players > 1 {
                self.double_ball_player_s += dt_s;
            } else {
                self.no_ball_player_s += dt_s;
            }
            if !self.in_conflict {
                self.conflicts += 1;
            }
        }
        self.in_conflict = conflict;
    }

    /// Play is not on (or the team plays no team play): a conflict in progress ends.
    pub fn pause(&mut self) {
        self.in_conflict = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_conflict_is_counted_once_however_long_it_lasts() {
        let mut a = RoleAgreement::default();
        a.sample(1, true, 0.1);
        assert_eq!(a.conflicts, 0);
        for _ in 0..5 {
            a.sample(2, true, 0.1);
        }
        assert_eq!(a.conflicts, 1);
        // None while the other team holds the ball is no conflict (someone presses it).
        a.sample(0, false, 0.1);
        a.sample(0, true, 0.1);
        assert_eq!(a.conflicts, 2);
        a.pause();
        a.sample(0, true, 0.1);
        assert_eq!(a.conflicts, 3);
        assert!((a.double_ball_player_s - 0.5).abs() < 1e-9);
        assert!((a.no_ball_player_s - 0.2).abs() < 1e-9);
        assert!((a.play_s - 0.9).abs() < 1e-9);
    }
}
