//! Scenario files: everything a run needs (obstacles, start, goal, shape, N, tracker, parameters,
//! seed) as one versioned JSON value, with validation, and the built-in presets.
//!
//! The format is [`Scenario`] as serde writes it; `shoal scenario --preset paper` prints an example.
//! Unknown fields are refused (a typo must not pass silently); omitted parameters take their
//! defaults. Floats are parsed with `float_roundtrip`, so a scenario written and read back is the
//! same bits and gives the same run.

use crate::current::Current;
use crate::error::{check_count, check_range, num, Error};
use crate::formation::Shape;
use crate::geometry::Planar;
use crate::geometry::{Bounds, Vec2};
use crate::motion::Motion;
use crate::obstacle::{Obstacle, Prepared, MAX_COORD};
use crate::params::Params;
use crate::vehicle::{Failure, Vehicle};
use serde::{Deserialize, Serialize};

mod fit;
mod presets;
pub use presets::{bench_scenario, preset, PRESETS};

/// The scenario format version this build writes. It reads versions 1 and 2: version 2 adds the
/// moving world (`current`, `motions`, `failures`, `vehicle`); a version-1 file runs as it always did.
pub const VERSION: u32 = 2;
/// Most AUVs in one run (the shapes are designed for 1..=64; beyond that they scale by the same
/// rules, for benchmarks and stress runs).
pub const MAX_AGENTS: usize = 16_384;
/// Most AUVs for the optimal (Hungarian, O(N³)) assignment.
pub const MAX_OPTIMAL_AGENTS: usize = 512;
/// The largest scenario or recording file read, bytes (16 MiB): about three times the largest
/// scenario the limits allow (256 polygons of 256 vertices and 16,384 given starts,
/// pretty-printed, about 6 MB), so a file is refused by its size before it is parsed, and what
/// parsing one can take stays bounded.
pub const MAX_FILE_BYTES: u64 = 16 << 20;
/// Most obstacles in one scenario.
pub const MAX_OBSTACLES: usize = 256;
/// Most failures in one run (each failed AUV becomes an obstacle: the same bound).
pub const MAX_FAILURES: usize = MAX_OBSTACLES;

/// Which formation tracker drives the AUVs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Tracker {
    /// The improved PSO (the paper's choice).
    #[default]
    Pso,
    /// The SOM baseline, winners not exclusive (the paper's Fig. 4 failure).
    Som,
    /// The SOM baseline with exclusive winners (the fixed version).
    SomExclusive,
}

impl Tracker {
    /// The tracker by its CLI name.
    pub fn from_name(s: &str) -> Result<Tracker, Error> {
        match s {
            "pso" => Ok(Tracker::Pso),
            "som" => Ok(Tracker::Som),
            "som-exclusive" => Ok(Tracker::SomExclusive),
            _ => Err(Error::field(
                "tracker",
                format!("unknown tracker {s:?}; expected pso, som or som-exclusive"),
            )),
        }
    }

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Tracker::Pso => "pso",
            Tracker::Som => "som",
            Tracker::SomExclusive => "som-exclusive",
        }
    }
}

/// Where the run starts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// The leader key point's start, m.
    pub leader: Vec2,
    /// Initial formation heading, rad; omitted: towards the goal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading: Option<f64>,
    /// Centre of the box the AUVs start in at random, m.
    pub area_center: Vec2,
    /// Half width and half height of that box, m.
    pub area_half: Vec2,
    /// Explicit start positions, one per AUV, instead of random ones.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::bounded::positions"
    )]
    pub positions: Option<Vec<Vec2>>,
}

/// The side of the square each AUV has to itself in a start box that [`Scenario::fit`]
/// grows, in AUV radii (3: a 12 × 12 m box holds 64 AUVs of the paper's 0.5 m).
pub const START_CELL_RADII: f64 = 3.0;

