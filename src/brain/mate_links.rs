//! Each teammate's share loss as this robot's brain sees it, from the gaps between the share
//! stamps that arrive, so that the push's handshake waits for a partner as long as its link
//! explains a silence (issue 32), in the lab and the daemon alike.
//!
//! Why the stamps: the brain hears shares, not datagrams; a teammate shares every share period,
//! so a stamp `k` periods after the last one heard means `k − 1` shares were lost (or are
//! late: the merge keeps only the newest, and so does this).

use std::collections::BTreeMap;

use dynpush_proto::RobotId;

use crate::bus::LinkEstimate;
use crate::clock::Micros;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct MateLinks {
    /// Per teammate: the newest share stamp heard and the link's estimate.
    mates: BTreeMap<RobotId, (Micros, LinkEstimate)>,
}

/// The team channel's own limit on a clean link (`--silent-periods`' default): a silence
/// longer than a link's presence limit is a teammate gone and back, and teaches nothing.
const PRESENCE_FLOOR_PERIODS: u32 = 10;

impl MateLinks {
    /// A share of `id` stamped `t_us` was taken; teammates share every `period_us`.
    pub fn heard(&mut self, id: RobotId, t_us: Micros, period_us: Micros) {
        let period = period_us.max(1);
        match self.mates.get_mut(&id) {
            None => {
                self.mates.insert(id, (t_us, LinkEstimate::default()));
            }
            Some((last, link)) if t_us > *last => {
                // Rounded to whole periods: a share's stamp jitters by a tick or two.
                let periods = (t_us - *last + period / 2) / period;
                let lost = u32::try_from(periods.saturating_sub(1)).unwrap_or(u32::MAX);
                // Longer than presence waits, the teammate was gone, not lost in the air.
                if lost < link.silence_periods(PRESENCE_FLOOR_PERIODS) {
                    link.observe(lost);
                }
                *last = t_us;
            }
            Some(_) => {}
        }
    }

    /// How long `id` may be silent before it is given up: `floor_us` on a clean link (or one
    /// not heard yet), longer as its loss makes a chance silence of that length likely.
    pub fn silence_us(&self, id: RobotId, floor_us: Micros, period_us: Micros) -> Micros {
        let period = period_us.max(1);
        let Some((_, link)) = self.mates.get(&id) else {
            return floor_us;
        };
        let floor_periods = u32::try_from(floor_us.div_ceil(period)).unwrap_or(u32::MAX);
        (period * Micros::from(link.silence_periods(floor_periods))).max(floor_us)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Micros = 1_000;

    #[test]
    fn a_clean_link_keeps_the_floor_and_a_lossy_one_waits_longer() {
        let mut l = MateLinks::default();
        let mut rng = crate::rng::SimRng::new(3, crate::rng::Stream::Team, 0);
        for k in 0..400u64 {
            // A2's shares all arrive (a tick of jitter); A3's half of them.
            l.heard(2, k * 100 * MS + k % 2 * MS, 100 * MS);
            if rng.uniform() < 0.5 {
                l.heard(3, k * 100 * MS, 100 * MS);
            }
        }
        assert_eq!(l.silence_us(2, 600 * MS, 100 * MS), 600 * MS);
        assert_eq!(l.silence_us(4, 600 * MS, 100 * MS), 600 * MS, "never heard");
        let lossy = l.silence_us(3, 600 * MS, 100 * MS);
        assert!((1_400 * MS..=2_000 * MS).contains(&lossy), "{lossy}");
    }

    #[test]
    fn late_and_repeated_shares_teach_nothing() {
        let mut l = MateLinks::default();
        l.heard(2, 1_000 * MS, 100 * MS);
        l.heard(2, 1_000 * MS, 100 * MS);
        l.heard(2, 900 * MS, 100 * MS);
        l.heard(2, 1_100 * MS, 100 * MS);
        assert_eq!(l.mates[&2].1.p_lose(), 0.0);
    }
}
