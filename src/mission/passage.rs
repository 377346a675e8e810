//! The passage (ours): when the shape is restored while some AUVs are still behind the obstacles
//! of the line episode (a line longer than the room past the gap, the leader already at the goal),
//! those AUVs do not head straight for their restored key points, through the obstacles. They
//! file through along the leader key point's own path, which passed, in the order they stand (the
//! farthest along first, sorted again each tick, so none has to pass another in the file, as a
//! column's lanes merge into it): the first of them targets the
//! gate (the first point of that path half a spacing past the obstacles, hull included), the next
//! one spacing behind it along the path, and so on. One not yet past whose key point is in straight
//! sight, clear by its hull (a key point beside the obstacles, not behind them), heads for it while
//! it has that sight, out of the file, and takes its place in the file again when it loses it; within
//! half a spacing of it, it is done with the passage. An AUV past the obstacles that sees its key
//! point (a straight way clear by its hull) leaves the file for it; one that does not walks on
//! along the path, a spacing ahead of where it is, until it does or reaches the leader key point.
//! The file moves up as they leave; while it does, those in it are waiting their turn, and the
//! watch that gives a detour to an AUV making no progress leaves them be. The phase cannot end,
//! nor the run arrive, while anyone is in the passage.
//!
//! Only a leader key point itself past the obstacles opens a passage (a goal in an obstacle's
//! shadow leaves none: the shape forms at the goal as it can, as before).
//!
//! "Past" is measured as the line episode measures it: along the goal direction fixed when the
//! line began, the AUV's hull beyond the farthest extent of every obstacle the leader met.

use super::obstacles::sees;
use super::world::World;
use crate::geometry::{Planar, Vec2};

/// AUVs filing through the passage.
#[derive(Clone, Debug, Default)]
pub(super) struct Passage {
    /// The AUVs not yet past, in the order they file (the line's order).
    pub waiting: Vec<usize>,
    /// The AUVs past the obstacles that do not see their key point yet: they walk on along the
    /// leader's path towards the leader key point until they do.
    walking: Vec<usize>,
    /// The leader key point's path back from it, with the arc length at each point, and the
    /// gate's arc length.
    lane: Vec<(Vec2, f64)>,
    gate: f64,
    /// The direction "past" is measured along, and the obstacles' farthest extent along it.
    dir: Vec2,
    support: f64,
}

impl Passage {
    /// Whether an AUV at `x` with hull radius `r` is past the obstacles.
    fn past(&self, x: Vec2, r: f64) -> bool {
        x.dot(self.dir) - r > self.support
    }

    /// Marks in `out` (`n` long, cleared first) the AUVs in the passage.
    pub fn mark(&self, n: usize, out: &mut Vec<bool>) {
        out.clear();
        out.resize(n, false);
        for &i in self.waiting.iter().chain(&self.walking) {
            if let Some(m) = out.get_mut(i) {
                *m = true;
            }
        }
    }

    /// Gives AUV `from`'s place in the passage to AUV `to` (the key-point exchange).
    pub fn hand_over(&mut self, from: usize, to: usize) {
        for i in self.waiting.iter_mut().chain(&mut self.walking) {
            if *i == from {
                *i = to;
            }
        }
    }

    /// Whether anyone is still filing through.
    pub fn is_empty(&self) -> bool {
        self.waiting.is_empty() && self.walking.is_empty()
    }

    /// The arc length of the point of `lane` nearest to `x`.
    fn arc_near_in(lane: &[(Vec2, f64)], x: Vec2) -> f64 {
        lane.iter()
            .fold((f64::INFINITY, 0.0), |best, &(p, a)| {
                let d = p.distance_squared(x);
                if d < best.0 {
                    (d, a)
                } else {
                    best
                }
            })
            .1
    }

    /// The point `arc` metres behind the leader key point along the lane (straight on past its end).
    fn at(&self, arc: f64) -> Vec2 {
        let Some(&(lead, _)) = self.lane.first() else {
            return Vec2::ZERO;
        };
        let k = self.lane.partition_point(|(_, a)| *a < arc);
        if k == 0 {
            return lead;
        }
        let (a, sa) = self.lane[k - 1];
        if let Some(&(b, sb)) = self.lane.get(k) {
            return a.lerp_monotonic(b, (arc - sa) / (sb - sa));
        }
        let n = self.lane.len();
        let back = if n >= 2 {
            (self.lane[n - 1].0 - self.lane[n - 2].0).unit_or_zero()
        } else {
            -self.dir
        };
        a + back * (arc - sa)
    }
}

