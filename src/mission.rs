//! Algorithm 2, the mission loop (DESIGN.md §1.5): the world's state, and the stepper that advances it
//! one tick at a time.
//!
//! ```text
//! forming → tracking → transforming → line → restoring → tracking → … → arrived   (or stalled)
//! ```
//!
//! - `forming`: the key points stand still at the start; the tracker brings the AUVs from their random
//!   starts onto the shape (Algorithm 2, step 1). Converged: every error below `eps` for K ticks.
//! - `tracking`: the leader key point advances by formula (4); outside every obstacle's influence its
//!   step is `step_len` towards the goal, inside it `step_len·F/|F|` with F the APF (§1.4). The other key
//!   points follow from the offsets, rotated by the filtered heading `psi += a·wrap(new − psi)`, where a
//!   step more than 90° off the heading (the leader backing up in a trap) does not turn it (ours).
//! - When the leader key point comes within `Q*` of an obstacle (step 4; with `width_aware`, only where
//!   the corridor ahead is narrower than the formation) the virtual formation switches to the line:
//!   `transforming`, then `line` once the tracker has converged onto it (step 5).
//! - When the leader is farther than `Q* + hysteresis` from every obstacle for K ticks and every AUV is
//!   past the obstacles it met (along the goal direction fixed when the line began), the shape is
//!   restored: `restoring`, then `tracking` once converged (step 6).
//! - `arrived`: the leader key point is at the goal and the formation has converged.
//! - `stalled`: the leader's goal distance has not shrunk by `stall_progress` over `stall_window` ticks
//!   and no escape is left. A run that reaches `max_ticks` first ends as a timeout.
//!
//! Every switch is an [`Event`] with the reason in words (distances against Q*, ticks, corridor width).
//!
//! State is one value, [`World`]; [`Stepper`] owns only scratch buffers and advances a world
//! (the shape of rapier's pipeline). Steady-state stepping allocates nothing.

use crate::apf::{self, LeaderField};
use crate::assignment::Hungarian;
use crate::error::Error;
use crate::formation::{self, Shape};
use crate::geometry::Planar;
use crate::geometry::{smoothstep, wrap_angle, Vec2};
use crate::metrics::{formation_error, History, Sample, SeparationGrid, TRACKED_AUVS};
use crate::obstacle::{Obstacle, Prepared};
use crate::params::{Assignment, Params};
use crate::pso::{self, Terms};
use crate::rng::SimRng;
use crate::scenario::{Scenario, Tracker};
use crate::som::{self, SomScratch};

/// The phases of Algorithm 2, in the vocabulary used everywhere (engine, CLI, page, tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// PSO from random starts onto the shape at the start.
    Forming,
    /// Key points advance by formula (4); the shape is the scenario's.
    Tracking,
    /// The virtual formation has switched to the line; the AUVs are converging onto it.
    Transforming,
    /// In line, passing the obstacle area.
    Line,
    /// The shape is back; the AUVs are converging onto it.
    Restoring,
    /// At the goal, converged. Final.
    Arrived,
    /// No progress and no escape left. Final.
    Stalled,
}

impl Phase {
    /// The phase's name.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Forming => "forming",
            Phase::Tracking => "tracking",
            Phase::Transforming => "transforming",
            Phase::Line => "line",
            Phase::Restoring => "restoring",
            Phase::Arrived => "arrived",
            Phase::Stalled => "stalled",
        }
    }

    /// Whether the run has ended in this phase.
    pub fn is_final(self) -> bool {
        matches!(self, Phase::Arrived | Phase::Stalled)
    }

    /// The step of Algorithm 2 this phase carries out.
    pub fn algorithm_step(self) -> &'static str {
        match self {
            Phase::Forming => "1. form the initial shape at the start with the improved PSO",
            Phase::Tracking => "3. d > Q*: update the key points by formula (4) and track with PSO",
            Phase::Transforming => {
                "4. d ≤ Q*: plan the leader by APF and change the virtual formation to a line"
            }
            Phase::Line => "5. track the line with PSO through the obstacle area",
            Phase::Restoring => "6. past the obstacle area: restore the initial shape",
            Phase::Arrived => "done: the formation has reached the goal",
            Phase::Stalled => "stopped: the leader cannot make progress",
        }
    }
}

/// How a run ended, or that it has not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Still going.
    Running,
    /// At the goal, converged.
    Arrived,
    /// No progress possible.
    Stalled,
    /// `max_ticks` reached first.
    Timeout,
}

impl Outcome {
    /// The outcome's name (`"arrived"`, `"stalled"`, `"timeout"` or `"running"`).
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Running => "running",
            Outcome::Arrived => "arrived",
            Outcome::Stalled => "stalled",
            Outcome::Timeout => "timeout",
        }
    }
}

/// Something that happened, with its reason.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// The tick it happened at.
    pub tick: u64,
    /// The phase from this tick on.
    pub phase: Phase,
    /// A phase change (else a note, such as a sub-goal escape).
    pub change: bool,
    /// Why, in words.
    pub why: String,
    /// AUV positions at that tick (the first [`TRACKED_AUVS`]).
    pub positions: Vec<Vec2>,
    /// Key points at that tick, by slot (the first [`TRACKED_AUVS`]).
    pub key_points: Vec<Vec2>,
    /// The virtual formation's shape from that tick on.
    pub shape: Shape,
}

