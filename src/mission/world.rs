//! The whole state of one run, [`World`]: fields private to the mission, grouped by concern, read
//! through accessors. A caller cannot lengthen a vector the stepper relies on, or move an obstacle
//! without the checks of [`World::set_obstacle`].

use super::escape::Guidance;
use super::formation::Formation;
use super::obstacles::Slot;
use super::starts::{match_to_slots, random_starts, MATCHED_FROM};
use super::{Outcome, Phase, Reason};
use crate::apf::{self, LeaderField};
use crate::error::Error;
use crate::formation::Shape;
use crate::geometry::{Bounds, Vec2};
use crate::metrics::{History, Sample, TRACKED_AUVS};
use crate::obstacle::Obstacle;
use crate::params::Params;
use crate::pso::Terms;
use crate::rng::SimRng;
use crate::scenario::{Scenario, Start, Tracker};

/// Something that happened, with its reason.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// The tick it happened at.
    pub tick: u64,
    /// The phase from this tick on.
    pub phase: Phase,
    /// A phase change (else a note, such as a sub-goal escape).
    pub change: bool,
    /// Why, with the numbers it was decided on.
    pub reason: Reason,
    /// AUV positions at that tick (the first [`TRACKED_AUVS`]).
    pub positions: Vec<Vec2>,
    /// Key points at that tick, by slot (the first [`TRACKED_AUVS`]).
    pub key_points: Vec<Vec2>,
    /// The virtual formation's shape from that tick on.
    pub shape: Shape,
}

impl Event {
    /// Why, in words (the banner's, the log's and the CLI's text).
    pub fn why(&self) -> String {
        self.reason.to_string()
    }
}

/// Most events kept; later ones are counted in [`World::events_dropped`].
pub const MAX_EVENTS: usize = 256;

/// The AUVs: every vector has one entry per AUV, for the whole run.
#[derive(Clone, Debug)]
pub(super) struct Swarm {
    /// Positions `x_i`, m.
    pub positions: Vec<Vec2>,
    /// Per-tick displacements `v_i`, m/tick.
    pub velocities: Vec<Vec2>,
    /// Each AUV's best position `pbest_i`.
    pub pbest: Vec<Vec2>,
    /// Tracking error now, m.
    pub errors: Vec<f64>,
    /// Obstacle clearance now (centre to surface, capped at `Q* + r_auv`), m.
    pub clearance: Vec<f64>,
    /// Path length so far, m.
    pub path_lengths: Vec<f64>,
    /// `failed[i]`: AUV i has failed (empty until the first failure).
    pub failed: Vec<bool>,
    /// Unicycle headings `θ_i`, rad (empty for point masses).
    pub headings: Vec<f64>,
    /// Unicycle speeds `s_i`, m/tick (empty for point masses).
    pub speeds: Vec<f64>,
    /// `held[i]`: ticks in a row the pair guard has shortened AUV i's step (empty until it first
    /// does; see [`crate::separation::Separation::guard`]).
    pub held: Vec<u16>,
}

impl Swarm {
    fn new(positions: Vec<Vec2>, unicycle: Option<f64>) -> Swarm {
        let n = positions.len();
        let (headings, speeds) = match unicycle {
            Some(h) => (vec![h; n], vec![0.0; n]),
            None => (Vec::new(), Vec::new()),
        };
        Swarm {
            failed: Vec::new(),
            held: Vec::new(),
            headings,
            speeds,
            velocities: vec![Vec2::ZERO; n],
            pbest: positions.clone(),
            positions,
            errors: vec![0.0; n],
            clearance: vec![0.0; n],
            path_lengths: vec![0.0; n],
        }
    }
}

/// What has been measured so far, and the events.
#[derive(Clone, Debug)]
pub(super) struct Record {
    /// AUV-ticks with clearance below `r_auv`.
    pub collisions: u64,
    /// AUV-ticks with the AUV's hull overlapping another's.
    pub auv_contacts: u64,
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
    /// FNV-1a over the bits of every position at every tick (see `step.rs`).
    pub hash: u64,
    /// The AUVs that failed, in order.
    pub failed: Vec<usize>,
    /// Each change of leader.
    pub leader_changes: Vec<LeaderChange>,
}

