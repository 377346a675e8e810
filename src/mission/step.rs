//! One tick of Algorithm 2: the leader key point's step (formula 4 with the APF), the key points, the
//! tracker (the improved PSO, or SOM), the measurements, the phase switches, the stall monitor.
//! [`Stepper`] owns only scratch buffers: a fresh one mid-run changes nothing.

use super::clear::ClearScratch;
use super::obstacles::{dry_run, Slot};
use super::world::{nearest_limit, World, FNV_OFFSET};
use crate::apf::{self, FieldObstacle, LeaderField};
use crate::assignment::Hungarian;
use crate::geometry::{wrap_angle, Planar, Vec2};
use crate::metrics::{formation_error, Sample, SeparationGrid};
use crate::obstacle::ObstacleGrid;
use crate::params::Params;
use crate::pso;
use crate::route::Planner;
use crate::scenario::Tracker;
use crate::separation::Separation;
use crate::som::{self, SomScratch};

/// Reusable scratch buffers for stepping a [`World`].
#[derive(Clone, Debug, Default)]
pub struct Stepper {
    pub(super) offsets: Vec<Vec2>,
    pub(super) previous: Vec<Vec2>,
    pub(super) order: Vec<usize>,
    pub(super) assigned: Vec<usize>,
    /// The current at each AUV this tick (empty in still water).
    drift: Vec<Vec2>,
    /// `covered[i]`: AUV i's key point is under a failed AUV's hull (empty with no failures).
    covered: Vec<bool>,
    /// `pressed[i]`: a moving obstacle is close to AUV i (empty when none moves).
    pressed: Vec<bool>,
    /// The AUVs the world's edge held back this tick.
    walled: Vec<usize>,
    pub(super) points: Vec<Vec2>,
    /// Key points moved out of obstacles this tick (`clear.rs`).
    pub(super) clear: ClearScratch,
    pub(super) hungarian: Hungarian,
    som: SomScratch,
    grid: SeparationGrid,
    /// Which obstacles can be near each AUV this tick.
    near: ObstacleGrid,
    /// No grid: every AUV looks at every obstacle ([`Stepper::exhaustive`]).
    exhaustive: bool,
    /// The last heading's bits with its cosine and sine: a formation heading straight keeps its
    /// heading for many ticks, and its key points need no new trigonometry.
    turned: Option<(u64, f64, f64)>,
    separation: Separation,
    /// Which AUVs are in the passage (scratch of the key-point exchange).
    filing: Vec<bool>,
    pub(super) planner: Planner,
}

/// An error between eps and this many times eps neither counts towards convergence nor restarts
/// its count.
pub const CONVERGE_HYSTERESIS: f64 = 1.5;

const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// One step of FNV-1a: `word` mixed into `h` (a byte at a time, it is FNV-1a of bytes).
#[inline]
pub(crate) fn fnv(h: u64, word: u64) -> u64 {
    (h ^ word).wrapping_mul(FNV_PRIME)
}

/// One step of formula (4) for the leader key point at `q` towards `target`: `step_len` along the APF
/// force, or onto the target when it is within a step (and the field, if any, points at it).
pub(super) fn leader_step<O: FieldObstacle>(
    obstacles: &mut [O],
    q: Vec2,
    target: Vec2,
    p: &Params,
    nearest: Option<(usize, f64)>,
) -> (Vec2, LeaderField) {
    let field = apf::leader_field(obstacles, q, target, p);
    let rho = q.distance(target);
    let in_range = nearest.is_some_and(|(_, d)| d <= p.influence_distance);
    let toward = field.total.dot(target - q) > 0.0;
    let next = if rho <= p.step_len && (!in_range || toward) {
        target
    } else {
        q + field.total.unit_or_zero() * p.step_len
    };
    (next, field)
}

impl Stepper {
    /// A stepper with empty scratch (it grows on the first steps, then stays).
    pub fn new() -> Stepper {
        Stepper::default()
    }