/// Most events kept; later ones are counted in [`World::events_dropped`].
pub const MAX_EVENTS: usize = 256;

/// Sub-goals chained within one escape at most.
const MAX_HOPS: u32 = 4;

/// Capacity of the leader key point's path kept for the `trail` option.
const TRAIL_CAPACITY: usize = 8192;

/// The whole state of one run.
#[derive(Clone, Debug)]
pub struct World {
    /// The scenario as it is now (edits to obstacles and the goal are written back here).
    pub scenario: Scenario,
    /// The obstacles, prepared for queries (same order as `scenario.obstacles`).
    pub obstacles: Vec<Prepared>,
    /// Ticks run so far.
    pub tick: u64,
    /// The current phase.
    pub phase: Phase,
    /// The tick the current phase began.
    pub phase_start: u64,
    /// Whether `max_ticks` was reached before arrival.
    pub timed_out: bool,
    /// AUV positions `x_i`, m.
    pub positions: Vec<Vec2>,
    /// AUV per-tick displacements `v_i`, m/tick.
    pub velocities: Vec<Vec2>,
    /// Each AUV's best position `pbest_i`.
    pub pbest: Vec<Vec2>,
    /// `slot_of[i]`: the key point AUV i tracks.
    pub slot_of: Vec<usize>,
    /// Key points `Tar_k`, by slot.
    pub key_points: Vec<Vec2>,
    /// `targets[i] = key_points[slot_of[i]]`.
    pub targets: Vec<Vec2>,
    /// The leader key point `Tar_0`.
    pub leader_key: Vec2,
    /// The filtered formation heading `psi`, rad.
    pub heading: f64,
    /// The shape the virtual formation has now (the scenario's, or the line).
    pub shape_now: Shape,
    /// The current offsets' target set, by slot.
    pub offsets_to: Vec<Vec2>,
    /// The offsets a morph started from.
    pub offsets_from: Vec<Vec2>,
    /// The tick the last morph began.
    pub morph_start: u64,
    /// The APF on the leader key point at the last tick.
    pub field: LeaderField,
    /// The nearest obstacle to the leader key point and its hull distance.
    pub nearest: Option<(usize, f64)>,
    /// The last PSO terms of the watched AUV.
    pub terms: Terms,
    /// The AUV whose PSO terms are recorded.
    pub watch: usize,
    /// Current tracking error per AUV, m.
    pub errors: Vec<f64>,
    /// Current obstacle clearance per AUV (centre to surface, capped at `Q* + r_auv`), m.
    pub clearance: Vec<f64>,
    /// Path length per AUV, m.
    pub path_lengths: Vec<f64>,
    /// AUV-ticks with clearance below `r_auv`.
    pub collisions: u64,
    /// Smallest clearance seen (capped), m.
    pub min_clearance: f64,
    /// Smallest separation seen (capped at `spacing`), m.
    pub min_separation: f64,
    /// This tick's measurements.
    pub sample: Sample,
    /// The decimated history.
    pub history: History,
    /// Phase changes and notes.
    pub events: Vec<Event>,
    /// Events not kept because the list was full.
    pub events_dropped: u64,
    /// AUV updates dropped as non-finite.
    pub quarantined: u64,
    /// Hash of the trajectory so far: FNV-1a over the bits of every position at every tick (two lanes,
    /// x and y, folded together each tick).
    pub hash: u64,
    converged_run: u32,
    clear_run: u32,
    encountered: Vec<bool>,
    past_dir: Vec2,
    senses: Vec<i8>,
    goal_hist: Vec<f64>,
    escapes: u32,
    hops: u32,
    sub_goal: Option<Vec2>,
    sub_goal_since: u64,
    trail: Vec<Vec2>,
    trail_head: usize,
    rng: SimRng,
}

