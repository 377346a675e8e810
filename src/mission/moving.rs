//! The moving world in the mission loop (beyond the paper; `current.rs`, `motion.rs`): each tick
//! the moving obstacles go to their poses first, then the current at each AUV is read for the
//! tracker's commands. Two things end or mark a run here, never silently:
//!
//! - an AUV where the current runs faster than `v_max` cannot hold its place: the run ends
//!   `stalled` with [`Reason::Overpowered`], naming the AUV, the speed and where;
//! - a moving obstacle that runs into an AUV (its hull reaches the AUV's, on the tick's relative
//!   path) is named by a [`Reason::RunInto`] note, once per contact; the touch is counted in
//!   `collisions` like any other.

use super::world::World;
use super::{Phase, Reason};
use crate::apf::swept_over;
use crate::geometry::Vec2;

impl World {
    /// Moves every moving obstacle to its pose at this tick and notes one that runs into an AUV.
    /// Returns whether any moved.
    pub(super) fn move_obstacles(&mut self) -> bool {
        let (tick, bounds) = (self.tick, self.setup.bounds);
        let r = self.setup.params.auv_radius;
        let v_max = self.setup.params.v_max;
        let mut any = false;
        for j in 0..self.slots.len() {
            if self.slots[j].mover().is_none() {
                continue;
            }
            let moved = self.slots[j].advance(tick, &bounds);
            any |= moved != Vec2::ZERO;
            let body = self.slots[j].body();
            let hit = (0..self.swarm.positions.len())
                .find(|&i| !self.has_failed(i) && swept_over(body, self.swarm.positions[i], r));
            let was = self.slots[j].touching();
            self.slots[j].set_touching(hit.is_some());
            if let (Some(auv), false) = (hit, was) {
                let reason = Reason::RunInto {
                    obstacle: j,
                    auv,
                    speed: moved.length(),
                    v_max,
                };
                self.record_event(self.phase, false, reason);
            }
        }
        any
    }

    /// The current at each AUV this tick into `out` (left empty in still water). Ends the run when
    /// it overpowers a working AUV.
    pub(super) fn read_current(&mut self, out: &mut Vec<Vec2>) {
        out.clear();
        let Some(c) = &self.setup.current else {
            return;
        };
        let v_max = self.setup.params.v_max;
        let tick = self.tick;
        out.extend(self.swarm.positions.iter().map(|x| c.at(*x, tick)));
        let over = (0..out.len()).find(|&i| !self.has_failed(i) && out[i].length() > v_max);
        if let Some(auv) = over {
            let reason = Reason::Overpowered {
                auv,
                at: self.swarm.positions[auv],
                speed: out[auv].length(),
                v_max,
            };
            self.record_event(Phase::Stalled, true, reason);
        }
    }
}