/// A change of leader: at which tick, from which AUV to which, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct LeaderChange {
    /// The tick.
    pub step: u64,
    /// The AUV that led.
    pub from: usize,
    /// The AUV that leads now.
    pub to: usize,
    /// Why, in words.
    pub why: String,
}

/// The whole state of one run.
#[derive(Clone, Debug)]
pub struct World {
    /// The scenario as it is now, but for its obstacles, which live in `slots` (its `obstacles` is
    /// kept empty; [`World::scenario`] puts them back).
    pub(super) setup: Scenario,
    pub(super) slots: Vec<Slot>,
    pub(super) tick: u64,
    pub(super) phase: Phase,
    pub(super) phase_start: u64,
    pub(super) timed_out: bool,
    /// Consecutive ticks with every error below eps.
    pub(super) converged_run: u32,
    /// Consecutive ticks with the leader beyond `Q* + hysteresis` (in the line).
    pub(super) clear_run: u32,
    pub(super) swarm: Swarm,
    pub(super) formation: Formation,
    /// The APF on the leader key point at the last tick.
    pub(super) field: LeaderField,
    /// The nearest obstacle to the leader key point and its hull distance.
    pub(super) nearest: Option<(usize, f64)>,
    /// The last PSO terms of the watched AUV.
    pub(super) terms: Terms,
    pub(super) watch: usize,
    pub(super) guidance: Guidance,
    pub(super) record: Record,
    pub(super) rng: SimRng,
}

pub(crate) const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

impl World {
    /// A world at tick 0 for a scenario (validated here).
    pub fn new(mut scenario: Scenario) -> Result<World, Error> {
        scenario.validate()?;
        // The world's edge is a wall: a start box too small for its AUVs, and a world too small for
        // them or for the formation at the start or at the goal, grow to hold them (the start event
        // says so).
        let (drawn, drawn_box) = (scenario.bounds, scenario.start.area_half);
        let edge_walls = scenario.fit();
        let motions = std::mem::take(&mut scenario.motions);
        let mut slots: Vec<Slot> = std::mem::take(&mut scenario.obstacles)
            .into_iter()
            .map(Slot::new)
            .collect();
        for m in motions {
            let j = m.obstacle;
            slots[j] = slots[j].moving(m.path, scenario.seed, j, 0);
        }
        let n = scenario.agents;
        let mut rng = SimRng::new(scenario.seed);
        let formation = Formation::new(&scenario);
        let positions = match &scenario.start.positions {
            Some(ps) => ps.clone(),
            None => {
                let mut starts = random_starts(&scenario, &slots, &mut rng);
                if n >= MATCHED_FROM {
                    let f = &formation;
                    match_to_slots(&mut starts, &f.offsets_to, f.leader_key, f.heading);
                }
                starts
            }
        };
        let p = &scenario.params;
        let guidance = Guidance::new(p, n);
        let mut w = World {
            slots,
            tick: 0,
            phase: Phase::Forming,
            phase_start: 0,
            timed_out: false,
            converged_run: 0,
            clear_run: 0,
            swarm: Swarm::new(
                positions,
                (!scenario.vehicle.is_point_mass()).then(|| scenario.initial_heading()),
            ),
            formation,
            field: LeaderField::default(),
            nearest: None,
            terms: Terms::default(),
            watch: 0,
            guidance,
            record: Record {
                collisions: 0,
                auv_contacts: 0,
                min_clearance: f64::INFINITY,
                min_separation: f64::INFINITY,
                sample: Sample::default(),
                history: History::new(n),
                events: Vec::with_capacity(16),
                events_dropped: 0,
                quarantined: 0,
                hash: FNV_OFFSET,
                failed: Vec::new(),
                leader_changes: Vec::new(),
            },
            rng,
            setup: scenario,
        };
        let mut st = super::Stepper::default();
        w.update_key_points(&mut st);
        let p = &w.setup.params;
        w.nearest = apf::nearest(&w.slots, w.formation.leader_key, p, nearest_limit(p));
        let s = &mut w.swarm;
        for i in 0..n {
            s.errors[i] = s.positions[i].distance(w.formation.targets[i]);
            s.clearance[i] = apf::clearance(&w.slots, None, s.positions[i], p);
        }
        w.record.sample.min_separation = p.spacing;
        w.measure(&mut st);
        let reason = Reason::Start {
            agents: n,
            given: w.setup.start.positions.is_some(),
            tracker: w.setup.tracker.name(),
            shape: w.setup.shape.name(),
            world_grown: (w.setup.bounds != drawn).then_some((drawn, w.setup.bounds)),
            box_grown: (w.setup.start.area_half != drawn_box)
                .then(|| (drawn_box * 2.0, w.setup.start.area_half * 2.0)),
            edge_walls,
        };
        w.record_event(Phase::Forming, true, reason);
        Ok(w)
    }

