//! What a decoded frame must be besides well-formed: every number finite, positions on (or
//! near) a field, speeds and efforts a robot could have, and its own timestamps near the
//! envelope's. A frame that fails is rejected and counted by kind (`non_finite`, `off_field`,
//! `out_of_range`, `bad_time`), so one corrupt or hostile datagram can never reach a filter.

/// Farthest a position may lie from the centre spot along either axis: the largest MSL field
/// (22 × 14 m) with its run-off area and a margin.
pub const MAX_POS_M: f64 = 20.0;
/// Fastest anything on the field moves (the ball just after a kick, 8 m/s, with a margin).
pub const MAX_SPEED_MPS: f64 = 20.0;
/// Fastest a robot turns.
pub const MAX_OMEGA_RADPS: f64 = 50.0;
/// Largest kick effort a command may carry (eq. 3.8 gives 0–100).
pub const MAX_KICK_EFFORT: f64 = 255.0;
/// Largest uncertainty a share may claim (a σ beyond the field is no estimate).
pub const MAX_SIGMA: f64 = 100.0;
/// How far a body's own timestamp may lie from its envelope's: a vision frame is captured
/// 10–20 ms before it is sent, a share's estimates are a tick old; a minute is generous.
pub const MAX_STAMP_SKEW_US: u64 = 60_000_000;

#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {kind}")]
pub struct Implausible {
    pub kind: &'static str,
    pub field: &'static str,
}

/// The check each wire type passes after decoding; `stamp_us` is its envelope's.
pub trait Plausible {
    fn check(&self, stamp_us: u64) -> Result<(), Implausible>;
}

pub(crate) fn bad(kind: &'static str, field: &'static str) -> Implausible {
    Implausible { kind, field }
}

pub(crate) fn finite(field: &'static str, v: f64) -> Result<(), Implausible> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(bad("non_finite", field))
    }
}

pub(crate) fn position(field: &'static str, x: f64, y: f64) -> Result<(), Implausible> {
    finite(field, x)?;
    finite(field, y)?;
    if x.abs() > MAX_POS_M || y.abs() > MAX_POS_M {
        return Err(bad("off_field", field));
    }
    Ok(())
}

pub(crate) fn within(field: &'static str, v: f64, lo: f64, hi: f64) -> Result<(), Implausible> {
    finite(field, v)?;
    if !(lo..=hi).contains(&v) {
        return Err(bad("out_of_range", field));
    }
    Ok(())
}

pub(crate) fn speed(field: &'static str, vx: f64, vy: f64) -> Result<(), Implausible> {
    within(field, vx, -MAX_SPEED_MPS, MAX_SPEED_MPS)?;
    within(field, vy, -MAX_SPEED_MPS, MAX_SPEED_MPS)
}

pub(crate) fn time(field: &'static str, t_us: u64, stamp_us: u64) -> Result<(), Implausible> {
    if t_us.abs_diff(stamp_us) > MAX_STAMP_SKEW_US {
        return Err(bad("bad_time", field));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checks_name_what_failed() {
        assert_eq!(position("p", 0.0, f64::NAN).unwrap_err().kind, "non_finite");
        assert_eq!(position("p", 25.0, 0.0).unwrap_err().kind, "off_field");
        assert!(position("p", -19.0, 19.0).is_ok());
        assert_eq!(
            within("k", 300.0, 0.0, MAX_KICK_EFFORT).unwrap_err().kind,
            "out_of_range"
        );
        assert_eq!(
            time("t", 0, MAX_STAMP_SKEW_US + 1).unwrap_err().kind,
            "bad_time"
        );
        assert!(time("t", 5, MAX_STAMP_SKEW_US).is_ok());
        assert_eq!(
            speed("v", 1.0, f64::INFINITY).unwrap_err().to_string(),
            "v: non_finite"
        );
    }
}
