//! Guidance beyond the field (ours; the `route` and `wait_bound` parameters): what keeps a run sound
//! in worlds nobody tuned, each step an event with its reason.
//!
//! - **The leader's route.** On a stall or an oscillation (`escape.rs` detects both) the leader key
//!   point follows a route planned for the line (`route.rs`), corner by corner, each corner a
//!   sub-goal of formula (2); an edit of the world while it does plans again on the next tick; a
//!   corner not reached in time plans again too. This is the escape's first choice when the route is
//!   on; the ring of virtual sub-goals (`escape`) is what remains of the paper-era escape.
//! - **Unreachable worlds.** When no route exists even for the line, the run ends `unreachable`,
//!   naming the narrowest gap on the widest way and the width the line needs — checked on the first
//!   tick and after every edit of the world, and when the leader's own plan finds no way.
//! - **Nobody left behind.** Every AUV is watched: one that has come no closer to its key point over
//!   a window while farther than half a spacing from it takes a route of its own (a detour), its
//!   target the detour's next corner until it is back; a tight plan (`Planner::plan_tight`) when
//!   no way keeps the margin, and a `no_detour` note when none fits at all.
//! - **On a route the leader goes straight**, corner to corner at `step_len` a tick: every leg was
//!   checked clear of the obstacles by the line's need, and the field that trapped it would only
//!   trap it again.
//! - **Formation feedback.** While an AUV is farther than `wait_bound` from its key point, the leader
//!   key point waits, so the group stays together (for at most three stall windows at a time: an
//!   AUV that cannot catch up does not hold the others for ever; its detours go on).

use super::obstacles::Slot;
use super::step::Stepper;
use super::world::World;
use super::{Phase, Reason, Trigger};
use crate::geometry::{Bounds, Vec2};
use crate::route::{self, widest_gap, NoRoute};

/// A detour corner counts as reached within this, m, once the next one is in sight.
const CORNER_REACH: f64 = 1.0;
/// Failed tries in a row (detours that brought an AUV no closer, plans that found no way) after
/// which an AUV left behind at the goal ends the run.
const GIVE_UP: u32 = 3;
/// A detour corner counts as reached within this, m, in any case.
const CORNER_CLOSE: f64 = 0.3;

fn length(from: Vec2, corners: &[Vec2]) -> f64 {
    let mut at = from;
    let mut l = 0.0;
    for c in corners {
        l += at.distance(*c);
        at = *c;
    }
    l
}

impl World {
    /// What a route for the line keeps clear each side: the hull plus the margin.
    fn line_need(&self) -> f64 {
        let p = self.params();
        p.auv_radius + p.route_margin
    }

    /// Plans the leader's route from where it is. Returns whether the leader now follows one (or
    /// the run has ended `unreachable`); `false` when the plan was too large to finish.
    pub(super) fn plan_leader(
        &mut self,
        st: &mut Stepper,
        trigger: Trigger,
        path: f64,
        progress: f64,
    ) -> bool {
        let need = self.line_need();
        let (from, to) = (self.formation.leader_key, self.setup.goal);
        let mut corners = std::mem::take(&mut self.guidance.route);
        let plan = plan_or_tight(
            &mut st.planner,
            &self.slots,
            self.setup.bounds,
            (from, to),
            need,
            &mut corners,
        );
        let g = &mut self.guidance;
        g.replan = false;
        match plan {
            Ok(()) => {
                g.route_next = 0;
                g.sub_goal = corners.first().copied();
                g.sub_goal_since = self.tick;
                g.clear_window();
                let reason = Reason::Route {
                    trigger,
                    corners: corners.len(),
                    length: length(from, &corners),
                    at: from,
                    path,
                    progress,
                };
                g.route = corners;
                self.record_event(self.phase, false, reason);
                true
            }
            Err(NoRoute::Blocked) => {
                g.route = corners;
                g.route.clear();
                g.sub_goal = None;
                self.end_if_unreachable(st, self.setup.bounds)
            }
            Err(NoRoute::TooLarge) => {
                g.route = corners;
                g.route.clear();
                false
            }
        }
    }

