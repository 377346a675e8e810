//! The world's obstacles: one [`Slot`] per obstacle, holding the obstacle as the scenario gives it,
//! its prepared geometry, and what the mission remembers of it (whether the leader met it in this
//! line episode, and the vortex sense fixed on entering its influence). One vector of slots, so an
//! edit can never leave the parts out of step; and the queries the mission makes over them.

use crate::apf::{FieldObstacle, WithSense};
use crate::geometry::{Bounds, Vec2};
use crate::motion::{Mover, Path};
use crate::obstacle::{Obstacle, Prepared};

/// One obstacle of a world.
#[derive(Clone, Debug)]
pub struct Slot {
    obstacle: Obstacle,
    body: Prepared,
    met: bool,
    sense: i8,
    moving: Option<Box<Moving>>,
    wreck: Option<usize>,
}

/// A moving obstacle's pose at tick 0 and its mover.
#[derive(Clone, Debug)]
struct Moving {
    origin: Obstacle,
    mover: Mover,
    /// Touching an AUV at the last tick (a run-into is noted once per contact).
    touching: bool,
}

impl Slot {
    /// A slot for an obstacle (prepared here), not yet met.
    pub fn new(obstacle: Obstacle) -> Slot {
        Slot {
            body: Prepared::new(&obstacle),
            obstacle,
            met: false,
            sense: 0,
            moving: None,
            wreck: None,
        }
    }

    /// The slot of failed AUV `auv`: a circle of its hull where it stopped.
    pub(super) fn wreck_of(auv: usize, at: Vec2, r_auv: f64) -> Slot {
        Slot {
            wreck: Some(auv),
            ..Slot::new(Obstacle::Circle {
                center: at,
                radius: r_auv,
            })
        }
    }

    /// This obstacle, moving along `path` from where it is (obstacle `j` of a run seeded `seed`),
    /// its motion's clock starting at tick `since`.
    pub(super) fn moving(&self, path: Path, seed: u64, j: usize, since: u64) -> Slot {
        let origin = self.origin().clone();
        let mover = Mover::new(path, origin.center(), seed, j, since);
        Slot {
            moving: Some(Box::new(Moving {
                origin,
                mover,
                touching: false,
            })),
            ..self.replaced(self.obstacle.clone())
        }
    }

    /// The same obstacle standing still where it is now.
    pub(super) fn still(&self) -> Slot {
        Slot {
            moving: None,
            ..self.replaced(self.obstacle.clone())
        }
    }

    /// Moves the obstacle to its pose at `tick` (nothing for a still one). Returns how far it moved.
    pub(super) fn advance(&mut self, tick: u64, b: &Bounds) -> Vec2 {
        let Some(m) = &mut self.moving else {
            return Vec2::ZERO;
        };
        let c = m.mover.advance(tick, b);
        let before = self.body.center;
        self.obstacle = m.origin.translated(c - m.mover.start());
        self.body = Prepared::new(&self.obstacle);
        self.body.moved = self.body.center - before;
        self.body.moved
    }

    /// The obstacle as it is now (where its motion has taken it).
    pub fn obstacle(&self) -> &Obstacle {
        &self.obstacle
    }

    /// The obstacle where it was at tick 0 (as it is now, for a still one).
    pub fn origin(&self) -> &Obstacle {
        self.moving.as_ref().map_or(&self.obstacle, |m| &m.origin)
    }

    /// Its motion, if it moves.
    pub fn mover(&self) -> Option<&Mover> {
        self.moving.as_ref().map(|m| &m.mover)
    }

    /// Whether it touched an AUV at the last tick (moving obstacles only).
    pub(super) fn touching(&self) -> bool {
        self.moving.as_ref().is_some_and(|m| m.touching)
    }

    pub(super) fn set_touching(&mut self, on: bool) {
        if let Some(m) = &mut self.moving {
            m.touching = on;
        }
    }

    /// The AUV it is the wreck of, if it is one.
    pub fn wreck(&self) -> Option<usize> {
        self.wreck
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
    /// its vortex sense). A moving one keeps moving: its path moves with the obstacle's centre, and
    /// its pose at tick 0 takes the same change.
    pub(super) fn replaced(&self, obstacle: Obstacle) -> Slot {
        let moving = self.moving.as_ref().map(|m| {
            let d = obstacle.center() - self.obstacle.center();
            let back = m.origin.center() - self.obstacle.center();
            Box::new(Moving {
                origin: obstacle.translated(back),
                mover: m.mover.translated(d),
                touching: m.touching,
            })
        });
        Slot {
            met: self.met,
            sense: self.sense,
            moving,
            wreck: self.wreck,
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
