//! Per-tick measurements (DESIGN.md §1.8) and their bounded histories.
//!
//! Every tick: each AUV's tracking error (the paper's Figs. 4 and 5), their max and mean, the formation
//! error (after removing both centroids), the minimum obstacle clearance (centre to surface; a
//! collision is a clearance below `r_auv`), the minimum distance between AUVs, path lengths, and for
//! SOM the key points left unmatched.
//!
//! Two values are capped so their cost stays linear in N: clearance is exact below
//! `Q* + r_auv` and reported as that cap beyond (no force acts there, so no collision can be near);
//! separation is exact below one `spacing` and reported as `spacing` beyond (a uniform grid of that cell
//! size finds every closer pair in O(N)).
//!
//! Memory is bounded: a [`History`] keeps at most [`HISTORY_CAPACITY`] samples. When it fills, every
//! other sample is dropped and the sampling stride doubles, so a run of a million ticks keeps 1,024 to
//! 2,048 evenly spaced samples of its whole length. Per-AUV series (errors, paths) are kept for the
//! first [`TRACKED_AUVS`] AUVs only.

use crate::geometry::Vec2;

/// Samples a history holds at most.
pub const HISTORY_CAPACITY: usize = 2048;
/// AUVs whose own error and path series are kept.
pub const TRACKED_AUVS: usize = 64;

/// The scalar measurements of one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// The tick.
    pub tick: u64,
    /// Largest tracking error, m.
    pub max_error: f64,
    /// Mean tracking error, m.
    pub mean_error: f64,
    /// RMS formation error after removing the centroids, m.
    pub formation_error: f64,
    /// Smallest obstacle clearance (capped; see the module docs), m.
    pub min_clearance: f64,
    /// Smallest distance between two AUVs (capped at `spacing`), m.
    pub min_separation: f64,
    /// AUVs in collision this tick.
    pub collisions: u32,
    /// SOM: key points with no AUV within eps.
    pub unmatched: u32,
}

/// A decimating history of samples, per-AUV errors and per-AUV positions.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// Ticks between kept samples (a power of two).
    pub stride: u64,
    /// The kept samples, in tick order.
    pub samples: Vec<Sample>,
    /// `errors[i][k]`: AUV i's tracking error at `samples[k]`.
    pub errors: Vec<Vec<f64>>,
    /// `paths[i][k]`: AUV i's position at `samples[k]`.
    pub paths: Vec<Vec<Vec2>>,
    /// The leader key point at `samples[k]`.
    pub leader_key: Vec<Vec2>,
}

impl History {
    /// An empty history for `n` AUVs, its buffers reserved up front.
    pub fn new(n: usize) -> History {
        let tracked = n.min(TRACKED_AUVS);
        History {
            stride: 1,
            samples: Vec::with_capacity(HISTORY_CAPACITY),
            errors: (0..tracked)
                .map(|_| Vec::with_capacity(HISTORY_CAPACITY))
                .collect(),
            paths: (0..tracked)
                .map(|_| Vec::with_capacity(HISTORY_CAPACITY))
                .collect(),
            leader_key: Vec::with_capacity(HISTORY_CAPACITY),
        }
    }

    /// Records tick `s.tick` if it falls on the stride.
    pub fn record(&mut self, s: Sample, errors: &[f64], positions: &[Vec2], leader_key: Vec2) {
        if s.tick % self.stride != 0 {
            return;
        }
        if self.samples.len() == HISTORY_CAPACITY {
            self.decimate();
            if s.tick % self.stride != 0 {
                return;
            }
        }
        self.samples.push(s);
        for (i, e) in self.errors.iter_mut().enumerate() {
            e.push(errors[i]);
        }
        for (i, p) in self.paths.iter_mut().enumerate() {
            p.push(positions[i]);
        }
        self.leader_key.push(leader_key);
    }

    fn decimate(&mut self) {
        self.stride *= 2;
        // Samples sit on the old stride, so every other one sits on the new: keep that parity.
        let parity = usize::from(
            self.samples
                .first()
                .is_some_and(|s| s.tick % self.stride != 0),
        );
        fn every_other<T>(v: &mut Vec<T>, parity: usize) {
            let mut k = 0;
            v.retain(|_| {
                k += 1;
                (k - 1) % 2 == parity
            });
        }
        every_other(&mut self.samples, parity);
        for e in &mut self.errors {
            every_other(e, parity);
        }
        for p in &mut self.paths {
            every_other(p, parity);
        }
        every_other(&mut self.leader_key, parity);
    }
}

/// Formation error: `sqrt(mean_i |(x_i − x̄) − (T_i − T̄)|²)`.
pub fn formation_error(positions: &[Vec2], targets: &[Vec2]) -> f64 {
    let n = positions.len();
    if n == 0 {
        return 0.0;
    }
    let mut cx = Vec2::ZERO;
    let mut ct = Vec2::ZERO;
    for (x, t) in positions.iter().zip(targets) {
        cx += *x;
        ct += *t;
    }
    cx = cx / n as f64;
    ct = ct / n as f64;
    let mut s = 0.0;
    for (x, t) in positions.iter().zip(targets) {
        s += ((*x - cx) - (*t - ct)).length_sq();
    }
    (s / n as f64).sqrt()
}

