//! A scenario fitted to its AUVs ([`Scenario::fit`]): the start box grown to give each AUV room to
//! start in, the world grown to hold the box and the formation at the start and at the goal, and
//! the old edge kept as a wall where an obstacle stands at it.

use super::{Scenario, MAX_OBSTACLES, START_CELL_RADII};
use crate::geometry::{Bounds, Planar, Vec2};
use crate::obstacle::{Obstacle, Prepared};

impl Scenario {
    /// The start box and the world grown (never shrunk) to hold the AUVs and their formation: a
    /// start box too small for its AUVs grows (to give each a square of [`START_CELL_RADII`]·r_auv
    /// of free water, away from the goal), then the world grows to hold the box and the formation
    /// at the start and at the goal ([`Scenario::grow_for_formation`]), keeping the world as drawn
    /// in `drawn`, and its old edge a wall beside the obstacles that stand at it
    /// (`Scenario::keep_edge_walls`). Every run starts from a scenario fitted so
    /// ([`crate::mission::World::new`]); a scenario that fits is left as it is (the presets all
    /// fit). Returns how many walls it added.
    pub fn fit(&mut self) -> usize {
        let before = self.bounds;
        if self.start.positions.is_none() {
            self.grow_start_box();
        }
        self.grow_for_formation();
        if self.bounds == before {
            return 0;
        }
        if self.drawn.is_none() {
            self.drawn = Some(before);
        }
        self.keep_edge_walls(before)
    }

    /// Where the world grew past its old edge (`before`), the edge is kept as a wall beside each
    /// still obstacle that stands within a column of two lanes (s + 2·(r_auv + route margin)) of
    /// it: a rectangle from the old edge to the new one, as long as the obstacle is along the edge
    /// (overlapping ones merged). So a wall drawn from edge to edge still closes the way, and a
    /// gap between an obstacle and the edge that a line or a column of two could pass stays as
    /// wide as it was drawn, for the route, the leader's field and the guard alike, while the rest
    /// of the new water is open. A wall is cut back along the edge to stay two hulls off the start
    /// box, and left out where it would come that near the AUVs' starts or the goal (the route's
    /// check still asks for a way within the world as drawn). Returns how many it added.
    fn keep_edge_walls(&mut self, before: Bounds) -> usize {
        let p = &self.params;
        let near = p.spacing + 2.0 * (p.auv_radius + p.route_margin);
        let keep_off = 2.0 * p.auv_radius;
        let bodies: Vec<Prepared> = (self.obstacles.iter().enumerate())
            .filter(|(j, _)| self.motions.iter().all(|m| m.obstacle != *j))
            .map(|(_, o)| Prepared::new(o))
            .collect();
        let b = self.bounds;
        let mut walls = Vec::new();
        for (axis, out) in [(0, -1.0), (0, 1.0), (1, -1.0), (1, 1.0)] {
            let (edge, far) = if out < 0.0 {
                (before.min[axis], b.min[axis])
            } else {
                (before.max[axis], b.max[axis])
            };
            if edge == far {
                continue;
            }
            let (dir, along) = (unit(axis) * out, unit(1 - axis));
            let mut spans: Vec<(f64, f64)> = (bodies.iter())
                .filter(|o| o.support(dir) >= out * edge - near)
                .map(|o| (-o.support(-along), o.support(along)))
                .map(|(lo, hi)| (lo.max(b.min[1 - axis]), hi.min(b.max[1 - axis])))
                .filter(|(lo, hi)| hi > lo)
                .collect();
            spans.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (lo, hi) in merged(spans) {
                let (a, z) = (edge.min(far), edge.max(far));
                let (min, max) = if axis == 0 {
                    (Vec2::new(a, lo), Vec2::new(z, hi))
                } else {
                    (Vec2::new(lo, a), Vec2::new(hi, z))
                };
                walls.push((Bounds { min, max }, 1 - axis));
            }
        }
        let mut added = 0;
        for (w, along) in walls {
            let Some(w) = self.beside_the_start_box(w, along, keep_off + 1e-6) else {
                continue;
            };
            if self.obstacles.len() >= MAX_OBSTACLES || self.near_the_swarm(&w, keep_off) {
                continue;
            }
            self.obstacles.push(Obstacle::Rectangle {
                center: (w.min + w.max) * 0.5,
                size: w.size(),
                angle: 0.0,
            });
            added += 1;
        }
        added
    }

