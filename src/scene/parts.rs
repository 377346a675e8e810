//! The pieces of a world as scene primitives: obstacles and their Q* rings, the virtual formation,
//! vehicles, thinned paths, axes in metres, the goal.

use super::{palette, Anchor, Color, Labeller, Layer, Prim, Scene, Style, View};
use crate::geometry::{Planar, Vec2};
use crate::metrics::History;
use crate::obstacle::{Obstacle, Prepared};

/// Points around an obstacle's boundary pushed out by `offset` metres along the normal (the level
/// set `sd = offset`), in world coordinates. For circles, ellipses and rectangles this is the exact
/// parallel curve; at a polygon's concave corners points that land off the level set are dropped.
pub fn outline(o: &Obstacle, offset: f64, samples: usize) -> Vec<Vec2> {
    let prep = Prepared::new(o);
    let raw: Vec<Vec2> = match o {
        Obstacle::Circle { center, radius } => (0..samples)
            .map(|k| {
                *center
                    + Vec2::from_heading(std::f64::consts::TAU * k as f64 / samples as f64)
                        * (radius + offset)
            })
            .collect(),
        Obstacle::Ellipse {
            center,
            semi_axes,
            angle,
        } => (0..samples)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / samples as f64;
                let local = Vec2::new(semi_axes.x * libm::cos(t), semi_axes.y * libm::sin(t));
                let n = Vec2::new(libm::cos(t) / semi_axes.x, libm::sin(t) / semi_axes.y)
                    .unit_or_zero();
                *center + (local + n * offset).rotated_by(*angle)
            })
            .collect(),
        Obstacle::Rectangle {
            center,
            size,
            angle,
        } => {
            let h = *size * 0.5;
            let corners = [
                Vec2::new(h.x, h.y),
                Vec2::new(-h.x, h.y),
                Vec2::new(-h.x, -h.y),
                Vec2::new(h.x, -h.y),
            ];
            let per = (samples / 4).max(2);
            let mut pts = Vec::new();
            for (k, c) in corners.iter().enumerate() {
                let a0 = std::f64::consts::FRAC_PI_2 * k as f64;
                for j in 0..=per {
                    let a = a0 + std::f64::consts::FRAC_PI_2 * j as f64 / per as f64;
                    pts.push(*center + (*c + Vec2::from_heading(a) * offset).rotated_by(*angle));
                }
            }
            pts
        }
        Obstacle::Polygon { vertices } => {
            // Counter-clockwise order makes the outward normal of edge a→b equal to (e.y, −e.x).
            let mut vs = vertices.clone();
            if crate::obstacle::signed_area(&vs) < 0.0 {
                vs.reverse();
            }
            let n = vs.len();
            let normal = |i: usize| {
                let e = (vs[(i + 1) % n] - vs[i]).unit_or_zero();
                Vec2::new(e.y, -e.x)
            };
            let per = (samples / n).max(4);
            let mut pts = Vec::new();
            for i in 0..n {
                let (a, b) = (vs[i], vs[(i + 1) % n]);
                // The corner arc from the previous edge's normal to this one's.
                let (a0, a1) = (normal((i + n - 1) % n).heading(), normal(i).heading());
                let da = crate::geometry::wrap_angle(a1 - a0);
                for s in 0..8 {
                    pts.push(a + Vec2::from_heading(a0 + da * s as f64 / 8.0) * offset);
                }
                for j in 0..per {
                    pts.push(a.lerp_monotonic(b, j as f64 / per as f64) + normal(i) * offset);
                }
            }
            pts
        }
    };
    if offset <= 0.0 {
        return raw;
    }
    raw.into_iter()
        .filter(|p| (prep.distance(*p) - offset).abs() <= 0.01 * offset.max(1.0))
        .collect()
}

/// Adds an obstacle, filled, in world coordinates mapped by `view`.
pub fn push_obstacle(scene: &mut Scene, view: &View, o: &Obstacle, highlight: bool) {
    let pts: Vec<Vec2> = outline(o, 0.0, 96)
        .into_iter()
        .map(|p| view.px(p))
        .collect();
    let pts = match o {
        Obstacle::Polygon { vertices } => vertices.iter().map(|p| view.px(*p)).collect(),
        _ => pts,
    };
    let style = Style::fill(palette::OBSTACLE.alpha(if highlight { 255 } else { 230 }))
        .with_stroke(
            if highlight {
                palette::INK
            } else {
                palette::OBSTACLE_EDGE
            },
            if highlight { 2.5 } else { 1.2 },
        );
    scene.push(
        Layer::Obstacles,
        Prim::Path {
            points: pts,
            closed: true,
        },
        style,
    );
}