/// Buffers for the O(N) minimum-separation search.
#[derive(Clone, Debug, Default)]
pub struct SeparationGrid {
    cell_of: Vec<u32>,
    start: Vec<u32>,
    order: Vec<u32>,
}

/// Below this many AUVs the pairs are checked directly.
const BRUTE_FORCE_MAX: usize = 48;
/// The grid has at most this many cells per AUV; a wider spread enlarges the cells.
const CELLS_PER_AUV: usize = 4;

impl SeparationGrid {
    /// The smallest distance between two of `positions`, capped at `cap`.
    pub fn min_separation(&mut self, positions: &[Vec2], cap: f64) -> f64 {
        let n = positions.len();
        let mut best2 = cap * cap;
        if n <= BRUTE_FORCE_MAX {
            for i in 0..n {
                for j in i + 1..n {
                    let d2 = positions[i].distance_sq(positions[j]);
                    if d2 < best2 {
                        best2 = d2;
                    }
                }
            }
            return best2.sqrt();
        }
        let (mut lo, mut hi) = (positions[0], positions[0]);
        for p in positions {
            lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let mut cell = cap;
        let ext = hi - lo;
        let max_cells = (CELLS_PER_AUV * n) as f64;
        if (ext.x / cell + 1.0) * (ext.y / cell + 1.0) > max_cells {
            cell = ((ext.x + cell) * (ext.y + cell) / max_cells)
                .sqrt()
                .max(cap);
        }
        let nx = (ext.x / cell) as usize + 1;
        let ny = (ext.y / cell) as usize + 1;
        let cells = nx * ny;
        self.cell_of.clear();
        self.start.clear();
        self.start.resize(cells + 1, 0);
        for p in positions {
            let cx = (((p.x - lo.x) / cell) as usize).min(nx - 1);
            let cy = (((p.y - lo.y) / cell) as usize).min(ny - 1);
            let c = (cy * nx + cx) as u32;
            self.cell_of.push(c);
            self.start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.start[c + 1] += self.start[c];
        }
        self.order.clear();
        self.order.resize(n, 0);
        // Counting sort: fill each cell from its start, using `start[c]` as a cursor, then restore.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.start[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
        for c in (1..=cells).rev() {
            self.start[c] = self.start[c - 1];
        }
        self.start[0] = 0;
        for cy in 0..ny {
            for cx in 0..nx {
                let c = cy * nx + cx;
                let (a0, a1) = (self.start[c] as usize, self.start[c + 1] as usize);
                for ia in a0..a1 {
                    let pa = positions[self.order[ia] as usize];
                    // Same cell (later members) and the four forward neighbours.
                    for ib in ia + 1..a1 {
                        let d2 = pa.distance_sq(positions[self.order[ib] as usize]);
                        if d2 < best2 {
                            best2 = d2;
                        }
                    }
                    for (dx, dy) in [(1i64, 0i64), (-1, 1), (0, 1), (1, 1)] {
                        let (x, y) = (cx as i64 + dx, cy as i64 + dy);
                        if x < 0 || x >= nx as i64 || y >= ny as i64 {
                            continue;
                        }
                        let d = y as usize * nx + x as usize;
                        for ib in self.start[d] as usize..self.start[d + 1] as usize {
                            let d2 = pa.distance_sq(positions[self.order[ib] as usize]);
                            if d2 < best2 {
                                best2 = d2;
                            }
                        }
                    }
                }
            }
        }
        best2.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SimRng;

    #[test]
    fn grid_matches_brute_force() {
        let mut rng = SimRng::new(5);
        let mut g = SeparationGrid::default();
        for n in [49usize, 100, 500] {
            for spread in [5.0, 50.0, 5000.0] {
                let pts: Vec<Vec2> = (0..n)
                    .map(|_| Vec2::new(rng.range(0.0, spread), rng.range(0.0, spread * 0.3)))
                    .collect();
                let cap = 4.0;
                let mut best: f64 = cap;
                for i in 0..n {
                    for j in i + 1..n {
                        best = best.min(pts[i].distance(pts[j]));
                    }
                }
                assert_eq!(g.min_separation(&pts, cap), best, "n={n} spread={spread}");
            }
        }
    }

    #[test]
    fn history_stays_bounded_and_evenly_spaced() {
        let mut h = History::new(2);
        let pos = [Vec2::ZERO; 2];
        for t in 0..1_000_000u64 {
            let s = Sample {
                tick: t,
                ..Sample::default()
            };
            h.record(s, &[0.0, 0.0], &pos, Vec2::ZERO);
        }
        assert!(h.samples.len() <= HISTORY_CAPACITY && h.samples.len() >= HISTORY_CAPACITY / 2);
        assert_eq!(h.errors[0].len(), h.samples.len());
        let d = h.samples[1].tick - h.samples[0].tick;
        assert!(h.samples.windows(2).all(|w| w[1].tick - w[0].tick == d));
        assert!(h.samples.last().unwrap().tick > 990_000);
    }

    #[test]
    fn formation_error_ignores_a_common_shift() {
        let t = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)];
        let x = [Vec2::new(5.0, 5.0), Vec2::new(6.0, 5.0)];
        assert!(formation_error(&x, &t) < 1e-12);
        let x = [Vec2::new(0.0, 0.0), Vec2::new(3.0, 0.0)];
        assert!((formation_error(&x, &t) - 1.0).abs() < 1e-12);
    }
}
