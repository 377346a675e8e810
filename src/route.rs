//! A route when the field fails (ours; `docs/METHOD.md` §4): a global planner beneath the APF.
//!
//! The APF stays the local layer. When it fails (a stall, an oscillation, an AUV left behind), a
//! route is planned over the obstacles' exact shapes, inflated by what the mover needs (`need`: the
//! hull radius plus a margin, for the line or for one AUV), and its corners become sub-goals of
//! formula (2), one after the other.
//!
//! The method: A* over a uniform grid of cell centres, 8-connected, with the octile distance as the
//! heuristic. A cell is free when its centre's signed distance to every obstacle is at least
//! `need + 0.71·h` (h the cell size): the signed distance changes by at most 1 m per metre, so the
//! whole segment between two free neighbours keeps `need` clear. Within a few cells of the start and
//! the goal half the need will do, so a mover pressed against an obstacle can leave it. Cells are tested lazily, only when
//! the search reaches them, each obstacle culled by its bounding circle first, so a plan costs what
//! the search explores, not the world's area. The cells' order, the heap's ties (by cell index) and
//! every float are fixed: the same world gives the same route on every machine. The path is then
//! pulled tight: from each corner, along the cells while they are still in straight, `need`-clear
//! sight.
//!
//! Why a grid and not a visibility graph: the obstacles are ellipses and concave polygons as well as
//! circles and boxes, and inflating an ellipse exactly is not an ellipse; the signed distances every
//! kind already has are all a grid needs. When no route exists, [`widest_gap`] finds the bottleneck
//! that blocks: the largest clearance any path from start to goal can keep, and the two obstacles
//! that make it.

use crate::geometry::{Bounds, Planar, Vec2};
use crate::obstacle::Prepared;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Most cells a grid has; beyond, the cells grow.
const MAX_CELLS: usize = 160_000;
/// Most cells one search expands: the work of a plan is bounded for any input.
const MAX_EXPANSIONS: usize = 160_000;

/// Why no route was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoRoute {
    /// Every reachable cell was explored: no route keeps `need` clear.
    Blocked,
    /// The search stopped at its bound of work before finding one.
    TooLarge,
}

/// The grid and the search's buffers, reused from plan to plan.
#[derive(Clone, Debug, Default)]
pub struct Planner {
    cols: usize,
    rows: usize,
    origin: Vec2,
    h: f64,
    /// 0 unknown, 1 free, 2 blocked.
    state: Vec<u8>,
    g: Vec<f64>,
    came: Vec<u32>,
    closed: Vec<bool>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
    /// The start and the goal of the plan.
    ends: [Vec2; 2],
    /// Whether cells need only `need` at their centres (see [`Planner::plan_tight`]).
    tight: bool,
}

fn clearance<O: AsRef<Prepared>>(obstacles: &[O], q: Vec2, at_least: f64) -> f64 {
    let mut best = f64::INFINITY;
    for o in obstacles.iter().map(AsRef::as_ref) {
        if o.distance_lower_bound(q) >= at_least.min(best) {
            continue;
        }
        best = best.min(o.distance(q));
    }
    best
}

/// Whether a disc of radius `need` goes straight from `a` to `b` clear of every obstacle (sampled
/// at steps no longer than the clearance left, so nothing thin is skipped).
pub fn clear_line<O: AsRef<Prepared>>(obstacles: &[O], a: Vec2, b: Vec2, need: f64) -> bool {
    let len = a.distance(b);
    let dir = (b - a).unit_or_zero();
    let mut t: f64 = 0.0;
    for _ in 0..4096 {
        let c = clearance(obstacles, a + dir * t.min(len), need + len) - need;
        if c < 0.0 {
            return false;
        }
        if t >= len {
            return true;
        }
        t += c.max(0.02);
    }
    false
}

impl Planner {
    /// A planner with empty buffers.
    pub fn new() -> Planner {
        Planner::default()
    }

    fn setup(&mut self, bounds: Bounds, from: Vec2, to: Vec2, need: f64) {
        // The grid covers the world's rectangle only: its edge is a wall.
        let lo = bounds.min.min(from).min(to);
        let hi = bounds.max.max(from).max(to);
        let ext = hi - lo;
        let mut h = (0.5 * need).clamp(0.2, 2.0);
        while (ext.x / h + 1.0) * (ext.y / h + 1.0) > MAX_CELLS as f64 {
            h *= 1.25;
        }
        self.h = h;
        self.origin = lo;
        self.cols = (ext.x / h) as usize + 1;
        self.rows = (ext.y / h) as usize + 1;
        let n = self.cols * self.rows;
        self.state.clear();
        self.state.resize(n, 0);
        self.g.clear();
        self.g.resize(n, f64::INFINITY);
        self.came.clear();
        self.came.resize(n, u32::MAX);
        self.closed.clear();
        self.closed.resize(n, false);
        self.heap.clear();
    }

