//! Stalls and the virtual sub-goal escape (docs/METHOD.md §4; ours where the paper is silent).
//!
//! A stall: the leader key point's goal distance did not fall by `stall_progress` over the last
//! `stall_window` ticks (an APF local minimum, or an oscillation). Without `escape`, or with every
//! escape used, the run ends `stalled` with that reason. With it, the leader heads for a virtual
//! sub-goal: on rings of Q*, 2Q*, 3Q*, 4Q* around it (32 directions each) the nearest point it can
//! reach in a straight line that sees the goal; failing that, the farthest such point, the most open
//! first. A reached sub-goal that still does not see the goal chains to the next, up to four hops.

use super::obstacles::{clearance_at, sees};
use super::step::Stepper;
use super::world::World;
use super::{Phase, Reason, Stall, Trigger};
use crate::geometry::{wrap_angle, Planar, Vec2};
use crate::params::Params;

/// Sub-goals chained within one escape at most.
const MAX_HOPS: u32 = 4;

/// Stall windows the formation may go without its summed tracking error falling by
/// `stall_progress` before a run that does not form ends `stalled` (room for detours, four windows
/// each, to work).
pub const FORMING_WINDOWS: u64 = 10;

/// The leader's guidance beyond the field: the stall window and the escape in progress.
#[derive(Clone, Debug)]
pub(super) struct Guidance {
    /// The goal distance over the last `stall_window` ticks watched, a ring; `hist_oldest` is
    /// where its oldest entry is once full.
    pub goal_hist: Vec<f64>,
    pub hist_oldest: usize,
    /// Escapes begun so far.
    pub escapes: u32,
    /// Sub-goals chained in the current escape.
    pub hops: u32,
    /// The sub-goal, while escaping.
    pub sub_goal: Option<Vec2>,
    /// The tick the sub-goal was set.
    pub sub_goal_since: u64,
    /// The leader's route (`guide.rs`): its corners, and the next one.
    pub route: Vec<Vec2>,
    pub route_next: usize,
    /// An edit changed the world while a route was followed: plan again on the next tick.
    pub replan: bool,
    /// Check on the next tick whether the world still has a way for the line (at the start, and
    /// after an edit), with a buffer of its own.
    pub check: bool,
    pub route_check: Vec<Vec2>,
    /// The leader key point's path length so far, m, and its value over the last window (a ring
    /// beside `goal_hist`).
    pub leader_path: f64,
    pub path_hist: Vec<f64>,
    /// Whether the virtual formation is waiting for an AUV left behind, and since (or since the
    /// last wait ended).
    pub waiting: bool,
    pub wait_since: u64,
    /// Each AUV's progress towards its key point, and its detour.
    pub followers: Vec<Follower>,
    /// The phase an unreachable run was in (an edit may reopen it).
    pub resume: Option<Phase>,
    /// While forming: the smallest sum of the tracking errors so far, and the tick it last fell
    /// by `stall_progress`.
    pub form_best: f64,
    pub form_since: u64,
}

/// One AUV as the guide watches it.
#[derive(Clone, Debug, Default)]
pub(super) struct Follower {
    /// The smallest distance to its key point since `since`, m.
    pub best: f64,
    /// The tick `best` was last improved (or the watch restarted).
    pub since: u64,
    /// Its detour's corners (empty: none), and the next one.
    pub route: Vec<Vec2>,
    pub next: usize,
    /// Whether its last plan found no way (said once, until it comes closer).
    pub stuck: bool,
    /// Failed tries in a row: detours that brought it no closer, plans that found no way.
    pub tries: u32,
}

impl Guidance {
    pub fn new(p: &Params, agents: usize) -> Guidance {
        Guidance {
            goal_hist: Vec::with_capacity(p.stall_window as usize),
            hist_oldest: 0,
            escapes: 0,
            hops: 0,
            sub_goal: None,
            sub_goal_since: 0,
            route: Vec::new(),
            route_next: 0,
            replan: false,
            check: p.route,
            route_check: Vec::new(),
            leader_path: 0.0,
            path_hist: Vec::with_capacity(p.stall_window as usize),
            waiting: false,
            wait_since: 0,
            resume: None,
            form_best: f64::INFINITY,
            form_since: 0,
            followers: vec![
                Follower {
                    best: f64::INFINITY,
                    ..Follower::default()
                };
                agents
            ],
        }
    }

