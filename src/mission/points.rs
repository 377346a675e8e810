//! A uniform grid of points for "is anyone within reach of here" (the random starts, the key points
//! moved out of obstacles): cells at least `reach` wide and no more than about four per point,
//! each a linked list of the points in it; kept and reset without allocating once grown.

use crate::geometry::Vec2;

/// A grid of point indices over a box.
#[derive(Clone, Debug, Default)]
pub(super) struct PointGrid {
    lo: Vec2,
    cell: f64,
    cols: usize,
    rows: usize,
    head: Vec<usize>,
    next: Vec<usize>,
}

impl PointGrid {
    const NONE: usize = usize::MAX;

    /// A grid over the box `lo..hi` for `n` points and queries within `reach`.
    pub fn new(lo: Vec2, hi: Vec2, reach: f64, n: usize) -> PointGrid {
        let mut g = PointGrid::default();
        g.reset(lo, hi, reach, n);
        g
    }

    /// Empties the grid and lays it over a new box (reusing its buffers).
    pub fn reset(&mut self, lo: Vec2, hi: Vec2, reach: f64, n: usize) {
        let size = (hi - lo).max(Vec2::splat(1e-9));
        let cells = 4.0 * n.max(1) as f64;
        let cell = reach.max(libm::sqrt(size.x * size.y / cells)).max(1e-9);
        let dim = |len: f64| ((len / cell) as usize).clamp(1, 1 << 16);
        (self.lo, self.cell) = (lo, cell);
        (self.cols, self.rows) = (dim(size.x), dim(size.y));
        self.head.clear();
        self.head.resize(self.cols * self.rows, Self::NONE);
        self.next.clear();
        self.next.resize(n, Self::NONE);
    }

    /// The cell of `q`; a point outside the box goes to the nearest edge cell (which keeps near
    /// points in neighbouring cells).
    fn at(&self, q: Vec2) -> (usize, usize) {
        let k = |v: f64, n: usize| ((v / self.cell).max(0.0) as usize).min(n - 1);
        (k(q.x - self.lo.x, self.cols), k(q.y - self.lo.y, self.rows))
    }

    /// Adds point `i` (below the grid's `n`) at `q`.
    pub fn insert(&mut self, i: usize, q: Vec2) {
        let (cx, cy) = self.at(q);
        let cell = cy * self.cols + cx;
        self.next[i] = self.head[cell];
        self.head[cell] = i;
    }

    /// The distance from `q` to the nearest point in the grid other than `skip` (positions read
    /// from `points`), at most `reach`.
    pub fn nearest(&self, points: &[Vec2], q: Vec2, reach: f64, skip: usize) -> f64 {
        let (cx, cy) = self.at(q);
        let mut best = reach;
        for y in cy.saturating_sub(1)..=(cy + 1).min(self.rows - 1) {
            for x in cx.saturating_sub(1)..=(cx + 1).min(self.cols - 1) {
                let mut i = self.head[y * self.cols + x];
                while i != Self::NONE {
                    if i != skip {
                        best = best.min(points[i].distance(q));
                    }
                    i = self.next[i];
                }
            }
        }
        best
    }
}