/// The Q* ring of an obstacle in world coordinates: the level set at hull distance Q* (centre
/// distance Q* + r_auv). It depends on the obstacle and the parameters only: the page computes it
/// once per edit ([`RingCache`]), not every frame (256 polygons of 256 vertices took 1.07 s a frame
/// before).
pub fn ring(o: &Obstacle, distance: f64) -> Vec<Vec2> {
    outline(o, distance, 160)
}

/// The rings of a world's obstacles, kept until the key given changes (the session's field
/// version, bumped by every edit of the obstacles or the parameters), and computed a few at a time
/// when a work bound is given: 256 polygons of 256 vertices take about a second to outline, so the
/// page spreads them over frames (rings appear in turn) instead of blocking one.
#[derive(Clone, Debug, Default)]
pub struct RingCache {
    key: Option<u64>,
    rings: Vec<Vec<Vec2>>,
}

/// The work of outlining an obstacle's ring: distance evaluations times the edges each looks at.
fn ring_work(o: &Obstacle) -> usize {
    match o {
        Obstacle::Polygon { vertices } => 12 * vertices.len() * vertices.len(),
        _ => 200,
    }
}

impl RingCache {
    /// The rings of `world`'s obstacles (the first ones only, while some are still to come):
    /// computed again when `key` differs from the last, at most about `work` edge tests a call
    /// (`None`: all at once; at least one ring a call).
    pub fn get(
        &mut self,
        world: &crate::mission::World,
        key: u64,
        work: Option<usize>,
    ) -> &[Vec<Vec2>] {
        if self.key != Some(key) {
            self.rings.clear();
            self.key = Some(key);
        }
        let p = world.params();
        let d = p.influence_distance + p.auv_radius;
        let mut spent = 0;
        for s in &world.obstacles()[self.rings.len()..] {
            let cost = ring_work(s.obstacle());
            if work.is_some_and(|w| spent > 0 && spent + cost > w) {
                break;
            }
            spent += cost;
            self.rings.push(ring(s.obstacle(), d));
        }
        &self.rings
    }
}

/// Adds an obstacle's Q* ring (world coordinates, from [`ring`]).
pub fn push_ring(scene: &mut Scene, view: &View, ring: &[Vec2]) {
    let pts: Vec<Vec2> = ring.iter().map(|p| view.px(*p)).collect();
    if pts.len() > 2 {
        scene.push(
            Layer::Rings,
            Prim::Path {
                points: pts,
                closed: true,
            },
            Style::stroke(palette::RING, 1.0).dashed(5.0, 4.0),
        );
    }
}

/// Adds a virtual formation: its dashed `edges` (pairs of slots) between `key_points` and the key
/// points themselves.
pub fn push_formation(
    scene: &mut Scene,
    view: &View,
    edges: &[(usize, usize)],
    key_points: &[Vec2],
) {
    let n = key_points.len();
    // What lies wholly outside the visible part is left out (a swarm's formation can reach far
    // beyond the world: 10,000 AUVs in the rigid shape make a column kilometres long).
    let [lo, hi] = scene.visible();
    let (lo, hi) = (lo - Vec2::splat(3.0), hi + Vec2::splat(3.0));
    let mut seg = Vec::new();
    for &(a, b) in edges.iter().filter(|(a, b)| *a.max(b) < n) {
        let (pa, pb) = (view.px(key_points[a]), view.px(key_points[b]));
        let (smin, smax) = (pa.min(pb), pa.max(pb));
        if smax.x >= lo.x && smax.y >= lo.y && smin.x <= hi.x && smin.y <= hi.y {
            seg.extend([pa, pb]);
        }
    }
    // Dashes cost the rasteriser per dash: a swarm's mesh of edges is drawn solid and fainter
    // (docs/PERFORMANCE.md has what dashing it cost).
    let style = if n > BATCH_TRAILS_ABOVE {
        Style::stroke(palette::KEY.alpha(110), 1.0)
    } else {
        Style::stroke(palette::KEY, 1.3).dashed(6.0, 4.0)
    };
    scene.push(Layer::Formation, Prim::Segments { points: seg }, style);
    scene.push(
        Layer::Formation,
        Prim::Discs {
            centers: key_points
                .iter()
                .map(|k| view.px(*k))
                .filter(|c| c.x >= lo.x && c.y >= lo.y && c.x <= hi.x && c.y <= hi.y)
                .collect(),
            radius: 2.5,
        },
        Style::fill(palette::KEY),
    );
}

