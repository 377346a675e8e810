//! The virtual formation as the mission moves it (the paper's §2.1 and formula 4): the leader key
//! point and the filtered heading, the offsets in force (at once, or blended by the smooth morph),
//! which AUV tracks which key point, the switch between shapes, and the `trail` option's path.

use super::clear::ClearMemo;
use super::passage::Passage;
use super::step::Stepper;
use super::world::World;
use crate::assignment::banded;
use crate::formation::Shape;
use crate::geometry::{smoothstep, Planar, Vec2};
use crate::params::{Assignment, Params};
use crate::scenario::Scenario;
use crate::scenario::MAX_OPTIMAL_AGENTS;
use std::sync::Arc;

/// Most points of the leader key point's path kept for the `trail` option.
const TRAIL_CAPACITY: usize = 8192;

/// The virtual formation's state.
#[derive(Clone, Debug)]
pub(super) struct Formation {
    /// The leader key point `Tar_0`.
    pub leader_key: Vec2,
    /// The filtered heading `psi`, rad.
    pub heading: f64,
    /// The shape it has now (the scenario's, or the line).
    pub shape_now: Shape,
    /// `slot_of[i]`: the key point AUV i tracks.
    pub slot_of: Vec<usize>,
    /// Key points `Tar_k`, by slot.
    pub key_points: Vec<Vec2>,
    /// `targets[i] = key_points[slot_of[i]]`.
    pub targets: Vec<Vec2>,
    /// The offsets the formation is heading for, by slot.
    pub offsets_to: Vec<Vec2>,
    /// The dashed lines of the shape now (pairs of slots), kept (a filled shape's take a sort) and
    /// shared by the world's copies (the timeline's snapshots).
    pub edges: Arc<[(usize, usize)]>,
    /// The offsets a morph started from.
    pub offsets_from: Vec<Vec2>,
    /// The tick the last morph began.
    pub morph_start: u64,
    /// The goal direction fixed when the line began: "past the obstacles" is measured along it.
    pub past_dir: Vec2,
    /// The leader key point's recent path (the `trail` option's followers, and the passage's lane).
    pub trail: Trail,
    /// AUVs filing through the passage after a restore (`passage.rs`).
    pub passage: Passage,
    /// How many key points were moved out of obstacles last tick, and where (`clear.rs`).
    pub cleared: usize,
    pub clear_memo: ClearMemo,
    /// How far the wings of the shape that last collapsed reach to either side of the leader's track
    /// (with the hull), m, if farther than Q*: the obstacles within it and Q* of the leader key point
    /// are met (`all_past`) as the column passes. 0 for a shape the leader's Q* covers.
    pub wing: f64,
    /// The AUV that leads (tracks slot 0): AUV 0 until it fails.
    pub leader: usize,
    /// The AUVs still working: slots `0..live` are the shape's key points; a failed AUV's slot
    /// (from `live` on, in the order they failed) is where it lies.
    pub live: usize,
}

impl Formation {
    /// The formation at the start of a scenario: its shape, heading towards the goal.
    pub fn new(s: &Scenario) -> Formation {
        let n = s.agents;
        let p = &s.params;
        let mut offsets_to = Vec::with_capacity(n);
        let edges = s.shape.layout_into(n, s.pitch(), &mut offsets_to);
        Formation {
            leader_key: s.start.leader,
            heading: s.initial_heading(),
            shape_now: s.shape.clone(),
            slot_of: (0..n).collect(),
            key_points: vec![Vec2::ZERO; n],
            targets: vec![Vec2::ZERO; n],
            offsets_from: offsets_to.clone(),
            offsets_to,
            edges: edges.into(),
            morph_start: 0,
            past_dir: (s.goal - s.start.leader).unit_or_zero(),
            trail: Trail::new(TRAIL_CAPACITY.min(trail_need(n, s.pitch(), p))),
            passage: Passage::default(),
            cleared: 0,
            clear_memo: ClearMemo::default(),
            wing: 0.0,
            leader: 0,
            live: n,
        }
    }

    /// The offsets in force at `tick` (mid-morph they blend the two shapes), into `out`.
    pub fn offsets_now(&self, tick: u64, morph_ticks: u32, out: &mut Vec<Vec2>) {
        out.clear();
        let m = morph_ticks;
        if m == 0 || tick >= self.morph_start + m as u64 {
            out.extend_from_slice(&self.offsets_to);
        } else {
            let t = smoothstep((tick - self.morph_start) as f64 / m as f64);
            for (a, b) in self.offsets_from.iter().zip(&self.offsets_to) {
                out.push(a.lerp_monotonic(*b, t));
            }
        }
    }

