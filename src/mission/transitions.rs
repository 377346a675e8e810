//! The phase switches of Algorithm 2 (steps 4–6 and arrival), each recorded with its [`Reason`].

use super::obstacles::{clearance_at, ray};
use super::step::Stepper;
use super::world::World;
use super::{Corridor, Phase, Progress, Reason};
use crate::formation::{self, Shape};
use crate::geometry::{Planar, Vec2};

impl World {
    pub(super) fn transitions(&mut self, st: &mut Stepper) {
        let p = &self.setup.params;
        let eps = p.eps();
        let k = p.converge_ticks;
        let at_goal = self.at_goal();
        // Arrival is in the scenario's own shape: a formation still in line at the goal restores
        // first (below), the leader holding at the goal meanwhile.
        let in_own_shape = self.formation.shape_now == self.setup.shape;
        let settled = !matches!(self.phase, Phase::Forming | Phase::Restoring);
        let passed = self.formation.passage.is_empty();
        if at_goal && in_own_shape && self.converged() && settled && passed {
            let reason = Reason::Arrived {
                tolerance: p.goal_tolerance,
                eps,
                ticks: k,
            };
            self.record_event(Phase::Arrived, true, reason);
            return;
        }
        let (near_j, near_d) = self.nearest.unwrap_or((usize::MAX, f64::INFINITY));
        let in_range = near_d <= p.influence_distance;
        let converged = |w: &World, what: Progress| Reason::Converged {
            what,
            shape: w.setup.shape.name(),
            max_error: w.record.sample.max_error,
            eps,
            ticks: k,
        };
        match self.phase {
            Phase::Forming => {
                if self.converged() {
                    let reason = converged(self, Progress::Formed);
                    self.record_event(Phase::Tracking, true, reason);
                }
            }
            Phase::Tracking | Phase::Restoring => {
                // At the goal the formation stays as it is (it may have just restored there).
                if in_range && !at_goal && self.formation.shape_now != Shape::Line {
                    let corridor = p.width_aware.then(|| self.corridor_need(st));
                    if corridor.is_none_or(|c| c.too_narrow()) {
                        let reason = Reason::Collapse {
                            obstacle: near_j,
                            obstacle_kind: self
                                .slots
                                .get(near_j)
                                .map_or("", |s| s.obstacle().kind()),
                            distance: near_d,
                            q_star: p.influence_distance,
                            corridor,
                        };
                        let q = self.formation.leader_key;
                        self.formation.past_dir = (self.setup.goal - q).unit_or_zero();
                        self.clear_run = 0;
                        self.switch_shape(st, Shape::Line);
                        self.record_event(Phase::Transforming, true, reason);
                        return;
                    }
                }
                if self.phase == Phase::Restoring && self.converged() && passed {
                    let reason = converged(self, Progress::Restored);
                    self.record_event(Phase::Tracking, true, reason);
                }
            }
            Phase::Transforming | Phase::Line => {
                if near_d > p.influence_distance + p.hysteresis {
                    self.clear_run = self.clear_run.saturating_add(1);
                } else {
                    self.clear_run = 0;
                }
                // Past the obstacles with the leader clear of them (the paper's step 6); or at the
                // goal, once everyone is past them or the line has formed there, or has been
                // forming for a stall window since the switch (nothing left to wait for: the shape
                // then forms at the goal).
                let clear = self.clear_run >= k;
                let long = self.tick - self.phase_start >= p.stall_window as u64;
                let parked = at_goal && (self.phase == Phase::Line || self.converged() || long);
                if (clear || at_goal) && (self.all_past() || parked) && !in_own_shape {
                    let shape = self.setup.shape.clone();
                    let reason = if clear {
                        Reason::Restore {
                            distance: near_d.is_finite().then_some(near_d),
                            threshold: p.influence_distance + p.hysteresis,
                            ticks: k,
                            shape: shape.name(),
                        }
                    } else {
                        Reason::RestoreAtGoal {
                            tolerance: p.goal_tolerance,
                            all_past: self.all_past(),
                            shape: shape.name(),
                        }
                    };
                    self.open_passage();
                    self.slots.iter_mut().for_each(|s| s.set_met(false));
                    self.switch_shape(st, shape);
                    self.record_event(Phase::Restoring, true, reason);
                    return;
                }
                if self.phase == Phase::Transforming && self.converged() {
                    let reason = converged(self, Progress::LineFormed);
                    self.record_event(Phase::Line, true, reason);
                }
            }
            Phase::Arrived | Phase::Stalled | Phase::Unreachable => {}
        }
    }

    /// The corridor ahead against the width the scenario's shape needs (width-aware switch).
    fn corridor_need(&self, st: &mut Stepper) -> Corridor {
        let p = self.params();
        self.setup
            .shape
            .offsets_into(self.live(), p.spacing, &mut st.points);
        Corridor {
            width: self.corridor_width(),
            formation: formation::width(&st.points) + 2.0 * p.auv_radius,
            margin: p.width_margin,
        }
    }

    /// Every AUV past every obstacle met in this line episode, along the direction fixed when the
    /// line began.
    fn all_past(&self) -> bool {
        let r = self.params().auv_radius;
        let dir = self.formation.past_dir;
        let rear = self
            .swarm
            .positions
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.has_failed(*i))
            .map(|(_, x)| x.dot(dir))
            .fold(f64::INFINITY, f64::min)
            - r;
        self.slots
            .iter()
            .all(|o| !o.met() || o.body().support(dir) < rear)
    }

    /// The free width of the corridor ahead of the leader: the smallest left + right free distance
    /// (ray-marched through the signed distances) at five points from 0 to Q* ahead, capped at Q*.
    pub fn corridor_width(&self) -> f64 {
        let p = self.params();
        let cap = p.influence_distance;
        let ahead = Vec2::from_heading(self.formation.heading);
        let side = ahead.perp();
        let mut width = f64::INFINITY;
        for k in 0..5 {
            let o = self.formation.leader_key + ahead * (cap * k as f64 / 4.0);
            if clearance_at(&self.slots, o) <= 0.0 {
                continue;
            }
            let w = ray(&self.slots, o, side, cap) + ray(&self.slots, o, -side, cap);
            width = width.min(w);
        }
        if width.is_finite() {
            width
        } else {
            2.0 * cap
        }
    }
}
