//! The paper's story, told by the engine over many seeds (docs/METHOD.md §9): the rigid shape forms
//! from random starts, becomes a line before the gap, passes it without collision, restores the shape
//! after the obstacle area, and arrives. Plus the SOM comparison of §3.3.2 and the APF failure modes.

use shoal::mission::{Event, Outcome, Phase, Reason, Stepper, World};
use shoal::obstacle::Prepared;
use shoal::scenario::{preset, Scenario, Tracker};
use shoal::{Shape, Vec2};

fn run(s: Scenario) -> World {
    let mut w = World::new(s).unwrap();
    Stepper::new().run_to_end(&mut w);
    w
}

fn phases(w: &World) -> Vec<Phase> {
    w.phase_changes().map(|e| e.phase).collect()
}

fn event(w: &World, p: Phase) -> &Event {
    w.phase_changes().find(|e| e.phase == p).unwrap()
}

#[test]
fn paper_scenario_over_24_seeds() {
    use Phase::*;
    let base = preset("paper").unwrap();
    let obstacles: Vec<Prepared> = base.obstacles.iter().map(Prepared::new).collect();
    let x = Vec2::new(1.0, 0.0);
    // The obstacle area along the goal direction (+x): from its leftmost to its rightmost point.
    let area_start = obstacles
        .iter()
        .map(|o| -o.support(-x))
        .fold(f64::INFINITY, f64::min);
    let area_end = obstacles
        .iter()
        .map(|o| o.support(x))
        .fold(f64::NEG_INFINITY, f64::max);
    let eps = base.params.eps();
    for seed in 1..=24 {
        let mut s = base.clone();
        s.seed = seed;
        let w = run(s);
        assert_eq!(
            phases(&w),
            vec![
                Forming,
                Tracking,
                Transforming,
                Line,
                Restoring,
                Tracking,
                Arrived
            ],
            "seed {seed}"
        );
        assert_eq!(w.outcome(), Outcome::Arrived, "seed {seed}");
        assert_eq!(w.collisions(), 0, "seed {seed}: collisions");
        assert!(w.min_clearance() >= base.params.auv_radius, "seed {seed}");
        // The rigid shape formed from random starts: every AUV within eps of its key point.
        let formed = event(&w, Tracking);
        assert!(formed.tick > 0);
        for (x, k) in formed.positions.iter().zip(&formed.key_points) {
            assert!(
                x.distance(*k) < eps,
                "seed {seed}: not formed at tick {}",
                formed.tick
            );
        }
        // The line begins, and has formed, before the gap.
        for p in [Transforming, Line] {
            let e = event(&w, p);
            assert_eq!(e.shape, Shape::Line);
            for x in &e.positions {
                assert!(
                    x.x < area_start,
                    "seed {seed}: {p:?} began at x = {} in the gap",
                    x.x
                );
            }
        }
        // Restoring begins after the obstacle area: every AUV past it.
        let r = event(&w, Restoring);
        assert_eq!(r.shape, Shape::Rigid);
        for x in &r.positions {
            assert!(
                x.x - base.params.auv_radius > area_end,
                "seed {seed}: restored at {}",
                x.x
            );
        }
        // Every final error is below eps.
        assert!(
            w.errors().iter().all(|e| *e < eps),
            "seed {seed}: {:?}",
            w.errors()
        );
    }
}

#[test]
fn the_gap_is_narrower_than_the_rigid_shape_and_wide_enough_for_the_line() {
    let s = preset("paper").unwrap();
    let w = World::new(s.clone()).unwrap();
    let obstacles: Vec<Prepared> = s.obstacles.iter().map(Prepared::new).collect();
    // Free width at the gap's narrowest point, x = 50.
    let mut lo = 30.0;
    while obstacles
        .iter()
        .all(|o| o.distance(Vec2::new(50.0, lo)) > 0.0)
    {
        lo -= 0.001;
    }
    let mut hi = 30.0;
    while obstacles
        .iter()
        .all(|o| o.distance(Vec2::new(50.0, hi)) > 0.0)
    {
        hi += 0.001;
    }
    let gap = hi - lo;
    let mut rigid = Vec::new();
    Shape::Rigid.offsets_into(4, s.params.spacing, &mut rigid);
    let rigid_width = shoal::formation::width(&rigid) + 2.0 * s.params.auv_radius;
    assert!(
        gap < rigid_width,
        "gap {gap} m must be narrower than the rigid shape {rigid_width} m"
    );
    assert!(
        gap > 2.0 * s.params.auv_radius + 2.0,
        "gap {gap} m must leave room for the line"
    );
    assert!(w.corridor_width() > 0.0);
}

