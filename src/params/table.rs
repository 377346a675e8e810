//! The one table of parameters: for each, its name in the scenario file, its symbol, what it is in
//! words, the formula or step of the method it belongs to, its unit, the values it may take, and how
//! the page shows it. [`super::Params::validate`] checks against it, [`super::Params::set`] parses by
//! it, the page builds its controls from it (`paramTable()`), the CLI prints it (`shoal params`).

use serde::Serialize;

/// The values a parameter may take.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Kind {
    /// A finite number in `[lo, hi]`.
    Real {
        /// Smallest allowed.
        lo: f64,
        /// Largest allowed.
        hi: f64,
    },
    /// A finite number in `[lo, hi]`, or none (`null`, or an empty field).
    MaybeReal {
        /// Smallest allowed.
        lo: f64,
        /// Largest allowed.
        hi: f64,
    },
    /// A whole number in `[lo, hi]`.
    Count {
        /// Smallest allowed.
        lo: u64,
        /// Largest allowed.
        hi: u64,
    },
    /// On or off.
    Switch,
    /// One of a few names.
    Choice {
        /// The names allowed.
        of: &'static [&'static str],
    },
}

impl Kind {
    /// What a value must be, in words (`a number in [0, 1.2]`), for refusals.
    pub fn allowed(&self) -> String {
        use crate::error::num;
        match *self {
            Kind::Real { lo, hi } => format!("a number in [{}, {}]", num(lo), num(hi)),
            Kind::MaybeReal { lo, hi } => {
                format!("a number in [{}, {}] or none", num(lo), num(hi))
            }
            Kind::Count { lo, hi } => format!("a whole number in [{lo}, {hi}]"),
            Kind::Switch => "true or false".to_string(),
            Kind::Choice { of } => format!("one of {}", of.join(", ")),
        }
    }
}

/// One parameter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Info {
    /// Its name in the scenario file's `params` (and for `--param NAME=VALUE`).
    pub name: &'static str,
    /// Its symbol, as the paper or the docs write it.
    pub symbol: &'static str,
    /// What it is, in words.
    pub what: &'static str,
    /// Where it belongs in the method.
    pub formula: &'static str,
    /// Its unit (empty when it has none).
    pub unit: &'static str,
    /// The values it may take.
    pub kind: Kind,
    /// The page's slider span and step, for the parameters the page shows as sliders; switches and
    /// choices shown on the page have `(0, 0, 0)`; `None`: not on the page (scenario files and
    /// `--param` still set it).
    pub page: Option<(f64, f64, f64)>,
}

const fn real(
    name: &'static str,
    symbol: &'static str,
    what: &'static str,
    formula: &'static str,
    unit: &'static str,
    lo: f64,
    hi: f64,
) -> Info {
    Info {
        name,
        symbol,
        what,
        formula,
        unit,
        kind: Kind::Real { lo, hi },
        page: None,
    }
}

const fn count(
    name: &'static str,
    symbol: &'static str,
    what: &'static str,
    formula: &'static str,
    lo: u64,
    hi: u64,
) -> Info {
    Info {
        name,
        symbol,
        what,
        formula,
        unit: "ticks",
        kind: Kind::Count { lo, hi },
        page: None,
    }
}

impl Info {
    /// Shown on the page as a slider from `lo` to `hi` by `step` (with a number field for any
    /// allowed value).
    const fn slider(self, lo: f64, hi: f64, step: f64) -> Info {
        Info {
            page: Some((lo, hi, step)),
            ..self
        }
    }
}

const fn switch(name: &'static str, what: &'static str, formula: &'static str, page: bool) -> Info {
    Info {
        name,
        symbol: name,
        what,
        formula,
        unit: "",
        kind: Kind::Switch,
        page: if page { Some((0.0, 0.0, 0.0)) } else { None },
    }
}

