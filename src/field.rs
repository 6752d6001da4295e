//! Field geometry. Field frame: origin at the centre spot, y along the length; the goal at +y is
//! the one attacked by team A in scenarios.

use serde::Serialize;

use crate::geom::Vec2;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Field {
    pub name: &'static str,
    /// Between the goal lines.
    pub length_m: f64,
    /// Between the side lines.
    pub width_m: f64,
    /// Inner distance between the posts.
    pub goal_width_m: f64,
    pub goal_depth_m: f64,
    pub post_radius_m: f64,
    /// Floor beyond the lines that robots may use.
    pub runoff_m: f64,
}

/// Which goal: the one at +y or the one at −y.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum GoalSide {
    #[serde(rename = "+y")]
    PlusY,
    #[serde(rename = "-y")]
    MinusY,
}

impl GoalSide {
    pub fn sign(self) -> f64 {
        match self {
            GoalSide::PlusY => 1.0,
            GoalSide::MinusY => -1.0,
        }
    }

    /// The goal on `p`'s side of the middle line (+y for a point on it).
    pub fn toward(p: Vec2) -> GoalSide {
        if p.y > 0.0 {
            GoalSide::PlusY
        } else {
            GoalSide::MinusY
        }
    }
}

impl Field {
    /// The 2014 MSL field the report's experiments ran on.
    pub const MSL2014: Field = Field {
        name: "msl2014",
        length_m: 18.0,
        width_m: 12.0,
        goal_width_m: 2.0,
        goal_depth_m: 0.6,
        post_radius_m: 0.06,
        runoff_m: 1.0,
    };

    pub const MSL2023: Field = Field {
        name: "msl2023",
        length_m: 22.0,
        width_m: 14.0,
        goal_width_m: 2.4,
        goal_depth_m: 0.6,
        post_radius_m: 0.06,
        runoff_m: 1.5,
    };

    pub const NAMES: [&'static str; 2] = ["msl2014", "msl2023"];

    pub fn by_name(name: &str) -> Option<Field> {
        match name {
            "msl2014" => Some(Field::MSL2014),
            "msl2023" => Some(Field::MSL2023),
            _ => None,
        }
    }

    pub fn half_length(&self) -> f64 {
        self.length_m / 2.0
    }

    pub fn half_width(&self) -> f64 {
        self.width_m / 2.0
    }

    /// Centre of the goal mouth on the goal line.
    pub fn goal_centre(&self, side: GoalSide) -> Vec2 {
        Vec2::new(0.0, side.sign() * self.half_length())
    }

    /// Centres of the two posts of a goal.
    pub fn posts(&self, side: GoalSide) -> [Vec2; 2] {
        let y = side.sign() * self.half_length();
        let x = self.goal_width_m / 2.0 + self.post_radius_m;
        [Vec2::new(-x, y), Vec2::new(x, y)]
    }

    /// Whether a point lies on the floor robots may use (inside the lines plus the run-off).
    pub fn on_floor(&self, p: Vec2) -> bool {
        p.x.abs() <= self.half_width() + self.runoff_m
            && p.y.abs() <= self.half_length() + self.runoff_m
    }

    /// The goal box (posts plus net) as an axis-aligned rectangle `(min, max)`: solid for robots.
    pub fn goal_box(&self, side: GoalSide) -> (Vec2, Vec2) {
        let hx = self.goal_width_m / 2.0 + 2.0 * self.post_radius_m;
        let y0 = side.sign() * self.half_length();
        let y1 = side.sign() * (self.half_length() + self.goal_depth_m);
        (Vec2::new(-hx, y0.min(y1)), Vec2::new(hx, y0.max(y1)))
    }
}
