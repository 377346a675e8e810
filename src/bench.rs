//! The step benchmark's clock (`shoal bench`): a world's ticks timed one by one and added up by the
//! phase each began in, so a run reports what a tick costs while the swarm forms, tracks, passes a
//! gap (transforming and in line or column) and restores, and the tick it formed at. A module of the
//! CLI, not of the library: the core never reads a clock.

use shoal::mission::{Phase, Stepper, World};
use std::time::Instant;

/// Ticks and time spent in one phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spent {
    /// Ticks that began in the phase.
    pub ticks: u64,
    /// Their time, ns.
    pub ns: f64,
}

impl Spent {
    /// ns per AUV-step over these ticks (`None` with none).
    pub fn per_auv_step(&self, agents: usize) -> Option<f64> {
        (self.ticks > 0).then(|| self.ns / (self.ticks as f64 * agents.max(1) as f64))
    }
}

/// What [`time_by_phase`] measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Forming, tracking, the gap (transforming and line), restoring: in that order.
    pub phases: [Spent; 4],
    /// All the ticks timed.
    pub total: Spent,
    /// The tick the shape first formed at (forming → tracking), if it did.
    pub formed_at: Option<u64>,
}

/// The names of [`PhaseTimes::phases`], in order.
pub const PHASE_GROUPS: [&str; 4] = ["forming", "tracking", "in the gap", "restoring"];

fn group(p: Phase) -> Option<usize> {
    match p {
        Phase::Forming => Some(0),
        Phase::Tracking => Some(1),
        Phase::Transforming | Phase::Line => Some(2),
        Phase::Restoring => Some(3),
        Phase::Arrived | Phase::Stalled | Phase::Unreachable => None,
    }
}

/// Steps `world` `steps` ticks (fewer if the run ends), timing each tick.
pub fn time_by_phase(world: &mut World, stepper: &mut Stepper, steps: u64) -> PhaseTimes {
    let mut t = PhaseTimes::default();
    for _ in 0..steps {
        if world.is_done() {
            break;
        }
        let before = world.phase();
        let t0 = Instant::now();
        stepper.step(world);
        let ns = t0.elapsed().as_nanos() as f64;
        if let Some(g) = group(before) {
            t.phases[g].ticks += 1;
            t.phases[g].ns += ns;
        }
        t.total.ticks += 1;
        t.total.ns += ns;
        if before == Phase::Forming && world.phase() != Phase::Forming && t.formed_at.is_none() {
            t.formed_at = Some(world.tick());
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_run_is_timed_in_every_phase_and_forms_once() {
        let mut w = World::new(shoal::scenario::preset("paper").unwrap()).unwrap();
        let t = time_by_phase(&mut w, &mut Stepper::new(), 100_000);
        assert!(w.is_done());
        let ticks: u64 = t.phases.iter().map(|p| p.ticks).sum();
        assert_eq!(ticks, t.total.ticks);
        assert_eq!(t.total.ticks, w.tick());
        assert!(t.phases.iter().all(|p| p.ticks > 0), "{t:?}");
        assert_eq!(t.formed_at, Some(t.phases[0].ticks));
    }
}
