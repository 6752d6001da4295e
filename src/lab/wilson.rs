//! The Wilson score interval: a binomial rate's 95 % interval that stays sensible at 0 % and
//! 100 % and for small n (unlike the normal approximation).

pub fn wilson95(successes: u64, trials: u64) -> [f64; 2] {
    if trials == 0 {
        return [0.0, 1.0];
    }
    let z = 1.959_963_984_540_054;
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        // 18 of 20 (the report's two-obstacle run): [0.699, 0.972].
        let [lo, hi] = wilson95(18, 20);
        assert!(
            (lo - 0.6990).abs() < 1e-3 && (hi - 0.9721).abs() < 1e-3,
            "{lo} {hi}"
        );
        // 20 of 20 is not a certainty: [0.839, 1].
        let [lo, hi] = wilson95(20, 20);
        assert!((lo - 0.8389).abs() < 1e-3 && hi == 1.0);
        assert_eq!(wilson95(0, 0), [0.0, 1.0]);
        let [lo, _] = wilson95(0, 10);
        assert_eq!(lo, 0.0);
    }
}