    /// The wall `w` cut back along the edge (axis `along`) to stay `by` off the start box: the
    /// longer of its parts beside the box (`None` when neither is left). A wall clear of the box
    /// stays as it is.
    fn beside_the_start_box(&self, mut w: Bounds, along: usize, by: f64) -> Option<Bounds> {
        let (c, h) = (
            self.start.area_center,
            self.start.area_half + Vec2::splat(by),
        );
        let (lo, hi) = (c - h, c + h);
        if (0..2).any(|a| w.max[a] <= lo[a] || w.min[a] >= hi[a]) {
            return Some(w);
        }
        let before = lo[along] - w.min[along];
        let after = w.max[along] - hi[along];
        if before.max(after) <= 0.0 {
            return None;
        }
        if before >= after {
            w.max[along] = lo[along];
        } else {
            w.min[along] = hi[along];
        }
        Some(w)
    }

    /// Whether the rectangle `w` comes within `by` of the start box, the AUVs' given starts, the
    /// leader's start or the goal.
    fn near_the_swarm(&self, w: &Bounds, by: f64) -> bool {
        let st = &self.start;
        let near = |c: Vec2, h: Vec2| {
            let gap = ((c - (w.min + w.max) * 0.5).abs() - h - w.size() * 0.5).max(Vec2::ZERO);
            gap.length() < by
        };
        near(st.area_center, st.area_half)
            || near(st.leader, Vec2::ZERO)
            || near(self.goal, Vec2::ZERO)
            || (st.positions.iter().flatten()).any(|q| near(*q, Vec2::ZERO))
    }

