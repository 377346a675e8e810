//! Trials beyond one machine: a batch of seeds (or random worlds) cut into N shards that run as
//! separate processes anywhere (a Slurm job array, a Kubernetes Indexed Job, `deploy/`), each
//! writing JSON lines (`shoal trials … --shard K/N --format jsonl`): a header naming the batch and
//! what defines it ([`identity`]), then one line per run with every number at full precision, each
//! line with its checksum. `shoal merge FILES…` reads the shards
//! back, checks that together they are the whole batch exactly once, and gives the statistics of
//! the unsharded run bit for bit (each run is independent and deterministic, and the statistics
//! are computed from the runs in seed order).
//!
//! Non-finite numbers (a clearance with no obstacle in the world, a separation with one AUV) are
//! written as `null` and read back as +∞, the only non-finite value these take.

use crate::error::{read_json, Error};
use crate::mission::{Outcome, Reason};
use crate::scenario::Scenario;
use crate::trials::{check_batch, Trial};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Most shards a batch is cut into.
pub const MAX_SHARDS: u64 = 100_000;

/// The K-th of N slices of a batch (1-based, as `--shard K/N` says).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, 1 to `n`.
    pub k: u64,
    /// How many slices.
    pub n: u64,
}

impl Shard {
    /// Reads `K/N` (1 ≤ K ≤ N ≤ [`MAX_SHARDS`]).
    pub fn parse(text: &str) -> Result<Shard, Error> {
        let bad = || {
            Error::field(
                "--shard",
                format!("expected K/N with 1 ≤ K ≤ N ≤ {MAX_SHARDS}, like 3/8, got {text:?}"),
            )
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n) = (
            k.trim().parse::<u64>().map_err(|_| bad())?,
            n.trim().parse::<u64>().map_err(|_| bad())?,
        );
        if k == 0 || k > n || n > MAX_SHARDS {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// This shard's runs of the batch `first..first + count`: `(first, count)` of its slice (the
    /// slices are contiguous and together cover the batch; a slice may be empty when N > count).
    pub fn slice(&self, first: u64, count: u64) -> (u64, u64) {
        let at = |k: u64| (u128::from(count) * u128::from(k) / u128::from(self.n)) as u64;
        let (a, b) = (at(self.k - 1), at(self.k));
        (first + a, b - a)
    }
}

/// A shard file's first line: the batch it belongs to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// The batch in words (the scenario, the seeds, the tracker …), as `trials` prints it.
    pub title: String,
    /// The batch's first seed (or world).
    pub first: u64,
    /// The batch's runs.
    pub count: u64,
    /// This shard, 1 to `of`.
    pub shard: u64,
    /// How many shards the batch was cut into.
    pub of: u64,
    /// What defines the batch, by name ([`identity`]): shards that differ in any of it are not
    /// one batch.
    pub identity: BTreeMap<String, String>,
    /// The line's checksum (an FNV-1a hash of the rest of the line), so an edited header is found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub check: Option<String>,
}

/// What defines a batch of runs of scenario `s` (`batch`: `"seeds"`, or the worlds' family with
/// `s` its first world), by name, for [`merge`] to compare: the scenario's name, tracker, shape,
/// N, vehicle and every parameter, a hash of the whole scenario (its seed left out for a batch of
/// seeds: each run has its own), and the engine's version.
pub fn identity(batch: &str, s: &Scenario) -> BTreeMap<String, String> {
    let mut whole = s.clone();
    if batch == "seeds" {
        whole.seed = 0;
    }
    let hash = fnv_hex(whole.to_json().as_bytes());
    let params = serde_json::to_string(&s.params).unwrap_or_default();
    [
        ("batch", batch.to_string()),
        ("scenario", s.name.clone()),
        ("scenario_hash", hash),
        ("tracker", s.tracker.name().to_string()),
        ("shape", s.shape.name().to_string()),
        ("agents", s.agents.to_string()),
        (
            "vehicle",
            serde_json::to_string(&s.vehicle).unwrap_or_default(),
        ),
        ("params", params),
        ("engine", env!("CARGO_PKG_VERSION").to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// What defines a batch of generated worlds of a `family` ([`identity`] of its first world) and
/// the overrides given for every world, in words (`"none"` when none): an override may leave the
/// first world as it was and change the others.
pub fn identity_of_worlds(
    family: &str,
    first: &Scenario,
    overrides: &str,
) -> BTreeMap<String, String> {
    let mut id = identity(&format!("{family} worlds"), first);
    id.insert("overrides".into(), overrides.to_string());
    id
}

/// FNV-1a (64 bits) of `bytes`, as 16 hex digits.
fn fnv_hex(bytes: &[u8]) -> String {
    let h = bytes.iter().fold(crate::mission::FNV_OFFSET, |h, b| {
        crate::mission::fnv(h, u64::from(*b))
    });
    format!("{h:016x}")
}

/// A JSON line with its checksum: `text` (an object, without `check`) with `"check"` added, the
/// FNV-1a hash of `text` itself.
fn checked(text: String) -> String {
    let check = fnv_hex(text.as_bytes());
    match text.strip_suffix('}') {
        Some(body) if body.len() > 1 => format!("{body},\"check\":\"{check}\"}}"),
        _ => text,
    }
}

/// `line` without its checksum when the checksum holds; refused, naming `at`, when it is missing or
/// does not (the line was edited, or written by another build).
fn unchecked(line: &str, at: &str) -> Result<String, Error> {
    let bad = |why: &str| Error::field(at.to_string(), why.to_string());
    let (body, rest) = line
        .trim_end()
        .rsplit_once(",\"check\":\"")
        .ok_or_else(|| {
            bad("has no checksum: a shard line is written by `shoal trials --format jsonl`")
        })?;
    let check = rest.strip_suffix("\"}").unwrap_or("");
    let body = format!("{body}}}");
    if fnv_hex(body.as_bytes()) != check {
        return Err(bad(
            "does not match its checksum: the line was edited after it was written",
        ));
    }
    Ok(body)
}

/// One run as a line.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    seed: u64,
    outcome: String,
    ticks: u64,
    collisions: u64,
    auv_contacts: u64,
    min_clearance: Option<f64>,
    max_final_error: Option<f64>,
    form_ticks: u64,
    mean_error: Option<f64>,
    min_separation: Option<f64>,
    overlap: bool,
    reason: String,
}

fn out(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn back(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::INFINITY)
}

/// The header as a JSON line, with its checksum.
pub fn header_line(h: &Header) -> String {
    checked(
        serde_json::to_string(&Header {
            check: None,
            ..h.clone()
        })
        .unwrap_or_default(),
    )
}

/// A run as a JSON line, with its checksum.
pub fn trial_line(t: &Trial) -> String {
    checked(plain_line(t))
}

/// A run as a JSON line, without a checksum (what the results hash reads).
fn plain_line(t: &Trial) -> String {
    serde_json::to_string(&Line {
        seed: t.seed,
        outcome: t.outcome.name().into(),
        ticks: t.ticks,
        collisions: t.collisions,
        auv_contacts: t.auv_contacts,
        min_clearance: out(t.min_clearance),
        max_final_error: out(t.max_final_error),
        form_ticks: t.form_ticks,
        mean_error: out(t.mean_error),
        min_separation: out(t.min_separation),
        overlap: t.overlap,
        reason: t.reason.into(),
    })
    .unwrap_or_default()
}

fn trial(l: Line, at: &str) -> Result<Trial, Error> {
    let outcome = Outcome::ALL
        .into_iter()
        .find(|o| o.name() == l.outcome)
        .ok_or_else(|| {
            Error::field(
                format!("{at}.outcome"),
                format!("unknown outcome {:?}", l.outcome),
            )
        })?;
    let reason = Reason::KINDS
        .into_iter()
        .find(|k| *k == l.reason)
        .ok_or_else(|| {
            Error::field(
                format!("{at}.reason"),
                format!("unknown reason {:?}", l.reason),
            )
        })?;
    Ok(Trial {
        seed: l.seed,
        outcome,
        ticks: l.ticks,
        collisions: l.collisions,
        auv_contacts: l.auv_contacts,
        min_clearance: back(l.min_clearance),
        max_final_error: back(l.max_final_error),
        form_ticks: l.form_ticks,
        mean_error: back(l.mean_error),
        min_separation: back(l.min_separation),
        overlap: l.overlap,
        reason,
    })
}

/// The results hash of a batch: FNV-1a (64 bits) over its runs' JSON lines, each with its newline,
/// in seed order (the page's Trials panel and `shoal trials` print it, so the two can be compared).
pub fn results_hash(trials: &[Trial]) -> u64 {
    let mut h = crate::mission::FNV_OFFSET;
    for t in trials {
        for b in plain_line(t).bytes().chain([b'\n']) {
            h = crate::mission::fnv(h, u64::from(b));
        }
    }
    h
}

/// `Ok` when header `h` is of the batch of the first file's header `b`; else what differs, in
/// words: the first part of the identity that does (the readable parts before the scenario's
/// hash, which differs with any of them), or the seeds, the runs or the shards.
fn same_batch(b: &Header, h: &Header) -> Result<(), String> {
    let mut parts: Vec<_> = b.identity.iter().collect();
    parts.sort_by_key(|(k, _)| *k == "scenario_hash");
    if let Some((k, v)) = (parts.into_iter()).find(|(k, v)| h.identity.get(*k) != Some(*v)) {
        let theirs = h.identity.get(k).map_or("nothing", String::as_str);
        return Err(format!(
            "is of another batch than the first file: its {k} is {theirs}, the first file's {v}"
        ));
    }
    if let Some(k) = h.identity.keys().find(|k| !b.identity.contains_key(*k)) {
        return Err(format!(
            "is of another batch than the first file: it has {k}, the first file has not"
        ));
    }
    if (&b.title, b.first, b.count, b.of) != (&h.title, h.first, h.count, h.of) {
        return Err(format!(
            "is of another batch ({:?}, {} runs from {} in {} shards) than the first file's ({:?}, {} from {} in {})",
            h.title, h.count, h.first, h.of, b.title, b.count, b.first, b.of
        ));
    }
    Ok(())
}

/// Reads shard files (`(name, text)`) back into the batch: its header (as shard 1 of it says) and
/// every run in seed order. Refused, naming the file and line, when a file is not a shard, a line
/// does not match its checksum, the files are of different batches (naming what differs), a
/// shard is missing or given twice, or a seed is missing, doubled or outside its shard.
pub fn merge(files: &[(String, String)]) -> Result<(Header, Vec<Trial>), Error> {
    let mut batch: Option<Header> = None;
    let mut seen = std::collections::BTreeMap::new();
    let mut runs = Vec::new();
    for (name, text) in files {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, first)) = lines.next() else {
            return Err(Error::field(
                name.clone(),
                "is empty: a shard file starts with its header line",
            ));
        };
        let h: Header = read_json(&unchecked(first, &format!("{name}:1"))?, "shard header")
            .map_err(|e| Error::field(format!("{name}:1"), e.to_string()))?;
        check_batch(h.first, h.count, "first", "count")
            .map_err(|e| Error::field(format!("{name}:1"), e.to_string()))?;
        if h.shard == 0 || h.shard > h.of || h.of > MAX_SHARDS {
            return Err(Error::field(
                format!("{name}:1"),
                format!("shard {} of {} is not a shard", h.shard, h.of),
            ));
        }
        match &batch {
            Some(b) => same_batch(b, &h).map_err(|e| Error::field(format!("{name}:1"), e))?,
            None => batch = Some(h.clone()),
        }
        if let Some(other) = seen.insert(h.shard, name.clone()) {
            return Err(Error::field(
                name.clone(),
                format!("shard {} is also in {other}", h.shard),
            ));
        }
        let (lo, n) = Shard {
            k: h.shard,
            n: h.of,
        }
        .slice(h.first, h.count);
        let mut got = 0u64;
        for (i, l) in lines {
            let at = format!("{name}:{}", i + 1);
            let line: Line = read_json(&unchecked(l, &at)?, "run")
                .map_err(|e| Error::field(at.clone(), e.to_string()))?;
            let t = trial(line, &at)?;
            if t.seed != lo + got {
                return Err(Error::field(
                    format!("{at}.seed"),
                    format!(
                        "expected seed {} (shard {} runs {n} from {lo}), got {}",
                        lo + got,
                        h.shard,
                        t.seed
                    ),
                ));
            }
            if got == n {
                return Err(Error::field(
                    at,
                    format!("shard {} has only {n} runs", h.shard),
                ));
            }
            runs.push(t);
            got += 1;
        }
        if got != n {
            return Err(Error::field(
                name.clone(),
                format!(
                    "shard {} is cut short: {got} of its {n} runs (from seed {lo})",
                    h.shard
                ),
            ));
        }
    }
    let Some(b) = batch else {
        return Err(Error::input("merge: no shard files given"));
    };
    if let Some(k) = (1..=b.of).find(|k| !seen.contains_key(k)) {
        return Err(Error::input(format!(
            "merge: shard {k} of {} is missing",
            b.of
        )));
    }
    runs.sort_by_key(|t| t.seed);
    Ok((b, runs))
}
