//! The virtual formation (docs/METHOD.md §2): shapes as offsets in the leader's frame, and the rule by
//! which each shape scales to any number of AUVs.
//!
//! A shape is a list of offsets `o_k` (+x ahead, +y to the left); key point 0 is the leader's and
//! sits at the origin. Key point k is at `Tar_k = Tar_0 + R(psi)·o_k`. Every shape is built from one
//! length, its pitch ([`Shape::pitch`]). Each shape is a family over N: up to its outline's size
//! ([`Shape::outline_size`]) the rule below at the paper's `spacing` s; past it the shape **fills**,
//! as the part of a hexagonal lattice that its outline, grown about the leader, holds first
//! (`fill.rs`, and the outlines in `filled.rs`), at the fill's pitch `2·r_auv + g_f` (hulls `g_f`
//! apart, 2 m at the defaults), so its extent grows as √N: no key point lies farther than
//! 1.5·pitch·√N from the centroid, nor, at the defaults, farther than 1.5·(3·r_auv)·√N
//! (`tests/formations.rs`, every N to the engine's limit). Past its outline the square's grid is at
//! the fill's pitch too. The hexagonal lattice, not a
//! square one: it packs 15 % more AUVs in an area at the same spacing, every site has six neighbours
//! exactly s away, and its cells are triangles, so a filled shape's dashed lines are a rigid
//! framework as the paper's quadrilateral with its diagonal is.
//!
//! | shape | outline size | rule up to it |
//! | --- | --- | --- |
//! | `rigid` | 6 | The paper's rigid framework, generalised as a triangle strip: key point k ≥ 1 sits in column `⌈k/2⌉` behind the leader (x = −⌈k/2⌉·s), odd k on the left (y = +0.8·s), even k on the right (y = −0.8·s). Edges join k to k+1 and k+2: 2N−3 edges, the smallest rigid framework (Henneberg). For N = 4 this is the paper's quadrilateral with one diagonal, five dashed lines. |
//! | `triangle` | 6 | The outline of an equilateral triangle, apex at the leader, side m·s with m = ⌈N/3⌉, on 3m lattice points s apart. The corners come first, then the base from its middle outwards, then the sides from the back forwards. For N = 4: apex, two base corners, base middle (the paper's Fig. 5). |
//! | `line` | any N | A column behind the leader: o_k = (−k·s, 0). The shape that passes a gap; it never fills. |
//! | `column` | any N | k lanes s apart behind the leader, rows s apart (`column.rs`): the shape that passes a gap wider than the line needs. One lane is the line. Not on the menu: the mission picks k from the gap. |
//! | `wedge` | 7 | A V with the leader at its tip: arms at ±45° behind it, odd k left, even k right, neighbours s apart along each arm. |
//! | `diamond` | 8 | The outline of a square turned 45° (a rhombus), front vertex at the leader, side m·s with m = ⌈N/4⌉, on 4m lattice points; corners first (front, left, right, back), then edge points from the back forwards. |
//! | `square` | 9 | A grid of c = ⌈√N⌉ columns, rows behind the leader's row; the leader at the centre of the front row (for even c, just left of it). Past 9 the same grid at the fill's pitch. |
//! | `echelon` | 5 | A diagonal behind and to the right: o_k = (−k, −k)·s/√2. |
//! | `ring` | 12 | N points on a circle of radius max(s, N·s/2π) that passes through the leader, the circle's centre straight behind it. Filled: concentric rings. |
//! | `custom` | its offsets | The given offsets, shifted so the first is the leader's; with more AUVs than offsets the lattice grows round them. |

mod column;
mod fill;
mod filled;

pub use column::{lanes_for, needed_width};

use crate::error::Error;
use crate::geometry::Planar;
use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_1_SQRT_2, SQRT_2};

/// A formation shape.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// The paper's rigid shape (a triangle strip; see the module table).
    #[default]
    Rigid,
    /// Triangle outline (the paper's Fig. 5).
    Triangle,
    /// A column behind the leader: the shape that passes a narrow gap.
    Line,
    /// A column of this many lanes behind the leader (`column.rs`): the shape that passes a gap
    /// wider than the line needs. One lane is the line.
    Column(usize),
    /// V with the leader at the tip.
    Wedge,
    /// Rhombus outline.
    Diamond,
    /// Square grid.
    Square,
    /// Diagonal behind and to the right.
    Echelon,
    /// Circle through the leader.
    Ring,
    /// User-given offsets in the leader's frame, m.
    Custom(Vec<Vec2>),
}