/// Adds AUVs as discs of their true radius with their index.
pub fn push_vehicles(
    scene: &mut Scene,
    view: &View,
    positions: &[Vec2],
    velocities: Option<&[Vec2]>,
    radius: f64,
    labels: bool,
) {
    let r = view.len(radius).max(2.5);
    // The numbers never overlap one another or an AUV (a number with no room is left out).
    let mut numbers = Labeller::new();
    if labels && positions.len() <= 64 {
        for x in positions {
            numbers.block_disc(view.px(*x), r);
        }
    }
    // The discs by colour: one item per colour however large the swarm (one fill and one stroke
    // each in the canvas).
    let colours = palette::AUV.len();
    for k in 0..colours.min(positions.len()) {
        scene.push(
            Layer::Vehicles,
            Prim::Discs {
                centers: positions
                    .iter()
                    .skip(k)
                    .step_by(colours)
                    .map(|x| view.px(*x))
                    .collect(),
                radius: r,
            },
            Style::fill(palette::auv(k)).with_stroke(Color::rgb(255, 255, 255), 1.0),
        );
    }
    let mut heads = Vec::new();
    for (i, x) in positions.iter().enumerate() {
        let c = view.px(*x);
        if let Some(v) = velocities {
            let d = Vec2::new(v[i].x, -v[i].y).unit_or_zero();
            if d != Vec2::ZERO {
                heads.extend([c, c + d * (r * 1.8)]);
            }
        }
        if labels && positions.len() <= 64 {
            let n = format!("{}", i + 1);
            if let Some(at) = numbers.place(c, r + 1.0, &n, 11.0) {
                scene.text(at, n, 11.0, Anchor::Start);
            }
        }
    }
    if !heads.is_empty() {
        scene.push(
            Layer::Vehicles,
            Prim::Segments { points: heads },
            Style::stroke(palette::INK, 1.5),
        );
    }
}

/// An open polyline through world points, on the formation layer (routes, detours, patrols).
pub fn push_open_path(
    scene: &mut Scene,
    view: &View,
    points: impl Iterator<Item = Vec2>,
    style: Style,
) {
    let points = points.map(|q| view.px(q)).collect();
    scene.push(
        Layer::Formation,
        Prim::Path {
            points,
            closed: false,
        },
        style,
    );
}

/// Most points drawn per path (longer histories are thinned evenly, keeping the last point).
pub const MAX_PATH_POINTS: usize = 512;

/// A path's points closer than this (pixels) to the point kept before are left out: at a swarm's
/// scale a pixel holds many ticks of a trail, and steps of a fraction of a pixel each cost drawing
/// time and show nothing.
pub const MIN_PIXELS_APART: f64 = 1.0;

/// Most trail points a frame draws in all: a swarm's trails are thinned so that 10,000 of them cost
/// what a few hundred do (each keeps at least [`MIN_TRAIL_POINTS`]).
pub const MAX_TRAIL_POINTS: usize = 40_000;
/// Fewest points a trail is thinned to.
pub const MIN_TRAIL_POINTS: usize = 8;
/// Above this many AUVs a swarm is drawn for its size: the trails of one colour are one item
/// (segments, one stroke), not a polyline each, and the formation's edges are solid, not dashed.
const BATCH_TRAILS_ABOVE: usize = 64;

/// Adds a world-coordinate path as a polyline, thinned evenly to at most [`MAX_PATH_POINTS`] (the
/// last point kept).
pub fn push_thinned_path(scene: &mut Scene, view: &View, path: &[Vec2], style: Style) {
    for run in thinned_runs(view, path, MAX_PATH_POINTS) {
        scene.push(
            Layer::Paths,
            Prim::Path {
                points: run,
                closed: false,
            },
            style,
        );
    }
}

/// `path` thinned evenly to at most `max` points (the last kept), in pixels, without points closer
/// than [`MIN_PIXELS_APART`] to the point before, clipped to the world: the runs inside it.
fn thinned_runs(view: &View, path: &[Vec2], max: usize) -> Vec<Vec<Vec2>> {
    let stride = path.len().div_ceil(max.max(2)).max(1);
    let mut pts: Vec<Vec2> = Vec::with_capacity(path.len() / stride + 2);
    for p in path.iter().step_by(stride) {
        let p = view.px(*p);
        if pts
            .last()
            .is_none_or(|l| l.distance_squared(p) >= MIN_PIXELS_APART * MIN_PIXELS_APART)
        {
            pts.push(p);
        }
    }
    if let Some(last) = path.last().map(|p| view.px(*p)) {
        if pts.last() != Some(&last) {
            pts.push(last);
        }
    }
    // Clipped to the world: a trail that left it (a route round the edge, a drift) stops at it.
    let (lo, hi) = (view.px(view.bounds.min), view.px(view.bounds.max));
    let rect = (Vec2::new(lo.x, hi.y), Vec2::new(hi.x, lo.y));
    let mut runs = clip_polyline(&pts, rect);
    runs.retain(|r| r.len() > 1);
    runs
}

