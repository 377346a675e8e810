//! Stalls and the virtual sub-goal escape (docs/METHOD.md §4; ours where the paper is silent).
//!
//! A stall: the leader key point's goal distance did not fall by `stall_progress` over the last
//! `stall_window` ticks (an APF local minimum, or an oscillation). Without `escape`, or with every
//! escape used, the run ends `stalled` with that reason. With it, the leader heads for a virtual
//! sub-goal: on rings of Q*, 2Q*, 3Q*, 4Q* around it (32 directions each) the nearest point it can
//! reach in a straight line that sees the goal; failing that, the farthest such point, the most open
//! first. A reached sub-goal that still does not see the goal chains to the next, up to four hops.

use super::obstacles::{clearance_at, sees};
use super::world::World;
use super::{Phase, Reason, Stall};
use crate::geometry::{wrap_angle, Planar, Vec2};
use crate::params::Params;

/// Sub-goals chained within one escape at most.
const MAX_HOPS: u32 = 4;

/// The leader's guidance beyond the field: the stall window and the escape in progress.
#[derive(Clone, Debug)]
pub(super) struct Guidance {
    /// The goal distance over the last `stall_window` ticks, a ring indexed by tick.
    pub goal_hist: Vec<f64>,
    /// Escapes begun so far.
    pub escapes: u32,
    /// Sub-goals chained in the current escape.
    pub hops: u32,
    /// The sub-goal, while escaping.
    pub sub_goal: Option<Vec2>,
    /// The tick the sub-goal was set.
    pub sub_goal_since: u64,
}

impl Guidance {
    pub fn new(p: &Params) -> Guidance {
        Guidance {
            goal_hist: Vec::with_capacity(p.stall_window as usize),
            escapes: 0,
            hops: 0,
            sub_goal: None,
            sub_goal_since: 0,
        }
    }

    /// Forgets the window (a new window length, or a sub-goal given up), keeping its memory.
    pub fn restart_window(&mut self, window: u32) {
        self.goal_hist.clear();
        self.goal_hist.reserve(window as usize);
    }

    /// Records this tick's goal distance; once the window is full, returns the distance `window`
    /// ticks ago.
    fn push(&mut self, tick: u64, window: u32, rho: f64) -> Option<f64> {
        let w = window as usize;
        if self.goal_hist.len() < w {
            self.goal_hist.push(rho);
            return None;
        }
        let idx = (tick as usize) % w;
        let old = self.goal_hist[idx];
        self.goal_hist[idx] = rho;
        Some(old)
    }
}

impl World {
    /// The stall monitor: runs every tick after the transitions, outside forming.
    pub(super) fn stall_monitor(&mut self) {
        if self.phase == Phase::Forming || self.phase.is_final() {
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
                self.guidance.goal_hist.clear();
                let reason = Reason::SubGoalDone { reached, window };
                self.record_event(self.phase, false, reason);
            }
            return;
        }
        let rho = q.distance(self.setup.goal);
        if rho <= p.goal_tolerance {
            self.guidance.goal_hist.clear();
            return;
        }
        let Some(before) = self.guidance.push(self.tick, window, rho) else {
            return;
        };
        let stalled = rho > before - progress;
        if !stalled {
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
            g.goal_hist.clear();
            let reason = Reason::Escape {
                stall,
                escape: g.escapes,
                of: max_escapes,
                sub_goal: pick,
            };
            self.record_event(self.phase, false, reason);
        } else {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_reports_the_distance_a_window_ago() {
        let p = Params {
            stall_window: 10,
            ..Params::default()
        };
        let mut g = Guidance::new(&p);
        for t in 1..=10u64 {
            assert_eq!(g.push(t, 10, 100.0 - t as f64), None);
        }
        // Tick 11 overwrites the slot of tick 1 (index 11 % 10 = 1, which held tick 2's value).
        assert_eq!(g.push(11, 10, 89.0), Some(98.0));
        g.restart_window(10);
        assert_eq!(g.push(12, 10, 88.0), None);
    }
}
