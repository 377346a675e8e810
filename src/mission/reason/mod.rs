//! Why each event happened, as data: the numbers a switch was decided on. `Display` gives the words
//! the banner, the phase log and the CLI show; the JSON report carries both (`"why"` and `"reason"`,
//! tagged by `"kind"`), so a test or a script reads the numbers, not the prose.

use crate::geometry::{Bounds, Vec2};
use serde::Serialize;

mod words;

/// What converged, for [`Reason::Converged`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Progress {
    /// The scenario's shape formed at the start (forming → tracking).
    Formed,
    /// The line formed (transforming → line).
    LineFormed,
    /// The scenario's shape is back (restoring → tracking).
    Restored,
}

/// The free corridor ahead of the leader against the width the formation needs (width-aware switch).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Corridor {
    /// Free width across the corridor ahead, m.
    pub width: f64,
    /// The formation's width with the AUVs' hulls, m.
    pub formation: f64,
    /// The margin added to it, m.
    pub margin: f64,
}

impl Corridor {
    /// Whether the corridor is too narrow for the formation (then it collapses to the line).
    pub fn too_narrow(&self) -> bool {
        self.width < self.formation + self.margin
    }
}

/// What made the leader take a route.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Trigger {
    /// No progress over the window (a stall).
    Stall,
    /// Progress, but a path over the window more than three times as long as it (an oscillation).
    Oscillation,
    /// The world changed while a route was being followed: planned again.
    Edit,
    /// The route's next corner was not reached in time: planned again.
    Late,
}

/// A stall: the leader's goal distance did not fall by `progress` over `window` ticks.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stall {
    /// The goal distance now, m.
    pub goal_distance: f64,
    /// The goal distance `window` ticks ago, m.
    pub before: f64,
    /// The fall it had to make, m (`stall_progress`).
    pub progress: f64,
    /// The window, ticks (`stall_window`).
    pub window: u32,
    /// Where the leader key point is, m.
    pub at: Vec2,
}

/// The most unfinished AUVs a timeout names.
pub const TIMEOUT_NAMES: usize = 8;

