//! How long a silence on a lossy link means "gone" (issue 32): a two-state (Gilbert–Elliott)
//! estimate of a teammate's share loss, from the gaps in what arrives.
//!
//! Why: a fixed limit (10 share periods) is right for a clean link and wrong for a lossy one.
//! At 50 % independent loss ten shares in a row are lost once in a thousand runs, and on a
//! bursty Wi-Fi (loss in runs of seconds) far more often; the teammate is then given up while
//! it plays on. The chance that a run of lost shares is at least `n` long, seen from a share
//! that arrived, is `p · q^(n-1)` with `p` = P(lost | the last one arrived) and `q` =
//! P(lost | the last one was lost). The silence limit is the smallest `n` that makes that chance
//! at most `EPSILON` (per share received), never below the configured floor (so a clean link
//! gives a killed teammate up exactly as before) and never above `CAP_PERIODS` (a teammate that
//! is really gone is given up in bounded time even on the worst link).
//!
//! Pure: fed with the number of shares lost before each one that arrived (from sequence
//! numbers or share stamps), so the lab and the daemon estimate alike.

/// The chance, per share received, of giving a live teammate up that the limit allows.
pub const EPSILON: f64 = 1e-5;
/// The longest silence limit, in share periods, whatever the link (3 s at 10 Hz).
pub const CAP_PERIODS: u32 = 30;
/// How much each observation keeps of the older ones: ≈ 200 shares of memory (20 s at
/// 10 Hz), long enough to see a burst pattern, short enough to follow a link that changes.
const DECAY: f64 = 0.995;
/// Gaps longer than this are a silence (a partition, a restart), not loss to learn from: a
/// single ten-second cut must not make every later limit the cap.
const LONGEST_GAP: u32 = 2 * CAP_PERIODS;

/// Decayed counts of the four transitions between "arrived" and "lost".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkEstimate {
    arrived_arrived: f64,
    arrived_lost: f64,
    lost_lost: f64,
    lost_arrived: f64,
}

impl Default for LinkEstimate {
    /// A clean link until shown otherwise: the prior weighs as twenty shares that arrived.
    fn default() -> Self {
        LinkEstimate {
            arrived_arrived: 20.0,
            arrived_lost: 0.0,
            lost_lost: 0.0,
            lost_arrived: 0.0,
        }
    }
}

impl LinkEstimate {
    /// A share arrived after `lost` shares that did not.
    pub fn observe(&mut self, lost: u32) {
        if lost > LONGEST_GAP {
            return;
        }
        let keep = DECAY.powi(lost as i32 + 1);
        self.arrived_arrived *= keep;
        self.arrived_lost *= keep;
        self.lost_lost *= keep;
        self.lost_arrived *= keep;
        if lost == 0 {
            self.arrived_arrived += 1.0;
        } else {
            self.arrived_lost += 1.0;
            self.lost_lost += f64::from(lost - 1);
            self.lost_arrived += 1.0;
        }
    }

    /// P(lost | the last one arrived).
    pub fn p_lose(&self) -> f64 {
        ratio(self.arrived_lost, self.arrived_arrived + self.arrived_lost)
    }

    /// P(lost | the last one was lost): how bursty the loss is (equal to `p_lose` when it is
    /// independent).
    pub fn q_stay_lost(&self) -> f64 {
        ratio(self.lost_lost, self.lost_lost + self.lost_arrived)
    }

    /// The long-run share of shares lost.
    pub fn loss_rate(&self) -> f64 {
        let (p, q) = (self.p_lose(), self.q_stay_lost());
        ratio(p, p + 1.0 - q)
    }

    /// The silence, in share periods, after which the teammate is given up: the smallest `n`
    /// with `p · q^(n-1) ≤ EPSILON`, within `floor ..= CAP_PERIODS` (a floor above the cap is
    /// the operator's choice and kept).
    pub fn silence_periods(&self, floor: u32) -> u32 {
        let floor = floor.max(1);
        let cap = CAP_PERIODS.max(floor);
        let (p, q) = (self.p_lose(), self.q_stay_lost());
        if p <= EPSILON || q <= 0.0 {
            return floor;
        }
        if q >= 1.0 {
            return cap;
        }
        let n = 1.0 + (EPSILON / p).ln() / q.ln();
        // `as` saturates: a huge `n` is the cap.
        (n.ceil() as u32).clamp(floor, cap)
    }
}

fn ratio(a: f64, b: f64) -> f64 {
    if b > 0.0 {
        a / b
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{SimRng, Stream};

    /// Feeds `n` shares through a Gilbert–Elliott channel (`p`: into loss, `q`: staying lost)
    /// and returns the estimate and the longest run of losses seen.
    fn through(p: f64, q: f64, n: usize, seed: u64) -> (LinkEstimate, u32) {
        let mut rng = SimRng::new(seed, Stream::Team, 0);
        let (mut e, mut lost, mut longest, mut in_loss) = (LinkEstimate::default(), 0, 0, false);
        for _ in 0..n {
            in_loss = rng.uniform() < if in_loss { q } else { p };
            if in_loss {
                lost += 1;
                longest = longest.max(lost);
            } else {
                e.observe(lost);
                lost = 0;
            }
        }
        (e, longest)
    }

    #[test]
    fn a_clean_link_keeps_the_floor() {
        let mut e = LinkEstimate::default();
        for _ in 0..500 {
            e.observe(0);
        }
        assert_eq!(e.silence_periods(10), 10);
        assert_eq!(e.loss_rate(), 0.0);
    }

    #[test]
    fn independent_loss_is_measured_and_lengthens_the_limit() {
        let (e, longest) = through(0.5, 0.5, 4000, 1);
        assert!((e.loss_rate() - 0.5).abs() < 0.08, "{e:?}");
        assert!((e.q_stay_lost() - 0.5).abs() < 0.08, "{e:?}");
        let n = e.silence_periods(10);
        // 1 + ln(1e-5 / 0.5) / ln(0.5) ≈ 16.6: 17 periods, above every run the channel made.
        assert!((15..=19).contains(&n), "{n} {e:?}");
        assert!(n > longest, "limit {n}, a run of {longest}");
    }

    #[test]
    fn bursty_loss_of_the_same_rate_needs_a_longer_limit() {
        // 30 % lost in runs of five on average against 30 % lost independently.
        let (bursty, _) = through(0.3 * 0.2 / 0.7, 0.8, 4000, 2);
        let (even, _) = through(0.3, 0.3, 4000, 3);
        assert!((bursty.loss_rate() - even.loss_rate()).abs() < 0.1);
        assert!(bursty.q_stay_lost() > 0.7, "{bursty:?}");
        assert!(
            bursty.silence_periods(10) > even.silence_periods(10) + 10,
            "{} vs {}",
            bursty.silence_periods(10),
            even.silence_periods(10)
        );
    }

    #[test]
    fn the_limit_is_capped_and_one_long_cut_is_not_learned() {
        let (e, _) = through(0.7, 0.7, 4000, 4);
        assert_eq!(e.silence_periods(10), CAP_PERIODS);
        let mut clean = LinkEstimate::default();
        clean.observe(300);
        assert_eq!(clean, LinkEstimate::default());
    }

    #[test]
    fn the_estimate_follows_a_link_that_heals() {
        let (mut e, _) = through(0.5, 0.5, 2000, 5);
        for _ in 0..2000 {
            e.observe(0);
        }
        assert_eq!(e.silence_periods(10), 10, "{e:?}");
    }
}
