//! The passage (ours): when the shape is restored while some AUVs are still behind the obstacles
//! of the line episode (a line longer than the room past the gap, the leader already at the goal),
//! those AUVs do not head straight for their restored key points, through the obstacles. They
//! file through along the leader key point's own path, which passed: the first of them targets the
//! gate (the first point of that path half a spacing past the obstacles, hull included), the next
//! one spacing behind it along the path, and so on; each AUV past the obstacles leaves the file
//! for its key point, and the file moves up. The phase cannot end, nor the run arrive, while
//! anyone is in the file.
//!
//! Only a leader key point itself past the obstacles opens a passage (a goal in an obstacle's
//! shadow leaves none: the shape forms at the goal as it can, as before).
//!
//! "Past" is measured as the line episode measures it: along the goal direction fixed when the
//! line began, the AUV's hull beyond the farthest extent of every obstacle the leader met.

use super::world::World;
use crate::geometry::{Planar, Vec2};

/// AUVs filing through the passage.
#[derive(Clone, Debug, Default)]
pub(super) struct Passage {
    /// The AUVs not yet past, in the order they file (the line's order).
    pub waiting: Vec<usize>,
    /// The path they file along, from the gate backwards, and the arc length at each point.
    lane: Vec<(Vec2, f64)>,
    /// The direction "past" is measured along, and the obstacles' farthest extent along it.
    dir: Vec2,
    support: f64,
}

impl Passage {
    /// Whether an AUV at `x` with hull radius `r` is past the obstacles.
    fn past(&self, x: Vec2, r: f64) -> bool {
        x.dot(self.dir) - r > self.support
    }

    /// Whether anyone is still filing through.
    pub fn is_empty(&self) -> bool {
        self.waiting.is_empty()
    }

    /// The point `arc` metres behind the gate along the lane (straight on past its end).
    fn at(&self, arc: f64) -> Vec2 {
        let Some(&(gate, _)) = self.lane.first() else {
            return Vec2::ZERO;
        };
        let k = self.lane.partition_point(|(_, a)| *a < arc);
        if k == 0 {
            return gate;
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
        let s = self.params().spacing;
        let dir = self.formation.past_dir;
        let support = self
            .slots
            .iter()
            .filter(|o| o.met())
            .map(|o| o.body().support(dir))
            .fold(f64::NEG_INFINITY, f64::max);
        let mut passage = Passage {
            waiting: Vec::new(),
            lane: Vec::new(),
            dir,
            support,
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
            let need = (passage.waiting.len() + 1) as f64 * s;
            let mut arc = 0.0;
            let mut last = path[gate];
            for &p in &path[gate..] {
                arc += p.distance(last);
                last = p;
                passage.lane.push((p, arc));
                if arc > need {
                    break;
                }
            }
        }
        self.formation.passage = passage;
    }

    /// This tick's targets of the AUVs in the passage (after the key points' own).
    pub(super) fn passage_targets(&mut self) {
        let r = self.params().auv_radius;
        let s = self.params().spacing;
        let (positions, failed) = (&self.swarm.positions, &self.swarm.failed);
        let f = &mut self.formation;
        let (dir, support) = (f.passage.dir, f.passage.support);
        f.passage.waiting.retain(|&i| {
            !failed.get(i).copied().unwrap_or(false) && positions[i].dot(dir) - r <= support
        });
        for (j, &i) in f.passage.waiting.iter().enumerate() {
            f.targets[i] = f.passage.at(j as f64 * s);
        }
    }
}