    fn cell_of(&self, q: Vec2) -> usize {
        let c = (((q.x - self.origin.x) / self.h).round().max(0.0) as usize).min(self.cols - 1);
        let r = (((q.y - self.origin.y) / self.h).round().max(0.0) as usize).min(self.rows - 1);
        r * self.cols + c
    }

    /// How far `q` is from the edge of the grid's rectangle (the world's): a wall like any other.
    fn to_edge(&self, q: Vec2) -> f64 {
        let far = self.origin + Vec2::new((self.cols - 1) as f64, (self.rows - 1) as f64) * self.h;
        let lo = q - self.origin;
        let hi = far - q;
        lo.x.min(lo.y).min(hi.x).min(hi.y)
    }

    fn centre(&self, k: usize) -> Vec2 {
        self.origin + Vec2::new((k % self.cols) as f64, (k / self.cols) as f64) * self.h
    }

    fn free<O: AsRef<Prepared>>(&mut self, obstacles: &[O], k: usize, need: f64) -> bool {
        if self.state[k] == 0 {
            let q = self.centre(k);
            // Near the ends, half the need will do: a mover pressed against an obstacle (where it
            // is stuck) must be able to leave it, and a goal beside one to be reached.
            let near_end = self
                .ends
                .iter()
                .any(|e| e.distance(q) <= 2.0 * need + 3.0 * self.h);
            let slack = if self.tight { 0.0 } else { 0.71 * self.h };
            let want = if near_end { 0.5 * need } else { need } + slack;
            let c = clearance(obstacles, q, want).min(self.to_edge(q));
            self.state[k] = if c >= want { 1 } else { 2 };
        }
        self.state[k] == 1
    }

    /// A route for a disc of radius `need` from `from` to `to`, as corners after `from` (the last is
    /// `to`), into `out`. The start and the goal cells count as free (a mover may begin or end close
    /// to an obstacle).
    pub fn plan<O: AsRef<Prepared>>(
        &mut self,
        obstacles: &[O],
        bounds: Bounds,
        from: Vec2,
        to: Vec2,
        need: f64,
        out: &mut Vec<Vec2>,
    ) -> Result<(), NoRoute> {
        out.clear();
        if clear_line(obstacles, from, to, need) {
            out.push(to);
            return Ok(());
        }
        self.setup(bounds, from, to, need);
        self.ends = [from, to];
        let (s, t) = (self.cell_of(from), self.cell_of(to));
        self.state[s] = 1;
        self.state[t] = 1;
        let target = self.centre(t);
        let octile = |a: Vec2, b: Vec2| {
            let d = (a - b).abs();
            let (lo, hi) = (d.x.min(d.y), d.x.max(d.y));
            hi + (std::f64::consts::SQRT_2 - 1.0) * lo
        };
        self.g[s] = 0.0;
        self.heap.push(Reverse((
            octile(self.centre(s), target).to_bits(),
            s as u32,
        )));
        let mut expanded = 0;
        let (cols, rows) = (self.cols as isize, self.rows as isize);
        while let Some(Reverse((_, k))) = self.heap.pop() {
            let k = k as usize;
            if self.closed[k] {
                continue;
            }
            if k == t {
                return self.finish(obstacles, from, to, need, out);
            }
            self.closed[k] = true;
            expanded += 1;
            if expanded > MAX_EXPANSIONS {
                return Err(NoRoute::TooLarge);
            }
            let (c, r) = ((k % self.cols) as isize, (k / self.cols) as isize);
            for (dc, dr) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (nc, nr) = (c + dc, r + dr);
                if nc < 0 || nr < 0 || nc >= cols || nr >= rows {
                    continue;
                }
                let m = (nr * cols + nc) as usize;
                if self.closed[m] || !self.free(obstacles, m, need) {
                    continue;
                }
                let step = if dc != 0 && dr != 0 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                } * self.h;
                let g = self.g[k] + step;
                if g < self.g[m] {
                    self.g[m] = g;
                    self.came[m] = k as u32;
                    let f = g + octile(self.centre(m), target);
                    self.heap.push(Reverse((f.to_bits(), m as u32)));
                }
            }
        }
        Err(NoRoute::Blocked)
    }

    /// As [`Planner::plan`], but a cell is free when `need` fits at its centre: the route may
    /// pinch below `need` between cells by up to 0.71·h. For a mover that is in a place it
    /// came into (an AUV squeezed into a pocket of a concave obstacle as tight as its hull), when
    /// [`Planner::plan`] finds no way out; the no-penetration guard keeps the hull clear on the way.
    pub fn plan_tight<O: AsRef<Prepared>>(
        &mut self,
        obstacles: &[O],
        bounds: Bounds,
        from: Vec2,
        to: Vec2,
        need: f64,
        out: &mut Vec<Vec2>,
    ) -> Result<(), NoRoute> {
        self.tight = true;
        let r = self.plan(obstacles, bounds, from, to, need, out);
        self.tight = false;
        r
    }

    /// The cells from the start to `t`, pulled tight into corners.
    fn finish<O: AsRef<Prepared>>(
        &self,
        obstacles: &[O],
        from: Vec2,
        to: Vec2,
        need: f64,
        out: &mut Vec<Vec2>,
    ) -> Result<(), NoRoute> {
        let mut cells = Vec::new();
        let mut k = self.cell_of(to);
        while k != u32::MAX as usize {
            cells.push(self.centre(k));
            k = self.came[k] as usize;
        }
        cells.reverse();
        if let Some(last) = cells.last_mut() {
            *last = to;
        }
        let mut at = from;
        let mut i = 0;
        while i < cells.len() {
            // The last cell of the run still in sight (at least the next one).
            let mut j = i;
            while j + 1 < cells.len() && clear_line(obstacles, at, cells[j + 1], need) {
                j += 1;
            }
            at = cells[j];
            out.push(at);
            i = j + 1;
        }
        Ok(())
    }
}

