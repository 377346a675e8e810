//! Key points out of obstacles (ours; docs/METHOD.md §2): a key point that the shape puts inside an
//! obstacle, or so close to one that an AUV cannot reach it or settle on it, is moved out, so that
//! no AUV chases a point it cannot reach, en route, at the start or at the goal.
//!
//! A key point short of the clearance it needs takes the nearest free place that keeps the
//! spacing: the nearest site of the formation's hexagonal lattice (spacing s, about the leader key
//! point, turned with the heading) that has that clearance, is a spacing from every other key
//! point, and is in straight sight of the leader key point and of the AUV that tracks it (not in
//! an obstacle's shadow, reached only round it), in slot order; with none within reach of the
//! search, it is pushed out along the obstacle's normal. The clearance it needs:
//!
//! - **en route**, its hull and the route margin (`r_auv + route_margin`): a key point inside an
//!   obstacle moves, a narrow gap's line keeps its points where they are;
//! - **while the leader holds** (the formation forming at the start, or settling at the goal) more:
//!   an AUV settles where the tracker's pull balances its own repulsion `k_rep·F_rep` (formula 3),
//!   so a key point needs the hull distance at which that push is no more than the mean pull of
//!   half of `eps` (`c2/2 · eps/2`), plus the hull ([`key_clearance`]; 1.81 m at the paper's
//!   values). With less, an AUV by an obstacle never comes within eps and the formation never forms.
//!
//! While the leader holds, too, a key point nearer the world's edge than a hull moves in by the
//! same rule (the edge is a wall; en route its AUV waits for the formation to bring the point in).
//! The leader's key point is the field's and never moves here. Deterministic: slot order, no
//! hashing. A note names the obstacle that moved the most points, and how many, whenever the set of
//! moved points grows from none (`Reason::KeyPointsMoved`).

use super::obstacles::{sees, Slot};
use super::points::PointGrid;
use super::world::World;
use super::Reason;
use crate::apf;
use crate::geometry::{Planar, Vec2};
use crate::params::Params;

/// Rounds of pushing a key point out of the obstacles.
const ROUNDS: usize = 4;

/// Most key points placed on free lattice sites in one working-out (the first in slot order); the
/// rest are pushed out along the normal, so a swarm of thousands over an obstacle costs no more
/// than a few hundred searches.
const PLACED_AT_MOST: usize = 256;

/// How far, in spacings, the nearest free lattice site is looked for en route. At the goal, the
/// shape settling (not a column), the search doubles its reach on up to the formation's own extent
/// and at most [`SETTLING_SPACINGS`]: a point deep inside a large formation finds its free site only
/// past the formation's edge, and the leader holding there, the places once found are kept.
const SEARCH_SPACINGS: i64 = 8;

/// The farthest the search at the goal reaches, in the paper's spacings `s` (a filled shape's
/// pitch is finer: its search takes more of its own; the boxes grow as the square of them).
const SETTLING_SPACINGS: i64 = 32;

/// How far the leader key point may move (in spacings) and the heading turn (rad) before the
/// moved key points are worked out again; in between they keep their places in its frame.
const MEMO_SPACINGS: f64 = 0.25;
const MEMO_TURN: f64 = 0.05;

/// The moved key points as last worked out, in the leader's frame, and that frame: kept with the
/// formation (so a snapshot and a replay keep it too), forgotten on a shape switch or an edit.
#[derive(Clone, Debug, Default)]
pub(super) struct ClearMemo {
    valid: bool,
    leader: Vec2,
    heading: f64,
    settling: bool,
    live: usize,
    /// (slot, offset from the leader key point, unturned)
    offsets: Vec<(usize, Vec2)>,
}

impl ClearMemo {
    /// Forgets the moved key points: the next tick works them out again.
    pub fn forget(&mut self) {
        self.valid = false;
    }
}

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
    /// Key points moved per obstacle.
    most: Vec<usize>,
    /// The key points that stay, and those already moved, for the spacing at the goal.
    grid: PointGrid,
    /// Candidate lattice sites, by distance.
    sites: Vec<(f64, Vec2)>,
    /// The AUV tracking each slot.
    auv_of: Vec<usize>,
}

