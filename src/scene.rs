//! Drawing as data: the core turns a world (or a plot) into a [`Scene`], a list of primitives with
//! styles and layers, in pixel coordinates (y down). Backends draw scenes: [`crate::svg`] writes SVG
//! (the CLI's figures, the page's export), the browser binding draws on a Canvas 2D context. The
//! engine itself never draws (the idea of rapier's debug-render backend).

use crate::formation::Shape;
use crate::geometry::Planar;
use crate::geometry::{Bounds, Vec2};
use crate::metrics::History;
use crate::mission::{Phase, World};
use crate::obstacle::{Obstacle, Prepared};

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
#[derive(Clone, Copy, Debug, PartialEq)]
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
}

impl Scene {
    /// An empty scene.
    pub fn new(width: f64, height: f64) -> Scene {
        Scene {
            width,
            height,
            background: Some(Color::rgb(255, 255, 255)),
            items: Vec::new(),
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

/// Adds the Q* ring of an obstacle: the level set at hull distance Q* (centre distance Q* + r_auv).
pub fn push_ring(scene: &mut Scene, view: &View, o: &Obstacle, distance: f64) {
    let pts: Vec<Vec2> = outline(o, distance, 160)
        .into_iter()
        .map(|p| view.px(p))
        .collect();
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

/// Adds a virtual formation: its dashed edges between `key_points` and the key points themselves.
pub fn push_formation(scene: &mut Scene, view: &View, shape: &Shape, key_points: &[Vec2]) {
    let n = key_points.len();
    let mut seg = Vec::new();
    for (a, b) in shape.edges(n) {
        seg.push(view.px(key_points[a]));
        seg.push(view.px(key_points[b]));
    }
    scene.push(
        Layer::Formation,
        Prim::Segments { points: seg },
        Style::stroke(palette::KEY, 1.3).dashed(6.0, 4.0),
    );
    for k in key_points {
        scene.push(
            Layer::Formation,
            Prim::Circle {
                center: view.px(*k),
                radius: 2.5,
            },
            Style::fill(palette::KEY),
        );
    }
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
    for (i, x) in positions.iter().enumerate() {
        let c = view.px(*x);
        scene.push(
            Layer::Vehicles,
            Prim::Circle {
                center: c,
                radius: r,
            },
            Style::fill(palette::auv(i)).with_stroke(Color::rgb(255, 255, 255), 1.0),
        );
        if let Some(v) = velocities {
            let d = Vec2::new(v[i].x, -v[i].y).unit_or_zero();
            if d != Vec2::ZERO {
                scene.push(
                    Layer::Vehicles,
                    Prim::Segments {
                        points: vec![c, c + d * (r * 1.8)],
                    },
                    Style::stroke(palette::INK, 1.5),
                );
            }
        }
        if labels && positions.len() <= 64 {
            scene.text(
                c + Vec2::new(r + 2.0, -r - 1.0),
                format!("{}", i + 1),
                11.0,
                Anchor::Start,
            );
        }
    }
}

/// Most points drawn per path (longer histories are thinned evenly, keeping the last point).
pub const MAX_PATH_POINTS: usize = 512;

/// Adds a world-coordinate path as a polyline, thinned evenly to at most [`MAX_PATH_POINTS`] (the
/// last point kept).
pub fn push_thinned_path(scene: &mut Scene, view: &View, path: &[Vec2], style: Style) {
    let stride = path.len().div_ceil(MAX_PATH_POINTS).max(1);
    let mut pts: Vec<Vec2> = path.iter().step_by(stride).map(|p| view.px(*p)).collect();
    if let Some(last) = path.last() {
        if (path.len() - 1) % stride != 0 {
            pts.push(view.px(*last));
        }
    }
    if pts.len() > 1 {
        scene.push(
            Layer::Paths,
            Prim::Path {
                points: pts,
                closed: false,
            },
            style,
        );
    }
}

/// Adds each tracked AUV's path from a history.
pub fn push_paths(scene: &mut Scene, view: &View, history: &History, upto: usize) {
    for (i, path) in history.paths.iter().enumerate() {
        let path = &path[..path.len().min(upto)];
        push_thinned_path(
            scene,
            view,
            path,
            Style::stroke(palette::auv(i).alpha(200), 1.4),
        );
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

/// What [`world_scene`] draws beyond obstacles, AUVs and the goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Overlays {
    /// AUV trails.
    pub trails: bool,
    /// Key points and the dashed virtual formation.
    pub formation: bool,
    /// Q* rings.
    pub rings: bool,
    /// The leader's APF direction.
    pub field_direction: bool,
    /// AUV indices.
    pub labels: bool,
    /// The potential-field heat map, `U(q)` of formula (1) on a grid, log-scaled.
    pub heat_map: bool,
    /// Force arrows: every AUV's step, and `F_att`, `F_rep` at the leader key point.
    pub forces: bool,
    /// PSO terms: each AUV's `pbest` and a line to its key point; the watched AUV's four terms.
    pub pso_terms: bool,
}

impl Default for Overlays {
    fn default() -> Self {
        Overlays {
            trails: true,
            formation: true,
            rings: true,
            field_direction: true,
            labels: true,
            heat_map: false,
            forces: false,
            pso_terms: false,
        }
    }
}

impl Overlays {
    /// The overlays' names, as the page and [`Overlays::set`] use them.
    pub const NAMES: [&'static str; 8] = [
        "trails",
        "formation",
        "rings",
        "field",
        "labels",
        "heat",
        "forces",
        "pso",
    ];

    /// Switches an overlay by its name (one of [`Overlays::NAMES`]).
    pub fn set(&mut self, name: &str, on: bool) -> Result<(), crate::Error> {
        let flag = match name {
            "trails" => &mut self.trails,
            "formation" => &mut self.formation,
            "rings" => &mut self.rings,
            "field" => &mut self.field_direction,
            "labels" => &mut self.labels,
            "heat" => &mut self.heat_map,
            "forces" => &mut self.forces,
            "pso" => &mut self.pso_terms,
            _ => {
                return Err(crate::Error::field(
                    "overlay",
                    format!(
                        "unknown overlay {name:?}; expected one of {}",
                        Self::NAMES.join(", ")
                    ),
                ))
            }
        };
        *flag = on;
        Ok(())
    }
}

/// The world as a scene: obstacles, rings, trails, the virtual formation, AUVs, the goal, the APF
/// direction of the leader key point and a phase caption.
pub fn world_scene(world: &World, width: f64, height: f64, ov: Overlays) -> Scene {
    let mut scene = Scene::new(width, height);
    let view = View::fit(world.bounds(), width, height, 12.0);
    draw_world(&mut scene, &view, world, ov);
    scene
}

/// Draws a world into `scene` with `view`.
pub fn draw_world(scene: &mut Scene, view: &View, world: &World, ov: Overlays) {
    let p = world.params();
    let b = world.bounds();
    scene.push(
        Layer::Background,
        Prim::Path {
            points: vec![
                view.px(b.min),
                view.px(Vec2::new(b.max.x, b.min.y)),
                view.px(b.max),
                view.px(Vec2::new(b.min.x, b.max.y)),
            ],
            closed: true,
        },
        Style::fill(Color::rgb(0xf3, 0xf8, 0xfc)).with_stroke(palette::GRID, 1.0),
    );
    if ov.heat_map {
        push_heat_map(scene, view, world);
    }
    for o in world.obstacles().iter().map(|s| s.obstacle()) {
        if ov.rings {
            push_ring(scene, view, o, p.influence_distance + p.auv_radius);
        }
        push_obstacle(scene, view, o, false);
    }
    if ov.trails {
        push_paths(scene, view, world.history(), usize::MAX);
    }
    if ov.formation {
        push_formation(scene, view, world.shape_now(), world.key_points());
    }
    push_goal(scene, view, world.goal());
    if let Some(sg) = world.sub_goal() {
        scene.push(
            Layer::Formation,
            Prim::Circle {
                center: view.px(sg),
                radius: 5.0,
            },
            Style::stroke(palette::FIELD, 1.5).dashed(3.0, 2.0),
        );
    }
    push_vehicles(
        scene,
        view,
        world.positions(),
        Some(world.velocities()),
        p.auv_radius,
        ov.labels,
    );
    if ov.forces {
        push_forces(scene, view, world);
    }
    if ov.pso_terms {
        push_pso_terms(scene, view, world);
    }
    if ov.field_direction {
        // The leader's planned path under the field as it is now (it moves with every drag).
        let mut path = Vec::new();
        let p = world.params();
        let steps = (4.0 * world.bounds().size().length() / p.step_len) as usize;
        world.leader_preview(steps.min(4000), &mut path);
        let style = Style::stroke(palette::FIELD.alpha(170), 1.5).dashed(2.0, 4.0);
        push_thinned_path(scene, view, &path, style);
    }
    if ov.field_direction && world.phase() != Phase::Forming {
        let d = world.field().total.unit_or_zero();
        let from = view.px(world.leader_key());
        let to = view.px(world.leader_key() + d * (2.0 * p.spacing));
        scene.push(
            Layer::Overlay,
            Prim::Arrow { from, to },
            Style::stroke(palette::FIELD, 2.0),
        );
    }
}

/// Cells across the heat map's longer side.
pub const HEAT_CELLS: usize = 96;

/// The potential field `U(q)` (formula 1, towards the current goal) as a grid of filled cells behind
/// everything, log-scaled so both the bowl of the attraction and the walls of the repulsion show.
pub fn push_heat_map(scene: &mut Scene, view: &View, world: &World) {
    let b = world.bounds();
    let size = b.size();
    let cell = size.x.max(size.y) / HEAT_CELLS as f64;
    let (nx, ny) = (
        (size.x / cell).ceil() as usize,
        (size.y / cell).ceil() as usize,
    );
    let goal = world.current_goal();
    let p = world.params();
    let mut u = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let q = b.min + Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
            u.push(libm::log1p(
                crate::apf::potential(world.obstacles(), q, goal, p).max(0.0),
            ));
        }
    }
    let (lo, hi) = u
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let span = (hi - lo).max(1e-12);
    for j in 0..ny {
        for i in 0..nx {
            let t = (u[j * nx + i] - lo) / span;
            // Half a pixel of overlap hides the anti-aliased seams between cells.
            let a =
                view.px(b.min + Vec2::new(i as f64 * cell, j as f64 * cell)) + Vec2::new(-0.5, 0.5);
            let c = view.px(b.min + Vec2::new((i + 1) as f64 * cell, (j + 1) as f64 * cell))
                + Vec2::new(0.5, -0.5);
            // Light blue (low) to deep purple (high).
            let mix = |lo: f64, hi: f64| (lo + (hi - lo) * t).round() as u8;
            let color = Color(mix(236.0, 90.0), mix(244.0, 30.0), mix(252.0, 120.0), 255);
            scene.push(
                Layer::Field,
                Prim::Path {
                    points: vec![a, Vec2::new(c.x, a.y), c, Vec2::new(a.x, c.y)],
                    closed: true,
                },
                Style::fill(color),
            );
        }
    }
}

/// Every AUV's last step (scaled to a spacing at `v_max`) and the leader's `F_att` and `F_rep`.
pub fn push_forces(scene: &mut Scene, view: &View, world: &World) {
    let p = world.params();
    let k = p.spacing / p.v_max.max(1e-9);
    for (i, (x, v)) in world.positions().iter().zip(world.velocities()).enumerate() {
        if v.length_squared() > 0.0 {
            scene.push(
                Layer::Overlay,
                Prim::Arrow {
                    from: view.px(*x),
                    to: view.px(*x + *v * k),
                },
                Style::stroke(palette::auv(i), 1.5),
            );
        }
    }
    let f = &world.field();
    let scale = 2.0 * p.spacing / f.attraction.length().max(f.repulsion.length()).max(1e-9);
    for (force, color) in [
        (f.attraction, palette::GOAL),
        (f.repulsion, palette::OBSTACLE_EDGE),
    ] {
        if force.length_squared() > 0.0 {
            scene.push(
                Layer::Overlay,
                Prim::Arrow {
                    from: view.px(world.leader_key()),
                    to: view.px(world.leader_key() + force * scale),
                },
                Style::stroke(color, 2.0),
            );
        }
    }
}

/// Each AUV's `pbest` (a small cross) and a thin line to its key point; the watched AUV's four PSO
/// terms as arrows (scaled like its step).
pub fn push_pso_terms(scene: &mut Scene, view: &View, world: &World) {
    let mut lines = Vec::new();
    let mut crosses = Vec::new();
    for (i, x) in world.positions().iter().enumerate() {
        lines.push(view.px(*x));
        lines.push(view.px(world.targets()[i]));
        let b = view.px(world.pbest()[i]);
        crosses.extend([
            b + Vec2::new(-3.0, -3.0),
            b + Vec2::new(3.0, 3.0),
            b + Vec2::new(-3.0, 3.0),
            b + Vec2::new(3.0, -3.0),
        ]);
    }
    scene.push(
        Layer::Overlay,
        Prim::Segments { points: lines },
        Style::stroke(palette::KEY.alpha(140), 1.0),
    );
    scene.push(
        Layer::Overlay,
        Prim::Segments { points: crosses },
        Style::stroke(palette::INK, 1.2),
    );
    let p = world.params();
    let k = p.spacing / p.v_max.max(1e-9);
    if let Some(x) = world.positions().get(world.watch()) {
        let t = world.terms();
        let colors = [
            palette::INK,
            palette::auv(1),
            palette::KEY,
            palette::OBSTACLE_EDGE,
        ];
        for (term, color) in [t.inertia, t.cognitive, t.social, t.repulsion]
            .into_iter()
            .zip(colors)
        {
            if term.length_squared() > 0.0 {
                scene.push(
                    Layer::Overlay,
                    Prim::Arrow {
                        from: view.px(*x),
                        to: view.px(*x + term * k),
                    },
                    Style::stroke(color, 2.0),
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlays_add_their_primitives() {
        let mut w = World::new(crate::preset("paper").unwrap()).unwrap();
        let mut st = crate::Stepper::new();
        for _ in 0..300 {
            st.step(&mut w);
        }
        let count = |ov: Overlays| world_scene(&w, 800.0, 500.0, ov).items.len();
        let base = count(Overlays::default());
        let view = View::fit(w.bounds(), 800.0, 500.0, 12.0);
        let mut heat = Scene::new(800.0, 500.0);
        push_heat_map(&mut heat, &view, &w);
        assert!(heat.items.len() >= 96 * 57, "{} cells", heat.items.len());
        assert!(
            count(Overlays {
                forces: true,
                ..Overlays::default()
            }) >= base + 4
        );
        // Two sets of segments (lines to the key points, pbest crosses) and the non-zero terms.
        assert!(
            count(Overlays {
                pso_terms: true,
                ..Overlays::default()
            }) >= base + 3
        );
    }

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