/// A key whose integer order is the numeric order of `x` (any finite float, negative too).
fn order_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

fn from_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// The narrowest place of the widest way ([`widest_gap`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gap {
    /// The clearance kept all along the way, m (half the gap's width).
    pub half: f64,
    /// Where the way is narrowest.
    pub at: Vec2,
    /// The two obstacles nearest that point (the same one twice if only one is near).
    pub obstacles: (usize, usize),
    /// Whether the world's edge, not a second obstacle, is the gap's other side (then
    /// `obstacles.1 == obstacles.0`).
    pub edge: bool,
}

impl Gap {
    /// No gap found: nothing narrows the way, as far as the search knows, at `at`.
    pub fn none(at: Vec2) -> Gap {
        Gap {
            half: 0.0,
            at,
            obstacles: (0, 0),
            edge: false,
        }
    }
}

/// The widest way from `from` to `to` within the world (its edge a wall): the largest clearance a
/// path can keep all along (so a mover of radius below it passes), the point where it is narrowest,
/// and what makes it there. `None` when there is no obstacle. Explores at most the grid of
/// [`Planner`]'s size.
pub fn widest_gap<O: AsRef<Prepared>>(
    obstacles: &[O],
    bounds: Bounds,
    from: Vec2,
    to: Vec2,
    cell: f64,
) -> Option<Gap> {
    if obstacles.is_empty() {
        return None;
    }
    let mut pl = Planner::new();
    pl.setup(bounds, from, to, 2.0 * cell);
    let n = pl.cols * pl.rows;
    let (s, t) = (pl.cell_of(from), pl.cell_of(to));
    let cap = 1e3;
    let clear = |k: usize, pl: &Planner| {
        let q = pl.centre(k);
        clearance(obstacles, q, cap).min(pl.to_edge(q)).min(cap)
    };
    // Maximin search: pop the cell with the widest way to it so far.
    let mut best = vec![f64::NEG_INFINITY; n];
    let mut narrow = vec![s; n];
    let mut heap: BinaryHeap<(u64, Reverse<u32>)> = BinaryHeap::new();
    best[s] = cap;
    heap.push((order_key(cap), Reverse(s as u32)));
    let (cols, rows) = (pl.cols as isize, pl.rows as isize);
    let mut done = vec![false; n];
    while let Some((w, Reverse(k))) = heap.pop() {
        let k = k as usize;
        if done[k] {
            continue;
        }
        done[k] = true;
        if k == t {
            let at = pl.centre(narrow[k]);
            let mut near: Vec<(f64, usize)> = obstacles
                .iter()
                .enumerate()
                .map(|(j, o)| (o.as_ref().distance(at), j))
                .collect();
            near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let second = near.get(1).map_or(f64::INFINITY, |x| x.0);
            let edge = pl.to_edge(at) < second;
            let pair = match near.get(1) {
                Some(x) if !edge => (near[0].1, x.1),
                _ => (near[0].1, near[0].1),
            };
            return Some(Gap {
                half: from_key(w),
                at,
                obstacles: pair,
                edge,
            });
        }
        let (c, r) = ((k % pl.cols) as isize, (k / pl.cols) as isize);
        for (dc, dr) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (nc, nr) = (c + dc, r + dr);
            if nc < 0 || nr < 0 || nc >= cols || nr >= rows {
                continue;
            }
            let m = (nr * cols + nc) as usize;
            if done[m] {
                continue;
            }
            let cm = clear(m, &pl);
            let wk = from_key(w);
            let wm = wk.min(cm);
            if wm > best[m] {
                best[m] = wm;
                narrow[m] = if cm < wk { m } else { narrow[k] };
                heap.push((order_key(wm), Reverse(m as u32)));
            }
        }
    }
    Some(Gap::none(from))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Obstacle;

    fn world() -> Bounds {
        Bounds {
            min: Vec2::ZERO,
            max: Vec2::new(100.0, 60.0),
        }
    }

    fn wall(x: f64, y0: f64, y1: f64) -> Prepared {
        Prepared::new(&Obstacle::Rectangle {
            center: Vec2::new(x, 0.5 * (y0 + y1)),
            size: Vec2::new(2.0, y1 - y0),
            angle: 0.0,
        })
    }

    #[test]
    fn order_keys_sort_like_the_floats() {
        let xs = [-1e9, -2.5, -0.0, 0.0, 1e-9, 0.5, 3.0, 1e9];
        for w in xs.windows(2) {
            assert!(order_key(w[0]) <= order_key(w[1]), "{w:?}");
        }
        for x in xs {
            assert_eq!(from_key(order_key(x)), x);
        }
    }

    #[test]
    fn a_route_goes_round_a_wall_and_keeps_clear() {
        let obs = [wall(50.0, -20.0, 45.0)];
        let mut pl = Planner::new();
        let mut route = Vec::new();
        let (a, b) = (Vec2::new(20.0, 30.0), Vec2::new(80.0, 30.0));
        pl.plan(&obs, world(), a, b, 0.75, &mut route).unwrap();
        assert_eq!(*route.last().unwrap(), b);
        let mut at = a;
        for c in &route {
            assert!(clear_line(&obs, at, *c, 0.75), "{at:?} → {c:?}");
            at = *c;
        }
        // Round the top end of the wall (y = 45), not through it.
        assert!(route.iter().any(|c| c.y > 45.0));
        // Same world, same route.
        let mut again = Vec::new();
        Planner::new()
            .plan(&obs, world(), a, b, 0.75, &mut again)
            .unwrap();
        assert_eq!(route, again);
    }

    #[test]
    fn a_closed_wall_has_no_route_and_its_gap_is_named() {
        // Two walls leaving a 1 m gap at y = 30: too narrow for need 0.75 (1.5 m), wide enough
        // for 0.4.
        let obs = [wall(50.0, -20.0, 29.5), wall(50.0, 30.5, 80.0)];
        let (a, b) = (Vec2::new(20.0, 30.0), Vec2::new(80.0, 30.0));
        let mut route = Vec::new();
        let mut pl = Planner::new();
        assert_eq!(
            pl.plan(
                &obs,
                Bounds {
                    min: Vec2::new(0.0, -10.0),
                    max: Vec2::new(100.0, 70.0)
                },
                a,
                b,
                0.75,
                &mut route
            ),
            Err(NoRoute::Blocked)
        );
        let g = widest_gap(&obs, world(), a, b, 0.25).unwrap();
        assert!((g.half - 0.5).abs() < 0.2, "half-gap {}", g.half);
        assert!(
            (g.at.x - 50.0).abs() < 1.5 && (g.at.y - 30.0).abs() < 1.0,
            "{:?}",
            g.at
        );
        assert_eq!((g.obstacles, g.edge), ((0, 1), false));
        assert!(pl.plan(&obs, world(), a, b, 0.3, &mut route).is_ok());
    }

    #[test]
    fn the_worlds_edge_is_a_wall() {
        // A wall from the top edge to 0.6 m short of the bottom one: the way round its end is the
        // only one, and it is the gap between the wall and the edge.
        let obs = [wall(50.0, 0.6, 70.0)];
        let (a, b) = (Vec2::new(20.0, 30.0), Vec2::new(80.0, 30.0));
        let mut pl = Planner::new();
        let mut route = Vec::new();
        assert_eq!(
            pl.plan(&obs, world(), a, b, 0.75, &mut route),
            Err(NoRoute::Blocked)
        );
        let g = widest_gap(&obs, world(), a, b, 0.1).unwrap();
        assert!(g.edge && g.obstacles == (0, 0), "{g:?}");
        assert!((2.0 * g.half - 0.6).abs() < 0.25, "gap {}", 2.0 * g.half);
        // A narrower mover takes it (need at the cells' centres), inside the world.
        pl.plan_tight(&obs, world(), a, b, 0.2, &mut route).unwrap();
        assert!(route.iter().all(|c| world().contains(*c)), "{route:?}");
    }
}