/// A whole run, as a file holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Format version; must be [`VERSION`].
    pub version: u32,
    /// A short name.
    #[serde(default)]
    pub name: String,
    /// What the scenario shows.
    #[serde(default)]
    pub description: String,
    /// The seed of the run's generator (random starts and the PSO's r1, r2).
    #[serde(default)]
    pub seed: u64,
    /// Number of AUVs, N.
    pub agents: usize,
    /// The formation shape (restored after the line).
    #[serde(default)]
    pub shape: Shape,
    /// The tracker.
    #[serde(default)]
    pub tracker: Tracker,
    /// The start.
    pub start: Start,
    /// The goal of the leader key point, m.
    pub goal: Vec2,
    /// The obstacles.
    #[serde(default, deserialize_with = "crate::bounded::obstacles")]
    pub obstacles: Vec<Obstacle>,
    /// The world rectangle (drawing, and where obstacles and the goal may be placed).
    pub bounds: Bounds,
    /// The world as drawn, when it grew to hold the AUVs ([`Scenario::fit`]): the edge its
    /// obstacles were drawn against, so a wall drawn from edge to edge still closes the way (the
    /// route's check asks for a way within it too).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drawn: Option<Bounds>,
    /// Every parameter; omitted ones take their defaults.
    #[serde(default)]
    pub params: Params,
    /// The water's current (version 2; absent: still water).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current: Option<Current>,
    /// Obstacles that move (version 2), each naming its index in `obstacles`.
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        deserialize_with = "crate::bounded::per_obstacle"
    )]
    pub motions: Vec<Motion>,
    /// AUVs that fail, and when (version 2).
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        deserialize_with = "crate::bounded::per_obstacle"
    )]
    pub failures: Vec<Failure>,
    /// The vehicle model (version 2; absent: the paper's point mass).
    #[serde(default, skip_serializing_if = "Vehicle::is_point_mass")]
    pub vehicle: Vehicle,
}

fn check_point(field: &str, p: Vec2) -> Result<(), Error> {
    check_range(&format!("{field}[0]"), p.x, -MAX_COORD, MAX_COORD, "m")?;
    check_range(&format!("{field}[1]"), p.y, -MAX_COORD, MAX_COORD, "m")
}

impl Scenario {
    /// Parses and validates a scenario file. The message says where the JSON is wrong, or which field
    /// is out of range.
    ///
    /// A file written before a parameter existed runs as it ran then: the guidance added since
    /// (separation, route, formation feedback) is off when its switch is absent from the file
    /// ([`Params::as_before`]), so an old share link reopens the same run.
    pub fn from_json(text: &str) -> Result<Scenario, Error> {
        let mut s: Scenario = crate::error::read_json(text, "scenario").map_err(in_range)?;
        s.as_before(given_params(text).as_ref());
        s.validate()?;
        Ok(s)
    }

    /// Switches off the guidance a file's `params` (`given`) did not set, as its day ran without
    /// it ([`Params::as_before`]).
    pub fn as_before(&mut self, given: Option<&serde_json::Value>) {
        let given = given.and_then(|p| p.as_object());
        self.params
            .as_before(|name| given.is_some_and(|p| p.contains_key(name)));
    }

    /// `n` AUVs from random starts in the start box, the box and the world grown to hold them
    /// ([`Scenario::fit`]): set the shape first.
    pub fn set_agents(&mut self, n: usize) {
        self.agents = n;
        self.start.positions = None;
        self.fit();
    }

    /// The spacing of this scenario's key points ([`Shape::pitch`]): the paper's `spacing` while
    /// the shape is its outline, the fill's `2·r_auv + g_f` past it. Every shape the formation takes
    /// keeps it.
    pub fn pitch(&self) -> f64 {
        let p = &self.params;
        (self.shape).pitch(self.agents, p.spacing, p.fill_spacing())
    }

    /// The formation heading at the start: `start.heading`, or towards the goal (+x when the goal is
    /// the start).
    pub fn initial_heading(&self) -> f64 {
        let to_goal = self.goal - self.start.leader;
        self.start.heading.unwrap_or(if to_goal.length() > 0.0 {
            to_goal.heading()
        } else {
            0.0
        })
    }

