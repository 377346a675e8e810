//! What a swarm's image takes from a scene: its discs, and the plain lines and circles of the
//! swarm's layers. A backend walks the scene's items in order, gives each to [`Marks::take`], and
//! draws itself (after handing the image over) only what the image leaves. What takes them is a
//! [`Marks`]: the image itself ([`Pixels`], drawn at once) or a [`super::Tape`] (recorded, to be
//! drawn on an image elsewhere: a Web Worker).

use super::Pixels;
use crate::geometry::Vec2;
use crate::scene::{Color, Item, Layer, Prim};

/// The layers whose plain lines and circles a swarm's image takes besides its discs (the tracked
/// AUVs' trails, the formation's edges and the goal, the AUVs' headings): a canvas strokes them
/// slowly at that size, and drawing them in the image saves flushing it between the discs
/// (docs/PERFORMANCE.md, "Drawing a swarm").
pub const SWARM_LAYERS: [Layer; 3] = [Layer::Paths, Layer::Formation, Layer::Vehicles];

/// What a swarm's image is drawn with: discs and thin lines, in the image's pixels.
pub trait Marks {
    /// Discs of radius `r` at `centers`, filled and outlined (the outline's colour and width) as
    /// [`Pixels::discs`] draws them.
    fn discs(
        &mut self,
        centers: impl IntoIterator<Item = Vec2>,
        r: f64,
        fill: Option<Color>,
        stroke: Option<(Color, f64)>,
    );

    /// Lines `width` wide in `color` along `segments`, as [`Pixels::segments`] draws them.
    fn segments(&mut self, segments: impl IntoIterator<Item = [Vec2; 2]>, width: f64, color: Color);

    /// Draws `item`, scaled by `k`, if it is what a swarm's image takes: discs, and the plain lines
    /// and circles of the [`SWARM_LAYERS`]; false, and nothing drawn, for anything else (the
    /// backend draws that itself, after handing the image over).
    fn take(&mut self, item: &Item, k: f64) -> bool {
        let st = &item.style;
        let plain =
            SWARM_LAYERS.contains(&item.layer) && st.dash.is_none() && st.width <= Pixels::MAX_LINE;
        let stroke = st.stroke.map(|c| (c, st.width * k));
        match (&item.prim, st.stroke) {
            (Prim::Discs { centers, radius }, _) => {
                let centers = centers.iter().map(|c| *c * k);
                self.discs(centers, radius * k, st.fill, stroke);
            }
            // The goal's ring (drawn by the canvas, it sat between the trails and the AUVs: a
            // second hand-over a frame).
            (Prim::Circle { center, radius }, _) if plain => {
                self.discs([*center * k], radius * k, st.fill, stroke);
            }
            (Prim::Segments { points }, Some(c)) if plain => {
                let segments = points.chunks_exact(2).map(|p| [p[0] * k, p[1] * k]);
                self.segments(segments, st.width * k, c);
            }
            // The tracked AUVs' trails.
            (Prim::Path { points, closed }, Some(c)) if plain && st.fill.is_none() => {
                let closing = match points[..] {
                    [first, .., last] if *closed => Some([last * k, first * k]),
                    _ => None,
                };
                let segments = points.windows(2).map(|p| [p[0] * k, p[1] * k]);
                self.segments(segments.chain(closing), st.width * k, c);
            }
            _ => return false,
        }
        true
    }
}

impl Marks for Pixels {
    fn discs(
        &mut self,
        centers: impl IntoIterator<Item = Vec2>,
        r: f64,
        fill: Option<Color>,
        stroke: Option<(Color, f64)>,
    ) {
        Pixels::discs(self, centers, r, fill, stroke);
    }

    fn segments(
        &mut self,
        segments: impl IntoIterator<Item = [Vec2; 2]>,
        width: f64,
        color: Color,
    ) {
        Pixels::segments(self, segments, width, color);
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::ink;
    use super::*;

    /// The image takes discs anywhere and the plain lines and circles of the swarm's layers, each
    /// drawn as `Pixels` draws it at the scale given; dashed, wide, filled-path, text items and
    /// anything on other layers are left to the backend, with nothing drawn.
    #[test]
    fn take_draws_the_swarms_plain_items_and_leaves_the_rest() {
        use crate::scene::{Item, Style};
        let red = Color::rgb(200, 20, 20);
        let item = |layer, prim, style| Item { layer, prim, style };
        let (a, b) = (Vec2::new(4.0, 5.0), Vec2::new(20.0, 12.0));
        let seg = |layer, style| item(layer, Prim::Segments { points: vec![a, b] }, style);
        let taken = [
            item(
                Layer::Labels,
                Prim::Discs {
                    centers: vec![a],
                    radius: 2.0,
                },
                Style::fill(red),
            ),
            item(
                Layer::Formation,
                Prim::Circle {
                    center: a,
                    radius: 3.0,
                },
                Style::stroke(red, 1.0),
            ),
            seg(Layer::Vehicles, Style::stroke(red, 1.0)),
            item(
                Layer::Paths,
                Prim::Path {
                    points: vec![a, b],
                    closed: false,
                },
                Style::stroke(red, 1.4),
            ),
        ];
        let left = [
            seg(Layer::Overlay, Style::stroke(red, 1.0)),
            seg(Layer::Paths, Style::stroke(red, 1.0).dashed(3.0, 2.0)),
            seg(Layer::Paths, Style::stroke(red, 6.0)),
            item(
                Layer::Formation,
                Prim::Path {
                    points: vec![a, b, a * 2.0],
                    closed: true,
                },
                Style::fill(red).with_stroke(red, 1.0),
            ),
            item(
                Layer::Formation,
                Prim::Text {
                    at: a,
                    text: "x".into(),
                    size: 9.0,
                    anchor: crate::scene::Anchor::Start,
                    vertical: false,
                },
                Style::fill(red),
            ),
        ];
        for it in &taken {
            let (mut p, mut q) = (Pixels::new(), Pixels::new());
            p.resize(60, 40);
            q.resize(60, 40);
            assert!(p.take(it, 2.0), "{:?} taken", it.prim);
            // What the image draws of it, by hand at twice the size.
            let st = &it.style;
            let stroke = st.stroke.map(|c| (c, 2.0 * st.width));
            match &it.prim {
                Prim::Discs { centers, radius } => {
                    q.discs([centers[0] * 2.0], 2.0 * radius, st.fill, stroke)
                }
                Prim::Circle { center, radius } => {
                    q.discs([*center * 2.0], 2.0 * radius, st.fill, stroke)
                }
                _ => q.segments([[a * 2.0, b * 2.0]], 2.0 * st.width, red),
            }
            assert!(ink(&p) > 1.0);
            assert_eq!(p.pre, q.pre);
        }
        for it in &left {
            let mut p = Pixels::new();
            p.resize(60, 40);
            assert!(!p.take(it, 2.0), "{:?} left", it.prim);
            assert_eq!(p.dirty(), None);
        }
    }
}