    /// The scenario as it is now (with every edit of obstacles, goal and parameters): the obstacles
    /// where they were at tick 0, with their motions; the AUVs that failed are not obstacles of it.
    pub fn scenario(&self) -> Scenario {
        let mut motions = Vec::new();
        let mut obstacles = Vec::new();
        for s in self.slots.iter().filter(|s| s.wreck().is_none()) {
            if let Some(m) = s.mover() {
                motions.push(crate::motion::Motion {
                    obstacle: obstacles.len(),
                    path: m.path().clone(),
                });
            }
            obstacles.push(s.origin().clone());
        }
        Scenario {
            obstacles,
            motions,
            ..self.setup.clone()
        }
    }

    /// The water's current (`None`: still water).
    pub fn current(&self) -> Option<&crate::current::Current> {
        self.setup.current.as_ref()
    }

    /// The vehicle model.
    pub fn vehicle(&self) -> crate::vehicle::Vehicle {
        self.setup.vehicle
    }

    /// Unicycle headings, rad (empty for point masses).
    pub fn headings(&self) -> &[f64] {
        &self.swarm.headings
    }

    /// Whether AUV `i` has failed.
    pub fn has_failed(&self, i: usize) -> bool {
        self.swarm.failed.get(i).copied().unwrap_or(false)
    }

    /// The AUVs that failed, in order.
    pub fn failed(&self) -> &[usize] {
        &self.record.failed
    }

    /// The AUVs still working.
    pub fn live(&self) -> usize {
        self.formation.live
    }

    /// The AUV that leads: the one on the leader key point (AUV 0 until it fails).
    pub fn leader(&self) -> usize {
        self.formation.leader
    }

    /// Each change of leader, in order.
    pub fn leader_changes(&self) -> &[LeaderChange] {
        &self.record.leader_changes
    }

    /// The run's parameters.
    pub fn params(&self) -> &Params {
        &self.setup.params
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.setup.name
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.setup.seed
    }

    /// The tracker.
    pub fn tracker(&self) -> Tracker {
        self.setup.tracker
    }

    /// The scenario's shape (the one restored after the line).
    pub fn shape(&self) -> &Shape {
        &self.setup.shape
    }

    /// The shape the virtual formation has now (the scenario's, or the line).
    pub fn shape_now(&self) -> &Shape {
        &self.formation.shape_now
    }

    /// The dashed lines of the shape now, as pairs of slots (indices into [`World::key_points`]).
    pub fn formation_edges(&self) -> &[(usize, usize)] {
        &self.formation.edges
    }

    /// The goal of the leader key point.
    pub fn goal(&self) -> Vec2 {
        self.setup.goal
    }

    /// The world rectangle.
    pub fn bounds(&self) -> Bounds {
        self.setup.bounds
    }

