//! The skill selector (report §2.2.2.1): each skill's success chance times a tunable weight;
//! the best wins, with hysteresis so a robot does not flip between two skills every tick. One
//! rule (`select`) for both robots that choose: the ball player over shoot, pass, dribble and the
//! push (`strategy::BallPlay`), and the passer of a drill over the push, a reposition and
//! waiting (`SkillSelector`).

/// The best of `options` (each a skill and its chance × weight), the `running` skill given
/// `hysteresis` on top; on a tie the earlier option wins. Returns the winner and its score.
pub fn select<S: Copy + PartialEq>(
    options: &[(S, f64)],
    running: Option<S>,
    hysteresis: f64,
) -> Option<(S, f64)> {
    let mut best: Option<(S, f64)> = None;
    for &(s, v) in options {
        let v = if Some(s) == running {
            v + hysteresis
        } else {
            v
        };
        if best.is_none_or(|(_, b)| v > b) {
            best = Some((s, v));
        }
    }
    best
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Skill {
    /// Give the depth pass for a push.
    DepthPassPush,
    /// Move the ball to a better spot and look again.
    Reposition,
    /// Hold the ball and look again.
    Wait,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SkillSelector {
    pub weights: [f64; 3],
    /// Bonus of the skill being run, against switching.
    pub hysteresis: f64,
    pub current: Skill,
}

impl Default for SkillSelector {
    fn default() -> Self {
        SkillSelector {
            weights: [1.0, 0.6, 0.4],
            hysteresis: 0.1,
            current: Skill::Wait,
        }
    }
}

impl SkillSelector {
    /// `chances` in [0, 1] for push, reposition, wait.
    pub fn choose(&mut self, chances: [f64; 3]) -> Skill {
        let all = [Skill::DepthPassPush, Skill::Reposition, Skill::Wait];
        let options: [(Skill, f64); 3] =
            std::array::from_fn(|i| (all[i], chances[i].clamp(0.0, 1.0) * self.weights[i]));
        if let Some((best, _)) = select(&options, Some(self.current), self.hysteresis) {
            self.current = best;
        }
        self.current
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_choice_with_hysteresis() {
        let mut s = SkillSelector::default();
        assert_eq!(s.choose([0.9, 0.5, 0.5]), Skill::DepthPassPush);
        // A slightly better reposition does not win against the running push...
        assert_eq!(s.choose([0.5, 0.95, 0.0]), Skill::DepthPassPush);
        // ... a clearly better one does.
        assert_eq!(s.choose([0.2, 1.0, 0.0]), Skill::Reposition);
        // No push possible and no reposition left: wait.
        assert_eq!(s.choose([0.0, 0.0, 0.5]), Skill::Wait);
    }

    #[test]
    fn the_earlier_option_wins_a_tie_and_the_running_one_is_favoured() {
        let opts = [("shoot", 0.4), ("pass", 0.4), ("dribble", 0.1)];
        assert_eq!(select(&opts, None, 0.1), Some(("shoot", 0.4)));
        assert_eq!(select(&opts, Some("pass"), 0.1).map(|b| b.0), Some("pass"));
        assert_eq!(
            select(&opts, Some("dribble"), 0.1).map(|b| b.0),
            Some("shoot")
        );
        assert_eq!(select::<&str>(&[], None, 0.1), None);
    }
}