/// Every parameter, grouped as in [`super::Params`].
pub const TABLE: &[Info] = &[
    // Vehicles
    real(
        "auv_radius",
        "r_auv",
        "AUV safety radius",
        "hull distances; a collision is clearance < r_auv",
        "m",
        0.01,
        10.0,
    )
    .slider(0.1, 2.0, 0.05),
    real(
        "v_max",
        "v_max",
        "largest AUV step per tick (≥ 1.5 × step)",
        "PSO clamp by norm",
        "m/tick",
        0.001,
        10.0,
    )
    .slider(0.03, 1.0, 0.01),
    // Virtual formation
    real(
        "spacing",
        "s",
        "key-point spacing of every shape",
        "the shapes' offsets",
        "m",
        0.1,
        100.0,
    )
    .slider(1.0, 10.0, 0.1),
    real(
        "fill_gap",
        "g_f",
        "hull gap between neighbours of a filled shape (key points 2·r_auv + g_f apart)",
        "the filled shapes' lattice",
        "m",
        0.001,
        100.0,
    )
    .slider(0.1, 5.0, 0.05),
    real(
        "step_len",
        "step",
        "key-point step per tick",
        "formula (4)",
        "m/tick",
        0.001,
        5.0,
    )
    .slider(0.02, 0.5, 0.01),
    real(
        "heading_gain",
        "a",
        "heading low-pass gain",
        "psi += a·wrap(new − psi)",
        "",
        0.01,
        1.0,
    ),
    count(
        "morph_ticks",
        "M",
        "smooth morph length (0: switch at once, the paper)",
        "shape switch",
        0,
        10_000,
    )
    .slider(0.0, 200.0, 1.0),
    Info {
        name: "assignment",
        symbol: "assignment",
        what: "assignment of AUVs to key points",
        formula: "fixed (the paper) or optimal (Hungarian)",
        unit: "",
        kind: Kind::Choice {
            of: &["fixed", "optimal"],
        },
        page: Some((0.0, 0.0, 0.0)),
    },
    switch(
        "trail",
        "line followers on the leader’s path",
        "trail option",
        true,
    ),
    // Improved PSO
    real("w", "w", "PSO inertia weight", "PSO update", "", 0.0, 1.2).slider(0.0, 1.2, 0.01),
    Info {
        name: "w_final",
        symbol: "w_final",
        what: "inertia at the end of the linear decrease (none: constant w)",
        formula: "PSO update",
        unit: "",
        kind: Kind::MaybeReal { lo: 0.0, hi: 1.2 },
        page: None,
    },
    count(
        "w_decay_ticks",
        "w_decay",
        "length of the decrease of w",
        "PSO update",
        1,
        1_000_000,
    ),
    real(
        "c1",
        "c1",
        "PSO cognitive gain (towards pbest)",
        "PSO update",
        "",
        0.0,
        4.0,
    )
    .slider(0.0, 4.0, 0.05),
    real(
        "c2",
        "c2",
        "PSO social gain (towards the own key point)",
        "PSO update",
        "",
        0.05,
        4.0,
    )
    .slider(0.05, 4.0, 0.05),
    real(
        "eps_ratio",
        "eps/s",
        "convergence threshold as a fraction of the spacing",
        "converged: every error < eps for K ticks",
        "",
        0.001,
        1.0,
    ),
    count(
        "converge_ticks",
        "K",
        "ticks every error must stay below eps",
        "converged",
        1,
        10_000,
    ),
    // Artificial potential field
    real(
        "xi",
        "ξ",
        "attractive gain",
        "formula (2)",
        "",
        0.001,
        1000.0,
    )
    .slider(0.1, 5.0, 0.1),
    real(
        "d_star",
        "d*",
        "attraction bound distance",
        "formula (2)",
        "m",
        0.1,
        10000.0,
    )
    .slider(1.0, 40.0, 0.5),
    real(
        "eta",
        "η",
        "repulsive gain",
        "formula (3)",
        "",
        0.0,
        10000.0,
    )
    .slider(0.0, 100.0, 1.0),
    real(
        "influence_distance",
        "Q*",
        "obstacle-effect distance",
        "formula (3) and Algorithm 2",
        "m",
        0.1,
        1000.0,
    )
    .slider(1.0, 20.0, 0.5),
    real(
        "d_min",
        "d_min",
        "smallest distance in the repulsion",
        "formula (3)",
        "m",
        0.001,
        1.0,
    )
    .slider(0.01, 0.5, 0.01),
    real(
        "k_rep",
        "k_rep",
        "repulsion every AUV feels",
        "v += k_rep·F_rep(x)",
        "",
        0.0,
        10.0,
    )
    .slider(0.0, 0.1, 0.001),
    real(
        "k_sep",
        "k_sep",
        "separation between AUVs (0: off)",
        "k_sep·(1/e − 1/R_sep)·(x_i − x_j)/|x_i − x_j|",
        "",
        0.0,
        10.0,
    )
    .slider(0.0, 0.5, 0.01),
    real(
        "sep_range",
        "R_sep",
        "hull gap where AUVs start to push apart",
        "separation",
        "m",
        0.01,
        50.0,
    )
    .slider(0.1, 2.5, 0.05),
    real(
        "sep_min_gap",
        "e_min",
        "smallest hull gap the pair guard keeps",
        "separation",
        "m",
        0.001,
        1.0,
    ),
    switch(
        "separation_guard",
        "no-penetration guard between AUVs",
        "pair guard",
        true,
    ),
    switch(
        "current_aware",
        "commands allow for the current",
        "v_cmd = v − u(x, t)",
        true,
    ),
    switch(
        "ge_cui",
        "Ge–Cui goal-aware repulsion",
        "U_rep·(rho/d*)^n",
        true,
    ),
    real(
        "ge_cui_n",
        "n",
        "exponent of the goal-aware repulsion",
        "U_rep·(rho/d*)^n",
        "",
        0.0,
        4.0,
    ),
    switch(
        "vortex",
        "vortex (rotational) repulsion",
        "gain·s_j·perp(F_rep,j)",
        true,
    ),
    real(
        "vortex_gain",
        "vortex gain",
        "gain of the vortex term",
        "gain·s_j·perp(F_rep,j)",
        "",
        0.0,
        10.0,
    ),
    switch(
        "escape",
        "escape stalls by a virtual sub-goal",
        "stall monitor",
        true,
    ),
    count(
        "stall_window",
        "stall window",
        "ticks over which the goal distance must fall",
        "stall monitor",
        10,
        1_000_000,
    ),
    real(
        "stall_progress",
        "stall progress",
        "how far the goal distance must fall over the window",
        "stall monitor",
        "m",
        0.0,
        1000.0,
    ),
    count(
        "max_escapes",
        "escapes",
        "sub-goal escapes tried before the run stalls",
        "stall monitor",
        0,
        100,
    ),
    switch(
        "route",
        "a route when the field fails (stall, oscillation, an AUV left behind)",
        "route.rs",
        true,
    ),
    real(
        "route_margin",
        "route margin",
        "margin a route keeps beyond the hull",
        "route",
        "m",
        0.0,
        10.0,
    ),
    real(
        "wait_bound",
        "wait bound",
        "the leader waits while an AUV is farther than this from its key point (0: never)",
        "formation feedback",
        "m",
        0.0,
        1000.0,
    )
    .slider(0.0, 40.0, 1.0),
    // Mission
    real(
        "hysteresis",
        "h",
        "restore only beyond Q* + h",
        "Algorithm 2, step 6",
        "m",
        0.0,
        100.0,
    )
    .slider(0.0, 10.0, 0.5),
    switch(
        "width_aware",
        "collapse only where the corridor is too narrow",
        "Algorithm 2, step 4",
        true,
    ),
    real(
        "width_margin",
        "width margin",
        "margin added to the formation's width",
        "width-aware switch",
        "m",
        0.0,
        100.0,
    ),
    real(
        "goal_tolerance",
        "goal tolerance",
        "the leader key point is at the goal within this",
        "arrival",
        "m",
        0.001,
        100.0,
    ),
    count(
        "max_ticks",
        "max ticks",
        "a run not arrived by then ends as a timeout",
        "Algorithm 2",
        1,
        100_000_000,
    ),
    // SOM baseline
    real(
        "som_beta",
        "β",
        "SOM learning rate",
        "x ← x + β·h·(T − x)",
        "",
        0.001,
        1.0,
    ),
    real(
        "som_radius",
        "r",
        "SOM neighbourhood radius",
        "SOM",
        "m",
        0.0,
        1000.0,
    ),
    count(
        "som_shrink_ticks",
        "SOM shrink",
        "ticks over which the neighbourhood shrinks to zero",
        "SOM",
        1,
        1_000_000,
    ),
    real(
        "som_gain",
        "G",
        "SOM neighbourhood width",
        "h = exp(−d/((1 − α)·G))",
        "m",
        0.001,
        1000.0,
    ),
    real(
        "som_alpha",
        "α",
        "SOM neighbourhood shrink",
        "h = exp(−d/((1 − α)·G))",
        "",
        0.0,
        0.99,
    ),
    real(
        "som_snap",
        "snap",
        "a neuron this close to its input snaps onto it",
        "SOM",
        "m",
        0.0,
        10.0,
    ),
];

/// The entry of a parameter by name.
pub fn info(name: &str) -> Option<&'static Info> {
    TABLE.iter().find(|i| i.name == name)
}
