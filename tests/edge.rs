//! The world's edge is a wall (docs/METHOD.md §5): no AUV centre leaves the world's rectangle, in
//! random worlds and with swarms of every size; a wall across the world with a gap too narrow for the
//! line is unreachable, named; a world too small for the formation grows to hold it, and says so;
//! key points moved at the goal stay in the world.

use shoal::geometry::Planar;
use shoal::mission::{Reason, Stepper, World};
use shoal::rng::SimRng;
use shoal::scenario::preset;
use shoal::{Obstacle, Outcome, Vec2};

/// Runs `w` to its end; every tick, every AUV's hull within the world.
fn run_inside(w: &mut World, what: &str) {
    let mut st = Stepper::new();
    let r = w.params().auv_radius;
    while !w.is_done() {
        st.step(w);
        let b = w.bounds();
        for (i, x) in w.positions().iter().enumerate() {
            assert!(
                x.x >= b.min.x + r - 1e-9
                    && x.x <= b.max.x - r + 1e-9
                    && x.y >= b.min.y + r - 1e-9
                    && x.y <= b.max.y - r + 1e-9,
                "{what}: AUV {i} at {x} outside the world at tick {}",
                w.tick()
            );
        }
    }
}

#[test]
fn no_auv_leaves_the_world() {
    // Random worlds (their starts and goals anywhere in them, some by the edge).
    for seed in 30_001..30_041u64 {
        let mut w = World::new(shoal::worlds::random_world(seed)).unwrap();
        run_inside(&mut w, &format!("world {seed}"));
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "world {seed}");
    }
    // The paper's world with swarms that fill it, every shape; and the sandbox's open water.
    let mut rng = SimRng::new(9);
    for case in 0..12 {
        let mut s = preset(if case % 2 == 0 { "paper" } else { "sandbox" }).unwrap();
        let names = shoal::formation::SHAPE_NAMES;
        s.shape = shoal::formation::Shape::from_name(names[case % names.len()]).unwrap();
        s.set_agents(20 + (rng.uniform() * 300.0) as usize);
        s.seed = case as u64 + 1;
        let what = format!("{} × {} in {}", s.shape.name(), s.agents, s.name);
        let mut w = World::new(s).unwrap();
        run_inside(&mut w, &what);
        assert_eq!(w.collisions(), 0, "{what}");
    }
}

#[test]
fn a_wall_across_the_world_with_a_narrow_gap_is_unreachable() {
    let mut rng = SimRng::new(4);
    for case in 0..10 {
        let mut s = preset("sandbox").unwrap();
        let (lo, hi) = (s.bounds.min.y, s.bounds.max.y);
        let x = 0.5 * (s.start.leader.x + s.goal.x) + rng.range(-10.0, 10.0);
        let gap = rng.range(0.1, 1.2);
        let at = rng.range(lo + 5.0, hi - 5.0);
        // From the bottom edge to the gap, and from the gap to the top edge: no way round.
        s.obstacles = vec![
            Obstacle::Rectangle {
                center: Vec2::new(x, 0.5 * (lo + at - gap / 2.0)),
                size: Vec2::new(1.0, at - gap / 2.0 - lo),
                angle: 0.0,
            },
            Obstacle::Rectangle {
                center: Vec2::new(x, 0.5 * (at + gap / 2.0 + hi)),
                size: Vec2::new(1.0, hi - at - gap / 2.0),
                angle: 0.0,
            },
        ];
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        assert_eq!(
            w.outcome(),
            Outcome::Unreachable,
            "case {case}: gap {gap:.2} m"
        );
        let Reason::Unreachable {
            gap: named,
            need,
            obstacles,
            edge,
            ..
        } = w.events().last().unwrap().reason
        else {
            panic!("case {case}");
        };
        assert!(
            named < need && !edge && obstacles.0 != obstacles.1,
            "case {case}"
        );
        assert!(
            (named - gap).abs() < 0.3,
            "case {case}: named {named:.2} m, drawn {gap:.2} m"
        );
    }
}

