//! The phase switches of Algorithm 2 (steps 4–6 and arrival), each recorded with its [`Reason`].

use super::obstacles::{clearance_at, ray};
use super::step::Stepper;
use super::world::World;
use super::{Corridor, Phase, Progress, Reason, Unsafe};
use crate::formation::{self, Shape};
use crate::geometry::{Planar, Vec2};

/// How far ahead a collapse looks for the narrowest part of the corridor: in quarters of Q* (three
/// Q*, so a gap as long as two Q* beyond the obstacle that triggered it is measured whole).
const LOOK_QUARTERS: usize = 12;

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
            let r = &self.record;
            let reason = Reason::Arrived {
                tolerance: p.goal_tolerance,
                eps,
                ticks: k,
                unsafe_way: (r.collisions + r.auv_contacts > 0).then_some(Unsafe {
                    collisions: r.collisions,
                    auv_contacts: r.auv_contacts,
                    min_clearance: r.min_clearance,
                    min_separation: r.min_separation,
                    auv_radius: p.auv_radius,
                }),
            };
            self.record_event(Phase::Arrived, true, reason);
            return;
        }
        let (near_j, near_d) = self.nearest.unwrap_or((usize::MAX, f64::INFINITY));
        let in_range = near_d <= p.influence_distance;
        let converged = |w: &World, what: Progress| Reason::Converged {
            what,
            shape: match what {
                Progress::LineFormed => w.formation.shape_now.name(),
                _ => w.setup.shape.name(),
            },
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
                let own = !self.formation.shape_now.is_column();
                let wings = if in_range || at_goal || !own {
                    None
                } else {
                    self.wings_meet()
                };
                if (in_range || wings.is_some()) && !at_goal && own {
                    let corridor = if in_range {
                        p.width_aware.then(|| self.corridor_need(st))
                    } else {
                        wings
                    };
                    if corridor.is_none_or(|c| c.too_narrow()) {
                        let q = self.formation.leader_key;
                        self.formation.past_dir = (self.setup.goal - q).unit_or_zero();
                        self.clear_run = 0;
                        self.collapse(st, (near_j, near_d), corridor);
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
                // A narrower part of the corridor ahead than the column was sized for: fewer lanes.
                let lanes = self.formation.shape_now.lanes();
                if lanes > 1 && near_d <= p.influence_distance && !at_goal {
                    let cap = p.influence_distance.max(self.formation.wing);
                    let width = self.lane_width_ahead(4, cap);
                    if self.lanes_for(width) < lanes {
                        self.collapse(st, (near_j, near_d), None);
                        return;
                    }
                }
                if self.phase == Phase::Transforming && self.converged() {
                    let reason = converged(self, Progress::LineFormed);
                    self.record_event(Phase::Line, true, reason);
                }
            }
            Phase::Arrived | Phase::Stalled | Phase::Unreachable => {}
        }
    }

    /// Switches to the widest column that fits the corridor ahead (the line if one lane), for the
    /// obstacle `near` (index, hull distance) in range.
    fn collapse(&mut self, st: &mut Stepper, near: (usize, f64), corridor: Option<Corridor>) {
        let (q_star, r) = (self.params().influence_distance, self.params().auv_radius);
        if !self.formation.shape_now.is_column() {
            let wing = self.formation.reach_across(r);
            self.formation.wing = if wing > q_star { wing } else { 0.0 };
        }
        let cap = q_star.max(self.formation.wing);
        let width = self.lane_width_ahead(LOOK_QUARTERS, cap);
        let lanes = self.lanes_for(width);
        let reason = Reason::Collapse {
            obstacle: self.slots.get(near.0).map(|_| near.0),
            obstacle_kind: self.slots.get(near.0).map(|s| s.obstacle().kind()),
            distance: near.1,
            q_star,
            corridor,
            width,
            lanes,
        };
        self.switch_shape(st, Shape::column(lanes));
        self.record_event(Phase::Transforming, true, reason);
    }

    /// The most lanes of the live AUVs that fit a free `width` (`formation::lanes_for`).
    fn lanes_for(&self, width: f64) -> usize {
        let p = self.params();
        let pitch = self.setup.pitch();
        formation::lanes_for(self.live(), width, pitch, p.auv_radius, p.width_margin)
    }

    /// The corridor ahead against the width the scenario's shape needs (width-aware switch).
    fn corridor_need(&self, st: &mut Stepper) -> Corridor {
        let p = self.params();
        let pitch = self.setup.pitch();
        (self.setup.shape).offsets_into(self.live(), pitch, &mut st.points);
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
        self.narrowest_ahead(4, self.params().influence_distance)
    }

    /// A formation wider than the leader's Q* reaches (its wings beyond Q* to a side) against the
    /// corridor ahead, measured as far to each side as the wings reach and the margin: `Some` when
    /// the corridor is narrower than the formation (it must collapse though the leader is clear).
    /// The formation's width here is twice its reach to the farther side of the leader's track (an
    /// echelon, all to one side, needs its reach on that side whichever side it is).
    fn wings_meet(&self) -> Option<Corridor> {
        let p = self.params();
        let f = &self.formation;
        let wing = f.reach_across(p.auv_radius);
        if wing <= p.influence_distance || self.slots.is_empty() {
            return None;
        }
        let corridor = Corridor {
            width: self.narrowest_ahead(4, wing + p.width_margin),
            formation: 2.0 * wing,
            margin: p.width_margin,
        };
        corridor.too_narrow().then_some(corridor)
    }

    /// The narrowest free width across the leader's heading at `quarters + 1` points a quarter of
    /// Q* apart from the leader key point on (each side capped at `cap`); `2·cap` where none is free.
    fn narrowest_ahead(&self, quarters: usize, cap: f64) -> f64 {
        self.narrowest_chord_ahead(quarters, cap, &[0.0])
    }

    /// The width the lanes of a column must fit: as [`World::narrowest_ahead`], the chord at each
    /// point also tilted every 15° up to ±75° from across the heading, so a gap slanted to the way
    /// is measured across itself (its width, to within 1 %), not across the heading (its width /
    /// cos of the slant).
    fn lane_width_ahead(&self, quarters: usize, cap: f64) -> f64 {
        let tilts: [f64; 11] =
            std::array::from_fn(|k| (k as f64 - 5.0) * std::f64::consts::FRAC_PI_6 / 2.0);
        self.narrowest_chord_ahead(quarters, cap, &tilts)
    }

    /// The narrowest free chord through `quarters + 1` points a quarter of Q* apart from the leader
    /// key point on, across the heading turned by each of `tilts` (each side capped at `cap`).
    fn narrowest_chord_ahead(&self, quarters: usize, cap: f64, tilts: &[f64]) -> f64 {
        let p = self.params();
        let ahead = Vec2::from_heading(self.formation.heading);
        let mut width = f64::INFINITY;
        for k in 0..=quarters {
            let o = self.formation.leader_key + ahead * (p.influence_distance * k as f64 / 4.0);
            if clearance_at(&self.slots, o) <= 0.0 {
                continue;
            }
            for &t in tilts {
                let side = if t == 0.0 {
                    ahead.perp()
                } else {
                    Vec2::from_heading(self.formation.heading + t).perp()
                };
                let w = ray(&self.slots, o, side, cap) + ray(&self.slots, o, -side, cap);
                width = width.min(w);
            }
        }
        if width.is_finite() {
            width
        } else {
            2.0 * cap
        }
    }
}