    /// The world grown (never shrunk) to hold the formation at the start (as it heads there) and at
    /// the goal (turned any way), with a hull to spare: the world's edge is a
    /// wall, and a shape that sticks out of it could neither form nor arrive.
    pub fn grow_for_formation(&mut self) {
        let n = self.agents;
        let mut offsets = Vec::new();
        self.shape.offsets_into(n, self.pitch(), &mut offsets);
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

/// The unit vector along `axis` (0: x, 1: y).
fn unit(axis: usize) -> Vec2 {
    if axis == 0 {
        Vec2::X
    } else {
        Vec2::Y
    }
}

/// Spans sorted by their start, those that overlap or touch merged.
fn merged(spans: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(spans.len());
    for (lo, hi) in spans {
        match out.last_mut() {
            Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
            _ => out.push((lo, hi)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::{Motion, Path};
    use crate::scenario::preset;

    /// The paper's world with a wall at x = 50 from its bottom edge to y = 20, and `n` AUVs.
    fn walled(n: usize) -> Scenario {
        let mut s = preset("paper").unwrap();
        s.obstacles = vec![Obstacle::Rectangle {
            center: Vec2::new(50.0, 10.0),
            size: Vec2::new(2.0, 20.0),
            angle: 0.0,
        }];
        s.set_agents(n);
        s
    }

    #[test]
    fn the_old_edge_stays_a_wall_beside_an_obstacle_at_it_and_only_there() {
        let s = walled(400);
        let before = preset("paper").unwrap().bounds;
        assert!(s.bounds.min.y < before.min.y);
        assert_eq!(s.obstacles.len(), 2, "{:?}", s.obstacles);
        let wall = Prepared::new(&s.obstacles[1]);
        // Below the wall, from the old edge to the new one; not beside it.
        assert!(wall.distance(Vec2::new(50.0, 0.5 * (before.min.y + s.bounds.min.y))) < 0.0);
        assert!(wall.distance(Vec2::new(50.0, s.bounds.min.y + 0.01)) < 0.0);
        assert!(wall.distance(Vec2::new(53.0, before.min.y - 1.0)) > 0.0);
        assert!(wall.distance(Vec2::new(50.0, before.min.y + 0.5)) > 0.0);
    }

    #[test]
    fn a_fitted_world_fits_again_and_read_back_as_it_was() {
        for n in [2, 30, 400, 3000] {
            let s = walled(n);
            let mut again = s.clone();
            assert_eq!(again.fit(), 0, "{n}");
            assert_eq!(again, s, "{n}");
            let mut back = Scenario::from_json(&s.to_json()).unwrap();
            assert_eq!(back.fit(), 0, "{n}");
            assert_eq!(back, s, "{n}");
        }
    }

    #[test]
    fn no_wall_for_an_obstacle_off_the_edge_a_moving_one_or_over_the_start_box() {
        let mut s = preset("paper").unwrap();
        let mut base = s.clone();
        base.obstacles = vec![Obstacle::Circle {
            center: Vec2::new(50.0, 3.0),
            radius: 1.0,
        }];
        // 7 m off the edge: more than a column of two lanes.
        base.obstacles[0] = Obstacle::Circle {
            center: Vec2::new(50.0, 8.0),
            radius: 1.0,
        };
        s.obstacles = base.obstacles.clone();
        s.set_agents(400);
        assert_eq!(s.obstacles.len(), 1);
        // At the edge but moving.
        let mut s = base.clone();
        s.obstacles[0] = Obstacle::Circle {
            center: Vec2::new(50.0, 1.0),
            radius: 1.0,
        };
        s.version = 2;
        s.motions = vec![Motion {
            obstacle: 0,
            path: Path::Linear {
                velocity: Vec2::new(0.0, 0.05),
            },
        }];
        s.set_agents(400);
        assert_eq!(s.obstacles.len(), 1);
        // At the edge beside the start box (which grows past the edge).
        let mut s = base;
        s.start.leader = Vec2::new(10.0, 8.0);
        s.start.area_center = s.start.leader;
        s.obstacles[0] = Obstacle::Circle {
            center: Vec2::new(s.start.area_center.x + s.start.area_half.x - 1.0, 1.0),
            radius: 1.0,
        };
        s.set_agents(400);
        assert!(s.start.area_center.y - s.start.area_half.y < 0.0);
        assert_eq!(s.obstacles.len(), 1, "{:?}", s.obstacles);
    }

    #[test]
    fn a_wall_beside_the_start_box_is_cut_back_to_two_hulls_off_it() {
        let mut s = preset("paper").unwrap();
        s.start.leader = Vec2::new(10.0, 8.0);
        s.start.area_center = s.start.leader;
        let face = s.start.area_center.x + s.start.area_half.x;
        s.obstacles = vec![Obstacle::Rectangle {
            center: Vec2::new(face + 1.5, 5.0),
            size: Vec2::new(2.0, 10.0),
            angle: 0.0,
        }];
        s.set_agents(400);
        let (c, h) = (s.start.area_center, s.start.area_half);
        assert!(c.y - h.y < 0.0, "the box grew past the edge");
        assert_eq!(s.obstacles.len(), 2, "{:?}", s.obstacles);
        let wall = Prepared::new(&s.obstacles[1]);
        let r = s.params.auv_radius;
        // Two hulls off the box's face, to the wall's far side, and below the old edge.
        assert!(wall.distance(Vec2::new(c.x + h.x, c.y - h.y)) >= 2.0 * r - 1e-9);
        assert!(wall.distance(Vec2::new(face + 2.4, -1.0)) < 0.0);
        assert!(wall.distance(Vec2::new(face + 0.7, -1.0)) > 0.0);
    }
}
