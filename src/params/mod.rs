//! Every tunable number of the method, as data with documented defaults and validated ranges.
//!
//! Units: metres, and ticks (one PSO iteration and one key-point update, formula 4). The defaults were
//! chosen by measurement (`shoal trials` over 1,000 seeds of the `paper` preset; the table is in the
//! guide, docs/GUIDE.md). Each field says which formula it belongs to. What each may take, its symbol and words live
//! in one place, [`TABLE`]: validation, `--param`, the page's controls and the property tests all read
//! it.

mod rules;
mod table;

pub use table::{info, Info, Kind, TABLE};

use crate::error::{check_count, check_range, Error};
use serde::{Deserialize, Serialize};

/// How AUVs are matched to key points when the virtual formation changes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Assignment {
    /// The paper: AUV i tracks slot i. On a change to the line, the leader keeps slot 0 and the
    /// followers are ordered by how far back their previous slot was (docs/METHOD.md §2).
    #[default]
    Fixed,
    /// The one-to-one assignment that minimises the sum of squared distances (Hungarian method),
    /// the leader staying on slot 0.
    Optimal,
}

/// All parameters of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    // --- Vehicles (§1.1)
    /// Safety radius of an AUV, `r_auv`, m. A collision is an obstacle clearance below it.
    pub auv_radius: f64,
    /// Largest displacement of an AUV in one tick, `v_max`, m/tick. At least 1.5 × `step_len`.
    pub v_max: f64,

    // --- Virtual formation (§1.2, formula 4)
    /// Distance between neighbouring key points, m. Every shape is built from it.
    pub spacing: f64,
    /// Hull gap between neighbouring key points of a filled shape (one past its outline's size),
    /// `g_f`, m: those key points are `2·r_auv + g_f` apart, the fill's spacing.
    pub fill_gap: f64,
    /// Distance the leader key point advances per tick, `step` of formula (4), m/tick.
    pub step_len: f64,
    /// Low-pass gain `a` of the formation heading: `psi += a·wrap(new − psi)`.
    pub heading_gain: f64,
    /// Ticks of the smooth morph between shapes; 0 switches at once (the paper).
    pub morph_ticks: u32,
    /// How AUVs are matched to key points on a shape change.
    pub assignment: Assignment,
    /// Put line followers on the leader key point's past path (at arc length k·spacing) instead of
    /// at fixed offsets in the heading frame, so the line does not cut corners.
    pub trail: bool,

    // --- Improved PSO (§1.3)
    /// Inertia weight `w`.
    pub w: f64,
    /// When set, `w` falls linearly from `w` to this value over `w_decay_ticks` of each phase.
    pub w_final: Option<f64>,
    /// Length of the linear decrease of `w`, ticks.
    pub w_decay_ticks: u32,
    /// Cognitive gain `c1` (pull towards the AUV's own best, `pbest`).
    pub c1: f64,
    /// Social gain `c2` (pull towards the AUV's key point, which replaces the global best).
    pub c2: f64,
    /// Convergence threshold as a fraction of `spacing`: converged when every AUV is within
    /// `eps = eps_ratio·spacing` of its key point…
    pub eps_ratio: f64,
    /// …for this many consecutive ticks (`K`).
    pub converge_ticks: u32,

    // --- Artificial potential field (§1.4, formulas 1–3)
    /// Attractive gain `xi` (ξ) of formula (2).
    pub xi: f64,
    /// Distance `d*` beyond which the attraction stops growing (bounded pull), m.
    pub d_star: f64,
    /// Repulsive gain `eta` (η) of formula (3).
    pub eta: f64,
    /// The obstacle-effect distance `Q*` of formula (3) and Algorithm 2, m.
    pub influence_distance: f64,
    /// Smallest distance used in the repulsion, so the force stays finite, m.
    pub d_min: f64,
    /// Gain of the repulsion every AUV feels (added to its PSO velocity), `k_rep`.
    pub k_rep: f64,
    /// Gain of the separation between AUVs, `k_sep` (0: off; ours, `separation.rs`).
    pub k_sep: f64,
    /// Hull gap below which AUVs push each other apart, `R_sep`, m. Must be below
    /// `spacing − 2·r_auv`, so a formed shape feels no separation.
    pub sep_range: f64,
    /// Smallest hull gap: the separation's clamp, and the gap the pair guard keeps, `e_min`, m.
    pub sep_min_gap: f64,
    /// The no-penetration guard on AUV pairs: a step that would bring two hulls closer than
    /// `sep_min_gap` (and closer than they were) is shortened.
    pub separation_guard: bool,
    /// With a current (`current.rs`): the tracker subtracts the water's flow at each AUV from its
    /// command, so the step over ground is the one it wants (within `v_max` through the water).
    /// Off: the command ignores the current and the PSO's feedback alone fights the drift.
    pub current_aware: bool,
    /// Ge & Cui's goal-aware repulsion: `U_rep · (rho/d*)^n` (ours: normalised by `d*`).
    pub ge_cui: bool,
    /// The exponent `n` of the goal-aware repulsion.
    pub ge_cui_n: f64,
    /// Add a rotational (vortex) term to the repulsion, its sense fixed on entering each obstacle's
    /// influence.
    pub vortex: bool,
    /// Gain of the vortex term relative to the repulsion.
    pub vortex_gain: f64,
    /// On a stall, try a virtual sub-goal to escape before giving up.
    pub escape: bool,
    /// Ticks over which the leader's goal distance must shrink, or the run is stalled.
    pub stall_window: u32,
    /// How much the goal distance must shrink over `stall_window`, m.
    pub stall_progress: f64,
    /// Sub-goal escapes (or routes) tried before the run ends `stalled`.
    pub max_escapes: u32,
    /// A route when the field fails (`route.rs`): on a stall or an oscillation the leader follows a
    /// route planned for the line, an AUV left behind follows one of its own, and a world with no
    /// route for the line ends `unreachable`. Off: the paper's pure APF (with `escape` as the only
    /// way out).
    pub route: bool,
    /// Margin a route keeps beyond the hull, m: the line needs `r_auv + route_margin` each side.
    pub route_margin: f64,
    /// Formation feedback: the leader key point waits while an AUV's tracking error exceeds this,
    /// m (0: never waits).
    pub wait_bound: f64,

    // --- Mission (§1.5, Algorithm 2)
    /// The leader must be farther than `Q* + hysteresis` from every obstacle to restore, m.
    pub hysteresis: f64,
    /// Collapse to the line only where the corridor ahead is narrower than the rigid formation.
    pub width_aware: bool,
    /// Margin added to the formation's width by the width-aware switch, m.
    pub width_margin: f64,
    /// The leader key point is at the goal within this distance, m.
    pub goal_tolerance: f64,
    /// A run that has not arrived by this tick ends as `timeout`.
    pub max_ticks: u32,

    // --- SOM baseline (§1.6)
    /// SOM learning rate `beta`.
    pub som_beta: f64,
    /// SOM neighbourhood radius `r` around the winner, m.
    pub som_radius: f64,
    /// Ticks over which the SOM neighbourhood radius shrinks linearly to zero, from each phase's start
    /// (the usual Kohonen schedule; without it neighbours drag each other for ever).
    pub som_shrink_ticks: u32,
    /// SOM neighbourhood width `G`, m: `h = exp(−d / ((1 − alpha)·G))`.
    pub som_gain: f64,
    /// SOM neighbourhood shrink `alpha` in [0, 1).
    pub som_alpha: f64,
    /// A SOM neuron within this distance of its input snaps onto it, m.
    pub som_snap: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            auv_radius: 0.5,
            v_max: 0.25,
            spacing: 4.0,
            fill_gap: 1.0,
            step_len: 0.1,
            heading_gain: 0.3,
            morph_ticks: 0,
            assignment: Assignment::Fixed,
            trail: true,
            w: 0.5,
            w_final: None,
            w_decay_ticks: 100,
            c1: 0.5,
            c2: 1.5,
            eps_ratio: 0.05,
            converge_ticks: 10,
            xi: 1.0,
            d_star: 10.0,
            eta: 20.0,
            influence_distance: 8.0,
            d_min: 0.05,
            k_rep: 0.01,
            k_sep: 0.05,
            sep_range: 1.0,
            sep_min_gap: 0.05,
            separation_guard: true,
            current_aware: true,
            ge_cui: false,
            ge_cui_n: 2.0,
            vortex: false,
            vortex_gain: 1.0,
            escape: false,
            stall_window: 300,
            stall_progress: 0.5,
            max_escapes: 3,
            route: true,
            route_margin: 0.25,
            wait_bound: 12.0,
            hysteresis: 1.0,
            width_aware: false,
            width_margin: 1.0,
            goal_tolerance: 0.2,
            max_ticks: 20_000,
            som_beta: 0.2,
            som_radius: 3.0,
            som_shrink_ticks: 100,
            som_gain: 4.0,
            som_alpha: 0.5,
            som_snap: 0.05,
        }
    }
}

