//! Direct manipulation of the selected obstacle: a resize handle at a corner of its box, a rotate
//! handle on a stem above it (not for a circle, which rotation leaves unchanged), and a handle on
//! every vertex of a polygon. A drag on a handle edits the obstacle through the same funnel as the
//! keyboard's `+`/`−`/`r`/`R` (which stay): resize scales about the centre by how much farther the
//! pointer is from it; rotate turns by the angle the pointer swept about the centre; a vertex
//! follows the pointer. A refused change leaves the obstacle as it was (the drag goes on).

use super::pointer::Pick;
use super::Session;
use crate::error::Error;
use crate::geometry::{Planar, Vec2};
use crate::mission::Edit;
use crate::obstacle::Obstacle;

/// A handle of the selected obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Handle {
    /// Scales about the centre.
    Resize,
    /// Turns about the centre.
    Rotate,
    /// Moves polygon vertex `k`.
    Vertex(usize),
}

impl Handle {
    /// Its name, as the page and the cursor read it.
    pub fn name(self) -> &'static str {
        match self {
            Handle::Resize => "resize",
            Handle::Rotate => "rotate",
            Handle::Vertex(_) => "vertex",
        }
    }
}

/// The rotate handle's stem beyond the obstacle's box, px.
const STEM_PX: f64 = 22.0;
/// A handle is hit within this, px.
const HANDLE_PX: f64 = 8.0;
/// Most polygon vertices that get a handle (beyond, the keyboard and the box handles edit it).
const MAX_VERTEX_HANDLES: usize = 64;

/// The obstacle's frame: its rotation and its half extents along its own axes, m.
fn frame(o: &Obstacle) -> (f64, Vec2) {
    match o {
        Obstacle::Circle { radius, .. } => (0.0, Vec2::splat(*radius)),
        Obstacle::Ellipse {
            semi_axes, angle, ..
        } => (*angle, *semi_axes),
        Obstacle::Rectangle { size, angle, .. } => (*angle, *size * 0.5),
        Obstacle::Polygon { vertices } => {
            let c = o.center();
            let e = vertices
                .iter()
                .fold(Vec2::ZERO, |e, v| e.max((*v - c).abs()));
            (0.0, e)
        }
    }
}

impl Session {
    /// The handles of obstacle `j` with where they are, m (none for a wreck or no such obstacle).
    pub fn handles(&self, j: usize) -> Vec<(Handle, Vec2)> {
        let Some(slot) = self.world.obstacles().get(j) else {
            return Vec::new();
        };
        if slot.wreck().is_some() {
            return Vec::new();
        }
        let o = slot.obstacle();
        let c = o.center();
        let (angle, e) = frame(o);
        let mut out = vec![(Handle::Resize, c + e.rotated_by(angle))];
        if !matches!(o, Obstacle::Circle { .. }) {
            let up = Vec2::new(0.0, e.y + STEM_PX / self.view().scale);
            out.push((Handle::Rotate, c + up.rotated_by(angle)));
        }
        if let Obstacle::Polygon { vertices } = o {
            if vertices.len() <= MAX_VERTEX_HANDLES {
                out.extend(
                    vertices
                        .iter()
                        .enumerate()
                        .map(|(k, v)| (Handle::Vertex(k), *v)),
                );
            }
        }
        out
    }