#[test]
fn som_fails_on_the_rigid_shape_where_pso_converges() {
    let s = preset("som-failure").unwrap();
    let eps = s.params.eps();
    let som = run(s.clone());
    let worst = som.errors().iter().copied().fold(0.0, f64::max);
    assert!(
        worst > 10.0 * eps,
        "SOM should leave an AUV far off: {:?}",
        som.errors()
    );
    // The paper's Fig. 4: three errors converge, one does not.
    assert_eq!(
        som.errors().iter().filter(|e| **e < eps).count(),
        3,
        "{:?}",
        som.errors()
    );
    assert_eq!(som.outcome(), Outcome::Timeout);
    assert!(som.sample().unmatched >= 1);

    let mut pso = s.clone();
    pso.tracker = Tracker::Pso;
    let pso = run(pso);
    // At the goal, converged. (The paper's pure method keeps no separation: from these random
    // starts two hulls touch while forming, and the run says so, `arrived_unsafe`.)
    assert_eq!(pso.phase(), Phase::Arrived);
    assert!(pso.errors().iter().all(|e| *e < eps), "{:?}", pso.errors());

    let mut fixed = s;
    fixed.tracker = Tracker::SomExclusive;
    let fixed = run(fixed);
    assert_eq!(
        fixed.phase(),
        Phase::Arrived,
        "exclusive winners fix SOM: {:?}",
        fixed.errors()
    );
}

#[test]
fn pso_forms_the_triangle_from_random_starts() {
    for seed in 1..=10 {
        let mut s = preset("triangle").unwrap();
        s.seed = seed;
        let eps = s.params.eps();
        let w = run(s);
        assert_eq!(w.outcome(), Outcome::Arrived, "seed {seed}");
        let formed = event(&w, Phase::Tracking);
        for (x, k) in formed.positions.iter().zip(&formed.key_points) {
            assert!(x.distance(*k) < eps);
        }
        assert!(w.errors().iter().all(|e| *e < eps));
    }
}

#[test]
fn local_minimum_stalls_with_a_reason_and_escape_gets_out() {
    let s = preset("local-minimum").unwrap();
    let stuck = run(s.clone());
    assert_eq!(stuck.outcome(), Outcome::Stalled);
    let last = stuck.phase_changes().last().unwrap();
    let Reason::Stalled {
        stall,
        escape_on,
        tried,
    } = &last.reason
    else {
        panic!("{}", last.why());
    };
    // The numbers it stalled on: the goal distance did not fall by stall_progress over the window.
    let p = stuck.params();
    assert!(!escape_on && *tried == 0, "{}", last.why());
    assert_eq!(stall.window, p.stall_window);
    assert!(stall.goal_distance > stall.before - p.stall_progress);
    assert!(stall.goal_distance > p.goal_tolerance);
    assert_eq!(stall.goal_distance, stall.at.distance(stuck.goal()));
    assert_eq!(stall.at, stuck.leader_key());
    assert_eq!(stuck.collisions(), 0);

    let mut s = s;
    s.params.escape = true;
    let out = run(s);
    assert_eq!(
        out.outcome(),
        Outcome::Arrived,
        "{:?}",
        out.events().iter().map(|e| e.why()).collect::<Vec<_>>()
    );
    let escape = out
        .events()
        .iter()
        .find_map(|e| match e.reason {
            Reason::Escape {
                escape,
                of,
                sub_goal,
                ..
            } => Some((e.change, escape, of, sub_goal)),
            _ => None,
        })
        .expect("an escape note");
    assert!(!escape.0 && escape.1 == 1 && escape.2 == out.params().max_escapes);
    assert!(out
        .obstacles()
        .iter()
        .all(|o| o.body().distance(escape.3) > out.params().auv_radius));
    assert_eq!(out.collisions(), 0);
}

#[test]
fn goal_near_an_obstacle_needs_goal_aware_repulsion() {
    let s = preset("gnron").unwrap();
    let classic = run(s.clone());
    assert_eq!(classic.outcome(), Outcome::Stalled);
    let mut s = s;
    s.params.ge_cui = true;
    let ge = run(s);
    assert_eq!(ge.outcome(), Outcome::Arrived);
    assert_eq!(ge.collisions(), 0);
}

#[test]
fn slalom_collapses_and_restores_more_than_once() {
    let w = run(preset("slalom").unwrap());
    assert_eq!(w.outcome(), Outcome::Arrived);
    assert_eq!(w.collisions(), 0);
    let lines = phases(&w).iter().filter(|p| **p == Phase::Line).count();
    let restores = phases(&w)
        .iter()
        .filter(|p| **p == Phase::Restoring)
        .count();
    assert!(lines >= 2 && restores >= 2, "{:?}", phases(&w));
}

