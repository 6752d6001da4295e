//! Evaluating a mu-field on a grid and finding its best spots.

use super::MuField;
use crate::geom::Vec2;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Peak {
    pub pos: Vec2,
    pub value: f64,
}

#[derive(Debug, Clone)]
pub struct MuGrid {
    pub min: Vec2,
    pub step_m: f64,
    pub nx: usize,
    pub ny: usize,
    /// Row-major, y outer.
    pub values: Vec<f64>,
}

impl MuGrid {
    pub fn evaluate(field: &MuField, min: Vec2, max: Vec2, step_m: f64) -> Self {
        let nx = (((max.x - min.x) / step_m).floor() as usize + 1).max(1);
        let ny = (((max.y - min.y) / step_m).floor() as usize + 1).max(1);
        let mut values = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                values.push(field.value(min + Vec2::new(i as f64 * step_m, j as f64 * step_m)));
            }
        }
        MuGrid {
            min,
            step_m,
            nx,
            ny,
            values,
        }
    }

    pub fn pos(&self, i: usize, j: usize) -> Vec2 {
        self.min + Vec2::new(i as f64 * self.step_m, j as f64 * self.step_m)
    }

    /// The `k` best cells, each at least `min_sep_m` from the better ones (the report keeps the
    /// top five, §2.2.4). Ties go to the lower index, so the result is deterministic.
    pub fn top(&self, k: usize, min_sep_m: f64) -> Vec<Peak> {
        self.top_where(k, min_sep_m, |_| true)
    }

    /// `top` among the cells `keep` admits: a spot ruled out for a reason the field does not
    /// express (a push angle no push can make) does not use up one of the `k`.
    pub fn top_where(&self, k: usize, min_sep_m: f64, keep: impl Fn(Vec2) -> bool) -> Vec<Peak> {
        let mut order: Vec<usize> = (0..self.values.len()).collect();
        order.sort_by(|&a, &b| self.values[b].total_cmp(&self.values[a]).then(a.cmp(&b)));
        let mut out: Vec<Peak> = Vec::with_capacity(k);
        for idx in order {
            if out.len() >= k {
                break;
            }
            let p = self.pos(idx % self.nx, idx / self.nx);
            if out.iter().all(|q| q.pos.distance(p) >= min_sep_m) && keep(p) {
                out.push(Peak {
                    pos: p,
                    value: self.values[idx],
                });
            }
        }
        out
    }
}
