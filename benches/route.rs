//! The route planner's cost per plan (ARCHITECTURE.md, "Budgets": ≤ 1 ms with 20 obstacles, a
//! re-plan after a drag with 256 inside one 16 ms frame): a route for the line across a 100 m × 60 m
//! world behind a wall with a 3 m gap, among 2, 20 and 256 obstacles. Run with
//! `cargo bench --bench route`.
#![allow(missing_docs)] // criterion's macros generate undocumented functions

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use shoal::geometry::Bounds;
use shoal::obstacle::{Obstacle, Prepared};
use shoal::route::Planner;
use shoal::Vec2;
use std::time::Duration;

/// A wall across the world at x = 50 with a 3 m gap at y = 48 (two rectangles), and `extra`
/// circles of radius 1 on a lattice in the open water on either side, kept off the straight line.
fn world(extra: usize) -> Vec<Prepared> {
    let mut obs = vec![
        // y from −40 to 46.5, and from 49.5 to 100: beyond the planner's grid either way.
        Obstacle::Rectangle {
            center: Vec2::new(50.0, 3.25),
            size: Vec2::new(2.0, 86.5),
            angle: 0.0,
        },
        Obstacle::Rectangle {
            center: Vec2::new(50.0, 74.75),
            size: Vec2::new(2.0, 50.5),
            angle: 0.0,
        },
    ];
    let (cols, rows) = (32usize, 8usize);
    for k in 0..extra {
        let (c, r) = (k % cols, (k / cols) % rows);
        let x = 4.0 + 92.0 * c as f64 / cols as f64;
        let y = 4.0 + 52.0 * r as f64 / rows as f64 + if r >= 4 { 2.0 } else { 0.0 };
        if (x - 50.0).abs() < 3.0 {
            continue;
        }
        obs.push(Obstacle::Circle {
            center: Vec2::new(x, y),
            radius: 1.0,
        });
    }
    obs.iter().map(Prepared::new).collect()
}

fn plan(c: &mut Criterion) {
    let mut g = c.benchmark_group("route::plan");
    g.measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    let bounds = Bounds {
        min: Vec2::ZERO,
        max: Vec2::new(100.0, 60.0),
    };
    for extra in [0usize, 18, 254] {
        let obs = world(extra);
        let mut planner = Planner::new();
        let mut out = Vec::new();
        let (a, b) = (Vec2::new(10.0, 30.0), Vec2::new(90.0, 30.0));
        planner.plan(&obs, bounds, a, b, 0.75, &mut out).unwrap();
        g.bench_with_input(
            BenchmarkId::new("obstacles", obs.len()),
            &obs.len(),
            |bch, _| bch.iter(|| planner.plan(&obs, bounds, a, b, 0.75, &mut out)),
        );
    }
    g.finish();
}

criterion_group!(benches, plan);
criterion_main!(benches);