    /// Where the run started.
    pub fn start(&self) -> &Start {
        &self.setup.start
    }

    /// The obstacles, each with what the mission remembers of it.
    pub fn obstacles(&self) -> &[Slot] {
        &self.slots
    }

    /// Obstacle `j` as the scenario gives it.
    pub fn obstacle(&self, j: usize) -> Option<&Obstacle> {
        self.slots.get(j).map(Slot::obstacle)
    }

    /// Number of AUVs.
    pub fn agents(&self) -> usize {
        self.swarm.positions.len()
    }

    /// Ticks run so far.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The tick the current phase began.
    pub fn phase_start(&self) -> u64 {
        self.phase_start
    }

    /// AUV positions `x_i`, m.
    pub fn positions(&self) -> &[Vec2] {
        &self.swarm.positions
    }

    /// AUV per-tick displacements `v_i`, m/tick.
    pub fn velocities(&self) -> &[Vec2] {
        &self.swarm.velocities
    }

    /// Each AUV's best position `pbest_i`.
    pub fn pbest(&self) -> &[Vec2] {
        &self.swarm.pbest
    }

    /// Current tracking error per AUV, m.
    pub fn errors(&self) -> &[f64] {
        &self.swarm.errors
    }

    /// Current obstacle clearance per AUV (centre to surface, capped at `Q* + r_auv`), m.
    pub fn clearance(&self) -> &[f64] {
        &self.swarm.clearance
    }

    /// Path length per AUV so far, m.
    pub fn path_lengths(&self) -> &[f64] {
        &self.swarm.path_lengths
    }

    /// Key points `Tar_k`, by slot.
    pub fn key_points(&self) -> &[Vec2] {
        &self.formation.key_points
    }

    /// Each AUV's target: `targets()[i] = key_points()[slot_of()[i]]`.
    pub fn targets(&self) -> &[Vec2] {
        &self.formation.targets
    }

    /// `slot_of()[i]`: the key point AUV i tracks.
    pub fn slot_of(&self) -> &[usize] {
        &self.formation.slot_of
    }

    /// The leader key point `Tar_0`.
    pub fn leader_key(&self) -> Vec2 {
        self.formation.leader_key
    }

    /// The filtered formation heading `psi`, rad.
    pub fn heading(&self) -> f64 {
        self.formation.heading
    }

    /// The APF on the leader key point at the last tick.
    pub fn field(&self) -> &LeaderField {
        &self.field
    }

    /// The nearest obstacle to the leader key point and its hull distance (`None`: none within
    /// twice `Q* + hysteresis`).
    pub fn nearest(&self) -> Option<(usize, f64)> {
        self.nearest
    }

    /// The last PSO terms of the watched AUV.
    pub fn terms(&self) -> &Terms {
        &self.terms
    }

    /// The AUV whose PSO terms are recorded.
    pub fn watch(&self) -> usize {
        self.watch
    }

    /// Watches AUV `i`'s PSO terms from the next tick on (ignored when there is no AUV `i`). The
    /// trajectory does not depend on it.
    pub fn set_watch(&mut self, i: usize) {
        if i < self.agents() {
            self.watch = i;
        }
    }

    /// AUV-ticks with clearance below `r_auv`.
    pub fn collisions(&self) -> u64 {
        self.record.collisions
    }

    /// AUV-ticks with the AUV's hull overlapping another AUV's (kept apart from the obstacle
    /// [`World::collisions`]).
    pub fn auv_contacts(&self) -> u64 {
        self.record.auv_contacts
    }

    /// Smallest clearance seen (capped at `Q* + r_auv`), m.
    pub fn min_clearance(&self) -> f64 {
        self.record.min_clearance
    }

    /// Smallest separation seen (capped at `spacing`), m.
    pub fn min_separation(&self) -> f64 {
        self.record.min_separation
    }

    /// This tick's measurements.
    pub fn sample(&self) -> &Sample {
        &self.record.sample
    }

    /// The decimated history of the run.
    pub fn history(&self) -> &History {
        &self.record.history
    }

