//! Trajectories out, for a reader in Python or MATLAB to check any claim: every AUV's position,
//! phase and tracking error, one CSV row per AUV per traced tick. The CLI streams them to a file
//! (`shoal run --trace FILE.csv --every K`); the page keeps a [`TraceLog`] in bounded memory and
//! exports it.

use crate::geometry::Vec2;
use crate::mission::{Phase, World};
use std::fmt::Write;

/// The CSV header: `auv` counts from 0 as the reasons and the JSON arrays do; positions and errors
/// in full precision (the shortest text that reads back to the same bits).
pub const HEADER: &str = "tick,auv,x_m,y_m,phase,error_m\n";

/// The rows of the world's current tick, appended to `out`.
pub fn rows(w: &World, out: &mut String) {
    push_rows(out, w.tick(), w.phase(), w.positions(), w.errors());
}

fn push_rows(out: &mut String, tick: u64, phase: Phase, xs: &[Vec2], es: &[f64]) {
    let phase = phase.name();
    for (i, (x, e)) in xs.iter().zip(es).enumerate() {
        let _ = writeln!(out, "{tick},{i},{},{},{phase},{e}", x.x, x.y);
    }
}

/// Most positions a [`TraceLog`] keeps (24 bytes each with the error): 24 MiB.
pub const MAX_POINTS: usize = 1 << 20;

/// A run's trajectory in bounded memory: every `every`-th tick, and when the log would pass
/// [`MAX_POINTS`] every other kept tick goes and `every` doubles (as the metrics history does), so
/// a run of any length keeps an evenly spaced trace.
#[derive(Clone, Debug)]
pub struct TraceLog {
    every: u64,
    ticks: Vec<(u64, Phase)>,
    positions: Vec<Vec2>,
    errors: Vec<f64>,
    /// AUVs per kept tick.
    agents: usize,
}

impl TraceLog {
    /// An empty log for a run of `agents` AUVs, keeping every tick at first.
    pub fn new(agents: usize) -> TraceLog {
        TraceLog {
            every: 1,
            ticks: Vec::new(),
            positions: Vec::new(),
            errors: Vec::new(),
            agents,
        }
    }

    /// A log of `w`'s run, its current tick kept.
    pub fn starting(w: &World) -> TraceLog {
        let mut log = TraceLog::new(w.positions().len());
        log.record(w);
        log
    }

    /// Keeps the world's current tick when it is due (and not kept already).
    pub fn record(&mut self, w: &World) {
        let t = w.tick();
        if t % self.every != 0 || self.ticks.last().is_some_and(|k| k.0 == t) {
            return;
        }
        if w.positions().len() != self.agents {
            *self = TraceLog::new(w.positions().len());
        }
        if self.positions.len() + self.agents > MAX_POINTS.max(self.agents) {
            self.thin();
            if t % self.every != 0 {
                return;
            }
        }
        self.ticks.push((t, w.phase()));
        self.positions.extend_from_slice(w.positions());
        self.errors.extend_from_slice(w.errors());
    }

    /// Drops every other kept tick and doubles the interval.
    fn thin(&mut self) {
        self.every *= 2;
        let n = self.agents;
        let mut k = 0;
        for j in 0..self.ticks.len() {
            if self.ticks[j].0 % self.every == 0 {
                self.ticks[k] = self.ticks[j];
                self.positions.copy_within(j * n..(j + 1) * n, k * n);
                self.errors.copy_within(j * n..(j + 1) * n, k * n);
                k += 1;
            }
        }
        self.ticks.truncate(k);
        self.positions.truncate(k * n);
        self.errors.truncate(k * n);
    }

    /// Forgets every kept tick after `tick` (the run was taken back to it).
    pub fn truncate_after(&mut self, tick: u64) {
        let k = self.ticks.partition_point(|t| t.0 <= tick);
        self.ticks.truncate(k);
        self.positions.truncate(k * self.agents);
        self.errors.truncate(k * self.agents);
    }

    /// The ticks kept, and the interval between them now.
    pub fn kept(&self) -> (usize, u64) {
        (self.ticks.len(), self.every)
    }

    /// The log as CSV ([`HEADER`], then the rows).
    pub fn csv(&self) -> String {
        let mut out = String::from(HEADER);
        let n = self.agents;
        for (j, &(t, phase)) in self.ticks.iter().enumerate() {
            let r = j * n..(j + 1) * n;
            push_rows(
                &mut out,
                t,
                phase,
                &self.positions[r.clone()],
                &self.errors[r],
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::Stepper;

    #[test]
    fn the_log_thins_evenly_and_keeps_the_last_rows_exact() {
        let mut w = World::new(crate::preset("paper").unwrap()).unwrap();
        let mut st = Stepper::new();
        let mut log = TraceLog::new(4);
        log.record(&w);
        for _ in 0..300 {
            st.step(&mut w);
            log.record(&w);
        }
        assert_eq!(log.kept(), (301, 1));
        let csv = log.csv();
        let mut last = String::new();
        rows(&w, &mut last);
        assert!(csv.ends_with(&last));
        assert_eq!(csv.lines().count(), 1 + 301 * 4);
        // Thinning: only ticks on the doubled interval stay, in order.
        log.thin();
        assert_eq!(log.kept(), (151, 2));
        let ticks: Vec<u64> = log.ticks.iter().map(|k| k.0).collect();
        assert!(ticks.iter().enumerate().all(|(j, t)| *t == 2 * j as u64));
    }
}
