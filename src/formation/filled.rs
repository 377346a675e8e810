//! Each shape's filled family: the outline its lattice fill grows in (`fill.rs`), the concentric
//! rings of `ring`, and custom offsets with the lattice grown round them.
//!
//! The outlines, at unit scale in the leader's frame (x ahead, y to the left), the leader at the
//! origin with nothing ahead of it:
//!
//! | shape | filled outline |
//! | --- | --- |
//! | `rigid` | a regular hexagon, its front edge across the heading with the leader at its middle: the lattice's own shape, every cell a triangle |
//! | `triangle` | the equilateral triangle, apex at the leader: row k holds k + 1 AUVs |
//! | `wedge` | a chevron: two arms at ±45° behind the leader, each as thick (straight back) as 0.6 of its length |
//! | `diamond` | the square turned 45°, front corner at the leader |
//! | `echelon` | the wedge's right arm alone, as thick as its length: the most compact parallelogram with a 45° side |
//! | `ring` | concentric rings at radii s, 2s, …, K·s about a centre K·s behind the leader, ring k holding ⌊2πk⌋ AUVs; filled from the outer ring (the leader's) in, the innermost one used holding the rest, evenly spread |
//! | `custom` | the given offsets, then the lattice sites (anchored at the leader) nearest the offsets' centroid that are at least one spacing from every offset |

use super::fill::{lattice_edges, lattice_fill, Piece, Site, ROW};
use super::Shape;
use crate::geometry::{Planar, Vec2};
use std::f64::consts::{FRAC_1_SQRT_2 as H, SQRT_2};

/// Key points and the dashed lines between them.
pub(super) struct Layout {
    /// Offsets in the leader's frame, m.
    pub offsets: Vec<Vec2>,
    /// Pairs of slots, the smaller first.
    pub edges: Vec<(usize, usize)>,
}

const RIGID: &[Piece] = &[&[
    Vec2::new(0.0, -0.5),
    Vec2::new(0.0, 0.5),
    Vec2::new(-ROW, 1.0),
    Vec2::new(-2.0 * ROW, 0.5),
    Vec2::new(-2.0 * ROW, -0.5),
    Vec2::new(-ROW, -1.0),
]];

const TRIANGLE: &[Piece] = &[&[
    Vec2::new(0.0, 0.0),
    Vec2::new(-ROW, 0.5),
    Vec2::new(-ROW, -0.5),
]];

const DIAMOND: &[Piece] = &[&[
    Vec2::new(0.0, 0.0),
    Vec2::new(-H, H),
    Vec2::new(-SQRT_2, 0.0),
    Vec2::new(-H, -H),
]];

const WEDGE_THICK: f64 = 0.6;
const LEFT_ARM: Piece = &[
    Vec2::new(0.0, 0.0),
    Vec2::new(-H, H),
    Vec2::new(-H - WEDGE_THICK, H),
    Vec2::new(-WEDGE_THICK, 0.0),
];
const RIGHT_ARM: Piece = &[
    Vec2::new(0.0, 0.0),
    Vec2::new(-WEDGE_THICK, 0.0),
    Vec2::new(-H - WEDGE_THICK, -H),
    Vec2::new(-H, -H),
];
const WEDGE: &[Piece] = &[LEFT_ARM, RIGHT_ARM];

const ECHELON_THICK: f64 = 1.0;
const ECHELON: &[Piece] = &[&[
    Vec2::new(0.0, 0.0),
    Vec2::new(-ECHELON_THICK, 0.0),
    Vec2::new(-H - ECHELON_THICK, -H),
    Vec2::new(-H, -H),
]];

/// The filled layout of `n` key points of `shape` at `spacing`.
pub(super) fn layout(shape: &Shape, n: usize, spacing: f64) -> Layout {
    let pieces = match shape {
        Shape::Ring => return scaled(ring(n), spacing),
        Shape::Custom(given) => return custom(given, n, spacing),
        Shape::Rigid => RIGID,
        Shape::Triangle => TRIANGLE,
        Shape::Wedge => WEDGE,
        Shape::Diamond => DIAMOND,
        Shape::Echelon => ECHELON,
        // These never fill: their rule holds for any N.
        Shape::Line | Shape::Column(_) | Shape::Square => TRIANGLE,
    };
    let sites = lattice_fill(pieces, n);
    Layout {
        offsets: sites.iter().map(|s| s.at() * spacing).collect(),
        edges: lattice_edges(&sites),
    }
}

fn scaled(mut l: Layout, spacing: f64) -> Layout {
    l.offsets.iter_mut().for_each(|o| *o *= spacing);
    l
}