/// Why an event happened.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Reason {
    /// The run began: N AUVs, given or random starts, which tracker forms which shape.
    Start {
        /// N.
        agents: usize,
        /// Start positions from the scenario (else random in the start box).
        given: bool,
        /// The tracker's name.
        tracker: &'static str,
        /// The shape's name.
        shape: &'static str,
        /// The world's bounds as drawn and as grown, m, when it grew to hold the AUVs' start box or
        /// the formation at the start or at the goal (its edge is a wall).
        world_grown: Option<(Bounds, Bounds)>,
        /// The start box's size as drawn and as grown, m, when it was too small for its AUVs.
        box_grown: Option<(Vec2, Vec2)>,
        /// Walls added where the world grew past its old edge, beside the obstacles standing at it
        /// ([`crate::Scenario::fit`]).
        edge_walls: usize,
    },
    /// Every tracking error stayed below eps for K ticks.
    Converged {
        /// What converged.
        what: Progress,
        /// The shape's name.
        shape: &'static str,
        /// The largest tracking error now, m.
        max_error: f64,
        /// eps, m.
        eps: f64,
        /// K, ticks.
        ticks: u32,
    },
    /// The leader came within Q* of an obstacle: the formation becomes the widest column that fits
    /// the corridor ahead (the line, if one lane); in a column, a narrower part ahead takes fewer lanes.
    Collapse {
        /// The obstacle nearest the leader, when one is within reach: its index.
        obstacle: Option<usize>,
        /// Its kind.
        obstacle_kind: Option<&'static str>,
        /// The leader's hull distance to it, m (∞, written null, when there is none).
        distance: f64,
        /// Q*, m.
        q_star: f64,
        /// With the width-aware switch: the corridor that was too narrow.
        corridor: Option<Corridor>,
        /// The free width of the corridor ahead, m (`World::corridor_width`).
        width: f64,
        /// The lanes of the column that fits it (1: the line).
        lanes: usize,
    },
    /// The leader stayed clear of the obstacles for K ticks and every AUV is past them.
    Restore {
        /// The leader's hull distance to the nearest obstacle, m (`None`: none near).
        distance: Option<f64>,
        /// Q* + hysteresis, m.
        threshold: f64,
        /// K, ticks.
        ticks: u32,
        /// The shape restored.
        shape: &'static str,
    },
    /// The leader is at the goal with the formation still in line: the shape is restored there.
    RestoreAtGoal {
        /// The goal tolerance, m.
        tolerance: f64,
        /// Whether every AUV is past the obstacles met (else the line had formed at the goal).
        all_past: bool,
        /// The shape restored.
        shape: &'static str,
    },
    /// The leader key point is at the goal and the formation has converged.
    Arrived {
        /// The goal tolerance, m.
        tolerance: f64,
        /// eps, m.
        eps: f64,
        /// K, ticks.
        ticks: u32,
        /// How the way went, when it was not safe: collisions and AUV contacts (AUV-ticks), and
        /// the least clearance and separation, m ([`crate::Outcome::ArrivedUnsafe`]).
        unsafe_way: Option<Unsafe>,
    },
    /// A stall, and a virtual sub-goal to escape it (a note).
    Escape {
        /// The stall.
        stall: Stall,
        /// This escape's number…
        escape: u32,
        /// …of at most this many (`max_escapes`).
        of: u32,
        /// The sub-goal, m.
        sub_goal: Vec2,
    },
    /// A sub-goal was reached but the goal is still hidden: the next one (a note).
    NextSubGoal {
        /// The next sub-goal, m.
        sub_goal: Vec2,
    },
    /// The escape is over: the sub-goal was reached, or not within the window (a note).
    SubGoalDone {
        /// Reached (else given up after `window` ticks).
        reached: bool,
        /// The window, ticks.
        window: u32,
    },
    /// `max_ticks` reached before arrival: what was unfinished.
    Timeout {
        /// `max_ticks`.
        max_ticks: u32,
        /// The leader key point's distance to the goal, m.
        goal_distance: f64,
        /// AUVs farther than eps from their key points.
        behind: usize,
        /// The farthest of them (index, and its error, m), farthest first, at most
        /// [`TIMEOUT_NAMES`].
        farthest: Vec<(usize, f64)>,
        /// eps, m.
        eps: f64,
        /// K, the ticks every error must stay below eps for.
        converge_ticks: u32,
    },
    /// The leader takes a route planned for the line (a note).
    Route {
        /// Why.
        trigger: Trigger,
        /// Its corners.
        corners: usize,
        /// Its length, m.
        length: f64,
        /// Where the leader key point is, m.
        at: Vec2,
        /// The leader's path over the last window, m (the oscillation's evidence).
        path: f64,
        /// Its net progress towards the goal over the window, m.
        progress: f64,
    },
    /// The leader has followed its route to its end (a note).
    RouteDone,
    /// No route to the goal exists, even for the line: the run ends.
    Unreachable {
        /// The width the line needs, m (2·(r_auv + route_margin)).
        need: f64,
        /// The narrowest gap on the widest way to the goal, m.
        gap: f64,
        /// Where it is, m.
        at: Vec2,
        /// The two obstacles that make it (the same one twice when one and the world's edge do).
        obstacles: (usize, usize),
        /// Whether the world's edge is the gap's other side.
        edge: bool,
    },
    /// An edit changed a world that was unreachable: the run goes on.
    Reopened,
    /// An AUV made no progress towards its key point: it takes a route of its own (a note).
    Detour {
        /// The AUV.
        auv: usize,
        /// Its distance to its key point, m.
        error: f64,
        /// The route's corners.
        corners: usize,
    },
    /// An AUV made no progress, and no way to its key point fits its hull (a note, once until it
    /// moves on).
    NoDetour {
        /// The AUV.
        auv: usize,
        /// Its distance to its key point, m.
        error: f64,
        /// The hull radius no route kept clear, m.
        hull: f64,
    },
    /// Key points that the shape put inside an obstacle, or too close to one for an AUV to settle,
    /// were moved out (a note, when an episode of moved points begins).
    KeyPointsMoved {
        /// The obstacle that moved the most of them (none: the world's edge moved them all).
        obstacle: Option<usize>,
        /// Its kind.
        obstacle_kind: Option<&'static str>,
        /// How many key points were moved.
        moved: usize,
        /// How many of them the world's edge moved in.
        edge: usize,
        /// The clearance they keep from every obstacle, m.
        clearance: f64,
    },
    /// An AUV cannot reach its key point at the goal: tries in a row brought it no closer (the run
    /// ends `stalled`).
    LeftBehind {
        /// The AUV.
        auv: usize,
        /// Its distance to its key point, m.
        error: f64,
        /// The failed tries.
        tries: u32,
    },
    /// The shape did not form: the AUVs' summed tracking error did not fall by `progress` over
    /// `ticks` (the run ends `stalled`).
    NotFormed {
        /// The AUV farthest from its key point.
        auv: usize,
        /// Its distance to its key point, m.
        error: f64,
        /// The ticks watched.
        ticks: u64,
        /// The fall asked for, m (`stall_progress` for each AUV not yet within eps).
        progress: f64,
    },
    /// An AUV's detour is over (a note).
    DetourDone {
        /// The AUV.
        auv: usize,
        /// Its distance to its key point now, m.
        error: f64,
    },
    /// The virtual formation waits for an AUV left behind (a note).
    Wait {
        /// The AUV farthest from its key point.
        auv: usize,
        /// Its distance, m.
        error: f64,
        /// The bound it exceeds, m (`wait_bound`).
        bound: f64,
    },
    /// Everyone within the bound again: the formation goes on (a note).
    WaitOver,
    /// An AUV failed: it stops and becomes an obstacle of its hull's size (a note).
    Failed {
        /// The AUV.
        auv: usize,
        /// Where it stopped, m.
        at: Vec2,
        /// Whether it led.
        led: bool,
        /// The AUVs still working.
        left: usize,
    },
    /// A new leader, after the leader failed: the live AUV nearest the leader key point, lowest
    /// index on a tie (a note).
    NewLeader {
        /// The AUV that led.
        from: usize,
        /// The AUV that leads now.
        to: usize,
        /// Its distance to the leader key point, m.
        distance: f64,
    },
    /// The current where an AUV is runs faster than it can move through the water: it cannot hold
    /// its place, and the run ends `stalled`.
    Overpowered {
        /// The AUV.
        auv: usize,
        /// Where, m.
        at: Vec2,
        /// The current's speed there, m/tick.
        speed: f64,
        /// The AUV's top speed through the water, m/tick.
        v_max: f64,
    },
    /// A moving obstacle ran into an AUV (a note; the contact is counted in `collisions`).
    RunInto {
        /// The obstacle.
        obstacle: usize,
        /// The AUV.
        auv: usize,
        /// The obstacle's speed, m/tick.
        speed: f64,
        /// The AUVs' top speed, m/tick.
        v_max: f64,
    },
    /// A stall with no escape left: the run ends.
    Stalled {
        /// The stall.
        stall: Stall,
        /// Whether escaping was on.
        escape_on: bool,
        /// Escapes tried.
        tried: u32,
    },
}