/// The names of the built-in shapes, in menu order.
pub const SHAPE_NAMES: &[&str] = &[
    "rigid", "triangle", "line", "wedge", "diamond", "square", "echelon", "ring",
];

/// Most lanes a column may have.
pub const MAX_LANES: usize = 128;

/// Most offsets a custom shape may give (more AUVs than offsets fill around them).
pub const MAX_CUSTOM_OFFSETS: usize = 64;

const RIGID_HALF_WIDTH: f64 = 0.8;

impl Shape {
    /// A built-in shape by name.
    pub fn from_name(name: &str) -> Result<Shape, Error> {
        Ok(match name {
            "rigid" => Shape::Rigid,
            "triangle" => Shape::Triangle,
            "line" => Shape::Line,
            "wedge" => Shape::Wedge,
            "diamond" => Shape::Diamond,
            "square" => Shape::Square,
            "echelon" => Shape::Echelon,
            "ring" => Shape::Ring,
            _ => {
                return Err(Error::field(
                    "shape",
                    format!(
                    "unknown shape {name:?}; expected one of {} (or {{\"custom\": [[x, y], …]}})",
                    SHAPE_NAMES.join(", ")
                ),
                ))
            }
        })
    }

    /// The shape's name (`custom` for custom offsets).
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Rigid => "rigid",
            Shape::Triangle => "triangle",
            Shape::Line => "line",
            Shape::Column(_) => "column",
            Shape::Wedge => "wedge",
            Shape::Diamond => "diamond",
            Shape::Square => "square",
            Shape::Echelon => "echelon",
            Shape::Ring => "ring",
            Shape::Custom(_) => "custom",
        }
    }

    /// Checks custom offsets and a column's lanes.
    pub fn validate(&self) -> Result<(), Error> {
        if let Shape::Column(k) = self {
            if !(1..=MAX_LANES).contains(k) {
                return Err(Error::field(
                    "shape.column",
                    format!("must have 1 to {MAX_LANES} lanes, got {k}"),
                ));
            }
        }
        if let Shape::Custom(o) = self {
            if o.is_empty() || o.len() > MAX_CUSTOM_OFFSETS {
                return Err(Error::field(
                    "shape.custom",
                    format!(
                        "must have 1 to {MAX_CUSTOM_OFFSETS} offsets, got {}",
                        o.len()
                    ),
                ));
            }
            for (i, p) in o.iter().enumerate() {
                if !p.is_finite() || p.x.abs() > 1e4 || p.y.abs() > 1e4 {
                    return Err(Error::field(
                        format!("shape.custom[{i}]"),
                        format!(
                            "each offset must be finite and within ±10000 m, got [{}, {}]",
                            p.x, p.y
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The most key points for which the shape is its outline (the table above); past it, it fills.
    pub fn outline_size(&self) -> usize {
        match self {
            Shape::Rigid | Shape::Triangle => 6,
            Shape::Wedge => 7,
            Shape::Diamond => 8,
            Shape::Echelon => 5,
            Shape::Ring => 12,
            Shape::Square => 9,
            Shape::Custom(o) => o.len(),
            Shape::Line | Shape::Column(_) => usize::MAX,
        }
    }

    /// Whether this is a shape that passes gaps: the line or a column of lanes.
    pub fn is_column(&self) -> bool {
        matches!(self, Shape::Line | Shape::Column(_))
    }

    /// The column's lanes: 1 for the line, 0 for a shape that is not a column.
    pub fn lanes(&self) -> usize {
        match self {
            Shape::Line => 1,
            Shape::Column(k) => *k,
            _ => 0,
        }
    }

    /// The passing shape of `lanes` lanes: the line for one.
    pub fn column(lanes: usize) -> Shape {
        if lanes <= 1 {
            Shape::Line
        } else {
            Shape::Column(lanes)
        }
    }

    /// Whether `n` key points of this shape fill it (more than its outline holds).
    pub fn fills(&self, n: usize) -> bool {
        n > self.outline_size()
    }

    /// Whether `n` key points of this shape are a part of the hexagonal lattice (`fill.rs`): filled,
    /// and not the square, whose grid is already filled.
    fn on_lattice(&self, n: usize) -> bool {
        self.fills(n) && *self != Shape::Square
    }

    /// The spacing of `n` key points of this shape: `spacing` (s) up to its outline's size, `fill`
    /// (the fill's spacing, `2·r_auv + g_f`) past it. A formation keeps its resting shape's pitch in
    /// every shape it takes (the passing column too).
    pub fn pitch(&self, n: usize, spacing: f64, fill: f64) -> f64 {
        if self.fills(n) {
            fill
        } else {
            spacing
        }
    }

    /// [`Shape::offsets_into`] and [`Shape::edges`] at once: a filled shape's lattice is worked out
    /// once for both.
    pub fn layout_into(&self, n: usize, spacing: f64, out: &mut Vec<Vec2>) -> Vec<(usize, usize)> {
        if self.on_lattice(n) {
            let layout = filled::layout(self, n, spacing);
            out.clear();
            out.extend(layout.offsets);
            return layout.edges;
        }
        self.offsets_into(n, spacing, out);
        self.edges(n, spacing)
    }

    /// Writes the `n` offsets of this shape for `spacing` into `out` (cleared first).
    pub fn offsets_into(&self, n: usize, spacing: f64, out: &mut Vec<Vec2>) {
        out.clear();
        if self.on_lattice(n) {
            out.extend(filled::layout(self, n, spacing).offsets);
            return;
        }
        let s = spacing;
        match self {
            Shape::Rigid => {
                for k in 0..n {
                    out.push(rigid_offset(k, s));
                }
            }
            Shape::Line => {
                for k in 0..n {
                    out.push(Vec2::new(-(k as f64) * s, 0.0));
                }
            }
            Shape::Column(lanes) => column::offsets_into(n, *lanes, s, out),
            Shape::Wedge => {
                let d = s * std::f64::consts::FRAC_1_SQRT_2;
                for k in 0..n {
                    let c = k.div_ceil(2) as f64;
                    let side = if k % 2 == 1 { 1.0 } else { -1.0 };
                    out.push(Vec2::new(-c * d, side * c * d));
                }
            }
            Shape::Echelon => {
                let d = s * std::f64::consts::FRAC_1_SQRT_2;
                for k in 0..n {
                    out.push(Vec2::new(-(k as f64) * d, -(k as f64) * d));
                }
            }
            Shape::Square => {
                let c = ceil_sqrt(n);
                let mid = ((c - 1) / 2) as f64;
                for k in 0..n {
                    let (row, col) = ((k / c) as f64, (k % c) as f64);
                    out.push(Vec2::new(-row * s, (mid - col) * s));
                }
                // Move the leader (slot 0) to the middle of the front row.
                let lead = ((c - 1) / 2).min(n - 1);
                out.swap(0, lead);
            }
            Shape::Ring => {
                let r = (n as f64 * s / std::f64::consts::TAU).max(s);
                let centre = Vec2::new(-r, 0.0);
                for k in 0..n {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    out.push(centre + Vec2::from_heading(a) * r);
                }
                // cos/sin round-off: the leader is exactly at the origin.
                if let Some(first) = out.first_mut() {
                    *first = Vec2::ZERO;
                }
            }
            Shape::Triangle => polygon_outline(
                n,
                s,
                &[
                    Vec2::ZERO,
                    Vec2::new(-0.866_025_403_784_438_6, 0.5),
                    Vec2::new(-0.866_025_403_784_438_6, -0.5),
                ],
                1,
                out,
            ),
            Shape::Diamond => polygon_outline(
                n,
                s,
                &[
                    Vec2::ZERO,
                    Vec2::new(-FRAC_1_SQRT_2, FRAC_1_SQRT_2),
                    Vec2::new(-SQRT_2, 0.0),
                    Vec2::new(-FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
                ],
                2,
                out,
            ),
            Shape::Custom(o) => {
                let base = o[0];
                for p in o.iter().take(n) {
                    out.push(*p - base);
                }
                let rear = out
                    .iter()
                    .copied()
                    .fold(
                        Vec2::new(f64::INFINITY, 0.0),
                        |a, b| if b.x < a.x { b } else { a },
                    );
                let mut k = 1.0;
                while out.len() < n {
                    out.push(rear - Vec2::new(k * s, 0.0));
                    k += 1.0;
                }
            }
        }
    }

    /// The dashed lines drawn between `n` key points at `spacing` (pairs of slots, the smaller
    /// first). Only custom offsets filled round depend on the spacing.
    pub fn edges(&self, n: usize, spacing: f64) -> Vec<(usize, usize)> {
        if self.on_lattice(n) {
            return filled::layout(self, n, spacing).edges;
        }
        let mut e = Vec::new();
        match self {
            Shape::Rigid => {
                for k in 0..n {
                    for d in [1, 2] {
                        if k + d < n {
                            e.push((k, k + d));
                        }
                    }
                }
            }
            Shape::Column(lanes) => e = column::edges(n, *lanes),
            Shape::Line | Shape::Echelon | Shape::Custom(_) => {
                for k in 1..n {
                    e.push((k - 1, k));
                }
            }
            Shape::Wedge => {
                for k in 1..n {
                    e.push((k.saturating_sub(2), k));
                }
            }
            Shape::Square => {
                // Grid neighbours (one spacing apart): each cell's right and lower neighbour, through
                // the swap that put the leader in slot 0 (see `offsets_into`).
                let c = ceil_sqrt(n);
                let lead = ((c - 1) / 2).min(n.saturating_sub(1));
                let slot = |k: usize| match k {
                    0 => lead,
                    k if k == lead => 0,
                    k => k,
                };
                for k in 0..n {
                    let right = (k % c + 1 < c).then_some(k + 1);
                    for m in right.into_iter().chain([k + c]).filter(|m| *m < n) {
                        let (a, b) = (slot(k), slot(m));
                        e.push((a.min(b), a.max(b)));
                    }
                }
                e.sort_unstable();
            }
            Shape::Ring | Shape::Triangle | Shape::Diamond => {
                // The outline in perimeter order.
                let mut offs = Vec::new();
                self.offsets_into(n, 1.0, &mut offs);
                let c = offs.iter().fold(Vec2::ZERO, |a, b| a + *b) / n.max(1) as f64;
                let mut order: Vec<usize> = (0..n).collect();
                let ang = |k: usize| {
                    let a = (offs[k] - c).heading();
                    // Start at the leader (angle 0 from the centroid) and go counter-clockwise.
                    crate::geometry::wrap_angle(a - (offs[0] - c).heading())
                        .rem_euclid(std::f64::consts::TAU)
                };
                order.sort_by(|&a, &b| ang(a).total_cmp(&ang(b)).then(a.cmp(&b)));
                if n > 1 {
                    for i in 0..n {
                        let (a, b) = (order[i], order[(i + 1) % n]);
                        if n > 2 || i == 0 {
                            e.push((a.min(b), a.max(b)));
                        }
                    }
                }
            }
        }
        e
    }
}

/// Offset of rigid-strip slot `k` for spacing `s`.
fn rigid_offset(k: usize, s: f64) -> Vec2 {
    if k == 0 {
        return Vec2::ZERO;
    }
    let col = k.div_ceil(2) as f64;
    let side = if k % 2 == 1 { 1.0 } else { -1.0 };
    Vec2::new(-col * s, side * RIGID_HALF_WIDTH * s)
}

fn ceil_sqrt(n: usize) -> usize {
    let mut c = 1;
    while c * c < n {
        c += 1;
    }
    c
}

/// Points on the outline of the polygon with unit-side `corners` (the first at the leader), side
/// `m·s` with `m = ⌈n/len⌉`, on lattice points `s` apart. Corners first; then the lattice points of
/// the edge starting at corner `mid_edge` from its middle outwards; then the other edges' points,
/// the rear ones first, alternating sides.
fn polygon_outline(n: usize, s: f64, corners: &[Vec2], mid_edge: usize, out: &mut Vec<Vec2>) {
    let c = corners.len();
    let m = n.div_ceil(c).max(1);
    let side = m as f64 * s;
    let corner = |i: usize| corners[i % c] * side;
    for i in 0..c.min(n) {
        out.push(corner(i));
    }
    if out.len() == n {
        return;
    }
    // Candidate edge points: (edge, step along it), 1..m.
    let mut cand: Vec<(f64, f64, Vec2)> = Vec::with_capacity(c * m);
    for e in 0..c {
        let (a, b) = (corner(e), corner(e + 1));
        for j in 1..m {
            let t = j as f64 / m as f64;
            let p = a.lerp_monotonic(b, t);
            // Priority: the base edge first (by distance from its middle), then by how far back.
            let prio = if e == mid_edge {
                (0.0, (t - 0.5).abs())
            } else {
                (1.0, p.x)
            };
            cand.push((prio.0, prio.1, p));
        }
    }
    cand.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(b.2.y.total_cmp(&a.2.y))
    });
    for (_, _, p) in cand {
        if out.len() == n {
            break;
        }
        out.push(p);
    }
}

/// Lateral extent (max y − min y) of a set of offsets: the formation's width, m.
pub fn width(offsets: &[Vec2]) -> f64 {
    let (lo, hi) = offsets
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), o| {
            (lo.min(o.y), hi.max(o.y))
        });
    if lo.is_finite() {
        hi - lo
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn offs(shape: &Shape, n: usize) -> Vec<Vec2> {
        let mut v = Vec::new();
        shape.offsets_into(n, 4.0, &mut v);
        v
    }

    /// The square's edges are exactly its pairs one spacing apart, in order, for any N.
    #[test]
    fn the_square_joins_exactly_its_grid_neighbours() {
        for n in 1..=150 {
            let o = offs(&Shape::Square, n);
            let mut want = Vec::new();
            for i in 0..n {
                for j in i + 1..n {
                    if (o[i].distance(o[j]) - 4.0).abs() < 1e-9 {
                        want.push((i, j));
                    }
                }
            }
            assert_eq!(Shape::Square.edges(n, 4.0), want, "{n} key points");
        }
    }

    #[test]
    fn every_shape_has_n_distinct_points_with_the_leader_at_the_origin() {
        let mut shapes: Vec<Shape> = SHAPE_NAMES
            .iter()
            .map(|n| Shape::from_name(n).unwrap())
            .collect();
        shapes.push(Shape::Custom(vec![
            Vec2::new(1.0, 1.0),
            Vec2::new(-3.0, 1.0),
        ]));
        for shape in &shapes {
            for n in 1..=2 * MAX_CUSTOM_OFFSETS {
                let o = offs(shape, n);
                assert_eq!(o.len(), n, "{shape:?} n={n}");
                assert_eq!(o[0], Vec2::ZERO, "{shape:?} n={n}");
                for i in 0..n {
                    for j in i + 1..n {
                        assert!(
                            o[i].distance(o[j]) > 0.5,
                            "{shape:?} n={n}: slots {i} and {j} coincide"
                        );
                    }
                }
                for (a, b) in shape.edges(n, 4.0) {
                    assert!(a < n && b < n && a != b, "{shape:?} n={n}");
                }
            }
        }
    }

    #[test]
    fn rigid_four_is_the_papers_quadrilateral_with_one_diagonal() {
        let e = Shape::Rigid.edges(4, 4.0);
        assert_eq!(e.len(), 5);
        // 2N − 3 edges for every N of the strip: minimally rigid (the filled ones: tests/formations.rs).
        for n in 2..=Shape::Rigid.outline_size() {
            assert_eq!(Shape::Rigid.edges(n, 4.0).len(), 2 * n - 3);
        }
    }

    #[test]
    fn triangle_four_is_apex_corners_and_base_middle() {
        let o = offs(&Shape::Triangle, 4);
        let base_x = -0.866_025_403_784_438_6 * 8.0;
        assert!((o[1].x - base_x).abs() < 1e-9 && (o[2].x - base_x).abs() < 1e-9);
        assert!((o[3] - Vec2::new(base_x, 0.0)).length() < 1e-9);
    }

    #[test]
    fn line_is_narrower_than_rigid() {
        assert_eq!(width(&offs(&Shape::Line, 4)), 0.0);
        assert!((width(&offs(&Shape::Rigid, 4)) - 6.4).abs() < 1e-12);
    }

    #[test]
    fn unknown_shape_lists_the_names() {
        let e = Shape::from_name("blob").unwrap_err().to_string();
        assert!(e.contains("rigid") && e.contains("ring"), "{e}");
    }
}
