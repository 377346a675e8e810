//! The moving world drawn (beyond the paper): the current as arrows on a grid, each moving
//! obstacle's path (a patrol's legs, an orbit's circle, a heading for the others), failed AUVs
//! crossed out where they stopped.

use super::*;
use crate::geometry::Planar;
use crate::mission::World;
use crate::motion::Path;

/// Arrows across the world's longer side in the current overlay.
pub const CURRENT_ARROWS: usize = 14;

/// The current at this tick as arrows on a grid, each as long as the flow would carry water in
/// `spacing / v_max` ticks, capped at a cell (so their lengths compare between places).
pub fn push_current(scene: &mut Scene, view: &View, world: &World) {
    let Some(c) = world.current() else {
        return;
    };
    let b = world.bounds();
    let size = b.size();
    let cell = size.x.max(size.y) / CURRENT_ARROWS as f64;
    if cell.is_nan() || cell <= 0.0 {
        return;
    }
    let p = world.params();
    let unit = 0.8 * cell / p.v_max.max(1e-9);
    let (nx, ny) = ((size.x / cell) as usize, (size.y / cell) as usize);
    let style = Style::stroke(palette::CURRENT, 1.2);
    for i in 0..nx {
        for j in 0..ny {
            let q = b.min + Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
            let u = c.at(q, world.tick());
            let d = (u * unit).clamp_norm(0.9 * cell);
            if d.length() * view.scale < 2.0 {
                continue;
            }
            scene.push(
                Layer::Overlay,
                Prim::Arrow {
                    from: view.px(q - d * 0.5),
                    to: view.px(q + d * 0.5),
                },
                style,
            );
        }
    }
}

/// Each moving obstacle's path, dashed: a patrol's legs, an orbit's circle, and for the others a
/// short arrow along its last motion.
pub fn push_motions(scene: &mut Scene, view: &View, world: &World) {
    let style = Style::stroke(palette::OBSTACLE_EDGE.alpha(160), 1.2).dashed(5.0, 4.0);
    for s in world.obstacles() {
        let Some(m) = s.mover() else {
            continue;
        };
        match m.path() {
            Path::Patrol { waypoints, .. } => {
                let points = std::iter::once(m.start()).chain(waypoints.iter().copied());
                push_open_path(scene, view, points, style);
            }
            Path::Orbit { center, .. } => {
                scene.push(
                    Layer::Formation,
                    Prim::Circle {
                        center: view.px(*center),
                        radius: view.len(m.start().distance(*center)),
                    },
                    style,
                );
            }
            _ => {
                let c = s.obstacle().center();
                let d = s.body().moved.unit_or_zero();
                if d != Vec2::ZERO {
                    scene.push(
                        Layer::Overlay,
                        Prim::Arrow {
                            from: view.px(c),
                            to: view.px(c + d * (s.body().bound_radius + 3.0)),
                        },
                        Style::stroke(palette::OBSTACLE_EDGE, 1.5),
                    );
                }
            }
        }
    }
}

/// Each unicycle's bow: a pointed hull ahead of its round one, along its heading (point masses
/// have none).
pub fn push_headings(scene: &mut Scene, view: &View, world: &World) {
    let r = view.len(world.params().auv_radius).max(2.5);
    for (i, (x, h)) in world.positions().iter().zip(world.headings()).enumerate() {
        let d = Vec2::from_heading(*h);
        // Pixels run down: flip y.
        let (d, side) = (Vec2::new(d.x, -d.y), Vec2::new(d.y, d.x));
        let c = view.px(*x);
        scene.push(
            Layer::Vehicles,
            Prim::Path {
                points: vec![
                    c + d * (r * 2.0),
                    c + side * (r * 0.8),
                    c - side * (r * 0.8),
                ],
                closed: true,
            },
            Style::fill(palette::auv(i)).with_stroke(palette::INK, 1.0),
        );
    }
}

/// A cross over every failed AUV.
pub fn push_failed(scene: &mut Scene, view: &View, world: &World) {
    let r = view.len(world.params().auv_radius).max(2.5) * 1.2;
    for &i in world.failed() {
        let c = view.px(world.positions()[i]);
        scene.push(
            Layer::Overlay,
            Prim::Segments {
                points: vec![
                    c + Vec2::new(-r, -r),
                    c + Vec2::new(r, r),
                    c + Vec2::new(-r, r),
                    c + Vec2::new(r, -r),
                ],
            },
            Style::stroke(palette::INK, 2.0),
        );
    }
}