#[test]
fn a_world_too_small_for_the_formation_grows_and_says_so() {
    // A file's world (no `set_agents`): 200 AUVs of the rigid shape at the paper's start stick out
    // of its 100 × 60 m.
    let mut s = preset("paper").unwrap();
    s.agents = 200;
    s.start.area_half = Vec2::new(20.0, 20.0);
    s.start.area_center = Vec2::new(20.0, 30.0);
    let drawn = s.bounds;
    let w = World::new(s).unwrap();
    assert!(w.bounds().size().x > drawn.size().x, "{:?}", w.bounds());
    let Reason::Start { world_grown, .. } = w.events()[0].reason else {
        panic!("no start event");
    };
    assert_eq!(world_grown, Some((drawn, w.bounds())));
    assert!(w.events()[0].reason.to_string().contains("the world grew"));
    // The paper's own world holds its four AUVs as drawn.
    let w = World::new(preset("paper").unwrap()).unwrap();
    assert_eq!(w.bounds(), preset("paper").unwrap().bounds);
}

/// A goal by the world's edge with clutter between it and the edge: the key points the clutter
/// moves stay in the world (a point pushed out of a circle does not land past the edge), and the
/// run arrives with every AUV inside. Random edges, circles, shapes and swarms in the sandbox's open water (the world
/// grown to hold the formation about the goal).
#[test]
fn key_points_moved_by_the_edge_stay_in_the_world_and_the_run_arrives() {
    let mut rng = SimRng::new(21);
    let names = shoal::formation::SHAPE_NAMES;
    let mut failed = Vec::new();
    let mut ran = 0;
    for case in 0..200u64 {
        let mut s = preset("sandbox").unwrap();
        s.shape = shoal::formation::Shape::from_name(names[case as usize % names.len()]).unwrap();
        s.seed = case + 1;
        let b = s.bounds;
        // The goal by an edge, and the direction out through it.
        let (goal, out) = match case % 3 {
            0 => (
                Vec2::new(b.max.x - 1.0, rng.range(b.min.y + 5.0, b.max.y - 5.0)),
                0.0,
            ),
            1 => (
                Vec2::new(rng.range(b.max.x * 0.6, b.max.x - 5.0), b.max.y - 1.0),
                1.57,
            ),
            _ => (
                Vec2::new(rng.range(b.max.x * 0.6, b.max.x - 5.0), b.min.y + 1.0),
                -1.57,
            ),
        };
        s.goal = goal;
        s.set_agents(4 + (rng.uniform() * 60.0) as usize);
        let reach = 1.5 * s.params.spacing * (s.agents as f64).sqrt();
        for _ in 0..1 + (rng.uniform() * 3.0) as usize {
            let radius = rng.range(0.5, 3.0);
            let angle = out + rng.range(-1.2, 1.2);
            let d = rng.range(radius + 3.0, radius + 3.0 + reach);
            s.obstacles.push(Obstacle::Circle {
                center: s.goal + Vec2::from_heading(angle) * d,
                radius,
            });
        }
        let what = format!(
            "case {case}: {} × {} to {}",
            s.shape.name(),
            s.agents,
            s.goal
        );
        let Ok(mut w) = World::new(s) else { continue };
        ran += 1;
        run_inside(&mut w, &what);
        let room = w.bounds();
        let outside = w
            .key_points()
            .iter()
            .filter(|k| !room.contains(**k))
            .count();
        if w.outcome() != Outcome::Arrived || w.collisions() + w.auv_contacts() + outside as u64 > 0
        {
            failed.push(format!(
                "{what}: {} after {} ticks, {} collisions, {} contacts, {outside} key points outside",
                w.outcome().name(),
                w.tick(),
                w.collisions(),
                w.auv_contacts()
            ));
        }
    }
    assert!(ran >= 150, "only {ran} of 200 worlds could be built");
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// A wall drawn across the paper's world, each end at its edge or short of it by up to 5 m (a gap
/// there a line or a two-lane column may pass), with one gap in it the line can pass; a swarm that
/// grows the world past both ends. The old edge stays a wall beside the ends, so every AUV that
/// crosses the wall's line crosses it within the world as drawn (in the gap or between an end and
/// the edge), none round an end through the new water, and the run arrives without a contact.
#[test]
fn a_wall_drawn_to_the_edge_still_closes_the_way_when_the_world_grows() {
    let mut rng = SimRng::new(33);
    // (Every shape but the line, whose hundreds trail back through the gap at the goal.)
    let names: Vec<&str> = (shoal::formation::SHAPE_NAMES.iter().copied())
        .filter(|n| *n != "line")
        .collect();
    for case in 0..8 {
        let mut s = preset("paper").unwrap();
        s.params = shoal::Params::default();
        // Filled at the paper's spacing: formations of hundreds wider than the world as drawn.
        s.params.fill_gap = s.params.spacing - 2.0 * s.params.auv_radius;
        s.shape = shoal::formation::Shape::from_name(names[case % names.len()]).unwrap();
        let (lo, hi) = (s.bounds.min.y, s.bounds.max.y);
        let x = rng.range(45.0, 55.0);
        let gap = rng.range(2.5, 6.0);
        let at = rng.range(lo + 12.0, hi - 12.0);
        let off = |rng: &mut SimRng| {
            if rng.uniform() < 0.5 {
                rng.range(0.0, 0.9)
            } else {
                rng.range(0.9, 5.0)
            }
        };
        let (a, b) = (lo + off(&mut rng), hi - off(&mut rng));
        let side = |from: f64, to: f64| Obstacle::Rectangle {
            center: Vec2::new(x, 0.5 * (from + to)),
            size: Vec2::new(2.0, to - from),
            angle: 0.0,
        };
        s.obstacles = vec![side(a, at - gap / 2.0), side(at + gap / 2.0, b)];
        s.seed = case as u64 + 1;
        s.set_agents(100 + (rng.uniform() * 500.0) as usize);
        let what = format!(
            "case {case}: {} × {}, wall at x {x:.1}, gap {gap:.2} m at y {at:.1}",
            s.shape.name(),
            s.agents
        );
        assert!(s.bounds.min.y < lo && s.bounds.max.y > hi, "{what}: grew");
        assert_eq!(s.obstacles.len(), 4, "{what}: a wall beyond each end");
        let mut w = World::new(s).unwrap();
        let mut st = Stepper::new();
        let mut last = w.positions().to_vec();
        let (mut through, r) = (0, w.params().auv_radius);
        while !w.is_done() {
            st.step(&mut w);
            for (i, q) in w.positions().iter().enumerate() {
                if (last[i].x - x).signum() != (q.x - x).signum() {
                    let y = 0.5 * (last[i].y + q.y);
                    assert!(
                        (y - at).abs() <= gap / 2.0 + r || y < a + r || y > b - r,
                        "{what}: AUV {i} crossed through the wall at y {y:.1}, tick {}",
                        w.tick()
                    );
                    assert!(
                        y >= lo - r && y <= hi + r,
                        "{what}: AUV {i} went round an end at y {y:.1}, tick {}",
                        w.tick()
                    );
                    through += 1;
                }
                last[i] = *q;
            }
        }
        assert!(through > 0, "{what}: nobody crossed");
        let end = w.events().last().unwrap().why();
        assert_eq!(w.outcome(), Outcome::Arrived, "{what}: {end}");
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "{what}");
    }
}

