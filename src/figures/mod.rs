//! The paper's figures, from the same scene and plot code the page uses.
//!
//! - `fig1-desired-path.svg`: the workspace of Fig. 1 — obstacles, AUVs at random starts, the
//!   expected formation at the start, and the desired path with the formation drawn along it.
//! - `fig2-shape-change.svg`: Fig. 2 — rigid → line → rigid.
//! - `fig3-real-paths.svg`: Fig. 3 — the real paths through the obstacle area, with the Q* rings
//!   and the formation at every phase change.
//! - `fig4-som-errors.svg`: Fig. 4 — SOM tracking error per AUV against iteration on the rigid shape.
//! - `fig5-pso-errors.svg`: Fig. 5 — improved-PSO tracking error per AUV on the triangle.

mod shapes;

pub use shapes::{families, family, FAMILY_SIZES};

use crate::error::Error;
use crate::formation::Shape;
use crate::geometry::Planar;
use crate::geometry::Vec2;
use crate::mission::{Stepper, World};
use crate::plot::{line_plot, PlotSpec, Series};
use crate::scenario::{preset, Scenario};
use crate::scene::{self, palette, Anchor, Layer, Prim, Scene, Style, View};
use crate::svg::to_svg;

const W: f64 = 900.0;
const H: f64 = 560.0;

fn run(s: Scenario) -> Result<World, Error> {
    let mut w = World::new(s)?;
    Stepper::new().run_to_end(&mut w);
    Ok(w)
}

fn key_points_at(shape: &Shape, n: usize, spacing: f64, leader: Vec2, heading: f64) -> Vec<Vec2> {
    let mut o = Vec::new();
    shape.offsets_into(n, spacing, &mut o);
    o.iter().map(|o| leader + o.rotated_by(heading)).collect()
}

/// The view of a scenario's world with room for the axes and the caption.
fn map_view(s: &Scenario) -> View {
    let mut v = View::fit(s.bounds, W - 50.0, H - 70.0, 10.0);
    v.ox += 50.0;
    v.oy += 6.0;
    v
}

fn caption(s: &mut Scene, text: &str) {
    s.text(Vec2::new(W / 2.0, H - 10.0), text, 13.0, Anchor::Middle);
}

/// Fig. 1: the workspace and the desired path.
pub fn fig1(s: &Scenario) -> Result<String, Error> {
    let w = World::new(s.clone())?;
    let p = &s.params;
    let mut sc = Scene::new(W, H);
    let view = map_view(s);
    scene::push_axes(&mut sc, &view);
    for o in &s.obstacles {
        scene::push_obstacle(&mut sc, &view, o, false);
    }
    let (a, b) = (s.start.leader, s.goal);
    sc.push(
        Layer::Paths,
        Prim::Segments {
            points: vec![view.px(a), view.px(b)],
        },
        Style::stroke(palette::KEY.alpha(160), 1.5).dashed(8.0, 5.0),
    );
    let heading = (b - a).heading();
    let dir = (b - a).unit_or_zero();
    // The formation along the desired path: rigid at the start, a line in the gap, rigid after.
    let gap_x = s.obstacles.iter().map(|o| o.center().dot(dir)).sum::<f64>()
        / s.obstacles.len().max(1) as f64;
    let along = |t: f64| a + dir * t;
    let stops = [
        (Shape::Rigid, 0.0),
        (Shape::Line, gap_x - a.dot(dir) + 2.0 * p.spacing),
        (Shape::Rigid, (b - a).length() - 2.0),
    ];
    for (shape, t) in stops {
        let k = key_points_at(&shape, s.agents, s.pitch(), along(t), heading);
        scene::push_formation(&mut sc, &view, &shape.edges(k.len(), s.pitch()), &k);
    }
    scene::push_vehicles(&mut sc, &view, w.positions(), None, p.auv_radius, true);
    scene::push_goal(&mut sc, &view, b);
    sc.text(
        view.px(b) + Vec2::new(0.0, -14.0),
        "goal",
        12.0,
        Anchor::Middle,
    );
    caption(&mut sc, "Fig. 1  The formation's desired path: rigid shape at the start, a line through the gap, rigid again after it");
    Ok(to_svg(&sc))
}

