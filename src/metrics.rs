//! Per-tick measurements (docs/METHOD.md §8) and their bounded histories.
//!
//! Every tick: each AUV's tracking error (the paper's Figs. 4 and 5), their max and mean, the formation
//! error (after removing both centroids), the minimum obstacle clearance (centre to surface; a
//! collision is a clearance below `r_auv`), the minimum distance between AUVs, path lengths, and for
//! SOM the key points left unmatched.
//!
//! Two values are capped so their cost stays linear in N: clearance is exact below
//! `Q* + r_auv` and reported as that cap beyond (no force acts there, so no collision can be near);
//! separation is exact below one `spacing` and reported as `spacing` beyond (a sort-and-sweep finds
//! every closer pair in about O(N) for a formation).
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
    cx /= n as f64;
    ct /= n as f64;
    let mut s = 0.0;
    for (x, t) in positions.iter().zip(targets) {
        s += ((*x - cx) - (*t - ct)).length_squared();
    }
    (s / n as f64).sqrt()
}

/// Buffers for the minimum-separation search: a sort-and-sweep along the swarm's longer axis.
///
/// AUVs are kept sorted by their projection on that axis. They move at most `v_max` a tick, so last
/// tick's order is nearly right and an insertion sort repairs it in about O(N) (beyond a budget of
/// moves it falls back to a full sort). The sweep then compares each AUV only with those ahead of it
/// on the axis by less than the best distance so far, which is at most the cap: a few neighbours in
/// any formation. The order is a cache, not state: the answer does not depend on it.
#[derive(Clone, Debug, Default)]
pub struct SeparationGrid {
    order: Vec<u32>,
    keys: Vec<f64>,
    axis_y: bool,
}

/// Below this many AUVs the pairs are checked directly.
const BRUTE_FORCE_MAX: usize = 24;

impl SeparationGrid {
    /// The smallest distance between two of `positions`, capped at `cap`.
    ///
    /// `hint` is an upper bound of the answer when one is known (last tick's minimum plus twice the
    /// largest step: no pair closes or opens faster); it narrows the sweep window from the start, which
    /// matters in dense swarms. When no pair is found below it, the search runs again with `cap`.
    pub fn min_separation(&mut self, positions: &[Vec2], cap: f64, hint: f64) -> f64 {
        let window = if hint.is_finite() && hint > 0.0 {
            hint.min(cap)
        } else {
            cap
        };
        let found = self.search(positions, window);
        if found < window || window >= cap {
            found
        } else {
            self.search(positions, cap)
        }
    }

    /// The smallest distance below `cap`, or `cap`.
    fn search(&mut self, positions: &[Vec2], cap: f64) -> f64 {
        let n = positions.len();
        let mut best2 = cap * cap;
        if n <= BRUTE_FORCE_MAX {
            for i in 0..n {
                for j in i + 1..n {
                    let d2 = positions[i].distance_squared(positions[j]);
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
        let ext = hi - lo;
        // Change axis only when the other is clearly longer, so the order stays nearly sorted.
        let flip = if self.axis_y {
            ext.x > 1.5 * ext.y
        } else {
            ext.y > 1.5 * ext.x
        };
        if flip || self.order.len() != n {
            self.axis_y = if self.order.len() != n {
                ext.y > ext.x
            } else {
                !self.axis_y
            };
            self.order.clear();
            self.order.extend(0..n as u32);
        }
        let key = |p: Vec2, y: bool| if y { p.y } else { p.x };
        self.keys.clear();
        for &i in &self.order {
            self.keys.push(key(positions[i as usize], self.axis_y));
        }
        // Insertion sort with a budget of moves, then a full sort.
        let mut moves = 0usize;
        let budget = 8 * n;
        let mut sorted = true;
        'outer: for a in 1..n {
            let (k, o) = (self.keys[a], self.order[a]);
            let mut b = a;
            while b > 0 && self.keys[b - 1] > k {
                self.keys[b] = self.keys[b - 1];
                self.order[b] = self.order[b - 1];
                b -= 1;
                moves += 1;
                if moves > budget {
                    self.keys[b] = k;
                    self.order[b] = o;
                    sorted = false;
                    break 'outer;
                }
            }
            self.keys[b] = k;
            self.order[b] = o;
        }
        if !sorted {
            let y = self.axis_y;
            self.order.sort_unstable_by(|&a, &b| {
                key(positions[a as usize], y).total_cmp(&key(positions[b as usize], y))
            });
            self.keys.clear();
            for &i in &self.order {
                self.keys.push(key(positions[i as usize], y));
            }
        }
        let mut best = best2.sqrt();
        for a in 0..n {
            let pa = positions[self.order[a] as usize];
            let ka = self.keys[a];
            for b in a + 1..n {
                if self.keys[b] - ka >= best {
                    break;
                }
                let d2 = pa.distance_squared(positions[self.order[b] as usize]);
                if d2 < best2 {
                    best2 = d2;
                    best = d2.sqrt();
                }
            }
        }
        best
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
        for n in [25usize, 100, 500] {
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
                for hint in [f64::INFINITY, cap, best + 0.2, best * 0.5] {
                    assert_eq!(
                        g.min_separation(&pts, cap, hint),
                        best,
                        "n={n} spread={spread} hint={hint}"
                    );
                }
                // Again after a small shuffle: the cached order is nearly, not exactly, right.
                let moved: Vec<Vec2> = pts
                    .iter()
                    .map(|p| *p + Vec2::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3)))
                    .collect();
                let mut want: f64 = cap;
                for i in 0..n {
                    for j in i + 1..n {
                        want = want.min(moved[i].distance(moved[j]));
                    }
                }
                assert_eq!(
                    g.min_separation(&moved, cap, best + 0.9),
                    want,
                    "n={n} spread={spread} moved"
                );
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
