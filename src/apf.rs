//! The artificial potential field (Khatib 1986; the paper's formulas 1–3, docs/METHOD.md §4).
//!
//! With `rho = |q − q_goal|`, `D_j(q)` the distance to obstacle j and `n_j` its outward unit normal:
//!
//! ```text
//! U(q)     = U_att(q) + Σ_j U_rep,j(q)                                        (1)
//! U_att    = ½·ξ·rho²                  rho ≤ d*;   d*·ξ·rho − ½·ξ·d*²  beyond    (2, bounded pull)
//! F_att    = −ξ·(q − q_goal)           rho ≤ d*;   −d*·ξ·(q − q_goal)/rho beyond
//! U_rep,j  = ½·η·(1/D_j − 1/Q*)²       D_j ≤ Q*;   0 beyond                     (3)
//! F_rep,j  = η·(1/D_j − 1/Q*)·(1/D_j²)·n_j
//! ```
//!
//! Choices of ours, where the paper is silent:
//! - `D_j` is measured from the AUV's hull: `D_j(q) = sd_j(q) − r_auv` with `sd_j` the signed distance
//!   of the point q. A key point is where an AUV will be, so `D → 0` means contact. `D` is clamped
//!   below at `d_min`, so the force stays finite; inside an obstacle the push is outward and bounded.
//! - Ge & Cui's goal-aware repulsion (optional) multiplies `U_rep` by `(rho/d*)^n`; dividing by `d*^n`
//!   keeps `η` meaning the same as in the classic field at `rho = d*`. Its force is
//!   `(rho/d*)^n·F_rep + n·U_rep·rho^(n−2)/d*^n·(q_goal − q)`.
//! - The vortex term (optional) adds `gain·s_j·perp(F_rep,j)`, with the sense `s_j = ±1` fixed when the
//!   leader enters obstacle j's influence (towards the goal side) and released when it leaves.

use crate::geometry::Planar;
use crate::geometry::Vec2;
use crate::obstacle::{each, Prepared};
use crate::params::Params;

/// The attraction of formula (2) at `q`.
pub fn attraction(q: Vec2, goal: Vec2, p: &Params) -> Vec2 {
    let d = goal - q;
    let rho = d.length();
    if rho <= p.d_star {
        d * p.xi
    } else {
        d * (p.d_star * p.xi / rho)
    }
}

/// The attractive potential of formula (2) at `q`.
pub fn attractive_potential(q: Vec2, goal: Vec2, p: &Params) -> f64 {
    let rho = q.distance(goal);
    if rho <= p.d_star {
        0.5 * p.xi * rho * rho
    } else {
        p.d_star * p.xi * rho - 0.5 * p.xi * p.d_star * p.d_star
    }
}

/// `D` clamped below at `d_min`.
#[inline]
fn clamped(d: f64, p: &Params) -> f64 {
    if d > p.d_min {
        d
    } else {
        p.d_min
    }
}

/// Magnitude `η·(1/D − 1/Q*)/D²` of the repulsion at hull distance `d` (zero beyond `Q*`).
#[inline]
pub fn repulsion_magnitude(d: f64, p: &Params) -> f64 {
    if d > p.influence_distance {
        return 0.0;
    }
    let d = clamped(d, p);
    p.eta * (1.0 / d - 1.0 / p.influence_distance) / (d * d)
}

/// The repulsive potential `½·η·(1/D − 1/Q*)²` of formula (3) at hull distance `d`.
pub fn repulsive_potential(d: f64, p: &Params) -> f64 {
    if d > p.influence_distance {
        return 0.0;
    }
    let k = 1.0 / clamped(d, p) - 1.0 / p.influence_distance;
    0.5 * p.eta * k * k
}

