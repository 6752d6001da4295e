//! Evaluating a mu-field on a grid and finding its best spots.

use super::MuField;
use crate::geom::Vec2;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Peak {
    pub pos: Vec2,
    pub value: f64,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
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
        let mut g = Self::empty(min, max, step_m);
        g.fill_rows(field, g.ny);
        g
    }

    /// The grid over `min`..`max` with no row evaluated yet (`fill_rows` fills it).
    pub fn empty(min: Vec2, max: Vec2, step_m: f64) -> Self {
        let nx = (((max.x - min.x) / step_m).floor() as usize + 1).max(1);
        let ny = (((max.y - min.y) / step_m).floor() as usize + 1).max(1);
        MuGrid {
            min,
            step_m,
            nx,
            ny,
            values: Vec::with_capacity(nx * ny),
        }
    }

    /// Evaluates up to `rows` more rows; true once every row is (a search spread over several
    /// ticks fills a few rows each).
    pub fn fill_rows(&mut self, field: &MuField, rows: usize) -> bool {
        let done = self.values.len() / self.nx;
        for j in done..(done + rows).min(self.ny) {
            for i in 0..self.nx {
                let p = self.pos(i, j);
                self.values.push(field.value(p));
            }
        }
        self.is_full()
    }

    pub fn is_full(&self) -> bool {
        self.values.len() == self.nx * self.ny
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
        let mut rank = TopRanking::new(self, k, min_sep_m);
        rank.step(self, usize::MAX, keep);
        rank.into_peaks()
    }
}

/// `MuGrid::top_where` as a job that can stop and go on: each `step` spends at most its budget
/// of `keep` checks (each sorted chunk counts as a check per 16 cells), so a search whose checks
/// are dear (a game's, with a lane and a goal to look at past ten robots) spreads over ticks.
/// Any budget gives exactly the one-shot ranking.
#[derive(Debug, Clone)]
pub struct TopRanking {
    k: usize,
    min_sep_m: f64,
    order: Vec<usize>,
    sorted: usize,
    chunk: usize,
    next: usize,
    out: Vec<Peak>,
}

/// A sorted chunk never grows past this, so one step's sort stays small.
const MAX_CHUNK: usize = 512;

impl TopRanking {
    pub fn new(grid: &MuGrid, k: usize, min_sep_m: f64) -> Self {
        TopRanking {
            k,
            min_sep_m,
            order: (0..grid.values.len()).collect(),
            sorted: 0,
            chunk: (16 * k).clamp(64, MAX_CHUNK),
            next: 0,
            out: Vec::with_capacity(k),
        }
    }

    pub fn is_done(&self) -> bool {
        self.out.len() >= self.k || self.next >= self.order.len()
    }

    /// Ranks on for at most `budget` checks; true once done. `grid` is the one it was made for.
    pub fn step(&mut self, grid: &MuGrid, budget: usize, keep: impl Fn(Vec2) -> bool) -> bool {
        // Best first, ties to the lower index: a total order, so sorting only the best cells
        // (partitioned off in O(n)) gives exactly the prefix a full sort would, and the search
        // seldom looks past the first few dozen (a full sort of a half field's 2 806 cells was
        // a quarter of the search).
        let values = &grid.values;
        let better = |a: &usize, b: &usize| values[*b].total_cmp(&values[*a]).then(a.cmp(b));
        let n = self.order.len();
        let mut spent = 0usize;
        while !self.is_done() && spent < budget {
            if self.next == self.sorted {
                let end = (self.sorted + self.chunk).min(n);
                let rest = &mut self.order[self.sorted..];
                if end < n {
                    rest.select_nth_unstable_by(end - self.sorted - 1, better);
                }
                self.order[self.sorted..end].sort_by(better);
                spent += (end - self.sorted) / 16;
                self.sorted = end;
                self.chunk = (self.chunk * 4).min(MAX_CHUNK);
            }
            let idx = self.order[self.next];
            self.next += 1;
            let p = grid.pos(idx % grid.nx, idx / grid.nx);
            if self.out.iter().all(|q| q.pos.distance(p) >= self.min_sep_m) {
                spent += 1;
                if keep(p) {
                    self.out.push(Peak {
                        pos: p,
                        value: values[idx],
                    });
                }
            }
        }
        self.is_done()
    }

    pub fn into_peaks(self) -> Vec<Peak> {
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `top_where` as it was: every cell sorted.
    fn full_sort_top(g: &MuGrid, k: usize, sep: f64, keep: impl Fn(Vec2) -> bool) -> Vec<Peak> {
        let mut order: Vec<usize> = (0..g.values.len()).collect();
        order.sort_by(|&a, &b| g.values[b].total_cmp(&g.values[a]).then(a.cmp(&b)));
        let mut out: Vec<Peak> = Vec::new();
        for idx in order {
            if out.len() >= k {
                break;
            }
            let p = g.pos(idx % g.nx, idx / g.nx);
            if out.iter().all(|q| q.pos.distance(p) >= sep) && keep(p) {
                out.push(Peak {
                    pos: p,
                    value: g.values[idx],
                });
            }
        }
        out
    }

    #[test]
    fn top_where_is_the_full_sorts_prefix_and_rows_filled_in_steps_equal_one_go() {
        let mut f = MuField::default();
        for (k, (x, y, s)) in [(1.0, 2.0, 0.8), (-3.0, 4.0, 0.5), (2.5, 7.0, 1.5)]
            .into_iter()
            .enumerate()
        {
            f.add(
                k as u8,
                1.0 - 0.3 * k as f64,
                crate::mu::Shape::Gauss {
                    centre: Vec2::new(x, y),
                    sigma_m: s,
                },
            );
        }
        let (min, max) = (Vec2::new(-6.0, 0.0), Vec2::new(6.0, 9.0));
        let whole = MuGrid::evaluate(&f, min, max, 0.2);
        let mut stepped = MuGrid::empty(min, max, 0.2);
        let mut ticks = 0;
        while !stepped.fill_rows(&f, 8) {
            ticks += 1;
        }
        assert_eq!(ticks, whole.ny.div_ceil(8) - 1);
        assert_eq!(stepped.values, whole.values);
        // A flat stretch (ties everywhere) and a filter that rejects most of the best cells
        // push the search past the first partition.
        let mut flat = whole.clone();
        flat.values.iter_mut().take(900).for_each(|v| *v = 0.5);
        for g in [&whole, &flat] {
            for k in [1, 5, 12, 40] {
                assert_eq!(
                    g.top_where(k, 0.6, |_| true),
                    full_sort_top(g, k, 0.6, |_| true)
                );
                let far = |p: Vec2| p.distance(Vec2::new(1.0, 2.0)) > 3.0;
                assert_eq!(g.top_where(k, 0.6, far), full_sort_top(g, k, 0.6, far));
                // The same ranking three checks at a time, over as many steps as it takes.
                let mut rank = TopRanking::new(g, k, 0.6);
                let mut steps = 1;
                while !rank.step(g, 3, far) {
                    steps += 1;
                }
                assert!(
                    k == 1 || steps > 1,
                    "k {k}: done in one step of three checks"
                );
                assert_eq!(rank.into_peaks(), full_sort_top(g, k, 0.6, far));
            }
        }
    }
}
