//! The skill selector (report §2.2.2.1): each skill's success chance times a tunable weight;
//! the best wins, with hysteresis so the passer does not flip between two skills every tick.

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
    fn index(s: Skill) -> usize {
        match s {
            Skill::DepthPassPush => 0,
            Skill::Reposition => 1,
            Skill::Wait => 2,
        }
    }

    /// `chances` in [0, 1] for push, reposition, wait.
    pub fn choose(&mut self, chances: [f64; 3]) -> Skill {
        let all = [Skill::DepthPassPush, Skill::Reposition, Skill::Wait];
        let score = |s: Skill| {
            let i = Self::index(s);
            chances[i].clamp(0.0, 1.0) * self.weights[i]
                + if s == self.current {
                    self.hysteresis
                } else {
                    0.0
                }
        };
        let best = all.into_iter().max_by(|a, b| {
            score(*a)
                .total_cmp(&score(*b))
                .then(Self::index(*b).cmp(&Self::index(*a)))
        });
        self.current = best.expect("three skills");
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
}