/// The hull distance `D(q) = sd(q) − r_auv` from an AUV at `q` to obstacle `o`, with its normal.
#[inline]
pub fn hull_probe(o: &Prepared, q: Vec2, p: &Params) -> Option<(f64, Vec2)> {
    if !o.within(q, p.auv_radius + p.influence_distance)
        || o.box_lower_bound(q) - p.auv_radius > p.influence_distance
    {
        return None;
    }
    let pr = o.probe(q);
    let d = pr.distance - p.auv_radius;
    (d <= p.influence_distance).then_some((d, pr.normal))
}

/// The classic repulsion (formula 3) summed over all obstacles, for an AUV at `q`.
#[inline]
pub fn repulsion<O: AsRef<Prepared>>(obstacles: &[O], q: Vec2, p: &Params) -> Vec2 {
    let mut f = Vec2::ZERO;
    for o in obstacles.iter().map(AsRef::as_ref) {
        if let Some((d, n)) = hull_probe(o, q, p) {
            f += n * repulsion_magnitude(d, p);
        }
    }
    f
}

/// The nearest obstacle to an AUV at `q` within hull distance `limit`, as `(index, hull
/// distance)`; `None` when none is that close (obstacles beyond are culled by their bounding circles
/// without an exact distance).
pub fn nearest<O: AsRef<Prepared>>(
    obstacles: &[O],
    q: Vec2,
    p: &Params,
    limit: f64,
) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (j, o) in obstacles.iter().map(AsRef::as_ref).enumerate() {
        let bound = best.map_or(limit, |(_, d)| d.min(limit));
        if !o.within(q, bound + p.auv_radius) || o.box_lower_bound(q) > bound + p.auv_radius {
            continue;
        }
        let d = o.distance(q) - p.auv_radius;
        if d <= limit && best.is_none_or(|(_, bd)| d < bd) {
            best = Some((j, d));
        }
    }
    best
}

/// Most obstacles [`Near`] holds; with more close to one AUV the slow path checks them all.
pub const NEAR_MAX: usize = 8;

/// The obstacles near one AUV this tick, each probed once and reused by the repulsion, the guard and
/// the clearance measurement. "Near" is a hull distance within `Q* + v_max + d_min`: any obstacle
/// left out cannot act on the AUV, be reached by its step, or come within the clearance cap.
#[derive(Clone, Copy, Debug)]
pub struct Near {
    len: usize,
    overflow: bool,
    index: [usize; NEAR_MAX],
    distance: [f64; NEAR_MAX],
    normal: [Vec2; NEAR_MAX],
}

impl Default for Near {
    fn default() -> Self {
        Near {
            len: 0,
            overflow: false,
            index: [0; NEAR_MAX],
            distance: [0.0; NEAR_MAX],
            normal: [Vec2::ZERO; NEAR_MAX],
        }
    }
}

/// Hull distance within which an obstacle counts as near.
#[inline]
fn near_radius(p: &Params) -> f64 {
    p.influence_distance + p.v_max + p.d_min
}

/// How far beyond its bounding circle an obstacle can matter to an AUV whose step may be `extra`
/// longer than `v_max`: what an [`ObstacleGrid`](crate::obstacle::ObstacleGrid) is built and asked
/// for (it covers the near set, the guard and the clearance cap).
#[inline]
pub fn near_reach(p: &Params, extra: f64) -> f64 {
    near_radius(p) + extra + p.auv_radius
}