/// The envelope within which the engine promises that no AUV ever comes closer than `r_auv` to an
/// obstacle and that no state goes NaN or infinite, for any obstacle layout that leaves the start box
/// and the goal free (`tests/properties.rs` samples exactly these ranges, with every option on or off,
/// every shape and tracker, 1–12 AUVs and up to six obstacles of every kind). The guarantee comes from
/// [`crate::apf::obstacle_step`], so it holds outside the envelope too; the envelope is what is tested.
/// `(field, lo, hi)`; `v_max` is given as a multiple of `step_len`.
pub const SAFE_ENVELOPE: &[(&str, f64, f64)] = &[
    ("auv_radius", 0.3, 1.0),
    ("spacing", 2.0, 6.0),
    ("step_len", 0.05, 0.2),
    ("v_max / step_len", 1.5, 4.0),
    ("w", 0.3, 0.9),
    ("c1", 0.0, 1.5),
    ("c2", 0.5, 2.0),
    ("eta", 1.0, 50.0),
    ("influence_distance", 4.0, 12.0),
    ("k_rep", 0.0, 0.05),
];

/// `v_max` must be at least this multiple of `step_len`, or the AUVs cannot keep up (docs/METHOD.md §3).
pub const MIN_VMAX_OVER_STEP: f64 = 1.5;

