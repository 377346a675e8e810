//! Batches of seeds: success rate, ticks to arrive, collisions and the clearance distribution.

use crate::error::Error;
use crate::mission::{Outcome, Stepper, World};
use crate::scenario::Scenario;
use serde::Serialize;

/// One seed's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trial {
    /// The seed.
    pub seed: u64,
    /// How it ended.
    pub outcome: Outcome,
    /// Ticks run.
    pub ticks: u64,
    /// AUV-ticks in collision.
    pub collisions: u64,
    /// Smallest clearance, m.
    pub min_clearance: f64,
    /// Largest final tracking error, m.
    pub max_final_error: f64,
}

/// Runs `scenario` with its seed replaced by `seed`.
pub fn run_seed(scenario: &Scenario, seed: u64, stepper: &mut Stepper) -> Result<Trial, Error> {
    let mut s = scenario.clone();
    s.seed = seed;
    let mut w = World::new(s)?;
    stepper.run_to_end(&mut w);
    Ok(Trial {
        seed,
        outcome: w.outcome(),
        ticks: w.tick,
        collisions: w.collisions,
        min_clearance: w.min_clearance,
        max_final_error: w.errors.iter().copied().fold(0.0, f64::max),
    })
}

/// The statistics of a batch.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stats {
    /// Seeds run.
    pub runs: usize,
    /// Runs that arrived.
    pub arrived: usize,
    /// Runs that stalled.
    pub stalled: usize,
    /// Runs that timed out.
    pub timeout: usize,
    /// `arrived / runs`.
    pub success_rate: f64,
    /// Median ticks to arrive (arrived runs).
    pub ticks_median: u64,
    /// 95th percentile of ticks to arrive (arrived runs).
    pub ticks_p95: u64,
    /// AUV-ticks in collision, summed.
    pub collisions: u64,
    /// Runs with at least one collision.
    pub runs_with_collisions: usize,
    /// Clearance distribution: min, 5th percentile, median, max, m.
    pub clearance_min: f64,
    /// 5th percentile of the per-run minimum clearance, m.
    pub clearance_p5: f64,
    /// Median of the per-run minimum clearance, m.
    pub clearance_median: f64,
    /// Largest per-run minimum clearance, m.
    pub clearance_max: f64,
}

fn percentile_u(v: &mut [u64], q: f64) -> u64 {
    if v.is_empty() {
        return 0;
    }
    v.sort_unstable();
    let i = ((v.len() - 1) as f64 * q).round() as usize;
    v[i]
}

fn percentile_f(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let i = ((v.len() - 1) as f64 * q).round() as usize;
    v[i]
}

impl Stats {
    /// Statistics of a batch of trials.
    pub fn of(trials: &[Trial]) -> Stats {
        let count = |o: Outcome| trials.iter().filter(|t| t.outcome == o).count();
        let mut ticks: Vec<u64> = trials
            .iter()
            .filter(|t| t.outcome == Outcome::Arrived)
            .map(|t| t.ticks)
            .collect();
        let mut clear: Vec<f64> = trials.iter().map(|t| t.min_clearance).collect();
        let arrived = count(Outcome::Arrived);
        Stats {
            runs: trials.len(),
            arrived,
            stalled: count(Outcome::Stalled),
            timeout: count(Outcome::Timeout),
            success_rate: arrived as f64 / trials.len().max(1) as f64,
            ticks_median: percentile_u(&mut ticks, 0.5),
            ticks_p95: percentile_u(&mut ticks, 0.95),
            collisions: trials.iter().map(|t| t.collisions).sum(),
            runs_with_collisions: trials.iter().filter(|t| t.collisions > 0).count(),
            clearance_min: percentile_f(&mut clear, 0.0),
            clearance_p5: percentile_f(&mut clear, 0.05),
            clearance_median: percentile_f(&mut clear, 0.5),
            clearance_max: percentile_f(&mut clear, 1.0),
        }
    }

    /// Readable text.
    pub fn to_text(&self) -> String {
        format!(
            "runs {}: arrived {} ({:.1}%), stalled {}, timeout {}\n\
             ticks to arrive: median {}, p95 {}\n\
             collisions: {} AUV-ticks in {} runs\n\
             min clearance (m): min {:.3}, p5 {:.3}, median {:.3}, max {:.3}\n",
            self.runs,
            self.arrived,
            100.0 * self.success_rate,
            self.stalled,
            self.timeout,
            self.ticks_median,
            self.ticks_p95,
            self.collisions,
            self.runs_with_collisions,
            self.clearance_min,
            self.clearance_p5,
            self.clearance_median,
            self.clearance_max
        )
    }
}