impl Near {
    /// Probes the obstacles near `x` (culled by squared bounding-circle distance: no square root
    /// for the far ones), for steps up to `extra` longer than `v_max` (a current's drift on top),
    /// among the obstacles `among` when an [`ObstacleGrid`](crate::obstacle::ObstacleGrid) gave
    /// them for [`near_reach`]`(p, extra)` (`None`: all).
    #[inline]
    pub fn probe_beyond<O: AsRef<Prepared>>(
        obstacles: &[O],
        among: Option<&[u32]>,
        x: Vec2,
        p: &Params,
        extra: f64,
    ) -> Near {
        let mut n = Near::default();
        let near_radius = |p: &Params| near_radius(p) + extra;
        let reach = near_radius(p) + p.auv_radius;
        for (j, o) in each(obstacles, among) {
            if !o.within(x, reach) || o.box_lower_bound(x) > reach {
                continue;
            }
            let pr = o.probe(x);
            let d = pr.distance - p.auv_radius;
            if d > near_radius(p) {
                continue;
            }
            if n.len == NEAR_MAX {
                n.overflow = true;
                continue;
            }
            n.index[n.len] = j;
            n.distance[n.len] = d;
            n.normal[n.len] = pr.normal;
            n.len += 1;
        }
        n
    }

    /// The classic repulsion (formula 3) of the near obstacles.
    #[inline]
    pub fn repulsion<O: AsRef<Prepared>>(&self, obstacles: &[O], x: Vec2, p: &Params) -> Vec2 {
        if self.overflow {
            return repulsion(obstacles, x, p);
        }
        let mut f = Vec2::ZERO;
        for k in 0..self.len {
            f += self.normal[k] * repulsion_magnitude(self.distance[k], p);
        }
        f
    }
}

/// One AUV's obstacle-aware step (ours, after the paper's conclusion that every AUV feels the
/// obstacles). From the tracker's raw step `raw` at `x`:
///
/// 1. add the bounded repulsion `k_rep·F_rep(x)` (at most `v_max` long) and clamp the sum to `v_max`;
/// 2. the no-penetration guard: remove the part of the step that would bring the hull closer than
///    `d_min` to an obstacle, to first order. Outside a convex obstacle the signed distance is convex,
///    so `D(x + v) ≥ D(x) + n·v ≥ d_min` holds exactly for circles, ellipses and rectangles; only the
///    inward normal part goes, so an AUV still slides along a wall;
/// 3. check the end of the step (concave corners, several walls) and the path to it (a step long
///    enough to pass through a thin obstacle, `Prepared::path_touches`), and halve it until no hull
///    ends closer than `min(d_min, its distance now)` to any obstacle nor touches one on the way,
///    for any accepted `v_max` and `r_auv`.
///
/// Returns `(step, repulsion term, clearance after the step)`, the clearance (centre to surface) capped
/// at `Q* + r_auv`.
#[inline(always)]
pub fn obstacle_step<O: AsRef<Prepared>>(
    obstacles: &[O],
    among: Option<&[u32]>,
    x: Vec2,
    raw: Vec2,
    p: &Params,
) -> (Vec2, Vec2, f64) {
    let reach = near_radius(p) + p.auv_radius;
    let mut near = false;
    for (_, o) in each(obstacles, among) {
        if o.within(x, reach) {
            near = true;
            break;
        }
    }
    if !near {
        // The common case, kept small enough to inline: nothing near.
        return (
            raw.clamp_norm(p.v_max),
            Vec2::ZERO,
            p.influence_distance + p.auv_radius,
        );
    }
    obstacle_step_near(obstacles, among, x, raw, p)
}

#[inline(never)]
fn obstacle_step_near<O: AsRef<Prepared>>(
    obstacles: &[O],
    among: Option<&[u32]>,
    x: Vec2,
    raw: Vec2,
    p: &Params,
) -> (Vec2, Vec2, f64) {
    commanded_step(obstacles, among, x, raw, Vec2::ZERO, p, |want| {
        want.clamp_norm(p.v_max)
    })
}

/// The no-penetration guard alone (steps 2 and 3 of [`obstacle_step`]) for a step `v` from `x`
/// that is already within `v_max`: what a step changed after the obstacle step (the AUV pair guard)
/// goes through again. Returns the guarded step and the clearance after it.
pub fn guard_step<O: AsRef<Prepared>>(
    obstacles: &[O],
    among: Option<&[u32]>,
    x: Vec2,
    v: Vec2,
    p: &Params,
) -> (Vec2, f64) {
    let near = Near::probe_beyond(obstacles, among, x, p, 0.0);
    if near.len == 0 && !near.overflow {
        return (v, p.influence_distance + p.auv_radius);
    }
    guard_near(obstacles, &near, x, v, p, 0.0)
}