/// What made an arrival unsafe: the run's collision and contact counts and its worst approaches.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Unsafe {
    /// AUV-ticks inside or through an obstacle.
    pub collisions: u64,
    /// AUV-ticks with hulls overlapping another's.
    pub auv_contacts: u64,
    /// The least distance of an AUV's centre from an obstacle, m (below r_auv: it touched).
    pub min_clearance: f64,
    /// The least distance between two AUVs' centres, m (below 2·r_auv: they touched).
    pub min_separation: f64,
    /// r_auv, m.
    pub auv_radius: f64,
}

impl Reason {
    /// Every kind, as [`Reason::kind`] names them (a test checks each reason's kind is here).
    pub const KINDS: [&'static str; 27] = [
        "start",
        "converged",
        "collapse",
        "restore",
        "restore_at_goal",
        "arrived",
        "escape",
        "next_sub_goal",
        "sub_goal_done",
        "timeout",
        "route",
        "route_done",
        "unreachable",
        "reopened",
        "detour",
        "no_detour",
        "key_points_moved",
        "left_behind",
        "not_formed",
        "detour_done",
        "wait",
        "wait_over",
        "failed",
        "new_leader",
        "overpowered",
        "run_into",
        "stalled",
    ];

    /// The reason's kind, as in its JSON (`"collapse"`, `"stalled"`, …).
    pub fn kind(&self) -> &'static str {
        match self {
            Reason::Start { .. } => "start",
            Reason::Converged { .. } => "converged",
            Reason::Collapse { .. } => "collapse",
            Reason::Restore { .. } => "restore",
            Reason::RestoreAtGoal { .. } => "restore_at_goal",
            Reason::Arrived { .. } => "arrived",
            Reason::Escape { .. } => "escape",
            Reason::NextSubGoal { .. } => "next_sub_goal",
            Reason::SubGoalDone { .. } => "sub_goal_done",
            Reason::Timeout { .. } => "timeout",
            Reason::Route { .. } => "route",
            Reason::RouteDone => "route_done",
            Reason::Unreachable { .. } => "unreachable",
            Reason::Reopened => "reopened",
            Reason::Detour { .. } => "detour",
            Reason::NoDetour { .. } => "no_detour",
            Reason::KeyPointsMoved { .. } => "key_points_moved",
            Reason::LeftBehind { .. } => "left_behind",
            Reason::NotFormed { .. } => "not_formed",
            Reason::DetourDone { .. } => "detour_done",
            Reason::Wait { .. } => "wait",
            Reason::WaitOver => "wait_over",
            Reason::Failed { .. } => "failed",
            Reason::NewLeader { .. } => "new_leader",
            Reason::Overpowered { .. } => "overpowered",
            Reason::RunInto { .. } => "run_into",
            Reason::Stalled { .. } => "stalled",
        }
    }

    /// The reason as a JSON value: `{"kind": …, <numbers>}`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_and_numbers_agree() {
        let r = Reason::Collapse {
            obstacle: Some(1),
            obstacle_kind: Some("rectangle"),
            distance: 7.96,
            q_star: 8.0,
            corridor: Some(Corridor {
                width: 5.0,
                formation: 7.4,
                margin: 1.0,
            }),
            width: 5.0,
            lanes: 1,
        };
        assert_eq!(
            r.to_string(),
            "leader 8.0 m from obstacle 1 (rectangle) ≤ Q* = 8 m; corridor 5.0 m < formation 7.4 m + margin 1 m → line"
        );
        let j = r.to_json();
        assert_eq!(j["kind"], "collapse");
        assert_eq!(j["kind"], r.kind());
        assert_eq!(j["distance"], 7.96);
        assert_eq!(j["corridor"]["width"], 5.0);
        // A corridor too narrow with no obstacle near the leader (a swarm wider than the world's
        // corridor): said so, no index or distance made up.
        let r = Reason::Collapse {
            obstacle: None,
            obstacle_kind: None,
            distance: f64::INFINITY,
            q_star: 8.0,
            corridor: Some(Corridor {
                width: 145.5,
                formation: 145.0,
                margin: 1.0,
            }),
            width: 145.5,
            lanes: 24,
        };
        assert_eq!(
            r.to_string(),
            "no obstacle near the leader; corridor 145.5 m < formation 145.0 m + margin 1 m → column of 24 lanes"
        );
        let j = r.to_json();
        assert!(j["obstacle"].is_null() && j["distance"].is_null(), "{j}");
    }

    #[test]
    fn every_kind_matches_its_json_tag() {
        let stall = Stall {
            goal_distance: 20.0,
            before: 20.1,
            progress: 0.5,
            window: 300,
            at: Vec2::new(1.0, 2.0),
        };
        let all = [
            Reason::Start {
                agents: 4,
                given: false,
                tracker: "pso",
                shape: "rigid",
                world_grown: Some((
                    Bounds {
                        min: Vec2::ZERO,
                        max: Vec2::new(100.0, 60.0),
                    },
                    Bounds {
                        min: Vec2::new(-40.0, 0.0),
                        max: Vec2::new(100.0, 60.0),
                    },
                )),
                box_grown: Some((Vec2::splat(12.0), Vec2::splat(15.0))),
                edge_walls: 2,
            },
            Reason::Converged {
                what: Progress::Formed,
                shape: "rigid",
                max_error: 0.1,
                eps: 0.2,
                ticks: 10,
            },
            Reason::Restore {
                distance: None,
                threshold: 9.0,
                ticks: 10,
                shape: "rigid",
            },
            Reason::Arrived {
                tolerance: 0.2,
                eps: 0.2,
                ticks: 10,
                unsafe_way: Some(Unsafe {
                    collisions: 3,
                    auv_contacts: 0,
                    min_clearance: 0.31,
                    min_separation: 1.2,
                    auv_radius: 0.5,
                }),
            },
            Reason::RestoreAtGoal {
                tolerance: 0.2,
                all_past: false,
                shape: "wedge",
            },
            Reason::Escape {
                stall,
                escape: 1,
                of: 3,
                sub_goal: Vec2::ZERO,
            },
            Reason::NextSubGoal {
                sub_goal: Vec2::ZERO,
            },
            Reason::SubGoalDone {
                reached: false,
                window: 300,
            },
            Reason::Stalled {
                stall,
                escape_on: false,
                tried: 0,
            },
            Reason::Route {
                trigger: Trigger::Oscillation,
                corners: 3,
                length: 40.0,
                at: Vec2::ZERO,
                path: 30.0,
                progress: 2.0,
            },
            Reason::RouteDone,
            Reason::Reopened,
            Reason::Failed {
                auv: 0,
                at: Vec2::ZERO,
                led: true,
                left: 3,
            },
            Reason::NewLeader {
                from: 0,
                to: 2,
                distance: 1.0,
            },
            Reason::Overpowered {
                auv: 1,
                at: Vec2::ZERO,
                speed: 0.6,
                v_max: 0.5,
            },
            Reason::RunInto {
                obstacle: 2,
                auv: 1,
                speed: 0.6,
                v_max: 0.5,
            },
            Reason::Unreachable {
                need: 1.5,
                gap: 1.0,
                at: Vec2::ZERO,
                obstacles: (0, 1),
                edge: false,
            },
            Reason::Detour {
                auv: 3,
                error: 20.0,
                corners: 2,
            },
            Reason::NoDetour {
                auv: 3,
                error: 20.0,
                hull: 0.5,
            },
            Reason::KeyPointsMoved {
                obstacle: Some(1),
                obstacle_kind: Some("circle"),
                moved: 5,
                edge: 2,
                clearance: 1.8,
            },
            Reason::LeftBehind {
                auv: 3,
                error: 20.0,
                tries: 3,
            },
            Reason::NotFormed {
                auv: 3,
                error: 0.3,
                ticks: 3000,
                progress: 0.5,
            },
            Reason::DetourDone { auv: 3, error: 1.0 },
            Reason::Wait {
                auv: 3,
                error: 20.0,
                bound: 12.0,
            },
            Reason::WaitOver,
            Reason::Timeout {
                max_ticks: 100,
                goal_distance: 3.0,
                behind: 1,
                farthest: vec![(2, 0.5), (0, 0.3)],
                eps: 0.2,
                converge_ticks: 10,
            },
        ];
        let mut kinds = std::collections::BTreeSet::new();
        for r in all {
            assert_eq!(r.to_json()["kind"], r.kind(), "{r}");
            assert!(!r.to_string().is_empty());
            assert!(
                Reason::KINDS.contains(&r.kind()),
                "{} is not in KINDS",
                r.kind()
            );
            kinds.insert(r.kind());
        }
        // (Collapse is checked above.)
        kinds.insert("collapse");
        assert_eq!(
            kinds.len(),
            Reason::KINDS.len(),
            "every kind is listed once"
        );
    }
}