#[test]
fn options_keep_the_story_intact() {
    type Edit = (&'static str, fn(&mut Scenario));
    let edits: [Edit; 6] = [
        ("smooth morph", |s| s.params.morph_ticks = 40),
        ("optimal assignment", |s| {
            s.params.assignment = shoal::params::Assignment::Optimal
        }),
        ("trail", |s| s.params.trail = true),
        ("vortex", |s| s.params.vortex = true),
        ("Clerc-Kennedy", |s| {
            s.params.w = 0.7298;
            s.params.c1 = 1.49618;
            s.params.c2 = 1.49618;
        }),
        ("decreasing inertia", |s| {
            s.params.w = 0.9;
            s.params.w_final = Some(0.4);
        }),
    ];
    for (name, edit) in edits {
        for seed in 1..=4 {
            let mut s = preset("paper").unwrap();
            s.seed = seed;
            edit(&mut s);
            let w = run(s);
            assert_eq!(w.outcome(), Outcome::Arrived, "{name}, seed {seed}");
            assert_eq!(w.collisions(), 0, "{name}, seed {seed}");
            assert!(phases(&w).contains(&Phase::Line), "{name}, seed {seed}");
        }
    }
}

#[test]
fn width_aware_switch_keeps_the_shape_through_a_wide_corridor() {
    let mut s = preset("paper").unwrap();
    s.params.width_aware = true;
    let narrow = run(s.clone());
    let e = event(&narrow, Phase::Transforming);
    let Reason::Collapse {
        corridor: Some(c),
        distance,
        q_star,
        ..
    } = e.reason
    else {
        panic!("{}", e.why());
    };
    // The rigid shape is 7.4 m wide with its hulls; the corridor ahead is narrower than that plus
    // the margin.
    assert!((c.formation - 7.4).abs() < 0.05, "{}", e.why());
    assert_eq!(c.margin, narrow.params().width_margin);
    assert!(
        c.too_narrow() && c.width < c.formation + c.margin,
        "{}",
        e.why()
    );
    assert!(distance <= q_star);
    // Open the gap to 16 m: wider than the rigid shape plus margins, so no line is needed.
    if let shoal::Obstacle::Ellipse { center, .. } = &mut s.obstacles[0] {
        center.y += 5.5;
    }
    if let shoal::Obstacle::Rectangle { center, .. } = &mut s.obstacles[1] {
        center.y -= 5.5;
    }
    let wide = run(s);
    assert_eq!(wide.outcome(), Outcome::Arrived);
    assert!(!phases(&wide).contains(&Phase::Line), "{:?}", phases(&wide));
    assert_eq!(wide.collisions(), 0);
}

#[test]
fn every_shape_forms_for_many_sizes() {
    for name in shoal::formation::SHAPE_NAMES {
        for n in [1usize, 2, 3, 4, 7, 12, 20] {
            let mut s = preset("triangle").unwrap();
            s.shape = Shape::from_name(name).unwrap();
            s.agents = n;
            s.start.area_half = Vec2::new(10.0, 10.0);
            s.goal = s.start.leader;
            s.params.max_ticks = 3000;
            let w = run(s);
            assert_eq!(
                w.outcome(),
                Outcome::Arrived,
                "{name} with {n} AUVs: {:?}",
                w.errors()
            );
        }
    }
}

#[test]
fn the_shape_comes_back_before_arrival_for_long_formations() {
    use Phase::*;
    // Formations longer (in line) than the way from the gap to the goal: the tail clears the
    // obstacles only after the leader has reached the goal.
    for (shape, n) in [
        ("wedge", 12),
        ("rigid", 12),
        ("diamond", 16),
        ("square", 9),
        ("ring", 10),
    ] {
        let mut s = preset("paper").unwrap();
        s.shape = Shape::from_name(shape).unwrap();
        s.agents = n;
        let w = run(s);
        let p = phases(&w);
        assert_eq!(w.outcome(), Outcome::Arrived, "{shape} × {n}: {p:?}");
        assert_eq!(
            &p[p.len() - 3..],
            [Restoring, Tracking, Arrived],
            "{shape} × {n}: {p:?}"
        );
        assert_eq!(
            w.shape_now(),
            w.shape(),
            "{shape} × {n} arrived in another shape"
        );
        assert!(
            w.errors().iter().all(|e| *e < w.params().eps()),
            "{shape} × {n}"
        );
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "{shape} × {n}");
    }
}

#[test]
fn a_goal_inside_the_influence_restores_the_shape_at_the_goal() {
    let mut s = preset("gnron").unwrap();
    s.params.ge_cui = true;
    let w = run(s);
    assert_eq!(w.outcome(), Outcome::Arrived);
    let restore = event(&w, Phase::Restoring);
    assert!(
        matches!(restore.reason, Reason::RestoreAtGoal { .. }),
        "{}",
        restore.why()
    );
    assert_eq!(w.shape_now(), w.shape());
}