/// A wall from the top edge down to just above the bottom one, the gap at the edge a little wider
/// than the line needs, in a world grown large for hundreds of AUVs (its planning grid coarse): a
/// run may stall there, never end `unreachable` naming a gap as wide as the line needs.
#[test]
fn unreachable_is_never_said_of_a_gap_the_line_fits() {
    let mut rng = SimRng::new(77);
    for case in 0..4 {
        let mut s = preset("paper").unwrap();
        s.params = shoal::Params::default();
        s.params.max_ticks = 1200;
        let need = 2.0 * (s.params.auv_radius + s.params.route_margin);
        let gap = need + rng.range(0.02, 0.3);
        s.obstacles = vec![Obstacle::Rectangle {
            center: Vec2::new(50.0, 0.5 * (60.0 + gap)),
            size: Vec2::new(2.0, 60.0 - gap),
            angle: 0.0,
        }];
        s.set_agents(200 + (rng.uniform() * 200.0) as usize);
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        if let Reason::Unreachable {
            gap: named,
            need: line,
            ..
        } = w.events().last().unwrap().reason
        {
            assert!(
                named < line,
                "case {case}: gap {gap:.2} m drawn, {named:.2} m named, the line needs {line:.2} m"
            );
        }
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "case {case}");
    }
}
