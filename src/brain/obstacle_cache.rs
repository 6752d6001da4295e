//! The team's obstacles (docs/src/architecture/worldmodel.md), merged again only when something new came in: a vision
//! frame (68 Hz) or a teammate's share (10 Hz each). Merging every 1 ms tick was a quarter of
//! the lab's time (callgrind); between merges each merged obstacle moves on at its velocity,
//! which is what re-predicting every track to the tick and merging again did to within the
//! weights' drift.

use std::cell::{Cell, RefCell};

use crate::clock::{elapsed_s, Micros};
use crate::geom::Circle;
use crate::team::MergedObstacle;

/// Merged again after this long even with nothing new (tracks expire, shares go stale).
const REMERGE_US: Micros = 50_000;

#[derive(Debug, Clone, Default)]
pub(super) struct ObstacleCache {
    merged: RefCell<Option<(Micros, Vec<MergedObstacle>)>>,
    stale: Cell<bool>,
}

impl ObstacleCache {
    /// Something the merge reads changed.
    pub fn invalidate(&self) {
        self.stale.set(true);
    }

    /// The obstacles at `now`: `merge()` when stale or old, else the last merge moved on.
    pub fn circles(&self, now: Micros, merge: impl FnOnce() -> Vec<MergedObstacle>) -> Vec<Circle> {
        let mut m = self.merged.borrow_mut();
        let fresh = m
            .as_ref()
            .is_some_and(|(t, _)| now >= *t && now - *t < REMERGE_US);
        if self.stale.get() || !fresh {
            *m = Some((now, merge()));
            self.stale.set(false);
        }
        let (t, merged) = m.as_ref().expect("just filled");
        let dt = elapsed_s(now, *t);
        merged
            .iter()
            .map(|o| Circle {
                centre: o.pos + o.vel * dt,
                radius_m: o.radius_m,
            })
            .collect()
    }
}
