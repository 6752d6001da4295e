//! What the automatic referee sees of the world, the same for both drivers: the world's ground
//! truth as the sim server publishes it (`WorldSnapshot`), looked at every
//! `REFEREE_LOOK_EVERY_STEPS` world steps. The lab's games take the snapshot from their own world;
//! the RefBox emulator reads it off the bus. Who touched the ball last is the world's own record
//! (`World::ball.last_touch`), so throw-ins and corners go against the same team in both.

use dynpush_proto::world::WorldSnapshot;
use dynpush_proto::Team;

use super::autoref::{AutoRef, Look, Whistle};
use crate::geom::Vec2;

/// The referee looks at the world every this many 1 ms steps (100 Hz): the sim server publishes
/// ground truth at this rate by default and the lab's games look at it as often.
pub const REFEREE_LOOK_EVERY_STEPS: u64 = 10;

impl AutoRef {
    /// One look at a snapshot of the world at game time `t_s`.
    pub fn look_at_world(&mut self, t_s: f64, w: &WorldSnapshot) -> Whistle {
        let robots: Vec<(Team, Vec2)> = w
            .robots
            .iter()
            .map(|r| (r.team, Vec2::new(r.x_m, r.y_m)))
            .collect();
        let team_of = |i: u16| robots.get(usize::from(i)).map(|r| r.0);
        self.look(&Look {
            t_s,
            ball: Vec2::new(w.ball.x_m, w.ball.y_m),
            robots: &robots,
            holder: w.ball_holder.map(usize::from),
            last_touch: w.last_touch.and_then(team_of),
        })
    }
}

#[cfg(test)]
mod tests {
    use dynpush_proto::world::{BallState, RobotState};

    use super::*;
    use crate::field::Field;

    fn robot(team: Team, id: u8, x: f64, y: f64) -> RobotState {
        RobotState {
            team,
            id,
            x_m: x,
            y_m: y,
            heading_rad: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
            omega_radps: 0.0,
        }
    }

    fn world(t_s: f64, ball: Vec2, last_touch: Option<u16>) -> WorldSnapshot {
        WorldSnapshot {
            t_us: crate::clock::s_to_micros(t_s),
            ball: BallState {
                x_m: ball.x,
                y_m: ball.y,
                vx_mps: 0.0,
                vy_mps: 0.0,
            },
            // A2 kicked from midfield; B3 stands by the side line where the ball goes out.
            robots: vec![robot(Team::A, 2, 0.0, 0.0), robot(Team::B, 3, 6.0, 1.0)],
            obstacles: Vec::new(),
            ball_holder: None,
            last_touch,
        }
    }

    fn throw_in_after(last_touch: Option<u16>) -> Vec<String> {
        let mut r = AutoRef::new(Field::MSL2014, 600.0);
        r.look_at_world(1.0, &world(1.0, Vec2::ZERO, None));
        r.look_at_world(3.0, &world(3.0, Vec2::ZERO, None));
        let out = Vec2::new(6.3, 1.0);
        r.look_at_world(4.0, &world(4.0, out, last_touch))
            .changes
            .iter()
            .filter_map(|c| match c {
                crate::refbox::Change::Command { command, team, .. } => Some(match team {
                    Some(t) => format!("{} {t}", command.wire()),
                    None => command.wire(),
                }),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn the_throw_in_goes_against_the_last_toucher_not_the_nearest_robot() {
        assert_eq!(throw_in_after(Some(0)), ["STOP", "THROWIN B"]);
        assert_eq!(throw_in_after(Some(1)), ["STOP", "THROWIN A"]);
        // Nobody touched it (a world that does not say): the nearest robot stands in.
        assert_eq!(throw_in_after(None), ["STOP", "THROWIN A"]);
    }
}