    /// How far the key points in force reach to either side of the leader's track, with the hull `r`.
    pub fn reach_across(&self, r: f64) -> f64 {
        self.offsets_to
            .iter()
            .fold(0.0, |m: f64, o| m.max(o.y.abs()))
            + r
    }

    /// Re-scales the offsets for a new spacing (a parameter edit mid-run).
    pub fn respace(&mut self, spacing: f64) {
        let n = self.live;
        let mut o = Vec::with_capacity(n);
        self.edges = self.shape_now.layout_into(n, spacing, &mut o).into();
        self.offsets_from.clone_from(&o);
        self.offsets_to = o;
        self.clear_memo.forget();
    }

    /// Column followers on the leader key point's past path: slot k at the arc length its row is
    /// behind (k·spacing in the line), its lane across the path there.
    fn trail_key_points(&mut self) {
        let n = self.live.min(self.offsets_to.len());
        let arc = |k: usize| -self.offsets_to[k].x;
        let across = |k: usize| self.offsets_to[k].y;
        let mut k = 1;
        let mut walked = 0.0;
        let mut cur = self.leader_key;
        let mut back = Vec2::from_heading(self.heading) * -1.0;
        for prev in self.trail.newest_first() {
            if k >= n {
                break;
            }
            let seg = cur.distance(prev);
            let dir = if seg > 0.0 { (prev - cur) / seg } else { back };
            while k < n && walked + seg >= arc(k) {
                let t = if seg > 0.0 {
                    (arc(k) - walked) / seg
                } else {
                    0.0
                };
                self.key_points[k] = beside(cur.lerp_monotonic(prev, t), dir, across(k));
                k += 1;
            }
            if seg > 0.0 {
                back = (prev - cur) / seg;
            }
            walked += seg;
            cur = prev;
        }
        while k < n {
            self.key_points[k] = beside(cur + back * (arc(k) - walked), back, across(k));
            k += 1;
        }
    }
}

/// The point `across` to the left of `on` (the track running back along `back`).
fn beside(on: Vec2, back: Vec2, across: f64) -> Vec2 {
    if across == 0.0 {
        on
    } else {
        on - back.perp() * across
    }
}

/// A ring buffer of the leader key point's path, fixed in size when the run begins. A step back
/// along the way it came (an oscillation, the leader settling at the goal) takes the path back
/// instead of adding to it, so the path is where the formation can trail, not how far the leader
/// has jittered.
#[derive(Clone, Debug)]
pub(super) struct Trail {
    points: Vec<Vec2>,
    /// The oldest point's index, and how many are kept.
    head: usize,
    len: usize,
    cap: usize,
}

impl Trail {
    fn new(cap: usize) -> Trail {
        let cap = cap.max(1);
        Trail {
            points: Vec::with_capacity(cap),
            head: 0,
            len: 0,
            cap,
        }
    }

    /// Adds the newest point (over the oldest once full).
    fn push(&mut self, p: Vec2) {
        if self.len < self.cap {
            let at = (self.head + self.len) % self.cap;
            if at == self.points.len() {
                self.points.push(p);
            } else {
                self.points[at] = p;
            }
            self.len += 1;
        } else {
            self.points[self.head] = p;
            self.head = (self.head + 1) % self.cap;
        }
    }

    /// The leader key point's move to `p`: while `p` is closer to the point before the newest
    /// than the newest is, the newest is taken back; then `p` is added, unless it is on the newest
    /// (within a nanometre).
    pub fn step_to(&mut self, p: Vec2) {
        loop {
            let (a, b) = {
                let mut back = self.newest_first();
                (back.next(), back.next())
            };
            match (a, b) {
                (Some(a), Some(b)) if p.distance_squared(b) < a.distance_squared(b) => {
                    self.len -= 1;
                }
                _ => break,
            }
        }
        if self
            .newest_first()
            .next()
            .is_none_or(|a| a.distance_squared(p) > 1e-18)
        {
            self.push(p);
        }
    }

    /// The points, newest first.
    pub(super) fn newest_first(&self) -> impl Iterator<Item = Vec2> + '_ {
        let (len, head, cap) = (self.len, self.head, self.cap);
        (0..len).map(move |step| self.points[(head + len - 1 - step) % cap])
    }
}

/// The trail's length in points: enough for N·pitch of path at `step_len` a tick, and more.
fn trail_need(n: usize, pitch: f64, p: &Params) -> usize {
    let need = (n as f64 * pitch / p.step_len.max(1e-3)) as usize + 16;
    need.max(16)
}

