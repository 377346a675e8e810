//! Compare: two runs side by side, from the same seed and world, differing in one thing (a
//! [`Variant`]): the tracker, one parameter, or the guidance (the paper's against the robust one).
//! Side A is the playground's session; side B is a second session made from A's scenario with the
//! variant, stepped in lockstep by the page, and it follows A: every edit A records (`record.rs`)
//! B makes too at the same tick (but the variant's own setting, which stays B's), and it looks
//! through A's camera. Each side is an ordinary run, so each side's hash is the CLI's for its
//! setting (`shoal run --tracker som`, `--param w=0.9`, …).

use super::Session;
use crate::error::Error;
use crate::mission::Edit;
use crate::params::Params;
use crate::scenario::{Scenario, Tracker};

/// What side B changes.
#[derive(Clone, Debug, PartialEq)]
pub enum Variant {
    /// Another tracker.
    Tracker(Tracker),
    /// One parameter, by its name in the scenario file, with its value as typed.
    Param {
        /// The parameter's name.
        name: String,
        /// Its value on side B.
        value: String,
    },
    /// The other guidance: the paper's ([`Params::pure`]) when A's is robust, else the robust one
    /// ([`Params::robust`]).
    Guidance,
}

impl Variant {
    /// The kinds, as the page names them.
    pub const KINDS: [&'static str; 3] = ["tracker", "param", "guidance"];

    /// A variant from the page's two fields: `tracker` with a tracker's name, `param` with
    /// `name=value`, `guidance` (the value unused).
    pub fn parse(kind: &str, value: &str) -> Result<Variant, Error> {
        let value = value.trim();
        match kind {
            "tracker" => Tracker::from_name(value)
                .map(Variant::Tracker)
                .map_err(|e| Error::field("compare.value", e.message)),
            "param" => {
                let (name, v) = value.split_once('=').ok_or_else(|| {
                    Error::field(
                        "compare.value",
                        format!("expected name=value (like w=0.9), got {value:?}"),
                    )
                })?;
                let (name, v) = (name.trim(), v.trim());
                // Checked now, against the defaults, so a bad one is named before anything runs.
                Params::default()
                    .set(name, v)
                    .map_err(|e| Error::field("compare.value", e.to_string()))?;
                Ok(Variant::Param {
                    name: name.into(),
                    value: v.into(),
                })
            }
            "guidance" => Ok(Variant::Guidance),
            _ => Err(Error::field(
                "compare.kind",
                format!("must be one of {:?}, got {kind:?}", Variant::KINDS),
            )),
        }
    }

    /// Side B's parameters, given side A's.
    fn params(&self, a: &Params) -> Result<Params, Error> {
        match self {
            Variant::Tracker(_) => Ok(a.clone()),
            Variant::Param { name, value } => a.set(name, value),
            Variant::Guidance if a.is_pure() => Ok(a.clone().robust()),
            Variant::Guidance => Ok(a.clone().pure()),
        }
    }

    /// Side B's scenario, given side A's. Refused when B would be A (the same tracker, the same
    /// value).
    pub fn scenario(&self, a: &Scenario) -> Result<Scenario, Error> {
        let mut b = a.clone();
        if let Variant::Tracker(t) = self {
            b.tracker = *t;
        }
        b.params = self
            .params(&a.params)
            .map_err(|e| Error::field("compare.value", e.to_string()))?;
        if b == *a {
            return Err(Error::field(
                "compare.value",
                format!("side B would be side A: {}", self.describe(a)),
            ));
        }
        b.validate()
            .map_err(|e| Error::field("compare.value", format!("side B: {e}")))?;
        Ok(b)
    }

    /// What side A's edit is on side B: the same, but for the variant's own setting (which stays).
    pub fn adapt(&self, e: &Edit) -> Option<Edit> {
        match (self, e) {
            (Variant::Param { name, .. }, Edit::Param { name: n, .. }) if n == name => None,
            (Variant::Guidance, Edit::Param { name: n, .. })
                if Params::GUIDANCE.contains(&n.as_str()) =>
            {
                None
            }
            (_, Edit::Params { params }) => Some(Edit::Params {
                params: Box::new(self.params(params).unwrap_or_else(|_| (**params).clone())),
            }),
            _ => Some(e.clone()),
        }
    }

    /// Side B in words, given side A's scenario: `som`, `w = 0.9`, `the paper's guidance …`.
    pub fn describe(&self, a: &Scenario) -> String {
        match self {
            Variant::Tracker(t) => t.name().to_string(),
            Variant::Param { name, value } => format!("{name} = {value}"),
            Variant::Guidance => guidance(!a.params.is_pure()).into(),
        }
    }

    /// Side A in words, in the terms of the variant: `pso`, `w = 0.5`, `robust guidance …`.
    pub fn describe_a(&self, a: &Scenario) -> String {
        match self {
            Variant::Tracker(_) => a.tracker.name().to_string(),
            Variant::Param { name, .. } => {
                let v = serde_json::to_value(&a.params).ok();
                let v = v.as_ref().and_then(|p| p.get(name));
                format!("{name} = {}", v.map_or("?".into(), |x| x.to_string()))
            }
            Variant::Guidance => guidance(a.params.is_pure()).into(),
        }
    }
}

fn guidance(pure: bool) -> &'static str {
    if pure {
        "the paper's guidance (no route, no formation feedback, no trail)"
    } else {
        "robust guidance (route, formation feedback, trail)"
    }
}

impl Session {
    /// Side B of a comparison, at tick 0 in this session's view: the scenario this run started
    /// from with the variant, and this run's recorded edits (adapted) to make at their ticks. (The
    /// page builds it when side A starts again, so both start together.)
    pub fn compare_side(&self, v: &Variant) -> Result<Session, Error> {
        let mut b = Session::new(v.scenario(self.record.origin())?)?;
        b.record.replay(
            self.record
                .log()
                .iter()
                .filter_map(|l| v.adapt(&l.edit).map(|e| (l.tick, e))),
        );
        b.make_due_edits();
        b.width = self.width;
        b.height = self.height;
        b.overlays = self.overlays;
        b.camera = self.camera;
        b.record.follower_seen = self.record.last_serial();
        Ok(b)
    }

    /// Side B follows side A: makes A's edits recorded since the last call (adapted by the
    /// variant) and takes A's view. An edit B refuses (A's obstacle dragged onto one of B's AUVs)
    /// is skipped, and the first such refusal returned.
    pub fn follow(&mut self, a: &Session, v: &Variant) -> Result<(), Error> {
        self.width = a.width;
        self.height = a.height;
        self.overlays = a.overlays;
        self.camera = a.camera;
        let mut first = Ok(());
        // Serials rise along the log (a branch drops its tail, a new edit goes last), so the
        // new ones are its tail.
        let seen = self.record.follower_seen;
        let log = a.record.log();
        let new: Vec<Edit> = log[log.partition_point(|l| l.serial <= seen)..]
            .iter()
            .filter_map(|l| v.adapt(&l.edit))
            .collect();
        self.record.follower_seen = a.record.last_serial();
        for e in new {
            if let Err(err) = self.edit(e) {
                if first.is_ok() {
                    first = Err(Error::field(
                        "compare",
                        format!("side B could not follow: {err}"),
                    ));
                }
            }
        }
        first
    }
}
