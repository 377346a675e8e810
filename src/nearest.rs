//! Exact nearest-point queries on a uniform bucket grid (ours): the SOM tracker's winner search and
//! its error measures are scans of every AUV for every key point, O(N²) a tick, a second a tick at
//! 16,384 AUVs; on the grid each query looks at the cells around it.
//!
//! The answers are exactly the scans': the nearest point by squared distance, ties to the smaller
//! index; the points within a radius, tested by the caller with the scan's own comparison. Cells are
//! searched in rings of growing Chebyshev distance; a ring `k` away holds no point closer than
//! `(k − 1)·cell`, so the search stops when that passes the best distance found (with a margin of
//! 10⁻⁹ against rounding: it may look one ring further, never one less).
//!
//! Points may move (SOM moves its winners): [`BucketGrid::moved`] re-files one. The grid covers the
//! box of the points it was built on and any `extra` points; a point outside is filed in the border
//! cell, which keeps every lower bound true (it is farther than its cell from anything inside).

use crate::geometry::Vec2;

/// A uniform grid of cells, each the indices of the points in it.
#[derive(Clone, Debug, Default)]
pub struct BucketGrid {
    origin: Vec2,
    cell: f64,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<u32>>,
    /// The cell each point is filed in.
    of: Vec<u32>,
}

impl BucketGrid {
    /// Files `points`, on a grid over their box and `extra`'s, about one point per cell.
    pub fn build(&mut self, points: &[Vec2], extra: &[Vec2]) {
        let mut lo = Vec2::splat(f64::INFINITY);
        let mut hi = Vec2::splat(f64::NEG_INFINITY);
        for p in points.iter().chain(extra).filter(|p| p.is_finite()) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if lo.x > hi.x {
            (lo, hi) = (Vec2::ZERO, Vec2::ZERO);
        }
        let ext = (hi - lo).max(Vec2::splat(1e-9));
        let n = points.len().max(1) as f64;
        self.cell = (ext.x * ext.y / n)
            .sqrt()
            .max(ext.x.max(ext.y) / 4096.0)
            .max(1e-9);
        self.origin = lo;
        self.cols = ((ext.x / self.cell) as usize + 1).min(4096);
        self.rows = ((ext.y / self.cell) as usize + 1).min(4096);
        let cells = self.cols * self.rows;
        self.cells.iter_mut().for_each(Vec::clear);
        self.cells.resize_with(cells, Vec::new);
        self.of.clear();
        for (i, p) in points.iter().enumerate() {
            let c = self.cell_of(*p);
            self.cells[c].push(i as u32);
            self.of.push(c as u32);
        }
    }

    fn xy(&self, q: Vec2) -> (usize, usize) {
        let f = |v: f64, o: f64, max: usize| {
            let k = ((v - o) / self.cell).floor();
            if k.is_nan() || k < 0.0 {
                0
            } else {
                (k as usize).min(max - 1)
            }
        };
        (
            f(q.x, self.origin.x, self.cols),
            f(q.y, self.origin.y, self.rows),
        )
    }

    fn cell_of(&self, q: Vec2) -> usize {
        let (x, y) = self.xy(q);
        y * self.cols + x
    }

    /// Point `i` is now at `q`: re-filed when its cell changed.
    pub fn moved(&mut self, i: usize, q: Vec2) {
        let (old, new) = (self.of[i] as usize, self.cell_of(q));
        if old != new {
            let list = &mut self.cells[old];
            if let Some(k) = list.iter().position(|&j| j as usize == i) {
                list.swap_remove(k);
            }
            self.cells[new].push(i as u32);
            self.of[i] = new as u32;
        }
    }

    /// The cells `k` rings around `(cx, cy)`, clipped to the grid.
    fn ring(&self, cx: usize, cy: usize, k: usize, mut f: impl FnMut(usize)) {
        let (cx, cy, k) = (cx as isize, cy as isize, k as isize);
        let (cols, rows) = (self.cols as isize, self.rows as isize);
        let mut visit = |x: isize, y: isize| {
            if x >= 0 && y >= 0 && x < cols && y < rows {
                f((y * cols + x) as usize);
            }
        };
        if k == 0 {
            visit(cx, cy);
            return;
        }
        for x in cx - k..=cx + k {
            visit(x, cy - k);
            visit(x, cy + k);
        }
        for y in cy - k + 1..cy + k {
            visit(cx - k, y);
            visit(cx + k, y);
        }
    }