    /// Ends the run `unreachable` when there is no route for the line from the start either (the
    /// field may have pushed the leader into a pocket that a route from the start avoids), naming the
    /// widest way's narrowest gap, and that gap is narrower than the line (else the grid missed a
    /// way with little to spare, and the run goes on). Returns whether it did.
    fn end_if_unreachable(&mut self, st: &mut Stepper, bounds: Bounds) -> bool {
        if self.probe(st, self.setup.start.leader, bounds) != Err(NoRoute::Blocked) {
            return false;
        }
        let need = self.line_need();
        let (from, to) = (self.formation.leader_key, self.setup.goal);
        let h = (0.25 * need).max(0.1);
        let gap =
            widest_gap(&self.slots, bounds, from, to, h).unwrap_or_else(|| route::Gap::none(from));
        if gap.half >= need {
            // The widest way is wide enough: the planner's grid (coarse in a large world) missed
            // a way with little to spare. Not unreachable: the field goes on, and the stall
            // monitor with it.
            return false;
        }
        let reason = Reason::Unreachable {
            need: 2.0 * need,
            gap: 2.0 * gap.half.max(0.0),
            at: gap.at,
            obstacles: gap.obstacles,
            edge: gap.edge,
        };
        self.guidance.resume = Some(self.phase);
        self.record_event(Phase::Unreachable, true, reason);
        true
    }

    /// At the start of a run and after every edit of the world (with the route on): a world with no
    /// way for the line ends `unreachable` at once, before the leader has to find out.
    pub(super) fn check_reachable(&mut self, st: &mut Stepper) {
        if !std::mem::take(&mut self.guidance.check) || self.phase.is_final() {
            return;
        }
        let from = self.formation.leader_key;
        let grown = self.setup.bounds;
        // A world grown to hold the AUVs: a way must exist within the world as drawn too, or the
        // grown water could take the line round the end of a wall drawn from edge to edge where
        // no wall was kept beside it (while the leader, its start and the goal are in the drawn
        // world: edits may use the rest). The gap is named from the world as drawn, whose grid is
        // the finer.
        let s = &self.setup;
        let drawn = s.drawn.filter(|d| {
            [from, s.start.leader, s.goal]
                .iter()
                .all(|q| d.contains(*q))
        });
        let blocked =
            |w: &mut Self, st: &mut Stepper, b| w.probe(st, from, b) == Err(NoRoute::Blocked);
        if blocked(self, st, grown) || drawn.is_some_and(|d| blocked(self, st, d)) {
            self.end_if_unreachable(st, drawn.unwrap_or(grown));
        }
    }

    /// Whether a route for the line exists from `from` to the goal (planned, not followed).
    fn probe(&mut self, st: &mut Stepper, from: Vec2, bounds: Bounds) -> Result<(), NoRoute> {
        let need = self.line_need();
        let mut scratch = std::mem::take(&mut self.guidance.route_check);
        // Moving obstacles pass, and failed AUVs are not the world's: whether a way exists is a
        // question for the still world as drawn.
        let still: Vec<&Slot> = self
            .slots
            .iter()
            .filter(|s| s.mover().is_none() && s.wreck().is_none())
            .collect();
        let plan = plan_or_tight(
            &mut st.planner,
            &still,
            bounds,
            (from, self.setup.goal),
            need,
            &mut scratch,
        );
        scratch.clear();
        self.guidance.route_check = scratch;
        plan
    }

    /// Follows the leader's route, when there is one. Returns whether it did (the stall monitor then
    /// has nothing more to do this tick).
    pub(super) fn follow_route(&mut self, st: &mut Stepper) -> bool {
        if self.guidance.route.is_empty() {
            return false;
        }
        if self.guidance.replan {
            self.plan_leader(st, Trigger::Edit, 0.0, 0.0);
            return true;
        }
        let p = &self.setup.params;
        let q = self.formation.leader_key;
        let g = &mut self.guidance;
        let corner = g.route[g.route_next];
        // The route's last corner at the goal is reached only at the goal: handed back to the
        // field short of it, the leader can be held off it by an obstacle near the goal.
        let at_goal = g.route_next + 1 == g.route.len() && corner == self.setup.goal;
        let reach = if at_goal {
            p.goal_tolerance
        } else {
            (0.5 * p.spacing)
                .max(2.0 * p.step_len)
                .max(p.goal_tolerance)
        };
        if q.distance(corner) <= reach || g.route_next + 1 == g.route.len() && corner == q {
            g.route_next += 1;
            g.sub_goal_since = self.tick;
            if g.route_next == g.route.len() {
                g.route.clear();
                g.sub_goal = None;
                g.clear_window();
                self.record_event(self.phase, false, Reason::RouteDone);
            } else {
                g.sub_goal = Some(g.route[g.route_next]);
            }
            return true;
        }
        // A corner should be reached at the leader's speed, with room for the field's detours.
        let due = (3.0 * q.distance(corner) / p.step_len) as u64 + p.stall_window as u64;
        if self.tick - g.sub_goal_since > due && !g.waiting {
            if g.escapes < p.max_escapes {
                g.escapes += 1;
                self.plan_leader(st, Trigger::Late, 0.0, 0.0);
            } else {
                g.route.clear();
                g.sub_goal = None;
            }
        }
        true
    }

