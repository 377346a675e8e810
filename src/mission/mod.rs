//! Algorithm 2, the mission loop (the paper's §2.3; `docs/METHOD.md` §5): the world's state, and the
//! stepper that advances it one tick at a time.
//!
//! ```text
//! forming → tracking → transforming → line → restoring → tracking → … → arrived   (or stalled)
//! ```
//!
//! - `forming`: the key points stand still at the start; the tracker brings the AUVs from their random
//!   starts onto the shape (Algorithm 2, step 1). Converged: every error below `eps` for K ticks.
//! - `tracking`: the leader key point advances by formula (4); outside every obstacle's influence its
//!   step is `step_len` towards the goal, inside it `step_len·F/|F|` with F the APF. The other key
//!   points follow from the offsets, rotated by the filtered heading `psi += a·wrap(new − psi)`, where a
//!   step more than 90° off the heading (the leader backing up in a trap) does not turn it (ours).
//! - When the leader key point comes within `Q*` of an obstacle (step 4; with `width_aware`, only where
//!   the corridor ahead is narrower than the formation) the virtual formation switches to the line:
//!   `transforming`, then `line` once the tracker has converged onto it (step 5).
//! - When the leader is farther than `Q* + hysteresis` from every obstacle for K ticks and every AUV is
//!   past the obstacles it met (along the goal direction fixed when the line began), the shape is
//!   restored: `restoring`, then `tracking` once converged (step 6).
//! - `arrived`: the leader key point is at the goal and the formation has converged.
//! - `stalled`: the leader's goal distance has not shrunk by `stall_progress` over `stall_window` ticks
//!   and no escape is left. A run that reaches `max_ticks` first ends as a timeout.
//!
//! Every switch is an [`Event`] whose [`Reason`] carries the numbers it was decided on (distances
//! against Q*, errors against eps, ticks, corridor widths); its `Display` gives the words.
//!
//! State is one value, [`World`], whose fields are private and grouped by concern (the swarm, the
//! virtual formation, the leader's guidance, the record); [`Stepper`] owns only scratch buffers and
//! advances a world (the shape of rapier's pipeline). Steady-state stepping allocates nothing.
//!
//! The files: `world` (the state and its accessors), `edit` (changes a user makes to a running
//! world), `step` (one tick), `transitions` (the phase switches), `escape` (stall detection and the
//! virtual sub-goal), `guide` (a route when the field fails, detours for AUVs left behind, the
//! formation waiting for them, unreachable worlds), `formation` (key points, shape switches, the
//! trail), `obstacles` (the obstacle slots and the queries over them), `starts` (random starts), `points` (a grid of points), `clear` (key points moved out of obstacles), `exchange` (neighbours of a filled shape trading key points), `passage` (AUVs still behind the
//! obstacles when the shape is restored file through along the leader's path), `reason` (why each event
//! happened), and beyond the paper `moving` (moving obstacles and the current each tick) and
//! `failure` (an AUV that fails, a new leader).

mod clear;
mod edit;
mod escape;
mod exchange;
mod failure;
mod formation;
mod guide;
mod moving;
mod obstacles;
mod passage;
mod points;
mod reason;
mod starts;
mod step;
mod transitions;
mod world;

pub use edit::Edit;
pub use obstacles::Slot;
pub use reason::{Corridor, Progress, Reason, Stall, Trigger, Unsafe, TIMEOUT_NAMES};
pub(crate) use step::fnv;
pub use step::Stepper;
pub(crate) use world::FNV_OFFSET;
pub use world::{Event, LeaderChange, World, MAX_EVENTS};

/// The phases of Algorithm 2, in the vocabulary used everywhere (engine, CLI, page, tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// PSO from random starts onto the shape at the start.
    Forming,
    /// Key points advance by formula (4); the shape is the scenario's.
    Tracking,
    /// The virtual formation has switched to the line; the AUVs are converging onto it.
    Transforming,
    /// In line, passing the obstacle area.
    Line,
    /// The shape is back; the AUVs are converging onto it.
    Restoring,
    /// At the goal, converged. Final.
    Arrived,
    /// No progress and no escape left. Final.
    Stalled,
    /// No route exists even for the line. Final.
    Unreachable,
}