impl World {
    /// Places the key points for this tick (formula 4's offsets about the leader key point) and
    /// each AUV's target.
    pub(super) fn update_key_points(&mut self, st: &mut Stepper) {
        let p = &self.setup.params;
        let f = &mut self.formation;
        f.offsets_now(self.tick, p.morph_ticks, &mut st.offsets);
        let (c, s) = st.turn(f.heading);
        for (k, o) in st.offsets.iter().enumerate() {
            f.key_points[k] = f.leader_key + o.rotate_cs(c, s);
        }
        let morphing = p.morph_ticks as u64 + f.morph_start > self.tick;
        if p.trail && f.shape_now.is_column() && !morphing {
            f.trail_key_points();
        }
        let route = p.route;
        self.clear_key_points(&mut st.clear);
        let f = &mut self.formation;
        for (i, _) in self.swarm.failed.iter().enumerate().filter(|f| *f.1) {
            f.key_points[f.slot_of[i]] = self.swarm.positions[i];
        }
        for (i, t) in f.targets.iter_mut().enumerate() {
            *t = f.key_points[f.slot_of[i]];
        }
        if !f.passage.is_empty() {
            self.passage_targets();
        }
        if route {
            self.apply_detours();
        }
        // The world's edge is a wall: an AUV whose target lies outside the world waits where it is
        // until the formation brings its key point in (a column longer than the room behind the
        // leader, a shape turning by the edge).
        let inside = self.setup.bounds.shrunk(self.setup.params.auv_radius);
        let s = &self.swarm;
        for (t, x) in self.formation.targets.iter_mut().zip(&s.positions) {
            if !inside.contains(*t) {
                *t = inside.clamp(*x);
            }
        }
    }

    /// Changes the virtual formation to `shape`: assignment, offsets (at once or by morph), and a
    /// pbest reset when the key points jump.
    pub(super) fn switch_shape(&mut self, st: &mut Stepper, shape: Shape) {
        let assignment = self.setup.params.assignment;
        self.reform(st, shape, assignment);
    }