/// The step `v` from `x`, guarded ([`guard_step`]), that also keeps the centre `inside` (the world's
/// rectangle less a hull: its edge is a wall): a step that would leave it slides along the edge,
/// guarded again, and if that still leaves it (an obstacle by the edge pushes out), the AUV holds.
pub fn guard_inside<O: AsRef<Prepared>>(
    obstacles: &[O],
    among: Option<&[u32]>,
    x: Vec2,
    v: Vec2,
    p: &Params,
    inside: crate::geometry::Bounds,
) -> Vec2 {
    if inside.contains(x + v) {
        return v;
    }
    let slid = inside.clamp(x + v) - x;
    let (v, _) = guard_step(obstacles, among, x, slid, p);
    if inside.contains(x + v) {
        v
    } else {
        Vec2::ZERO
    }
}

fn guard_near<O: AsRef<Prepared>>(
    obstacles: &[O],
    near: &Near,
    x: Vec2,
    mut v: Vec2,
    p: &Params,
    extra: f64,
) -> (Vec2, f64) {
    let cap = p.influence_distance + p.auv_radius;
    let near_radius = |p: &Params| near_radius(p) + extra;
    // In the frame of an obstacle that moves (`moved` over the last tick, taken as its motion
    // over this one), the step is `v − moved`: the guard keeps that from closing in, so an AUV
    // gives way to an obstacle coming at it (within `v_max`), and it checks the end of the step
    // against where the obstacle is and where it is going.
    let mut moving = false;
    // A moving obstacle is kept `d_min` plus its speed away, so one that turns back does not
    // touch either; an AUV it came too close to is moved out to that gap (as far as `v_max`
    // allows), not just kept from closing in.
    // The nearest moving obstacle's distance and motion: going along with it is the last resort.
    let mut along = (f64::INFINITY, Vec2::ZERO);
    let mut guard_one = |v: &mut Vec2, d: f64, n: Vec2, m: Vec2| {
        let allowed = if m == Vec2::ZERO {
            (d - p.d_min).max(0.0)
        } else {
            moving = true;
            if d < along.0 {
                along = (d, m);
            }
            d - p.d_min - m.length()
        };
        let inward = -(*v - m).dot(n);
        if inward > allowed {
            *v += n * (inward - allowed);
        }
    };
    if near.overflow {
        for o in obstacles.iter().map(AsRef::as_ref) {
            if o.within(x, near_radius(p) + p.auv_radius) {
                let pr = o.probe(x);
                guard_one(&mut v, pr.distance - p.auv_radius, pr.normal, o.moved);
            }
        }
    } else {
        for k in 0..near.len {
            let m = obstacles[near.index[k]].as_ref().moved;
            guard_one(&mut v, near.distance[k], near.normal[k], m);
        }
    }
    if moving {
        v = v.clamp_norm(p.v_max + extra);
    }
    for k in 0..9 {
        if k == 8 {
            // Halving found no safe step: with an obstacle coming, the step that keeps the AUV
            // where it is relative to the nearest moving one (within v_max).
            if !moving || along.1.length() > p.v_max + extra {
                break;
            }
            v = along.1;
        }
        let mut clearance = cap;
        let mut enters = false;
        let mut check = |o: &Prepared, now: f64| {
            let r = p.auv_radius;
            let end = o.distance(x + v);
            let (after, gap) = if o.moved == Vec2::ZERO {
                (end, p.d_min)
            } else {
                (
                    end.min(o.distance(x + v - o.moved)),
                    p.d_min + o.moved.length(),
                )
            };
            clearance = clearance.min(end);
            // Entering: ending closer than the gap and closer than now, or (from clear water)
            // touching the obstacle anywhere on the way, a step through a thin one included.
            if after - r < now && after - r < gap || touches_on_the_way(o, x, v, now, end, r) {
                enters = true;
            }
        };
        if near.overflow {
            for o in obstacles.iter().map(AsRef::as_ref) {
                if o.within(x, near_radius(p) + p.auv_radius) {
                    check(o, o.distance(x) - p.auv_radius);
                }
            }
        } else {
            for k in 0..near.len {
                check(obstacles[near.index[k]].as_ref(), near.distance[k]);
            }
        }
        if !enters {
            return (v, clearance);
        }
        v *= 0.5;
    }
    (Vec2::ZERO, clearance(obstacles, None, x, p))
}

