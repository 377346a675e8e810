//! What a command runs: a preset, a scenario file or a recording, with the overrides the
//! command line gives (seed, tracker, shape, N, vehicle, parameters), read and validated.

use crate::output;
use clap::Args;
use shoal::mission::World;
use shoal::scenario::{preset, Scenario, Tracker};
use shoal::{Error, Shape};

/// Which scenario a command runs, and what it overrides.
#[derive(Args, Clone)]
pub struct Pick {
    /// A built-in scenario (see `shoal presets`).
    #[arg(long, conflicts_with = "scenario")]
    pub preset: Option<String>,
    /// A scenario file (JSON, the format `shoal scenario` prints).
    #[arg(long)]
    pub scenario: Option<std::path::PathBuf>,
    /// Override the seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Override the tracker: pso, som or som-exclusive.
    #[arg(long)]
    pub tracker: Option<String>,
    /// Override the shape: rigid, triangle, line, wedge, diamond, square, echelon, ring.
    #[arg(long)]
    pub shape: Option<String>,
    /// Override the number of AUVs (the start box grows to hold them, 3·r_auv apart).
    #[arg(long)]
    pub agents: Option<usize>,
    /// Override a parameter, e.g. `--param w=0.7298 --param vortex=true` (repeatable; names as
    /// in the scenario file's `params`).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// Override the vehicle model: point-mass (the paper's) or unicycle (turn and acceleration
    /// limits).
    #[arg(long)]
    pub vehicle: Option<String>,
}

impl Pick {
    /// A recording (a run with its edits, the page's Export run or a link's JSON) given as
    /// `--scenario`, run to its end as recorded; `None` for a plain scenario file. A recording
    /// takes no override and no trace (it is the run as it was made).
    pub fn recording(&self, traced: bool, text: Option<&str>) -> Result<Option<World>, Error> {
        let (Some(path), Some(text)) = (&self.scenario, text) else {
            return Ok(None);
        };
        /// Whether a file has `edits` (every other member skipped unread).
        #[derive(serde::Deserialize)]
        struct HasEdits {
            #[serde(default)]
            edits: Option<serde::de::IgnoredAny>,
        }
        let is_recording = serde_json::from_str::<HasEdits>(text).is_ok_and(|h| h.edits.is_some());
        if !is_recording {
            return Ok(None);
        }
        let overridden = self.seed.is_some()
            || self.tracker.is_some()
            || self.shape.is_some()
            || self.agents.is_some()
            || self.vehicle.is_some()
            || !self.params.is_empty()
            || traced;
        if overridden {
            return Err(Error::field(
                "--scenario",
                format!("{} is a recording (a run with its edits): it runs as recorded, without overrides or --trace", path.display()),
            ));
        }
        let mut s = shoal::Session::open(text)
            .map_err(|e| Error::input(format!("{}: {e}", path.display())))?;
        while s.step(10_000) > 0 {}
        if let Some(why) = s.replay_refused() {
            eprintln!("shoal: {}: {why}", path.display());
        }
        Ok(Some(s.world().clone()))
    }

    /// The overrides given (tracker, shape, N, vehicle, parameters), in words; `none` when none.
    pub fn overrides(&self) -> String {
        let mut o: Vec<String> = [
            ("tracker", &self.tracker),
            ("shape", &self.shape),
            ("vehicle", &self.vehicle),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.as_ref().map(|v| format!("{k} {v}")))
        .collect();
        o.extend(self.agents.map(|n| format!("agents {n}")));
        o.extend(self.params.iter().map(|p| format!("param {p}")));
        if o.is_empty() {
            "none".into()
        } else {
            o.join(", ")
        }
    }

    /// The `--scenario` file's text, read once (a pipe can be read only once).
    pub fn text(&self) -> Result<Option<String>, Error> {
        self.scenario
            .as_deref()
            .map(output::read_scenario)
            .transpose()
    }

    pub fn load(&self) -> Result<Scenario, Error> {
        self.load_from(self.text()?.as_deref())
    }

    /// The scenario, from the `--scenario` file's `text` when there is one.
    pub fn load_from(&self, text: Option<&str>) -> Result<Scenario, Error> {
        let mut s = match (&self.preset, &self.scenario, text) {
            (_, Some(path), Some(text)) => Scenario::from_json(text)
                .map_err(|e| Error::input(format!("{}: {e}", path.display())))?,
            (Some(name), _, _) => preset(name)?,
            _ => preset("paper")?,
        };
        self.apply(&mut s)?;
        Ok(s)
    }

    /// The overrides (seed, tracker, shape, N, parameters) on a scenario, validated.
    pub fn apply(&self, s: &mut Scenario) -> Result<(), Error> {
        if let Some(seed) = self.seed {
            s.seed = seed;
        }
        if let Some(t) = &self.tracker {
            s.tracker = Tracker::from_name(t)?;
        }
        if let Some(name) = &self.shape {
            s.shape = Shape::from_name(name)?;
        }
        if let Some(n) = self.agents {
            // Random starts for N; the run grows the start box and the world when they do not
            // hold them, and its start event says so (`Scenario::fit`).
            s.agents = n;
            s.start.positions = None;
        }
        if let Some(v) = &self.vehicle {
            s.vehicle = shoal::vehicle::Vehicle::from_name(v)?;
            s.version = shoal::scenario::VERSION;
        }
        let changes = (self.params.iter())
            .map(|kv| {
                kv.split_once('=').ok_or_else(|| {
                    Error::field("--param", format!("expected NAME=VALUE, got {kv:?}"))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        if let Some((k, _)) = (changes.iter().enumerate())
            .find_map(|(i, (k, _))| changes[..i].iter().any(|(j, _)| j == k).then_some((k, i)))
        {
            return Err(Error::field("--param", format!("{k} is given twice")));
        }
        // All at once: the rules between parameters hold for the set, in any order.
        s.params = s.params.set_all(&changes)?;
        s.validate()
    }
}