    /// A stepper that has every AUV look at every obstacle (no [`ObstacleGrid`]): the reference
    /// `tests/obstacle_grid.rs` holds the grid to, bit for bit.
    pub fn exhaustive() -> Stepper {
        Stepper {
            exhaustive: true,
            ..Stepper::default()
        }
    }

    /// The cosine and sine of heading `a` (by `libm`, remembered for the last heading).
    pub(super) fn turn(&mut self, a: f64) -> (f64, f64) {
        match self.turned {
            Some((bits, c, s)) if bits == a.to_bits() => (c, s),
            _ => {
                let (c, s) = (libm::cos(a), libm::sin(a));
                self.turned = Some((a.to_bits(), c, s));
                (c, s)
            }
        }
    }

    /// Advances the world by one tick. Does nothing once the run has ended.
    pub fn step(&mut self, w: &mut World) {
        if w.is_done() {
            return;
        }
        if w.tick >= w.params().max_ticks as u64 {
            w.timed_out = true;
            let reason = w.unfinished();
            w.record_event(w.phase, false, reason);
            return;
        }
        w.tick += 1;
        if !w.slots.is_empty() {
            w.move_obstacles();
        }
        if !w.setup.failures.is_empty() {
            w.scheduled_failures(self);
        }
        w.read_current(&mut self.drift);
        if w.is_done() {
            return;
        }
        if w.phase != super::Phase::Forming && !w.formation_waits() {
            w.advance_leader();
        }
        w.update_key_points(self);
        let p = &w.setup.params;
        // The grid pays for its building (about a microsecond for 20 obstacles) from a dozen AUVs on.
        if w.swarm.positions.len() >= 16 && !self.exhaustive {
            let drift = self.drift.iter().map(|u| u.length()).fold(0.0, f64::max);
            self.near.build(&w.slots, apf::near_reach(p, drift));
        } else {
            self.near.clear();
        }
        self.previous.clear();
        self.previous.extend_from_slice(&w.swarm.positions);
        let reach = p.sep_reach(w.setup.pitch());
        self.separation.compute(&w.swarm.positions, p, reach);
        w.exchange_key_points(&self.separation, &mut self.filing);
        let p = &w.setup.params;
        let s = &mut w.swarm;
        match w.setup.tracker {
            Tracker::Pso => {
                let inertia = p.inertia(w.tick - w.phase_start);
                let swarm = pso::Swarm {
                    positions: &mut s.positions,
                    velocities: &mut s.velocities,
                    pbest: &mut s.pbest,
                    errors: &mut s.errors,
                    clearance: &mut s.clearance,
                    push: &self.separation.push,
                };
                w.record.quarantined += pso::step(
                    swarm,
                    &w.formation.targets,
                    &w.slots,
                    p,
                    inertia,
                    &mut w.rng,
                    w.watch,
                    &mut w.terms,
                    pso::Sea {
                        drift: &self.drift,
                        aware: p.current_aware,
                        vehicle: w.setup.vehicle,
                        headings: &mut s.headings,
                        speeds: &mut s.speeds,
                        failed: &s.failed,
                        near: Some(&self.near),
                    },
                ) as u64;
            }
            Tracker::Som | Tracker::SomExclusive => {
                som::step(
                    &mut s.positions,
                    &w.formation.key_points,
                    w.setup.tracker == Tracker::SomExclusive,
                    w.tick - w.phase_start,
                    &w.slots,
                    p,
                    &mut self.som,
                    &mut s.clearance,
                    &self.separation.push,
                );
                for (v, (x, x0)) in s
                    .velocities
                    .iter_mut()
                    .zip(s.positions.iter().zip(&self.previous))
                {
                    *v = *x - *x0;
                }
            }
        }
        self.pressed.clear();
        if w.slots.iter().any(|o| o.body().moved != Vec2::ZERO) {
            let reach = p.auv_radius + p.d_min + p.v_max;
            self.pressed.extend(self.previous.iter().map(|x| {
                w.slots.iter().any(|o| {
                    let b = o.body();
                    let m = b.moved.length();
                    m > 0.0 && b.distance_lower_bound(*x) < reach + m && b.distance(*x) < reach + m
                })
            }));
        }
        // The world's edge is a wall: no hull leaves the world's rectangle (before the pair guard,
        // which keeps the steps it corrects inside, so the pairs it settles stay settled).
        self.walled.clear();
        let inside = w.setup.bounds.shrunk(p.auv_radius);
        for (i, x0) in self.previous.iter().enumerate() {
            let x = &mut s.positions[i];
            if !inside.contains(*x) {
                let among = self.near.near(*x0, apf::near_reach(p, 0.0));
                let v = apf::guard_inside(&w.slots, among, *x0, *x - *x0, p, inside);
                *x = *x0 + v;
                s.velocities[i] = v;
                self.walled.push(i);
            }
        }
        self.separation.inside = Some(inside);
        self.separation.guard(
            &self.previous,
            &mut s.positions,
            &mut s.velocities,
            &w.slots,
            Some(&self.near),
            p,
            &self.pressed,
            &s.held,
        );
        hold_count(&mut s.held, &self.separation, s.positions.len());
        for i in self
            .separation
            .shortened()
            .chain(self.walled.iter().copied())
        {
            let x = s.positions[i];
            s.errors[i] = x.distance(w.formation.targets[i]);
            let among = self.near.near(x, apf::near_reach(p, 0.0));
            s.clearance[i] = apf::clearance(&w.slots, among, x, p);
        }
        if p.route {
            w.detour_errors();
        }
        let s = &mut w.swarm;
        for (l, (x, x0)) in s
            .path_lengths
            .iter_mut()
            .zip(s.positions.iter().zip(&self.previous))
        {
            *l += x.distance(*x0);
        }
        w.measure(self);
        w.transitions(self);
        w.check_reachable(self);
        w.stall_monitor(self);
        w.watch_followers(self);
    }

