//! A whole world as a scene: the world's rectangle, obstacles, rings, trails, the virtual formation,
//! AUVs, the goal, the leader's APF direction, and the overlays a user switches on (the potential
//! field's heat map, force arrows, PSO terms).

use super::*;
use crate::geometry::Planar;
use crate::mission::{Phase, World};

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
    /// The current's arrows and the moving obstacles' paths (when there are any).
    pub current: bool,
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
            current: true,
        }
    }
}

impl Overlays {
    /// The overlays' names, as the page and [`Overlays::set`] use them.
    pub const NAMES: [&'static str; 9] = [
        "trails",
        "formation",
        "rings",
        "field",
        "labels",
        "heat",
        "forces",
        "pso",
        "current",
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
            "current" => &mut self.current,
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
    let rings = RingCache::default().get(world, 0, None).to_vec();
    draw_world(&mut scene, &view, world, ov, &rings);
    scene
}

/// Draws a world into `scene` with `view`; `rings` are its obstacles' Q* rings ([`RingCache`]).
pub fn draw_world(
    scene: &mut Scene,
    view: &View,
    world: &World,
    ov: Overlays,
    rings: &[Vec<Vec2>],
) {
    let p = world.params();
    let b = world.bounds();
    scene.clip = Some([
        view.px(Vec2::new(b.min.x, b.max.y)),
        view.px(Vec2::new(b.max.x, b.min.y)),
    ]);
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
    for (k, o) in world.obstacles().iter().map(|s| s.obstacle()).enumerate() {
        if let Some(r) = rings.get(k).filter(|_| ov.rings) {
            push_ring(scene, view, r);
        }
        push_obstacle(scene, view, o, false);
    }
    if ov.trails {
        push_paths(scene, view, world.history(), usize::MAX);
    }
    if ov.formation {
        push_formation(scene, view, world.formation_edges(), world.key_points());
    }
    push_goal(scene, view, world.goal());
    // The leader's route and the detours of AUVs left behind, from where each is to its corners.
    let routes = std::iter::once((world.leader_key(), world.route(), palette::FIELD)).chain(
        world
            .detours()
            .map(|(i, corners)| (world.positions()[i], corners, palette::auv(i))),
    );
    for (from, corners, color) in routes {
        if !corners.is_empty() {
            let points = std::iter::once(from).chain(corners.iter().copied());
            push_open_path(
                scene,
                view,
                points,
                Style::stroke(color, 2.0).dashed(6.0, 3.0),
            );
        }
    }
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
    if ov.current {
        push_motions(scene, view, world);
        push_current(scene, view, world);
    }
    // A point mass shows where it went; a unicycle, its pointed hull, where it heads.
    let unicycles = !world.headings().is_empty();
    push_vehicles(
        scene,
        view,
        world.positions(),
        (!unicycles).then(|| world.velocities()),
        p.auv_radius,
        ov.labels,
    );
    push_headings(scene, view, world);
    push_failed(scene, view, world);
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
        ((size.x / cell).ceil() as usize).max(1),
        ((size.y / cell).ceil() as usize).max(1),
    );
    let goal = world.current_goal();
    let p = world.params();
    // Rows from the top (the raster's order): row 0 at the largest y.
    let mut u = Vec::with_capacity(nx * ny);
    for j in (0..ny).rev() {
        for i in 0..nx {
            let q = b.min + Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
            u.push(libm::log1p(
                crate::apf::potential(world.obstacles(), q, goal, p).max(0.0),
            ));
        }
    }
    let (lo, hi) = heat_range(&u);
    let span = (hi - lo).max(1e-12);
    let cells = u
        .iter()
        .map(|v| palette::viridis((v - lo) / span, HEAT_ALPHA))
        .collect();
    let top = view.px(Vec2::new(b.min.x, b.min.y + ny as f64 * cell));
    let bottom = view.px(Vec2::new(b.min.x + nx as f64 * cell, b.min.y));
    scene.push(
        Layer::Field,
        Prim::Raster {
            min: top,
            max: bottom,
            nx,
            ny,
            cells,
        },
        Style::default(),
    );
    push_heat_legend(scene, view, world, (libm::expm1(lo), libm::expm1(hi)));
}

/// The heat map's opacity (the world stays readable through it).
const HEAT_ALPHA: u8 = 170;

/// The colour scale's ends on `log(1 + U)`: the lowest value, and the 95th percentile (so the
/// obstacles' steep walls do not flatten the rest of the field into one colour; higher values take
/// the top colour).
fn heat_range(u: &[f64]) -> (f64, f64) {
    let mut v: Vec<f64> = u.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (0.0, 1.0);
    }
    v.sort_by(f64::total_cmp);
    let hi = v[(v.len() - 1) * 95 / 100];
    (v[0], if hi > v[0] { hi } else { v[v.len() - 1] })
}

