//! The run's record: the scenario it started from and every edit with its tick. Determinism makes
//! this the whole run: replaying the edits at their ticks from the same scenario gives the same
//! world bit for bit. Three things replay it:
//!
//! - a shared link ([`Recording`], `{"scenario": …, "edits": [{"tick", "edit"}]}`): the page opens
//!   it and the run makes the drags again as it passes their ticks;
//! - the timeline: a scrub back and a play forward again makes the later edits again, until a new
//!   edit starts a branch (the edits not yet made again are dropped);
//! - the Compare mode (`compare.rs`): side B makes every edit of side A, tick for tick.
//!
//! Consecutive edits of one thing at one tick (a paused drag's many moves, a slider's values) keep
//! only the last. At most [`MAX_LOGGED`] are kept; past that the edits still work but are no longer
//! recorded, and a link carries the world as edited (as a reset restarts it) instead of the drags.

use super::Session;
use crate::error::{read_json, Error};
use crate::mission::Edit;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// Most edits a run records (and a recording may hold).
pub const MAX_LOGGED: usize = 20_000;

/// One recorded edit.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Logged {
    /// The tick it was made at (after that many ticks had run, before the next).
    pub tick: u64,
    /// What it changed.
    pub edit: Edit,
    /// Its number in this session, for a follower (the Compare mode's side B).
    #[serde(skip)]
    pub(super) serial: u64,
}

/// A run as a link or a file carries it: the scenario it starts from and its edits.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recording {
    /// The scenario at tick 0.
    pub scenario: Scenario,
    /// The edits in tick order.
    #[serde(deserialize_with = "logged")]
    pub edits: Vec<Logged>,
}

/// A recording's edits, read with their bound ([`MAX_LOGGED`]).
fn logged<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<Logged>, D::Error> {
    crate::bounded::at_most(d, MAX_LOGGED)
}

impl Recording {
    /// Reads a recording, or a plain scenario file (a recording with no edits).
    pub fn from_json(text: &str) -> Result<Recording, Error> {
        /// What a recording's text gives beside its edits (every other member skipped unread).
        #[derive(serde::Deserialize)]
        struct Given {
            #[serde(default)]
            edits: Option<serde::de::IgnoredAny>,
            #[serde(default)]
            scenario: Option<GivenScenario>,
        }
        #[derive(serde::Deserialize)]
        struct GivenScenario {
            #[serde(default)]
            params: Option<serde_json::Value>,
        }
        let given = serde_json::from_str::<Given>(text).ok();
        let Some(given) = given.filter(|g| g.edits.is_some()) else {
            return Ok(Recording {
                scenario: Scenario::from_json(text)?,
                edits: Vec::new(),
            });
        };
        let mut r: Recording = read_json(text, "recording")?;
        r.scenario
            .as_before(given.scenario.and_then(|s| s.params).as_ref());
        r.scenario.validate().map_err(|e| Error {
            field: Some(
                e.field
                    .map_or("scenario".into(), |f| format!("scenario.{f}")),
            ),
            message: e.message,
        })?;
        r.validate()?;
        Ok(r)
    }

    /// The edits are few enough and in tick order within the run's length.
    fn validate(&self) -> Result<(), Error> {
        if self.edits.len() > MAX_LOGGED {
            return Err(Error::field(
                "edits",
                format!("at most {MAX_LOGGED} edits, got {}", self.edits.len()),
            ));
        }
        let max = u64::from(self.scenario.params.max_ticks);
        let mut last = 0;
        for (k, e) in self.edits.iter().enumerate() {
            if e.tick < last || e.tick > max {
                return Err(Error::field(
                    format!("edits[{k}].tick"),
                    format!(
                        "must lie from the tick of the edit before ({last}) to max_ticks = {max}, got {}",
                        e.tick
                    ),
                ));
            }
            last = e.tick;
        }
        Ok(())
    }
}

/// The session's record of its run.
#[derive(Clone, Debug)]
pub(super) struct Record {
    origin: Scenario,
    log: Vec<Logged>,
    /// Edits made in the world so far (the rest wait for their ticks).
    cursor: usize,
    /// More edits came than [`MAX_LOGGED`]: the log is no longer the whole run.
    full: bool,
    /// The last serial given.
    serial: u64,
    /// Why a recorded edit could not be made again at its tick (it and the later ones went).
    refused: Option<String>,
    /// As a Compare mode's side B: the last of side A's serials made here (`compare.rs`).
    pub(super) follower_seen: u64,
}

impl Record {
    pub(super) fn starting(s: &Scenario) -> Record {
        Record {
            origin: s.clone(),
            log: Vec::new(),
            cursor: 0,
            full: false,
            serial: 0,
            refused: None,
            follower_seen: 0,
        }
    }