    /// The scenario as pretty JSON (the CLI's and the page's format).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every field and the rules between them.
    pub fn validate(&self) -> Result<(), Error> {
        if !(1..=VERSION).contains(&self.version) {
            return Err(Error::field(
                "version",
                format!("must be 1 or {VERSION}, got {}", self.version),
            ));
        }
        check_count("agents", self.agents as u64, 1, MAX_AGENTS as u64)?;
        self.params.validate()?;
        self.shape.validate()?;
        self.params.check_agents(self.agents)?;
        self.check_custom_shape()?;
        let b = &self.bounds;
        check_point("bounds.min", b.min)?;
        check_point("bounds.max", b.max)?;
        if !(b.max.x > b.min.x && b.max.y > b.min.y) {
            return Err(Error::field(
                "bounds",
                "max must be above and to the right of min",
            ));
        }
        if let Some(d) = &self.drawn {
            check_point("drawn.min", d.min)?;
            check_point("drawn.max", d.max)?;
            if !(d.max.x > d.min.x && d.max.y > d.min.y)
                || b.min.min(d.min) != b.min
                || b.max.max(d.max) != b.max
            {
                return Err(Error::field(
                    "drawn",
                    "must be a rectangle inside bounds (the world as drawn, before it grew)",
                ));
            }
        }
        check_point("goal", self.goal)?;
        check_point("start.leader", self.start.leader)?;
        check_point("start.area_center", self.start.area_center)?;
        check_range("start.area_half[0]", self.start.area_half.x, 0.0, 1e5, "m")?;
        check_range("start.area_half[1]", self.start.area_half.y, 0.0, 1e5, "m")?;
        if let Some(h) = self.start.heading {
            check_range("start.heading", h, -1e3, 1e3, "rad")?;
        }
        if let Some(ps) = &self.start.positions {
            if ps.len() != self.agents {
                return Err(Error::field(
                    "start.positions",
                    format!(
                        "must have one position per AUV ({}), got {}",
                        self.agents,
                        ps.len()
                    ),
                ));
            }
            for (i, p) in ps.iter().enumerate() {
                check_point(&format!("start.positions[{i}]"), *p)?;
            }
        }
        if self.obstacles.len() > MAX_OBSTACLES {
            return Err(Error::field(
                "obstacles",
                format!(
                    "at most {MAX_OBSTACLES} obstacles, got {}",
                    self.obstacles.len()
                ),
            ));
        }
        for (field, p) in [
            ("goal", self.goal),
            ("start.leader", self.start.leader),
            ("start.area_center", self.start.area_center),
        ] {
            inside(field, p, b)?;
        }
        for (i, p) in self.start.positions.iter().flatten().enumerate() {
            inside(&format!("start.positions[{i}]"), *p, b)?;
        }
        let mut prepared = Vec::with_capacity(self.obstacles.len());
        for (j, o) in self.obstacles.iter().enumerate() {
            let path = format!("obstacles[{j}]");
            o.validate(&path)?;
            let prep = Prepared::new(o);
            if prep.distance(self.goal) < self.params.auv_radius {
                return Err(Error::field(
                    path,
                    format!(
                        "covers the goal ({}, {}): the goal must be at least r_auv = {} m outside every obstacle",
                        self.goal.x, self.goal.y, self.params.auv_radius
                    ),
                ));
            }
            if prep.distance(self.start.leader) < self.params.auv_radius {
                return Err(Error::field(
                    path,
                    format!(
                        "covers the leader's start ({}, {}): it must be at least r_auv = {} m outside every obstacle",
                        self.start.leader.x, self.start.leader.y, self.params.auv_radius
                    ),
                ));
            }
            prepared.push(prep);
        }
        self.check_starts(&prepared)?;
        self.check_moving_world()
    }

