//! The improved particle swarm tracker (the paper's ref. \[12\], reconstructed; docs/METHOD.md §3).
//!
//! Each AUV is a particle. The swarm's global best is replaced by the AUV's own key point `Tar_i`:
//!
//! ```text
//! v_i ← w·v_i + c1·r1 ⊙ (pbest_i − x_i) + c2·r2 ⊙ (Tar_i − x_i) + k_rep·F_rep(x_i)
//! if |v_i| > v_max:  v_i ← v_max · v_i/|v_i|          (clamp by norm: keeps the heading)
//! x_i ← x_i + v_i
//! ```
//!
//! `r1, r2 ~ U(0,1)` per component from the run's seeded generator, drawn in a fixed order (AUV by
//! AUV: r1.x, r1.y, r2.x, r2.y). The fitness is `f_i(x) = |x − Tar_i|`; the target moves, so each tick
//! the stored `pbest_i` is re-scored against the current `Tar_i` and replaced when `x_i` is closer.
//! The obstacle term is ours, after the paper's conclusion ("the effect of static obstacles on each
//! AUV is regarded as the repulsion force"); it is bounded by `v_max` before the sum, and
//! [`apf::obstacle_step`] then guards the step against entering an obstacle.
//!
//! In a moving world ([`Sea`]) the update is what the AUV wants to do over ground; the command
//! through the water is that (minus the current when current-aware) within `v_max`, through the
//! vehicle's limits, and the motion is the command plus the current ([`apf::commanded_step`]). A
//! failed AUV is not updated.

use crate::apf;
use crate::geometry::{Planar, Vec2};
use crate::obstacle::{ObstacleGrid, Prepared};
use crate::params::Params;
use crate::rng::SimRng;
use crate::vehicle::Vehicle;

/// What moves an AUV besides its tracker: the water, the vehicle, failure; and which obstacles can
/// be near it.
#[derive(Debug, Default)]
pub struct Sea<'a> {
    /// The current at each AUV this tick, m/tick (empty: still water).
    pub drift: &'a [Vec2],
    /// Commands allow for the current (`current_aware`).
    pub aware: bool,
    /// The vehicle model.
    pub vehicle: Vehicle,
    /// Unicycle headings (empty for point masses).
    pub headings: &'a mut [f64],
    /// Unicycle speeds (empty for point masses).
    pub speeds: &'a mut [f64],
    /// `failed[i]`: AUV i has failed (empty: none).
    pub failed: &'a [bool],
    /// The tick's obstacle grid, built for [`apf::near_reach`] with the tick's largest drift
    /// (`None`: every AUV looks at every obstacle).
    pub near: Option<&'a ObstacleGrid>,
}

/// The terms of one AUV's last velocity update (the page's "learn" panel).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms {
    /// `w·v_i`.
    pub inertia: Vec2,
    /// `c1·r1 ⊙ (pbest_i − x_i)`.
    pub cognitive: Vec2,
    /// `c2·r2 ⊙ (Tar_i − x_i)`.
    pub social: Vec2,
    /// `k_rep·F_rep(x_i)`, bounded.
    pub repulsion: Vec2,
}

/// The per-AUV state the PSO updates, and what it measures on the way.
pub struct Swarm<'a> {
    /// Positions `x_i`.
    pub positions: &'a mut [Vec2],
    /// Velocities `v_i`.
    pub velocities: &'a mut [Vec2],
    /// Personal bests `pbest_i`.
    pub pbest: &'a mut [Vec2],
    /// Written: each AUV's tracking error `|x_i − Tar_i|` after the step, m.
    pub errors: &'a mut [f64],
    /// Written: each AUV's obstacle clearance after the step (capped), m.
    pub clearance: &'a mut [f64],
    /// Read: each AUV's separation velocity this tick (`separation.rs`; empty: none).
    pub push: &'a [Vec2],
}