/// Capacity of ring k (radius k at unit spacing).
fn ring_capacity(k: usize) -> usize {
    (std::f64::consts::TAU * k as f64) as usize
}

/// Concentric rings at unit spacing (the module's table), in slot order.
fn ring(n: usize) -> Layout {
    let (mut rings, mut held) = (0, 0);
    while held < n {
        rings += 1;
        held += ring_capacity(rings);
    }
    let outer = rings as f64;
    let centre = Vec2::new(-outer, 0.0);
    // Filled from the outside in: the outer rings full, the innermost one used holding the rest.
    let mut count = vec![0; rings + 1];
    let mut left = n;
    for k in (1..=rings).rev() {
        count[k] = ring_capacity(k).min(left);
        left -= count[k];
    }
    // (point, ring, place on the ring, points on the ring)
    let mut points: Vec<(Vec2, usize, usize, usize)> = Vec::with_capacity(n);
    for (k, &on_ring) in count.iter().enumerate().skip(1) {
        for j in 0..on_ring {
            let a = std::f64::consts::TAU * j as f64 / on_ring as f64;
            let p = centre + Vec2::from_heading(a) * k as f64;
            points.push((p, k, j, on_ring));
        }
    }
    // The leader's point on the outer ring is the origin but for cos/sin round-off.
    if let Some(lead) = points.iter_mut().find(|p| p.1 == rings && p.2 == 0) {
        lead.0 = Vec2::ZERO;
    }
    points.sort_by(|a, b| {
        b.0.x
            .total_cmp(&a.0.x)
            .then(a.0.y.abs().total_cmp(&b.0.y.abs()))
            .then(b.0.y.total_cmp(&a.0.y))
    });
    // Slot of (ring, place): rings are stored one after another.
    let mut first = vec![0; rings + 2];
    for k in 1..=rings {
        first[k + 1] = first[k] + count[k];
    }
    let mut slot = vec![0; n];
    for (i, p) in points.iter().enumerate() {
        slot[first[p.1] + p.2] = i;
    }
    let mut edges = Vec::new();
    for p in &points {
        let (k, j, count) = (p.1, p.2, p.3);
        if count > 2 || (count == 2 && j == 0) {
            let (a, b) = (slot[first[k] + j], slot[first[k] + (j + 1) % count]);
            edges.push((a.min(b), a.max(b)));
        }
    }
    edges.sort_unstable();
    Layout {
        offsets: points.into_iter().map(|p| p.0).collect(),
        edges,
    }
}

/// The given offsets (shifted so the first is the leader's), then lattice sites round them.
fn custom(given: &[Vec2], n: usize, spacing: f64) -> Layout {
    let s = spacing;
    let base = given[0];
    let mut offsets: Vec<Vec2> = given.iter().map(|p| *p - base).collect();
    let mut edges: Vec<(usize, usize)> = (1..offsets.len()).map(|k| (k - 1, k)).collect();
    let m = offsets.len();
    let centre = offsets.iter().fold(Vec2::ZERO, |a, b| a + *b) / m as f64;
    let spread = offsets
        .iter()
        .map(|o| o.distance(centre))
        .fold(0.0, f64::max);
    let clear = |p: Vec2| offsets.iter().all(|o| o.distance(p) >= 0.999 * s);
    let need = n - m;
    let mut reach = s * ((need as f64 * ROW / std::f64::consts::PI).sqrt() + 2.0) + spread;
    let sites = loop {
        let c = Site::nearest(centre / s);
        let (dr, dl) = (
            (reach / s / ROW).ceil() as i64 + 1,
            (2.0 * reach / s).ceil() as i64 + 1,
        );
        let mut found: Vec<(i64, (i64, i64, i64), Site)> = Vec::new();
        for r in c.r - dr..=c.r + dr {
            for l in (c.l - dl..=c.l + dl).filter(|l| (r + l).rem_euclid(2) == 0) {
                let site = Site { r, l };
                let p = site.at() * s;
                let d = p.distance(centre);
                if d <= reach && clear(p) {
                    found.push(((d / s * 1e9).round() as i64, (r, l.abs(), -l), site));
                }
            }
        }
        if found.len() >= need {
            found.sort_unstable();
            break found
                .into_iter()
                .take(need)
                .map(|f| f.2)
                .collect::<Vec<Site>>();
        }
        reach *= 1.5;
    };
    offsets.extend(sites.iter().map(|site| site.at() * s));
    edges.extend(
        lattice_edges(&sites)
            .into_iter()
            .map(|(a, b)| (a + m, b + m)),
    );
    Layout { offsets, edges }
}
