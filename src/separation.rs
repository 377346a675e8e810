//! AUVs never overlap (ours; `docs/METHOD.md` §4): a bounded separation velocity between AUVs, and
//! the no-penetration guard extended to AUV pairs.
//!
//! With `e = |x_i − x_j| − 2·r_auv` the hull gap of AUVs i and j (at the start of the tick):
//!
//! ```text
//! v_sep,i = clamp_{v_max}( Σ_{j: e < R_sep} k_sep · (1/max(e, e_min) − 1/R_sep) · (x_i − x_j)/|x_i − x_j| )
//! ```
//!
//! the shape of formula (3), measured between hulls. It is added to each AUV's command like the
//! obstacle repulsion, before the `v_max` clamp and the obstacle guard. Key points are `spacing`
//! apart, and `R_sep < spacing − 2·r_auv` is required, so a formed shape feels none of it. A filled
//! shape's key points are closer (the fill's pitch, `2·r_auv + g_f`): its reach shrinks with the
//! hull gap between key points, `R_sep · g_f / (spacing − 2·r_auv)` ([`Params::sep_reach`]), so it too feels
//! none.
//!
//! Then the **pair guard**, after every AUV has moved, in two passes like the obstacle guard's:
//!
//! 1. to first order: for each pair close at the start of the tick, the part of their relative step
//!    that would close the hull gap below `e_min` is removed, shared by how much each AUV's own step
//!    closes it (one moving away, the front of a queue, keeps its step; the rest, sliding past each
//!    other, is kept, so two AUVs meeting head-on go round each other instead of locking; one the
//!    guard has held [`HOLD_TICKS`] in a row also gives way to its right, so two on one line with
//!    nothing sliding pass port to port); a corrected step goes through the obstacle guard again;
//! 2. exactly: a pair whose hulls still end closer than `e_min`, and closer than they began, has the
//!    steps that close it halved (from where they began), up to four times, then cancelled, round
//!    after round until no pair closes: an AUV stopped can stop the one behind it, so a queue stops
//!    from its front back, and the rest of the crowd moves on. A shorter step along
//!    the same direction stays clear of convex obstacles (the obstacle guard's bound holds along the
//!    whole step), so this pass never pushes an AUV into one.
//!
//! Pairs come from one uniform grid a tick (`pairs.rs`), at the larger of the two cut-offs: the work is
//! O(N) for any spread-out layout and the order (hence every sum) is fixed.

use crate::geometry::{Bounds, Planar, Vec2};
use crate::obstacle::{ObstacleGrid, Prepared};
use crate::pairs::{Pair, PairGrid};
use crate::params::Params;

/// Reusable buffers: the close pairs and the per-AUV results.
#[derive(Clone, Debug, Default)]
pub struct Separation {
    /// The pairs close at the start of the tick (found by [`Separation::compute`]).
    grid: PairGrid,
    /// The cut-off `grid` found its pairs at (0 once they no longer describe the tick's start).
    cut: f64,
    /// The separation velocity of each AUV this tick.
    pub push: Vec<Vec2>,
    scale: Vec<f64>,
    /// `moved_in[k]`: 1 + the last round of the exact pass that set AUV k's step.
    moved_in: Vec<u32>,
    /// The candidate pairs of the last guard (close at the start of the tick).
    pairs: Vec<(u32, u32)>,
    closing: Vec<(u32, u32)>,
    /// Each AUV's candidate pairs, as indices into `pairs` in ascending order: AUV k's are
    /// `of_auv[of_start[k]..of_start[k + 1]]`.
    of_start: Vec<u32>,
    of_auv: Vec<u32>,
    /// The AUVs the last round of the exact pass moved, and the pairs the next round looks at.
    moved: Vec<u32>,
    frontier: Vec<u32>,
    /// Whether `pairs` holds the last guard's candidates (for [`Separation::contacts`]).
    fresh: bool,
    /// Where AUV centres may be (the world's rectangle less a hull; `None`: anywhere): a step the
    /// guard corrects is kept inside it, and the exact pass only shortens steps, so it stays.
    pub inside: Option<Bounds>,
}

/// Ticks in a row the guard shortens an AUV's step before that AUV also sidesteps (see
/// [`Separation::guard`]).
pub const HOLD_TICKS: u16 = 20;

