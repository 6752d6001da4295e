//! A robot's calibration (docs/src/guide/robot-config.md#calibration): how its camera sits on it,
//! how its wheels mis-measure, what its kicker does with an effort, and its own speed limits.
//! A file per robot, checked key by key. The brain applies it to what the hardware reports and
//! to what it commands; the sim can give a robot the same imperfections (`distort_*`, the exact
//! inverses), so that a drill shows what an uncalibrated robot costs.

use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::sim_to_robot::{OdometryFrame, PoseMsg, VisionFrame};
use serde::{Deserialize, Serialize};

use crate::geom::{wrap_angle, Vec2};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    #[serde(default)]
    pub camera: Camera,
    #[serde(default)]
    pub odometry: Odometry,
    #[serde(default)]
    pub kicker: Kicker,
    #[serde(default)]
    pub limits: Limits,
}

/// Where the omnivision camera sits: its centre in the robot frame (x forward, y left) and its
/// yaw against the robot's x axis. Self-localisation finds the camera's pose, not the robot's.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    #[serde(default)]
    pub offset_m: [f64; 2],
    #[serde(default)]
    pub rotation_rad: f64,
}

/// What the wheels report over what the robot does, per axis (vx, vy, ω): a worn wheel or a
/// wrong radius makes it 0.95 or 1.05.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Odometry {
    pub scale: [f64; 3],
}

impl Default for Odometry {
    fn default() -> Self {
        Odometry {
            scale: [1.0, 1.0, 1.0],
        }
    }
}

/// The kicker's table: rows `[effort, effort to send]`, the effort the brain asks for (report
/// eq. 3.8 units, the nominal kicker's) and the effort that gives this robot's kicker the same
/// ball speed, measured on the robot. Between rows linear; empty: the nominal kicker.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Kicker {
    #[serde(default)]
    pub table: Vec<[f64; 2]>,
}

/// The robot's own limits, under the scenario's: a robot with a weaker motor or a software cap.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    pub speed_mps: Option<f64>,
    pub omega_radps: Option<f64>,
}

impl Calibration {
    /// Reads and checks a calibration file; the error names the file and the key.
    pub fn parse(source: &str, text: &str) -> Result<Calibration, String> {
        let c: Calibration = toml::from_str(text).map_err(|e| format!("{source}: {e}"))?;
        c.check().map_err(|e| format!("{source}: {e}"))?;
        Ok(c)
    }

    fn check(&self) -> Result<(), String> {
        let within = |key: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(format!("{key} = {v}: must be within {lo}..={hi}"))
            }
        };
        for (k, v) in ["x", "y"].iter().zip(self.camera.offset_m) {
            within(&format!("camera.offset_m ({k})"), v, -0.5, 0.5)?;
        }
        within("camera.rotation_rad", self.camera.rotation_rad, -0.5, 0.5)?;
        for (k, v) in ["vx", "vy", "omega"].iter().zip(self.odometry.scale) {
            within(&format!("odometry.scale ({k})"), v, 0.5, 2.0)?;
        }
        let t = &self.kicker.table;
        if t.len() == 1 {
            return Err("kicker.table: at least two rows, or none".into());
        }
        for row in t {
            within("kicker.table (effort)", row[0], 0.0, 100.0)?;
            within("kicker.table (effort to send)", row[1], 0.0, 100.0)?;
        }
        if t.windows(2)
            .any(|w| w[1][0] <= w[0][0] || w[1][1] <= w[0][1])
        {
            return Err("kicker.table: both columns must increase row by row".into());
        }
        if let Some(v) = self.limits.speed_mps {
            within("limits.speed_mps", v, 0.1, 10.0)?;
        }
        if let Some(v) = self.limits.omega_radps {
            within("limits.omega_radps", v, 0.1, 20.0)?;
        }
        Ok(())
    }

    /// The robot's pose from the camera's: heading less the camera's yaw, position less the
    /// camera's offset turned into the field.
    pub fn vision(&self, f: &VisionFrame) -> VisionFrame {
        let mut out = f.clone();
        out.self_pose = f.self_pose.map(|p| {
            let heading = wrap_angle(p.heading_rad - self.camera.rotation_rad);
            let off = Vec2::new(self.camera.offset_m[0], self.camera.offset_m[1]).rotated(heading);
            PoseMsg {
                x_m: p.x_m - off.x,
                y_m: p.y_m - off.y,
                heading_rad: heading,
            }
        });
        out
    }

    /// The camera's pose from the robot's (what an uncalibrated robot's vision reports).
    pub fn distort_vision(&self, f: &VisionFrame) -> VisionFrame {
        let mut out = f.clone();
        out.self_pose = f.self_pose.map(|p| {
            let off =
                Vec2::new(self.camera.offset_m[0], self.camera.offset_m[1]).rotated(p.heading_rad);
            PoseMsg {
                x_m: p.x_m + off.x,
                y_m: p.y_m + off.y,
                heading_rad: wrap_angle(p.heading_rad + self.camera.rotation_rad),
            }
        });
        out
    }

    /// What the robot did, from what its wheels reported.
    pub fn odometry(&self, f: &OdometryFrame) -> OdometryFrame {
        let [sx, sy, sw] = self.odometry.scale;
        OdometryFrame {
            vx_mps: f.vx_mps / sx,
            vy_mps: f.vy_mps / sy,
            omega_radps: f.omega_radps / sw,
            ..*f
        }
    }

    /// What the wheels report of what the robot did.
    pub fn distort_odometry(&self, f: &OdometryFrame) -> OdometryFrame {
        let [sx, sy, sw] = self.odometry.scale;
        OdometryFrame {
            vx_mps: f.vx_mps * sx,
            vy_mps: f.vy_mps * sy,
            omega_radps: f.omega_radps * sw,
            ..*f
        }
    }

    /// The command the hardware gets: the kick effort through the table, the speeds under the
    /// robot's limits (the direction kept).
    pub fn command(&self, c: RobotCommand) -> RobotCommand {
        let mut out = c;
        if c.kick_effort > 0.0 {
            out.kick_effort = through(&self.kicker.table, c.kick_effort, false);
        }
        if let Some(max) = self.limits.speed_mps {
            let v = Vec2::new(c.vx_mps, c.vy_mps);
            let n = v.norm();
            if n > max {
                out.vx_mps = c.vx_mps * max / n;
                out.vy_mps = c.vy_mps * max / n;
            }
        }
        if let Some(max) = self.limits.omega_radps {
            out.omega_radps = c.omega_radps.clamp(-max, max);
        }
        out
    }

    /// The effort this robot's kicker acts with when it is sent `sent`: the nominal kicker's
    /// equivalent, by the table read backwards.
    pub fn distort_kick(&self, sent: f64) -> f64 {
        if sent > 0.0 {
            through(&self.kicker.table, sent, true)
        } else {
            sent
        }
    }
}