    /// Steps until the run ends (arrived, stalled or timed out).
    pub fn run_to_end(&mut self, w: &mut World) {
        while !w.is_done() {
            self.step(w);
        }
    }
}

/// Counts, for each of the `n` AUVs, the ticks in a row the pair guard has shortened its step
/// (`held` stays empty until it first does).
fn hold_count(held: &mut Vec<u16>, guard: &Separation, n: usize) {
    if held.is_empty() && guard.shortened().next().is_none() {
        return;
    }
    held.resize(n, 0);
    let mut short = guard.each_shortened();
    for h in held.iter_mut() {
        *h = if short.next() == Some(true) {
            h.saturating_add(1)
        } else {
            0
        };
    }
}

impl World {
    /// What a run that reached `max_ticks` left unfinished: the AUVs farther than eps from their
    /// key points, the farthest first (ties by index).
    fn unfinished(&self) -> super::Reason {
        let eps = self.params().eps();
        let mut behind: Vec<(usize, f64)> = (self.swarm.errors.iter().copied().enumerate())
            .filter(|&(i, x)| x >= eps && !self.has_failed(i))
            .collect();
        let count = behind.len();
        behind.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        behind.truncate(super::reason::TIMEOUT_NAMES);
        super::Reason::Timeout {
            max_ticks: self.params().max_ticks,
            goal_distance: self.formation.leader_key.distance(self.setup.goal),
            behind: count,
            farthest: behind,
            eps,
            converge_ticks: self.params().converge_ticks,
        }
    }