    /// Draws obstacle `j`'s handles: a square to resize, a disc on a stem to rotate, a dot on each
    /// vertex.
    pub(super) fn push_handles(&self, scene: &mut crate::scene::Scene, j: usize) {
        use crate::scene::{palette, Color, Layer, Prim, Style};
        let v = self.view();
        let c = self.world.obstacle(j).map_or(Vec2::ZERO, |o| o.center());
        let white = Color::rgb(255, 255, 255);
        for (h, p) in self.handles(j) {
            let q = v.px(p);
            let style = Style::fill(white).with_stroke(palette::INK, 1.5);
            match h {
                Handle::Resize => {
                    let d = 5.0;
                    let points = [(-d, -d), (d, -d), (d, d), (-d, d)]
                        .map(|(x, y)| q + Vec2::new(x, y))
                        .to_vec();
                    scene.push(
                        Layer::Labels,
                        Prim::Path {
                            points,
                            closed: true,
                        },
                        style,
                    );
                }
                Handle::Rotate => {
                    // The stem from the box's top edge (a stem's length below the handle).
                    let toward_c = (v.px(c) - q).unit_or_zero();
                    scene.push(
                        Layer::Labels,
                        Prim::Segments {
                            points: vec![q, q + toward_c * STEM_PX],
                        },
                        Style::stroke(palette::INK, 1.0),
                    );
                    scene.push(
                        Layer::Labels,
                        Prim::Circle {
                            center: q,
                            radius: 5.5,
                        },
                        style,
                    );
                }
                Handle::Vertex(_) => {
                    scene.push(
                        Layer::Labels,
                        Prim::Circle {
                            center: q,
                            radius: 4.0,
                        },
                        style,
                    );
                }
            }
        }
    }

    /// The handle of the selected obstacle under world point `at`, if any (the nearest).
    pub(super) fn handle_under(&self, at: Vec2) -> Option<Pick> {
        let Some(Pick::Obstacle(j)) = self.selected else {
            return None;
        };
        let tol = HANDLE_PX / self.view().scale;
        self.handles(j)
            .into_iter()
            .map(|(h, p)| (h, p.distance(at)))
            .filter(|(_, d)| *d <= tol)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(h, _)| Pick::Handle(j, h))
    }

    /// A drag of handle `h` of obstacle `j` from world point `from` to `to`.
    pub(super) fn drag_handle(
        &mut self,
        j: usize,
        h: Handle,
        from: Vec2,
        to: Vec2,
    ) -> Result<(), Error> {
        let o = self
            .world
            .obstacle(j)
            .ok_or_else(|| Error::field("obstacle", format!("no obstacle {j}")))?;
        let c = o.center();
        let changed = match h {
            Handle::Resize => {
                let (d0, d1) = (from.distance(c), to.distance(c));
                // (A pointer on the centre would scale to nothing: kept as it is.)
                if d0 <= 1e-9 || d1 <= 1e-9 {
                    return Ok(());
                }
                o.scaled(d1 / d0)
            }
            Handle::Rotate => {
                let (a0, a1) = ((from - c).heading(), (to - c).heading());
                o.rotated(crate::geometry::wrap_angle(a1 - a0))
            }
            Handle::Vertex(k) => match o {
                Obstacle::Polygon { vertices } if k < vertices.len() => {
                    let mut vertices = vertices.clone();
                    vertices[k] += to - from;
                    Obstacle::Polygon { vertices }
                }
                _ => return Ok(()),
            },
        };
        self.edit(Edit::Obstacle {
            index: j,
            obstacle: changed,
        })
        .map(drop)
    }

    /// The cursor a pointer at canvas pixel `px` should show: `nwse-resize` on a resize handle,
    /// `alias` on a rotate handle, `crosshair` on a vertex, `move` on something to drag, else
    /// `grab` (open water pans).
    pub fn cursor_at(&self, px: Vec2) -> &'static str {
        let at = self.view().world(px);
        match self.handle_under(at).or_else(|| self.hit(at)) {
            Some(Pick::Handle(_, Handle::Resize)) => "nwse-resize",
            Some(Pick::Handle(_, Handle::Rotate)) => "alias",
            Some(Pick::Handle(_, Handle::Vertex(_))) => "crosshair",
            Some(Pick::Auv(_)) => "pointer",
            Some(_) => "move",
            None => "grab",
        }
    }

    /// The selected obstacle's handles in canvas pixels, as JSON `[{"handle", "x", "y"}]` (for
    /// the page's tests and tools).
    pub fn handles_json(&self) -> String {
        let Some(Pick::Obstacle(j)) = self.selected else {
            return "[]".into();
        };
        let v = self.view();
        let out: Vec<serde_json::Value> = self
            .handles(j)
            .into_iter()
            .map(|(h, p)| {
                let px = v.px(p);
                serde_json::json!({"handle": h.name(), "x": px.x, "y": px.y})
            })
            .collect();
        serde_json::Value::Array(out).to_string()
    }
}