/// `x` through the table's first column to its second (`backwards`: second to first), linear
/// between rows and beyond the ends on the nearest two rows, kept within 0..=100.
fn through(table: &[[f64; 2]], x: f64, backwards: bool) -> f64 {
    if table.len() < 2 {
        return x;
    }
    let (i, o) = if backwards { (1, 0) } else { (0, 1) };
    let k = table
        .windows(2)
        .position(|w| x <= w[1][i])
        .unwrap_or(table.len() - 2);
    let (a, b) = (table[k], table[k + 1]);
    let y = a[o] + (x - a[i]) * (b[o] - a[o]) / (b[i] - a[i]);
    y.clamp(0.0, 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = r#"
[camera]
offset_m = [0.05, -0.02]
rotation_rad = 0.06
[odometry]
scale = [1.05, 0.97, 1.02]
[kicker]
table = [[0.0, 0.0], [50.0, 60.0], [100.0, 100.0]]
[limits]
speed_mps = 1.6
"#;

    #[test]
    fn the_calibration_undoes_the_imperfections_it_describes() {
        let c = Calibration::parse("r2.toml", FILE).unwrap();
        let v = VisionFrame {
            capture_us: 1,
            self_pose: Some(PoseMsg {
                x_m: 1.0,
                y_m: -2.0,
                heading_rad: 3.1,
            }),
            ball: None,
            obstacles: vec![],
        };
        let back = c.vision(&c.distort_vision(&v)).self_pose.unwrap();
        let p = v.self_pose.unwrap();
        assert!((back.x_m - p.x_m).abs() < 1e-12 && (back.y_m - p.y_m).abs() < 1e-12);
        assert!(wrap_angle(back.heading_rad - p.heading_rad).abs() < 1e-12);
        let o = OdometryFrame {
            stamp_us: 1,
            vx_mps: 1.0,
            vy_mps: -0.5,
            omega_radps: 2.0,
            ball_held: false,
        };
        let back = c.odometry(&c.distort_odometry(&o));
        assert!((back.vx_mps - 1.0).abs() < 1e-12 && (back.omega_radps - 2.0).abs() < 1e-12);
        for e in [10.0, 50.0, 75.0, 100.0] {
            let sent = c.command(RobotCommand {
                kick_effort: e,
                ..RobotCommand::HALT
            });
            assert!((c.distort_kick(sent.kick_effort) - e).abs() < 1e-9, "{e}");
        }
        let fast = c.command(RobotCommand {
            vx_mps: 2.0,
            vy_mps: 2.0,
            ..RobotCommand::HALT
        });
        assert!((Vec2::new(fast.vx_mps, fast.vy_mps).norm() - 1.6).abs() < 1e-12);
        assert_eq!(fast.vx_mps, fast.vy_mps, "the direction is kept");
    }

    #[test]
    fn a_bad_file_is_refused_naming_its_key() {
        for (text, key) in [
            ("[camera]\nrotation_rad = 2.0\n", "camera.rotation_rad"),
            (
                "[odometry]\nscale = [1.0, 0.1, 1.0]\n",
                "odometry.scale (vy)",
            ),
            (
                "[kicker]\ntable = [[0.0, 0.0], [50.0, 40.0], [40.0, 90.0]]\n",
                "kicker.table",
            ),
            ("[kicker]\ntable = [[10.0, 20.0]]\n", "kicker.table"),
            ("[limits]\nspeed_mps = -1\n", "limits.speed_mps"),
            ("[camera]\noffset = [0.0, 0.0]\n", "offset"),
            ("[camera]\nrotation_rad = nan\n", "camera.rotation_rad"),
        ] {
            let e = Calibration::parse("r2.toml", text).unwrap_err();
            assert!(e.starts_with("r2.toml: ") && e.contains(key), "{text}: {e}");
        }
        assert_eq!(
            Calibration::parse("r.toml", "").unwrap(),
            Calibration {
                camera: Camera::default(),
                odometry: Odometry::default(),
                kicker: Kicker::default(),
                limits: Limits::default(),
            }
        );
    }
}
