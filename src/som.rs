//! The SOM baseline (the paper's refs. [10, 11]; docs/METHOD.md §6), for the comparison of its §3.3.2.
//!
//! Kohonen-style: the key points are the inputs, the AUVs the neurons (weights = positions). Each tick
//! is one sweep; for each key point `T` in order:
//!
//! ```text
//! winner  = the AUV nearest to T                         (any AUV; "exclusive": not yet a winner this sweep)
//! for every AUV j within r(t) of the winner (the winner included, d = |x_j − x_winner|):
//!     h   = exp(−d / ((1 − alpha)·G))
//!     x_j ← x_j + beta·h·(T − x_j);  snap x_j onto T when within `som_snap`
//! ```
//!
//! The radius `r(t)` shrinks linearly from `som_radius` to zero over `som_shrink_ticks` of a phase.
//! After the sweep each AUV's displacement goes through the same [`crate::apf::obstacle_step`] as the
//! PSO's (bounded repulsion, `v_max` clamp, no-penetration guard), so the two trackers move under the same limits. Without exclusivity one AUV
//! can win two key points and settle between them while another never wins: the failure of the
//! paper's Fig. 4. The tracking error of an AUV under SOM is its distance to the nearest key point
//! (SOM has no fixed assignment).

use crate::geometry::Vec2;
use crate::nearest::BucketGrid;
use crate::obstacle::Prepared;
use crate::params::Params;

/// Swarms from this size search on a [`BucketGrid`] (exact: the same winners as the scan); below,
/// the scan is cheaper.
pub const GRID_FROM: usize = 64;

/// Reusable buffers for a sweep.
#[derive(Clone, Debug, Default)]
pub struct SomScratch {
    start: Vec<Vec2>,
    won: Vec<bool>,
    grid: BucketGrid,
    near: Vec<u32>,
    /// AUVs not yet winners this sweep (exclusive, on the grid): once few are left they are
    /// scanned, not searched for; and where each stands in that list.
    left: Vec<u32>,
    at: Vec<u32>,
}

/// The winner for key point `t`: the AUV nearest to it (ties to the smaller index), not one that
/// has won this sweep when `exclusive`.
fn winner(
    positions: &[Vec2],
    t: Vec2,
    exclusive: bool,
    s: &SomScratch,
    grid: bool,
) -> Option<usize> {
    let won = |i: usize| exclusive && s.won[i];
    if grid && !(exclusive && s.left.len() <= GRID_FROM) {
        return s.grid.nearest(positions, t, won);
    }
    let mut best = (f64::INFINITY, usize::MAX);
    let mut consider = |i: usize| {
        let d = positions[i].distance_squared(t);
        if !won(i) && (d < best.0 || d == best.0 && i < best.1) {
            best = (d, i);
        }
    };
    if grid {
        s.left.iter().for_each(|&i| consider(i as usize));
    } else {
        (0..positions.len()).for_each(&mut consider);
    }
    (best.1 != usize::MAX).then_some(best.1)
}

/// The sweep itself (Kohonen's updates, before the obstacle step): winners searched on the grid
/// or scanned, the same result either way.
fn sweep(
    positions: &mut [Vec2],
    key_points: &[Vec2],
    exclusive: bool,
    radius: f64,
    p: &Params,
    scratch: &mut SomScratch,
    grid: bool,
) {
    let n = positions.len();
    scratch.won.clear();
    scratch.won.resize(n, false);
    let width = (1.0 - p.som_alpha) * p.som_gain;
    if grid {
        scratch.grid.build(positions, key_points);
        scratch.left.clear();
        scratch.at.clear();
        if exclusive {
            scratch.left.extend(0..n as u32);
            scratch.at.extend(0..n as u32);
        }
    }
    // One AUV's update towards `t` when within the radius of the winner at `xw`.
    let learn = |x: &mut Vec2, xw: Vec2, t: Vec2| {
        let d = x.distance(xw);
        if d > radius {
            return false;
        }
        let h = libm::exp(-d / width);
        *x += (t - *x) * (p.som_beta * h);
        if x.distance(t) < p.som_snap {
            *x = t;
        }
        true
    };
    for &t in key_points {
        let Some(w) = winner(positions, t, exclusive, scratch, grid) else {
            continue;
        };
        scratch.won[w] = true;
        if grid && exclusive {
            let k = scratch.at[w] as usize;
            scratch.left.swap_remove(k);
            if let Some(&moved) = scratch.left.get(k) {
                scratch.at[moved as usize] = k as u32;
            }
        }
        let xw = positions[w];
        if grid {
            // Each update depends on its own AUV only: any order gives the scan's result.
            let mut near = std::mem::take(&mut scratch.near);
            scratch.grid.near(xw, radius, &mut near);
            for &i in &near {
                let i = i as usize;
                if learn(&mut positions[i], xw, t) {
                    scratch.grid.moved(i, positions[i]);
                }
            }
            scratch.near = near;
        } else {
            for x in positions.iter_mut() {
                learn(x, xw, t);
            }
        }
    }
}

