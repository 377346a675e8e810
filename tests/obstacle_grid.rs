//! The obstacle grid (`obstacle/grid.rs`) changes which obstacles each AUV's queries look at, never
//! what they find: runs stepped with it and with every AUV scanning every obstacle
//! (`Stepper::exhaustive`) give the same trajectory hash at every checkpoint, in random worlds with
//! many obstacles, in a current and among moving obstacles, for swarms large enough to use it.

use shoal::mission::{Stepper, World};
use shoal::rng::SimRng;
use shoal::scenario::{preset, Scenario};
use shoal::{Obstacle, Vec2};

/// `s` with `extra` random circles added where the scenario still validates (none on the start
/// box, the leader or the goal).
fn with_more_obstacles(mut s: Scenario, extra: usize, rng: &mut SimRng) -> Scenario {
    let (lo, hi) = (s.bounds.min, s.bounds.max);
    let mut tries = 0;
    while s.obstacles.len() < 2 + extra && tries < 400 {
        tries += 1;
        let mut t = s.clone();
        t.obstacles.push(Obstacle::Circle {
            center: Vec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y)),
            radius: rng.range(0.5, 3.0),
        });
        if t.validate().is_ok() && World::new(t.clone()).is_ok() {
            s = t;
        }
    }
    s
}

fn same_run(s: Scenario, ticks: u64, what: &str) {
    let (mut a, mut b) = (World::new(s.clone()).unwrap(), World::new(s).unwrap());
    let (mut sa, mut sb) = (Stepper::new(), Stepper::exhaustive());
    for t in 0..ticks {
        sa.step(&mut a);
        sb.step(&mut b);
        if t % 25 == 0 || a.is_done() {
            assert_eq!(a.hash(), b.hash(), "{what}: tick {}", a.tick());
            assert_eq!(a.clearance(), b.clearance(), "{what}: tick {}", a.tick());
        }
        if a.is_done() {
            break;
        }
    }
    assert_eq!(a.hash(), b.hash(), "{what}: the end");
    assert_eq!(a.tick(), b.tick(), "{what}");
}

#[test]
fn the_obstacle_grid_changes_no_run() {
    let mut rng = SimRng::new(2026);
    for seed in 0..8u64 {
        let mut s = shoal::worlds::random_world(seed);
        s.set_agents([24, 60, 140, 300][seed as usize % 4]);
        let s = with_more_obstacles(s, 14 + 3 * seed as usize, &mut rng);
        assert!(
            s.obstacles.len() >= 8,
            "world {seed}: a grid needs 8 obstacles"
        );
        same_run(s, 500, &format!("random world {seed}"));
    }
    // In a current (the grid's reach grows by the drift) and among moving obstacles (it is rebuilt
    // as they move).
    for name in ["ocean-current", "moving-obstacles"] {
        let mut s = preset(name).unwrap();
        s.set_agents(40);
        let s = with_more_obstacles(s, 10, &mut rng);
        same_run(s, 700, name);
    }
}