impl Params {
    /// The spacing of a filled shape's key points, `2·r_auv + g_f`, m.
    pub fn fill_spacing(&self) -> f64 {
        2.0 * self.auv_radius + self.fill_gap
    }

    /// The separation's reach for key points `pitch` apart: `R_sep` at the paper's spacing, and in
    /// proportion to the hull gap between key points when they are closer, m.
    pub fn sep_reach(&self, pitch: f64) -> f64 {
        let gap = self.spacing - 2.0 * self.auv_radius;
        if pitch >= self.spacing || gap <= 0.0 {
            return self.sep_range;
        }
        self.sep_range * (pitch - 2.0 * self.auv_radius).max(0.0) / gap
    }

    /// The value of a numeric field by name (for the range table).
    pub fn get(&self, field: &str) -> Option<f64> {
        Some(match field {
            "auv_radius" => self.auv_radius,
            "v_max" => self.v_max,
            "spacing" => self.spacing,
            "fill_gap" => self.fill_gap,
            "step_len" => self.step_len,
            "heading_gain" => self.heading_gain,
            "w" => self.w,
            "w_final" => self.w_final?,
            "c1" => self.c1,
            "c2" => self.c2,
            "eps_ratio" => self.eps_ratio,
            "xi" => self.xi,
            "d_star" => self.d_star,
            "eta" => self.eta,
            "influence_distance" => self.influence_distance,
            "d_min" => self.d_min,
            "k_rep" => self.k_rep,
            "k_sep" => self.k_sep,
            "sep_range" => self.sep_range,
            "sep_min_gap" => self.sep_min_gap,
            "ge_cui_n" => self.ge_cui_n,
            "vortex_gain" => self.vortex_gain,
            "stall_progress" => self.stall_progress,
            "route_margin" => self.route_margin,
            "wait_bound" => self.wait_bound,
            "hysteresis" => self.hysteresis,
            "width_margin" => self.width_margin,
            "goal_tolerance" => self.goal_tolerance,
            "som_beta" => self.som_beta,
            "som_radius" => self.som_radius,
            "som_gain" => self.som_gain,
            "som_alpha" => self.som_alpha,
            "som_snap" => self.som_snap,
            _ => return None,
        })
    }