    /// Moves the leader key point by formula (4), turns the heading, marks the obstacles met.
    fn advance_leader(&mut self) {
        let target = self.current_goal();
        let p = &self.setup.params;
        // The leader holds at the goal (ours): once within tolerance of it with an obstacle in
        // range, a step along the field would only push it off again (the goal near an obstacle).
        let in_range = self.nearest.is_some_and(|(_, d)| d <= p.influence_distance);
        if in_range && self.at_goal() {
            return;
        }
        let f = &mut self.formation;
        let q = f.leader_key;
        let (mut next, field) = leader_step(&mut self.slots, q, target, p, self.nearest);
        self.field = field;
        if !self.guidance.route.is_empty() {
            // On a route: straight for the corner (its legs are clear by the line's need).
            let to = target - q;
            next = if to.length() <= p.step_len {
                target
            } else {
                q + to.unit_or_zero() * p.step_len
            };
        }
        // The world's edge is a wall for the leader key point too.
        let next = self.setup.bounds.shrunk(p.auv_radius).clamp(next);
        let moved = next - q;
        if moved.length_squared() > 0.0 && next.is_finite() {
            f.leader_key = next;
            self.guidance.leader_path += moved.length();
            // A leader key point that steps backwards (oscillating in a trap) does not turn the
            // formation round: only headings within ±90° of the current one are followed (ours).
            let turn = wrap_angle(moved.heading() - f.heading);
            if turn.abs() < std::f64::consts::FRAC_PI_2 {
                f.heading = wrap_angle(f.heading + p.heading_gain * turn);
            }
            f.trail.step_to(next);
        }
        self.nearest = apf::nearest(&self.slots, f.leader_key, p, nearest_limit(p));
        // A column of a shape wider than Q* meets what its wings and the look ahead could reach.
        let reach = if f.shape_now.is_column() && f.wing > 0.0 {
            f.wing + p.influence_distance
        } else {
            0.0
        };
        for o in &mut self.slots {
            let met = apf::hull_probe(o.body(), f.leader_key, p).is_some()
                || (reach > 0.0 && o.body().distance(f.leader_key) <= reach);
            if !o.met() && met {
                o.set_met(true);
            }
        }
    }

    /// The path the leader key point would take from here under the APF as it stands (formula 4
    /// repeated), up to `max_steps` or the goal: what an obstacle drag changes at once, paused or not.
    /// Writes into `out` (cleared first); the world is not changed.
    pub fn leader_preview(&self, max_steps: usize, out: &mut Vec<Vec2>) {
        out.clear();
        let p = &self.setup.params;
        let target = self.current_goal();
        let mut dry = dry_run(&self.slots);
        let mut q = self.formation.leader_key;
        out.push(q);
        for _ in 0..max_steps {
            let nearest = apf::nearest(&dry, q, p, nearest_limit(p));
            let (next, _) = leader_step(&mut dry, q, target, p, nearest);
            if !next.is_finite() || next == q {
                break;
            }
            q = next;
            out.push(q);
            if q == target {
                break;
            }
        }
    }

