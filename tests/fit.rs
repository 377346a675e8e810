//! Formations that fit the world (docs/SHAPES.md, docs/METHOD.md §2 and §5): the paper's world
//! with every N from 2 to 64, and 256 and 1,000, in every shape arrives with no collision and no
//! contact between AUVs;
//! swarms of hundreds and a thousand do in open water, compact.

use shoal::formation::{Shape, SHAPE_NAMES};
use shoal::mission::{Stepper, World};
use shoal::rng::SimRng;
use shoal::scenario::preset;
use shoal::scenario::Scenario;
use shoal::{Obstacle, Outcome, Planar, Vec2};

fn run_paper(shape: &Shape, n: usize) -> World {
    let mut s = preset("paper").unwrap();
    s.shape = shape.clone();
    s.set_agents(n);
    let mut w = World::new(s).unwrap();
    Stepper::new().run_to_end(&mut w);
    w
}

#[test]
fn the_papers_world_takes_every_n_to_64_in_every_shape() {
    papers_world_takes(2..=64);
}

/// Hundreds and a thousand in the paper's world (grown to hold them): the restored shape settles
/// at the goal round the gap's wall, its key points moved out of it to free places past the
/// formation's edge.
#[test]
fn the_papers_world_takes_hundreds_and_a_thousand_in_every_shape() {
    papers_world_takes([256, 1000]);
}

/// The page's largest run: 10,000 AUVs in the paper's world, their start box grown away from the
/// goal (none starts among the obstacles or past them), form, pass, restore and arrive untouched.
#[test]
fn the_papers_world_takes_ten_thousand() {
    let w = run_paper(&Shape::Rigid, 10_000);
    assert_eq!(w.outcome(), Outcome::Arrived, "after {} ticks", w.tick());
    assert_eq!(w.collisions() + w.auv_contacts(), 0);
    let phases: Vec<_> = w.phase_changes().map(|e| e.phase).collect();
    assert!(phases.contains(&shoal::Phase::Transforming), "{phases:?}");
    assert!(phases.contains(&shoal::Phase::Restoring), "{phases:?}");
}

fn papers_world_takes(ns: impl IntoIterator<Item = usize> + Clone) {
    let mut failed = Vec::new();
    for name in SHAPE_NAMES {
        let shape = Shape::from_name(name).unwrap();
        for n in ns.clone() {
            let w = run_paper(&shape, n);
            if w.outcome() != Outcome::Arrived || w.collisions() + w.auv_contacts() > 0 {
                failed.push(format!(
                    "{name} × {n}: {} after {} ticks, {} collisions, {} contacts",
                    w.outcome().name(),
                    w.tick(),
                    w.collisions(),
                    w.auv_contacts()
                ));
            }
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// Open water (the sandbox's world, grown for the start box as the page grows it): swarms of
/// hundreds and a thousand form, cross and arrive with no contact, their shape compact.
#[test]
fn swarms_in_open_water_arrive_without_contacts() {
    for (name, n) in [
        ("rigid", 100),
        ("ring", 256),
        ("triangle", 256),
        ("rigid", 1000),
    ] {
        let mut s = preset("sandbox").unwrap();
        s.shape = Shape::from_name(name).unwrap();
        s.set_agents(n);
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        assert_eq!(w.outcome(), Outcome::Arrived, "{name} × {n}");
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "{name} × {n}");
        let x = w.positions();
        let c = x.iter().fold(shoal::Vec2::ZERO, |a, b| a + *b) / n as f64;
        let far = x.iter().map(|p| p.distance(c)).fold(0.0, f64::max);
        let bound = 1.5 * w.params().spacing * (n as f64).sqrt();
        assert!(
            far <= bound,
            "{name} × {n}: {far:.1} m from the centroid > {bound:.1}"
        );
    }
}

/// A circle near the goal over some of the formation's key points there (the leader's own goal
/// clear): those key points move out, a note names the circle, and the run arrives without
/// touching it. Random circles, sizes, shapes and seeds, in the sandbox's world (Shoal's full
/// guidance) with 4 to 16 AUVs.
#[test]
fn clutter_over_key_points_at_the_goal_moves_them_and_arrives() {
    use shoal::mission::Reason;
    use shoal::Planar;
    let (mut moved, mut ran, mut late) = (0, 0, Vec::new());
    for case in 0..60u64 {
        let mut rng = SimRng::new(case);
        let mut s = preset("sandbox").unwrap();
        s.seed = case + 1;
        let n = 4 + (rng.uniform() * 13.0) as usize;
        s.shape = Shape::from_name(SHAPE_NAMES[(rng.uniform() * 8.0) as usize % 8]).unwrap();
        s.set_agents(n);
        // The formation at the goal, heading as it arrives: a circle over one of its key points.
        let heading = (s.goal - s.start.leader).heading();
        let Some(circle) = over_a_key_point(&s, s.goal, heading, &mut rng) else {
            continue;
        };
        s.obstacles.push(circle);
        if s.validate().is_err() {
            continue;
        }
        let j = s.obstacles.len() - 1;
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        ran += 1;
        let what = format!("case {case}: {} × {n}", w.shape().name());
        if w.outcome() != Outcome::Arrived {
            late.push(format!("{what}: {}", w.outcome().name()));
        }
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "{what}");
        let named = w.events().iter().any(|e| {
            matches!(e.reason, Reason::KeyPointsMoved { obstacle, moved, .. } if obstacle == Some(j) && moved > 0)
        });
        moved += usize::from(named);
        // Every key point at the end keeps its clearance from the circle.
        let body = w.obstacles()[j].body();
        for key in w.key_points() {
            assert!(
                body.distance(*key) > w.params().auv_radius,
                "{what}: a key point in the circle"
            );
        }
    }
    eprintln!("clutter: {ran} ran, {moved} named the circle, late: {late:?}");
    assert!(ran >= 20, "only {ran} cases ran");
    assert!(
        late.is_empty(),
        "{} of {ran} did not arrive: {late:?}",
        late.len()
    );
    assert!(moved >= ran / 2, "{moved} of {ran} named the circle");
}

/// A circle over one of the key points of the formation with its leader at `leader`, heading
/// `heading`, clear of the leader by two hulls (its centre jittered by up to half a metre).
fn over_a_key_point(
    s: &Scenario,
    leader: Vec2,
    heading: f64,
    rng: &mut SimRng,
) -> Option<Obstacle> {
    let n = s.agents;
    let mut offsets = Vec::new();
    s.shape.offsets_into(n, s.params.spacing, &mut offsets);
    let k = 1 + (rng.uniform() * (n - 1) as f64) as usize;
    let centre = leader + offsets[k].rotated_by(heading);
    let radius = rng.range(0.8, 2.5);
    (centre.distance(leader) - radius >= 4.0 * s.params.auv_radius).then(|| Obstacle::Circle {
        center: centre + Vec2::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5)),
        radius,
    })
}