/// One PSO iteration for every AUV. `targets[i]` is AUV i's key point. `watch` selects the AUV whose
/// terms are written to `terms`. Returns how many AUVs were quarantined (a non-finite update is
/// dropped: velocity zeroed, position kept).
#[allow(
    clippy::too_many_arguments,
    reason = "each input is a separate borrow of the world (the swarm mutably, the rest shared); a struct of them would only move the list"
)]
pub fn step(
    swarm: Swarm<'_>,
    targets: &[Vec2],
    obstacles: &[impl AsRef<Prepared>],
    p: &Params,
    w: f64,
    rng: &mut SimRng,
    watch: usize,
    terms: &mut Terms,
    sea: Sea<'_>,
) -> usize {
    let plain = sea.drift.is_empty() && sea.vehicle.is_point_mass();
    let unicycle = !sea.vehicle.is_point_mass();
    let Swarm {
        positions,
        velocities,
        pbest,
        errors,
        clearance,
        push,
    } = swarm;
    let mut quarantined = 0;
    let n = positions.len();
    let (velocities, pbest, errors, clearance) = (
        &mut velocities[..n],
        &mut pbest[..n],
        &mut errors[..n],
        &mut clearance[..n],
    );
    let targets = &targets[..n];
    for i in 0..n {
        let x = positions[i];
        let t = targets[i];
        if sea.failed.get(i).copied().unwrap_or(false) {
            velocities[i] = Vec2::ZERO;
            errors[i] = x.distance(t);
            continue;
        }
        if x.distance_squared(t) < pbest[i].distance_squared(t) {
            pbest[i] = x;
        }
        let (r1x, r1y) = rng.uniform_pair();
        let (r2x, r2y) = rng.uniform_pair();
        let inertia = velocities[i] * w;
        let cognitive = (pbest[i] - x) * Vec2::new(r1x, r1y) * p.c1;
        let social = (t - x) * Vec2::new(r2x, r2y) * p.c2;
        let mut raw = inertia + cognitive + social;
        if let Some(s) = push.get(i).filter(|_| p.k_sep > 0.0) {
            raw += *s;
        }
        let (v, repulsion, c) = if plain {
            apf::obstacle_step(
                obstacles,
                sea.near.and_then(|g| g.near(x, apf::near_reach(p, 0.0))),
                x,
                raw,
                p,
            )
        } else {
            let u = sea.drift.get(i).copied().unwrap_or(Vec2::ZERO);
            let (mut h, mut s) = (0.0, 0.0);
            if unicycle {
                (h, s) = (sea.headings[i], sea.speeds[i]);
            }
            let among = sea
                .near
                .and_then(|g| g.near(x, apf::near_reach(p, u.length())));
            let out = apf::commanded_step(obstacles, among, x, raw, u, p, |want| {
                let cmd = if sea.aware { want - u } else { want };
                sea.vehicle.track(
                    cmd.clamp_norm(p.v_max),
                    x.distance(t),
                    &mut h,
                    &mut s,
                    p.v_max,
                )
            });
            if unicycle {
                // The guard may have stopped it short: its speed is at most what it made good.
                sea.headings[i] = h;
                sea.speeds[i] = s.min((out.0 - u).length());
            }
            out
        };
        let next = x + v;
        if v.is_finite() && next.is_finite() {
            velocities[i] = v;
            positions[i] = next;
            clearance[i] = c;
        } else {
            velocities[i] = Vec2::ZERO;
            quarantined += 1;
        }
        errors[i] = positions[i].distance(t);
        if i == watch {
            *terms = Terms {
                inertia,
                cognitive,
                social,
                repulsion,
            };
        }
    }
    quarantined
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converges_onto_a_fixed_target_and_respects_v_max() {
        let p = Params::default();
        let mut x = vec![Vec2::new(0.0, 0.0), Vec2::new(10.0, -3.0)];
        let mut v = vec![Vec2::ZERO; 2];
        let mut pb = x.clone();
        let t = vec![Vec2::new(5.0, 5.0), Vec2::new(-2.0, 1.0)];
        let mut rng = SimRng::new(1);
        let mut terms = Terms::default();
        for _ in 0..400 {
            let before = x.clone();
            let (mut e, mut c) = ([0.0; 2], [0.0; 2]);
            let swarm = Swarm {
                positions: &mut x,
                velocities: &mut v,
                pbest: &mut pb,
                errors: &mut e,
                clearance: &mut c,
                push: &[],
            };
            step(
                swarm,
                &t,
                &[] as &[crate::obstacle::Prepared],
                &p,
                p.w,
                &mut rng,
                0,
                &mut terms,
                Sea::default(),
            );
            for i in 0..2 {
                assert!(before[i].distance(x[i]) <= p.v_max + 1e-12);
            }
        }
        for i in 0..2 {
            assert!(x[i].distance(t[i]) < p.eps(), "AUV {i} at {:?}", x[i]);
        }
    }
}
