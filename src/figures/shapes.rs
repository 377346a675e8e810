//! The shape families as figures: each built-in shape at 4, 16, 100 and 1,000 AUVs, heading to the
//! right, each panel at its own scale and saying how far the shape reaches (`shoal figures` writes
//! them as `shape-<name>.svg`; docs/SHAPES.md shows them).

use crate::formation::{Shape, SHAPE_NAMES};
use crate::geometry::{Bounds, Vec2};
use crate::params::Params;
use crate::scene::{self, Anchor, Scene};
use crate::svg::to_svg;

/// The numbers of AUVs drawn for each shape.
pub const FAMILY_SIZES: [usize; 4] = [4, 16, 100, 1000];

const W: f64 = 900.0;
const H: f64 = 270.0;

/// One shape's family with parameters `p` (each N at its pitch: `spacing` for the outline, the
/// fill's spacing past it) as an SVG document.
pub fn family(shape: &Shape, p: &Params) -> String {
    let mut sc = Scene::new(W, H);
    let panel = (W - 40.0) / FAMILY_SIZES.len() as f64;
    let mut offsets = Vec::new();
    for (k, &n) in FAMILY_SIZES.iter().enumerate() {
        let spacing = shape.pitch(n, p.spacing, p.fill_spacing());
        shape.offsets_into(n, spacing, &mut offsets);
        let (lo, hi) = offsets.iter().fold(
            (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), o| (lo.min(*o), hi.max(*o)),
        );
        let pad = Vec2::splat(spacing);
        let x0 = 20.0 + k as f64 * panel;
        let mut view = scene::View::fit(
            Bounds {
                min: lo - pad,
                max: hi + pad,
            },
            panel - 10.0,
            H - 60.0,
            8.0,
        );
        view.ox += x0;
        view.oy += 8.0;
        scene::push_formation(&mut sc, &view, &shape.edges(n, spacing), &offsets);
        let centre = offsets.iter().fold(Vec2::ZERO, |a, b| a + *b) / n as f64;
        let reach = offsets
            .iter()
            .map(|o| o.distance(centre))
            .fold(0.0, f64::max);
        sc.text(
            Vec2::new(x0 + panel / 2.0, H - 40.0),
            format!("N = {n}: {:.0} m from the centre", reach),
            12.0,
            Anchor::Middle,
        );
    }
    sc.text(
        Vec2::new(W / 2.0, H - 14.0),
        format!(
            "The {} shape at 4, 16, 100 and 1,000 AUVs (spacing {} m; filled, {} m; heading to the right, each panel to its own scale)",
            shape.name(),
            p.spacing,
            p.fill_spacing()
        ),
        13.0,
        Anchor::Middle,
    );
    to_svg(&sc)
}

/// Every built-in shape's family as `(file name, SVG)`.
pub fn families(p: &Params) -> Vec<(String, String)> {
    SHAPE_NAMES
        .iter()
        .filter_map(|name| Shape::from_name(name).ok())
        .map(|shape| (format!("shape-{}.svg", shape.name()), family(&shape, p)))
        .collect()
}