/// Fig. 2: the change of the formation shape.
pub fn fig2(s: &Scenario) -> Result<String, Error> {
    let p = &s.params;
    let mut sc = Scene::new(W, 300.0);
    let bounds = crate::geometry::Bounds {
        min: Vec2::new(
            -3.0 * p.spacing * s.agents as f64 / 1.0 - 2.0,
            -2.0 * p.spacing,
        ),
        max: Vec2::new(2.0, 2.0 * p.spacing),
    };
    let shapes = [
        (Shape::Rigid, "rigid"),
        (Shape::Line, "line"),
        (Shape::Rigid, "rigid again"),
    ];
    for (k, (shape, label)) in shapes.iter().enumerate() {
        let x0 = 20.0 + k as f64 * (W - 40.0) / 3.0;
        let mut view = View::fit(bounds, (W - 40.0) / 3.0 - 30.0, 220.0, 10.0);
        view.ox += x0;
        view.oy += 20.0;
        let kp = key_points_at(shape, s.agents, s.pitch(), Vec2::ZERO, 0.0);
        scene::push_formation(&mut sc, &view, &shape.edges(kp.len(), s.pitch()), &kp);
        scene::push_vehicles(&mut sc, &view, &kp, None, p.auv_radius, true);
        sc.text(
            Vec2::new(x0 + (W - 40.0) / 6.0 - 15.0, 262.0),
            *label,
            13.0,
            Anchor::Middle,
        );
        if k < 2 {
            let ax = x0 + (W - 40.0) / 3.0 - 34.0;
            sc.push(
                Layer::Overlay,
                Prim::Arrow {
                    from: Vec2::new(ax, 130.0),
                    to: Vec2::new(ax + 26.0, 130.0),
                },
                Style::stroke(palette::INK, 2.0),
            );
        }
    }
    sc.text(
        Vec2::new(W / 2.0, 292.0),
        "Fig. 2  The change of the formation shape (heading to the right)",
        13.0,
        Anchor::Middle,
    );
    Ok(to_svg(&sc))
}

/// Fig. 3: the real paths through the obstacle area.
pub fn fig3(s: &Scenario) -> Result<String, Error> {
    Ok(to_svg(&fig3_scene(s)?))
}

/// Fig. 3 as a scene.
pub fn fig3_scene(s: &Scenario) -> Result<Scene, Error> {
    let w = run(s.clone())?;
    let p = &s.params;
    let mut sc = Scene::new(W, H);
    let view = map_view(s);
    scene::push_axes(&mut sc, &view);
    for o in &s.obstacles {
        scene::push_ring(
            &mut sc,
            &view,
            &scene::ring(o, p.influence_distance + p.auv_radius),
        );
        scene::push_obstacle(&mut sc, &view, o, false);
    }
    scene::push_paths(&mut sc, &view, w.history(), usize::MAX);
    let mut labels = Vec::new();
    for e in w.phase_changes() {
        scene::push_formation(
            &mut sc,
            &view,
            &e.shape.edges(e.key_points.len(), s.pitch()),
            &e.key_points,
        );
        scene::push_vehicles(&mut sc, &view, &e.positions, None, p.auv_radius, false);
        if let Some(lead) = e.positions.first() {
            labels.push((view.px(*lead), format!("{} (t={})", e.phase.name(), e.tick)));
        }
    }
    scene::push_goal(&mut sc, &view, s.goal);
    // The phase labels clear of every path, formation, AUV and outline, and of each other.
    let mut placer = scene::Labeller::reaching(30);
    placer.block_items(&sc.items);
    for (anchor, text) in labels {
        if let Some(at) = placer.place(anchor, 8.0, &text, 10.0) {
            // A label pushed away from its AUV gets a thin leader line back to it.
            let [a, b] = scene::text_box(at, &text, 10.0);
            let near = anchor.clamp(a, b);
            if near.distance(anchor) > 16.0 {
                sc.push(
                    Layer::Labels,
                    Prim::Segments {
                        points: vec![anchor, near],
                    },
                    Style::stroke(palette::RING, 0.8),
                );
            }
            sc.text(at, text, 10.0, Anchor::Start);
        }
    }
    caption(
        &mut sc,
        &format!(
            "Fig. 3  Real paths (seed {}): {} after {} ticks, {} collisions, min clearance {:.2} m; dashed: Q* = {} m",
            s.seed,
            w.outcome().name(),
            w.tick(),
            w.collisions(),
            w.min_clearance(),
            p.influence_distance
        ),
    );
    Ok(sc)
}

/// Tracking error per AUV against iteration, from a run (finished or not), `width × height` px.
pub fn error_plot(w: &World, title: &str, width: f64, height: f64) -> Scene {
    line_plot(&error_spec(w, title, width, height), &error_series(w))
}

/// Most AUVs the error plot draws one by one; beyond, it draws the max, mean and median and the
/// watched AUV (a legend of four at any N).
pub const EACH_UP_TO: usize = 8;

/// The error plot's frame: axes, title, `eps` line.
pub fn error_spec(w: &World, title: &str, width: f64, height: f64) -> PlotSpec {
    PlotSpec {
        title: title.to_string(),
        x_label: "iteration (tick)".into(),
        y_label: "tracking error (m)".into(),
        width,
        height,
        y_range: None,
        references: vec![(w.params().eps(), format!("eps = {:.2} m", w.params().eps()))],
    }
}

