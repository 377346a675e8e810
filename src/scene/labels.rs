//! Labels that never overlap. A [`Labeller`] puts each label at the first of its candidate places
//! around its anchor (nearest first: above right, above, below right, below, right, left, …, then
//! the same one ring farther out) whose box meets no label put before it and covers no blocked
//! point (a path's vertices, densified; AUVs; outlines). When every place covers a blocked point,
//! the nearest place clear of the other labels is taken; when there is none of those either, the
//! label is left out (AUV numbers in a dense swarm) — two labels never overlap.

use super::{Item, Layer, Prim};
use crate::geometry::Vec2;
use std::collections::BTreeMap;

/// About how wide `s` is at `size` px in the sans-serif the backends use, px.
pub fn text_width(s: &str, size: f64) -> f64 {
    s.chars().count() as f64 * size * 0.58
}

/// The box text set from `at` (baseline, start anchor) covers: top-left and bottom-right, px.
pub fn text_box(at: Vec2, text: &str, size: f64) -> [Vec2; 2] {
    [
        at - Vec2::new(0.0, size * 0.8),
        at + Vec2::new(text_width(text, size), size * 0.25),
    ]
}

fn overlaps(a: &[Vec2; 2], b: &[Vec2; 2]) -> bool {
    a[0].x < b[1].x && b[0].x < a[1].x && a[0].y < b[1].y && b[0].y < a[1].y
}

