//! How hard the passer kicks (report §3.6, eq. 3.8).

use serde::{Deserialize, Serialize};

/// The tunable parameters A–E of eq. 3.8. Defaults give 2.4 m/s at zero distances through the
/// default kicker calibration (0.08 m/s per unit of effort).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KickEffortParams {
    /// Base effort for a dynamic push.
    pub a: f64,
    /// Rate per metre from the ball to the intercept point.
    pub b: f64,
    /// Compensation per m/s of the passer's own speed toward the target.
    pub c: f64,
    /// Rate per metre of the pusher's distance to the intercept, below the offset E.
    pub d: f64,
    /// Offset (m): a pusher closer than this gets a faster pass, further a slower one.
    pub e: f64,
}

impl Default for KickEffortParams {
    fn default() -> Self {
        KickEffortParams {
            a: 30.0,
            b: 4.0,
            c: 8.0,
            d: 6.0,
            e: 0.7,
        }
    }
}

/// Eq. 3.8: effort = A + B·d_bi − C·v_t + D·(E − d_pi).
///
/// The report writes |v_t| but says a passer driving toward the target kicks slower and one
/// driving away kicks faster, which needs the sign: `passer_speed_toward_mps` is the passer's
/// velocity projected on the pass direction.
pub fn kick_effort(
    p: &KickEffortParams,
    d_bi_m: f64,
    passer_speed_toward_mps: f64,
    d_pi_m: f64,
) -> f64 {
    (p.a + p.b * d_bi_m - p.c * passer_speed_toward_mps + p.d * (p.e - d_pi_m)).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_3_8_hand_worked() {
        let p = KickEffortParams::default();
        // 30 + 4·4 − 8·0.5 + 6·(0.7 − 1.5) = 30 + 16 − 4 − 4.8 = 37.2
        assert!((kick_effort(&p, 4.0, 0.5, 1.5) - 37.2).abs() < 1e-12);
        // A pusher within E of the intercept gets a faster pass (§3.6).
        assert!(kick_effort(&p, 4.0, 0.0, 0.3) > kick_effort(&p, 4.0, 0.0, 0.7));
        // Driving away from the target kicks harder.
        assert!(kick_effort(&p, 4.0, -1.0, 1.0) > kick_effort(&p, 4.0, 1.0, 1.0));
        // Never negative.
        assert_eq!(kick_effort(&p, 0.0, 0.0, 50.0), 0.0);
    }
}