/// The error plot's curves: one per AUV up to [`EACH_UP_TO`]; beyond, the largest and mean error
/// of every AUV, the median of the AUVs the history tracks, and the watched AUV.
pub fn error_series(w: &World) -> Vec<Series> {
    let h = &w.history();
    let ticks = || h.samples.iter().map(|s| s.tick as f64);
    let one = |i: usize, label: String| Series {
        label,
        color: palette::auv(i),
        points: ticks().zip(h.errors[i].iter().copied()).collect(),
        dashed: false,
    };
    if w.agents() <= EACH_UP_TO {
        return (0..h.errors.len())
            .map(|i| one(i, format!("AUV {}", i + 1)))
            .collect();
    }
    let mut column = Vec::with_capacity(h.errors.len());
    let median: Vec<(f64, f64)> = ticks()
        .enumerate()
        .map(|(k, t)| {
            column.clear();
            column.extend(h.errors.iter().map(|e| e[k]));
            column.sort_by(f64::total_cmp);
            let m = column.len();
            let mid = if m % 2 == 1 {
                column[m / 2]
            } else {
                0.5 * (column[m / 2 - 1] + column[m / 2])
            };
            (t, mid)
        })
        .collect();
    let of = if w.agents() > h.errors.len() {
        format!("median of the first {}", h.errors.len())
    } else {
        "median".to_string()
    };
    let mut out = vec![
        Series {
            label: "max".into(),
            color: palette::INK,
            points: ticks().zip(h.samples.iter().map(|s| s.max_error)).collect(),
            dashed: false,
        },
        Series {
            label: "mean".into(),
            color: palette::KEY,
            points: ticks()
                .zip(h.samples.iter().map(|s| s.mean_error))
                .collect(),
            dashed: false,
        },
        Series {
            label: of,
            color: palette::FIELD,
            points: median,
            dashed: false,
        },
    ];
    let i = w.watch();
    if i < h.errors.len() {
        out.push(one(i, format!("AUV {} (watched)", i + 1)));
    }
    out
}

/// Compare's plot: the largest and the mean tracking error of two runs on one plot, side A solid,
/// side B dashed, each named by its setting.
pub fn compare_plot(a: (&World, &str), b: (&World, &str), width: f64, height: f64) -> Scene {
    let mut series = Vec::with_capacity(4);
    for ((w, name), dashed) in [(a, false), (b, true)] {
        let h = w.history();
        let ticks = || h.samples.iter().map(|s| s.tick as f64);
        series.push(Series {
            label: format!("{name}: max"),
            color: palette::INK,
            points: ticks().zip(h.samples.iter().map(|s| s.max_error)).collect(),
            dashed,
        });
        series.push(Series {
            label: format!("{name}: mean"),
            color: palette::KEY,
            points: ticks()
                .zip(h.samples.iter().map(|s| s.mean_error))
                .collect(),
            dashed,
        });
    }
    line_plot(
        &error_spec(a.0, "Tracking error, A and B", width, height),
        &series,
    )
}

/// Fig. 4: SOM on the rigid shape.
pub fn fig4(s: &Scenario) -> Result<String, Error> {
    let w = run(s.clone())?;
    Ok(to_svg(&error_plot(
        &w,
        "Fig. 4  Formation error of each AUV, SOM forming the rigid shape",
        W,
        420.0,
    )))
}

/// Fig. 5: improved PSO on the triangle.
pub fn fig5(s: &Scenario) -> Result<String, Error> {
    let w = run(s.clone())?;
    Ok(to_svg(&error_plot(
        &w,
        "Fig. 5  Formation error of each AUV, improved PSO forming the triangle",
        W,
        420.0,
    )))
}

/// What each of [`all`]'s figures shows, in its order (the page's captions).
pub const CAPTIONS: [&str; 5] = [
    "Fig. 1 — The desired path: the leader key point's path under the APF from start to goal, with the virtual formation at the start, at the switch and at the goal.",
    "Fig. 2 — The shape change: the rigid shape becomes a line to pass the gap between the ellipse and the rectangle, and is restored after it.",
    "Fig. 3 — The real paths of the AUVs tracking the virtual formation with the improved PSO, each phase marked where it began.",
    "Fig. 4 — SOM forming the rigid shape: one AUV wins two key points and hangs between them; its error never falls below eps.",
    "Fig. 5 — The improved PSO forming the triangle from random starts: every error goes to zero.",
];

/// Every figure as `(file name, SVG)`, with `seed` for the runs.
pub fn all(seed: u64) -> Result<Vec<(&'static str, String)>, Error> {
    let with_seed = |name: &str| -> Result<Scenario, Error> {
        let mut s = preset(name)?;
        s.seed = seed;
        Ok(s)
    };
    let paper = with_seed("paper")?;
    Ok(vec![
        ("fig1-desired-path.svg", fig1(&paper)?),
        ("fig2-shape-change.svg", fig2(&paper)?),
        ("fig3-real-paths.svg", fig3(&paper)?),
        ("fig4-som-errors.svg", fig4(&with_seed("som-failure")?)?),
        ("fig5-pso-errors.svg", fig5(&with_seed("triangle")?)?),
    ])
}