/// One SOM sweep over all key points.
#[allow(
    clippy::too_many_arguments,
    reason = "each input is a separate borrow of the world; a struct of them would only move the list"
)]
pub fn step(
    positions: &mut [Vec2],
    key_points: &[Vec2],
    exclusive: bool,
    phase_ticks: u64,
    obstacles: &[impl AsRef<Prepared>],
    p: &Params,
    scratch: &mut SomScratch,
    clearance: &mut [f64],
    push: &[Vec2],
) {
    let n = positions.len();
    scratch.start.clear();
    scratch.start.extend_from_slice(positions);
    let shrink = 1.0 - phase_ticks as f64 / p.som_shrink_ticks as f64;
    let radius = p.som_radius * shrink.max(0.0);
    sweep(
        positions,
        key_points,
        exclusive,
        radius,
        p,
        scratch,
        n >= GRID_FROM,
    );
    for (i, (x, s)) in positions.iter_mut().zip(&scratch.start).enumerate() {
        let mut raw = *x - *s;
        if let Some(v) = push.get(i).filter(|_| p.k_sep > 0.0) {
            raw += *v;
        }
        let (disp, _, c) = crate::apf::obstacle_step(obstacles, None, *s, raw, p);
        let next = *s + disp;
        *x = if next.is_finite() { next } else { *s };
        clearance[i] = c;
    }
}

/// Each AUV's distance to its nearest key point (SOM's tracking error), into `errors`.
pub fn nearest_errors(
    positions: &[Vec2],
    key_points: &[Vec2],
    errors: &mut [f64],
    s: &mut SomScratch,
) {
    if key_points.is_empty() {
        errors.iter_mut().for_each(|e| *e = f64::INFINITY);
        return;
    }
    let grid = positions.len().max(key_points.len()) >= GRID_FROM;
    if grid {
        s.grid.build(key_points, positions);
    }
    for (x, e) in positions.iter().zip(errors.iter_mut()) {
        let d2 = if grid {
            s.grid
                .nearest(key_points, *x, |_| false)
                .map_or(f64::INFINITY, |k| x.distance_squared(key_points[k]))
        } else {
            key_points
                .iter()
                .map(|t| x.distance_squared(*t))
                .fold(f64::INFINITY, f64::min)
        };
        *e = d2.sqrt();
    }
}