/// Whether `q` lies inside the polygon `points` (even-odd rule).
fn inside(points: &[Vec2], q: Vec2) -> bool {
    let n = points.len();
    let mut inside = false;
    for k in 0..n {
        let (a, b) = (points[k], points[(k + n - 1) % n]);
        if (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

/// Side of the grid cells blocked points are kept in, px.
const CELL: f64 = 16.0;
/// Spacing of the points a blocked polyline is sampled at, px.
const SAMPLE: f64 = 4.0;
/// Rings of candidate places tried unless told (one label's height apart).
const RINGS: usize = 8;

/// Places labels one by one (see the module's documentation).
#[derive(Debug, Default)]
pub struct Labeller {
    placed: Vec<[Vec2; 2]>,
    blocked: BTreeMap<(i64, i64), Vec<Vec2>>,
    /// Rings of candidates beyond the first (0: the default).
    rings: usize,
}

impl Labeller {
    /// A labeller with nothing placed or blocked.
    pub fn new() -> Labeller {
        Labeller::default()
    }

    /// A labeller that looks `rings` label heights out for a clear place (a figure's few labels
    /// may go far, with a leader line; an AUV's number should stay near or be left out).
    pub fn reaching(rings: usize) -> Labeller {
        Labeller {
            rings,
            ..Labeller::default()
        }
    }

    /// Labels must not cover point `p` (px).
    pub fn block(&mut self, p: Vec2) {
        if p.is_finite() {
            let key = ((p.x / CELL).floor() as i64, (p.y / CELL).floor() as i64);
            self.blocked.entry(key).or_default().push(p);
        }
    }

    /// Labels must not cover the polyline through `points` (sampled every few pixels).
    pub fn block_polyline(&mut self, points: &[Vec2], closed: bool) {
        let n = points.len();
        let segments = if closed { n } else { n.saturating_sub(1) };
        for k in 0..segments {
            let (a, b) = (points[k], points[(k + 1) % n]);
            let steps = ((b - a).length() / SAMPLE).ceil().clamp(1.0, 10_000.0) as usize;
            for s in 0..steps {
                self.block(a + (b - a) * (s as f64 / steps as f64));
            }
        }
        if let Some(last) = points.last() {
            self.block(*last);
        }
    }

    /// Labels must not cover what `items` draw on the world's layers (paths, outlines, discs).
    pub fn block_items<'a>(&mut self, items: impl IntoIterator<Item = &'a Item>) {
        for item in items {
            if matches!(item.layer, Layer::Background | Layer::Labels | Layer::Field) {
                continue;
            }
            match &item.prim {
                Prim::Path { points, closed } => {
                    self.block_polyline(points, *closed);
                    if *closed && item.layer == Layer::Obstacles {
                        self.block_inside(points);
                    }
                }
                Prim::Segments { points } => {
                    for pair in points.chunks_exact(2) {
                        self.block_polyline(pair, false);
                    }
                }
                Prim::Circle { center, radius } => self.block_disc(*center, *radius),
                Prim::Discs { centers, radius } => {
                    for c in centers {
                        self.block_disc(*c, *radius);
                    }
                }
                Prim::Arrow { from, to } => self.block_polyline(&[*from, *to], false),
                Prim::Raster { .. } | Prim::Text { .. } => {}
            }
        }
    }

    /// Labels must not cover the inside of the polygon `points` (a grid of points inside it).
    pub fn block_inside(&mut self, points: &[Vec2]) {
        let (lo, hi) = points.iter().fold(
            (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let step = 2.0 * SAMPLE;
        let (nx, ny) = (((hi.x - lo.x) / step).ceil(), ((hi.y - lo.y) / step).ceil());
        if !(nx.is_finite() && ny.is_finite()) || nx * ny > 100_000.0 {
            return;
        }
        for i in 0..=nx as usize {
            for j in 0..=ny as usize {
                let q = lo + Vec2::new(i as f64 * step, j as f64 * step);
                if inside(points, q) {
                    self.block(q);
                }
            }
        }
    }

    /// Labels must not cover a disc (its centre and eight points of its rim).
    pub fn block_disc(&mut self, c: Vec2, r: f64) {
        self.block(c);
        for k in 0..8 {
            let a = k as f64 * std::f64::consts::FRAC_PI_4;
            self.block(c + Vec2::new(libm::cos(a), libm::sin(a)) * r);
        }
    }

    fn covers_blocked(&self, b: &[Vec2; 2]) -> bool {
        let (x0, y0) = (
            (b[0].x / CELL).floor() as i64,
            (b[0].y / CELL).floor() as i64,
        );
        let (x1, y1) = (
            (b[1].x / CELL).floor() as i64,
            (b[1].y / CELL).floor() as i64,
        );
        (x0..=x1).any(|i| {
            (y0..=y1).any(|j| {
                self.blocked.get(&(i, j)).is_some_and(|ps| {
                    ps.iter()
                        .any(|p| p.x > b[0].x && p.x < b[1].x && p.y > b[0].y && p.y < b[1].y)
                })
            })
        })
    }

    /// Where label `text` (at `size` px) goes near `anchor`, at least `clearance` px from it: the
    /// baseline start to draw it from, or `None` when every place meets another label.
    pub fn place(&mut self, anchor: Vec2, clearance: f64, text: &str, size: f64) -> Option<Vec2> {
        let w = text_width(text, size);
        let mut fallback = None;
        let rings = if self.rings == 0 { RINGS } else { self.rings };
        for ring in 0..rings {
            let d = clearance + ring as f64 * size;
            let up = -d;
            let down = d + size * 0.8;
            let mid = size * 0.3;
            for off in [
                Vec2::new(d, up),
                Vec2::new(-w / 2.0, up),
                Vec2::new(d, down),
                Vec2::new(-w / 2.0, down),
                Vec2::new(d, mid),
                Vec2::new(-d - w, mid),
                Vec2::new(-d - w, up),
                Vec2::new(-d - w, down),
            ] {
                let at = anchor + off;
                let b = text_box(at, text, size);
                if self.placed.iter().any(|p| overlaps(p, &b)) {
                    continue;
                }
                if !self.covers_blocked(&b) {
                    self.placed.push(b);
                    return Some(at);
                }
                fallback.get_or_insert((at, b));
            }
        }
        let (at, b) = fallback?;
        self.placed.push(b);
        Some(at)
    }

    /// The boxes placed so far.
    pub fn boxes(&self) -> &[[Vec2; 2]] {
        &self.placed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SimRng;

    #[test]
    fn placed_labels_never_overlap_and_avoid_what_is_blocked() {
        let mut rng = SimRng::new(3);
        for round in 0..200 {
            let mut l = Labeller::new();
            let n = 2 + round % 60;
            // A crowd in a small box: many must move out, or be left out.
            let side = 40.0 + rng.uniform() * 200.0;
            let anchors: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.uniform() * side, rng.uniform() * side))
                .collect();
            for a in &anchors {
                l.block_disc(*a, 3.0);
            }
            let mut free = 0;
            for (k, a) in anchors.iter().enumerate() {
                if let Some(at) = l.place(*a, 4.0, &format!("{}", k + 1), 11.0) {
                    let b = text_box(at, &format!("{}", k + 1), 11.0);
                    free += usize::from(
                        !anchors
                            .iter()
                            .any(|p| p.x > b[0].x && p.x < b[1].x && p.y > b[0].y && p.y < b[1].y),
                    );
                }
            }
            let boxes = l.boxes();
            for i in 0..boxes.len() {
                for j in 0..i {
                    assert!(
                        !overlaps(&boxes[i], &boxes[j]),
                        "round {round}: {i} and {j}"
                    );
                }
            }
            // Room enough: every label placed, none on an AUV.
            if side >= 200.0 && n <= 10 {
                assert_eq!(boxes.len(), n);
                assert_eq!(free, n, "round {round}");
            }
        }
    }

    #[test]
    fn the_inside_of_a_polygon_is_blocked() {
        let mut l = Labeller::new();
        let square = [
            Vec2::new(0.0, 0.0),
            Vec2::new(100.0, 0.0),
            Vec2::new(100.0, 100.0),
            Vec2::new(0.0, 100.0),
        ];
        l.block_inside(&square);
        let at = l.place(Vec2::new(50.0, 50.0), 2.0, "label", 10.0).unwrap();
        let b = text_box(at, "label", 10.0);
        let square_box = [Vec2::ZERO, Vec2::splat(100.0)];
        assert!(!overlaps(&b, &square_box), "{b:?}");
    }
}