    /// Forgets the window (a new window length, or a sub-goal given up), keeping its memory.
    pub fn restart_window(&mut self, window: u32) {
        self.clear_window();
        self.goal_hist.reserve(window as usize);
        self.path_hist.reserve(window as usize);
    }

    /// Forgets the window's history.
    pub fn clear_window(&mut self) {
        self.goal_hist.clear();
        self.path_hist.clear();
        self.hist_oldest = 0;
    }

    /// Records this tick's goal distance (and the leader's path so far); once the window is full,
    /// returns both as they were `window` ticks ago.
    fn push(&mut self, window: u32, rho: f64) -> Option<(f64, f64)> {
        let w = window as usize;
        if self.goal_hist.len() < w {
            self.goal_hist.push(rho);
            self.path_hist.push(self.leader_path);
            return None;
        }
        // The ring fills in order from its start, so its oldest entry is the one after the newest
        // (indexing it by the tick instead compared with the wrong tick whenever the window began
        // at a tick that was no multiple of its length: a false stall in mid-stride).
        let idx = self.hist_oldest % w;
        self.hist_oldest = (idx + 1) % w;
        let old = (self.goal_hist[idx], self.path_hist[idx]);
        self.goal_hist[idx] = rho;
        self.path_hist[idx] = self.leader_path;
        Some(old)
    }
}

impl World {
    /// The stall monitor: runs every tick after the transitions (while forming, the forming watch).
    pub(super) fn stall_monitor(&mut self, st: &mut Stepper) {
        if self.phase == Phase::Forming {
            self.forming_watch();
            return;
        }
        if self.phase.is_final() {
            return;
        }
        if self.setup.params.route && self.follow_route(st) {
            return;
        }
        let p = &self.setup.params;
        let (window, progress) = (p.stall_window, p.stall_progress);
        let q = self.formation.leader_key;
        if let Some(sg) = self.guidance.sub_goal {
            let reach = (0.5 * p.spacing)
                .max(2.0 * p.step_len)
                .max(p.goal_tolerance);
            let reached = q.distance(sg) <= reach;
            let late = self.tick - self.guidance.sub_goal_since >= window as u64;
            if reached && self.guidance.hops < MAX_HOPS && !self.sees(sg, self.setup.goal) {
                if let Some(next) = self.pick_sub_goal(sg) {
                    let g = &mut self.guidance;
                    g.hops += 1;
                    g.sub_goal = Some(next);
                    g.sub_goal_since = self.tick;
                    let reason = Reason::NextSubGoal { sub_goal: next };
                    self.record_event(self.phase, false, reason);
                    return;
                }
            }
            if reached || late {
                self.guidance.sub_goal = None;
                self.guidance.clear_window();
                let reason = Reason::SubGoalDone { reached, window };
                self.record_event(self.phase, false, reason);
            }
            return;
        }
        let rho = q.distance(self.setup.goal);
        if rho <= p.goal_tolerance || self.guidance.waiting {
            // At the goal, or the formation waiting for an AUV: not a stall.
            self.guidance.clear_window();
            return;
        }
        let Some((before, path_then)) = self.guidance.push(window, rho) else {
            return;
        };
        let stalled = rho > before - progress;
        // An oscillation: progress, but along a path more than three times as long (ours; only with
        // the route on, so the paper's pure method is unchanged).
        let path = self.guidance.leader_path - path_then;
        let oscillating = p.route && path > 3.0 * (before - rho).max(progress);
        if !stalled && !oscillating {
            return;
        }
        let stall = Stall {
            goal_distance: rho,
            before,
            progress,
            window,
            at: q,
        };
        let (escape_on, max_escapes) = (p.escape, p.max_escapes);
        if p.route && self.guidance.escapes < max_escapes {
            let trigger = if stalled {
                Trigger::Stall
            } else {
                Trigger::Oscillation
            };
            self.guidance.escapes += 1;
            if self.plan_leader(st, trigger, path, before - rho) {
                return;
            }
        }
        let pick = if escape_on && self.guidance.escapes < max_escapes {
            self.pick_sub_goal(q)
        } else {
            None
        };
        if let Some(pick) = pick {
            let g = &mut self.guidance;
            g.escapes += 1;
            g.hops = 0;
            g.sub_goal = Some(pick);
            g.sub_goal_since = self.tick;
            g.clear_window();
            let reason = Reason::Escape {
                stall,
                escape: g.escapes,
                of: max_escapes,
                sub_goal: pick,
            };
            self.record_event(self.phase, false, reason);
        } else if stalled {
            let reason = Reason::Stalled {
                stall,
                escape_on,
                tried: self.guidance.escapes,
            };
            self.record_event(Phase::Stalled, true, reason);
        }
    }