    /// The point nearest to `q` among those `skip` does not exclude (ties to the smaller index),
    /// or `None` when every point is excluded.
    pub fn nearest(&self, points: &[Vec2], q: Vec2, skip: impl Fn(usize) -> bool) -> Option<usize> {
        let (cx, cy) = self.xy(q);
        let mut best = (f64::INFINITY, usize::MAX);
        let max_k = self.cols.max(self.rows);
        for k in 0..=max_k {
            if k > 1 {
                let bound = (k - 1) as f64 * self.cell * (1.0 - 1e-9);
                if bound * bound > best.0 {
                    break;
                }
            }
            self.ring(cx, cy, k, |c| {
                for &j in &self.cells[c] {
                    let j = j as usize;
                    if skip(j) {
                        continue;
                    }
                    let d = points[j].distance_squared(q);
                    if d < best.0 || d == best.0 && j < best.1 {
                        best = (d, j);
                    }
                }
            });
        }
        (best.1 != usize::MAX).then_some(best.1)
    }

    /// Every point filed in a cell that a disc of radius `r` around `q` reaches, into `out` (a
    /// superset of those within `r`: the caller tests each).
    pub fn near(&self, q: Vec2, r: f64, out: &mut Vec<u32>) {
        out.clear();
        let (x0, y0) = self.xy(q - Vec2::splat(r));
        let (x1, y1) = self.xy(q + Vec2::splat(r));
        for y in y0..=y1 {
            for x in x0..=x1 {
                out.extend_from_slice(&self.cells[y * self.cols + x]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SimRng;

    fn scan(points: &[Vec2], q: Vec2, skip: impl Fn(usize) -> bool) -> Option<usize> {
        let mut best = (f64::INFINITY, usize::MAX);
        for (j, p) in points.iter().enumerate() {
            let d = p.distance_squared(q);
            if !skip(j) && d < best.0 {
                best = (d, j);
            }
        }
        (best.1 != usize::MAX).then_some(best.1)
    }

    #[test]
    fn the_grid_answers_as_the_scan_does_for_random_points_duplicates_and_moves() {
        let mut rng = SimRng::new(7);
        let mut g = BucketGrid::default();
        for case in 0..200 {
            let n = 1 + (rng.uniform() * 300.0) as usize;
            let spread = [0.0, 1e-6, 1.0, 100.0][case % 4];
            let mut pts: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(-spread, spread), rng.range(-spread, spread)))
                .collect();
            // Duplicates: ties go to the smaller index.
            if n > 3 {
                pts[n - 1] = pts[1];
            }
            g.build(&pts, &[]);
            for _ in 0..20 {
                // Moves, some outside the box.
                let i = (rng.uniform() * n as f64) as usize % n;
                pts[i] = Vec2::new(
                    rng.range(-2.0 * spread, 2.0 * spread),
                    rng.uniform() * spread,
                );
                g.moved(i, pts[i]);
                let q = Vec2::new(
                    rng.range(-3.0 * spread, 3.0 * spread),
                    rng.range(-spread, spread),
                );
                let skip = |j: usize| j % 3 == case % 3;
                assert_eq!(g.nearest(&pts, q, skip), scan(&pts, q, skip), "case {case}");
                assert_eq!(g.nearest(&pts, q, |_| false), scan(&pts, q, |_| false));
                let r = rng.uniform() * spread;
                let mut near = Vec::new();
                g.near(q, r, &mut near);
                for (j, p) in pts.iter().enumerate() {
                    if p.distance(q) <= r {
                        assert!(
                            near.contains(&(j as u32)),
                            "case {case}: {j} within {r} missed"
                        );
                    }
                }
            }
        }
    }
}
