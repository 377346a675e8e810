//! The packed state: what the page reads every frame, as one `f64` buffer in wasm memory (no
//! serialisation per frame). The page reads the layout once at start ([`layout`]), so the two
//! sides cannot drift apart.

use super::Session;
use crate::apf;
use crate::mission::{Outcome, Phase};

/// Offsets in the packed state buffer.
pub mod slot {
    /// Ticks run.
    pub const TICK: usize = 0;
    /// Phase: its index in `Phase::ALL` (the layout's `phases`).
    pub const PHASE: usize = 1;
    /// Outcome: its index in `Outcome::ALL` (the layout's `outcomes`).
    pub const OUTCOME: usize = 2;
    /// Largest tracking error this tick, m.
    pub const MAX_ERROR: usize = 3;
    /// Mean tracking error, m.
    pub const MEAN_ERROR: usize = 4;
    /// Formation error, m.
    pub const FORMATION_ERROR: usize = 5;
    /// Smallest clearance this tick (capped at Q* + r_auv), m.
    pub const CLEARANCE: usize = 6;
    /// Smallest separation this tick (capped at the spacing), m.
    pub const SEPARATION: usize = 7;
    /// AUV-ticks in collision so far.
    pub const COLLISIONS: usize = 8;
    /// Events recorded so far (fetch new ones with `event(k)`).
    pub const EVENTS: usize = 9;
    /// Leader key point (x, y), m.
    pub const LEADER: usize = 10;
    /// Hull distance from the leader key point to the nearest obstacle, m (−1: none near).
    pub const NEAREST_D: usize = 12;
    /// Index of that obstacle (−1: none).
    pub const NEAREST_J: usize = 13;
    /// `Q*`, m.
    pub const Q_STAR: usize = 14;
    /// `U_att` at the leader key point.
    pub const U_ATT: usize = 15;
    /// `Σ U_rep` at the leader key point.
    pub const U_REP: usize = 16;
    /// `F_att` (x, y).
    pub const F_ATT: usize = 17;
    /// `F_rep` (x, y).
    pub const F_REP: usize = 19;
    /// `F` total (x, y).
    pub const F: usize = 21;
    /// The watched AUV's index.
    pub const WATCH: usize = 23;
    /// Its PSO terms: inertia, cognitive, social, repulsion (x, y each).
    pub const TERMS: usize = 24;
    /// Smallest clearance so far, m.
    pub const RUN_CLEARANCE: usize = 32;
    /// Smallest separation so far, m.
    pub const RUN_SEPARATION: usize = 33;
    /// Number of AUVs.
    pub const AGENTS: usize = 34;
    /// Ticks in the current phase.
    pub const PHASE_TICKS: usize = 35;
    /// Length of the buffer.
    pub const LEN: usize = 36;
}

/// The layout as the page reads it: `(name, offset, width)`, in buffer order.
pub const LAYOUT: &[(&str, usize, usize)] = &[
    ("TICK", slot::TICK, 1),
    ("PHASE", slot::PHASE, 1),
    ("OUTCOME", slot::OUTCOME, 1),
    ("MAX_ERROR", slot::MAX_ERROR, 1),
    ("MEAN_ERROR", slot::MEAN_ERROR, 1),
    ("FORMATION_ERROR", slot::FORMATION_ERROR, 1),
    ("CLEARANCE", slot::CLEARANCE, 1),
    ("SEPARATION", slot::SEPARATION, 1),
    ("COLLISIONS", slot::COLLISIONS, 1),
    ("EVENTS", slot::EVENTS, 1),
    ("LEADER", slot::LEADER, 2),
    ("NEAREST_D", slot::NEAREST_D, 1),
    ("NEAREST_J", slot::NEAREST_J, 1),
    ("Q_STAR", slot::Q_STAR, 1),
    ("U_ATT", slot::U_ATT, 1),
    ("U_REP", slot::U_REP, 1),
    ("F_ATT", slot::F_ATT, 2),
    ("F_REP", slot::F_REP, 2),
    ("F", slot::F, 2),
    ("WATCH", slot::WATCH, 1),
    ("TERMS", slot::TERMS, 8),
    ("RUN_CLEARANCE", slot::RUN_CLEARANCE, 1),
    ("RUN_SEPARATION", slot::RUN_SEPARATION, 1),
    ("AGENTS", slot::AGENTS, 1),
    ("PHASE_TICKS", slot::PHASE_TICKS, 1),
];