    /// After an edit: a world that was unreachable goes on from the phase it was in (the edit may
    /// have opened a way; if not, the next stall finds out).
    pub(super) fn reopen(&mut self) {
        if self.phase != Phase::Unreachable {
            return;
        }
        if let Some(phase) = self.guidance.resume.take() {
            self.guidance.escapes = 0;
            self.guidance.clear_window();
            self.record_event(phase, true, Reason::Reopened);
        }
    }

    /// Formation feedback: whether the leader key point waits this tick (an AUV farther than
    /// `wait_bound` from its key point), recording when waiting begins and ends.
    pub(super) fn formation_waits(&mut self) -> bool {
        let bound = self.params().wait_bound;
        if bound <= 0.0 || self.phase == Phase::Forming {
            return false;
        }
        let (auv, error) = self
            .swarm
            .errors
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0), |a, (i, e)| if e > a.1 { (i, e) } else { a });
        // Hysteresis: waiting begins beyond the bound and ends within three quarters of it. A wait
        // lasts at most three windows, and the next may begin only three windows after it ended:
        // an AUV that cannot catch up (its detours keep trying) does not hold the others for ever.
        let span = 3 * self.params().stall_window as u64;
        let since = self.tick - self.guidance.wait_since;
        let wait = if self.guidance.waiting {
            error > 0.75 * bound && since < span
        } else {
            error > bound && since >= span
        };
        if wait != self.guidance.waiting {
            self.guidance.waiting = wait;
            self.guidance.wait_since = self.tick;
            let reason = if wait {
                Reason::Wait { auv, error, bound }
            } else {
                Reason::WaitOver
            };
            self.record_event(self.phase, false, reason);
        }
        wait
    }

    /// Watches every AUV's progress towards its key point and gives a detour to one left behind.
    pub(super) fn watch_followers(&mut self, st: &mut Stepper) {
        let p = &self.setup.params;
        if !p.route || self.phase.is_final() {
            return;
        }
        // Help comes to an AUV farther than half a spacing from its key point that has not come
        // closer over a window.
        let (window, progress, bound) = (p.stall_window as u64, p.stall_progress, 0.5 * p.spacing);
        // One AUV needs room for its hull only (and half the margin), not the line's.
        let need = p.auv_radius + 0.5 * p.route_margin;
        let (radius, hull) = (p.auv_radius, p.auv_radius + p.d_min);
        // Tries count only while the formation holds at the goal: before, a key point that moved
        // on during a detour is no failure of it.
        let at_goal = self.at_goal();
        for i in 0..self.swarm.positions.len() {
            if self.has_failed(i) || self.key_covered(i) {
                continue;
            }
            let x = self.swarm.positions[i];
            let key = self.formation.key_points[self.formation.slot_of[i]];
            let e = x.distance(key);
            let f = &mut self.guidance.followers[i];
            if !f.route.is_empty() {
                // A corner near enough is passed once the next one is in the hull's sight, or when
                // close (tight routes out of a pocket have corners closer together than the reach).
                let d = x.distance(f.route[f.next]);
                if d <= CORNER_CLOSE
                    || d <= CORNER_REACH
                        && f.route
                            .get(f.next + 1)
                            .is_none_or(|c| route::clear_line(&self.slots, x, *c, hull))
                {
                    f.next += 1;
                }
                let late = self.tick - f.since > 4 * window;
                if f.next == f.route.len() || e < bound || late {
                    // A detour that brought it no closer is a failed try.
                    let failed = at_goal && e >= f.best - progress;
                    f.tries = if failed { f.tries + 1 } else { 0 };
                    f.route.clear();
                    f.best = e;
                    f.since = self.tick;
                    self.record_event(self.phase, false, Reason::DetourDone { auv: i, error: e });
                    if self.guidance.followers[i].tries >= GIVE_UP {
                        self.left_behind(i, e);
                        return;
                    }
                }
                continue;
            }
            if e < f.best - progress || e <= bound {
                f.best = e;
                f.since = self.tick;
                f.stuck = false;
                f.tries = 0;
                continue;
            }
            if self.tick - f.since < window {
                continue;
            }
            f.since = self.tick;
            let mut corners = std::mem::take(&mut f.route);
            let (slots, bounds) = (&self.slots, self.setup.bounds);
            // A way with room for the hull and half the margin; else one that squeezes out of
            // where it is (it got in, so its hull and the guard's d_min fit, at least at cell
            // centres); else one for the bare hull.
            let plan = st
                .planner
                .plan(slots, bounds, x, key, need, &mut corners)
                .or_else(|_| {
                    st.planner
                        .plan_tight(slots, bounds, x, key, hull, &mut corners)
                })
                .or_else(|_| {
                    st.planner
                        .plan_tight(slots, bounds, x, key, radius, &mut corners)
                });
            let f = &mut self.guidance.followers[i];
            if plan.is_ok() && !corners.is_empty() {
                f.next = 0;
                f.best = e;
                f.stuck = false;
                let reason = Reason::Detour {
                    auv: i,
                    error: e,
                    corners: corners.len(),
                };
                f.route = corners;
                self.swarm.pbest[i] = x;
                self.record_event(self.phase, false, reason);
            } else {
                f.route = corners;
                f.route.clear();
                f.tries = if at_goal { f.tries + 1 } else { 0 };
                if !f.stuck {
                    f.stuck = true;
                    let reason = Reason::NoDetour {
                        auv: i,
                        error: e,
                        hull,
                    };
                    self.record_event(self.phase, false, reason);
                }
                if self.guidance.followers[i].tries >= GIVE_UP {
                    self.left_behind(i, e);
                    return;
                }
            }
        }
    }

    /// Ends the run `stalled`: AUV `i`, `e` from its key point, has failed [`GIVE_UP`] tries in a
    /// row while the formation held at the goal (its key point stayed where it was: more tries
    /// would find what these found).
    fn left_behind(&mut self, i: usize, e: f64) {
        let tries = self.guidance.followers[i].tries;
        let reason = Reason::LeftBehind {
            auv: i,
            error: e,
            tries,
        };
        self.record_event(Phase::Stalled, true, reason);
    }

    /// The targets of AUVs on a detour: their detour's next corner instead of their key point.
    pub(super) fn apply_detours(&mut self) {
        for (t, f) in self
            .formation
            .targets
            .iter_mut()
            .zip(&self.guidance.followers)
        {
            if let Some(c) = f.route.get(f.next) {
                *t = *c;
            }
        }
    }

    /// The tracking errors of AUVs on a detour, measured to their key points (the tracker measured
    /// them to the corner it steered for).
    pub(super) fn detour_errors(&mut self) {
        for (i, f) in self.guidance.followers.iter().enumerate() {
            if !f.route.is_empty() {
                let key = self.formation.key_points[self.formation.slot_of[i]];
                self.swarm.errors[i] = self.swarm.positions[i].distance(key);
            }
        }
    }
}

/// A route for the line ([`route::Planner::plan`]); where the grid finds none, one with `need` at the
/// cells' centres ([`route::Planner::plan_tight`]): a gap as wide as the line needs but narrower than
/// the grid's slack on top is still a way (the widest way names it so, and the guard keeps the hulls
/// clear in it).
fn plan_or_tight<O: AsRef<crate::obstacle::Prepared>>(
    planner: &mut route::Planner,
    obstacles: &[O],
    bounds: crate::geometry::Bounds,
    (from, to): (Vec2, Vec2),
    need: f64,
    out: &mut Vec<Vec2>,
) -> Result<(), NoRoute> {
    match planner.plan(obstacles, bounds, from, to, need, out) {
        Err(NoRoute::Blocked) => planner.plan_tight(obstacles, bounds, from, to, need, out),
        other => other,
    }
}