/// The centre distance below which a pair is close enough to matter this tick: to the separation
/// velocity (`2·r_auv + reach`) or to the pair guard (`2·r_auv + e_min + 2·v_max`: no two AUVs
/// farther apart can come within `e_min` in one step). Zero when both are off.
fn pair_cut(p: &Params, reach: f64) -> f64 {
    let two_r = 2.0 * p.auv_radius;
    let sep = if p.k_sep > 0.0 && reach > 0.0 {
        two_r + reach
    } else {
        0.0
    };
    let guard = if p.separation_guard {
        guard_cut(p)
    } else {
        0.0
    };
    sep.max(guard)
}

fn guard_cut(p: &Params) -> f64 {
    2.0 * p.auv_radius + p.sep_min_gap + 2.0 * p.v_max
}

impl Separation {
    /// Buffers, empty (they grow on the first ticks, then stay).
    pub fn new() -> Separation {
        Separation::default()
    }

    /// The pairs [`Separation::compute`] found close at the start of the last tick (closer than its
    /// cut-off; none once [`Separation::contacts`] searched afresh).
    pub fn near_pairs(&self) -> &[Pair] {
        if self.cut > 0.0 {
            self.grid.pairs()
        } else {
            &[]
        }
    }

    /// Finds the pairs close at the start of the tick, at `positions`, and computes
    /// [`Separation::push`] from them, pushing apart within `reach` (the hull gap, [`Params::sep_reach`]).
    /// [`Separation::guard`] then works on these pairs: call this first, with the positions the
    /// guard gets as `before`.
    pub fn compute(&mut self, positions: &[Vec2], p: &Params, reach: f64) {
        let n = positions.len();
        self.push.clear();
        self.push.resize(n, Vec2::ZERO);
        self.cut = pair_cut(p, reach);
        self.grid.find(positions, self.cut);
        if p.k_sep == 0.0 || n < 2 || reach <= 0.0 {
            return;
        }
        let two_r = 2.0 * p.auv_radius;
        let cut = two_r + reach;
        let cut2 = cut * cut;
        for &Pair { i, j, d2 } in self.grid.pairs() {
            if d2 >= cut2 {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let d = d2.sqrt();
            let e = (d - two_r).max(p.sep_min_gap);
            let mag = p.k_sep * (1.0 / e - 1.0 / reach);
            if mag > 0.0 {
                // Coincident AUVs push apart along +x / −x (by index), never along NaN.
                let dir = if d > 0.0 {
                    (positions[i] - positions[j]) / d
                } else {
                    Vec2::X
                };
                self.push[i] += dir * mag;
                self.push[j] -= dir * mag;
            }
        }
        for v in &mut self.push {
            *v = v.clamp_norm(p.v_max);
        }
    }

    /// The pair guard (see the module docs). `before` are the positions at the start of the tick;
    /// `near` the tick's obstacle grid (`None`: all obstacles) for the obstacle guard a corrected step
    /// goes through again;
    /// `positions` and `velocities` are updated in place; [`Separation::shortened`] then lists the
    /// AUVs whose step changed. `pressed[i]` (empty: none) marks an AUV a moving obstacle is close
    /// to: in a pair with one that is not, the other gives way all of the excess (it is pushed
    /// aside), so the pressed one is not pinned between its neighbour and the obstacle. `held[i]`
    /// (empty: none) counts the ticks in a row the guard has shortened AUV i's step
    /// ([`Separation::shortened`]); one held [`HOLD_TICKS`] or more gives way to its right as
    /// well, so a lock head-on breaks.
    #[allow(
        clippy::too_many_arguments,
        reason = "the swarm's three arrays, the obstacles and their grid, the parameters, the pressed and the held are separate borrows of the world"
    )]
    pub fn guard(
        &mut self,
        before: &[Vec2],
        positions: &mut [Vec2],
        velocities: &mut [Vec2],
        obstacles: &[impl AsRef<Prepared>],
        near: Option<&ObstacleGrid>,
        p: &Params,
        pressed: &[bool],
        held: &[u16],
    ) {
        let n = positions.len();
        self.scale.clear();
        self.fresh = false;
        if n < 2 || !p.separation_guard {
            return;
        }
        self.scale.resize(n, 1.0);
        let two_r = 2.0 * p.auv_radius;
        let limit = two_r + p.sep_min_gap;
        // 1. To first order: remove from each close pair's relative step the part that would close
        //    the gap below e_min, half from each (pairs in a fixed order, each once).
        let mut pairs = std::mem::take(&mut self.pairs);
        pairs.clear();
        let cut2 = guard_cut(p) * guard_cut(p);
        debug_assert_eq!(
            self.push.len(),
            n,
            "Separation::compute(before) comes first"
        );
        // (A plain loop: the size-optimised wasm build called the filter's and the map's closures
        // for every pair.)
        for q in self.grid.pairs() {
            if q.d2 < cut2 {
                pairs.push((q.i, q.j));
            }
        }
        for &(i, j) in &pairs {
            let (i, j) = (i as usize, j as usize);
            let d = before[i].distance(before[j]);
            let n_ij = if d > 0.0 {
                (before[i] - before[j]) / d
            } else {
                Vec2::X
            };
            let v_i = positions[i] - before[i];
            let v_j = positions[j] - before[j];
            // Each AUV's own share of the closing: one moving away (the front of a queue) keeps
            // its step, and the one catching up gives way.
            let (a_i, a_j) = (-v_i.dot(n_ij), v_j.dot(n_ij));
            let approach = a_i + a_j;
            let allowed = (d - limit).max(0.0);
            if approach > allowed {
                let excess = approach - allowed;
                let (p_i, p_j) = (a_i.max(0.0), a_j.max(0.0));
                let is = |k: usize| pressed.get(k).copied().unwrap_or(false);
                let (s_i, s_j) = match (is(i), is(j)) {
                    (true, false) => (0.0, 1.0),
                    (false, true) => (1.0, 0.0),
                    _ if p_i + p_j > 0.0 => (p_i / (p_i + p_j), p_j / (p_i + p_j)),
                    _ => (0.5, 0.5),
                };
                // One the guard has held for HOLD_TICKS in a row gives way to starboard as well
                // (the right of its closing step), by half what it gave up: two AUVs locked
                // head-on on one line, with nothing sliding to keep, pass port to port.
                let side = n_ij.perp() * (0.5 * excess);
                let turn = |k: usize| held.get(k).is_some_and(|h| *h >= HOLD_TICKS);
                let (t_i, t_j) = (f64::from(u8::from(turn(i))), f64::from(u8::from(turn(j))));
                positions[i] = before[i] + v_i + (n_ij * excess + side * t_i) * s_i;
                positions[j] = before[j] + v_j - (n_ij * excess + side * t_j) * s_j;
                if s_i > 0.0 {
                    self.scale[i] = 0.5;
                }
                if s_j > 0.0 {
                    self.scale[j] = 0.5;
                }
            }
        }
        self.pairs = pairs;
        self.fresh = true;
        // The corrected steps go through the obstacle guard again, and stay within v_max.
        for i in 0..n {
            if self.scale[i] < 1.0 {
                let v = (positions[i] - before[i]).clamp_norm(p.v_max);
                let among = near.and_then(|g| g.near(before[i], crate::apf::near_reach(p, 0.0)));
                let (mut v, _) = crate::apf::guard_step(obstacles, among, before[i], v, p);
                if let Some(inside) = self.inside {
                    v = crate::apf::guard_inside(obstacles, among, before[i], v, p, inside);
                }
                positions[i] = before[i] + v;
                velocities[i] = v;
            }
        }
        // 2. Exactly: a pair that still ends closer than e_min, and closer than it began, has both
        //    steps halved, up to four times; then the steps of the pairs still closing are
        //    cancelled, round after round, until none closes. Every round from the fifth on stops
        //    at least one more AUV for good (a closing pair has an AUV whose own step closes it, or
        //    both give way, and a pair of two stopped AUVs is as far apart as it began), so the
        //    rounds end within 4 + n. (Cancelling every step of the tick after a fixed number of
        //    rounds instead held a forming swarm of 1,024 still most of the time.)
        //    Only pairs close at the start can end close (no AUV moves more than v_max): the
        //    candidates found in pass 1 are all the exact pass looks at.
        //    A pair neither of whose AUVs the last round moved is as it was then: not closing (had it
        //    been, the round would have moved one of them), so later rounds look only at the pairs
        //    of the AUVs the round before moved (from each AUV's list of pairs, in the pairs' order:
        //    a queue of N held at its front takes N rounds, each of a few pairs).
        let limit2 = limit * limit;
        self.moved_in.clear();
        self.moved_in.resize(n, 0);
        self.index_pairs(n);
        self.frontier.clear();
        self.frontier.extend(0..self.pairs.len() as u32);
        let rounds = 4 + n as u32 + 1;
        for round in 0..rounds {
            let mut pairs = std::mem::take(&mut self.closing);
            pairs.clear();
            // (A plain loop: the size-optimised wasm build calls a filter's closure per pair.)
            for &q in &self.frontier {
                let (i, j) = self.pairs[q as usize];
                let (iu, ju) = (i as usize, j as usize);
                let d2 = positions[iu].distance_squared(positions[ju]);
                let b2 = before[iu].distance_squared(before[ju]);
                if d2 < limit2 && d2 < b2
                    || b2 >= two_r * two_r && crossed(before, positions, iu, ju, two_r)
                {
                    pairs.push((i, j));
                }
            }
            let done = pairs.is_empty();
            for &(i, j) in &pairs {
                let (i, j) = (i as usize, j as usize);
                let n_ij = (before[i] - before[j]).unit_or_zero();
                let closes =
                    |k: usize, sign: f64| -((positions[k] - before[k]).dot(n_ij)) * sign > 0.0;
                let (c_i, c_j) = (closes(i, 1.0), closes(j, -1.0));
                for (k, c) in [(i, c_i), (j, c_j)] {
                    // Only an AUV whose own step closes the pair gives way (both when neither does).
                    if !(c || !c_i && !c_j) {
                        continue;
                    }
                    let step = positions[k] - before[k];
                    let v = if round < 4 { step * 0.5 } else { Vec2::ZERO };
                    positions[k] = before[k] + v;
                    velocities[k] = v;
                    self.scale[k] = 0.0;
                    if self.moved_in[k] != round + 1 {
                        self.moved_in[k] = round + 1;
                        self.moved.push(k as u32);
                    }
                }
            }
            self.closing = pairs;
            if done {
                return;
            }
            // The next round's pairs: those of the AUVs this one moved, once each, in order.
            self.frontier.clear();
            for &k in &self.moved {
                let k = k as usize;
                let (a, b) = (self.of_start[k] as usize, self.of_start[k + 1] as usize);
                self.frontier.extend_from_slice(&self.of_auv[a..b]);
            }
            self.moved.clear();
            self.frontier.sort_unstable();
            self.frontier.dedup();
        }
        // Not reached (see above); kept so that the guard's promise does not rest on that alone.
        positions.copy_from_slice(before);
        velocities.iter_mut().for_each(|v| *v = Vec2::ZERO);
        self.scale.iter_mut().for_each(|s| *s = 0.0);
    }

    /// Lists each of the `n` AUVs' candidate pairs (`of_start`, `of_auv`) by a counting sort of
    /// `pairs`, so each AUV's come in the pairs' order.
    fn index_pairs(&mut self, n: usize) {
        self.of_start.clear();
        self.of_start.resize(n + 1, 0);
        for &(i, j) in &self.pairs {
            self.of_start[i as usize] += 1;
            self.of_start[j as usize] += 1;
        }
        // Each AUV's end, then filled from the back: each list comes out in the pairs' order and
        // each end falls back to its start.
        let mut total = 0;
        for s in &mut self.of_start[..n] {
            total += *s;
            *s = total;
        }
        self.of_start[n] = total;
        self.of_auv.clear();
        self.of_auv.resize(total as usize, 0);
        for (q, &(i, j)) in self.pairs.iter().enumerate().rev() {
            for k in [j as usize, i as usize] {
                self.of_start[k] -= 1;
                self.of_auv[self.of_start[k] as usize] = q as u32;
            }
        }
    }
}