    /// The value of a whole-number field by name.
    pub fn get_count(&self, field: &str) -> Option<u64> {
        Some(match field {
            "morph_ticks" => self.morph_ticks as u64,
            "w_decay_ticks" => self.w_decay_ticks as u64,
            "converge_ticks" => self.converge_ticks as u64,
            "stall_window" => self.stall_window as u64,
            "max_escapes" => self.max_escapes as u64,
            "max_ticks" => self.max_ticks as u64,
            "som_shrink_ticks" => self.som_shrink_ticks as u64,
            _ => return None,
        })
    }

    /// Checks every field against [`TABLE`] and the rules between fields. The message names the
    /// field (as `params.NAME`) and the allowed range.
    pub fn validate(&self) -> Result<(), Error> {
        self.check_ranges()?;
        self.check_rules(&[])
    }

    /// Every field within its range ([`TABLE`]).
    fn check_ranges(&self) -> Result<(), Error> {
        for i in TABLE {
            let field = format!("params.{}", i.name);
            match i.kind {
                Kind::Real { lo, hi } | Kind::MaybeReal { lo, hi } => {
                    if let Some(v) = self.get(i.name) {
                        check_range(&field, v, lo, hi, i.unit)?;
                    }
                }
                Kind::Count { lo, hi } => {
                    if let Some(v) = self.get_count(i.name) {
                        check_count(&field, v, lo, hi)?;
                    }
                }
                Kind::Switch | Kind::Choice { .. } => {}
            }
        }
        Ok(())
    }

    /// The rules between these parameters and the number of AUVs: the optimal (Hungarian, O(N³))
    /// assignment takes at most [`crate::scenario::MAX_OPTIMAL_AGENTS`].
    pub fn check_agents(&self, agents: usize) -> Result<(), Error> {
        use crate::scenario::MAX_OPTIMAL_AGENTS;
        if self.assignment == Assignment::Optimal && agents > MAX_OPTIMAL_AGENTS {
            return Err(Error::field(
                "params.assignment",
                format!("optimal assignment takes at most {MAX_OPTIMAL_AGENTS} AUVs, got {agents}"),
            ));
        }
        Ok(())
    }

    /// These parameters with one changed by name, from text as a person types it: a number (`0.3`,
    /// `1e-2`), a whole number, `true`/`false`, a choice's name, or (where a value may be absent)
    /// `none`, `null` or nothing. The one way the CLI's `--param` and the page's controls set a
    /// parameter. Refused with a message naming `params.NAME` when the name is unknown, the text does
    /// not parse, or the result is invalid (range, or a rule between fields); `self` is unchanged.
    pub fn set(&self, name: &str, text: &str) -> Result<Params, Error> {
        self.set_all(&[(name, text)])
    }

    /// These parameters with several changed at once (`(name, text)` as [`Params::set`] takes
    /// them), the rules between fields checked once all are set: the order they are given in does
    /// not matter, and a broken rule is blamed on the last given that it involves.
    pub fn set_all(&self, changes: &[(&str, &str)]) -> Result<Params, Error> {
        let mut v = serde_json::to_value(self).map_err(|e| Error::input(e.to_string()))?;
        for (name, text) in changes {
            v[*name] = Self::value_of(name, text)?;
        }
        let p: Params = serde_json::from_value(v).map_err(|e| Error::input(e.to_string()))?;
        p.check_ranges()?;
        let set: Vec<&str> = changes.iter().rev().map(|c| c.0).collect();
        p.check_rules(&set)?;
        Ok(p)
    }