/// The clearance of an AUV at `x` (centre to the nearest surface), capped at `Q* + r_auv` as every
/// clearance is: the obstacles whose bounds put them beyond the cap are skipped without a distance.
/// `among`: the obstacles an [`ObstacleGrid`](crate::obstacle::ObstacleGrid) gave for
/// [`near_reach`]`(p, 0)` (it covers the cap), or `None` for all.
pub fn clearance<O: AsRef<Prepared>>(
    obstacles: &[O],
    among: Option<&[u32]>,
    x: Vec2,
    p: &Params,
) -> f64 {
    let cap = p.influence_distance + p.auv_radius;
    let mut c = cap;
    for (_, o) in each(obstacles, among) {
        // Both bounds hold outside the obstacle (the box's is 0 inside it): cull only while the
        // clearance so far is positive.
        let beyond = c > 0.0 && (!o.within(x, c) || o.box_lower_bound(x) >= c);
        if !beyond {
            c = c.min(o.distance(x));
        }
    }
    c
}

/// Whether the hull (radius `r`, at hull distance `now` from `o` before its step `v`, centre
/// distance `after` after it) touches `o` on the way (from clear water). The obstacle has already
/// moved this tick (obstacles move first), so the step is tested against where it is now.
#[inline(always)]
fn touches_on_the_way(o: &Prepared, x: Vec2, v: Vec2, now: f64, after: f64, r: f64) -> bool {
    now >= 0.0 && o.path_touches(x, x + v, now + r, after, r)
}

/// Whether obstacle `o`, moving by `o.moved` at the start of this tick, swept over a hull of radius
/// `r` standing at `x` on its way: in its own frame, the AUV went from `x + moved` to `x`.
pub fn swept_over(o: &Prepared, x: Vec2, r: f64) -> bool {
    swept_over_at(o, x, r).is_some()
}

/// [`swept_over`] with its witness: the hull's distance from the obstacle where it touched
/// ([`Prepared::path_touch`]).
pub fn swept_over_at(o: &Prepared, x: Vec2, r: f64) -> Option<f64> {
    if o.moved == Vec2::ZERO {
        return None;
    }
    let len = o.moved.length();
    if o.distance_lower_bound(x) - len >= r {
        return None;
    }
    let a = x + o.moved;
    let (da, db) = (o.distance(a), o.distance(x));
    if db < r {
        return Some(db);
    }
    if da < r {
        return None;
    }
    o.path_touch(a, x, da, db, r)
}