    /// Whether an AUV can go straight from `a` to `b` with its hull at least the escape margin clear.
    fn sees(&self, a: Vec2, b: Vec2) -> bool {
        sees(&self.slots, a, b, self.escape_margin())
    }

    fn escape_margin(&self) -> f64 {
        let p = self.params();
        p.auv_radius + 0.25 * p.spacing
    }

    /// A virtual sub-goal seen from `from`: on rings of Q*…4Q*, the nearest point that sees the goal;
    /// failing that, the farthest point reached in a straight line, the most open first.
    fn pick_sub_goal(&self, from: Vec2) -> Option<Vec2> {
        let p = self.params();
        let goal = self.setup.goal;
        let to_goal = (goal - from).heading();
        let mut seeing: Option<(f64, Vec2)> = None;
        let mut far: Option<(f64, Vec2)> = None;
        for ring in 1..=4 {
            let l = ring as f64 * p.influence_distance;
            for k in 0..32 {
                let a = to_goal + std::f64::consts::TAU * k as f64 / 32.0;
                let c = from + Vec2::from_heading(a) * l;
                if !self.sees(from, c) {
                    continue;
                }
                if self.sees(c, goal) {
                    // Nearest first, then the smallest turn from the goal direction.
                    let turn = wrap_angle(a - to_goal).abs();
                    let score = l + turn;
                    if seeing.is_none_or(|(s, _)| score < s) {
                        seeing = Some((score, c));
                    }
                } else {
                    let score = l + clearance_at(&self.slots, c).min(l);
                    if far.is_none_or(|(s, _)| score > s) {
                        far = Some((score, c));
                    }
                }
            }
            if seeing.is_some() {
                break;
            }
        }
        seeing.or(far).map(|(_, c)| c)
    }
}

impl World {
    /// The forming watch: the leader holds while the shape forms, so the progress watched is the
    /// AUVs' own, the sum of their tracking errors. Without a fall of `stall_progress` for each AUV
    /// not yet within eps in [`FORMING_WINDOWS`] stall windows, the run ends `stalled`, naming the
    /// AUV farthest from its key point (a shape that cannot form does not burn the tick budget).
    fn forming_watch(&mut self) {
        let p = &self.setup.params;
        let (window, progress) = (p.stall_window as u64, p.stall_progress);
        let eps = p.eps();
        let (mut total, mut worst, mut behind) = (0.0, (0, 0.0), 0usize);
        for (i, &e) in self.swarm.errors.iter().enumerate() {
            if self.has_failed(i) {
                continue;
            }
            total += e;
            behind += usize::from(e >= eps);
            if e > worst.1 {
                worst = (i, e);
            }
        }
        let g = &mut self.guidance;
        // Progress is `stall_progress` for each AUV not yet within eps (the jitter of hundreds of
        // AUVs held in a jam sums to more than one AUV's progress); every AUV within eps is formed,
        // waiting out the K ticks.
        let fell = total < g.form_best - progress * behind.max(1) as f64;
        if behind == 0 || fell || !g.form_best.is_finite() {
            (g.form_best, g.form_since) = (total, self.tick);
            return;
        }
        let ticks = FORMING_WINDOWS * window;
        if self.tick - g.form_since >= ticks {
            let reason = Reason::NotFormed {
                auv: worst.0,
                error: worst.1,
                ticks,
                progress: progress * behind as f64,
            };
            self.record_event(Phase::Stalled, true, reason);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_reports_the_distance_a_window_ago() {
        let p = Params {
            stall_window: 10,
            ..Params::default()
        };
        // A window begun at any tick, 7 here (no multiple of its length): each push once full
        // returns the distance exactly a window before it.
        let mut g = Guidance::new(&p, 4);
        let rho = |t: u64| 100.0 - t as f64;
        for t in 7..17u64 {
            assert_eq!(g.push(10, rho(t)), None);
        }
        for t in 17..60u64 {
            assert_eq!(g.push(10, rho(t)), Some((rho(t - 10), 0.0)), "tick {t}");
        }
        g.restart_window(10);
        assert_eq!(g.push(10, 88.0), None);
    }
}
