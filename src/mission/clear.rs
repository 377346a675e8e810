//! Key points out of obstacles (ours; docs/METHOD.md §2): a key point that the shape puts inside an
//! obstacle, or so close to one that an AUV cannot settle on it, is moved out, so that no AUV
//! chases a point it cannot reach, en route or at the goal.
//!
//! An AUV settles where the tracker's pull balances its own repulsion `k_rep·F_rep` (formula 3),
//! so the clearance a key point needs is the hull distance at which that push is no more than the
//! mean pull of half of `eps` (`c2/2 · eps/2`), plus the hull: [`key_clearance`]. A key point with a
//! smaller signed distance to an obstacle moves along that obstacle's outward normal to it (a few
//! rounds, for a point between two obstacles); then the moved points and their neighbours are
//! pushed apart along the line between them to a spacing, in slot order, a few rounds (so the
//! points pressed onto one side of an obstacle keep their spacing), each push kept out of the
//! obstacles. The leader's key point is the field's and never moves here. Deterministic: slot
//! order, no hashing. A note names the obstacle that moved the most points, and how many, whenever
//! the set of moved points grows from none (`Reason::KeyPointsMoved`).

use super::obstacles::Slot;
use super::world::World;
use super::Reason;
use crate::apf;
use crate::geometry::Vec2;
use crate::params::Params;

/// Rounds of pushing a key point out of the obstacles, and of spacing the moved ones.
const ROUNDS: usize = 4;

/// Most key points near an obstacle that the spacing rounds look at pairwise (past it, the moved
/// points keep only their clearance).
const SPACED_AT_MOST: usize = 1024;

/// The centre clearance a key point needs from every obstacle (the module's docs), m.
pub fn key_clearance(p: &Params) -> f64 {
    let pull = 0.25 * p.c2 * p.eps();
    let push = |d: f64| p.k_rep * apf::repulsion_magnitude(d, p);
    let (mut lo, mut hi) = (p.d_min, p.influence_distance.max(p.d_min));
    if push(lo) <= pull {
        return p.auv_radius + lo;
    }
    for _ in 0..48 {
        let mid = 0.5 * (lo + hi);
        if push(mid) > pull {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    p.auv_radius + hi
}

/// The signed distance from `q` to the nearest obstacle within `reach`, with that obstacle's index
/// and outward normal.
fn nearest_surface(slots: &[Slot], q: Vec2, reach: f64) -> Option<(usize, f64, Vec2)> {
    let mut best: Option<(usize, f64, Vec2)> = None;
    for (j, o) in slots.iter().enumerate() {
        let b = o.body();
        if !b.within(q, reach) {
            continue;
        }
        let pr = b.probe(q);
        if pr.distance < reach && best.is_none_or(|(_, d, _)| pr.distance < d) {
            best = Some((j, pr.distance, pr.normal));
        }
    }
    best
}

/// `q` moved out to clearance `need` from every obstacle (a few rounds); the obstacle that moved it
/// first, if any.
fn push_out(slots: &[Slot], mut q: Vec2, need: f64) -> (Vec2, Option<usize>) {
    let mut first = None;
    for _ in 0..ROUNDS {
        match nearest_surface(slots, q, need) {
            Some((j, d, n)) if n.is_finite() => {
                first.get_or_insert(j);
                q += n * (need - d);
            }
            _ => break,
        }
    }
    (q, first)
}

/// The scratch of [`World::clear_key_points`], kept by the stepper.
#[derive(Clone, Debug, Default)]
pub(super) struct ClearScratch {
    /// The key points moved this tick.
    moved: Vec<usize>,
    /// The key points near an obstacle this tick.
    near: Vec<usize>,
    /// Key points moved per obstacle.
    most: Vec<usize>,
}

impl World {
    /// Moves the key points that lie within [`key_clearance`] of an obstacle out of it (slot 0, the
    /// leader's, and the failed AUVs' stay), and spaces them; notes a new episode of moved points.
    pub(super) fn clear_key_points(&mut self, scratch: &mut ClearScratch) {
        let ClearScratch { moved, near, most } = scratch;
        moved.clear();
        near.clear();
        if self.slots.is_empty() {
            self.formation.cleared = 0;
            return;
        }
        let p = &self.setup.params;
        let (need, s) = (key_clearance(p), p.spacing);
        let live = self.formation.live;
        // Room for every key point at once, so a steady-state step never grows them.
        moved.reserve(live);
        near.reserve(live);
        let f = &mut self.formation;
        most.clear();
        most.resize(self.slots.len(), 0);
        for k in 1..live {
            let q = f.key_points[k];
            if nearest_surface(&self.slots, q, need + s).is_none() {
                continue;
            }
            near.push(k);
            let (out, by) = push_out(&self.slots, q, need);
            if let Some(j) = by {
                f.key_points[k] = out;
                most[j] += 1;
                moved.push(k);
            }
        }
        if !moved.is_empty() && near.len() <= SPACED_AT_MOST {
            for _ in 0..ROUNDS {
                for a in 0..near.len() {
                    for b in a + 1..near.len() {
                        let (i, j) = (near[a], near[b]);
                        let d = f.key_points[j] - f.key_points[i];
                        let gap = d.length();
                        if gap >= s * (1.0 - 1e-9) || gap == 0.0 {
                            continue;
                        }
                        // The later slot gives way (slot order keeps it deterministic).
                        let pushed = f.key_points[j] + d / gap * (s - gap);
                        f.key_points[j] = push_out(&self.slots, pushed, need).0;
                    }
                }
            }
        }
        let count = moved.len();
        if count > 0 && f.cleared == 0 {
            let (j, _) = most
                .iter()
                .enumerate()
                .fold((0, 0), |a, (j, &m)| if m > a.1 { (j, m) } else { a });
            let reason = Reason::KeyPointsMoved {
                obstacle: j,
                obstacle_kind: self.slots[j].obstacle().kind(),
                moved: count,
                clearance: need,
            };
            f.cleared = count;
            self.record_event(self.phase, false, reason);
        } else {
            f.cleared = count;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_needs_a_clearance_its_gap_gives() {
        let p = Params::default();
        let c = key_clearance(&p);
        // More than the hull, less than the middle of the paper's 5 m gap.
        assert!(c > p.auv_radius && c < 2.5, "{c}");
        // At that hull distance the AUV's own push is the pull of half of eps.
        let push = p.k_rep * apf::repulsion_magnitude(c - p.auv_radius, &p);
        assert!((push - 0.25 * p.c2 * p.eps()).abs() < 1e-9, "{push}");
    }

    #[test]
    fn no_repulsion_needs_only_the_hull() {
        let p = Params {
            k_rep: 0.0,
            ..Params::default()
        };
        assert_eq!(key_clearance(&p), p.auv_radius + p.d_min);
    }
}
