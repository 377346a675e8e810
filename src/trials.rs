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
    /// AUV-ticks in collision with an obstacle.
    pub collisions: u64,
    /// AUV-ticks with two hulls overlapping.
    pub auv_contacts: u64,
    /// Smallest clearance, m.
    pub min_clearance: f64,
    /// Largest final tracking error, m.
    pub max_final_error: f64,
    /// Ticks the forming phase took (to converge onto the shape from random starts).
    pub form_ticks: u64,
    /// Mean tracking error over the run (time average of the per-tick mean), m.
    pub mean_error: f64,
    /// Smallest distance between two AUVs (capped at the spacing), m.
    pub min_separation: f64,
    /// Whether two hulls overlapped at some tick (separation below 2·r_auv).
    pub overlap: bool,
    /// The kind of the reason the run ended with (`"arrived"`, `"stalled"`, …; `"timeout"`).
    pub reason: &'static str,
}

/// Runs `scenario` with its seed replaced by `seed`.
pub fn run_seed(scenario: &Scenario, seed: u64, stepper: &mut Stepper) -> Result<Trial, Error> {
    let mut s = scenario.clone();
    s.seed = seed;
    run_scenario(s, stepper)
}

/// Runs a scenario to its end.
pub fn run_scenario(s: Scenario, stepper: &mut Stepper) -> Result<Trial, Error> {
    let seed = s.seed;
    let mut w = World::new(s)?;
    stepper.run_to_end(&mut w);
    let last = w.events().last().map(|e| e.reason.kind());
    Ok(Trial {
        seed,
        outcome: w.outcome(),
        ticks: w.tick(),
        collisions: w.collisions(),
        auv_contacts: w.auv_contacts(),
        min_clearance: w.min_clearance(),
        max_final_error: w.errors().iter().copied().fold(0.0, f64::max),
        form_ticks: {
            let formed = w.phase_changes().nth(1).map(|e| e.tick);
            formed.unwrap_or(w.tick())
        },
        mean_error: {
            let s = &w.history().samples;
            s.iter().map(|x| x.mean_error).sum::<f64>() / s.len().max(1) as f64
        },
        min_separation: w.min_separation(),
        overlap: w.min_separation() < 2.0 * w.params().auv_radius,
        reason: last.unwrap_or("start"),
    })
}

/// A batch of a scenario's seeds in words, as `shoal trials` heads its output (and a shard its
/// header): `paper (1000 seeds from 1, pso, rigid shape, 4 AUVs)`.
pub fn title_of_seeds(s: &Scenario, first: u64, count: u64) -> String {
    format!(
        "{} ({count} seeds from {first}, {}, {} shape, {} AUVs)",
        s.name,
        s.tracker.name(),
        s.shape.name(),
        s.agents
    )
}

/// A batch of generated worlds of a `family` (`random`, `crowded`) in words: `random worlds 1 to
/// 100` (both ends run).
pub fn title_of_worlds(family: &str, first: u64, count: u64) -> String {
    let last = first.saturating_add(count.saturating_sub(1));
    format!("{family} worlds {first} to {last}")
}

/// Most runs in one batch (a batch keeps one small record per run).
pub const MAX_RUNS: u64 = 1_000_000;

/// `Ok` when `count` runs from seed `first` are a batch this build takes: 1 to [`MAX_RUNS`] runs, and
/// seeds that do not pass `u64::MAX`. The messages name the flags given (`count_flag`, `first_flag`).
pub fn check_batch(
    first: u64,
    count: u64,
    first_flag: &str,
    count_flag: &str,
) -> Result<(), Error> {
    if !(1..=MAX_RUNS).contains(&count) {
        return Err(Error::field(
            count_flag,
            format!("must be a whole number from 1 to {MAX_RUNS}, got {count}"),
        ));
    }
    if first.checked_add(count - 1).is_none() {
        return Err(Error::field(
            first_flag,
            format!(
                "{count} runs from seed {first} would pass the last seed, {}",
                u64::MAX
            ),
        ));
    }
    Ok(())
}

