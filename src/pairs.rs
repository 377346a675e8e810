//! The close pairs of a swarm (ours): every pair of AUVs whose centres are within a cut-off of each
//! other, found once a tick on a uniform grid and shared by the separation velocity, the pair guard
//! and the contact count (`separation.rs`).
//!
//! Cells are at least the cut-off wide, so a close pair sits in one cell or two touching ones. The AUVs
//! are sorted by cell (a counting sort, stable, so the order is fixed by the positions alone) into
//! coordinate arrays, and each cell is paired with itself and four of its eight neighbours: the rest
//! of its own row to the right and the three cells below it. In row-major order those are two
//! contiguous runs of the sorted arrays, so the inner loop is a plain scan of `x` and `y` values; every
//! pair is met exactly once. The work is O(N) for any spread-out layout; the grid has at most about 4N
//! cells (wider cells, still correct, when the swarm is spread thin), and a pile of AUVs on one spot
//! is all one cell (every pair in it is close, so the list is as long as the answer).
//!
//! Small swarms skip the grid: all `i < j` in index order.

use crate::geometry::Vec2;

/// One close pair: AUVs `i < j` and their squared centre distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    /// The smaller index.
    pub i: u32,
    /// The larger index.
    pub j: u32,
    /// `|x_i − x_j|²`.
    pub d2: f64,
}

/// Up to this many AUVs the pairs are checked directly.
const DIRECT_MAX: usize = 32;

/// Reusable buffers of the grid and the pairs it found.
#[derive(Clone, Debug, Default)]
pub struct PairGrid {
    start: Vec<u32>,
    fill: Vec<u32>,
    xs: Vec<f64>,
    ys: Vec<f64>,
    ids: Vec<u32>,
    /// The cell (row, column) of each AUV, then of each sorted AUV.
    cell_rc: Vec<(u32, u32)>,
    cells: Vec<(u32, u32)>,
    /// The pairs of the last [`PairGrid::find`] are `found[..len]`; the rest is room the scan
    /// writes candidates into (kept at its length, so no tick fills it again).
    found: Vec<Pair>,
    len: usize,
}

impl PairGrid {
    /// The pairs closer than the cut-off of the last [`PairGrid::find`], in a fixed order.
    pub fn pairs(&self) -> &[Pair] {
        &self.found[..self.len]
    }

    /// Finds every pair of `positions` closer than `cut` (strictly), into [`PairGrid::pairs`].
    pub fn find(&mut self, positions: &[Vec2], cut: f64) {
        self.len = 0;
        let n = positions.len();
        if n < 2 {
            return;
        }
        let cut2 = cut * cut;
        if n <= DIRECT_MAX {
            self.found.clear();
            for i in 0..n {
                for j in i + 1..n {
                    let d2 = positions[i].distance_squared(positions[j]);
                    if d2 < cut2 {
                        self.found.push(pair(i as u32, j as u32, d2));
                    }
                }
            }
            self.len = self.found.len();
            return;
        }
        let cols = self.build(positions, cut);
        let (xs, ys, ids, start) = (&self.xs, &self.ys, &self.ids, &self.start);
        let rows = (start.len() - 1) / cols;
        // Each candidate is written to the next free slot and counts only if close: no branch on
        // the distance, which a crowd makes unpredictable (a third of the candidates are pairs).
        let pairs = &mut self.found;
        let mut len = 0;
        // The sorted AUVs in order: cell by cell in row-major order, as the runs are laid out, so
        // the empty cells cost nothing.
        for (a, &(r, c)) in self.cells.iter().enumerate() {
            let (r, c) = (r as usize, c as usize);
            let k = r * cols + c;
            // The rest of this cell and the next one in the row: one run.
            let row_end = start[k + 1 + usize::from(c + 1 < cols)] as usize;
            // The three cells below (fewer at the edges): one run.
            let (b0, b1) = if r + 1 < rows {
                let k0 = (r + 1) * cols + c.saturating_sub(1);
                let k1 = (r + 1) * cols + (c + 1).min(cols - 1);
                (start[k0] as usize, start[k1 + 1] as usize)
            } else {
                (0, 0)
            };
            let room = len + (row_end - (a + 1)) + (b1 - b0);
            if pairs.len() < room {
                pairs.resize(room.max(2 * pairs.len()), pair(0, 0, 0.0));
            }
            let here = (xs[a], ys[a], ids[a]);
            len = scan(pairs, len, here, (xs, ys, ids), a + 1..row_end, cut2);
            len = scan(pairs, len, here, (xs, ys, ids), b0..b1, cut2);
        }
        self.len = len;
    }

