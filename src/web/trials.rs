//! Trials in the page (run in a Web Worker by `www/trials-worker.js`): a runner of one scenario's
//! seeds or of random worlds, one run at a time, each reported as the JSON line `shoal trials
//! --format jsonl` writes; and the statistics of the lines (`shard.rs`), as the CLI prints them,
//! with the results hash.

use super::js;
use crate::mission::Stepper;
use crate::scenario::Scenario;
use crate::shard::{
    header_line, identity, identity_of_worlds, merge, results_hash, trial_line, Header,
};
use crate::trials::{check_batch, run_scenario, title_of_seeds, title_of_worlds, Stats};
use wasm_bindgen::prelude::*;

/// Runs a batch's seeds one by one.
#[wasm_bindgen]
pub struct TrialRunner {
    /// The scenario whose seeds run (`None`: random worlds).
    scenario: Option<Scenario>,
    stepper: Stepper,
}

fn seed(text: &str) -> Result<u64, JsError> {
    text.trim().parse::<u64>().map_err(|_| {
        JsError::new(&format!(
            "trials.first: must be a whole number from 0 to {}, got {text:?}",
            u64::MAX
        ))
    })
}

#[wasm_bindgen]
impl TrialRunner {
    /// A runner of `json`'s seeds (a scenario or a recording: its scenario), or of random worlds
    /// when `worlds` (then `json` is not read).
    #[wasm_bindgen(constructor)]
    pub fn new(json: &str, worlds: bool) -> Result<TrialRunner, JsError> {
        let scenario = if worlds {
            None
        } else {
            Some(
                crate::session::Recording::from_json(json)
                    .map_err(js)?
                    .scenario,
            )
        };
        Ok(TrialRunner {
            scenario,
            stepper: Stepper::new(),
        })
    }

    /// The batch of `count` runs from seed `first` (text: every u64 seed is exact) as a shard
    /// file's header line (one shard of one). Refused when the batch is not one `trials` takes.
    pub fn header(&self, first: &str, count: f64) -> Result<String, JsError> {
        let first = seed(first)?;
        let count = if count.is_finite() && count >= 0.0 {
            count as u64
        } else {
            0
        };
        check_batch(first, count, "trials.first", "trials.count").map_err(js)?;
        let (title, identity) = match &self.scenario {
            Some(s) => (title_of_seeds(s, first, count), identity("seeds", s)),
            None => (
                title_of_worlds("random", first, count),
                identity_of_worlds("random", &crate::worlds::random_world(first), "none"),
            ),
        };
        Ok(header_line(&Header {
            title,
            first,
            count,
            shard: 1,
            of: 1,
            identity,
            check: None,
        }))
    }

    /// Runs seed `seed` (text) to its end: its JSON line.
    pub fn run(&mut self, seed_text: &str) -> Result<String, JsError> {
        let seed = seed(seed_text)?;
        let s = match &self.scenario {
            Some(s) => Scenario { seed, ..s.clone() },
            None => crate::worlds::random_world(seed),
        };
        let t = run_scenario(s, &mut self.stepper).map_err(js)?;
        Ok(trial_line(&t))
    }
}

/// The statistics of a batch's lines (a header line, then the runs): `{"text", "stats", "hash"}`,
/// `text` as `shoal trials` prints it, `hash` the results hash (16 hex digits). Refused, naming the
/// line, when the lines are not the whole batch.
#[wasm_bindgen(js_name = trialsSummary)]
pub fn trials_summary(jsonl: &str) -> Result<String, JsError> {
    let (_, trials) = merge(&[("trials".to_string(), jsonl.to_string())]).map_err(js)?;
    let stats = Stats::of(&trials);
    Ok(serde_json::json!({
        "text": stats.to_text(),
        "stats": stats,
        "hash": format!("{:016x}", results_hash(&trials)),
    })
    .to_string())
}