/// Runs seeds `first..first + count` of `scenario` on up to `threads` threads; see [`run_many`].
pub fn run_batch(
    scenario: &Scenario,
    first: u64,
    count: u64,
    threads: usize,
    progress: impl FnMut(u64),
) -> Result<Vec<Trial>, Error> {
    run_many(first, count, threads, progress, |seed| {
        let mut s = scenario.clone();
        s.seed = seed;
        Ok(s)
    })
}

/// Runs the scenarios `make(seed)` for seeds `first..first + count` on up to `threads` threads
/// (scoped, no pool), calling `progress(done)` from the calling thread as they finish. The result is
/// in seed order and does not depend on the thread count: each run is independent and deterministic.
pub fn run_many(
    first: u64,
    count: u64,
    threads: usize,
    mut progress: impl FnMut(u64),
    make: impl Fn(u64) -> Result<Scenario, Error> + Sync,
) -> Result<Vec<Trial>, Error> {
    use std::sync::atomic::{AtomicU64, Ordering};
    check_batch(first, count, "first", "count")?;
    let threads = threads.clamp(1, 64).min(count.max(1) as usize);
    let done = AtomicU64::new(0);
    let chunk = count.div_ceil(threads as u64);
    let make = &make;
    let results: Vec<Result<Vec<Trial>, Error>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads as u64)
            .map(|t| {
                let done = &done;
                scope.spawn(move || {
                    let mut stepper = Stepper::new();
                    // This thread's runs, by offset from `first` (no seed arithmetic can overflow:
                    // `check_batch` keeps `first + count − 1` within u64).
                    let (from, to) = (t * chunk, ((t + 1) * chunk).min(count));
                    let mut out = Vec::with_capacity(to.saturating_sub(from) as usize);
                    for k in from..to {
                        out.push(run_scenario(make(first + k)?, &mut stepper)?);
                        done.fetch_add(1, Ordering::Relaxed);
                    }
                    Ok(out)
                })
            })
            .collect();
        let mut last = 0;
        while handles.iter().any(|h| !h.is_finished()) {
            let d = done.load(Ordering::Relaxed);
            if d != last {
                progress(d);
                last = d;
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let d = done.load(Ordering::Relaxed);
        if d != last {
            progress(d);
        }
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(Error::input("a trial thread panicked")))
            })
            .collect()
    });
    let mut all = Vec::with_capacity(count as usize);
    for r in results {
        all.extend(r?);
    }
    Ok(all)
}

/// The statistics of a batch.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stats {
    /// Seeds run.
    pub runs: usize,
    /// Runs that arrived safely (no collision, no AUV contact): the successes.
    pub arrived: usize,
    /// Runs that arrived with collisions or AUV contacts on the way (not successes).
    pub arrived_unsafe: usize,
    /// Runs that stalled.
    pub stalled: usize,
    /// Runs that timed out.
    pub timeout: usize,
    /// Runs whose world has no route, even for the line.
    pub unreachable: usize,
    /// `arrived / runs`: safe arrivals only.
    pub success_rate: f64,
    /// Median ticks to arrive (arrived runs).
    pub ticks_median: u64,
    /// 95th percentile of ticks to arrive (arrived runs).
    pub ticks_p95: u64,
    /// Median ticks of the forming phase.
    pub form_ticks_median: u64,
    /// Mean over runs of the time-averaged mean tracking error, m.
    pub mean_tracking_error: f64,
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
    /// Runs in which two hulls overlapped (separation below 2·r_auv).
    pub runs_with_overlap: usize,
    /// AUV-ticks with two hulls overlapping, summed.
    pub auv_contacts: u64,
    /// Separation distribution over runs (per-run minimum, capped at the spacing): min, m.
    pub separation_min: f64,
    /// 5th percentile of the per-run minimum separation, m.
    pub separation_p5: f64,
    /// Median of the per-run minimum separation, m.
    pub separation_median: f64,
    /// How many runs ended with each reason kind, by kind.
    pub reasons: std::collections::BTreeMap<&'static str, usize>,
    /// The first [`LISTED`] runs that did not arrive: seed and outcome (`shoal scenario
    /// --random-world SEED` or `--seed SEED` replays one).
    pub not_arrived: Vec<(u64, &'static str)>,
}