/// The layout for the page: `{"slots": {NAME: offset, …}, "len": …, "phases": […],
/// "outcomes": […]}`.
pub fn layout() -> serde_json::Value {
    let slots: serde_json::Map<String, serde_json::Value> = LAYOUT
        .iter()
        .map(|&(name, at, _)| (name.to_string(), at.into()))
        .collect();
    serde_json::json!({
        "slots": slots,
        "len": slot::LEN,
        "phases": Phase::ALL.map(Phase::name),
        "outcomes": Outcome::ALL.map(Outcome::name),
    })
}

impl Session {
    /// The packed state (layout: [`slot`]).
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// Writes the packed state from the world (after every step and edit).
    pub(super) fn pack(&mut self) {
        let w = &self.world;
        let p = w.params();
        let s = &mut self.state;
        s[slot::TICK] = w.tick() as f64;
        s[slot::PHASE] = w.phase().code() as f64;
        s[slot::OUTCOME] = w.outcome().code() as f64;
        let m = w.sample();
        s[slot::MAX_ERROR] = m.max_error;
        s[slot::MEAN_ERROR] = m.mean_error;
        s[slot::FORMATION_ERROR] = m.formation_error;
        s[slot::CLEARANCE] = m.min_clearance;
        s[slot::SEPARATION] = m.min_separation;
        s[slot::COLLISIONS] = w.collisions() as f64;
        s[slot::EVENTS] = w.events().len() as f64;
        let q = w.leader_key();
        s[slot::LEADER] = q.x;
        s[slot::LEADER + 1] = q.y;
        let (j, d) = w.nearest().map_or((-1.0, -1.0), |(j, d)| (j as f64, d));
        s[slot::NEAREST_D] = d;
        s[slot::NEAREST_J] = j;
        s[slot::Q_STAR] = p.influence_distance;
        let goal = w.current_goal();
        s[slot::U_ATT] = apf::attractive_potential(q, goal, p);
        s[slot::U_REP] = apf::potential(w.obstacles(), q, goal, p) - s[slot::U_ATT];
        let f = w.field();
        let t = w.terms();
        let pairs = [
            (slot::F_ATT, f.attraction),
            (slot::F_REP, f.repulsion),
            (slot::F, f.total),
            (slot::TERMS, t.inertia),
            (slot::TERMS + 2, t.cognitive),
            (slot::TERMS + 4, t.social),
            (slot::TERMS + 6, t.repulsion),
        ];
        for (at, v) in pairs {
            s[at] = v.x;
            s[at + 1] = v.y;
        }
        s[slot::WATCH] = w.watch() as f64;
        s[slot::RUN_CLEARANCE] = w.min_clearance();
        s[slot::RUN_SEPARATION] = w.min_separation();
        s[slot::AGENTS] = w.agents() as f64;
        s[slot::PHASE_TICKS] = (w.tick() - w.phase_start()) as f64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layout_tiles_the_buffer() {
        let mut next = 0;
        for &(name, at, width) in LAYOUT {
            assert_eq!(at, next, "{name} should start at {next}");
            next = at + width;
        }
        assert_eq!(next, slot::LEN);
        let v = layout();
        assert_eq!(v["slots"]["TERMS"], slot::TERMS);
        assert_eq!(v["phases"][3], "line");
    }

    #[test]
    fn the_state_says_what_the_world_says() {
        let mut s = Session::from_preset("paper").unwrap();
        s.step(400);
        let w = s.world();
        let st = s.state();
        assert_eq!(st[slot::TICK], 400.0);
        assert_eq!(Phase::ALL[st[slot::PHASE] as usize], w.phase());
        assert_eq!(st[slot::LEADER], w.leader_key().x);
        assert_eq!(st[slot::LEADER + 1], w.leader_key().y);
        assert_eq!(st[slot::AGENTS], 4.0);
        assert_eq!(st[slot::F], w.field().total.x);
        assert_eq!(st[slot::EVENTS], w.events().len() as f64);
        assert!(st.iter().all(|v| v.is_finite()));
    }
}