impl World {
    /// Moves the key points that lie too close to an obstacle (the module's docs; slot 0, the
    /// leader's, and the failed AUVs' stay); notes a new episode of moved points.
    pub(super) fn clear_key_points(&mut self, scratch: &mut ClearScratch) {
        let ClearScratch {
            moved,
            most,
            grid,
            sites,
            auv_of,
        } = scratch;
        moved.clear();
        if self.slots.is_empty() {
            self.formation.cleared = 0;
            return;
        }
        // The leader holding (forming at the start, or at the goal): the formation must settle.
        let settling = self.phase == super::Phase::Forming || self.at_goal();
        // The shape settling, not a column or line at the goal (about to restore, or the shape
        // itself, its tail trailing back along the leader's way): the edge moves its points in,
        // and the search reaches farther.
        let room_made = settling && !self.formation.shape_now.is_column();
        let moving = self.slots.iter().any(|o| o.body().moved != Vec2::ZERO);
        let p = &self.setup.params;
        let pitch = self.setup.pitch();
        let f = &mut self.formation;
        // (Worked out only when used: kept points cost no bisection.)
        let need_of = || {
            if settling {
                key_clearance(p)
            } else {
                p.auv_radius + p.route_margin
            }
        };
        let leader_moved = if self.phase == super::Phase::Forming {
            hold_clear(f, &self.slots, &self.setup.bounds, p.auv_radius, need_of())
        } else {
            None
        };
        let m = &f.clear_memo;
        if m.valid
            && !moving
            && m.settling == settling
            && m.live == f.live
            && m.leader.distance(f.leader_key) <= MEMO_SPACINGS * pitch
            && crate::geometry::wrap_angle(f.heading - m.heading).abs() <= MEMO_TURN
        {
            for &(k, off) in &m.offsets {
                f.key_points[k] = f.leader_key + off.rotated_by(f.heading);
            }
            return;
        }
        let need = need_of();
        let live = f.live;
        // Room for every key point at once, so a steady-state step never grows it.
        moved.reserve(live);
        most.clear();
        most.resize(self.slots.len(), 0);
        // The world's edge is a wall too: at the goal a key point nearer to it than a hull (less a
        // nanometre, for a world grown to hold the formation exactly) moves in. En route its AUV
        // waits instead until the formation brings the point in (`update_key_points`): a column
        // longer than the room behind the leader fills in as the leader goes on.
        let inside = if room_made {
            self.setup.bounds.shrunk(p.auv_radius - 1e-9)
        } else {
            crate::geometry::Bounds {
                min: Vec2::splat(f64::NEG_INFINITY),
                max: Vec2::splat(f64::INFINITY),
            }
        };
        let mut edge = 0;
        if let Some(j) = leader_moved {
            most[j] += 1;
            moved.push(0);
        }
        for k in 1..live {
            if let Some((j, _, _)) = nearest_surface(&self.slots, f.key_points[k], need) {
                most[j] += 1;
                moved.push(k);
            } else if !inside.contains(f.key_points[k]) {
                edge += 1;
                moved.push(k);
            }
        }
        if moved.iter().any(|&k| k > 0) {
            auv_of.clear();
            auv_of.resize(f.key_points.len(), usize::MAX);
            for (i, &k) in f.slot_of.iter().enumerate() {
                auv_of[k] = i;
            }
            let at = |k: usize| self.swarm.positions.get(auv_of[k]).copied();
            let place = Place {
                slots: &self.slots,
                need,
                s: pitch,
                spacing: p.spacing,
                settling: room_made,
                inside,
            };
            let lead = usize::from(leader_moved.is_some());
            relocate(f, &place, &moved[lead..], at, grid, sites);
        }
        let memo = &mut f.clear_memo;
        memo.offsets.clear();
        memo.offsets.extend(
            moved
                .iter()
                .map(|&k| (k, (f.key_points[k] - f.leader_key).rotated_by(-f.heading))),
        );
        (memo.valid, memo.leader, memo.heading) = (true, f.leader_key, f.heading);
        (memo.settling, memo.live) = (settling, live);
        let count = moved.len();
        if count > 0 && f.cleared == 0 {
            let (j, m) = most
                .iter()
                .enumerate()
                .fold((0, 0), |a, (j, &m)| if m > a.1 { (j, m) } else { a });
            let reason = Reason::KeyPointsMoved {
                obstacle: (m > 0).then_some(j),
                obstacle_kind: (m > 0).then(|| self.slots[j].obstacle().kind()),
                moved: count,
                edge,
                clearance: need,
            };
            f.cleared = count;
            self.record_event(self.phase, false, reason);
        } else {
            f.cleared = count;
        }
    }
}

