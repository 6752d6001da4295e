//! The world side of perception: what each robot's camera and wheel encoders would report,
//! with noise, misses, occlusion and latency. The robot side (filters) lives in `fusion`.

mod odometry;
mod vision;

pub use odometry::OdometrySensor;
pub use vision::VisionSensor;

use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};

use crate::delay_line::DelayLine;
use crate::params::WorldParams;
use crate::world::World;

#[derive(Debug, Clone, PartialEq)]
pub enum SensorFrame {
    Vision(VisionFrame),
    Odometry(OdometryFrame),
}

/// A frame for one robot (by index), in flight until its delivery time.
#[derive(Debug, Clone, PartialEq)]
pub struct Delivery {
    pub robot: usize,
    pub frame: SensorFrame,
}

/// Frames in flight, each due at its capture time plus the sensor's latency.
pub type InFlight = DelayLine<Delivery>;

/// The sensors of every robot in a world.
#[derive(Debug, Clone)]
pub struct Sensors {
    vision: Vec<VisionSensor>,
    odometry: Vec<OdometrySensor>,
}

impl Sensors {
    /// Every robot with the same sensors.
    pub fn new(params: &WorldParams, robots: usize, seed: u64) -> Self {
        Self::each(&vec![params; robots], seed)
    }

    /// Robot `i` with the sensors of `params[i]` (its team's profile).
    pub fn each(params: &[&WorldParams], seed: u64) -> Self {
        Sensors {
            vision: (params.iter().enumerate())
                .map(|(i, p)| VisionSensor::new(&p.vision, seed, i))
                .collect(),
            odometry: (params.iter().enumerate())
                .map(|(i, p)| OdometrySensor::new(&p.odometry, seed, i))
                .collect(),
        }
    }

    /// Samples the world as it is now into `out`, each frame due at its delivery time.
    pub fn sample(&mut self, world: &World, out: &mut InFlight) {
        for (i, s) in self.vision.iter_mut().enumerate() {
            if let Some((at, f)) = s.sample(world, i) {
                out.push(
                    at,
                    Delivery {
                        robot: i,
                        frame: SensorFrame::Vision(f),
                    },
                );
            }
        }
        for (i, s) in self.odometry.iter_mut().enumerate() {
            if let Some((at, f)) = s.sample(world, i) {
                out.push(
                    at,
                    Delivery {
                        robot: i,
                        frame: SensorFrame::Odometry(f),
                    },
                );
            }
        }
    }
}