impl World {
    /// Opens the passage as the shape is restored: the live AUVs behind the obstacles met, in the
    /// line's order (by slot, before the switch), and the leader's path back from the gate.
    pub(super) fn open_passage(&mut self) {
        let r = self.params().auv_radius;
        let s = self.setup.pitch();
        let dir = self.formation.past_dir;
        let support = self
            .slots
            .iter()
            .filter(|o| o.met())
            .map(|o| o.body().support(dir))
            .fold(f64::NEG_INFINITY, f64::max);
        let mut passage = Passage {
            dir,
            support,
            ..Passage::default()
        };
        // Only a leader past the obstacles leaves a path to file along (with the goal in an
        // obstacle's shadow nobody can be past it, and the shape forms at the goal as it can).
        if support.is_finite() && passage.past(self.formation.leader_key, r) {
            let f = &self.formation;
            passage.waiting = (0..self.swarm.positions.len())
                .filter(|&i| !self.has_failed(i) && !passage.past(self.swarm.positions[i], r))
                .collect();
            passage.waiting.sort_by_key(|&i| f.slot_of[i]);
        }
        if !passage.waiting.is_empty() {
            // The gate: the oldest point of the leader's latest run past the obstacles by half a
            // spacing more than a hull; the lane goes back from it along the path.
            let clear = |p: Vec2| p.dot(dir) - r - 0.5 * s > support;
            let path: Vec<Vec2> = std::iter::once(self.formation.leader_key)
                .chain(self.formation.trail.newest_first())
                .collect();
            let gate = path.iter().take_while(|p| clear(**p)).count().max(1) - 1;
            let mut arc = 0.0;
            let mut last = path[0];
            for (k, &p) in path.iter().enumerate() {
                arc += p.distance(last);
                last = p;
                passage.lane.push((p, arc));
                if k == gate {
                    passage.gate = arc;
                }
                if k > gate && arc > passage.gate + (passage.waiting.len() + 1) as f64 * s {
                    break;
                }
            }
        }
        self.formation.passage = passage;
    }

    /// This tick's targets of the AUVs in the passage (after the key points' own): those not past
    /// file behind the gate; one past that sees its key point (a straight way clear by its hull)
    /// leaves for it; one past that does not walks on along the lane, a spacing ahead of where it
    /// is, until it does or reaches the leader key point.
    pub(super) fn passage_targets(&mut self) {
        let r = self.params().auv_radius;
        let s = self.setup.pitch();
        let (positions, failed) = (&self.swarm.positions, &self.swarm.failed);
        let slots = &self.slots;
        let f = &mut self.formation;
        let pass = &mut f.passage;
        let (dir, support) = (pass.dir, pass.support);
        let targets = &f.targets;
        let live = |i: usize| !failed.get(i).copied().unwrap_or(false);
        let sees_key = |i: usize| sees(slots, positions[i], targets[i], r);
        let in_file = pass.waiting.len();
        let mut k = 0;
        while k < pass.waiting.len() {
            let i = pass.waiting[k];
            if !live(i) || positions[i].dot(dir) - r > support {
                pass.waiting.remove(k);
                if live(i) && !sees_key(i) {
                    pass.walking.push(i);
                }
            } else if positions[i].distance(targets[i]) <= 0.5 * s && sees_key(i) {
                // At its key point beside the obstacles: done with the passage.
                pass.waiting.remove(k);
            } else {
                k += 1;
            }
        }
        // The file moved up: those still in it are waiting their turn, not stuck (the watch on
        // their progress starts again, and no detour takes them out of the file meanwhile).
        if pass.waiting.len() < in_file {
            for &i in &pass.waiting {
                let watch = &mut self.guidance.followers[i];
                (watch.since, watch.tries) = (self.tick, 0);
            }
        }
        let lane = &pass.lane;
        let arc_of = |i: usize| Passage::arc_near_in(lane, positions[i]);
        pass.walking
            .retain(|&i| live(i) && !sees_key(i) && arc_of(i) > 0.5 * s);
        // The file in the order its AUVs stand, the farthest along first (stable, so a tie keeps
        // last tick's order): no two of them have to pass each other in it, as a column's lanes
        // merge into one file.
        let along = |i: usize| positions[i].dot(dir);
        f.passage
            .waiting
            .sort_by(|&a, &b| along(b).total_cmp(&along(a)));
        // One not past with a straight way to its key point (beside the obstacles, not behind
        // them) heads for it while it has that way, and keeps no place in the file meanwhile.
        // Its place in the file, or, when that is out of its sight (the file's way bends round an
        // obstacle between them), a spacing on along the lane from where it is.
        let mut j = 0;
        for &i in &f.passage.waiting {
            if !sees(slots, positions[i], f.targets[i], r) {
                let place = f.passage.at(f.passage.gate + j as f64 * s);
                f.targets[i] = if sees(slots, positions[i], place, r) {
                    place
                } else {
                    let arc = Passage::arc_near_in(&f.passage.lane, positions[i]);
                    f.passage.at((arc - s).max(f.passage.gate))
                };
                j += 1;
            }
        }
        for &i in &f.passage.walking {
            let ahead = (Passage::arc_near_in(&f.passage.lane, positions[i]) - s).max(0.0);
            f.targets[i] = f.passage.at(ahead);
        }
    }
}
