//! Drawing as data: the core turns a world (or a plot) into a [`Scene`], a list of primitives with
//! styles and layers, in pixel coordinates (y down). Backends draw scenes: [`crate::svg`] writes SVG
//! (the CLI's figures, the page's export), the browser binding draws on a Canvas 2D context. The
//! engine itself never draws (the idea of rapier's debug-render backend).
//!
//! This file holds the vocabulary (colours, styles, primitives, layers, the scene, the view from
//! metres to pixels); `parts.rs` draws the pieces of a world (obstacles and their Q* rings, the
//! virtual formation, vehicles, paths, axes, the goal); `world.rs` puts a whole world together with
//! its overlays (the heat map, forces, PSO terms).

mod labels;
mod moving;
mod parts;
mod pixels;
mod world;

pub use labels::{text_box, text_width, Labeller};
pub use moving::*;
pub use parts::*;
pub use pixels::{DiscBench, Marks, Pixels, Tape, SWARM_LAYERS};
pub use world::*;

use crate::geometry::{Bounds, Vec2};

/// An sRGB colour with alpha.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Color(pub u8, pub u8, pub u8, pub u8);

impl Color {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color(r, g, b, 255)
    }

    /// The same colour at alpha `a` (0–255).
    pub const fn alpha(self, a: u8) -> Color {
        Color(self.0, self.1, self.2, a)
    }

    /// CSS text: `#rrggbb` or `rgba(r,g,b,a)`.
    pub fn css(self) -> String {
        if self.3 == 255 {
            format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
        } else {
            format!(
                "rgba({},{},{},{:.3})",
                self.0,
                self.1,
                self.2,
                self.3 as f64 / 255.0
            )
        }
    }
}

/// The palette, one place for every colour the views use.
pub mod palette {
    use super::Color;
    /// Obstacle fill (the paper's brown).
    pub const OBSTACLE: Color = Color::rgb(0xa0, 0x6a, 0x3c);
    /// Obstacle outline.
    pub const OBSTACLE_EDGE: Color = Color::rgb(0x6b, 0x43, 0x22);
    /// The Q* rings.
    pub const RING: Color = Color::rgb(0x9a, 0x8c, 0x7a);
    /// Key points and the virtual formation's dashed lines (the paper's blue).
    pub const KEY: Color = Color::rgb(0x1f, 0x5f, 0xd6);
    /// The goal.
    pub const GOAL: Color = Color::rgb(0xd0, 0x30, 0x30);
    /// Axis and text ink.
    pub const INK: Color = Color::rgb(0x22, 0x22, 0x22);
    /// Grid lines.
    pub const GRID: Color = Color::rgb(0xe3, 0xe3, 0xe3);
    /// The APF direction arrow.
    pub const FIELD: Color = Color::rgb(0x8e, 0x24, 0xaa);
    /// The current's arrows.
    pub const CURRENT: Color = Color::rgb(0x2b, 0x7a, 0xa8);
    /// Per-AUV colours, cycled.
    pub const AUV: [Color; 8] = [
        Color::rgb(0x1b, 0x9e, 0x4b),
        Color::rgb(0xe0, 0x7b, 0x00),
        Color::rgb(0x5a, 0x4f, 0xcf),
        Color::rgb(0xc2, 0x18, 0x5b),
        Color::rgb(0x00, 0x89, 0x9b),
        Color::rgb(0x8d, 0x6e, 0x1b),
        Color::rgb(0x45, 0x5a, 0x64),
        Color::rgb(0x6a, 0x1b, 0x9a),
    ];

    /// The colour of AUV `i`.
    pub fn auv(i: usize) -> Color {
        AUV[i % AUV.len()]
    }

    /// Viridis at eleven stops (matplotlib's perceptually uniform map, dark blue to yellow).
    const VIRIDIS: [(u8, u8, u8); 11] = [
        (68, 1, 84),
        (72, 36, 117),
        (65, 68, 135),
        (53, 95, 141),
        (42, 120, 142),
        (33, 145, 140),
        (34, 168, 132),
        (68, 191, 112),
        (122, 209, 81),
        (189, 223, 38),
        (253, 231, 37),
    ];

    /// The perceptual colour map at `t` in [0, 1] (clamped; NaN is the low end), linear between
    /// the stops, with alpha `a`.
    pub fn viridis(t: f64, a: u8) -> Color {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } * 10.0;
        let k = (t.floor() as usize).min(9);
        let f = t - k as f64;
        let (p, q) = (VIRIDIS[k], VIRIDIS[k + 1]);
        let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
        Color(mix(p.0, q.0), mix(p.1, q.1), mix(p.2, q.2), a)
    }
}