    /// The version-2 fields: each by name and range, and none in a version-1 file.
    fn check_moving_world(&self) -> Result<(), Error> {
        let used = [
            ("current", self.current.is_some()),
            ("motions", !self.motions.is_empty()),
            ("failures", !self.failures.is_empty()),
            ("vehicle", !self.vehicle.is_point_mass()),
        ];
        if let Some((field, _)) = used.iter().find(|u| u.1) {
            if self.version < 2 {
                return Err(Error::field(
                    *field,
                    "is a version-2 field: set \"version\": 2 to use it",
                ));
            }
            if self.tracker != Tracker::Pso && *field != "motions" {
                return Err(Error::field(
                    *field,
                    format!(
                        "needs the pso tracker (the SOM baseline moves AUVs by learning, without commands to drift, limit or stop), got {}",
                        self.tracker.name()
                    ),
                ));
            }
        }
        if let Some(c) = &self.current {
            c.validate()?;
        }
        self.vehicle.validate()?;
        for (k, m) in self.motions.iter().enumerate() {
            let field = format!("motions[{k}]");
            let Some(o) = self.obstacles.get(m.obstacle) else {
                return Err(Error::field(
                    format!("{field}.obstacle"),
                    format!(
                        "no obstacle {}: there are {}",
                        m.obstacle,
                        self.obstacles.len()
                    ),
                ));
            };
            if self.motions[..k].iter().any(|n| n.obstacle == m.obstacle) {
                return Err(Error::field(
                    format!("{field}.obstacle"),
                    format!("obstacle {} already has a motion", m.obstacle),
                ));
            }
            m.path
                .validate(&format!("{field}.path"), o.center(), &self.bounds)?;
        }
        if self.failures.len() > MAX_FAILURES {
            return Err(Error::field(
                "failures",
                format!(
                    "at most {MAX_FAILURES} failures, got {}",
                    self.failures.len()
                ),
            ));
        }
        if self.failures.len() >= self.agents {
            return Err(Error::field(
                "failures",
                format!(
                    "at most N − 1 = {} failures (one AUV must be left), got {}",
                    self.agents - 1,
                    self.failures.len()
                ),
            ));
        }
        for (k, f) in self.failures.iter().enumerate() {
            let field = format!("failures[{k}]");
            check_count(
                &format!("{field}.auv"),
                f.auv as u64,
                0,
                self.agents as u64 - 1,
            )?;
            check_count(
                &format!("{field}.step"),
                f.step,
                1,
                self.params.max_ticks as u64,
            )?;
            if self.failures[..k].iter().any(|g| g.auv == f.auv) {
                return Err(Error::field(
                    format!("{field}.auv"),
                    format!("AUV {} already fails", f.auv),
                ));
            }
        }
        Ok(())
    }

    /// Custom key points (as many as there are AUVs, extended past the given ones by the lattice
    /// rule) no nearer each other than the guard keeps two hulls: two AUVs could not both settle
    /// on them, and the formation would never form.
    fn check_custom_shape(&self) -> Result<(), Error> {
        if !matches!(self.shape, Shape::Custom(_)) {
            return Ok(());
        }
        let p = &self.params;
        let mut offsets = Vec::new();
        self.shape
            .offsets_into(self.agents, self.pitch(), &mut offsets);
        let apart = 2.0 * p.auv_radius + p.sep_min_gap;
        overlapping(&offsets, apart).map_or(Ok(()), |(i, j, d)| {
            Err(Error::field(
                "shape.custom",
                format!(
                    "key points [{i}] and [{j}] are {} m apart: they must be at least 2·r_auv + sep_min_gap = {} m apart, or two AUVs cannot both settle on them",
                    num(d),
                    num(apart)
                ),
            ))
        })
    }

    /// The AUVs' starts: explicit ones outside every obstacle (by `r_auv`), or a start box with
    /// room. The box is sampled on a 17 × 17 grid: when no sample is `2·r_auv` clear of every
    /// obstacle (the random starts' own test) the box is refused, naming the obstacle over its
    /// centre, instead of 64 vain tries per AUV.
    fn check_starts(&self, prepared: &[Prepared]) -> Result<(), Error> {
        let r = self.params.auv_radius;
        let covering = |q: Vec2, by: f64| prepared.iter().position(|o| !o.clear_by(q, by));
        if let Some(ps) = &self.start.positions {
            for (i, p) in ps.iter().enumerate() {
                if let Some(j) = covering(*p, r) {
                    return Err(Error::field(
                        format!("obstacles[{j}]"),
                        format!(
                            "covers start.positions[{i}] ({}, {}): every start must be at least r_auv = {} m outside every obstacle",
                            num(p.x), num(p.y), num(r)
                        ),
                    ));
                }
            }
            return overlapping(ps, 2.0 * r).map_or(Ok(()), |(i, j, d)| {
                Err(Error::field(
                    "start.positions",
                    format!(
                        "[{i}] and [{j}] are {} m apart: their hulls (r_auv = {} m) overlap; starts must be at least 2·r_auv = {} m apart",
                        num(d), num(r), num(2.0 * r)
                    ),
                ))
            });
        }
        let (c, h) = (self.start.area_center, self.start.area_half);
        const K: usize = 17;
        let room = (0..K * K).any(|k| {
            let f = |i: usize| 2.0 * i as f64 / (K - 1) as f64 - 1.0;
            covering(c + Vec2::new(f(k % K) * h.x, f(k / K) * h.y), 2.0 * r).is_none()
        });
        if room {
            return Ok(());
        }
        let over = covering(c, 2.0 * r).map_or(String::new(), |j| {
            format!(" (obstacles[{j}] covers its centre)")
        });
        Err(Error::field(
            "start.area_center",
            format!(
                "the start box around ({}, {}), half size {} × {} m, has no room: no point of it is 2·r_auv = {} m clear of the obstacles{over}",
                num(c.x), num(c.y), num(h.x), num(h.y), num(2.0 * r)
            ),
        ))
    }
}