    /// The JSON value of parameter `name` from text as a person types it ([`Params::set`]).
    fn value_of(name: &str, text: &str) -> Result<serde_json::Value, Error> {
        let field = format!("params.{name}");
        let Some(i) = info(name) else {
            return Err(Error::field(
                field,
                "no such parameter (`shoal params` lists them)",
            ));
        };
        let t = text.trim();
        let value = match i.kind {
            Kind::Real { .. } => serde_json::Value::from(parse_real(&field, t)?),
            Kind::MaybeReal { .. } => match t {
                "" | "none" | "null" => serde_json::Value::Null,
                _ => serde_json::Value::from(parse_real(&field, t)?),
            },
            Kind::Count { lo, hi } => match t.parse::<u64>() {
                Ok(v) if (lo..=hi).contains(&v) => serde_json::Value::from(v),
                _ => return Err(refuse(&field, i.kind, t)),
            },
            Kind::Switch => match t {
                "true" | "on" | "1" => serde_json::Value::Bool(true),
                "false" | "off" | "0" => serde_json::Value::Bool(false),
                _ => return Err(refuse(&field, i.kind, t)),
            },
            Kind::Choice { of } => {
                let t = t.trim_matches('"');
                if !of.contains(&t) {
                    return Err(refuse(&field, i.kind, t));
                }
                serde_json::Value::from(t)
            }
        };
        Ok(value)
    }

    /// The switches of guidance added after the scenario format's first files: a file without one
    /// means the behaviour of its day, the guidance off.
    pub const ADDED: &'static [&'static str] =
        &["k_sep", "separation_guard", "route", "wait_bound"];

    /// Switches off every guidance of [`Params::ADDED`] that `given` says the file did not set.
    pub fn as_before(&mut self, given: impl Fn(&str) -> bool) {
        for &name in Self::ADDED {
            if given(name) {
                continue;
            }
            match name {
                "k_sep" => self.k_sep = 0.0,
                "separation_guard" => self.separation_guard = false,
                "route" => self.route = false,
                _ => self.wait_bound = 0.0,
            }
        }
    }

    /// These parameters with the guidance beyond the paper switched off: no route, no formation
    /// feedback, line followers at fixed offsets (no trail); the separation between AUVs stays
    /// (hulls never overlap). The presets that tell the
    /// paper's story or show the field's traps run this way; `sandbox` runs with everything on.
    pub fn pure(self) -> Params {
        Params {
            route: false,
            wait_bound: 0.0,
            trail: false,
            ..self
        }
    }

    /// The guidance [`Params::pure`] switches off, switched on again (at the defaults' values):
    /// the route, the formation feedback, the trail.
    pub fn robust(self) -> Params {
        Params {
            route: true,
            wait_bound: Params::default().wait_bound,
            trail: true,
            ..self
        }
    }

    /// Whether this is the paper's guidance: every switch of [`Params::pure`] off.
    pub fn is_pure(&self) -> bool {
        !self.route && self.wait_bound == 0.0 && !self.trail
    }

    /// The names of the switches [`Params::pure`] and [`Params::robust`] set.
    pub const GUIDANCE: [&'static str; 3] = ["route", "wait_bound", "trail"];

    /// The convergence threshold `eps`, m.
    pub fn eps(&self) -> f64 {
        self.eps_ratio * self.spacing
    }

    /// The inertia weight `k` ticks into a phase.
    pub fn inertia(&self, k: u64) -> f64 {
        match self.w_final {
            None => self.w,
            Some(end) => {
                let t = (k as f64 / self.w_decay_ticks.max(1) as f64).min(1.0);
                self.w + (end - self.w) * t
            }
        }
    }
}

/// A finite number from text (`0.3`, `.3`, `+3`, `3.`, `1e-2`), or an error naming the field. Parsed
/// by serde_json's float reader, the one scenario files go through (so a typed value and the same
/// value in a file are the same bits, and the wasm build carries one float parser, not two).
fn parse_real(field: &str, t: &str) -> Result<f64, Error> {
    let (sign, digits) = match t.strip_prefix('-') {
        Some(rest) => ("-", rest),
        None => ("", t.strip_prefix('+').unwrap_or(t)),
    };
    let lead = if digits.starts_with('.') { "0" } else { "" };
    let tail = if digits.ends_with('.') { "0" } else { "" };
    let json = format!("{sign}{lead}{digits}{tail}");
    match serde_json::from_str::<f64>(&json) {
        Ok(v) if v.is_finite() && !digits.starts_with(['-', '+']) => Ok(v),
        _ => {
            let kind = info(field.trim_start_matches("params.")).map(|i| i.kind);
            Err(refuse(
                field,
                kind.unwrap_or(Kind::Real {
                    lo: f64::MIN,
                    hi: f64::MAX,
                }),
                t,
            ))
        }
    }
}