/// Key points with no AUV within `eps`.
pub fn unmatched(positions: &[Vec2], key_points: &[Vec2], eps: f64, s: &mut SomScratch) -> usize {
    let within = |t: &Vec2, x: &Vec2| x.distance_squared(*t) < eps * eps;
    if positions.len().max(key_points.len()) < GRID_FROM {
        return key_points
            .iter()
            .filter(|t| !positions.iter().any(|x| within(t, x)))
            .count();
    }
    s.grid.build(positions, key_points);
    let mut near = std::mem::take(&mut s.near);
    let count = key_points
        .iter()
        .filter(|t| {
            s.grid.near(**t, eps, &mut near);
            !near.iter().any(|&i| within(t, &positions[i as usize]))
        })
        .count();
    s.near = near;
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_neuron_winning_two_inputs_settles_between_them() {
        let p = Params {
            som_radius: 0.0,
            ..Params::default()
        };
        let keys = [Vec2::new(0.0, 0.0), Vec2::new(4.0, 0.0)];
        let mut x = vec![Vec2::new(1.0, 0.5), Vec2::new(50.0, 50.0)];
        let mut s = SomScratch::default();
        for _ in 0..2000 {
            step(
                &mut x,
                &keys,
                false,
                0,
                &[] as &[Prepared],
                &p,
                &mut s,
                &mut [0.0; 2],
                &[],
            );
        }
        let mut e = [0.0; 2];
        nearest_errors(&x, &keys, &mut e, &mut s);
        let e = e[0];
        assert!(
            e > 1.0,
            "the shared winner should hang between its inputs, error {e}"
        );
        assert_eq!(unmatched(&x, &keys, 0.2, &mut s), 2);
        // Exclusive winners fix it: each key point gets its own neuron.
        let mut x = vec![Vec2::new(1.0, 0.5), Vec2::new(50.0, 50.0)];
        for _ in 0..2000 {
            step(
                &mut x,
                &keys,
                true,
                0,
                &[] as &[Prepared],
                &p,
                &mut s,
                &mut [0.0; 2],
                &[],
            );
        }
        assert_eq!(unmatched(&x, &keys, 0.2, &mut s), 0);
    }

    /// The sweep as the paper-era code wrote it: a scan for every winner, every AUV's update.
    fn scan_sweep(positions: &mut [Vec2], keys: &[Vec2], exclusive: bool, radius: f64, p: &Params) {
        let width = (1.0 - p.som_alpha) * p.som_gain;
        let mut won = vec![false; positions.len()];
        for &t in keys {
            let mut best = (f64::INFINITY, usize::MAX);
            for (i, x) in positions.iter().enumerate() {
                let d = x.distance_squared(t);
                if !(exclusive && won[i]) && d < best.0 {
                    best = (d, i);
                }
            }
            if best.1 == usize::MAX {
                continue;
            }
            won[best.1] = true;
            let xw = positions[best.1];
            for x in positions.iter_mut() {
                let d = x.distance(xw);
                if d <= radius {
                    *x += (t - *x) * (p.som_beta * libm::exp(-d / width));
                    if x.distance(t) < p.som_snap {
                        *x = t;
                    }
                }
            }
        }
    }

    #[test]
    fn the_grid_sweep_is_the_scan_bit_for_bit() {
        let mut rng = crate::rng::SimRng::new(11);
        let mut s = SomScratch::default();
        for case in 0..24 {
            let n = GRID_FROM + (rng.uniform() * 400.0) as usize;
            let p = Params {
                som_radius: [0.0, 0.5, 3.0, 50.0][case % 4],
                ..Params::default()
            };
            let exclusive = case % 2 == 0;
            let spread = rng.range(1.0, 60.0);
            let start: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(0.0, spread), rng.range(0.0, spread)))
                .collect();
            let keys: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(0.0, spread), rng.range(0.0, spread)))
                .collect();
            let mut grid = start.clone();
            sweep(&mut grid, &keys, exclusive, p.som_radius, &p, &mut s, true);
            let mut scan = start.clone();
            scan_sweep(&mut scan, &keys, exclusive, p.som_radius, &p);
            let mut scan2 = start.clone();
            sweep(
                &mut scan2,
                &keys,
                exclusive,
                p.som_radius,
                &p,
                &mut s,
                false,
            );
            let bits = |v: &[Vec2]| {
                v.iter()
                    .map(|x| x.to_array().map(f64::to_bits))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&grid), bits(&scan), "case {case}");
            assert_eq!(bits(&scan2), bits(&scan), "case {case}");
            let (mut eg, mut es) = (vec![0.0; n], vec![0.0; n]);
            nearest_errors(&grid, &keys, &mut eg, &mut s);
            for (x, e) in grid.iter().zip(es.iter_mut()) {
                *e = keys
                    .iter()
                    .map(|t| x.distance_squared(*t))
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
            }
            assert_eq!(eg, es, "case {case}");
            let eps = spread / 40.0;
            let want = keys
                .iter()
                .filter(|t| !grid.iter().any(|x| x.distance_squared(**t) < eps * eps))
                .count();
            assert_eq!(unmatched(&grid, &keys, eps, &mut s), want, "case {case}");
        }
    }
}
