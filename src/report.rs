//! A finished (or running) world summarised: the CLI's text and JSON output.

use crate::mission::{Reason, World};
use serde::Serialize;

/// One phase change.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhaseRecord {
    /// The phase's name.
    pub phase: String,
    /// The tick it began.
    pub step: u64,
    /// Why, in words.
    pub why: String,
    /// Why, as data: `{"kind": …, <the numbers it was decided on>}`.
    pub reason: Reason,
}

/// A note that is not a phase change (for example a sub-goal escape).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Note {
    /// The tick.
    pub step: u64,
    /// What happened, in words.
    pub why: String,
    /// What happened, as data.
    pub reason: Reason,
}

/// What `shoal run --json` prints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The scenario's name.
    pub scenario: String,
    /// The seed.
    pub seed: u64,
    /// The tracker.
    pub tracker: String,
    /// The shape.
    pub shape: String,
    /// Number of AUVs.
    pub agents: usize,
    /// `"arrived"`, `"arrived_unsafe"` (with collisions or AUV contacts on the way), `"stalled"`,
    /// `"timeout"`, `"unreachable"` (or `"running"`).
    pub outcome: String,
    /// Whether it arrived safely (no collision, no AUV contact).
    pub arrived: bool,
    /// Ticks run.
    pub steps: u64,
    /// AUV-ticks with clearance below the AUV radius.
    pub collisions: u64,
    /// AUV-ticks with the AUV's hull overlapping another AUV's (apart from `collisions`, which are
    /// with obstacles).
    pub auv_contacts: u64,
    /// Smallest obstacle clearance, centre to surface, m (capped at Q* + r_auv).
    pub min_clearance: f64,
    /// Smallest distance between two AUVs, m (capped at the spacing).
    pub min_separation: f64,
    /// The phase changes in order.
    pub phases: Vec<PhaseRecord>,
    /// Other events (escapes).
    pub notes: Vec<Note>,
    /// Final tracking error per AUV, m.
    pub final_errors: Vec<f64>,
    /// Path length per AUV, m.
    pub path_lengths: Vec<f64>,
    /// Ticks spent in each phase, in order of the phase list.
    pub phase_ticks: Vec<u64>,
    /// Trajectory hash (hex).
    pub hash: String,
    /// The AUVs that failed, in order.
    pub failed: Vec<usize>,
    /// Each change of leader: `{step, from, to, why}`.
    pub leader_changes: Vec<LeaderChangeRecord>,
}

/// A change of leader in the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LeaderChangeRecord {
    /// The tick.
    pub step: u64,
    /// The AUV that led.
    pub from: usize,
    /// The AUV that leads now.
    pub to: usize,
    /// Why, in words.
    pub why: String,
}

impl Summary {
    /// The summary of a world.
    pub fn of(w: &World) -> Summary {
        let phases: Vec<PhaseRecord> = w
            .phase_changes()
            .map(|e| PhaseRecord {
                phase: e.phase.name().to_string(),
                step: e.tick,
                why: e.why(),
                reason: e.reason.clone(),
            })
            .collect();
        let mut phase_ticks: Vec<u64> = phases.windows(2).map(|p| p[1].step - p[0].step).collect();
        if let Some(last) = phases.last() {
            phase_ticks.push(w.tick() - last.step);
        }
        let clean = |v: f64| if v.is_finite() { v } else { 0.0 };
        Summary {
            scenario: w.name().to_string(),
            seed: w.seed(),
            tracker: w.tracker().name().to_string(),
            shape: w.shape().name().to_string(),
            agents: w.agents(),
            outcome: w.outcome().name().to_string(),
            arrived: w.outcome() == crate::mission::Outcome::Arrived,
            steps: w.tick(),
            collisions: w.collisions(),
            auv_contacts: w.auv_contacts(),
            min_clearance: clean(w.min_clearance()),
            min_separation: clean(w.min_separation()),
            phases,
            notes: w
                .events()
                .iter()
                .filter(|e| !e.change)
                .map(|e| Note {
                    step: e.tick,
                    why: e.why(),
                    reason: e.reason.clone(),
                })
                .collect(),
            final_errors: w.errors().to_vec(),
            path_lengths: w.path_lengths().to_vec(),
            phase_ticks,
            hash: format!("{:016x}", w.hash()),
            failed: w.failed().to_vec(),
            leader_changes: w
                .leader_changes()
                .iter()
                .map(|c| LeaderChangeRecord {
                    step: c.step,
                    from: c.from,
                    to: c.to,
                    why: c.why.clone(),
                })
                .collect(),
        }
    }

    /// The summary as one JSON object.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The summary as readable text.
    pub fn to_text(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} (seed {}, {}, {} shape, {} AUVs): {} after {} ticks",
            if self.scenario.is_empty() {
                "scenario"
            } else {
                &self.scenario
            },
            self.seed,
            self.tracker,
            self.shape,
            self.agents,
            self.outcome,
            self.steps
        );
        let _ = writeln!(s, "phases:");
        for (p, t) in self.phases.iter().zip(&self.phase_ticks) {
            let _ = writeln!(
                s,
                "  {:>6}  {:<13} {:>5} ticks  {}",
                p.step, p.phase, t, p.why
            );
        }
        for n in &self.notes {
            let _ = writeln!(s, "  {:>6}  note          {}", n.step, n.why);
        }
        let _ = writeln!(
            s,
            "collisions: {} AUV-ticks · AUV contacts: {} AUV-ticks · min clearance {:.2} m · min separation {:.2} m",
            self.collisions, self.auv_contacts, self.min_clearance, self.min_separation
        );
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        if !self.failed.is_empty() {
            let failed: Vec<String> = self.failed.iter().map(|i| i.to_string()).collect();
            let _ = writeln!(s, "failed: AUV {}", failed.join(", "));
        }
        for c in &self.leader_changes {
            let _ = writeln!(
                s,
                "leader: AUV {} → AUV {} at tick {}",
                c.from, c.to, c.step
            );
        }
        let _ = writeln!(s, "final errors (m): {}", list(&self.final_errors));
        let _ = writeln!(s, "path lengths (m): {}", list(&self.path_lengths));
        let _ = writeln!(s, "trajectory hash: {}", self.hash);
        s
    }
}

/// The decimated metrics history as CSV: one row per kept sample, with each tracked AUV's error.
pub fn history_csv(w: &World) -> String {
    use std::fmt::Write;
    let h = &w.history();
    let mut s = String::from(
        "tick,max_error_m,mean_error_m,formation_error_m,min_clearance_m,min_separation_m,collisions,unmatched",
    );
    for i in 0..h.errors.len() {
        let _ = write!(s, ",error_auv{}_m", i + 1);
    }
    s.push('\n');
    for (k, x) in h.samples.iter().enumerate() {
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{}",
            x.tick,
            x.max_error,
            x.mean_error,
            x.formation_error,
            x.min_clearance,
            x.min_separation,
            x.collisions,
            x.unmatched
        );
        for e in &h.errors {
            let _ = write!(s, ",{}", e[k]);
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_a_header_and_a_row_per_sample() {
        let mut w = World::new(crate::preset("triangle").unwrap()).unwrap();
        crate::Stepper::new().run_to_end(&mut w);
        let csv = history_csv(&w);
        let lines: Vec<&str> = csv.lines().collect();
        assert!(lines[0].starts_with("tick,max_error_m") && lines[0].ends_with("error_auv4_m"));
        assert_eq!(lines.len(), w.history().samples.len() + 1);
        assert_eq!(lines[1].split(',').count(), lines[0].split(',').count());
    }
}