/// The refusal of text `t` for a field of kind `kind`: what it must be, what it got (quoted, and cut
/// short when long).
fn refuse(field: &str, kind: Kind, t: &str) -> Error {
    let got = if t.is_empty() {
        "nothing".to_string()
    } else if t.chars().count() > 40 {
        format!("{:?}…", t.chars().take(40).collect::<String>())
    } else {
        format!("{t:?}")
    };
    Error::field(field, format!("must be {}, got {got}", kind.allowed()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        Params::default().validate().unwrap();
    }

    #[test]
    fn every_range_names_its_field() {
        for i in TABLE {
            let Kind::Real { lo, .. } = i.kind else {
                continue;
            };
            let mut json = serde_json::to_value(Params::default()).unwrap();
            json[i.name] = serde_json::json!(lo - 1.0);
            let p: Params = serde_json::from_value(json).unwrap();
            let e = p.validate().unwrap_err();
            assert_eq!(
                e.field.as_deref(),
                Some(&*format!("params.{}", i.name)),
                "{e}"
            );
        }
    }

    #[test]
    fn the_table_covers_every_field_once() {
        let json = serde_json::to_value(Params::default()).unwrap();
        let fields = json.as_object().unwrap();
        assert_eq!(fields.len(), TABLE.len());
        for i in TABLE {
            assert!(fields.contains_key(i.name), "{} is not a field", i.name);
            assert_eq!(TABLE.iter().filter(|j| j.name == i.name).count(), 1);
            // Every default is allowed, and sits within the page's slider.
            let d = Params::default();
            if let (Some(v), Some((lo, hi, _))) = (d.get(i.name), i.page) {
                assert!(
                    v >= lo && v <= hi,
                    "{}: default {v} outside its slider",
                    i.name
                );
            }
        }
    }

    #[test]
    fn set_parses_every_kind_and_names_the_field() {
        let p = Params::default();
        assert_eq!(p.set("w", " 0.7 ").unwrap().w, 0.7);
        for (text, want) in [
            (".25", 0.25),
            ("+0.25", 0.25),
            ("1.", 1.0),
            ("2.5e-1", 0.25),
        ] {
            assert_eq!(p.set("w", text).unwrap().w, want, "{text}");
        }
        assert_eq!(p.set("w_final", "0.4").unwrap().w_final, Some(0.4));
        assert_eq!(p.set("w_final", "").unwrap().w_final, None);
        assert_eq!(p.set("morph_ticks", "20").unwrap().morph_ticks, 20);
        assert!(p.set("vortex", "true").unwrap().vortex);
        assert_eq!(
            p.set("assignment", "optimal").unwrap().assignment,
            Assignment::Optimal
        );
        for (name, text) in [
            ("w", "abc"),
            ("w", ""),
            ("w", "1e309"),
            ("w", "NaN"),
            ("w", "inf"),
            ("w", "--1"),
            ("w", "0x1"),
            ("w", "2"),
            ("morph_ticks", "-1"),
            ("morph_ticks", "1.5"),
            ("vortex", "yes"),
            ("assignment", "best"),
            ("v_max", "0.1"),
        ] {
            let e = p.set(name, text).unwrap_err();
            assert_eq!(
                e.field.as_deref(),
                Some(&*format!("params.{name}")),
                "{name}={text}: {e}"
            );
        }
        let e = p.set("nope", "1").unwrap_err().to_string();
        assert!(e.starts_with("params.nope: no such parameter"), "{e}");
    }

    #[test]
    fn v_max_below_step_is_refused() {
        let p = Params {
            v_max: 0.12,
            ..Params::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(e.starts_with("params.v_max"), "{e}");
        assert!(e.contains("step_len"), "{e}");
    }

    #[test]
    fn inertia_falls_linearly() {
        let p = Params {
            w: 0.9,
            w_final: Some(0.4),
            w_decay_ticks: 100,
            ..Params::default()
        };
        assert_eq!(p.inertia(0), 0.9);
        assert!((p.inertia(50) - 0.65).abs() < 1e-12);
        assert!((p.inertia(1000) - 0.4).abs() < 1e-12);
    }
}
