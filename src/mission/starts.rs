//! Random starts in the start box (Algorithm 2's step 1 begins from them), apart from each other
//! and clear of obstacles, for any number of AUVs.

use super::obstacles::Slot;
use crate::geometry::Vec2;
use crate::rng::SimRng;
use crate::scenario::Scenario;

/// Random starts in the scenario's start box: each at least 2.5·r_auv from the others and 2·r_auv
/// clear of obstacles when that can be found in 64 tries; when not, the try farthest from the
/// others (clear of obstacles if any was). The others are found through a grid of the box, so the
/// check holds for any N.
pub(super) fn random_starts(s: &Scenario, slots: &[Slot], rng: &mut SimRng) -> Vec<Vec2> {
    let r = s.params.auv_radius;
    let apart = 2.5 * r;
    let (c, h) = (s.start.area_center, s.start.area_half);
    let mut out: Vec<Vec2> = Vec::with_capacity(s.agents);
    let mut grid = StartGrid::new(c - h, c + h, apart, s.agents);
    for _ in 0..s.agents {
        // (candidate, clear of obstacles, distance to the nearest other up to `apart`)
        let mut best: Option<(Vec2, bool, f64)> = None;
        for _ in 0..64 {
            let cand = Vec2::new(
                rng.range(c.x - h.x, c.x + h.x),
                rng.range(c.y - h.y, c.y + h.y),
            );
            let near = grid.nearest(&out, cand, apart);
            let clear = slots.iter().all(|o| {
                let b = o.body();
                b.distance_lower_bound(cand) >= 2.0 * r || b.distance(cand) >= 2.0 * r
            });
            if near >= apart && clear {
                best = Some((cand, true, near));
                break;
            }
            if best.is_none_or(|(_, bc, bn)| (clear, near) > (bc, bn)) {
                best = Some((cand, clear, near));
            }
        }
        let pick = best.map_or(c, |b| b.0);
        grid.insert(out.len(), pick);
        out.push(pick);
    }
    out
}

/// A uniform grid over the start box for [`random_starts`]: cells at least `reach` wide (and no
/// more than about 4 per AUV), each a linked list of the starts in it.
struct StartGrid {
    lo: Vec2,
    cell: f64,
    cols: usize,
    rows: usize,
    head: Vec<usize>,
    next: Vec<usize>,
}

impl StartGrid {
    const NONE: usize = usize::MAX;

    fn new(lo: Vec2, hi: Vec2, reach: f64, n: usize) -> StartGrid {
        let size = (hi - lo).max(Vec2::splat(1e-9));
        let cells = 4.0 * n.max(1) as f64;
        let cell = reach.max(libm::sqrt(size.x * size.y / cells)).max(1e-9);
        let dim = |len: f64| ((len / cell) as usize).clamp(1, 1 << 16);
        let (cols, rows) = (dim(size.x), dim(size.y));
        StartGrid {
            lo,
            cell,
            cols,
            rows,
            head: vec![Self::NONE; cols * rows],
            next: Vec::with_capacity(n),
        }
    }

    fn at(&self, q: Vec2) -> (usize, usize) {
        let k = |v: f64, n: usize| ((v / self.cell).max(0.0) as usize).min(n - 1);
        (k(q.x - self.lo.x, self.cols), k(q.y - self.lo.y, self.rows))
    }

    fn insert(&mut self, i: usize, q: Vec2) {
        let (cx, cy) = self.at(q);
        let cell = cy * self.cols + cx;
        self.next.push(self.head[cell]);
        self.head[cell] = i;
    }

    /// The distance from `q` to the nearest of `points` in the grid, at most `reach`.
    fn nearest(&self, points: &[Vec2], q: Vec2, reach: f64) -> f64 {
        let (cx, cy) = self.at(q);
        let mut best = reach;
        for y in cy.saturating_sub(1)..=(cy + 1).min(self.rows - 1) {
            for x in cx.saturating_sub(1)..=(cx + 1).min(self.cols - 1) {
                let mut i = self.head[y * self.cols + x];
                while i != Self::NONE {
                    best = best.min(points[i].distance(q));
                    i = self.next[i];
                }
            }
        }
        best
    }
}