    /// [`World::switch_shape`] with the assignment given: the live AUVs take the shape's slots (the
    /// leader slot 0), the failed ones the slots after them, in the order they failed.
    pub(super) fn reform(&mut self, st: &mut Stepper, shape: Shape, assignment: Assignment) {
        let p = &self.setup.params;
        let f = &mut self.formation;
        let n = f.live;
        let failed = &self.swarm.failed;
        let is_live = |i: usize| !failed.get(i).copied().unwrap_or(false);
        f.offsets_now(self.tick, p.morph_ticks, &mut st.points);
        f.offsets_from.clone_from(&st.points);
        let edges = shape.layout_into(n, self.setup.pitch(), &mut st.offsets);
        // The followers: every live AUV but the leader, by index.
        st.order.clear();
        st.order
            .extend((0..self.swarm.positions.len()).filter(|&i| is_live(i) && i != f.leader));
        f.slot_of[f.leader] = 0;
        let optimal = assignment == Assignment::Optimal && n <= MAX_OPTIMAL_AGENTS;
        if optimal {
            let (c, s) = (libm::cos(f.heading), libm::sin(f.heading));
            st.points.clear();
            st.points.extend(
                st.offsets
                    .iter()
                    .skip(1)
                    .map(|o| f.leader_key + o.rotate_cs(c, s)),
            );
            st.previous.clear();
            st.previous
                .extend(st.order.iter().map(|&i| self.swarm.positions[i]));
            let mut slots = std::mem::take(&mut st.assigned);
            slots.clear();
            slots.resize(n - 1, 0);
            st.hungarian.assign(&st.previous, &st.points, &mut slots);
            for (&i, &slot) in st.order.iter().zip(&slots) {
                f.slot_of[i] = slot + 1;
            }
            st.assigned = slots;
        } else if shape.is_column() && f.offsets_to.len() == n {
            // Followers ordered by how far back their slot was (formula 4's order along the track),
            // then each row of the column from left to right, so no two cross.
            let from = &f.offsets_to;
            let slot_of = &f.slot_of;
            st.order.sort_by(|&a, &b| {
                from[slot_of[b]]
                    .x
                    .total_cmp(&from[slot_of[a]].x)
                    .then(slot_of[a].cmp(&slot_of[b]))
            });
            for row in st.order.chunks_mut(shape.lanes().max(1)) {
                row.sort_by(|&a, &b| {
                    from[slot_of[b]]
                        .y
                        .total_cmp(&from[slot_of[a]].y)
                        .then(slot_of[a].cmp(&slot_of[b]))
                });
            }
            for (rank, &i) in st.order.iter().enumerate() {
                f.slot_of[i] = rank + 1;
            }
        } else if self.setup.shape.fills(n) {
            // A filled shape's AUVs have traded key points (`exchange.rs`): the followers take the
            // new slots near with near, from where they are.
            let (c, s) = (libm::cos(f.heading), libm::sin(f.heading));
            st.points.clear();
            st.points.extend(
                (st.order.iter())
                    .map(|&i| (self.swarm.positions[i] - f.leader_key).rotate_cs(c, -s)),
            );
            let mut from = std::mem::take(&mut st.assigned);
            banded(&st.points, &st.offsets[1..n], &mut from);
            for (slot, &k) in from.iter().enumerate() {
                f.slot_of[st.order[k]] = slot + 1;
            }
            st.assigned = from;
        } else {
            for (rank, &i) in st.order.iter().enumerate() {
                f.slot_of[i] = rank + 1;
            }
        }
        for (k, &i) in self.record.failed.iter().enumerate() {
            f.slot_of[i] = n + k;
        }
        f.offsets_to.clone_from(&st.offsets);
        f.edges = edges.into();
        f.clear_memo.forget();
        f.morph_start = self.tick;
        f.shape_now = shape;
        self.converged_run = 0;
        if p.morph_ticks == 0 {
            self.swarm.pbest.clone_from_slice(&self.swarm.positions);
        }
        self.update_key_points(st);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trail_keeps_the_newest_points() {
        let mut t = Trail::new(3);
        for k in 0..5 {
            t.push(Vec2::new(k as f64, 0.0));
        }
        let xs: Vec<f64> = t.newest_first().map(|p| p.x).collect();
        assert_eq!(xs, [4.0, 3.0, 2.0]);
    }

    /// A leader key point going back and forth (random steps along a line and across it) leaves
    /// a path no longer than its farthest reach: the followers trail where it went, not its jitter.
    #[test]
    fn a_trail_taken_back_and_forth_stays_as_long_as_the_way() {
        let mut rng = crate::rng::SimRng::new(7);
        for cap in [2, 5, 64] {
            let mut t = Trail::new(cap);
            let mut q = Vec2::ZERO;
            t.step_to(q);
            for _ in 0..2000 {
                let back = rng.uniform() < 0.5;
                q.x += if back { -0.1 } else { 0.1 };
                q.x = q.x.clamp(-0.5, 0.5);
                t.step_to(q);
                let pts: Vec<Vec2> = t.newest_first().collect();
                let arc: f64 = pts.windows(2).map(|w| w[0].distance(w[1])).sum();
                assert!(
                    arc <= 1.0 + 1e-9,
                    "cap {cap}: {arc} m of path over 1 m of way"
                );
                assert!(pts[0].distance(q) < 1e-9);
            }
        }
        // Straight on, every step is kept, up to the capacity.
        let mut t = Trail::new(8);
        for k in 0..20 {
            t.step_to(Vec2::new(k as f64, 0.0));
        }
        let xs: Vec<f64> = t.newest_first().map(|p| p.x).collect();
        assert_eq!(xs, [19.0, 18.0, 17.0, 16.0, 15.0, 14.0, 13.0, 12.0]);
    }

    #[test]
    fn followers_sit_on_the_path_at_whole_spacings() {
        let s = crate::scenario::preset("paper").unwrap();
        let mut f = Formation::new(&s);
        f.leader_key = Vec2::new(10.0, 0.0);
        f.heading = 0.0;
        f.trail = Trail::new(64);
        for k in 0..=10 {
            f.trail.push(Vec2::new(k as f64, 0.0));
        }
        f.shape_now = Shape::Line;
        Shape::Line.offsets_into(4, 4.0, &mut f.offsets_to);
        f.trail_key_points();
        assert_eq!(f.key_points[1], Vec2::new(6.0, 0.0));
        assert_eq!(f.key_points[2], Vec2::new(2.0, 0.0));
        // Past the kept path, straight back along the last direction.
        assert_eq!(f.key_points[3], Vec2::new(-2.0, 0.0));
    }

    #[test]
    fn a_morph_blends_from_one_shape_to_the_other() {
        let s = crate::scenario::preset("paper").unwrap();
        let mut f = Formation::new(&s);
        f.offsets_from = vec![Vec2::ZERO; 4];
        f.morph_start = 100;
        let mut out = Vec::new();
        f.offsets_now(100, 20, &mut out);
        assert_eq!(out, f.offsets_from);
        f.offsets_now(120, 20, &mut out);
        assert_eq!(out, f.offsets_to);
        f.offsets_now(110, 20, &mut out);
        assert_eq!(out[2], f.offsets_to[2] * 0.5);
    }
}
