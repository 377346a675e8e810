//! Random starts in the start box (Algorithm 2's step 1 begins from them), apart from each other
//! and clear of obstacles, for any number of AUVs.

use super::obstacles::Slot;
use super::points::PointGrid;
use crate::geometry::Vec2;
use crate::rng::SimRng;
use crate::scenario::Scenario;

/// Random starts in the scenario's start box: each at least 2.5·r_auv from the others and 2·r_auv
/// clear of obstacles when that can be found in 64 tries; when not, the try farthest from the
/// others (clear of obstacles if any was). The others are found through a grid of the box, so the
/// check holds for any N in a box with room for them.
pub(super) fn random_starts(s: &Scenario, slots: &[Slot], rng: &mut SimRng) -> Vec<Vec2> {
    let r = s.params.auv_radius;
    let apart = 2.5 * r;
    let (c, h) = (s.start.area_center, s.start.area_half);
    let mut out: Vec<Vec2> = Vec::with_capacity(s.agents);
    let mut grid = PointGrid::new(c - h, c + h, apart, s.agents);
    // A box with no room for them all apart (a file's point or line of starts) is the file's
    // choice: they start where they fall, and the grid (every start in a few cells) is not asked.
    let room = 4.0 * h.x * h.y >= s.agents as f64 * apart * apart;
    for _ in 0..s.agents {
        // (candidate, clear of obstacles, distance to the nearest other up to `apart`)
        let mut best: Option<(Vec2, bool, f64)> = None;
        for _ in 0..64 {
            let cand = Vec2::new(
                rng.range(c.x - h.x, c.x + h.x),
                rng.range(c.y - h.y, c.y + h.y),
            );
            let near = if room {
                grid.nearest(&out, cand, apart, usize::MAX)
            } else {
                apart
            };
            let clear = slots.iter().all(|o| {
                let b = o.body();
                b.distance_lower_bound(cand) >= 2.0 * r || b.distance(cand) >= 2.0 * r
            });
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
