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
use crate::obstacle::Prepared;
use crate::params::Params;

/// Reusable buffers for a sweep.
#[derive(Clone, Debug, Default)]
pub struct SomScratch {
    start: Vec<Vec2>,
    won: Vec<bool>,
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
    scratch.won.clear();
    scratch.won.resize(n, false);
    let width = (1.0 - p.som_alpha) * p.som_gain;
    let shrink = 1.0 - phase_ticks as f64 / p.som_shrink_ticks as f64;
    let radius = p.som_radius * shrink.max(0.0);
    for &t in key_points {
        let mut winner = usize::MAX;
        let mut best = f64::INFINITY;
        for (i, x) in positions.iter().enumerate() {
            if exclusive && scratch.won[i] {
                continue;
            }
            let d = x.distance_squared(t);
            if d < best {
                best = d;
                winner = i;
            }
        }
        if winner == usize::MAX {
            continue;
        }
        scratch.won[winner] = true;
        let xw = positions[winner];
        for x in positions.iter_mut() {
            let d = x.distance(xw);
            if d > radius {
                continue;
            }
            let h = libm::exp(-d / width);
            *x += (t - *x) * (p.som_beta * h);
            if x.distance(t) < p.som_snap {
                *x = t;
            }
        }
    }
    for (i, (x, s)) in positions.iter_mut().zip(&scratch.start).enumerate() {
        let mut raw = *x - *s;
        if let Some(v) = push.get(i).filter(|_| p.k_sep > 0.0) {
            raw += *v;
        }
        let (disp, _, c) = crate::apf::obstacle_step(obstacles, *s, raw, p);
        let next = *s + disp;
        *x = if next.is_finite() { next } else { *s };
        clearance[i] = c;
    }
}

/// Distance from `x` to its nearest key point (SOM's tracking error).
pub fn nearest_error(x: Vec2, key_points: &[Vec2]) -> f64 {
    key_points
        .iter()
        .map(|t| x.distance_squared(*t))
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

/// Key points with no AUV within `eps`.
pub fn unmatched(positions: &[Vec2], key_points: &[Vec2], eps: f64) -> usize {
    key_points
        .iter()
        .filter(|t| {
            !positions
                .iter()
                .any(|x| x.distance_squared(**t) < eps * eps)
        })
        .count()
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
        let e = nearest_error(x[0], &keys);
        assert!(
            e > 1.0,
            "the shared winner should hang between its inputs, error {e}"
        );
        assert_eq!(unmatched(&x, &keys, 0.2), 2);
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
        assert_eq!(unmatched(&x, &keys, 0.2), 0);
    }
}
