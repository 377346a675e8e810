//! Failures and a new leader (beyond the paper; its introduction names the leader–follower
//! method's weakness: when the leader fails, the formation fails).
//!
//! A failed AUV stops where it is and becomes a circular obstacle of radius `r_auv` (a slot of its
//! own, after the scenario's obstacles) that the others avoid like any other; the tracker no longer
//! moves it, and it no longer counts in the errors. The virtual formation re-forms for the AUVs left,
//! with the optimal assignment, its leader key point where it was (so the formation does not jump).
//! When the leader fails, the new leader is the live AUV nearest the leader key point, the lowest
//! index on a tie. Each is an event: [`Reason::Failed`] and [`Reason::NewLeader`].

use super::obstacles::Slot;
use super::step::Stepper;
use super::world::{LeaderChange, World};
use super::Reason;
use crate::error::Error;
use crate::params::Assignment;
use crate::scenario::{Tracker, MAX_FAILURES, VERSION};
use crate::vehicle::Failure;

impl World {
    /// Whether AUV `i`'s key point lies where a failed AUV's hull keeps it from going (within
    /// `r_auv + d_min + eps` of a wreck): it cannot reach it, so it counts in neither the
    /// convergence test nor the follower watch until its key point moves on. (A leader that fails
    /// while the formation forms leaves its wreck on the leader key point.)
    pub(super) fn key_covered(&self, i: usize) -> bool {
        if self.record.failed.is_empty() {
            return false;
        }
        let p = &self.setup.params;
        let key = self.formation.key_points[self.formation.slot_of[i]];
        let reach = p.auv_radius + p.d_min + p.eps();
        // Wrecks are the last slots (obstacles added later go before them).
        self.slots
            .iter()
            .rev()
            .take_while(|s| s.wreck().is_some())
            .any(|s| s.body().distance(key) < reach)
    }

    /// Fails AUV `i` now, as if the scenario scheduled it for the next tick (so a reset or a shared
    /// link runs the same): the page's "Fail this AUV". Refused, with nothing changed, for no such
    /// AUV, one failed already, the last one working, a run that has ended, or the SOM tracker.
    pub fn fail(&mut self, i: usize) -> Result<(), Error> {
        let n = self.agents();
        if i >= n {
            return Err(Error::field("auv", format!("no AUV {i}: there are {n}")));
        }
        if self.has_failed(i) {
            return Err(Error::field("auv", format!("AUV {i} has failed already")));
        }
        if self.live() <= 1 {
            return Err(Error::field(
                "auv",
                format!("AUV {i} is the last one working: at least one must be left"),
            ));
        }
        if self.setup.failures.len() >= MAX_FAILURES {
            return Err(Error::field(
                "failures",
                format!("at most {MAX_FAILURES} failures in a run"),
            ));
        }
        if self.is_done() {
            return Err(Error::field(
                "auv",
                "the run has ended: reset to run it again",
            ));
        }
        if self.setup.tracker != Tracker::Pso {
            return Err(Error::field(
                "failures",
                format!("needs the pso tracker, got {}", self.setup.tracker.name()),
            ));
        }
        self.setup.version = VERSION;
        self.setup.failures.push(Failure {
            auv: i,
            step: self.tick + 1,
        });
        self.fail_now(&mut Stepper::default(), i);
        Ok(())
    }

    /// Fails the AUVs the scenario schedules for this tick.
    pub(super) fn scheduled_failures(&mut self, st: &mut Stepper) {
        for k in 0..self.setup.failures.len() {
            let f = self.setup.failures[k];
            if f.step == self.tick && !self.has_failed(f.auv) {
                self.fail_now(st, f.auv);
            }
        }
    }

    fn fail_now(&mut self, st: &mut Stepper, i: usize) {
        let n = self.agents();
        let s = &mut self.swarm;
        if s.failed.is_empty() {
            s.failed = vec![false; n];
        }
        s.failed[i] = true;
        s.velocities[i] = crate::geometry::Vec2::ZERO;
        if let Some(v) = s.speeds.get_mut(i) {
            *v = 0.0;
        }
        let at = s.positions[i];
        self.slots
            .push(Slot::wreck_of(i, at, self.setup.params.auv_radius));
        self.record.failed.push(i);
        self.guidance.followers[i].route.clear();
        let f = &mut self.formation;
        f.live -= 1;
        let led = f.leader == i;
        let left = f.live;
        self.record_event(
            self.phase,
            false,
            Reason::Failed {
                auv: i,
                at,
                led,
                left,
            },
        );
        if led {
            let key = self.formation.leader_key;
            let (to, distance) = (0..n)
                .filter(|&k| !self.has_failed(k))
                .map(|k| (k, self.swarm.positions[k].distance(key)))
                .fold((i, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
            self.formation.leader = to;
            let reason = Reason::NewLeader {
                from: i,
                to,
                distance,
            };
            self.record.leader_changes.push(LeaderChange {
                step: self.tick,
                from: i,
                to,
                why: reason.to_string(),
            });
            self.record_event(self.phase, false, reason);
        }
        let shape = self.formation.shape_now.clone();
        self.reform(st, shape, Assignment::Optimal);
        self.refresh_view();
    }
}
