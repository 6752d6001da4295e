//! The safe state when the hardware goes quiet (docs/src/architecture/hardware.md): a robot
//! whose wheels or camera stopped reporting is driving blind, so it stops (no speed, handler off,
//! no kick) until both streams are back. Silence is measured on the brain's own clock, from the
//! tick a stream's last frame arrived, so a driver's clock does not matter.

use serde::{Deserialize, Serialize};

use crate::clock::Micros;

/// Odometry comes at 200 Hz: 100 ms is 20 frames in a row gone, far past any jitter, and at
/// the sim's top speed still under 0.25 m driven on the last command.
pub const ODOMETRY_SILENCE_US: Micros = 100_000;
/// Vision comes at 40–68 Hz on MSL robots: 500 ms is 20–34 frames gone. Odometry alone carries
/// the pose that long (the self-pose filter dead-reckons between frames), not longer.
pub const VISION_SILENCE_US: Micros = 500_000;

/// When each stream last delivered, and how often the robot went to its safe state.
#[derive(Debug, Clone, Default)]
pub struct SensorWatch {
    odometry_at: Option<Micros>,
    vision_at: Option<Micros>,
    safe: bool,
    stats: SensorWatchStats,
}

#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
pub struct SensorWatchStats {
    /// Times the robot stopped because odometry went silent.
    pub odometry_silences: u32,
    /// Times the robot stopped because vision went silent.
    pub vision_silences: u32,
    /// Whether it is in its safe state now.
    pub safe_state: bool,
}

impl SensorWatch {
    /// A tick's arrivals: `odometry` and `vision` frames came in this tick.
    pub fn heard(&mut self, now: Micros, odometry: bool, vision: bool) {
        if odometry {
            self.odometry_at = Some(now);
        }
        if vision {
            self.vision_at = Some(now);
        }
    }

    /// Whether the robot must stand in its safe state at `now`. A stream never heard is not a
    /// silence (the robot is not localised yet and halts for that reason); one that spoke and
    /// stopped is.
    pub fn safe(&mut self, now: Micros) -> bool {
        let quiet = |at: Option<Micros>, limit: Micros| at.is_some_and(|t| now > t + limit);
        let odometry = quiet(self.odometry_at, ODOMETRY_SILENCE_US);
        let vision = quiet(self.vision_at, VISION_SILENCE_US);
        let safe = odometry || vision;
        if safe && !self.safe {
            if odometry {
                self.stats.odometry_silences += 1;
            } else {
                self.stats.vision_silences += 1;
            }
        }
        self.safe = safe;
        self.stats.safe_state = safe;
        safe
    }

    pub fn stats(&self) -> SensorWatchStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stream_that_stops_brings_the_safe_state_and_its_return_ends_it() {
        let mut w = SensorWatch::default();
        assert!(!w.safe(1_000_000), "never heard is not silence");
        w.heard(0, true, true);
        assert!(!w.safe(ODOMETRY_SILENCE_US));
        // Vision keeps coming, odometry stops.
        w.heard(50_000, false, true);
        assert!(w.safe(ODOMETRY_SILENCE_US + 1));
        assert!(w.safe(150_000), "still silent: counted once");
        assert_eq!(w.stats().odometry_silences, 1);
        w.heard(450_000, true, true);
        assert!(!w.safe(450_000));
        assert!(!w.stats().safe_state);
        // Odometry keeps coming, vision stops.
        for t in (450_000..=1_000_000).step_by(5_000) {
            w.heard(t, true, false);
        }
        assert!(w.safe(450_000 + VISION_SILENCE_US + 1));
        assert_eq!(w.stats().vision_silences, 1);
        assert!(w.stats().safe_state);
    }
}