    /// Phase changes and notes, in order.
    pub fn events(&self) -> &[Event] {
        &self.record.events
    }

    /// Events not kept because the list was full.
    pub fn events_dropped(&self) -> u64 {
        self.record.events_dropped
    }

    /// AUV updates dropped as non-finite.
    pub fn quarantined(&self) -> u64 {
        self.record.quarantined
    }

    /// Hash of the trajectory so far: FNV-1a over the bits of every position at every tick (two
    /// lanes, x and y, folded together each tick).
    pub fn hash(&self) -> u64 {
        self.record.hash
    }

    /// The goal the leader key point is attracted to now (a sub-goal while escaping).
    pub fn current_goal(&self) -> Vec2 {
        self.guidance.sub_goal.unwrap_or(self.setup.goal)
    }

    /// The escape sub-goal, while one is active.
    pub fn sub_goal(&self) -> Option<Vec2> {
        self.guidance.sub_goal
    }

    /// The corners of the leader's route still ahead (empty: no route).
    pub fn route(&self) -> &[Vec2] {
        let g = &self.guidance;
        g.route.get(g.route_next..).unwrap_or(&[])
    }

    /// The AUVs on a detour, each with the corners still ahead of it.
    pub fn detours(&self) -> impl Iterator<Item = (usize, &[Vec2])> {
        self.guidance
            .followers
            .iter()
            .enumerate()
            .filter(|(_, f)| !f.route.is_empty())
            .map(|(i, f)| (i, f.route.get(f.next..).unwrap_or(&[])))
    }

    /// How the run stands.
    pub fn outcome(&self) -> Outcome {
        match self.phase {
            Phase::Arrived if self.record.collisions + self.record.auv_contacts > 0 => {
                Outcome::ArrivedUnsafe
            }
            Phase::Arrived => Outcome::Arrived,
            Phase::Stalled => Outcome::Stalled,
            Phase::Unreachable => Outcome::Unreachable,
            _ if self.timed_out => Outcome::Timeout,
            _ => Outcome::Running,
        }
    }

    /// Whether the run has ended (arrived, stalled or timed out).
    pub fn is_done(&self) -> bool {
        self.outcome() != Outcome::Running
    }

    /// The phase changes so far.
    pub fn phase_changes(&self) -> impl Iterator<Item = &Event> {
        self.record.events.iter().filter(|e| e.change)
    }

    pub(super) fn record_event(&mut self, phase: Phase, change: bool, reason: Reason) {
        if change {
            self.phase = phase;
            self.phase_start = self.tick;
        }
        let r = &mut self.record;
        if r.events.len() >= MAX_EVENTS {
            r.events_dropped += 1;
            // The event that ends a run is always kept (over the last one): no outcome without its
            // reason.
            let ends = phase.is_final() || matches!(reason, Reason::Timeout { .. });
            if !ends {
                return;
            }
            r.events.pop();
        }
        let k = self.swarm.positions.len().min(TRACKED_AUVS);
        r.events.push(Event {
            tick: self.tick,
            phase,
            change,
            reason,
            positions: self.swarm.positions[..k].to_vec(),
            key_points: self.formation.key_points[..k].to_vec(),
            shape: self.formation.shape_now.clone(),
        });
    }

    pub(super) fn converged(&self) -> bool {
        self.converged_run >= self.setup.params.converge_ticks
    }

    /// Whether the leader key point holds at the goal (within `goal_tolerance`, no sub-goal left).
    pub(super) fn at_goal(&self) -> bool {
        self.formation.leader_key.distance(self.setup.goal) <= self.setup.params.goal_tolerance
            && self.guidance.sub_goal.is_none()
    }
}

/// How far the leader looks for its nearest obstacle: beyond twice `Q* + hysteresis` no switch can
/// depend on it, and the banner just says "clear".
pub(super) fn nearest_limit(p: &Params) -> f64 {
    2.0 * (p.influence_distance + p.hysteresis)
}