/// The leader holding at its start while the formation forms: a start nearer an obstacle than the
/// settling clearance would keep the leader's own AUV off its key point (its repulsion outweighs the
/// pull), so the leader key point, and the formation's frame with it, moves out along the
/// obstacle's normal to `need`, the settling clearance (inside the world by a `hull`). The
/// obstacle that moved it, if one did.
fn hold_clear(
    f: &mut super::formation::Formation,
    slots: &[Slot],
    bounds: &crate::geometry::Bounds,
    hull: f64,
    need: f64,
) -> Option<usize> {
    let (q, j) = push_out(slots, f.leader_key, need);
    let q = bounds.shrunk(hull).clamp(q);
    let d = q - f.leader_key;
    if j.is_none() || d == Vec2::ZERO {
        return None;
    }
    f.leader_key = q;
    for key in &mut f.key_points[..f.live] {
        *key += d;
    }
    j
}

/// The margin a sight line from `a` is tested with: `hull`, or less where `a` itself is nearer an
/// obstacle than that (an AUV by the obstacle that moved its key point would see nothing).
fn sight(slots: &[Slot], a: Vec2, hull: f64) -> f64 {
    nearest_surface(slots, a, hull).map_or(hull, |(_, d, _)| 0.99 * d.max(0.0))
}

/// What a key point is placed among: the obstacles, the clearance it needs and the spacing, and
/// whether the formation is settling at the goal, and where in the world it may be.
struct Place<'a> {
    slots: &'a [Slot],
    need: f64,
    /// The key points' spacing (the formation's pitch), and the paper's spacing `s`.
    s: f64,
    spacing: f64,
    settling: bool,
    inside: crate::geometry::Bounds,
}

