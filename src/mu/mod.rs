//! Mu-fields (report §2.2.4): smooth fuzzy "how good is this spot" functions over the field,
//! built from weighted primitives and summed; the best spot is the argmax, with the top five kept.

mod grid;
mod shape;

pub use grid::{MuGrid, Peak, TopRanking};
pub use shape::Shape;

use crate::geom::Vec2;

/// One weighted primitive; `id` is the sub-field number it belongs to (report Figure 3.7).
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    pub id: u8,
    pub weight: f64,
    pub shape: Shape,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct MuField {
    pub terms: Vec<Term>,
}

impl MuField {
    pub fn add(&mut self, id: u8, weight: f64, shape: Shape) {
        self.terms.push(Term { id, weight, shape });
    }

    /// The total field at a point: the weighted sum of every term.
    pub fn value(&self, p: Vec2) -> f64 {
        self.terms.iter().map(|t| t.weight * t.shape.value(p)).sum()
    }

    /// One sub-field alone (for plots and tests).
    pub fn sub_value(&self, id: u8, p: Vec2) -> f64 {
        self.terms
            .iter()
            .filter(|t| t.id == id)
            .map(|t| t.weight * t.shape.value(p))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_sum_and_argmax() {
        let mut f = MuField::default();
        f.add(
            0,
            1.0,
            Shape::Gauss {
                centre: Vec2::new(2.0, 3.0),
                sigma_m: 1.0,
            },
        );
        f.add(
            1,
            -0.5,
            Shape::Gauss {
                centre: Vec2::new(2.0, 3.0),
                sigma_m: 0.3,
            },
        );
        f.add(
            2,
            0.8,
            Shape::Gauss {
                centre: Vec2::new(-3.0, -1.0),
                sigma_m: 0.5,
            },
        );
        assert!((f.value(Vec2::new(2.0, 3.0)) - 0.5).abs() < 1e-12);
        assert!((f.sub_value(2, Vec2::new(-3.0, -1.0)) - 0.8).abs() < 1e-12);
        let g = MuGrid::evaluate(&f, Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0), 0.1);
        let top = g.top(5, 1.0);
        // The summed bell at (2, 3) is a crater of height 0.5 ringed higher; the plain bell at
        // (−3, −1) with 0.8 is the best spot.
        assert!(
            top[0].pos.distance(Vec2::new(-3.0, -1.0)) < 0.11,
            "{:?}",
            top[0]
        );
        assert!(top.len() >= 2);
        assert!(top.windows(2).all(|w| w[0].value >= w[1].value));
        assert!(top
            .iter()
            .enumerate()
            .all(|(i, a)| top[..i].iter().all(|b| b.pos.distance(a.pos) >= 1.0)));
    }
}