    /// Sorts `positions` into cells at least `cut` wide; returns the columns (`start` has a
    /// slot more than the cells).
    fn build(&mut self, positions: &[Vec2], cut: f64) -> usize {
        let n = positions.len();
        let (mut lo, mut hi) = (positions[0], positions[0]);
        for p in positions {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let ext = hi - lo;
        let mut cell = cut.max(1e-9);
        let limit = (4 * n).max(16) as f64;
        while (ext.x / cell + 1.0) * (ext.y / cell + 1.0) > limit {
            cell *= 2.0;
        }
        let cols = (ext.x / cell) as usize + 1;
        let rows = (ext.y / cell) as usize + 1;
        self.cell_rc.clear();
        self.start.clear();
        self.start.resize(cols * rows + 1, 0);
        for p in positions {
            let c = (((p.x - lo.x) / cell) as usize).min(cols - 1);
            let r = (((p.y - lo.y) / cell) as usize).min(rows - 1);
            self.cell_rc.push((r as u32, c as u32));
            self.start[r * cols + c + 1] += 1;
        }
        // A running total (not `start[k + 1] += start[k]`, which waits on the store before it).
        let mut total = 0;
        for s in &mut self.start {
            total += *s;
            *s = total;
        }
        self.fill.clone_from(&self.start);
        for v in [&mut self.xs, &mut self.ys] {
            v.clear();
            v.resize(n, 0.0);
        }
        self.ids.clear();
        self.ids.resize(n, 0);
        self.cells.clear();
        self.cells.resize(n, (0, 0));
        for (i, &(r, c)) in self.cell_rc.iter().enumerate() {
            let k = r as usize * cols + c as usize;
            let slot = self.fill[k] as usize;
            self.fill[k] += 1;
            self.xs[slot] = positions[i].x;
            self.ys[slot] = positions[i].y;
            self.ids[slot] = i as u32;
            self.cells[slot] = (r, c);
        }
        cols
    }
}

/// Writes the pairs of the AUV `(x, y, id)` with the sorted AUVs of `run` closer than `√cut2`
/// into `pairs` from `len` on (it has room for the whole run); returns the new length. Inlined by
/// force: the size-optimised wasm build would otherwise call it for every run.
#[inline(always)]
fn scan(
    pairs: &mut [Pair],
    len: usize,
    (xa, ya, ia): (f64, f64, u32),
    (xs, ys, ids): (&[f64], &[f64], &[u32]),
    run: std::ops::Range<usize>,
    cut2: f64,
) -> usize {
    let xs = &xs[run.clone()];
    let (ys, ids) = (&ys[run.clone()][..xs.len()], &ids[run][..xs.len()]);
    let out = &mut pairs[len..len + xs.len()];
    let mut w = 0;
    for k in 0..xs.len() {
        let (xb, yb, ib) = (xs[k], ys[k], ids[k]);
        let (dx, dy) = (xa - xb, ya - yb);
        let d2 = dx * dx + dy * dy;
        out[w] = pair(ia.min(ib), ia.max(ib), d2);
        w += usize::from(d2 < cut2);
    }
    len + w
}

#[inline(always)]
fn pair(i: u32, j: u32, d2: f64) -> Pair {
    Pair { i, j, d2 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SimRng;

    /// Every close pair once, no far one, in layouts from a pile to a line to far outliers.
    #[test]
    fn finds_exactly_the_close_pairs_in_any_layout() {
        let mut rng = SimRng::new(7);
        let mut g = PairGrid::default();
        for case in 0..60 {
            let n = [2usize, 5, 31, 33, 100, 400][case % 6];
            let spread = [0.0, 0.5, 3.0, 40.0, 1e4][case % 5];
            let mut pts: Vec<Vec2> = (0..n)
                .map(|_| {
                    Vec2::new(
                        rng.range(0.0, spread + 1e-12),
                        rng.range(0.0, spread * 0.2 + 1e-12),
                    )
                })
                .collect();
            if case % 7 == 0 {
                pts.push(Vec2::new(1e5, -1e5));
                pts.push(pts[0]);
            }
            let cut = [0.5, 1.0, 2.0][case % 3];
            g.find(&pts, cut);
            let mut found: Vec<(u32, u32, f64)> =
                g.pairs().iter().map(|p| (p.i, p.j, p.d2)).collect();
            found.sort_by_key(|a| (a.0, a.1));
            let mut want = Vec::new();
            for i in 0..pts.len() {
                for j in i + 1..pts.len() {
                    let d2 = pts[i].distance_squared(pts[j]);
                    if d2 < cut * cut {
                        want.push((i as u32, j as u32, d2));
                    }
                }
            }
            assert_eq!(found, want, "case {case}: n={n} spread={spread} cut={cut}");
        }
    }
}