impl Phase {
    /// Every phase, in the order of [`Phase::code`].
    pub const ALL: [Phase; 8] = [
        Phase::Forming,
        Phase::Tracking,
        Phase::Transforming,
        Phase::Line,
        Phase::Restoring,
        Phase::Arrived,
        Phase::Stalled,
        Phase::Unreachable,
    ];

    /// The phase's name.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Forming => "forming",
            Phase::Tracking => "tracking",
            Phase::Transforming => "transforming",
            Phase::Line => "line",
            Phase::Restoring => "restoring",
            Phase::Arrived => "arrived",
            Phase::Stalled => "stalled",
            Phase::Unreachable => "unreachable",
        }
    }

    /// The phase's number in the page's packed state: its index in [`Phase::ALL`].
    pub fn code(self) -> usize {
        Phase::ALL.iter().position(|&p| p == self).unwrap_or(0)
    }

    /// Whether the run has ended in this phase.
    pub fn is_final(self) -> bool {
        matches!(self, Phase::Arrived | Phase::Stalled | Phase::Unreachable)
    }

    /// The step of Algorithm 2 this phase carries out.
    pub fn algorithm_step(self) -> &'static str {
        match self {
            Phase::Forming => "1. form the initial shape at the start with the improved PSO",
            Phase::Tracking => "3. d > Q*: update the key points by formula (4) and track with PSO",
            Phase::Transforming => {
                "4. d ≤ Q*: plan the leader by APF and change the virtual formation to a line"
            }
            Phase::Line => "5. track the line with PSO through the obstacle area",
            Phase::Restoring => "6. past the obstacle area: restore the initial shape",
            Phase::Arrived => "done: the formation has reached the goal",
            Phase::Stalled => "stopped: the leader, or an AUV at the goal, cannot make progress",
            Phase::Unreachable => "stopped: no route to the goal, even in line",
        }
    }
}

/// How a run ended, or that it has not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Still going.
    Running,
    /// At the goal, converged.
    Arrived,
    /// No progress possible.
    Stalled,
    /// `max_ticks` reached first.
    Timeout,
    /// No route to the goal exists, even for the line.
    Unreachable,
    /// At the goal, converged, but with collisions or AUV contacts on the way: not a success.
    ArrivedUnsafe,
}

impl Outcome {
    /// Every outcome, in the order of [`Outcome::code`].
    pub const ALL: [Outcome; 6] = [
        Outcome::Running,
        Outcome::Arrived,
        Outcome::Stalled,
        Outcome::Timeout,
        Outcome::Unreachable,
        Outcome::ArrivedUnsafe,
    ];

    /// The outcome's name (`"arrived"`, `"arrived_unsafe"`, `"stalled"`, `"timeout"`,
    /// `"unreachable"` or `"running"`).
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Running => "running",
            Outcome::Arrived => "arrived",
            Outcome::Stalled => "stalled",
            Outcome::Timeout => "timeout",
            Outcome::Unreachable => "unreachable",
            Outcome::ArrivedUnsafe => "arrived_unsafe",
        }
    }

    /// The outcome's number in the page's packed state: its index in [`Outcome::ALL`].
    pub fn code(self) -> usize {
        Outcome::ALL.iter().position(|&o| o == self).unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_positions_in_all() {
        for (k, p) in Phase::ALL.iter().enumerate() {
            assert_eq!(p.code(), k);
        }
        for (k, o) in Outcome::ALL.iter().enumerate() {
            assert_eq!(o.code(), k);
        }
        assert!(Phase::ALL.iter().filter(|p| p.is_final()).count() == 3);
    }
}