/// Reusable scratch buffers for stepping a [`World`].
#[derive(Clone, Debug, Default)]
pub struct Stepper {
    offsets: Vec<Vec2>,
    previous: Vec<Vec2>,
    order: Vec<usize>,
    points: Vec<Vec2>,
    hungarian: Hungarian,
    som: SomScratch,
    grid: SeparationGrid,
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

#[inline]
fn fnv(h: u64, word: u64) -> u64 {
    (h ^ word).wrapping_mul(FNV_PRIME)
}

impl World {
    /// A world at tick 0 for a scenario (validated here).
    pub fn new(scenario: Scenario) -> Result<World, Error> {
        scenario.validate()?;
        let n = scenario.agents;
        let p = scenario.params.clone();
        let obstacles: Vec<Prepared> = scenario.obstacles.iter().map(Prepared::new).collect();
        let mut rng = SimRng::new(scenario.seed);
        let leader_key = scenario.start.leader;
        let to_goal = scenario.goal - leader_key;
        let heading = scenario.initial_heading();
        let positions = match &scenario.start.positions {
            Some(ps) => ps.clone(),
            None => random_starts(&scenario, &obstacles, &mut rng),
        };
        let mut offsets_to = Vec::with_capacity(n);
        scenario.shape.offsets_into(n, p.spacing, &mut offsets_to);
        let m = obstacles.len();
        let mut w = World {
            shape_now: scenario.shape.clone(),
            obstacles,
            tick: 0,
            phase: Phase::Forming,
            phase_start: 0,
            timed_out: false,
            velocities: vec![Vec2::ZERO; n],
            pbest: positions.clone(),
            positions,
            slot_of: (0..n).collect(),
            key_points: vec![Vec2::ZERO; n],
            targets: vec![Vec2::ZERO; n],
            leader_key,
            heading,
            offsets_from: offsets_to.clone(),
            offsets_to,
            morph_start: 0,
            field: LeaderField::default(),
            nearest: None,
            terms: Terms::default(),
            watch: 0,
            errors: vec![0.0; n],
            clearance: vec![0.0; n],
            path_lengths: vec![0.0; n],
            collisions: 0,
            min_clearance: f64::INFINITY,
            min_separation: f64::INFINITY,
            sample: Sample::default(),
            history: History::new(n),
            events: Vec::with_capacity(16),
            events_dropped: 0,
            quarantined: 0,
            hash: FNV_OFFSET,
            converged_run: 0,
            clear_run: 0,
            encountered: vec![false; m],
            past_dir: to_goal.unit_or_zero(),
            senses: vec![0; m],
            goal_hist: Vec::with_capacity(p.stall_window as usize),
            escapes: 0,
            hops: 0,
            sub_goal: None,
            sub_goal_since: 0,
            trail: Vec::with_capacity(TRAIL_CAPACITY.min(trail_need(n, &p))),
            trail_head: 0,
            rng,
            scenario,
        };
        let mut st = Stepper::default();
        w.update_key_points(&mut st);
        w.nearest = apf::nearest(
            &w.obstacles,
            w.leader_key,
            &w.scenario.params,
            nearest_limit(&w.scenario.params),
        );
        let cap = p.influence_distance + p.auv_radius;
        for i in 0..n {
            w.errors[i] = w.positions[i].distance(w.targets[i]);
            w.clearance[i] = w
                .obstacles
                .iter()
                .map(|o| o.distance(w.positions[i]))
                .fold(cap, f64::min);
        }
        w.sample.min_separation = p.spacing;
        w.measure(&mut st);
        w.record_event(
            Phase::Forming,
            true,
            format!(
                "{} AUVs from {} starts; {} forms the {} shape at the start",
                n,
                if w.scenario.start.positions.is_some() {
                    "given"
                } else {
                    "random"
                },
                w.scenario.tracker.name(),
                w.scenario.shape.name()
            ),
        );
        Ok(w)
    }

    /// The run's parameters.
    pub fn params(&self) -> &Params {
        &self.scenario.params
    }

    /// Number of AUVs.
    pub fn agents(&self) -> usize {
        self.positions.len()
    }

    /// The goal the leader key point is attracted to now (a sub-goal while escaping).
    pub fn current_goal(&self) -> Vec2 {
        self.sub_goal.unwrap_or(self.scenario.goal)
    }

    /// The escape sub-goal, while one is active.
    pub fn sub_goal(&self) -> Option<Vec2> {
        self.sub_goal
    }

    /// How the run stands.
    pub fn outcome(&self) -> Outcome {
        match self.phase {
            Phase::Arrived => Outcome::Arrived,
            Phase::Stalled => Outcome::Stalled,
            _ if self.timed_out => Outcome::Timeout,
            _ => Outcome::Running,
        }
    }

    /// Whether the run has ended (arrived, stalled or timed out).
    pub fn is_done(&self) -> bool {
        self.outcome() != Outcome::Running
    }

