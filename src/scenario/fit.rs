//! A scenario fitted to its AUVs ([`Scenario::fit`]): the start box grown to give each AUV room to
//! start in, and the world grown to hold the box and the formation at the start and at the goal.

use super::{Scenario, START_CELL_RADII};
use crate::geometry::{Planar, Vec2};
use crate::obstacle::Prepared;

impl Scenario {
    /// The start box and the world grown (never shrunk) to hold the AUVs and their formation: a
    /// start box too small for its AUVs grows (to give each a square of [`START_CELL_RADII`]·r_auv
    /// of free water, away from the goal), then the world grows to hold the box and the formation
    /// at the start and at the goal ([`Scenario::grow_for_formation`]), keeping the world as drawn
    /// in `drawn`. Every run starts from a scenario fitted so ([`crate::mission::World::new`]); a
    /// scenario that fits is left as it is (the presets all fit).
    pub fn fit(&mut self) {
        let before = self.bounds;
        if self.start.positions.is_none() {
            self.grow_start_box();
        }
        self.grow_for_formation();
        if self.bounds != before && self.drawn.is_none() {
            self.drawn = Some(before);
        }
    }

    /// The world grown (never shrunk) to hold the formation at the start (as it heads there) and at
    /// the goal (turned any way), with a hull to spare: the world's edge is a
    /// wall, and a shape that sticks out of it could neither form nor arrive.
    pub fn grow_for_formation(&mut self) {
        let n = self.agents;
        let mut offsets = Vec::new();
        self.shape
            .offsets_into(n, self.params.spacing, &mut offsets);
        let heading = self.initial_heading();
        let (c, s) = (libm::cos(heading), libm::sin(heading));
        let spare = Vec2::splat(self.params.auv_radius);
        let b = &mut self.bounds;
        for o in &offsets {
            let q = self.start.leader + o.rotate_cs(c, s);
            b.min = b.min.min(q - spare);
            b.max = b.max.max(q + spare);
        }
        // The formation arrives heading whichever way the leader's path ends: room for it turned
        // any way about the goal.
        let reach = offsets.iter().fold(0.0, |m: f64, o| m.max(o.length()));
        b.min = b.min.min(self.goal - spare - Vec2::splat(reach));
        b.max = b.max.max(self.goal + spare + Vec2::splat(reach));
    }

    /// The start box grown, when it is too small for its AUVs, to give each at least a square of
    /// side [`START_CELL_RADII`]·r_auv of free water (clear of the obstacles by two hulls, as a
    /// random start must be), so a large swarm does not start piled on itself: 10,000 AUVs need
    /// 22,500 m², more than the paper's 100 × 60 m, and crammed into less (or into the strip an
    /// obstacle over the box leaves) they would overlap from the first tick. It grows away from the
    /// goal (its side towards the goal stays, so the swarm does not start among the obstacles ahead,
    /// or past them): each side first at least one AUV's square (a point or a line of starts for two
    /// or more AUVs becomes a box), the short side towards the long one, then both in proportion;
    /// and the world grows to hold it (the obstacles and the goal stay where they are). A single
    /// AUV's box stays.
    fn grow_start_box(&mut self) {
        if self.agents < 2 {
            return;
        }
        let cell = START_CELL_RADII * self.params.auv_radius;
        let need = self.agents as f64 * cell * cell;
        let prepared: Vec<Prepared> = self.obstacles.iter().map(Prepared::new).collect();
        let clear = 2.0 * self.params.auv_radius;
        let (c0, h0) = (self.start.area_center, self.start.area_half);
        let u = Vec2::from_heading(self.initial_heading());
        let (mut c, mut h) = (c0, h0);
        // A few rounds: a box grown past an obstacle over it has more of its area free.
        for _ in 0..12 {
            let free = free_fraction(&prepared, c, h, clear);
            // (A box written out and read back holds what it held: its last bit is no reason to
            // grow.)
            if need <= 4.0 * h.x * h.y * free * (1.0 + 1e-9) {
                break;
            }
            // A side thinner than one AUV's square is made that wide first (a sliver of a box is
            // a line of starts), and the short side grows towards the long one (a sliver grown in
            // proportion would be a strip a kilometre long), then both grow in proportion: at once
            // in open water, at most twice a round where an obstacle covers part of the box (its
            // free share changes as the box grows past it).
            let h1 = h.max(Vec2::splat(0.5 * cell));
            let square = 0.5 * libm::sqrt(need / free.max(1.0 / 64.0));
            let h2 = h1.max(Vec2::splat(square.min(h1.x.max(h1.y))));
            let mut k = libm::sqrt((need / (4.0 * h2.x * h2.y * free.max(1.0 / 64.0))).max(1.0));
            if free < 1.0 {
                k = k.min(2.0);
            }
            h = h2 * k;
            c = c0 - (h - h0) * u;
        }
        if h == h0 {
            return;
        }
        self.bounds.min = self.bounds.min.min(c - h);
        self.bounds.max = self.bounds.max.max(c + h);
        self.start.area_half = h;
        self.start.area_center = c;
    }
}

/// The fraction of the box (centre `c`, half-size `h`) whose points are at least `clear` from
/// every obstacle, from an 8 × 8 grid of the cells' centres (1 for a box of no area whose centre is
/// clear, and for no obstacles).
fn free_fraction(obstacles: &[Prepared], c: Vec2, h: Vec2, clear: f64) -> f64 {
    if obstacles.is_empty() {
        return 1.0;
    }
    const K: usize = 8;
    let free = (0..K * K)
        .filter(|k| {
            let f = |i: usize| (2.0 * i as f64 + 1.0) / K as f64 - 1.0;
            let q = c + Vec2::new(f(k % K) * h.x, f(k / K) * h.y);
            obstacles.iter().all(|o| o.clear_by(q, clear))
        })
        .count();
    free as f64 / (K * K) as f64
}