/// Most runs `Stats::not_arrived` lists.
pub const LISTED: usize = 20;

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
        let mut sep: Vec<f64> = trials.iter().map(|t| t.min_separation).collect();
        let mut reasons = std::collections::BTreeMap::new();
        for t in trials {
            *reasons.entry(t.reason).or_insert(0) += 1;
        }
        let arrived = count(Outcome::Arrived);
        Stats {
            runs: trials.len(),
            arrived,
            arrived_unsafe: count(Outcome::ArrivedUnsafe),
            stalled: count(Outcome::Stalled),
            timeout: count(Outcome::Timeout),
            unreachable: count(Outcome::Unreachable),
            success_rate: arrived as f64 / trials.len().max(1) as f64,
            ticks_median: percentile_u(&mut ticks, 0.5),
            ticks_p95: percentile_u(&mut ticks, 0.95),
            form_ticks_median: percentile_u(
                &mut trials.iter().map(|t| t.form_ticks).collect::<Vec<_>>(),
                0.5,
            ),
            mean_tracking_error: trials.iter().map(|t| t.mean_error).sum::<f64>()
                / trials.len().max(1) as f64,
            collisions: trials.iter().map(|t| t.collisions).sum(),
            runs_with_collisions: trials.iter().filter(|t| t.collisions > 0).count(),
            clearance_min: percentile_f(&mut clear, 0.0),
            clearance_p5: percentile_f(&mut clear, 0.05),
            clearance_median: percentile_f(&mut clear, 0.5),
            clearance_max: percentile_f(&mut clear, 1.0),
            runs_with_overlap: trials.iter().filter(|t| t.overlap).count(),
            auv_contacts: trials.iter().map(|t| t.auv_contacts).sum(),
            separation_min: percentile_f(&mut sep, 0.0),
            separation_p5: percentile_f(&mut sep, 0.05),
            separation_median: percentile_f(&mut sep, 0.5),
            reasons,
            not_arrived: trials
                .iter()
                .filter(|t| t.outcome != Outcome::Arrived)
                .take(LISTED)
                .map(|t| (t.seed, t.outcome.name()))
                .collect(),
        }
    }

    /// Readable text.
    pub fn to_text(&self) -> String {
        format!(
            "runs {}: arrived {} ({:.1}%), arrived unsafely {}, stalled {}, timeout {}, unreachable {}\n\
             ticks to arrive: median {}, p95 {}; forming: median {} ticks\n\
             mean tracking error: {:.3} m\n\
             collisions: {} AUV-ticks in {} runs\n\
             min clearance (m): min {:.3}, p5 {:.3}, median {:.3}, max {:.3}\n\
             AUV contacts: {} AUV-ticks in {} runs; min separation (m): min {:.3}, p5 {:.3}, median {:.3}\n\
             ended by: {}\n{}",
            self.runs,
            self.arrived,
            100.0 * self.success_rate,
            self.arrived_unsafe,
            self.stalled,
            self.timeout,
            self.unreachable,
            self.ticks_median,
            self.ticks_p95,
            self.form_ticks_median,
            self.mean_tracking_error,
            self.collisions,
            self.runs_with_collisions,
            self.clearance_min,
            self.clearance_p5,
            self.clearance_median,
            self.clearance_max,
            self.auv_contacts,
            self.runs_with_overlap,
            self.separation_min,
            self.separation_p5,
            self.separation_median,
            self.reasons
                .iter()
                .map(|(k, n)| format!("{k} {n}"))
                .collect::<Vec<_>>()
                .join(", "),
            if self.not_arrived.is_empty() {
                String::new()
            } else {
                let more = self.runs - self.arrived - self.not_arrived.len();
                format!(
                    "not arrived (seed outcome): {}{}\n",
                    self.not_arrived
                        .iter()
                        .map(|(s, o)| format!("{s} {o}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    if more > 0 { format!(" and {more} more") } else { String::new() }
                )
            }
        )
    }
}
