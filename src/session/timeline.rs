//! The timeline: every run can be taken back to any tick it has reached, and goes on from there.
//! Determinism makes it cheap: the session keeps snapshots of the world every `every` ticks (each
//! taken as the tick ends, before any edit at that tick), and a scrub to tick T restores the last
//! snapshot at or before T and steps on to T with a fresh stepper (which changes nothing,
//! `mission/step.rs`), making the recorded edits (`record.rs`) again at their ticks.
//!
//! - Memory is bounded: at most [`MAX_SNAPSHOTS`]; when full, every other snapshot goes and `every`
//!   doubles; past that the oldest go, and the timeline's start (`floor`) moves up to the oldest
//!   kept.
//! - An edit after a scrub back starts a branch: the snapshots after the current tick go, and the
//!   furthest tick reached becomes the current one.

use super::{Logged, Session};
use crate::mission::{Stepper, World};

/// Most snapshots kept.
pub const MAX_SNAPSHOTS: usize = 64;
/// Most memory the snapshots may hold together, bytes (estimated; a large swarm keeps fewer).
pub const MAX_BYTES: usize = 96 << 20;

/// About what a world's clone holds, bytes: per AUV its dozen vectors and guidance, the history's
/// samples and tracked series, the obstacles.
fn size(w: &World) -> usize {
    let h = w.history();
    let tracked = h.errors.len();
    w.agents() * 400 + h.samples.len() * (96 + 24 * tracked) + w.obstacles().len() * 2048
}
/// Ticks between periodic snapshots at first.
const EVERY: u64 = 64;

/// The run's snapshots.
#[derive(Clone, Debug)]
pub struct Timeline {
    snapshots: Vec<World>,
    every: u64,
    /// The furthest tick reached in this branch.
    reached: u64,
    /// The earliest tick a scrub can reach.
    floor: u64,
}

impl Timeline {
    /// The timeline of a run starting at `w`.
    pub fn starting(w: &World) -> Timeline {
        Timeline {
            snapshots: vec![w.clone()],
            every: EVERY,
            reached: w.tick(),
            floor: w.tick(),
        }
    }

    /// After a tick: keeps a periodic snapshot when due.
    pub fn ticked(&mut self, w: &World) {
        let t = w.tick();
        self.reached = self.reached.max(t);
        if t % self.every == 0 && self.snapshots.last().is_none_or(|s| s.tick() < t) {
            self.push(w);
        }
    }

    /// After an edit at the current tick: the later history goes (a branch). (The snapshot at this
    /// tick, taken before the edit, stays: a scrub makes the edit again from the record.)
    pub fn edited(&mut self, w: &World) {
        let t = w.tick();
        self.snapshots.retain(|s| s.tick() <= t);
        self.reached = t;
    }

    fn push(&mut self, w: &World) {
        let bytes = size(w);
        while self.snapshots.len() > 1
            && (self.snapshots.len() >= MAX_SNAPSHOTS
                || (self.snapshots.len() + 1) * bytes > MAX_BYTES)
        {
            self.thin();
        }
        self.snapshots.push(w.clone());
    }

    /// Makes room (at least one goes; two or more are kept): every other snapshot (at odd
    /// multiples of `every`) goes and `every` doubles; with none to drop, the oldest goes and the
    /// floor moves up.
    fn thin(&mut self) {
        let before = self.snapshots.len();
        let every = self.every * 2;
        let first = self.snapshots[0].tick();
        self.snapshots
            .retain(|s| s.tick() % every == 0 || s.tick() == first);
        self.every = every;
        if self.snapshots.len() == before && self.snapshots.len() > 1 {
            self.snapshots.remove(0);
            self.floor = self.snapshots[0].tick();
        }
    }

    /// The ticks a scrub can reach: `(floor, reached)`.
    pub fn span(&self) -> (u64, u64) {
        (self.floor, self.reached)
    }

    /// The world at tick `t` (clamped to the span), replayed from the last snapshot at or before
    /// it with the edits of `log` made at their ticks (those at `t` too); with how many of `log`
    /// were made by then. (An edit refused here could not have been made live: it is skipped.)
    pub fn world_at(&self, t: u64, log: &[Logged]) -> (World, usize) {
        let t = t.clamp(self.floor, self.reached);
        let k = self
            .snapshots
            .iter()
            .rposition(|s| s.tick() <= t)
            .unwrap_or(0);
        let mut w = self.snapshots[k].clone();
        let mut next = log.partition_point(|l| l.tick < w.tick());
        let mut st = Stepper::new();
        loop {
            while next < log.len() && log[next].tick <= w.tick() {
                let _ = w.apply(&log[next].edit);
                next += 1;
            }
            if w.tick() >= t || w.is_done() {
                break;
            }
            st.step(&mut w);
        }
        (w, next)
    }

    /// Snapshots kept now.
    pub fn len(&self) -> usize {
        self.snapshots.len()
    }

    /// Whether none is kept (never: the start is always there until thinned past).
    pub fn is_empty(&self) -> bool {
        self.snapshots.is_empty()
    }
}

impl Session {
    /// Takes the run to tick `t` (within [`Session::timeline_span`]); the run goes on from there,
    /// and an edit then starts a branch. The trajectory log forgets the ticks after `t`.
    pub fn scrub(&mut self, t: u64) {
        let (w, made) = self.timeline.world_at(t, self.record.log());
        self.world = w;
        self.record_scrubbed(made);
        self.trace.truncate_after(self.world.tick());
        self.field_version += 1;
        self.pack();
    }

    /// The ticks the timeline can reach: `(earliest, furthest)`.
    pub fn timeline_span(&self) -> (u64, u64) {
        self.timeline.span()
    }

    /// Snapshots the timeline keeps now (at most [`MAX_SNAPSHOTS`]).
    pub fn timeline_len(&self) -> usize {
        self.timeline.len()
    }
}