/// Each moved key point (in slot order) to the nearest free lattice site, or, when none is within
/// reach of the search, pushed out along the normal.
fn relocate(
    f: &mut super::formation::Formation,
    place: &Place,
    moved: &[usize],
    auv_at: impl Fn(usize) -> Option<Vec2>,
    grid: &mut PointGrid,
    sites: &mut Vec<(f64, Vec2)>,
) {
    let Place {
        slots,
        need,
        s,
        inside: room,
        ..
    } = *place;
    let live = f.live;
    let keys = &mut f.key_points[..live];
    let (lo, hi) = keys.iter().fold(
        (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), k| (lo.min(*k), hi.max(*k)),
    );
    grid.reset(lo, hi, s, live);
    let reach_max = if place.settling {
        SEARCH_SPACINGS
            .max(((hi - lo).length() / s).ceil() as i64 + 2)
            .min((SETTLING_SPACINGS as f64 * place.spacing / s).ceil() as i64)
    } else {
        SEARCH_SPACINGS
    };
    let mut m = 0;
    for (k, key) in keys.iter().enumerate() {
        if moved.get(m) == Some(&k) {
            m += 1;
        } else {
            grid.insert(k, *key);
        }
    }
    let lattice = Lattice::new(f.leader_key, f.heading, s);
    let anchor = f.leader_key;
    // A site in an obstacle's shadow from the leader would be reached only round the obstacle.
    let hull = need.min(s * 0.5);
    let from_anchor = (anchor, sight(slots, anchor, hull));
    for (placed, &k) in moved.iter().enumerate() {
        let q = keys[k];
        if placed >= PLACED_AT_MOST {
            keys[k] = room.clamp(push_out(slots, q, need).0);
            grid.insert(k, keys[k]);
            continue;
        }
        let auv = auv_at(k).unwrap_or(anchor);
        let from_auv = (auv, sight(slots, auv, hull));
        let free_seen_by = |sight_lines: &[(Vec2, f64)], sites: &mut Vec<(f64, Vec2)>| {
            lattice.nearest(q, reach_max, sites, |site| {
                room.contains(site)
                    && grid.nearest(keys, site, s, k) >= s * (1.0 - 1e-9)
                    && nearest_surface(slots, site, need).is_none()
                    && sight_lines
                        .iter()
                        .all(|&(from, margin)| sees(slots, from, site, margin))
            })
        };
        // In sight of the leader key point and of the AUV; else (an AUV far back behind the
        // clutter, that sees none of it yet) of the leader key point alone.
        let free = free_seen_by(&[from_anchor, from_auv], sites)
            .or_else(|| free_seen_by(&[from_anchor], sites));
        keys[k] = free.unwrap_or_else(|| room.clamp(push_out(slots, q, need).0));
        grid.insert(k, keys[k]);
    }
}

/// The formation's hexagonal lattice about the leader key point: rows across the heading, s apart
/// along them, the next row √3/2·s behind.
struct Lattice {
    anchor: Vec2,
    across: Vec2,
    ahead: Vec2,
    back: Vec2,
    s: f64,
}

impl Lattice {
    fn new(anchor: Vec2, heading: f64, s: f64) -> Lattice {
        let across = Vec2::from_heading(heading + std::f64::consts::FRAC_PI_2) * s;
        let ahead = Vec2::from_heading(heading) * s;
        let back = ahead * -SIN_60 + across * 0.5;
        Lattice {
            anchor,
            across,
            ahead,
            back,
            s,
        }
    }

    /// The nearest site to `q` that is `free`, within `reach_max` rows and places of q's own:
    /// boxes of doubling reach about q, and within a box only the sites nearer than any site
    /// outside it (its inscribed radius), nearest first (ties by coordinates).
    fn nearest(
        &self,
        q: Vec2,
        reach_max: i64,
        sites: &mut Vec<(f64, Vec2)>,
        free: impl Fn(Vec2) -> bool,
    ) -> Option<Vec2> {
        let s2 = self.s * self.s;
        // q's lattice coordinates (a along a row, b rows back), to search about.
        let rel = q - self.anchor;
        let b0 = (rel.dot(self.ahead) / s2 / -SIN_60).round() as i64;
        let a0 = ((rel - self.back * b0 as f64).dot(self.across) / s2).round() as i64;
        let mut reach = 2;
        while reach <= reach_max {
            sites.clear();
            let inside = reach as f64 * self.s * SIN_60;
            for b in b0 - reach..=b0 + reach {
                for a in a0 - reach..=a0 + reach {
                    let site = self.anchor + self.across * a as f64 + self.back * b as f64;
                    let d = site.distance(q);
                    if d <= inside {
                        sites.push((d, site));
                    }
                }
            }
            sites.sort_by(|x, y| {
                x.0.total_cmp(&y.0)
                    .then(x.1.x.total_cmp(&y.1.x))
                    .then(x.1.y.total_cmp(&y.1.y))
            });
            if let Some(site) = sites.iter().map(|x| x.1).find(|&site| free(site)) {
                return Some(site);
            }
            reach *= 2;
        }
        None
    }
}

/// sin 60°, √3/2: the lattice's row pitch in spacings.
const SIN_60: f64 = 0.866_025_403_784_438_6;
