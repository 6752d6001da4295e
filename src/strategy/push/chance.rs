//! The ball player's look for a push's spot, spread over ticks: the passer's own spot search
//! (`SlicedSpots`), a share of it each decision of the team play, started again every `CHANCE_PERIOD_US` while the
//! gate is open.

use crate::clock::Micros;
use crate::config::BrainConfig;
use crate::play::{SlicedSpots, SpotQuery, GAME_CHECKS_PER_TICK, GAME_ROWS_PER_TICK};
use crate::strategy::SLICES_PER_DECISION;

/// The ball player looks for a push's spot again this often while one may be chosen (its skill
/// selector chooses every 400 ms) ...
const CHANCE_PERIOD_US: Micros = 100_000;
/// ... and a spot found longer ago than this says nothing of now.
const CHANCE_STALE_US: Micros = 250_000;

#[derive(Debug, Clone, Default)]
pub struct PushChance {
    /// The last look: when, and the best spot's value (none found: `None`).
    last: Option<(Micros, Option<f64>)>,
    /// The look under way.
    pub(super) job: Option<SlicedSpots>,
}

impl PushChance {
    /// One tick of the look for the gate's `query` (none, and nothing kept, while it is shut).
    pub fn look(&mut self, now: Micros, cfg: &BrainConfig, query: Option<&SpotQuery>) {
        let Some(q) = query else {
            *self = PushChance::default();
            return;
        };
        if self.job.is_none() && self.last.is_none_or(|(t, _)| now >= t + CHANCE_PERIOD_US) {
            self.job = Some(SlicedSpots::start(q, 1, true));
        }
        let (field, params) = (&cfg.field, &cfg.play.depth_pass);
        for _ in 0..SLICES_PER_DECISION {
            let Some(job) = &mut self.job else {
                break;
            };
            if let Some(found) = job.step(field, params, GAME_ROWS_PER_TICK, GAME_CHECKS_PER_TICK) {
                self.last = Some((now, found.first().map(|p| p.value)));
                self.job = None;
            }
        }
    }

    /// The best spot's value of a look still fresh at `now`.
    pub fn found(&self, now: Micros) -> Option<f64> {
        self.last
            .filter(|(t, _)| now <= t + CHANCE_STALE_US)
            .and_then(|(_, v)| v)
    }

    /// A look has ended (with or without a spot).
    #[cfg(test)]
    pub(crate) fn looked(&self) -> bool {
        self.last.is_some()
    }
}
