//! The engine's step cost (ARCHITECTURE.md, "Budgets"): ns per AUV-step for N = 4, 64, 1024,
//! 16384 AUVs with 2 and 20 obstacles, the paper scenario from start to arrival, the page's software
//! rasteriser for a swarm (10,000 discs, and the scene of 10,000 AUVs drawn on it), and the pair
//! guard's longest queue. Run with `cargo bench`; criterion reports time per step and, through the
//! element throughput, AUV-steps per second.
#![allow(missing_docs)] // criterion's macros generate undocumented functions

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use shoal::mission::{Stepper, World};
use shoal::scenario::{bench_scenario, preset};
use std::time::Duration;

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    g.measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    for obstacles in [2usize, 20] {
        for agents in [4usize, 64, 1024, 16384] {
            let fresh = World::new(bench_scenario(agents, obstacles).unwrap()).unwrap();
            let mut world = fresh.clone();
            let mut stepper = Stepper::new();
            for _ in 0..10 {
                stepper.step(&mut world);
            }
            g.throughput(Throughput::Elements(agents as u64));
            g.bench_with_input(
                BenchmarkId::new(format!("{obstacles} obstacles"), agents),
                &agents,
                |b, _| {
                    b.iter(|| {
                        // A run that reaches its far goal starts again, so every timed step works.
                        if world.is_done() {
                            world = fresh.clone();
                        }
                        stepper.step(&mut world)
                    })
                },
            );
        }
    }
    g.finish();
}

/// The PSO update alone (with the obstacle step), without metrics or the mission: the floor of a tick.
fn pso_alone(c: &mut Criterion) {
    let mut g = c.benchmark_group("pso::step alone");
    g.measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    for obstacles in [2usize, 20] {
        for agents in [64usize, 16384] {
            let w = World::new(bench_scenario(agents, obstacles).unwrap()).unwrap();
            let (mut x, mut v, mut pb) = (
                w.positions().to_vec(),
                w.velocities().to_vec(),
                w.pbest().to_vec(),
            );
            let (mut e, mut cl) = (vec![0.0; agents], vec![0.0; agents]);
            let targets = w.targets().to_vec();
            let p = w.params().clone();
            let mut rng = shoal::rng::SimRng::new(1);
            let mut terms = shoal::pso::Terms::default();
            g.throughput(Throughput::Elements(agents as u64));
            g.bench_function(
                BenchmarkId::new(format!("{obstacles} obstacles"), agents),
                |b| {
                    b.iter(|| {
                        let swarm = shoal::pso::Swarm {
                            positions: &mut x,
                            velocities: &mut v,
                            pbest: &mut pb,
                            errors: &mut e,
                            clearance: &mut cl,
                            push: &[],
                        };
                        shoal::pso::step(
                            swarm,
                            &targets,
                            w.obstacles(),
                            &p,
                            p.w,
                            &mut rng,
                            0,
                            &mut terms,
                            shoal::pso::Sea::default(),
                        )
                    })
                },
            );
        }
    }
    g.finish();
}

fn paper(c: &mut Criterion) {
    let s = preset("paper").unwrap();
    c.bench_function("paper scenario, start to arrival", |b| {
        b.iter(|| {
            let mut w = World::new(s.clone()).unwrap();
            Stepper::new().run_to_end(&mut w);
            assert!(w.is_done());
            w.tick()
        })
    });
}

/// The page's software rasteriser for a swarm (`scene::Pixels`): 10,000 outlined discs a frame.
fn discs(c: &mut Criterion) {
    let mut b = shoal::scene::DiscBench::new(10_000);
    c.bench_function("10,000 discs drawn in software, a frame", |x| {
        x.iter(|| b.frame())
    });
}

/// The page's drawing of 10,000 AUVs with their trails and the virtual formation, as far as it is
/// the core's: the view built as a scene and the swarm's items drawn on its image
/// (`scene::Marks::take`) and handed over, on a world 984 × 590 pixels (the page's in
/// `benches/page.mjs`). What the canvas does with the image, and the items it draws itself, are
/// the browser's.
fn swarm_image(c: &mut Criterion) {
    use shoal::scene::Marks;
    let mut s = shoal::Session::new(preset("paper").expect("paper")).expect("session");
    s.set_agents("10000").expect("10,000 AUVs");
    s.resize(984.0, 590.0);
    for o in ["rings", "field", "labels", "heat", "forces", "pso"] {
        s.set_overlay(o, false).expect("overlay");
    }
    s.step(300);
    let mut scene = shoal::scene::Scene::default();
    let mut pixels = shoal::scene::Pixels::new();
    pixels.resize(984, 590);
    c.bench_function(
        "10,000 AUVs: the scene and the swarm's image, a frame",
        |b| {
            b.iter(|| {
                s.scene_into(&mut scene);
                let taken = scene.items.iter().filter(|i| pixels.take(i, 1.0)).count();
                pixels.hand_over(|_, words| assert!(!words.is_empty()));
                taken
            })
        },
    );
}

/// The pair guard's worst case for its rounds: a queue of 16,384 AUVs a hull gap apart, all stepping
/// forward but the front one, in the order least favourable to its first pass, so the exact pass
/// stops it one link a round (`separation.rs`: each round reads only the moved AUVs' pairs).
fn queue(c: &mut Criterion) {
    use shoal::geometry::Vec2;
    use shoal::separation::Separation;
    let p = shoal::Params {
        k_sep: 0.05,
        separation_guard: true,
        ..shoal::Params::default()
    };
    let n = 16_384;
    let gap = 2.0 * p.auv_radius + p.sep_min_gap;
    let before: Vec<Vec2> = (0..n).map(|k| Vec2::new(k as f64 * gap, 0.0)).collect();
    let step = |k: usize| Vec2::new(if k + 1 == n { 0.0 } else { p.v_max }, 0.0);
    let mut g = Separation::new();
    c.bench_function("pair guard, a queue of 16,384 held at its front", |b| {
        b.iter(|| {
            let mut v: Vec<Vec2> = (0..n).map(step).collect();
            let mut x: Vec<Vec2> = (0..n).map(|k| before[k] + v[k]).collect();
            g.compute(&before, &p, p.sep_range);
            let none: &[shoal::obstacle::Prepared] = &[];
            g.guard(&before, &mut x, &mut v, none, None, &p, &[], &[]);
            x
        })
    });
}

criterion_group!(benches, step, pso_alone, paper, discs, swarm_image, queue);
criterion_main!(benches);