/// Drawing order, back to front.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Layer {
    /// Background and grid.
    Background,
    /// Potential-field overlays.
    Field,
    /// Q* rings.
    Rings,
    /// Obstacles.
    Obstacles,
    /// Trails and paths.
    Paths,
    /// Key points and the virtual formation.
    Formation,
    /// AUVs.
    Vehicles,
    /// Force arrows, PSO terms.
    Overlay,
    /// Text.
    Labels,
}

impl Layer {
    /// Whether the scene's clip cuts this layer: the world's contents (field, rings, obstacles,
    /// paths, formation, vehicles, overlays), not the background or the labels and handles.
    pub fn clipped(self) -> bool {
        !matches!(self, Layer::Background | Layer::Labels)
    }
}

/// Horizontal text anchor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// Text starts at the point.
    Start,
    /// Text is centred on the point.
    Middle,
    /// Text ends at the point.
    End,
}

/// A primitive in pixel coordinates (y down).
#[derive(Clone, Debug, PartialEq)]
pub enum Prim {
    /// A circle.
    Circle {
        /// Centre, px.
        center: Vec2,
        /// Radius, px.
        radius: f64,
    },
    /// Many circles of one radius in one style (a swarm's AUVs of one colour: one fill, one stroke).
    Discs {
        /// Centres, px.
        centers: Vec<Vec2>,
        /// Radius, px.
        radius: f64,
    },
    /// An open or closed polyline (a polygon when closed and filled).
    Path {
        /// Vertices, px.
        points: Vec<Vec2>,
        /// Join the last point to the first.
        closed: bool,
    },
    /// Independent segments: points 0–1, 2–3, …
    Segments {
        /// Endpoints, px.
        points: Vec<Vec2>,
    },
    /// An arrow from `from` to `to`.
    Arrow {
        /// Tail, px.
        from: Vec2,
        /// Tip, px.
        to: Vec2,
    },
    /// A grid of colours over a rectangle (`min` top-left, `max` bottom-right, px), `nx × ny`
    /// cells, rows from the top: the canvas draws it smoothly interpolated, the SVG as cells.
    Raster {
        /// Top-left corner, px.
        min: Vec2,
        /// Bottom-right corner, px.
        max: Vec2,
        /// Cells across.
        nx: usize,
        /// Cells down.
        ny: usize,
        /// The cells' colours, row by row from the top.
        cells: Vec<Color>,
    },
    /// Text; `vertical` rotates it by −90° (a y-axis label).
    Text {
        /// Anchor point (baseline), px.
        at: Vec2,
        /// The text.
        text: String,
        /// Font size, px.
        size: f64,
        /// Horizontal anchor.
        anchor: Anchor,
        /// Rotate by −90°.
        vertical: bool,
    },
}

/// Stroke and fill.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Style {
    /// Fill colour.
    pub fill: Option<Color>,
    /// Stroke colour.
    pub stroke: Option<Color>,
    /// Stroke width, px.
    pub width: f64,
    /// Dash and gap lengths, px.
    pub dash: Option<(f64, f64)>,
}

impl Style {
    /// A stroke only.
    pub const fn stroke(c: Color, width: f64) -> Style {
        Style {
            fill: None,
            stroke: Some(c),
            width,
            dash: None,
        }
    }

    /// A fill only.
    pub const fn fill(c: Color) -> Style {
        Style {
            fill: Some(c),
            stroke: None,
            width: 0.0,
            dash: None,
        }
    }

    /// The same style, dashed.
    pub const fn dashed(mut self, on: f64, off: f64) -> Style {
        self.dash = Some((on, off));
        self
    }

    /// The same style with a stroke.
    pub const fn with_stroke(mut self, c: Color, width: f64) -> Style {
        self.stroke = Some(c);
        self.width = width;
        self
    }
}

/// One primitive with its style and layer.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// Drawing order.
    pub layer: Layer,
    /// What to draw.
    pub prim: Prim,
    /// How.
    pub style: Style,
}