/// [`obstacle_step`] in general, for an AUV whose command need not be its motion (the plain step is
/// this with no drift and the command clamped to `v_max`): the tracker's raw step plus the
/// repulsion is what it wants over ground; `command` turns that into the command through the water
/// (clamped to `v_max`, minus the current when current-aware, through the vehicle's limits); the
/// motion is the command plus the current's `drift`, guarded like any step (its reach grown by the
/// drift). Returns `(motion, repulsion term, clearance after it)`.
#[inline(always)]
pub fn commanded_step<O: AsRef<Prepared>>(
    obstacles: &[O],
    among: Option<&[u32]>,
    x: Vec2,
    raw: Vec2,
    drift: Vec2,
    p: &Params,
    command: impl FnOnce(Vec2) -> Vec2,
) -> (Vec2, Vec2, f64) {
    let extra = drift.length();
    let near = Near::probe_beyond(obstacles, among, x, p, extra);
    let push = if p.k_rep == 0.0 || near.len == 0 && !near.overflow {
        Vec2::ZERO
    } else {
        (near.repulsion(obstacles, x, p) * p.k_rep).clamp_norm(p.v_max)
    };
    let mut v = command(raw + push);
    if drift != Vec2::ZERO {
        v += drift;
    }
    if near.len == 0 && !near.overflow {
        return (v, push, p.influence_distance + p.auv_radius);
    }
    let (v, clearance) = guard_near(obstacles, &near, x, v, p, extra);
    (v, push, clearance)
}

/// The field acting on the leader key point, term by term (the page shows each).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeaderField {
    /// `F_att`, formula (2).
    pub attraction: Vec2,
    /// `Σ F_rep,j` with the Ge–Cui factor when enabled.
    pub repulsion: Vec2,
    /// The vortex term (zero when disabled).
    pub vortex: Vec2,
    /// The sum.
    pub total: Vec2,
}

/// An obstacle as the leader's field uses it: its geometry, and the vortex sense `s_j` fixed when the
/// leader entered its influence (0 while outside it). The mission's obstacle slots are one; so is
/// [`WithSense`], for a field evaluated apart from a world (a preview, a test).
pub trait FieldObstacle: AsRef<Prepared> {
    /// The vortex sense, for the field to read and fix.
    fn sense_mut(&mut self) -> &mut i8;
}

/// Geometry borrowed with a vortex sense of its own.
#[derive(Clone, Copy, Debug)]
pub struct WithSense<'a> {
    /// The obstacle.
    pub body: &'a Prepared,
    /// Its vortex sense.
    pub sense: i8,
}

impl AsRef<Prepared> for WithSense<'_> {
    fn as_ref(&self) -> &Prepared {
        self.body
    }
}

impl FieldObstacle for WithSense<'_> {
    fn sense_mut(&mut self) -> &mut i8 {
        &mut self.sense
    }
}

/// The full field on the leader key point at `q` towards `goal`. Each obstacle's vortex sense is
/// fixed here on entering its influence and released on leaving it.
pub fn leader_field<O: FieldObstacle>(
    obstacles: &mut [O],
    q: Vec2,
    goal: Vec2,
    p: &Params,
) -> LeaderField {
    let attraction = attraction(q, goal, p);
    let to_goal = goal - q;
    let rho = to_goal.length();
    let ge = if p.ge_cui && p.ge_cui_n > 0.0 {
        Some(libm::pow(rho / p.d_star, p.ge_cui_n))
    } else {
        None
    };
    let mut repulsion = Vec2::ZERO;
    let mut vortex = Vec2::ZERO;
    for o in obstacles.iter_mut() {
        let Some((d, n)) = hull_probe(o.as_ref(), q, p) else {
            *o.sense_mut() = 0;
            continue;
        };
        let mut f = n * repulsion_magnitude(d, p);
        if let Some(scale) = ge {
            let u = repulsive_potential(d, p);
            let pull = if rho > 0.0 {
                p.ge_cui_n * u * libm::pow(rho, p.ge_cui_n - 2.0) / libm::pow(p.d_star, p.ge_cui_n)
            } else {
                0.0
            };
            f = f * scale + to_goal * if pull.is_finite() { pull } else { 0.0 };
        }
        repulsion += f;
        if p.vortex {
            let s = o.sense_mut();
            if *s == 0 {
                *s = if n.perp().dot(to_goal) >= 0.0 { 1 } else { -1 };
            }
            vortex += f.perp() * (p.vortex_gain * *s as f64);
        }
    }
    LeaderField {
        attraction,
        repulsion,
        vortex,
        total: attraction + repulsion + vortex,
    }
}