/// A circle over some of the formation's key points at the start (the leader clear): the
/// formation forms with those points moved out (the leader holding, far enough out for their AUVs
/// to settle within eps), and goes on. Random circles, shapes, swarms and seeds in the sandbox.
#[test]
fn clutter_over_key_points_at_the_start_moves_them_and_the_shape_forms() {
    let (mut ran, mut late) = (0, Vec::new());
    for case in 0..200u64 {
        let mut rng = SimRng::new(1000 + case);
        let mut s = preset("sandbox").unwrap();
        s.seed = case + 1;
        s.shape = Shape::from_name(SHAPE_NAMES[case as usize % SHAPE_NAMES.len()]).unwrap();
        s.set_agents(2 + (rng.uniform() * rng.uniform() * 300.0) as usize);
        let Some(circle) = over_a_key_point(&s, s.start.leader, s.initial_heading(), &mut rng)
        else {
            continue;
        };
        s.obstacles.push(circle);
        if s.validate().is_err() {
            continue;
        }
        // Long enough to come from the start box to the far end of the shape (a line of hundreds
        // trails a kilometre back).
        let mut offsets = Vec::new();
        s.shape
            .offsets_into(s.agents, s.params.spacing, &mut offsets);
        let reach = offsets.iter().map(|o| o.length()).fold(0.0, f64::max);
        let limit = 2000 + (3.0 * reach / s.params.v_max) as u64;
        let mut w = World::new(s).unwrap();
        let mut st = Stepper::new();
        while w.phase() == shoal::Phase::Forming && w.tick() < limit {
            st.step(&mut w);
        }
        ran += 1;
        let what = format!(
            "case {case}: {} × {}",
            w.shape().name(),
            w.positions().len()
        );
        if w.phase() == shoal::Phase::Forming {
            late.push(what.clone());
        }
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "{what}");
    }
    assert!(ran >= 30, "only {ran} cases ran");
    assert!(
        late.is_empty(),
        "{} of {ran} never formed: {late:?}",
        late.len()
    );
}

/// The step benchmark's world (`shoal bench`) forms its 1,024 AUVs, from random starts, in under
/// 500 ticks, and then tracks (its shape compact, not a strip still forming).
#[test]
fn the_benchmark_swarm_forms_in_under_500_ticks() {
    let s = shoal::scenario::bench_scenario(1024, 2).unwrap();
    let mut w = World::new(s).unwrap();
    let mut st = Stepper::new();
    while w.phase() == shoal::Phase::Forming && w.tick() < 500 {
        st.step(&mut w);
    }
    assert_eq!(w.phase(), shoal::Phase::Tracking, "tick {}", w.tick());
    assert_eq!(w.collisions() + w.auv_contacts(), 0);
}