/// A list of primitives on a `width × height` pixel canvas.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Canvas width, px.
    pub width: f64,
    /// Canvas height, px.
    pub height: f64,
    /// Background colour.
    pub background: Option<Color>,
    /// The primitives, in insertion order (backends sort by layer, stably).
    pub items: Vec<Item>,
    /// A rectangle (top-left and bottom-right, px) the world's layers ([`Layer::clipped`]) are cut
    /// to: the world's, so an obstacle or a trail past its edge is not drawn there.
    pub clip: Option<[Vec2; 2]>,
}

impl Scene {
    /// The part of the canvas anything drawn can be seen in (top-left, bottom-right, px): the canvas,
    /// cut to [`Scene::clip`] when there is one. What lies wholly outside may be left out.
    pub fn visible(&self) -> [Vec2; 2] {
        let (mut lo, mut hi) = (Vec2::ZERO, Vec2::new(self.width, self.height));
        if let Some([a, b]) = self.clip {
            lo = lo.max(a.min(b));
            hi = hi.min(a.max(b));
        }
        [lo, hi]
    }

    /// An empty scene.
    pub fn new(width: f64, height: f64) -> Scene {
        Scene {
            width,
            height,
            background: Some(Color::rgb(255, 255, 255)),
            items: Vec::new(),
            clip: None,
        }
    }

    /// Adds a primitive.
    pub fn push(&mut self, layer: Layer, prim: Prim, style: Style) {
        self.items.push(Item { layer, prim, style });
    }

    /// Adds text.
    pub fn text(&mut self, at: Vec2, text: impl Into<String>, size: f64, anchor: Anchor) {
        self.push_text(at, text.into(), size, anchor, false);
    }

    /// Adds text rotated by −90° (an axis name on the left).
    pub fn vertical_text(&mut self, at: Vec2, text: impl Into<String>, size: f64) {
        self.push_text(at, text.into(), size, Anchor::Middle, true);
    }

    fn push_text(&mut self, at: Vec2, text: String, size: f64, anchor: Anchor, vertical: bool) {
        let prim = Prim::Text {
            at,
            text,
            size,
            anchor,
            vertical,
        };
        self.push(Layer::Labels, prim, Style::fill(palette::INK));
    }

    /// The items in drawing order (by layer, stable).
    pub fn ordered(&self) -> Vec<&Item> {
        let mut v: Vec<&Item> = self.items.iter().collect();
        v.sort_by_key(|i| i.layer);
        v
    }
}

/// The map from world metres (y up) to scene pixels (y down), uniform scale, centred.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The world rectangle shown.
    pub bounds: Bounds,
    /// Pixels per metre.
    pub scale: f64,
    /// Pixel offset of `bounds.min`'s x.
    pub ox: f64,
    /// Pixel offset of `bounds.max`'s y (the top).
    pub oy: f64,
}

impl View {
    /// The view that fits `bounds` into `width × height` px with `margin` px around.
    pub fn fit(bounds: Bounds, width: f64, height: f64, margin: f64) -> View {
        let size = bounds.size();
        let sx = (width - 2.0 * margin) / size.x.max(1e-9);
        let sy = (height - 2.0 * margin) / size.y.max(1e-9);
        let scale = sx.min(sy).max(1e-9);
        View {
            bounds,
            scale,
            ox: (width - size.x * scale) / 2.0,
            oy: (height - size.y * scale) / 2.0,
        }
    }

    /// World → pixels.
    pub fn px(&self, p: Vec2) -> Vec2 {
        Vec2::new(
            self.ox + (p.x - self.bounds.min.x) * self.scale,
            self.oy + (self.bounds.max.y - p.y) * self.scale,
        )
    }

    /// Pixels → world.
    pub fn world(&self, q: Vec2) -> Vec2 {
        Vec2::new(
            self.bounds.min.x + (q.x - self.ox) / self.scale,
            self.bounds.max.y - (q.y - self.oy) / self.scale,
        )
    }

    /// A length in metres, in pixels.
    pub fn len(&self, m: f64) -> f64 {
        m * self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_round_trips() {
        let v = View::fit(
            Bounds {
                min: Vec2::new(0.0, 0.0),
                max: Vec2::new(100.0, 60.0),
            },
            800.0,
            500.0,
            10.0,
        );
        let p = Vec2::new(37.0, 12.5);
        assert!((v.world(v.px(p)) - p).length() < 1e-9);
        // y is flipped: a higher world point is nearer the top.
        assert!(v.px(Vec2::new(0.0, 50.0)).y < v.px(Vec2::new(0.0, 10.0)).y);
    }
}
