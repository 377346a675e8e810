//! Contacts caught between ticks: with long steps (`v_max` up to the accepted 10 m/tick) and small
//! hulls, a step may pass through a thin ellipse or a star's spike with both ends clear. The guard
//! checks the swept step (and the AUV pair guard two crossing steps), and `collisions` counts a
//! touch anywhere on the way. Checked here by the
//! test's own dense sampling of every step, not by the engine's code.

use shoal::mission::{Stepper, World};
use shoal::obstacle::Prepared;
use shoal::rng::SimRng;
use shoal::{Obstacle, Scenario, Vec2};

/// A world of thin obstacles across the way, steps long against them.
fn thin_world(seed: u64) -> Scenario {
    let mut rng = SimRng::new(seed);
    let mut s = shoal::preset("sandbox").unwrap();
    s.seed = seed;
    s.agents = 2 + (rng.uniform() * 6.0) as usize;
    s.params.auv_radius = rng.range(0.01, 0.2);
    s.params.step_len = rng.range(0.2, 1.0);
    s.params.v_max = s.params.step_len * rng.range(1.5, 6.0);
    s.params.spacing = rng.range(2.0, 6.0);
    s.params.max_ticks = 600;
    s.obstacles.clear();
    for k in 0..6 {
        let x = 25.0 + 10.0 * k as f64;
        let center = Vec2::new(x, rng.range(15.0, 45.0));
        let o = if rng.uniform() < 0.5 {
            // As thin as an ellipse may be (axes at most 100:1).
            let a = rng.range(3.0, 8.0);
            Obstacle::Ellipse {
                center,
                semi_axes: Vec2::new(a, a * rng.range(0.0101, 0.02)),
                angle: rng.range(1.2, 1.9),
            }
        } else {
            // A star with long thin spikes.
            let n = 5 + (rng.uniform() * 4.0) as usize;
            let vertices = (0..2 * n)
                .map(|i| {
                    let a = std::f64::consts::PI * i as f64 / n as f64;
                    let r = if i % 2 == 0 {
                        rng.range(4.0, 9.0)
                    } else {
                        0.15
                    };
                    center + Vec2::new(libm::cos(a), libm::sin(a)) * r
                })
                .collect();
            Obstacle::Polygon { vertices }
        };
        s.obstacles.push(o);
    }
    s
}

/// The smallest clearance (centre to surface) on the segment from `a` to `b`, sampled every 2 mm.
fn sampled_clearance(obstacles: &[Prepared], a: Vec2, b: Vec2) -> f64 {
    let n = ((a.distance(b) / 0.002).ceil() as usize).max(1);
    (0..=n)
        .map(|k| a + (b - a) * (k as f64 / n as f64))
        .map(|q| {
            obstacles
                .iter()
                .map(|o| o.distance(q))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn long_steps_never_pass_through_thin_obstacles_and_every_touch_would_be_counted() {
    let mut st = Stepper::new();
    let mut runs = 0;
    for seed in 1..=40 {
        let s = thin_world(seed);
        let Ok(mut w) = World::new(s.clone()) else {
            continue; // a start box the spikes cover: refused by name, nothing to run
        };
        runs += 1;
        let prepared: Vec<Prepared> = s.obstacles.iter().map(Prepared::new).collect();
        let r = s.params.auv_radius;
        let mut before = w.positions().to_vec();
        while w.outcome() == shoal::Outcome::Running {
            st.step(&mut w);
            for (i, (a, b)) in before.iter().zip(w.positions()).enumerate() {
                let c = sampled_clearance(&prepared, *a, *b);
                // The sampling misses at most 1 mm of the way.
                assert!(
                    c >= r - 1e-3,
                    "world {seed}, tick {}: AUV {i} touched an obstacle between ticks ({c} < r = {r})",
                    w.tick()
                );
            }
            // No two hulls touched on the way either (both moving straight over the tick).
            let now = w.positions();
            for i in 0..now.len() {
                for j in i + 1..now.len() {
                    if before[i].distance(before[j]) < 2.0 * r {
                        continue; // touching at the start already: counted then
                    }
                    let gap = (0..=200)
                        .map(|k| k as f64 / 200.0)
                        .map(|t| {
                            (before[i] + (now[i] - before[i]) * t)
                                .distance(before[j] + (now[j] - before[j]) * t)
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        gap >= 2.0 * r - 1e-3,
                        "world {seed}, tick {}: AUVs {i} and {j} touched between ticks",
                        w.tick()
                    );
                }
            }
            before.copy_from_slice(w.positions());
        }
        assert_eq!(w.collisions(), 0, "world {seed}");
    }
    // Without the swept test in the guard, world 1 fails at tick 402 (a step 0.05 m into a star's
    // spike), and the measure counts it.
    assert!(runs >= 30, "{runs} worlds ran");
}
