//! Random starts in the start box (Algorithm 2's step 1 begins from them), apart from each other
//! and clear of obstacles, for any number of AUVs.

use super::obstacles::Slot;
use super::points::PointGrid;
use crate::assignment::banded;
use crate::geometry::{Planar, Vec2};
use crate::rng::SimRng;
use crate::scenario::Scenario;

/// Most tries for one start.
const MOST_TRIES: usize = 512;
/// How far apart two hulls must be, at least, not to touch at the start, m.
const TOUCH_GAP: f64 = 0.01;

/// Random starts in the scenario's start box (the part of it inside the world): each at least
/// 2.5·r_auv from the others and 2·r_auv clear of obstacles when that can be found in 64 tries;
/// when not (a box filled near the limit of random packing), the first later try whose hull
/// touches no other's, or after 512 tries the try farthest from the others (clear of obstacles if
/// any was). The others are found through a grid of the box, so the check holds for any N in a box
/// with room for them.
pub(super) fn random_starts(s: &Scenario, slots: &[Slot], rng: &mut SimRng) -> Vec<Vec2> {
    let r = s.params.auv_radius;
    let apart = 2.5 * r;
    // The box, within the world (its edge is a wall) by a hull.
    let inside = s.bounds.shrunk(r);
    let (lo, hi) = (
        inside.clamp(s.start.area_center - s.start.area_half),
        inside.clamp(s.start.area_center + s.start.area_half),
    );
    let (c, h) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
    let mut out: Vec<Vec2> = Vec::with_capacity(s.agents);
    let mut grid = PointGrid::new(c - h, c + h, apart, s.agents);
    // A box with no room for them all apart (a run's scenario is fitted, `Scenario::fit`, so only
    // a scenario built by hand and never fitted): they start where they fall, and the grid (every
    // start in a few cells) is not asked.
    let room = 4.0 * h.x * h.y >= s.agents as f64 * apart * apart;
    for _ in 0..s.agents {
        // (candidate, clear of obstacles, distance to the nearest other up to `apart`)
        let mut best: Option<(Vec2, bool, f64)> = None;
        for attempt in 0..MOST_TRIES {
            // After 64 tries without `apart` (a box packed near the limit of random packing),
            // more tries take the first clear of every hull (no contact at the start).
            if attempt >= 64 && best.is_some_and(|(_, c, near)| c && near > 2.0 * r + TOUCH_GAP) {
                break;
            }
            let cand = Vec2::new(
                rng.range(c.x - h.x, c.x + h.x),
                rng.range(c.y - h.y, c.y + h.y),
            );
            let near = if room {
                grid.nearest(&out, cand, apart, usize::MAX)
            } else {
                apart
            };
            let clear = slots.iter().all(|o| o.body().clear_by(cand, 2.0 * r));
            if near >= apart && clear {
                best = Some((cand, true, near));
                break;
            }
            if best.is_none_or(|(_, bc, bn)| (clear, near) > (bc, bn)) {
                best = Some((cand, clear, near));
            }
        }
        let pick = best.map_or(c, |b| b.0);
        grid.insert(out.len(), pick);
        out.push(pick);
    }
    out
}

/// From this many AUVs on (past every shape's outline, [`crate::formation::Shape::outline_size`]),
/// random starts are numbered to suit the slots ([`match_to_slots`]); fewer take the order they
/// were drawn in (the paper's: AUV i from the i-th start).
pub(super) const MATCHED_FROM: usize = 13;

/// Renumbers `starts` so that start i lies towards slot i's place at `offsets` (the leader's frame,
/// heading `heading` from `leader`), by [`crate::assignment::banded`]. The AUVs are alike, so this
/// only names them; it keeps fixed assignment's paths from crossing the whole swarm (a random
/// numbering sends each AUV through the crowd to a random slot, and the crowd jams).
pub(super) fn match_to_slots(starts: &mut [Vec2], offsets: &[Vec2], leader: Vec2, heading: f64) {
    let n = starts.len().min(offsets.len());
    if n < 2 {
        return;
    }
    let (c, s) = (libm::cos(heading), libm::sin(heading));
    let frame: Vec<Vec2> = starts[..n]
        .iter()
        .map(|p| (*p - leader).rotate_cs(c, -s))
        .collect();
    let mut from = Vec::new();
    banded(&frame, &offsets[..n], &mut from);
    let renumbered: Vec<Vec2> = from.iter().map(|&k| starts[k]).collect();
    starts[..n].copy_from_slice(&renumbered);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matched_starts_are_a_renumbering_that_shortens_the_paths() {
        let mut rng = SimRng::new(7);
        for n in [13, 50, 200, 1000] {
            let offsets: Vec<Vec2> = (0..n)
                .map(|k| Vec2::new(-((k / 10) as f64) * 3.0, (k % 10) as f64 * 3.0))
                .collect();
            let starts: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(-3.0 * (n / 10) as f64, 0.0), rng.range(0.0, 27.0)))
                .collect();
            let mut matched = starts.clone();
            match_to_slots(&mut matched, &offsets, Vec2::ZERO, 0.0);
            let key = |v: &[Vec2]| {
                let mut k: Vec<(u64, u64)> =
                    v.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect();
                k.sort_unstable();
                k
            };
            assert_eq!(key(&matched), key(&starts), "a permutation");
            let total =
                |v: &[Vec2]| -> f64 { v.iter().zip(&offsets).map(|(a, b)| a.distance(*b)).sum() };
            let ratio = total(&matched) / total(&starts);
            // The bands pair near with near: the paths shrink the more, the larger the swarm.
            assert!(ratio < if n < 50 { 0.8 } else { 0.5 }, "n {n}: {ratio:.2}");
        }
    }
}