/// The heat map's legend at the world's top right: the colour bar from the lowest potential to
/// the 95th percentile (and above).
fn push_heat_legend(scene: &mut Scene, view: &View, world: &World, (lo, hi): (f64, f64)) {
    let b = world.bounds();
    let corner = view.px(Vec2::new(b.max.x, b.max.y));
    let (w, h) = (120.0, 10.0);
    let at = corner + Vec2::new(-w - 10.0, 22.0);
    scene.push(
        Layer::Labels,
        Prim::Path {
            points: vec![
                at + Vec2::new(-6.0, -18.0),
                at + Vec2::new(w + 6.0, -18.0),
                at + Vec2::new(w + 6.0, h + 16.0),
                at + Vec2::new(-6.0, h + 16.0),
            ],
            closed: true,
        },
        Style::fill(Color(255, 255, 255, 220)).with_stroke(palette::GRID, 1.0),
    );
    // The bar as a row of cells (drawn every frame over everything: plain rectangles, cheap).
    let n = 24;
    let cw = w / n as f64;
    for k in 0..n {
        let x = at.x + k as f64 * cw;
        scene.push(
            Layer::Labels,
            Prim::Path {
                points: vec![
                    Vec2::new(x, at.y),
                    Vec2::new(x + cw + 0.3, at.y),
                    Vec2::new(x + cw + 0.3, at.y + h),
                    Vec2::new(x, at.y + h),
                ],
                closed: true,
            },
            Style::fill(palette::viridis(k as f64 / (n - 1) as f64, 255)),
        );
    }
    scene.text(
        at + Vec2::new(0.0, -6.0),
        "potential U (log scale)",
        10.0,
        Anchor::Start,
    );
    let short = |v: f64| {
        if v.abs() >= 100.0 {
            format!("{v:.0}")
        } else {
            crate::error::num((v * 100.0).round() / 100.0)
        }
    };
    scene.text(
        at + Vec2::new(0.0, h + 11.0),
        short(lo),
        10.0,
        Anchor::Start,
    );
    scene.text(
        at + Vec2::new(w, h + 11.0),
        format!("≥ {}", short(hi)),
        10.0,
        Anchor::End,
    );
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
        let Some(Prim::Raster { nx, ny, cells, .. }) = heat.items.first().map(|i| &i.prim) else {
            panic!("the heat map is a raster first");
        };
        assert!(
            *nx == 96 && *ny >= 57 && cells.len() == nx * ny,
            "{nx} × {ny}"
        );
        // The scale spreads the field over the map, not one flat colour: many distinct colours,
        // and both ends of the colour map in use.
        let distinct: std::collections::BTreeSet<_> =
            cells.iter().map(|c| (c.0, c.1, c.2)).collect();
        assert!(distinct.len() > 200, "{} colours", distinct.len());
        let (lo, hi) = (palette::viridis(0.0, 255), palette::viridis(1.0, 255));
        assert!(cells.iter().any(|c| (c.0, c.1, c.2) == (lo.0, lo.1, lo.2)));
        assert!(cells.iter().any(|c| (c.0, c.1, c.2) == (hi.0, hi.1, hi.2)));
        // The legend: its bar and its words.
        let words: Vec<&str> = heat
            .items
            .iter()
            .filter_map(|i| match &i.prim {
                Prim::Text { text, .. } => Some(text.as_str()),
                _ => None,
            })
            .collect();
        assert!(
            words.iter().any(|t| t.starts_with("potential U")),
            "{words:?}"
        );
        assert!(words.iter().any(|t| t.starts_with("≥ ")), "{words:?}");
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
    fn the_heat_scale_ends_at_the_95th_percentile_and_ignores_infinities() {
        let mut u: Vec<f64> = (0..100).map(f64::from).collect();
        u.push(f64::INFINITY);
        u.push(f64::NAN);
        assert_eq!(heat_range(&u), (0.0, 94.0));
        assert_eq!(heat_range(&[3.0; 5]), (3.0, 3.0));
        assert_eq!(heat_range(&[]), (0.0, 1.0));
        // The colour map: its ends, clamped beyond, NaN low.
        assert_eq!(palette::viridis(-1.0, 255), palette::viridis(0.0, 255));
        assert_eq!(palette::viridis(2.0, 9), Color(253, 231, 37, 9));
        assert_eq!(palette::viridis(f64::NAN, 255), Color(68, 1, 84, 255));
    }
}