    /// The path the leader key point would take from here under the APF as it stands (formula 4
    /// repeated), up to `max_steps` or the goal: what an obstacle drag changes at once, paused or not.
    /// Writes into `out` (cleared first); the world is not changed.
    pub fn leader_preview(&self, max_steps: usize, out: &mut Vec<Vec2>) {
        out.clear();
        let p = &self.scenario.params;
        let target = self.current_goal();
        let mut senses = self.senses.clone();
        let mut q = self.leader_key;
        out.push(q);
        for _ in 0..max_steps {
            let nearest = apf::nearest(&self.obstacles, q, p, nearest_limit(p));
            let (next, _) = leader_step(&self.obstacles, q, target, p, &mut senses, nearest);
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

    /// Recomputes what the view shows of the leader (its field and nearest obstacle) after an
    /// edit, so a paused run reacts at once. The trajectory does not depend on it: both are
    /// recomputed before use on the next tick.
    fn refresh_view(&mut self) {
        let p = &self.scenario.params;
        let mut senses = self.senses.clone();
        self.nearest = apf::nearest(&self.obstacles, self.leader_key, p, nearest_limit(p));
        self.field = apf::leader_field(
            &self.obstacles,
            self.leader_key,
            self.current_goal(),
            p,
            &mut senses,
        );
    }

    /// The phase changes so far.
    pub fn phase_changes(&self) -> impl Iterator<Item = &Event> {
        self.events.iter().filter(|e| e.change)
    }

    fn record_event(&mut self, phase: Phase, change: bool, why: String) {
        if change {
            self.phase = phase;
            self.phase_start = self.tick;
        }
        if self.events.len() >= MAX_EVENTS {
            self.events_dropped += 1;
            return;
        }
        let k = self.agents().min(TRACKED_AUVS);
        self.events.push(Event {
            tick: self.tick,
            phase,
            change,
            why,
            positions: self.positions[..k].to_vec(),
            key_points: self.key_points[..k].to_vec(),
            shape: self.shape_now.clone(),
        });
    }

    /// Replaces obstacle `j`. Refused, with nothing changed, when the new obstacle is invalid or would
    /// sit on an AUV or on the goal.
    pub fn set_obstacle(&mut self, j: usize, o: Obstacle) -> Result<(), Error> {
        if j >= self.obstacles.len() {
            return Err(Error::field(
                "obstacle",
                format!("no obstacle {j}: there are {}", self.obstacles.len()),
            ));
        }
        let prep = self.check_obstacle(j, &o)?;
        self.obstacles[j] = prep;
        self.scenario.obstacles[j] = o;
        self.refresh_view();
        Ok(())
    }

    /// Adds an obstacle (same checks as [`World::set_obstacle`]). Returns its index.
    pub fn add_obstacle(&mut self, o: Obstacle) -> Result<usize, Error> {
        let j = self.obstacles.len();
        if j >= crate::scenario::MAX_OBSTACLES {
            return Err(Error::field(
                "obstacles",
                format!("at most {} obstacles", crate::scenario::MAX_OBSTACLES),
            ));
        }
        let prep = self.check_obstacle(j, &o)?;
        self.obstacles.push(prep);
        self.scenario.obstacles.push(o);
        self.encountered.push(false);
        self.senses.push(0);
        self.refresh_view();
        Ok(j)
    }

    /// Removes obstacle `j`.
    pub fn remove_obstacle(&mut self, j: usize) -> Result<(), Error> {
        if j >= self.obstacles.len() {
            return Err(Error::field("obstacle", format!("no obstacle {j}")));
        }
        self.obstacles.remove(j);
        self.scenario.obstacles.remove(j);
        self.encountered.remove(j);
        self.senses.remove(j);
        self.refresh_view();
        Ok(())
    }

    fn check_obstacle(&self, j: usize, o: &Obstacle) -> Result<Prepared, Error> {
        let path = format!("obstacles[{j}]");
        o.validate(&path)?;
        let prep = Prepared::new(o);
        let r = self.params().auv_radius;
        for (i, x) in self.positions.iter().enumerate() {
            if prep.distance(*x) < r {
                return Err(Error::field(
                    path,
                    format!(
                        "would sit on AUV {i} at ({:.1}, {:.1}); an obstacle must stay at least r_auv = {r} m clear of every AUV",
                        x.x, x.y
                    ),
                ));
            }
        }
        if prep.distance(self.scenario.goal) < r {
            return Err(Error::field(path, "would cover the goal"));
        }
        Ok(prep)
    }

    /// Moves the goal. Refused when it would lie inside an obstacle or outside the coordinate range.
    pub fn set_goal(&mut self, goal: Vec2) -> Result<(), Error> {
        let mut s = self.scenario.clone();
        s.goal = goal;
        s.start.leader = self.leader_key;
        s.validate()?;
        self.scenario.goal = goal;
        self.refresh_view();
        Ok(())
    }

    /// Replaces the parameters mid-run. Refused, with the running values kept, when invalid.
    pub fn set_params(&mut self, p: Params) -> Result<(), Error> {
        p.validate()?;
        if p.assignment == Assignment::Optimal
            && self.agents() > crate::scenario::MAX_OPTIMAL_AGENTS
        {
            return Err(Error::field(
                "params.assignment",
                format!(
                    "optimal assignment takes at most {} AUVs",
                    crate::scenario::MAX_OPTIMAL_AGENTS
                ),
            ));
        }
        let spacing_changed = p.spacing != self.params().spacing;
        self.scenario.params = p;
        if spacing_changed {
            let n = self.agents();
            let mut o = Vec::with_capacity(n);
            self.shape_now
                .offsets_into(n, self.params().spacing, &mut o);
            self.offsets_from.clone_from(&o);
            self.offsets_to = o;
        }
        let cap = self.scenario.params.stall_window as usize;
        self.goal_hist.clear();
        self.goal_hist.reserve(cap);
        Ok(())
    }

    /// The key point offsets in force this tick (mid-morph they blend the two shapes).
    fn offsets_now(&self, out: &mut Vec<Vec2>) {
        out.clear();
        let m = self.params().morph_ticks;
        if m == 0 || self.tick >= self.morph_start + m as u64 {
            out.extend_from_slice(&self.offsets_to);
        } else {
            let t = smoothstep((self.tick - self.morph_start) as f64 / m as f64);
            for (a, b) in self.offsets_from.iter().zip(&self.offsets_to) {
                out.push(a.lerp_monotonic(*b, t));
            }
        }
    }

    fn update_key_points(&mut self, st: &mut Stepper) {
        self.offsets_now(&mut st.offsets);
        let (c, s) = (libm::cos(self.heading), libm::sin(self.heading));
        for (k, o) in st.offsets.iter().enumerate() {
            self.key_points[k] = self.leader_key + o.rotate_cs(c, s);
        }
        let morphing = self.params().morph_ticks as u64 + self.morph_start > self.tick;
        if self.params().trail && self.shape_now == Shape::Line && !morphing {
            self.trail_key_points();
        }
        for (i, t) in self.targets.iter_mut().enumerate() {
            *t = self.key_points[self.slot_of[i]];
        }
    }

    /// Line followers on the leader key point's past path, slot k at arc length k·spacing.
    fn trail_key_points(&mut self) {
        let n = self.agents();
        let s = self.params().spacing;
        let len = self.trail.len();
        let mut k = 1;
        let mut walked = 0.0;
        let mut cur = self.leader_key;
        let mut back = Vec2::from_heading(self.heading) * -1.0;
        for step in 0..len {
            if k >= n {
                break;
            }
            let idx = (self.trail_head + len - 1 - step) % len;
            let prev = self.trail[idx];
            let seg = cur.distance(prev);
            while k < n && walked + seg >= k as f64 * s {
                let t = if seg > 0.0 {
                    (k as f64 * s - walked) / seg
                } else {
                    0.0
                };
                self.key_points[k] = cur.lerp_monotonic(prev, t);
                k += 1;
            }
            if seg > 0.0 {
                back = (prev - cur) / seg;
            }
            walked += seg;
            cur = prev;
        }
        while k < n {
            self.key_points[k] = cur + back * (k as f64 * s - walked);
            k += 1;
        }
    }

    fn push_trail(&mut self, p: Vec2) {
        let cap = self.trail.capacity().max(1);
        if self.trail.len() < cap {
            self.trail.push(p);
        } else {
            self.trail[self.trail_head] = p;
            self.trail_head = (self.trail_head + 1) % cap;
        }
    }

    /// Changes the virtual formation to `shape`: assignment, offsets (at once or by morph), and a
    /// pbest reset when the key points jump.
    fn switch_shape(&mut self, st: &mut Stepper, shape: Shape) {
        let n = self.agents();
        let p = self.params().clone();
        self.offsets_now(&mut st.points);
        self.offsets_from.clone_from(&st.points);
        shape.offsets_into(n, p.spacing, &mut st.offsets);
        match p.assignment {
            Assignment::Fixed => {
                if shape == Shape::Line {
                    // Leader keeps slot 0; followers ordered by how far back their slot was.
                    st.order.clear();
                    st.order.extend((0..n).filter(|&i| self.slot_of[i] != 0));
                    let from = &self.offsets_to;
                    let slot_of = &self.slot_of;
                    st.order.sort_by(|&a, &b| {
                        from[slot_of[b]]
                            .x
                            .total_cmp(&from[slot_of[a]].x)
                            .then(slot_of[a].cmp(&slot_of[b]))
                    });
                    for (rank, &i) in st.order.iter().enumerate() {
                        self.slot_of[i] = rank + 1;
                    }
                } else {
                    for (i, s) in self.slot_of.iter_mut().enumerate() {
                        *s = i;
                    }
                }
            }
            Assignment::Optimal => {
                let (c, s) = (libm::cos(self.heading), libm::sin(self.heading));
                st.points.clear();
                st.points.extend(
                    st.offsets
                        .iter()
                        .skip(1)
                        .map(|o| self.leader_key + o.rotate_cs(c, s)),
                );
                st.previous.clear();
                st.previous.extend_from_slice(&self.positions[1..]);
                st.order.clear();
                st.order.resize(n - 1, 0);
                st.hungarian.assign(&st.previous, &st.points, &mut st.order);
                self.slot_of[0] = 0;
                for (i, &slot) in st.order.iter().enumerate() {
                    self.slot_of[i + 1] = slot + 1;
                }
            }
        }
        self.offsets_to.clone_from(&st.offsets);
        self.morph_start = self.tick;
        self.shape_now = shape;
        self.converged_run = 0;
        if p.morph_ticks == 0 {
            self.pbest.clone_from_slice(&self.positions);
        }
        self.update_key_points(st);
    }

    /// The free width of the corridor ahead of the leader: the smallest left + right free distance
    /// (ray-marched through the signed distances) at five points from 0 to Q* ahead, capped at Q*.
    pub fn corridor_width(&self) -> f64 {
        let p = self.params();
        let cap = p.influence_distance;
        let ahead = Vec2::from_heading(self.heading);
        let side = ahead.perp();
        let mut width = f64::INFINITY;
        for k in 0..5 {
            let o = self.leader_key + ahead * (cap * k as f64 / 4.0);
            if self.clearance_at(o) <= 0.0 {
                continue;
            }
            let w = self.ray(o, side, cap) + self.ray(o, -side, cap);
            width = width.min(w);
        }
        if width.is_finite() {
            width
        } else {
            2.0 * cap
        }
    }

    fn clearance_at(&self, q: Vec2) -> f64 {
        self.obstacles
            .iter()
            .map(|o| o.distance(q))
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether an AUV can go straight from `a` to `b` with its hull at least `escape_margin` clear.
    fn sees(&self, a: Vec2, b: Vec2) -> bool {
        let margin = self.escape_margin();
        let d = b - a;
        let len = d.length();
        let dir = d.unit_or_zero();
        let mut t: f64 = 0.0;
        for _ in 0..512 {
            let c = self.clearance_at(a + dir * t.min(len)) - margin;
            if c < 0.0 {
                return false;
            }
            if t >= len {
                return true;
            }
            t += c.max(0.05);
        }
        false
    }

    fn escape_margin(&self) -> f64 {
        let p = self.params();
        p.auv_radius + 0.25 * p.spacing
    }

    /// A virtual sub-goal seen from `from` (ours): on rings of Q*, 2Q*, 3Q*, 4Q* around it, 32
    /// directions each, the nearest point that sees the goal; failing that, the farthest point
    /// reached in a straight line (to leave the trap), the most open first.
    fn pick_sub_goal(&self, from: Vec2) -> Option<Vec2> {
        let p = self.params();
        let goal = self.scenario.goal;
        let to_goal = (goal - from).heading();
        let mut seeing: Option<(f64, Vec2)> = None;
        let mut far: Option<(f64, Vec2)> = None;
        for ring in 1..=4 {
            let l = ring as f64 * p.influence_distance;
            for k in 0..32 {
                let a = to_goal + std::f64::consts::TAU * k as f64 / 32.0;
                let c = from + Vec2::from_heading(a) * l;
                if !self.sees(from, c) {
                    continue;
                }
                if self.sees(c, goal) {
                    // Nearest first, then the smallest turn from the goal direction.
                    let turn = wrap_angle(a - to_goal).abs();
                    let score = l + turn;
                    if seeing.is_none_or(|(s, _)| score < s) {
                        seeing = Some((score, c));
                    }
                } else {
                    let score = l + self.clearance_at(c).min(l);
                    if far.is_none_or(|(s, _)| score > s) {
                        far = Some((score, c));
                    }
                }
            }
            if seeing.is_some() {
                break;
            }
        }
        seeing.or(far).map(|(_, c)| c)
    }

    fn ray(&self, from: Vec2, dir: Vec2, max: f64) -> f64 {
        let mut t = 0.0;
        for _ in 0..64 {
            let d = self.clearance_at(from + dir * t);
            if d < 1e-3 || t >= max {
                break;
            }
            t += d;
        }
        t.min(max)
    }

    /// Measures this tick: errors, clearance, separation, convergence.
    fn measure(&mut self, st: &mut Stepper) {
        let p = &self.scenario.params;
        let som = self.scenario.tracker != Tracker::Pso;
        let mut max_e: f64 = 0.0;
        let mut sum_e = 0.0;
        let cap = p.influence_distance + p.auv_radius;
        let mut min_c = cap;
        let mut hits = 0u32;
        for i in 0..self.positions.len() {
            let e = if som {
                let e = som::nearest_error(self.positions[i], &self.key_points);
                self.errors[i] = e;
                e
            } else {
                self.errors[i]
            };
            max_e = max_e.max(e);
            sum_e += e;
            let c = self.clearance[i];
            if c < p.auv_radius {
                hits += 1;
            }
            min_c = min_c.min(c);
        }
        let n = self.positions.len();
        let hint = self.sample.min_separation + 2.0 * p.v_max;
        let sep = st.grid.min_separation(&self.positions, p.spacing, hint);
        let unmatched = if som {
            som::unmatched(&self.positions, &self.key_points, p.eps()) as u32
        } else {
            0
        };
        self.sample = Sample {
            tick: self.tick,
            max_error: max_e,
            mean_error: sum_e / n as f64,
            formation_error: formation_error(&self.positions, &self.targets),
            min_clearance: min_c,
            min_separation: sep,
            collisions: hits,
            unmatched,
        };
        self.collisions += hits as u64;
        self.min_clearance = self.min_clearance.min(min_c);
        self.min_separation = self.min_separation.min(sep);
        if max_e < p.eps() {
            self.converged_run = self.converged_run.saturating_add(1);
        } else {
            self.converged_run = 0;
        }
        self.history
            .record(self.sample, &self.errors, &self.positions, self.leader_key);
        // Two independent FNV lanes (x bits, y bits) so the multiplies do not wait on each other.
        let (mut hx, mut hy) = (fnv(self.hash, self.tick), FNV_OFFSET);
        for x in &self.positions {
            hx = fnv(hx, x.x.to_bits());
            hy = fnv(hy, x.y.to_bits());
        }
        self.hash = fnv(hx, hy);
    }

    fn converged(&self) -> bool {
        self.converged_run >= self.params().converge_ticks
    }

    fn advance_leader(&mut self) {
        let p = self.scenario.params.clone();
        let target = self.current_goal();
        let q = self.leader_key;
        let (next, field) = leader_step(
            &self.obstacles,
            q,
            target,
            &p,
            &mut self.senses,
            self.nearest,
        );
        self.field = field;
        let moved = next - q;
        if moved.length_squared() > 0.0 && next.is_finite() {
            self.leader_key = next;
            // A leader key point that steps backwards (oscillating in a trap) does not turn the
            // formation round: only headings within ±90° of the current one are followed (ours).
            let turn = wrap_angle(moved.heading() - self.heading);
            if turn.abs() < std::f64::consts::FRAC_PI_2 {
                self.heading = wrap_angle(self.heading + p.heading_gain * turn);
            }
            if p.trail {
                self.push_trail(next);
            }
        }
        self.nearest = apf::nearest(&self.obstacles, self.leader_key, &p, nearest_limit(&p));
        for (j, o) in self.obstacles.iter().enumerate() {
            if !self.encountered[j] && apf::hull_probe(o, self.leader_key, &p).is_some() {
                self.encountered[j] = true;
            }
        }
    }

    /// Every AUV past every obstacle met in this line episode, along `past_dir`.
    fn all_past(&self) -> bool {
        let r = self.params().auv_radius;
        let rear = self
            .positions
            .iter()
            .map(|x| x.dot(self.past_dir))
            .fold(f64::INFINITY, f64::min)
            - r;
        self.obstacles
            .iter()
            .zip(&self.encountered)
            .all(|(o, &met)| !met || o.support(self.past_dir) < rear)
    }

    fn transitions(&mut self, st: &mut Stepper) {
        let p = self.scenario.params.clone();
        let eps = p.eps();
        let k = p.converge_ticks;
        let at_goal = self.leader_key.distance(self.scenario.goal) <= p.goal_tolerance
            && self.sub_goal.is_none();
        if at_goal && self.converged() && self.phase != Phase::Forming {
            self.record_event(
                Phase::Arrived,
                true,
                format!(
                    "leader key point at the goal (within {} m), every error below eps = {:.2} m for {k} ticks",
                    p.goal_tolerance, eps
                ),
            );
            return;
        }
        let (near_j, near_d) = self.nearest.unwrap_or((usize::MAX, f64::INFINITY));
        let in_range = near_d <= p.influence_distance;
        let near_name = || {
            self.scenario
                .obstacles
                .get(near_j)
                .map(|o| format!("obstacle {near_j} ({})", o.kind()))
                .unwrap_or_default()
        };
        let converged_why = |what: &str, max_e: f64| {
            format!("max error {max_e:.3} m < eps = {eps:.2} m for {k} ticks: {what}")
        };
        match self.phase {
            Phase::Forming => {
                if self.converged() {
                    let why = converged_why(
                        &format!("the {} shape has formed", self.scenario.shape.name()),
                        self.sample.max_error,
                    );
                    self.record_event(Phase::Tracking, true, why);
                }
            }
            Phase::Tracking | Phase::Restoring => {
                if in_range && self.shape_now != Shape::Line {
                    let mut why = format!(
                        "leader {near_d:.1} m from {} ≤ Q* = {} m",
                        near_name(),
                        p.influence_distance
                    );
                    let mut switch = true;
                    if p.width_aware {
                        let corridor = self.corridor_width();
                        self.scenario
                            .shape
                            .offsets_into(self.agents(), p.spacing, &mut st.points);
                        let need =
                            formation::width(&st.points) + 2.0 * p.auv_radius + p.width_margin;
                        switch = corridor < need;
                        why.push_str(&format!(
                            "; corridor {corridor:.1} m {} formation {:.1} m + margin {} m",
                            if switch { "<" } else { "≥" },
                            need - p.width_margin,
                            p.width_margin
                        ));
                    }
                    if switch {
                        why.push_str(" → line");
                        self.past_dir = (self.scenario.goal - self.leader_key).unit_or_zero();
                        self.clear_run = 0;
                        self.switch_shape(st, Shape::Line);
                        self.record_event(Phase::Transforming, true, why);
                        return;
                    }
                }
                if self.phase == Phase::Restoring && self.converged() {
                    let why = converged_why(
                        &format!("the {} shape is restored", self.scenario.shape.name()),
                        self.sample.max_error,
                    );
                    self.record_event(Phase::Tracking, true, why);
                }
            }
            Phase::Transforming | Phase::Line => {
                if near_d > p.influence_distance + p.hysteresis {
                    self.clear_run = self.clear_run.saturating_add(1);
                } else {
                    self.clear_run = 0;
                }
                if self.clear_run >= k && self.all_past() {
                    let shape = self.scenario.shape.clone();
                    let why = format!(
                        "leader {} > Q* + hysteresis = {} m for {k} ticks and every AUV past the obstacles → {}",
                        if near_d.is_finite() {
                            format!("{near_d:.1} m from the nearest obstacle")
                        } else {
                            "clear of obstacles".to_string()
                        },
                        p.influence_distance + p.hysteresis,
                        shape.name()
                    );
                    self.encountered.iter_mut().for_each(|e| *e = false);
                    self.switch_shape(st, shape);
                    self.record_event(Phase::Restoring, true, why);
                    return;
                }
                if self.phase == Phase::Transforming && self.converged() {
                    let why = converged_why("the line has formed", self.sample.max_error);
                    self.record_event(Phase::Line, true, why);
                }
            }
            Phase::Arrived | Phase::Stalled => {}
        }
    }

    fn stall_monitor(&mut self) {
        let p = self.scenario.params.clone();
        if self.phase == Phase::Forming || self.phase.is_final() {
            return;
        }
        if let Some(sg) = self.sub_goal {
            let reach = (0.5 * p.spacing)
                .max(2.0 * p.step_len)
                .max(p.goal_tolerance);
            let reached = self.leader_key.distance(sg) <= reach;
            let late = self.tick - self.sub_goal_since >= p.stall_window as u64;
            if reached && self.hops < MAX_HOPS && !self.sees(sg, self.scenario.goal) {
                if let Some(next) = self.pick_sub_goal(sg) {
                    self.hops += 1;
                    self.sub_goal = Some(next);
                    self.sub_goal_since = self.tick;
                    let why = format!(
                        "sub-goal reached but the goal is still hidden: next sub-goal ({:.1}, {:.1})",
                        next.x, next.y
                    );
                    self.record_event(self.phase, false, why);
                    return;
                }
            }
            if reached || late {
                self.sub_goal = None;
                self.goal_hist.clear();
                let why = if reached {
                    "sub-goal reached; heading for the goal again".to_string()
                } else {
                    format!(
                        "sub-goal not reached in {} ticks; heading for the goal again",
                        p.stall_window
                    )
                };
                self.record_event(self.phase, false, why);
            }
            return;
        }
        let rho = self.leader_key.distance(self.scenario.goal);
        if rho <= p.goal_tolerance {
            self.goal_hist.clear();
            return;
        }
        let w = p.stall_window as usize;
        if self.goal_hist.len() < w {
            self.goal_hist.push(rho);
            return;
        }
        let idx = (self.tick as usize) % w;
        let old = self.goal_hist[idx];
        self.goal_hist[idx] = rho;
        if rho > old - p.stall_progress {
            let q = self.leader_key;
            let why = format!(
                "leader's goal distance {rho:.2} m did not fall by {} m over {w} ticks (from {old:.2} m): APF local minimum or oscillation at ({:.1}, {:.1})",
                p.stall_progress, q.x, q.y
            );
            let pick = if p.escape && self.escapes < p.max_escapes {
                self.pick_sub_goal(q)
            } else {
                None
            };
            if let Some(pick) = pick {
                self.escapes += 1;
                self.hops = 0;
                self.sub_goal = Some(pick);
                self.sub_goal_since = self.tick;
                self.goal_hist.clear();
                let note = format!(
                    "{why}; escape {}/{}: virtual sub-goal ({:.1}, {:.1})",
                    self.escapes, p.max_escapes, pick.x, pick.y
                );
                self.record_event(self.phase, false, note);
            } else {
                let tail = if p.escape {
                    format!("; {} escapes tried, no free sub-goal left", self.escapes)
                } else {
                    "; escape is off".to_string()
                };
                self.record_event(Phase::Stalled, true, format!("{why}{tail}"));
            }
        }
    }
}

/// One step of formula (4) for the leader key point at `q` towards `target`: `step_len` along the APF
/// force, or onto the target when it is within a step (and the field, if any, points at it).
fn leader_step(
    obstacles: &[Prepared],
    q: Vec2,
    target: Vec2,
    p: &Params,
    senses: &mut [i8],
    nearest: Option<(usize, f64)>,
) -> (Vec2, LeaderField) {
    let field = apf::leader_field(obstacles, q, target, p, senses);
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

/// How far the leader looks for its nearest obstacle: beyond twice `Q* + hysteresis` no switch can
/// depend on it, and the banner just says "clear".
fn nearest_limit(p: &Params) -> f64 {
    2.0 * (p.influence_distance + p.hysteresis)
}

fn trail_need(n: usize, p: &Params) -> usize {
    if !p.trail {
        return 1;
    }
    let need = (n as f64 * p.spacing / p.step_len.max(1e-3)) as usize + 16;
    need.max(16)
}

/// Random starts in the scenario's start box: each at least 2.5·r_auv from the others and 2·r_auv
/// clear of obstacles when that can be found in 64 tries.
fn random_starts(s: &Scenario, obstacles: &[Prepared], rng: &mut SimRng) -> Vec<Vec2> {
    let r = s.params.auv_radius;
    let (c, h) = (s.start.area_center, s.start.area_half);
    let mut out: Vec<Vec2> = Vec::with_capacity(s.agents);
    for _ in 0..s.agents {
        let mut pick = c;
        for _ in 0..64 {
            let cand = Vec2::new(
                rng.range(c.x - h.x, c.x + h.x),
                rng.range(c.y - h.y, c.y + h.y),
            );
            pick = cand;
            let apart = out.len() > 256 || out.iter().all(|o| o.distance(cand) >= 2.5 * r);
            let clear = obstacles.iter().all(|o| o.distance(cand) >= 2.0 * r);
            if apart && clear {
                break;
            }
        }
        out.push(pick);
    }
    out
}

impl Stepper {
    /// A stepper with empty scratch (it grows on the first steps, then stays).
    pub fn new() -> Stepper {
        Stepper::default()
    }

    /// Advances the world by one tick. Does nothing once the run has ended.
    pub fn step(&mut self, w: &mut World) {
        if w.is_done() {
            return;
        }
        if w.tick >= w.params().max_ticks as u64 {
            w.timed_out = true;
            return;
        }
        w.tick += 1;
        if w.phase != Phase::Forming {
            w.advance_leader();
        }
        w.update_key_points(self);
        self.previous.clear();
        self.previous.extend_from_slice(&w.positions);
        let p = &w.scenario.params;
        match w.scenario.tracker {
            Tracker::Pso => {
                let inertia = p.inertia(w.tick - w.phase_start);
                let swarm = pso::Swarm {
                    positions: &mut w.positions,
                    velocities: &mut w.velocities,
                    pbest: &mut w.pbest,
                    errors: &mut w.errors,
                    clearance: &mut w.clearance,
                };
                w.quarantined += pso::step(
                    swarm,
                    &w.targets,
                    &w.obstacles,
                    p,
                    inertia,
                    &mut w.rng,
                    w.watch,
                    &mut w.terms,
                ) as u64;
            }
            Tracker::Som | Tracker::SomExclusive => {
                som::step(
                    &mut w.positions,
                    &w.key_points,
                    w.scenario.tracker == Tracker::SomExclusive,
                    w.tick - w.phase_start,
                    &w.obstacles,
                    p,
                    &mut self.som,
                    &mut w.clearance,
                );
                for (v, (x, x0)) in w
                    .velocities
                    .iter_mut()
                    .zip(w.positions.iter().zip(&self.previous))
                {
                    *v = *x - *x0;
                }
            }
        }
        for (l, (x, x0)) in w
            .path_lengths
            .iter_mut()
            .zip(w.positions.iter().zip(&self.previous))
        {
            *l += x.distance(*x0);
        }
        w.measure(self);
        w.transitions(self);
        w.stall_monitor();
    }

    /// Steps until the run ends (arrived, stalled or timed out).
    pub fn run_to_end(&mut self, w: &mut World) {
        while !w.is_done() {
            self.step(w);
        }
    }
}