/// Whether AUVs `i` and `j`, both moving straight over the tick from `before` to `after`, came
/// closer than `two_r` on the way (hulls touching between ticks, both ends apart: two long steps
/// that cross). The gap `d(t) = d0 + t·(v_i − v_j)` is smallest at `t* = −d0·Δv / |Δv|²` in [0, 1].
/// Inlined by force: the size-optimised wasm build called it for every pair of the exact pass.
#[inline(always)]
fn crossed(before: &[Vec2], after: &[Vec2], i: usize, j: usize, two_r: f64) -> bool {
    let d0 = before[i] - before[j];
    let dv = (after[i] - before[i]) - (after[j] - before[j]);
    let vv = dv.dot(dv);
    let toward = -d0.dot(dv);
    // Moving apart (or not at all): the gap is smallest at the start, which the caller knows is
    // clear. Without the division, with the same answer as `t* = 0`.
    if vv == 0.0 || toward <= 0.0 {
        return false;
    }
    let t = if toward >= vv { 1.0 } else { toward / vv };
    (d0 + dv * t).length_squared() < two_r * two_r
}

impl Separation {
    /// The AUVs whose step the last [`Separation::guard`] shortened, in index order.
    pub fn shortened(&self) -> impl Iterator<Item = usize> + '_ {
        self.each_shortened()
            .enumerate()
            .filter(|(_, s)| *s)
            .map(|(i, _)| i)
    }

    /// For each AUV in order, whether the last guard changed its step (nothing when the guard
    /// did not run).
    pub fn each_shortened(&self) -> impl Iterator<Item = bool> + '_ {
        self.scale.iter().map(|s| *s < 1.0)
    }

    /// The smallest distance between two AUVs at `positions`, when this tick's close pairs settle it:
    /// no pair moves closer by more than twice the longest step (`before`, the positions
    /// [`Separation::compute`] had, to `positions`), so a pair that ends closer than the cut-off less
    /// that began within the cut-off and is listed. `None` when no listed pair ends that close (the
    /// caller searches all pairs then).
    pub fn min_separation(&self, before: &[Vec2], positions: &[Vec2]) -> Option<f64> {
        if self.cut <= 0.0 || before.len() != positions.len() || self.push.len() != positions.len()
        {
            return None;
        }
        let step2 = before
            .iter()
            .zip(positions)
            .map(|(a, b)| a.distance_squared(*b))
            .fold(0.0, f64::max);
        let sure = self.cut - 2.0 * step2.sqrt();
        let best2 = self
            .grid
            .pairs()
            .iter()
            .map(|q| positions[q.i as usize].distance_squared(positions[q.j as usize]))
            .fold(f64::INFINITY, f64::min);
        (sure > 0.0 && best2 < sure * sure).then(|| best2.sqrt())
    }

    /// How many AUVs overlap another (hulls closer than `2·r_auv`) at `positions`.
    pub fn contacts(&mut self, positions: &[Vec2], p: &Params) -> u32 {
        let mut hit = std::mem::take(&mut self.scale);
        hit.clear();
        hit.resize(positions.len(), 0.0);
        let two_r = 2.0 * p.auv_radius;
        if self.fresh {
            // Every pair that overlaps now was a candidate of this tick's guard.
            for &(i, j) in &self.pairs {
                let (i, j) = (i as usize, j as usize);
                if positions[i].distance_squared(positions[j]) < two_r * two_r {
                    hit[i] = 1.0;
                    hit[j] = 1.0;
                }
            }
        } else {
            self.cut = 0.0;
            self.grid.find(positions, two_r);
            for q in self.grid.pairs() {
                hit[q.i as usize] = 1.0;
                hit[q.j as usize] = 1.0;
            }
        }
        let n = hit.iter().filter(|h| **h > 0.0).count() as u32;
        hit.clear();
        self.scale = hit;
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The guard among no obstacles, no AUV pressed.
    fn free(
        g: &mut Separation,
        before: &[Vec2],
        x: &mut [Vec2],
        v: &mut [Vec2],
        p: &Params,
        held: &[u16],
    ) {
        g.guard(before, x, v, &[] as &[Prepared], None, p, &[], held);
    }

    fn on() -> Params {
        Params {
            k_sep: 0.05,
            separation_guard: true,
            ..Params::default()
        }
    }

    #[test]
    fn the_push_is_bounded_symmetric_and_zero_in_a_formed_shape() {
        let p = on();
        let mut g = Separation::new();
        let close = [Vec2::new(0.0, 0.0), Vec2::new(1.2, 0.0)];
        g.compute(&close, &p, p.sep_range);
        assert!(g.push[0].x < 0.0 && g.push[1].x > 0.0);
        assert_eq!(g.push[0], -g.push[1]);
        assert!(g.push[0].length() <= p.v_max);
        let on_top = [Vec2::new(3.0, 3.0), Vec2::new(3.0, 3.0)];
        g.compute(&on_top, &p, p.sep_range);
        assert!(g.push.iter().all(|v| v.is_finite() && v.length() > 0.0));
        let formed = [Vec2::ZERO, Vec2::new(-p.spacing, 0.0)];
        g.compute(&formed, &p, p.sep_range);
        assert_eq!(g.push, [Vec2::ZERO; 2]);
    }

    #[test]
    fn the_guard_stops_a_pair_before_its_hulls_meet() {
        let p = on();
        let mut g = Separation::new();
        let before = [Vec2::new(0.0, 0.0), Vec2::new(1.2, 0.0)];
        let mut x = [Vec2::new(0.2, 0.0), Vec2::new(1.0, 0.0)];
        let mut v = [Vec2::new(0.2, 0.0), Vec2::new(-0.2, 0.0)];
        g.compute(&before, &p, p.sep_range);
        free(&mut g, &before, &mut x, &mut v, &p, &[]);
        let gap = x[0].distance(x[1]) - 2.0 * p.auv_radius;
        assert!(gap >= p.sep_min_gap, "gap {gap}");
        assert_eq!(g.shortened().collect::<Vec<_>>(), [0, 1]);
        assert_eq!(g.contacts(&x, &p), 0);
        assert_eq!(
            g.contacts(&[Vec2::ZERO, Vec2::new(0.9, 0.0), Vec2::new(5.0, 0.0)], &p),
            2
        );
        assert_eq!(x[0], before[0] + v[0]);
        // Moving apart is never shortened.
        let mut x = [Vec2::new(-0.2, 0.0), Vec2::new(1.4, 0.0)];
        let mut v = [Vec2::new(-0.2, 0.0), Vec2::new(0.2, 0.0)];
        g.compute(&before, &p, p.sep_range);
        free(&mut g, &before, &mut x, &mut v, &p, &[]);
        assert_eq!(g.shortened().count(), 0, "moving apart is never shortened");
    }

    /// Two AUVs head-on on one line, each bound for the other's side, with nothing sliding to keep:
    /// the guard stops them short of each other, and once it has held them [`HOLD_TICKS`] they
    /// give way to starboard and pass port to port, never closer than the guard allows. Without the
    /// counts (`held` empty) they stay locked.
    #[test]
    fn a_pair_locked_head_on_passes_port_to_port() {
        let p = on();
        let limit = 2.0 * p.auv_radius + p.sep_min_gap;
        let goal = [Vec2::new(6.0, 0.0), Vec2::new(-6.0, 0.0)];
        for counted in [true, false] {
            let mut g = Separation::new();
            let mut x = vec![Vec2::new(-3.0, 0.0), Vec2::new(3.0, 0.0)];
            let mut held: Vec<u16> = Vec::new();
            let mut closest = f64::INFINITY;
            for _ in 0..400 {
                let before = x.clone();
                let mut v: Vec<Vec2> = (0..2)
                    .map(|k| (goal[k] - x[k]).clamp_norm(p.v_max))
                    .collect();
                let mut next: Vec<Vec2> = (0..2).map(|k| x[k] + v[k]).collect();
                g.compute(&before, &p, p.sep_range);
                free(&mut g, &before, &mut next, &mut v, &p, &held);
                if counted {
                    held.resize(2, 0);
                    for (h, s) in held.iter_mut().zip(g.each_shortened()) {
                        *h = if s { h.saturating_add(1) } else { 0 };
                    }
                }
                x = next;
                closest = closest.min(x[0].distance(x[1]));
            }
            assert!(closest >= limit - 1e-9, "{closest} < {limit}");
            let passed = x[0].distance(goal[0]) < 0.1 && x[1].distance(goal[1]) < 0.1;
            assert_eq!(passed, counted, "counted {counted}: {x:?}");
        }
    }

    /// A queue held at its front stops from the front back, link by link (twenty links and two
    /// thousand, in the order least favourable to the first pass: a round a link), and an AUV
    /// elsewhere keeps its step: the guard stops whom it must, not the tick.
    #[test]
    fn a_queue_stops_from_its_front_back_and_the_rest_moves_on() {
        let p = on();
        let gap = 2.0 * p.auv_radius + p.sep_min_gap;
        let mut g = Separation::new();
        for len in [20, 2000] {
            // AUV 0 at the back ... AUV len − 1 at the front (standing), each `gap` behind the next;
            // AUV len far off. All but the front step +x at v_max.
            let mut before: Vec<Vec2> = (0..len).map(|k| Vec2::new(k as f64 * gap, 0.0)).collect();
            before.push(Vec2::new(0.0, 40.0));
            let step = |k: usize| {
                if k == len - 1 {
                    Vec2::ZERO
                } else {
                    Vec2::new(p.v_max, 0.0)
                }
            };
            let mut v: Vec<Vec2> = (0..=len).map(step).collect();
            let mut x: Vec<Vec2> = (0..=len).map(|k| before[k] + v[k]).collect();
            g.compute(&before, &p, p.sep_range);
            free(&mut g, &before, &mut x, &mut v, &p, &[]);
            assert_eq!(
                x[len],
                before[len] + step(len),
                "the AUV far off keeps its step"
            );
            for k in 0..len {
                assert!(
                    x[k].x <= before[k].x + 1e-12,
                    "AUV {k} of {len} stopped: {:?}",
                    x[k]
                );
            }
            for k in 0..len - 1 {
                let d = x[k].distance(x[k + 1]);
                assert!(d >= gap - 1e-12, "link {k} of {len}: {d}");
            }
        }
    }

    /// In random crowds with random steps the guard keeps its promise (no pair ends closer than
    /// `2·r_auv + e_min` and closer than it began, none passes through another), and it stops no
    /// AUV that has no close pair.
    #[test]
    fn in_any_crowd_no_pair_closes_in_and_the_lonely_keep_their_steps() {
        let p = on();
        let limit = 2.0 * p.auv_radius + p.sep_min_gap;
        let mut rng = crate::rng::SimRng::new(11);
        let mut g = Separation::new();
        let mut stopped_some = false;
        for case in 0..300 {
            let n = [5usize, 40, 200][case % 3];
            let side = [2.0, 6.0, 20.0][case % 3] * rng.range(0.8, 1.5);
            let mut before: Vec<Vec2> = Vec::new();
            while before.len() < n {
                let c = Vec2::new(rng.range(0.0, side), rng.range(0.0, side));
                if before.iter().all(|b| b.distance(c) >= limit) {
                    before.push(c);
                }
                if before.len() < n && rng.range(0.0, 1.0) < 0.001 {
                    break;
                }
            }
            let n = before.len();
            let mut v: Vec<Vec2> = (0..n)
                .map(|_| {
                    Vec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).clamp_norm(1.0) * p.v_max
                })
                .collect();
            let wanted = v.clone();
            let mut x: Vec<Vec2> = (0..n).map(|k| before[k] + v[k]).collect();
            g.compute(&before, &p, p.sep_range);
            free(&mut g, &before, &mut x, &mut v, &p, &[]);
            let reach = guard_cut(&p);
            for i in 0..n {
                assert!(x[i].is_finite());
                let lonely = (0..n).all(|j| j == i || before[i].distance(before[j]) >= reach);
                if lonely {
                    assert_eq!(v[i], wanted[i], "case {case}: AUV {i} has no close pair");
                } else if v[i] != wanted[i] {
                    stopped_some = true;
                }
                for j in i + 1..n {
                    let (d, b) = (x[i].distance(x[j]), before[i].distance(before[j]));
                    assert!(
                        d >= limit || d >= b,
                        "case {case}: pair {i},{j} from {b} to {d}"
                    );
                    assert!(
                        !crossed(&before, &x, i, j, 2.0 * p.auv_radius),
                        "case {case}: {i},{j} crossed"
                    );
                }
            }
        }
        assert!(
            stopped_some,
            "the crowds were dense enough to need the guard"
        );
    }

    /// The closest pair from this tick's list is the closest of all whenever it answers, for random
    /// crowds and random steps up to v_max (and beyond, with a current's drift).
    #[test]
    fn the_listed_pairs_settle_the_min_separation_exactly() {
        let p = on();
        let mut rng = crate::rng::SimRng::new(3);
        let mut g = Separation::new();
        let mut answered = 0;
        for case in 0..200 {
            let n = [3usize, 40, 300][case % 3];
            let side = [2.0, 10.0, 40.0][case % 3];
            let before: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(0.0, side), rng.range(0.0, side)))
                .collect();
            let reach = [0.0, p.v_max, 3.0 * p.v_max][case % 3];
            let after: Vec<Vec2> = before
                .iter()
                .map(|x| *x + Vec2::new(rng.range(-reach, reach), rng.range(-reach, reach)))
                .collect();
            g.compute(&before, &p, p.sep_range);
            let mut best = f64::INFINITY;
            for i in 0..n {
                for j in i + 1..n {
                    best = best.min(after[i].distance(after[j]));
                }
            }
            if let Some(d) = g.min_separation(&before, &after) {
                assert_eq!(d, best, "case {case}");
                answered += 1;
            }
        }
        assert!(answered > 50, "the list answered {answered} of 200");
    }
}