/// The `params` a scenario file gives, as written (every other member skipped unread): which
/// parameters it sets ([`Scenario::as_before`]).
fn given_params(text: &str) -> Option<serde_json::Value> {
    #[derive(Deserialize)]
    struct Given {
        #[serde(default)]
        params: Option<serde_json::Value>,
    }
    serde_json::from_str::<Given>(text).ok()?.params
}

/// A type error of a whole-number field with a range of its own, in the words of that range (a
/// negative N is refused as outside 1 to [`MAX_AGENTS`], not as below 0).
fn in_range(mut e: Error) -> Error {
    let range = match e.field.as_deref() {
        Some("agents") => format!("a whole number in [1, {MAX_AGENTS}]"),
        Some("version") => format!("1 or {VERSION}"),
        _ => return e,
    };
    if let Some(rest) = e.message.strip_prefix("must be a whole number, 0 or more") {
        e.message = format!("must be {range}{rest}");
    }
    e
}

/// `Ok` when `p` lies inside the world's rectangle.
fn inside(field: &str, p: Vec2, b: &Bounds) -> Result<(), Error> {
    if b.contains(p) {
        return Ok(());
    }
    Err(Error::field(
        field,
        format!(
            "({}, {}) lies outside the world, [{}, {}] × [{}, {}] m (bounds): it must lie inside",
            num(p.x),
            num(p.y),
            num(b.min.x),
            num(b.max.x),
            num(b.min.y),
            num(b.max.y)
        ),
    ))
}

/// A pair of `points` nearer each other than `apart` (the lower index first), with their distance:
/// a sweep along x, so thousands of points cost a sort, not every pair.
pub(crate) fn overlapping(points: &[Vec2], apart: f64) -> Option<(usize, usize, f64)> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x).then(a.cmp(&b)));
    for (n, &a) in order.iter().enumerate() {
        for &b in order[n + 1..]
            .iter()
            .take_while(|&&b| points[b].x - points[a].x < apart)
        {
            let d = points[a].distance(points[b]);
            if d < apart {
                return Some((a.min(b), a.max(b), d));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_round_trips() {
        for (name, _) in PRESETS {
            let s = preset(name).unwrap();
            s.validate().unwrap();
            let back = Scenario::from_json(&s.to_json()).unwrap();
            assert_eq!(back, s, "{name}");
        }
    }

    #[test]
    fn unknown_fields_are_refused_with_their_name() {
        let mut v: serde_json::Value =
            serde_json::from_str(&preset("paper").unwrap().to_json()).unwrap();
        v["params"]["v_maxx"] = serde_json::json!(1.0);
        let e = Scenario::from_json(&v.to_string()).unwrap_err().to_string();
        assert!(e.contains("v_maxx"), "{e}");
        let mut v: serde_json::Value =
            serde_json::from_str(&preset("paper").unwrap().to_json()).unwrap();
        v["obstacles"][0]["radiuss"] = serde_json::json!(1.0);
        let e = Scenario::from_json(&v.to_string()).unwrap_err().to_string();
        assert!(e.contains("radiuss"), "{e}");
    }

    #[test]
    fn negative_radius_names_the_obstacle_field() {
        let mut s = preset("paper").unwrap();
        s.obstacles.push(Obstacle::Circle {
            center: Vec2::new(30.0, 50.0),
            radius: -1.0,
        });
        let e = s.validate().unwrap_err();
        assert_eq!(e.field.as_deref(), Some("obstacles[2].radius"));
    }
}