/// The parts of a polyline inside the rectangle `(min, max)`, each a polyline of its own
/// (Liang–Barsky on every segment; a run breaks where the line leaves the rectangle).
pub fn clip_polyline(points: &[Vec2], rect: (Vec2, Vec2)) -> Vec<Vec<Vec2>> {
    let (min, max) = rect;
    let mut runs: Vec<Vec<Vec2>> = Vec::new();
    let mut run: Vec<Vec2> = Vec::new();
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d = b - a;
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        let mut inside = true;
        for (p, q) in [
            (-d.x, a.x - min.x),
            (d.x, max.x - a.x),
            (-d.y, a.y - min.y),
            (d.y, max.y - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    inside = false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if !inside || t0 > t1 {
            if run.len() > 1 {
                runs.push(std::mem::take(&mut run));
            }
            run.clear();
            continue;
        }
        // The segment's own ends where it keeps them, so the runs join exactly.
        let p0 = if t0 == 0.0 { a } else { a + d * t0 };
        let p1 = if t1 == 1.0 { b } else { a + d * t1 };
        if run.last() != Some(&p0) {
            if run.len() > 1 {
                runs.push(std::mem::take(&mut run));
            }
            run.clear();
            run.push(p0);
        }
        run.push(p1);
        if t1 < 1.0 {
            runs.push(std::mem::take(&mut run));
        }
    }
    if run.len() > 1 {
        runs.push(run);
    }
    runs
}

/// Adds each tracked AUV's path from a history.
pub fn push_paths(scene: &mut Scene, view: &View, history: &History, upto: usize) {
    let n = history.paths.len();
    let max = (MAX_TRAIL_POINTS / n.max(1)).clamp(MIN_TRAIL_POINTS, MAX_PATH_POINTS);
    let style = |i: usize| Style::stroke(palette::auv(i).alpha(200), 1.4);
    if n <= BATCH_TRAILS_ABOVE {
        for (i, path) in history.paths.iter().enumerate() {
            let path = &path[..path.len().min(upto)];
            for run in thinned_runs(view, path, max) {
                scene.push(
                    Layer::Paths,
                    Prim::Path {
                        points: run,
                        closed: false,
                    },
                    style(i),
                );
            }
        }
        return;
    }
    // A swarm: one item of segments per colour.
    let colours = palette::AUV.len();
    let mut segments = vec![Vec::new(); colours];
    for (i, path) in history.paths.iter().enumerate() {
        let path = &path[..path.len().min(upto)];
        for run in thinned_runs(view, path, max) {
            for w in run.windows(2) {
                segments[i % colours].extend([w[0], w[1]]);
            }
        }
    }
    for (k, points) in segments.into_iter().enumerate() {
        if !points.is_empty() {
            scene.push(Layer::Paths, Prim::Segments { points }, style(k));
        }
    }
}

/// Adds a metre scale around a map view: a frame on the world bounds, ticks and labels on its bottom
/// and left edges, and the axis names.
pub fn push_axes(scene: &mut Scene, view: &View) {
    let b = view.bounds;
    let (bl, tr) = (view.px(b.min), view.px(b.max));
    scene.push(
        Layer::Overlay,
        Prim::Path {
            points: vec![bl, Vec2::new(tr.x, bl.y), tr, Vec2::new(bl.x, tr.y)],
            closed: true,
        },
        Style::stroke(palette::INK, 1.0),
    );
    let mut ticks = Vec::new();
    for t in crate::plot::nice_ticks(b.min.x, b.max.x, 10) {
        let x = view.px(Vec2::new(t, b.min.y)).x;
        ticks.extend([Vec2::new(x, bl.y), Vec2::new(x, bl.y + 5.0)]);
        scene.text(
            Vec2::new(x, bl.y + 17.0),
            format!("{t:.0}"),
            10.0,
            Anchor::Middle,
        );
    }
    for t in crate::plot::nice_ticks(b.min.y, b.max.y, 6) {
        let y = view.px(Vec2::new(b.min.x, t)).y;
        ticks.extend([Vec2::new(bl.x - 5.0, y), Vec2::new(bl.x, y)]);
        scene.text(
            Vec2::new(bl.x - 8.0, y + 3.5),
            format!("{t:.0}"),
            10.0,
            Anchor::End,
        );
    }
    scene.push(
        Layer::Overlay,
        Prim::Segments { points: ticks },
        Style::stroke(palette::INK, 1.0),
    );
    scene.text(
        Vec2::new((bl.x + tr.x) / 2.0, bl.y + 32.0),
        "x (m)",
        11.0,
        Anchor::Middle,
    );
    scene.vertical_text(Vec2::new(bl.x - 34.0, (bl.y + tr.y) / 2.0), "y (m)", 11.0);
}

/// Adds the goal marker.
pub fn push_goal(scene: &mut Scene, view: &View, goal: Vec2) {
    let g = view.px(goal);
    scene.push(
        Layer::Formation,
        Prim::Circle {
            center: g,
            radius: 6.0,
        },
        Style::stroke(palette::GOAL, 2.0),
    );
    scene.push(
        Layer::Formation,
        Prim::Segments {
            points: vec![
                g + Vec2::new(-9.0, 0.0),
                g + Vec2::new(9.0, 0.0),
                g + Vec2::new(0.0, -9.0),
                g + Vec2::new(0.0, 9.0),
            ],
        },
        Style::stroke(palette::GOAL, 1.5),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ring_cache_computes_again_only_for_a_new_key() {
        let mut w = crate::mission::World::new(crate::preset("paper").unwrap()).unwrap();
        let mut cache = RingCache::default();
        let first = cache.get(&w, 1, None).to_vec();
        assert_eq!(first.len(), 2);
        // The same key: the same rings, even after the world changed (the key says when).
        let o = w.obstacles()[0].obstacle().translated(Vec2::new(5.0, 0.0));
        w.set_obstacle(0, o).unwrap();
        assert_eq!(cache.get(&w, 1, None), &first[..]);
        // A new key and a small bound: one ring a call, the same rings in the end.
        assert_eq!(cache.get(&w, 2, Some(1)).len(), 1);
        let moved = cache.get(&w, 2, Some(1));
        assert_eq!(moved.len(), 2);
        assert!((moved[0][0].x - first[0][0].x - 5.0).abs() < 1e-9);
        assert_eq!(moved[1], first[1]);
    }

    #[test]
    fn rings_lie_on_the_level_set() {
        for o in crate::scenario::preset("paper").unwrap().obstacles {
            let prep = Prepared::new(&o);
            let pts = outline(&o, 8.5, 160);
            assert!(pts.len() > 100);
            for p in pts {
                assert!((prep.distance(p) - 8.5).abs() < 1e-6, "{o:?} at {p:?}");
            }
        }
    }
}

#[cfg(test)]
mod clip_tests {
    use super::*;

    #[test]
    fn a_polyline_is_cut_where_it_leaves_the_rectangle() {
        let rect = (Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0));
        // Inside: unchanged.
        let inside = vec![
            Vec2::new(1.0, 1.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(9.0, 2.0),
        ];
        assert_eq!(clip_polyline(&inside, rect), vec![inside.clone()]);
        // Out and back in: two runs, each ending on the edge.
        let out_and_in = vec![
            Vec2::new(5.0, 5.0),
            Vec2::new(15.0, 5.0),
            Vec2::new(15.0, 8.0),
            Vec2::new(5.0, 8.0),
        ];
        let runs = clip_polyline(&out_and_in, rect);
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[0], vec![Vec2::new(5.0, 5.0), Vec2::new(10.0, 5.0)]);
        assert_eq!(runs[1], vec![Vec2::new(10.0, 8.0), Vec2::new(5.0, 8.0)]);
        // Wholly outside: nothing.
        assert!(clip_polyline(&[Vec2::new(-5.0, -5.0), Vec2::new(-1.0, -9.0)], rect).is_empty());
        // Every point of every run lies in the rectangle.
        let zig: Vec<Vec2> = (0..40)
            .map(|k| Vec2::new(k as f64 * 0.4 - 3.0, if k % 2 == 0 { -4.0 } else { 14.0 }))
            .collect();
        for r in clip_polyline(&zig, rect) {
            for p in r {
                assert!(
                    (0.0..=10.0).contains(&p.x) && (0.0..=10.0).contains(&p.y),
                    "{p:?}"
                );
            }
        }
    }
}
