//! Every physical and sensor parameter of the world, typed, with documented defaults.
//!
//! A scenario may override any of them in its `[params]` table, section by section
//! (`[params.ball] a_roll_mps2 = 0.5`); unknown keys are errors, so a typo never silently falls
//! back to a default.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorldParams {
    pub ball: BallParams,
    pub robot: RobotParams,
    pub contact: ContactParams,
    pub kicker: KickerParams,
    pub handler: HandlerParams,
    pub vision: VisionParams,
    pub odometry: OdometryParams,
    pub obstacle: ObstacleParams,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BallParams {
    /// FIFA size-5 ball.
    pub radius_m: f64,
    pub mass_kg: f64,
    /// Rolling deceleration on MSL carpet (docs/src/architecture/world.md; the report's −0.089 is not in m/s²).
    pub a_roll_mps2: f64,
    /// Per-run factor on `a_roll_mps2`, drawn uniformly in this range and unknown to the robots,
    /// which must estimate it online. `[1.0, 1.0]` disables it.
    pub a_roll_factor: [f64; 2],
}

impl Default for BallParams {
    fn default() -> Self {
        BallParams {
            radius_m: 0.11,
            mass_kg: 0.43,
            a_roll_mps2: 0.6,
            a_roll_factor: [1.0, 1.0],
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotParams {
    pub v_max_mps: f64,
    pub a_max_mps2: f64,
    pub omega_max_radps: f64,
    pub alpha_max_radps2: f64,
    /// From a velocity command to the wheels acting on it.
    pub actuation_delay_ms: f64,
    /// Centre to each flat face: the report's "baseplate radius" (§3.3).
    pub face_distance_m: f64,
    /// The corners between faces are cut by this much along each face (an octagon).
    pub chamfer_m: f64,
    /// Half width of the ball-handler mouth on the front face.
    pub mouth_half_width_m: f64,
    /// How deep the held ball sits inside the front face line.
    pub mouth_depth_m: f64,
}

impl Default for RobotParams {
    fn default() -> Self {
        RobotParams {
            v_max_mps: 2.5,
            a_max_mps2: 3.0,
            omega_max_radps: 6.0,
            alpha_max_radps2: 15.0,
            actuation_delay_ms: 4.0,
            face_distance_m: 0.25,
            chamfer_m: 0.08,
            mouth_half_width_m: 0.09,
            mouth_depth_m: 0.03,
        }
    }
}

impl RobotParams {
    /// Radius of the circle around the footprint: used for robot–robot, robot–obstacle and
    /// robot–goal separation, so footprints can never overlap.
    pub fn body_radius_m(&self) -> f64 {
        self.face_distance_m
            .hypot(self.face_distance_m - self.chamfer_m)
    }
}

/// Which law a robot's housing obeys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// Restitution on the relative normal velocity, Coulomb friction (docs/src/architecture/world.md).
    #[default]
    Physics,
    /// The report's superposition (eq. 3.2–3.4): for checking the report's planner against
    /// the world it was tuned in, not for anything else.
    Report,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContactParams {
    /// The law of ball–housing impacts; posts, nets and obstacles always use `physics`.
    pub model: ContactModel,
    /// Coefficient of restitution of the ball on the foam housing (report §3.2.1: 0.71).
    pub restitution: f64,
    /// Coulomb friction between ball and housing.
    pub friction_mu: f64,
    /// Restitution on goal posts and opponent robots.
    pub post_restitution: f64,
    /// Restitution on the goal net (it swallows the ball).
    pub net_restitution: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            model: ContactModel::Physics,
            restitution: 0.71,
            friction_mu: 0.1,
            post_restitution: 0.5,
            net_restitution: 0.1,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KickerParams {
    /// Linear calibration from kick effort (0..=100) to ball speed.
    pub speed_per_effort_mps: f64,
    pub speed_offset_mps: f64,
    pub max_speed_mps: f64,
    /// 1-σ error of the kick direction.
    pub direction_sigma_deg: f64,
    /// 1-σ relative error of the kick speed.
    pub speed_sigma_rel: f64,
    /// Capacitor recharge between kicks.
    pub recharge_s: f64,
}

impl Default for KickerParams {
    fn default() -> Self {
        KickerParams {
            speed_per_effort_mps: 0.08,
            speed_offset_mps: 0.0,
            max_speed_mps: 8.0,
            direction_sigma_deg: 1.5,
            speed_sigma_rel: 0.03,
            recharge_s: 0.5,
        }
    }
}

impl KickerParams {
    /// Ball speed (before noise) for a kick effort.
    pub fn speed_for_effort(&self, effort: f64) -> f64 {
        (self.speed_offset_mps + self.speed_per_effort_mps * effort).clamp(0.0, self.max_speed_mps)
    }

    /// The effort a robot asks for to get `speed`, through the same calibration.
    pub fn effort_for_speed(&self, speed_mps: f64) -> f64 {
        if self.speed_per_effort_mps <= 0.0 {
            return 0.0;
        }
        ((speed_mps.min(self.max_speed_mps) - self.speed_offset_mps) / self.speed_per_effort_mps)
            .clamp(0.0, 100.0)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HandlerParams {
    /// A ball faster than this relative to the mouth bounces off instead of being caught.
    pub capture_speed_mps: f64,
    /// How far in front of the mouth the handler's wheels reach.
    pub capture_reach_m: f64,
    /// After a kick or release the handler cannot catch for this long.
    pub release_block_s: f64,
}

impl Default for HandlerParams {
    fn default() -> Self {
        HandlerParams {
            capture_speed_mps: 1.5,
            capture_reach_m: 0.03,
            release_block_s: 0.3,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VisionParams {
    /// Omnivision frame rate (report §2.2.1: ≈68 Hz).
    pub rate_hz: f64,
    pub latency_min_ms: f64,
    pub latency_max_ms: f64,
    pub pose_sigma_m: f64,
    pub pose_sigma_deg: f64,
    /// Ball noise across the viewing ray: base + per metre of distance.
    pub ball_across_sigma_m: f64,
    pub ball_across_sigma_per_m: f64,
    /// Ball noise along the viewing ray (range through the mirror is the worst measured).
    pub ball_along_sigma_m: f64,
    pub ball_along_sigma_per_m: f64,
    pub obstacle_sigma_m: f64,
    pub obstacle_sigma_per_m: f64,
    pub range_m: f64,
    /// Fraction of frames in which the ball is not found although visible.
    pub miss_rate: f64,
    /// Fraction of frames in which self-localisation fails.
    pub pose_miss_rate: f64,
    /// Switch all vision noise off (exact measurements), for physics tests.
    pub noise: bool,
}

impl Default for VisionParams {
    fn default() -> Self {
        VisionParams {
            rate_hz: 68.0,
            latency_min_ms: 10.0,
            latency_max_ms: 20.0,
            pose_sigma_m: 0.02,
            pose_sigma_deg: 0.5,
            ball_across_sigma_m: 0.01,
            ball_across_sigma_per_m: 0.02,
            ball_along_sigma_m: 0.01,
            ball_along_sigma_per_m: 0.1,
            obstacle_sigma_m: 0.02,
            obstacle_sigma_per_m: 0.02,
            range_m: 8.0,
            miss_rate: 0.03,
            pose_miss_rate: 0.01,
            noise: true,
        }
    }
}

impl VisionParams {
    /// 1-σ of a ball seen at `distance_m`: (along the ray, across it).
    /// An obstacle's σ per axis at `distance_m` from the camera.
    pub fn obstacle_sigma(&self, distance_m: f64) -> f64 {
        self.obstacle_sigma_m + self.obstacle_sigma_per_m * distance_m
    }

    pub fn ball_sigma(&self, distance_m: f64) -> (f64, f64) {
        (
            self.ball_along_sigma_m + self.ball_along_sigma_per_m * distance_m,
            self.ball_across_sigma_m + self.ball_across_sigma_per_m * distance_m,
        )
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OdometryParams {
    pub rate_hz: f64,
    pub latency_ms: f64,
    /// Wheel-slip noise, relative to speed, plus a floor.
    pub vel_sigma_rel: f64,
    pub vel_sigma_mps: f64,
    pub omega_sigma_radps: f64,
    pub noise: bool,
}

impl Default for OdometryParams {
    fn default() -> Self {
        OdometryParams {
            rate_hz: 200.0,
            latency_ms: 1.0,
            vel_sigma_rel: 0.02,
            vel_sigma_mps: 0.005,
            omega_sigma_radps: 0.01,
            noise: true,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObstacleParams {
    /// Opponent robots standing in as obstacles are cylinders of this radius.
    pub radius_m: f64,
}

impl Default for ObstacleParams {
    fn default() -> Self {
        ObstacleParams { radius_m: 0.25 }
    }
}

/// Why a parameter set cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {reason}")]
pub struct ParamError {
    pub key: &'static str,
    pub reason: String,
}

impl WorldParams {
    /// Values that parse but make no physical sense are rejected here, not found as NaNs later.
    pub fn validate(&self) -> Result<(), ParamError> {
        fn pos(key: &'static str, v: f64) -> Result<(), ParamError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ParamError {
                    key,
                    reason: format!("must be a positive number, got {v}"),
                })
            }
        }
        fn non_neg(key: &'static str, v: f64) -> Result<(), ParamError> {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(ParamError {
                    key,
                    reason: format!("must be ≥ 0, got {v}"),
                })
            }
        }
        fn unit(key: &'static str, v: f64) -> Result<(), ParamError> {
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(ParamError {
                    key,
                    reason: format!("must lie in [0, 1], got {v}"),
                })
            }
        }
        pos("params.ball.radius_m", self.ball.radius_m)?;
        pos("params.ball.mass_kg", self.ball.mass_kg)?;
        non_neg("params.ball.a_roll_mps2", self.ball.a_roll_mps2)?;
        let [lo, hi] = self.ball.a_roll_factor;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
            return Err(ParamError {
                key: "params.ball.a_roll_factor",
                reason: format!("must be [lo, hi] with 0 < lo ≤ hi, got [{lo}, {hi}]"),
            });
        }
        let r = &self.robot;
        pos("params.robot.v_max_mps", r.v_max_mps)?;
        pos("params.robot.a_max_mps2", r.a_max_mps2)?;
        pos("params.robot.omega_max_radps", r.omega_max_radps)?;
        pos("params.robot.alpha_max_radps2", r.alpha_max_radps2)?;
        non_neg("params.robot.actuation_delay_ms", r.actuation_delay_ms)?;
        pos("params.robot.face_distance_m", r.face_distance_m)?;
        if r.face_distance_m > 0.26 {
            return Err(ParamError {
                key: "params.robot.face_distance_m",
                reason: "the footprint must fit in 0.52 × 0.52 m".into(),
            });
        }
        if !(r.chamfer_m >= 0.0 && r.chamfer_m < r.face_distance_m) {
            return Err(ParamError {
                key: "params.robot.chamfer_m",
                reason: "must lie in [0, face_distance_m)".into(),
            });
        }
        if !(r.mouth_half_width_m > 0.0 && r.mouth_half_width_m <= r.face_distance_m - r.chamfer_m)
        {
            return Err(ParamError {
                key: "params.robot.mouth_half_width_m",
                reason: "the mouth must lie on the front face".into(),
            });
        }
        non_neg("params.robot.mouth_depth_m", r.mouth_depth_m)?;
        unit("params.contact.restitution", self.contact.restitution)?;
        non_neg("params.contact.friction_mu", self.contact.friction_mu)?;
        unit(
            "params.contact.post_restitution",
            self.contact.post_restitution,
        )?;
        unit(
            "params.contact.net_restitution",
            self.contact.net_restitution,
        )?;
        non_neg(
            "params.kicker.speed_per_effort_mps",
            self.kicker.speed_per_effort_mps,
        )?;
        non_neg("params.kicker.max_speed_mps", self.kicker.max_speed_mps)?;
        non_neg(
            "params.kicker.direction_sigma_deg",
            self.kicker.direction_sigma_deg,
        )?;
        non_neg("params.kicker.speed_sigma_rel", self.kicker.speed_sigma_rel)?;
        non_neg("params.kicker.recharge_s", self.kicker.recharge_s)?;
        non_neg(
            "params.handler.capture_speed_mps",
            self.handler.capture_speed_mps,
        )?;
        non_neg(
            "params.handler.capture_reach_m",
            self.handler.capture_reach_m,
        )?;
        let v = &self.vision;
        pos("params.vision.rate_hz", v.rate_hz)?;
        non_neg("params.vision.latency_min_ms", v.latency_min_ms)?;
        if !v.latency_max_ms.is_finite() || v.latency_max_ms < v.latency_min_ms {
            return Err(ParamError {
                key: "params.vision.latency_max_ms",
                reason: "must be ≥ latency_min_ms".into(),
            });
        }
        pos("params.vision.range_m", v.range_m)?;
        unit("params.vision.miss_rate", v.miss_rate)?;
        unit("params.vision.pose_miss_rate", v.pose_miss_rate)?;
        pos("params.odometry.rate_hz", self.odometry.rate_hz)?;
        non_neg("params.odometry.latency_ms", self.odometry.latency_ms)?;
        pos("params.obstacle.radius_m", self.obstacle.radius_m)?;
        // Absurdly large values are errors too: each would make a run meaningless (a robot
        // faster than any ball), endless (a sensor at a MHz) or its frames huge.
        let (b, k, o) = (&self.ball, &self.kicker, &self.odometry);
        for (key, value, max) in [
            ("params.ball.radius_m", b.radius_m, 1.0),
            ("params.ball.mass_kg", b.mass_kg, 10.0),
            ("params.ball.a_roll_mps2", b.a_roll_mps2, 10.0),
            ("params.ball.a_roll_factor", b.a_roll_factor[1], 10.0),
            ("params.robot.v_max_mps", r.v_max_mps, 10.0),
            ("params.robot.a_max_mps2", r.a_max_mps2, 50.0),
            ("params.robot.omega_max_radps", r.omega_max_radps, 50.0),
            ("params.robot.alpha_max_radps2", r.alpha_max_radps2, 500.0),
            (
                "params.robot.actuation_delay_ms",
                r.actuation_delay_ms,
                1000.0,
            ),
            ("params.contact.friction_mu", self.contact.friction_mu, 10.0),
            (
                "params.kicker.speed_per_effort_mps",
                k.speed_per_effort_mps,
                1.0,
            ),
            ("params.kicker.max_speed_mps", k.max_speed_mps, 15.0),
            (
                "params.kicker.direction_sigma_deg",
                k.direction_sigma_deg,
                90.0,
            ),
            ("params.kicker.speed_sigma_rel", k.speed_sigma_rel, 1.0),
            ("params.kicker.recharge_s", k.recharge_s, 60.0),
            (
                "params.handler.capture_speed_mps",
                self.handler.capture_speed_mps,
                20.0,
            ),
            (
                "params.handler.capture_reach_m",
                self.handler.capture_reach_m,
                1.0,
            ),
            ("params.vision.rate_hz", v.rate_hz, 1000.0),
            ("params.vision.latency_max_ms", v.latency_max_ms, 1000.0),
            ("params.vision.range_m", v.range_m, 50.0),
            ("params.odometry.rate_hz", o.rate_hz, 1000.0),
            ("params.odometry.latency_ms", o.latency_ms, 1000.0),
            ("params.obstacle.radius_m", self.obstacle.radius_m, 2.0),
        ] {
            if value > max {
                return Err(ParamError {
                    key,
                    reason: format!("must be at most {max}, got {value}"),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_the_design() {
        let p = WorldParams::default();
        p.validate().unwrap();
        assert_eq!(p.contact.restitution, 0.71);
        assert_eq!(p.ball.radius_m, 0.11);
        assert!(p.robot.body_radius_m() < 0.52_f64.hypot(0.52) / 2.0);
    }

    #[test]
    fn kicker_calibration_inverts() {
        let k = KickerParams::default();
        for s in [0.5, 2.0, 5.0, 7.9] {
            assert!((k.speed_for_effort(k.effort_for_speed(s)) - s).abs() < 1e-9);
        }
        assert_eq!(k.speed_for_effort(1000.0), k.max_speed_mps);
    }

    #[test]
    fn absurd_values_are_rejected_by_key() {
        let mut p = WorldParams::default();
        p.vision.rate_hz = 1e9;
        assert_eq!(p.validate().unwrap_err().key, "params.vision.rate_hz");
        let mut p = WorldParams::default();
        p.robot.v_max_mps = f64::INFINITY;
        assert_eq!(p.validate().unwrap_err().key, "params.robot.v_max_mps");
        let mut p = WorldParams::default();
        p.ball.a_roll_factor = [1.0, 1e6];
        assert_eq!(p.validate().unwrap_err().key, "params.ball.a_roll_factor");
    }

    #[test]
    fn unknown_keys_are_rejected() {
        let t: toml::Table = toml::from_str("[ball]\nradius = 0.1").unwrap();
        let e = toml::Value::Table(t).try_into::<WorldParams>().unwrap_err();
        assert!(e.to_string().contains("unknown field `radius`"), "{e}");
    }
}
