//! Key points traded between neighbours of a filled shape (beyond the paper, whose AUVs each keep
//! one key point).
//!
//! Past its outline's size a shape is a lattice whose key points are only `2·r_auv + g_f` apart:
//! an AUV whose key point lies inside the formed part of the lattice cannot reach it through its
//! neighbours, and with fixed assignment it would press against them for ever. The AUVs are alike,
//! so two neighbours (a pair the separation finds close at the start of the tick) trade key points
//! when that shortens their summed squared distances to them (`k_i` AUV i's key point),
//!
//! ```text
//! |x_i − k_i|² + |x_j − k_j|² − |x_i − k_j|² − |x_j − k_i|²  >  s_f² / 4
//! ```
//!
//! (`s_f` the fill's pitch: two AUVs both nearly on their key points do not trade back and forth),
//! when the one farther from its key point is more than `s_f` from it (one nearer has nothing
//! between it and its key point: AUVs settling beside an obstacle, pushed off their key points by
//! its field, never trade) and the pair guard shortened its last step (it is walled off, not on its
//! way: a swarm on the move does not reshuffle), and when each sees the key point it takes (a
//! straight way clear of every obstacle by its hull: near an obstacle, a key point behind it is far,
//! however near it looks).
//!
//! A formed neighbour in the way takes over the key point behind it and steps on, and the blocked
//! AUV takes the one it stood on: the empty key point travels out to the AUV that wants it. A
//! formation moving as one (every AUV the same lag behind its key point) never gains by a trade, so
//! the shape holds. The leader keeps slot 0; a failed AUV and one on a detour of its own keep
//! theirs, and two in the passage's file keep their order in it. One in the file trades with one
//! out of it that it is beside (a formed AUV in the gap, corking it) by handing over its place in
//! the file: it takes the key point it stands by, and the other files on through the gap for the
//! far one. Each trade is one swap of `slot_of`, in the pairs' fixed order, so runs repeat.

use super::obstacles::sees;
use super::world::World;
use crate::scenario::Tracker;
use crate::separation::Separation;

impl World {
    /// Trades key points between neighbouring AUVs of a filled shape (the module's rule): the pairs
    /// `near` found at this tick's start, before the tracker steers for the targets. `filing` is
    /// scratch (which AUVs are in the passage). Returns how many pairs traded.
    pub(super) fn exchange_key_points(
        &mut self,
        near: &Separation,
        filing: &mut Vec<bool>,
    ) -> usize {
        let live = self.formation.live;
        if self.setup.tracker != Tracker::Pso || !self.setup.shape.fills(live) {
            return 0;
        }
        self.formation
            .passage
            .mark(self.swarm.positions.len(), filing);
        let pitch = self.setup.pitch();
        let least = 0.25 * pitch * pitch;
        let r = self.setup.params.auv_radius;
        let mut traded = 0;
        for q in near.near_pairs() {
            let (i, j) = (q.i as usize, q.j as usize);
            // Two in the file keep the file's order.
            if !self.may_trade(i) || !self.may_trade(j) || (filing[i] && filing[j]) {
                continue;
            }
            let (x, f) = (&self.swarm.positions, &mut self.formation);
            let (ki, kj) = (f.key_points[f.slot_of[i]], f.key_points[f.slot_of[j]]);
            // Only an AUV more than a pitch from its key point (one within a pitch has nothing
            // between them) and held back by the pair guard (walled off, not on its way) starts a
            // trade; AUVs settling by an obstacle never trade.
            let (ei, ej) = (x[i].distance_squared(ki), x[j].distance_squared(kj));
            let far = if ei >= ej { i } else { j };
            let held = self.swarm.held.get(far).is_some_and(|h| *h > 0);
            if ei.max(ej) <= pitch * pitch || !held {
                continue;
            }
            let gain = ei + ej - x[i].distance_squared(kj) - x[j].distance_squared(ki);
            // Straight-line distances mean nothing through an obstacle: each must see (a way
            // clear by its hull) the key point it takes; one that takes the place of an AUV in
            // the passage's file is led by the file instead.
            let takes = |k: usize, key| filing[k] || sees(&self.slots, x[k], key, r);
            if gain <= least || !takes(i, kj) || !takes(j, ki) {
                continue;
            }
            f.slot_of.swap(i, j);
            f.targets.swap(i, j);
            if filing[i] != filing[j] {
                let (from, to) = if filing[i] { (i, j) } else { (j, i) };
                f.passage.hand_over(from, to);
                (filing[from], filing[to]) = (false, true);
                // The one out of the file heads for its new key point, beside it.
                f.targets[from] = f.key_points[f.slot_of[from]];
            }
            for k in [i, j] {
                self.swarm.pbest[k] = self.swarm.positions[k];
                let watch = &mut self.guidance.followers[k];
                watch.best = self.swarm.positions[k].distance(self.formation.targets[k]);
                watch.since = self.tick;
            }
            traded += 1;
        }
        traded
    }

    /// Whether AUV `i` may trade its key point: live, not the leader, and not on a detour.
    fn may_trade(&self, i: usize) -> bool {
        i != self.formation.leader
            && i < self.swarm.positions.len()
            && !self.has_failed(i)
            && self
                .guidance
                .followers
                .get(i)
                .is_none_or(|f| f.route.is_empty())
    }
}
