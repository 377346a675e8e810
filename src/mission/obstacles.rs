//! The world's obstacles: one [`Slot`] per obstacle, holding the obstacle as the scenario gives it,
//! its prepared geometry, and what the mission remembers of it (whether the leader met it in this
//! line episode, and the vortex sense fixed on entering its influence). One vector of slots, so an
//! edit can never leave the parts out of step; and the queries the mission makes over them.

use crate::apf::{FieldObstacle, WithSense};
use crate::geometry::Vec2;
use crate::obstacle::{Obstacle, Prepared};

/// One obstacle of a world.
#[derive(Clone, Debug)]
pub struct Slot {
    obstacle: Obstacle,
    body: Prepared,
    met: bool,
    sense: i8,
}

impl Slot {
    /// A slot for an obstacle (prepared here), not yet met.
    pub fn new(obstacle: Obstacle) -> Slot {
        Slot {
            body: Prepared::new(&obstacle),
            obstacle,
            met: false,
            sense: 0,
        }
    }

    /// The obstacle as the scenario gives it.
    pub fn obstacle(&self) -> &Obstacle {
        &self.obstacle
    }

    /// Its geometry, prepared for queries.
    pub fn body(&self) -> &Prepared {
        &self.body
    }

    /// Whether the leader met it (came within its influence) in the current line episode.
    pub fn met(&self) -> bool {
        self.met
    }

    pub(super) fn set_met(&mut self, met: bool) {
        self.met = met;
    }

    /// A slot for `obstacle` that keeps this slot's memory (an edited obstacle stays met, and keeps
    /// its vortex sense).
    pub(super) fn replaced(&self, obstacle: Obstacle) -> Slot {
        Slot {
            met: self.met,
            sense: self.sense,
            ..Slot::new(obstacle)
        }
    }

    /// The vortex sense the leader fixed on entering its influence (0 outside it).
    pub fn sense(&self) -> i8 {
        self.sense
    }
}

impl AsRef<Prepared> for Slot {
    fn as_ref(&self) -> &Prepared {
        &self.body
    }
}

impl FieldObstacle for Slot {
    fn sense_mut(&mut self) -> &mut i8 {
        &mut self.sense
    }
}

/// The slots' geometry with a copy of their vortex senses: the leader's field evaluated without
/// changing the world (a preview, the view after an edit).
pub(super) fn dry_run(slots: &[Slot]) -> Vec<WithSense<'_>> {
    slots
        .iter()
        .map(|s| WithSense {
            body: &s.body,
            sense: s.sense,
        })
        .collect()
}

/// The smallest signed distance from `q` to any obstacle (infinite with none).
pub(super) fn clearance_at(slots: &[Slot], q: Vec2) -> f64 {
    slots
        .iter()
        .map(|o| o.body.distance(q))
        .fold(f64::INFINITY, f64::min)
}

/// How far from `from` along the unit `dir` the first obstacle lies (sphere-traced through the
/// signed distances), at most `max`.
pub(super) fn ray(slots: &[Slot], from: Vec2, dir: Vec2, max: f64) -> f64 {
    let mut t = 0.0;
    for _ in 0..64 {
        let d = clearance_at(slots, from + dir * t);
        if d < 1e-3 || t >= max {
            break;
        }
        t += d;
    }
    t.min(max)
}

/// Whether a disc of radius `margin` can go straight from `a` to `b` without touching an obstacle
/// (the route planner's sight test).
pub(super) fn sees(slots: &[Slot], a: Vec2, b: Vec2, margin: f64) -> bool {
    crate::route::clear_line(slots, a, b, margin)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(x: f64, y: f64, r: f64) -> Slot {
        Slot::new(Obstacle::Circle {
            center: Vec2::new(x, y),
            radius: r,
        })
    }

    #[test]
    fn queries_see_every_slot() {
        let slots = [circle(10.0, 0.0, 2.0), circle(0.0, 10.0, 1.0)];
        assert_eq!(clearance_at(&slots, Vec2::ZERO), 8.0);
        assert!((ray(&slots, Vec2::ZERO, Vec2::X, 50.0) - 8.0).abs() < 2e-3);
        assert_eq!(ray(&slots, Vec2::ZERO, -Vec2::X, 50.0), 50.0);
        assert!(!sees(&slots, Vec2::ZERO, Vec2::new(20.0, 0.0), 0.5));
        assert!(sees(&slots, Vec2::ZERO, Vec2::new(5.0, 0.0), 0.5));
        assert_eq!(clearance_at(&[], Vec2::ZERO), f64::INFINITY);
    }

    #[test]
    fn a_slot_keeps_its_obstacle_and_memory_together() {
        let mut s = circle(0.0, 0.0, 1.0);
        assert!(!s.met() && s.sense() == 0);
        *s.sense_mut() = -1;
        s.set_met(true);
        let moved = s.obstacle().translated(Vec2::X);
        let t = Slot::new(moved);
        assert_eq!(t.body().distance(Vec2::new(3.0, 0.0)), 1.0);
        assert!(s.met() && s.sense() == -1 && !t.met() && t.sense() == 0);
    }
}