/// The total potential `U(q)` of formula (1) (the page's heat map).
pub fn potential<O: AsRef<Prepared>>(obstacles: &[O], q: Vec2, goal: Vec2, p: &Params) -> f64 {
    let mut u = attractive_potential(q, goal, p);
    let scale = if p.ge_cui {
        libm::pow(q.distance(goal) / p.d_star, p.ge_cui_n)
    } else {
        1.0
    };
    for o in obstacles.iter().map(AsRef::as_ref) {
        if let Some((d, _)) = hull_probe(o, q, p) {
            u += repulsive_potential(d, p) * scale;
        }
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Obstacle;

    fn circle(x: f64, y: f64, r: f64) -> Prepared {
        Prepared::new(&Obstacle::Circle {
            center: Vec2::new(x, y),
            radius: r,
        })
    }

    #[test]
    fn attraction_is_bounded_beyond_d_star() {
        let p = Params::default();
        let near = attraction(Vec2::new(5.0, 0.0), Vec2::ZERO, &p);
        assert_eq!(near, Vec2::new(-5.0, 0.0));
        let far = attraction(Vec2::new(100.0, 0.0), Vec2::ZERO, &p);
        assert!((far.length() - p.d_star * p.xi).abs() < 1e-12);
    }

    /// The leader's force against a central finite difference of the potential at `q`.
    fn check_gradient(p: &Params, goal: Vec2) {
        let obs = [circle(10.0, 3.0, 2.0)];
        let mut field = [WithSense {
            body: &obs[0],
            sense: 0,
        }];
        let q = Vec2::new(8.0, 0.5);
        let f = leader_field(&mut field, q, goal, p).total;
        let h = 1e-6;
        let u = |q: Vec2| potential(&obs, q, goal, p);
        let g = Vec2::new(
            (u(q + Vec2::new(h, 0.0)) - u(q - Vec2::new(h, 0.0))) / (2.0 * h),
            (u(q + Vec2::new(0.0, h)) - u(q - Vec2::new(0.0, h))) / (2.0 * h),
        );
        assert!(
            (f + g).length() < 1e-4 * f.length().max(1.0),
            "{f:?} vs {g:?}"
        );
    }

    #[test]
    fn force_is_minus_the_gradient_of_the_potential() {
        check_gradient(&Params::default(), Vec2::new(30.0, 0.0));
    }

    #[test]
    fn ge_cui_force_is_minus_its_gradient_too() {
        let p = Params {
            ge_cui: true,
            ..Params::default()
        };
        check_gradient(&p, Vec2::new(14.0, 0.0));
    }

    #[test]
    fn repulsion_stays_finite_inside_an_obstacle() {
        let p = Params::default();
        let obs = [circle(0.0, 0.0, 2.0)];
        let f = repulsion(&obs, Vec2::new(0.5, 0.0), &p);
        assert!(f.is_finite() && f.x > 0.0);
        assert!(repulsion(&obs, Vec2::ZERO, &p).is_finite());
    }

    #[test]
    fn vortex_sense_is_fixed_on_entry_and_released_on_exit() {
        let p = Params {
            vortex: true,
            ..Params::default()
        };
        let obs = circle(10.0, 0.0, 2.0);
        let mut s = [WithSense {
            body: &obs,
            sense: 0,
        }];
        let goal = Vec2::new(30.0, 0.0);
        leader_field(&mut s, Vec2::new(4.0, 0.1), goal, &p);
        let first = s[0].sense;
        assert_ne!(first, 0);
        leader_field(&mut s, Vec2::new(4.0, -0.1), goal, &p);
        assert_eq!(
            s[0].sense, first,
            "sense must not flip inside the influence"
        );
        leader_field(&mut s, Vec2::new(-20.0, 0.0), goal, &p);
        assert_eq!(s[0].sense, 0);
    }
}