    /// Measures this tick: errors, clearance, separation, convergence, the history and the hash.
    pub(super) fn measure(&mut self, st: &mut Stepper) {
        st.covered.clear();
        if !self.record.failed.is_empty() {
            st.covered
                .extend((0..self.agents()).map(|i| self.key_covered(i)));
        }
        let p = &self.setup.params;
        let s = &mut self.swarm;
        let key_points = &self.formation.key_points;
        let som = self.setup.tracker != Tracker::Pso;
        let moving = self.slots.iter().any(|o| o.mover().is_some());
        let covered = |i: usize| st.covered.get(i).copied().unwrap_or(false);
        let mut max_e: f64 = 0.0;
        let mut sum_e = 0.0;
        let cap = p.influence_distance + p.auv_radius;
        let mut min_c = cap;
        let mut hits = 0u32;
        if som {
            som::nearest_errors(&s.positions, key_points, &mut s.errors, &mut st.som);
        }
        for i in 0..s.positions.len() {
            if s.failed.get(i).copied().unwrap_or(false) {
                continue;
            }
            let e = s.errors[i];
            if !covered(i) {
                max_e = max_e.max(e);
            }
            sum_e += e;
            let mut c = s.clearance[i];
            if c < p.auv_radius {
                hits += 1;
            } else if let Some(at) =
                swept_contact(&self.slots, s.positions[i], s.velocities[i], c, p, moving)
            {
                // The clearance where the hull touched on its way: a collision is never reported
                // beside a least clearance above the hull.
                hits += 1;
                c = at.min(below(p.auv_radius));
            }
            min_c = min_c.min(c);
        }
        let n = self.formation.live;
        let r = &mut self.record;
        let hint = r.sample.min_separation + 2.0 * p.v_max;
        let sep = match st.separation.min_separation(&st.previous, &s.positions) {
            Some(d) => d.min(p.spacing),
            None => st.grid.min_separation(&s.positions, p.spacing, hint),
        };
        let unmatched = if som {
            som::unmatched(&s.positions, key_points, p.eps(), &mut st.som) as u32
        } else {
            0
        };
        r.sample = Sample {
            tick: self.tick,
            max_error: max_e,
            mean_error: sum_e / n as f64,
            formation_error: formation_error(&s.positions, &self.formation.targets),
            min_clearance: min_c,
            min_separation: sep,
            collisions: hits,
            unmatched,
        };
        r.collisions += hits as u64;
        if sep < 2.0 * p.auv_radius {
            r.auv_contacts += st.separation.contacts(&s.positions, p) as u64;
        }
        r.min_clearance = r.min_clearance.min(min_c);
        r.min_separation = r.min_separation.min(sep);
        // Convergence with hysteresis (ours): below eps a tick counts; between eps and
        // CONVERGE_HYSTERESIS·eps it pauses the count (an AUV jittering about eps, pressed by a
        // neighbour or a wall), above it the count starts again.
        if max_e < p.eps() {
            self.converged_run = self.converged_run.saturating_add(1);
        } else if max_e >= CONVERGE_HYSTERESIS * p.eps() {
            self.converged_run = 0;
        }
        r.history
            .record(r.sample, &s.errors, &s.positions, self.formation.leader_key);
        // Two independent FNV lanes (x bits, y bits) so the multiplies do not wait on each other.
        let (mut hx, mut hy) = (fnv(r.hash, self.tick), FNV_OFFSET);
        for x in &s.positions {
            hx = fnv(hx, x.x.to_bits());
            hy = fnv(hy, x.y.to_bits());
        }
        r.hash = fnv(hx, hy);
    }
}

/// Where the hull touched an obstacle on its way this tick, from `x − v` to `x`, with both ends
/// clear (`c` the clearance at `x`, a lower bound): a collision a test of tick ends would miss,
/// given as the hull's distance from the obstacle at a point of the way where it touched. It is
/// measured apart from the guard that prevents it, so `collisions` is a check, not a promise. With
/// moving obstacles (`moving`), an obstacle that swept over the AUV before it stepped (they move
/// first) counts too.
fn swept_contact(
    slots: &[Slot],
    x: Vec2,
    v: Vec2,
    c: f64,
    p: &Params,
    moving: bool,
) -> Option<f64> {
    let r = p.auv_radius;
    let len = v.length();
    let start = x - v;
    if moving {
        if let Some(at) = slots
            .iter()
            .find_map(|o| apf::swept_over_at(o.body(), start, r))
        {
            return Some(at);
        }
    }
    if c - len >= r {
        return None;
    }
    slots.iter().find_map(|o| {
        let o = o.body();
        if o.distance_lower_bound(x) - len >= r {
            return None;
        }
        let (da, db) = (o.distance(start), o.distance(x));
        if da < r || db < r {
            return None;
        }
        o.path_touch(start, x, da, db, r)
    })
}

/// The largest number below `x` (> 0): a clearance that touched, however closely.
fn below(x: f64) -> f64 {
    f64::from_bits(x.to_bits() - 1)
}