    /// A new run from `s` (serials go on rising, for a follower).
    fn restart(&mut self, s: &Scenario) {
        let serial = self.serial;
        *self = Record::starting(s);
        self.serial = serial;
    }

    /// An edit just made at `tick`: the edits not yet made again go (a branch), then it is kept
    /// (replacing the last one when that was of the same thing at the same tick).
    fn push(&mut self, tick: u64, edit: Edit) {
        self.log.truncate(self.cursor);
        self.serial += 1;
        let serial = self.serial;
        if let Some(last) = self.log.last_mut() {
            if last.tick == tick && edit.supersedes(&last.edit) {
                *last = Logged { tick, edit, serial };
                return;
            }
        }
        if self.log.len() >= MAX_LOGGED {
            self.full = true;
        } else {
            self.log.push(Logged { tick, edit, serial });
        }
        self.cursor = self.log.len();
    }

    /// The next recorded edit due at `tick` or before, not yet made.
    fn due(&self, tick: u64) -> Option<&Edit> {
        self.log
            .get(self.cursor)
            .filter(|l| l.tick <= tick)
            .map(|l| &l.edit)
    }

    /// The scenario the run started from.
    pub(super) fn origin(&self) -> &Scenario {
        &self.origin
    }

    /// Edits to make at their ticks (a recording opened, a Compare side following another's).
    pub(super) fn replay(&mut self, edits: impl IntoIterator<Item = (u64, Edit)>) {
        self.log = edits
            .into_iter()
            .map(|(tick, edit)| Logged {
                tick,
                edit,
                serial: 0,
            })
            .collect();
        self.cursor = 0;
    }

    /// The serial of the last edit recorded.
    pub(super) fn last_serial(&self) -> u64 {
        self.serial
    }

    /// The recorded edits (for the timeline's replay and a follower).
    pub(super) fn log(&self) -> &[Logged] {
        &self.log
    }
}

impl Session {
    /// Makes the recorded edits due now (after a tick, a scrub or opening a recording). One that is
    /// refused (a link's edit that no longer fits) goes with the ones after it; the reason is kept
    /// for [`Session::replay_refused`].
    pub(super) fn make_due_edits(&mut self) {
        while let Some(e) = self.record.due(self.world.tick()).cloned() {
            match self.world.apply(&e) {
                Ok(_) => {
                    self.record.cursor += 1;
                    self.fold_edits();
                }
                Err(err) => {
                    let t = self.record.log[self.record.cursor].tick;
                    self.record.refused = Some(format!(
                        "the recorded edit at tick {t} could not be made again ({err}): it and the later ones were dropped"
                    ));
                    self.record.log.truncate(self.record.cursor);
                }
            }
        }
    }

    /// After an edit was made: recorded at this tick.
    pub(super) fn record_edit(&mut self, e: Edit) {
        self.record.push(self.world.tick(), e);
    }

    /// After a restart from `s`: nothing recorded yet.
    pub(super) fn record_restart(&mut self, s: &Scenario) {
        self.record.restart(s);
    }

    /// After a scrub: the recorded edits up to `cursor` are made.
    pub(super) fn record_scrubbed(&mut self, cursor: usize) {
        self.record.cursor = cursor;
    }

    /// A session on a recording or a scenario file (the CLI runs a recording through this).
    pub fn open(text: &str) -> Result<Session, Error> {
        let r = Recording::from_json(text)?;
        let mut s = Session::new(r.scenario)?;
        s.record
            .replay(r.edits.into_iter().map(|l| (l.tick, l.edit)));
        s.make_due_edits();
        Ok(s)
    }

    /// Opens a recording or a scenario file (see [`Recording::from_json`]); on error the running
    /// scenario stays. The edits at tick 0 are made at once, the others as the run reaches them.
    pub fn load_json(&mut self, text: &str) -> Result<(), Error> {
        let r = Recording::from_json(text)?;
        self.restart(r.scenario)?;
        self.record
            .replay(r.edits.into_iter().map(|l| (l.tick, l.edit)));
        self.make_due_edits();
        Ok(())
    }

    /// What a link carries: the recording (the scenario at tick 0 and every edit) as compact JSON,
    /// or the scenario as edited when nothing was recorded or the record is full.
    pub fn link_json(&self) -> String {
        if self.record.log.is_empty() || self.record.full {
            return self.scenario_compact();
        }
        serde_json::to_string(&Recording {
            scenario: self.record.origin.clone(),
            edits: self.record.log.clone(),
        })
        .unwrap_or_default()
    }

    /// Edits recorded in this run (made, and waiting for their ticks).
    pub fn recorded_edits(&self) -> usize {
        self.record.log.len()
    }

    /// Why a recorded edit could not be made again, if one could not.
    pub fn replay_refused(&self) -> Option<&str> {
        self.record.refused.as_deref()
    }
}
