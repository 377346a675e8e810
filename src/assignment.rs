//! One-to-one assignment of AUVs to key points: optimal (the Hungarian method, Kuhn–Munkres with
//! potentials, O(n³)), minimising the sum of squared distances (docs/METHOD.md §2), and banded
//! (O(N log N), near with near, for swarms of any size).

use crate::geometry::Vec2;

/// Reusable buffers, so a shape change allocates nothing once warmed up.
#[derive(Clone, Debug, Default)]
pub struct Hungarian {
    u: Vec<f64>,
    v: Vec<f64>,
    p: Vec<usize>,
    way: Vec<usize>,
    minv: Vec<f64>,
    used: Vec<bool>,
}

impl Hungarian {
    /// Writes into `slot_of[i]` the key point given to `agents[i]`, minimising
    /// `Σ |agents[i] − points[slot_of[i]]|²`. Both slices have the same length.
    pub fn assign(&mut self, agents: &[Vec2], points: &[Vec2], slot_of: &mut [usize]) {
        let n = agents.len();
        debug_assert_eq!(points.len(), n);
        let cost = |i: usize, j: usize| agents[i - 1].distance_squared(points[j - 1]);
        for buf in [&mut self.u, &mut self.v, &mut self.minv] {
            buf.clear();
            buf.resize(n + 1, 0.0);
        }
        self.p.clear();
        self.p.resize(n + 1, 0);
        self.way.clear();
        self.way.resize(n + 1, 0);
        for i in 1..=n {
            self.p[0] = i;
            let mut j0 = 0;
            self.minv.iter_mut().for_each(|m| *m = f64::INFINITY);
            self.used.clear();
            self.used.resize(n + 1, false);
            loop {
                self.used[j0] = true;
                let i0 = self.p[j0];
                let mut delta = f64::INFINITY;
                let mut j1 = 0;
                for j in 1..=n {
                    if !self.used[j] {
                        let cur = cost(i0, j) - self.u[i0] - self.v[j];
                        if cur < self.minv[j] {
                            self.minv[j] = cur;
                            self.way[j] = j0;
                        }
                        if self.minv[j] < delta {
                            delta = self.minv[j];
                            j1 = j;
                        }
                    }
                }
                if j1 == 0 {
                    // Only non-finite costs remain; keep the identity for what is left.
                    break;
                }
                for j in 0..=n {
                    if self.used[j] {
                        self.u[self.p[j]] += delta;
                        self.v[j] -= delta;
                    } else {
                        self.minv[j] -= delta;
                    }
                }
                j0 = j1;
                if self.p[j0] == 0 {
                    break;
                }
            }
            loop {
                let j1 = self.way[j0];
                self.p[j0] = self.p[j1];
                j0 = j1;
                if j0 == 0 {
                    break;
                }
            }
        }
        for (i, s) in slot_of.iter_mut().enumerate() {
            *s = i;
        }
        for j in 1..=n {
            if self.p[j] > 0 {
                slot_of[self.p[j] - 1] = j - 1;
            }
        }
    }
}

/// Pairs `points` with `slots` (both in the formation's frame, +x ahead, +y to the left), near with
/// near: both are cut, front to back, into ⌈√N⌉ bands of the same sizes, and within a band paired
/// left to right. Writes into `from[k]` the point given slot k (a permutation of `0..N`; ties go by
/// index, so the pairing repeats).
pub fn banded(points: &[Vec2], slots: &[Vec2], from: &mut Vec<usize>) {
    let n = points.len().min(slots.len());
    from.clear();
    from.extend(0..n);
    if n < 2 {
        return;
    }
    let front_first = |v: &[Vec2], a: &usize, b: &usize| v[*b].x.total_cmp(&v[*a].x).then(a.cmp(b));
    let left_first = |v: &[Vec2], a: &usize, b: &usize| v[*b].y.total_cmp(&v[*a].y).then(a.cmp(b));
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|a, b| front_first(slots, a, b));
    from.sort_by(|a, b| front_first(points, a, b));
    let bands = (1..=n).find(|k| k * k >= n).unwrap_or(1);
    let size = n.div_ceil(bands);
    let mut paired = vec![0; n];
    for (band_slots, band_points) in order.chunks_mut(size).zip(from.chunks_mut(size)) {
        band_slots.sort_by(|a, b| left_first(slots, a, b));
        band_points.sort_by(|a, b| left_first(points, a, b));
        for (&slot, &point) in band_slots.iter().zip(band_points.iter()) {
            paired[slot] = point;
        }
    }
    *from = paired;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn total(a: &[Vec2], p: &[Vec2], s: &[usize]) -> f64 {
        a.iter()
            .enumerate()
            .map(|(i, x)| x.distance_squared(p[s[i]]))
            .sum()
    }

    #[test]
    fn matches_brute_force_on_small_cases() {
        let mut rng = crate::rng::SimRng::new(3);
        let mut h = Hungarian::default();
        for _ in 0..50 {
            let n = 5;
            let a: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)))
                .collect();
            let p: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)))
                .collect();
            let mut s = vec![0; n];
            h.assign(&a, &p, &mut s);
            let mut sorted = s.clone();
            sorted.sort();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>());
            // Brute force over all permutations.
            let mut best = f64::INFINITY;
            let mut perm: Vec<usize> = (0..n).collect();
            permute(&mut perm, 0, &mut |q| best = best.min(total(&a, &p, q)));
            assert!((total(&a, &p, &s) - best).abs() < 1e-9);
        }
    }

    fn permute(v: &mut Vec<usize>, k: usize, f: &mut impl FnMut(&[usize])) {
        if k == v.len() {
            f(v);
            return;
        }
        for i in k..v.len() {
            v.swap(k, i);
            permute(v, k + 1, f);
            v.swap(k, i);
        }
    }
}
