//! Worlds nobody tuned (`shoal::worlds`): random gaps and fields of every obstacle kind, 2–32 AUVs in
//! every shape, the engine's default guidance. Every run is safe (no obstacle collision, no two hulls
//! overlapping) and ends with its reason; nearly all arrive. And a world made impossible by an edit
//! ends `unreachable`, naming the gap, until an edit opens it again.

use shoal::mission::{Outcome, Phase, Reason, Stepper, World};
use shoal::trials::run_many;
use shoal::{Obstacle, Vec2};

#[test]
fn random_worlds_are_safe_end_with_a_reason_and_nearly_all_arrive() {
    // Seeds apart from those the defaults were tuned on (1–500, docs/GUIDE.md).
    let (first, count) = (10_001, 500);
    let trials = run_many(
        first,
        count,
        2,
        |_| {},
        |seed| Ok(shoal::worlds::random_world(seed)),
    )
    .unwrap();
    let mut arrived = 0;
    for t in &trials {
        let s = shoal::worlds::random_world(t.seed);
        assert_eq!(t.collisions, 0, "world {}: obstacle collisions", t.seed);
        assert_eq!(t.auv_contacts, 0, "world {}: hulls overlapped", t.seed);
        assert!(
            t.min_separation >= 2.0 * s.params.auv_radius,
            "world {}",
            t.seed
        );
        let want = match t.outcome {
            Outcome::Arrived => "arrived",
            Outcome::ArrivedUnsafe => "arrived_unsafe",
            Outcome::Stalled if t.reason == "left_behind" => "left_behind",
            Outcome::Stalled => "stalled",
            Outcome::Unreachable => "unreachable",
            Outcome::Timeout => "timeout",
            Outcome::Running => panic!("world {} still running", t.seed),
        };
        assert_eq!(
            t.reason, want,
            "world {}: ended {:?} by {}",
            t.seed, t.outcome, t.reason
        );
        arrived += usize::from(t.outcome == Outcome::Arrived);
    }
    // Measured: all 500 of these (and of worlds 1–500); of worlds 20,001–22,000 and 30,001–32,000,
    // 3,991 arrive and 9 end `stalled` with an AUV left behind at the goal, named. None times out.
    assert!(
        trials.iter().all(|t| t.outcome != Outcome::Timeout),
        "timeouts: {:?}",
        trials
            .iter()
            .filter(|t| t.outcome == Outcome::Timeout)
            .map(|t| t.seed)
            .collect::<Vec<_>>()
    );
    assert!(
        arrived * 100 >= 99 * trials.len(),
        "{arrived} of {} arrived",
        trials.len()
    );
}

fn wall(x: f64) -> Obstacle {
    Obstacle::Rectangle {
        center: Vec2::new(x, 30.0),
        size: Vec2::new(2.0, 120.0),
        angle: 0.0,
    }
}

#[test]
fn a_wall_across_the_world_makes_it_unreachable_until_it_goes() {
    let mut s = shoal::preset("paper").unwrap();
    s.params = shoal::Params::default();
    let mut w = World::new(s).unwrap();
    let mut st = Stepper::new();
    while w.tick() < 150 {
        st.step(&mut w);
    }
    let j = w.add_obstacle(wall(70.0)).unwrap();
    st.run_to_end(&mut w);
    assert_eq!(w.outcome(), Outcome::Unreachable);
    let end = w.events().last().unwrap();
    let Reason::Unreachable {
        need,
        gap,
        obstacles,
        ..
    } = end.reason
    else {
        panic!("{}", end.why());
    };
    assert!(gap < need, "{}", end.why());
    assert!(
        obstacles.0 == j || obstacles.1 == j,
        "the wall is named: {}",
        end.why()
    );
    assert_eq!(w.collisions() + w.auv_contacts(), 0);
    // The wall goes: the run goes on and arrives.
    w.remove_obstacle(j).unwrap();
    assert_ne!(w.phase(), Phase::Unreachable);
    st.run_to_end(&mut w);
    assert_eq!(
        w.outcome(),
        Outcome::Arrived,
        "{:?}",
        w.events().last().map(|e| e.why())
    );
}

#[test]
fn a_trap_the_field_cannot_leave_is_left_by_a_route() {
    // The local-minimum preset's cup, with the engine's default guidance instead of the pure APF.
    let mut s = shoal::preset("local-minimum").unwrap();
    s.params = shoal::Params::default();
    let mut w = World::new(s).unwrap();
    Stepper::new().run_to_end(&mut w);
    assert_eq!(w.outcome(), Outcome::Arrived);
    let route = w
        .events()
        .iter()
        .find(|e| matches!(e.reason, Reason::Route { .. }));
    assert!(route.is_some(), "no route taken");
    assert_eq!(w.collisions() + w.auv_contacts(), 0);
}

#[test]
fn any_world_walled_off_is_unreachable_at_once_and_names_the_wall() {
    let mut checked = 0;
    for seed in 20_001..20_021u64 {
        let mut s = shoal::worlds::random_world(seed);
        // A wall across the whole world (as it grows for the formation), midway between start
        // and goal.
        s.grow_for_formation();
        let x = 0.5 * (s.start.leader.x + s.goal.x);
        let h = s.bounds.max.y - s.bounds.min.y;
        let wall = Obstacle::Rectangle {
            center: Vec2::new(x, 0.5 * (s.bounds.min.y + s.bounds.max.y)),
            size: Vec2::new(1.0, h + 60.0),
            angle: 0.0,
        };
        s.obstacles
            .retain(|o| shoal::obstacle::Prepared::new(o).distance(Vec2::new(x, s.goal.y)) > 0.0);
        s.obstacles.push(wall);
        let j = s.obstacles.len() - 1;
        if s.validate().is_err() {
            continue;
        }
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        assert_eq!(w.outcome(), Outcome::Unreachable, "world {seed}");
        assert!(
            w.tick() <= 1,
            "world {seed}: found out at tick {}",
            w.tick()
        );
        let Reason::Unreachable {
            obstacles,
            gap,
            need,
            ..
        } = w.events().last().unwrap().reason
        else {
            panic!("world {seed}");
        };
        assert!(
            gap < need && (obstacles.0 == j || obstacles.1 == j),
            "world {seed}: {obstacles:?}"
        );
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} worlds could be walled");
}

#[test]
fn an_auv_squeezed_into_a_pocket_gets_out_and_one_that_cannot_is_named() {
    // Worlds 133 and 386: an AUV pressed into a pocket of a concave polygon as tight as its hull
    // (they timed out before the tight plan and the corner-sight rule).
    for seed in [133, 386] {
        let t = shoal::trials::run_scenario(shoal::worlds::random_world(seed), &mut Stepper::new())
            .unwrap();
        assert_eq!(t.outcome, Outcome::Arrived, "world {seed}");
    }
    // Crowded world 6: an AUV has no way to its key point at the goal; the run stops, naming it.
    let mut w = World::new(shoal::worlds::crowded_world(6)).unwrap();
    Stepper::new().run_to_end(&mut w);
    assert_eq!(w.outcome(), Outcome::Stalled);
    let Reason::LeftBehind { auv, error, tries } = w.events().last().unwrap().reason else {
        panic!("ended by {}", w.events().last().unwrap().reason);
    };
    assert!(tries >= 3);
    assert!(
        w.tick() < u64::from(w.params().max_ticks),
        "stopped before the timeout"
    );
    let key = w.key_points()[w.slot_of()[auv]];
    assert!((key.distance(w.positions()[auv]) - error).abs() < 1e-9);
    assert!(error > 0.5 * w.params().spacing);
}

#[test]
fn a_larger_swarm_gets_a_start_box_that_holds_it() {
    use shoal::scenario::START_CELL_RADII;
    use shoal::Planar;
    let paper = shoal::preset("paper").unwrap();
    let cell = START_CELL_RADII * paper.params.auv_radius;
    for n in [1, 4, 64] {
        let mut s = paper.clone();
        s.set_agents(n);
        assert_eq!(
            s.start.area_half, paper.start.area_half,
            "{n} AUVs fit the paper's box"
        );
    }
    for n in [65, 300, 1000, 2600, 10_000, 16_384] {
        let mut s = paper.clone();
        s.set_agents(n);
        let h = s.start.area_half;
        let (lo, hi) = (s.start.area_center - h, s.start.area_center + h);
        assert!(
            lo.x >= s.bounds.min.x && lo.y >= s.bounds.min.y,
            "{n}: inside the world"
        );
        assert!(
            hi.x <= s.bounds.max.x && hi.y <= s.bounds.max.y,
            "{n}: inside the world"
        );
        assert!(
            4.0 * h.x * h.y >= n as f64 * cell * cell * (1.0 - 1e-12),
            "{n}: the box holds them"
        );
        // Grown away from the goal (the paper's lies along +x): its side towards the goal stays,
        // so no AUV starts among the obstacles ahead.
        let front = paper.start.area_center.x + paper.start.area_half.x;
        assert!(
            hi.x <= front + 1e-9,
            "{n}: the box reaches {} past {front}",
            hi.x
        );
        // The world grew to hold the box (if it had to) and the formation at the start and at the
        // goal, and kept all it had.
        let grew = s.bounds.max - s.bounds.min != paper.bounds.max - paper.bounds.min;
        assert!(grew || !(2.0 * h.x > 100.0 || 2.0 * h.y > 60.0), "{n}");
        let mut o = Vec::new();
        s.shape.offsets_into(n, s.pitch(), &mut o);
        let heading = s.initial_heading();
        for k in &o {
            for (at, turn) in [
                (s.start.leader, 0.0),
                (s.goal, 0.0),
                (s.goal, 2.0),
                (s.goal, -2.5),
            ] {
                let q = at + k.rotated_by(heading + turn);
                assert!(
                    s.bounds.shrunk(s.params.auv_radius).contains(q),
                    "{n}: {q} outside"
                );
            }
        }
        assert!(s.bounds.min.x <= paper.bounds.min.x && s.bounds.max.x >= paper.bounds.max.x);
        assert!(s.bounds.min.y <= paper.bounds.min.y && s.bounds.max.y >= paper.bounds.max.y);
        assert_eq!(s.goal, paper.goal);
        assert_eq!(s.obstacles, paper.obstacles);
        s.validate().unwrap();
        // No two hulls touch at the start, however full the box (near the limit of random packing).
        let w = World::new(s).unwrap();
        let mut x: Vec<Vec2> = w.positions().to_vec();
        x.sort_by(|a, b| a.x.total_cmp(&b.x));
        let two_r = 2.0 * w.params().auv_radius;
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                if x[j].x - x[i].x >= two_r {
                    break;
                }
                assert!(
                    x[i].distance(x[j]) > two_r,
                    "{n}: two hulls touch at the start"
                );
            }
        }
    }
    // Random worlds and sizes: the grown box is always a valid start that holds its swarm.
    for seed in 0..40 {
        let mut s = shoal::worlds::random_world(seed);
        let n = [80, 500, 3000, 12_000][seed as usize % 4];
        let before = s.start.area_half;
        s.set_agents(n);
        if s.start.area_half == before {
            continue; // it held them: the file's box, as it was
        }
        s.validate().unwrap_or_else(|e| panic!("world {seed}: {e}"));
        let h = s.start.area_half;
        let (lo, hi) = (s.start.area_center - h, s.start.area_center + h);
        let slack = Vec2::splat(1e-9);
        assert!(
            s.bounds.contains(lo + slack) && s.bounds.contains(hi - slack),
            "world {seed}: {lo} {hi} in {:?}",
            s.bounds
        );
    }
    // A point or a line of starts for two or more grows into a box that holds them; one AUV's
    // point stays.
    for (half, n) in [
        (Vec2::ZERO, 2),
        (Vec2::ZERO, 500),
        (Vec2::new(5.0, 0.0), 40),
    ] {
        let mut s = paper.clone();
        s.start.area_half = half;
        s.set_agents(n);
        let h = s.start.area_half;
        assert!(
            4.0 * h.x * h.y >= n as f64 * cell * cell * (1.0 - 1e-12),
            "{n}"
        );
    }
    let mut s = paper.clone();
    s.start.area_half = Vec2::ZERO;
    s.set_agents(1);
    assert_eq!(s.start.area_half, Vec2::ZERO);
}

/// The crowded worlds (`trials --worlds crowded`): valid and repeatable, N over every decade from 2
/// to 1,000, clutter near the goal with the goal itself clear; the small ones run safe.
#[test]
fn crowded_worlds_span_the_decades_and_clutter_the_goal() {
    use shoal::worlds::{crowded_world, CROWD_RANGE};
    // 2–9, 10–99, 100–1,000 AUVs.
    let mut decades = [0usize; 3];
    let mut most = 0;
    let (mut cluttered, mut ran) = (0, 0);
    for seed in 1..=120u64 {
        let s = crowded_world(seed);
        s.validate().unwrap();
        assert_eq!(crowded_world(seed), s, "seed {seed} is not repeatable");
        assert!((CROWD_RANGE.0..=CROWD_RANGE.1).contains(&s.agents));
        decades[match s.agents {
            ..=9 => 0,
            10..=99 => 1,
            _ => 2,
        }] += 1;
        most = most.max(s.agents);
        let near_goal = s.obstacles.iter().filter(|o| {
            let p = shoal::obstacle::Prepared::new(o);
            matches!(o, Obstacle::Circle { .. }) && p.distance(s.goal) < 4.0 * s.params.spacing
        });
        cluttered += usize::from(near_goal.count() > 0);
        for o in &s.obstacles {
            assert!(shoal::obstacle::Prepared::new(o).distance(s.goal) > 2.0 * s.params.auv_radius);
        }
        if s.agents <= 24 && ran < 10 {
            ran += 1;
            let mut w = World::new(s).unwrap();
            Stepper::new().run_to_end(&mut w);
            assert_eq!(w.collisions(), 0, "crowded world {seed}");
        }
    }
    assert!(decades.iter().all(|&d| d >= 20), "{decades:?}");
    assert!(most >= 700, "at most {most} AUVs");
    assert!(cluttered >= 60, "{cluttered} of 120 cluttered at the goal");
    assert!(ran >= 5);
}

/// A file's start box too small for its AUVs (no `set_agents`: the box as the file has it) grows as
/// `set_agents` grows it, and the start event says so: no two hulls touch at the start. Random
/// worlds, boxes, shapes and swarms; two of them run to the end without a contact.
#[test]
fn a_files_start_box_too_small_for_its_auvs_grows_and_says_so() {
    use shoal::scenario::START_CELL_RADII;
    let mut rng = shoal::rng::SimRng::new(5);
    for case in 0..30 {
        let mut s = shoal::worlds::random_world(case);
        s.agents = 20 + (rng.range(0.0, 1.0) * 600.0) as usize;
        s.shape = shoal::formation::Shape::from_name(
            shoal::formation::SHAPE_NAMES[case as usize % shoal::formation::SHAPE_NAMES.len()],
        )
        .unwrap();
        let cell = START_CELL_RADII * s.params.auv_radius;
        let side = rng.range(0.2, 0.9) * cell * (s.agents as f64).sqrt();
        s.start.area_half = match case % 5 {
            // A point, and a line, of starts.
            0 => Vec2::ZERO,
            1 => Vec2::new(side, 0.0),
            _ => Vec2::new(side, side * rng.range(0.3, 1.0)) * 0.5,
        };
        let drawn = s.start.area_half;
        let w = World::new(s).unwrap_or_else(|e| panic!("case {case}: {e}"));
        let start = &w.scenario().start;
        let h = start.area_half;
        assert!(
            h.x >= drawn.x && h.y >= drawn.y && h != drawn,
            "case {case}"
        );
        assert!(4.0 * h.x * h.y >= w.positions().len() as f64 * cell * cell * (1.0 - 1e-12));
        let Reason::Start { box_grown, .. } = w.events()[0].reason else {
            panic!("case {case}: no start event");
        };
        assert_eq!(box_grown, Some((drawn * 2.0, h * 2.0)), "case {case}");
        assert!(w.events()[0]
            .reason
            .to_string()
            .contains("the start box grew"));
        let two_r = 2.0 * w.params().auv_radius;
        let mut x: Vec<Vec2> = w.positions().to_vec();
        x.sort_by(|a, b| a.x.total_cmp(&b.x));
        for i in 0..x.len() {
            for j in (i + 1..x.len()).take_while(|&j| x[j].x - x[i].x < two_r) {
                assert!(
                    x[i].distance(x[j]) > two_r,
                    "case {case}: hulls touch at the start"
                );
            }
        }
    }
    // A grown scenario written out and read back holds its AUVs as it did: nothing grows again.
    for n in [65, 149, 777, 5000] {
        let mut s = shoal::preset("sandbox").unwrap();
        s.set_agents(n);
        let back = shoal::Scenario::from_json(&s.to_json()).unwrap();
        let w = World::new(back).unwrap();
        let Reason::Start { box_grown, .. } = w.events()[0].reason else {
            panic!("no start event");
        };
        assert_eq!(box_grown, None, "{n} AUVs");
    }
    // The paper's world with 100 AUVs of the diamond in its 12 × 12 m box, and 200 of the square
    // in a 6 × 12 m box of a 20 × 15 m world: safe arrivals.
    let mut a = shoal::preset("paper").unwrap();
    a.agents = 100;
    a.shape = shoal::formation::Shape::from_name("diamond").unwrap();
    let mut b = shoal::preset("paper").unwrap();
    b.agents = 200;
    b.shape = shoal::formation::Shape::from_name("square").unwrap();
    b.obstacles.clear();
    b.bounds.max = Vec2::new(20.0, 15.0);
    b.start.leader = Vec2::new(4.0, 7.5);
    b.start.area_center = Vec2::new(3.0, 7.5);
    b.start.area_half = Vec2::new(3.0, 6.0);
    b.goal = Vec2::new(16.0, 7.5);
    for s in [a, b] {
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        assert_eq!(w.outcome(), Outcome::Arrived, "{:?}", w.events().last());
        assert_eq!((w.collisions(), w.auv_contacts()), (0, 0));
    }
}

/// An AUV walled in at the start (given starts, one inside a closed ring of walls, its key point
/// outside): the shape cannot form, and the run ends `stalled` saying so, naming that AUV, long
/// before the tick budget, with the route's detours and without (the paper's pure method).
#[test]
fn a_shape_that_cannot_form_ends_stalled_naming_the_auv() {
    for route in [true, false] {
        let mut s = shoal::preset("sandbox").unwrap();
        s.params.route = route;
        s.agents = 4;
        let trapped = Vec2::new(4.0, 45.0);
        s.start.positions = Some(vec![
            s.start.leader,
            Vec2::new(10.0, 26.0),
            Vec2::new(10.0, 34.0),
            trapped,
        ]);
        // Four walls round the trapped AUV, closed at the corners.
        for (c, size) in [
            (Vec2::new(4.0, 48.0), Vec2::new(8.0, 1.0)),
            (Vec2::new(4.0, 42.0), Vec2::new(8.0, 1.0)),
            (Vec2::new(0.5, 45.0), Vec2::new(1.0, 7.0)),
            (Vec2::new(7.5, 45.0), Vec2::new(1.0, 7.0)),
        ] {
            s.obstacles.push(Obstacle::Rectangle {
                center: c,
                size,
                angle: 0.0,
            });
        }
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        assert_eq!(w.outcome(), Outcome::Stalled, "route {route}");
        let Reason::NotFormed { auv, error, .. } = w.events().last().unwrap().reason else {
            panic!("ended by {}", w.events().last().unwrap().reason);
        };
        assert_eq!(auv, 3, "route {route}");
        assert!(error > 1.0);
        assert!(
            w.tick() < u64::from(w.params().max_ticks) / 2,
            "at tick {}",
            w.tick()
        );
        assert_eq!(w.collisions() + w.auv_contacts(), 0);
    }
}

/// An obstacle over much of the start box: the box grows until its free water holds the AUVs, and
/// none starts touching another or the obstacle. Random covers (a rectangle over a side of the
/// box, the leader's start clear) and swarms in the sandbox.
#[test]
fn a_start_box_an_obstacle_covers_grows_until_its_free_water_holds_them() {
    let mut rng = shoal::rng::SimRng::new(8);
    let mut grew = 0;
    for case in 0..40 {
        let mut s = shoal::preset("sandbox").unwrap();
        let (c, h) = (s.start.area_center, s.start.area_half);
        // Over the box's back part, from its back edge to short of the leader's start.
        let reach = rng.range(0.3, 0.9) * (s.start.leader.x - 1.5 - (c.x - h.x));
        s.obstacles.push(Obstacle::Rectangle {
            center: Vec2::new(c.x - h.x + 0.5 * reach - 1.0, c.y),
            size: Vec2::new(reach + 2.0, rng.range(2.0, 4.0) * h.y),
            angle: 0.0,
        });
        s.agents = 10 + (rng.uniform() * 150.0) as usize;
        if s.validate().is_err() {
            continue;
        }
        let w = World::new(s).unwrap_or_else(|e| panic!("case {case}: {e}"));
        let start = w.events().iter().find_map(|e| match e.reason {
            Reason::Start { box_grown, .. } => Some(box_grown),
            _ => None,
        });
        grew += usize::from(start.expect("a start event").is_some());
        let r = w.params().auv_radius;
        let x = w.positions();
        let body = w.obstacles().last().unwrap().body();
        for (i, p) in x.iter().enumerate() {
            assert!(
                body.distance(*p) >= r,
                "case {case}: AUV {i} in the obstacle"
            );
            for q in &x[i + 1..] {
                assert!(
                    p.distance(*q) > 2.0 * r,
                    "case {case}: two hulls touch at the start"
                );
            }
        }
    }
    assert!(grew >= 20, "only {grew} boxes grew");
}

/// A wall drawn from edge to edge across a world that grows to hold its AUVs: the grown water
/// does not open a way round the wall's ends. Narrow gaps end `unreachable` at once, naming the
/// gap, whatever N; a gap the line fits is no reason to stop; the file written out and read back
/// (it keeps the world as drawn) gives the same verdict.
#[test]
fn a_wall_across_a_grown_world_still_closes_it() {
    let mut rng = shoal::rng::SimRng::new(12);
    for case in 0..24 {
        let mut s = shoal::preset("sandbox").unwrap();
        let (x, y) = (rng.range(35.0, 70.0), rng.range(15.0, 45.0));
        let gap = [0.3, 0.8, 1.2, 3.0][case % 4];
        let (h0, h1) = (y - 0.5 * gap, 60.0 - y - 0.5 * gap);
        s.obstacles = vec![
            Obstacle::Rectangle {
                center: Vec2::new(x, 0.5 * h0),
                size: Vec2::new(2.0, h0),
                angle: 0.0,
            },
            Obstacle::Rectangle {
                center: Vec2::new(x, 60.0 - 0.5 * h1),
                size: Vec2::new(2.0, h1),
                angle: 0.0,
            },
        ];
        s.set_agents(30 + (rng.uniform() * 400.0) as usize);
        assert!(s.drawn.is_some(), "case {case}: the world grew");
        let back = shoal::Scenario::from_json(&s.to_json()).unwrap();
        for s in [s, back] {
            let mut w = World::new(s).unwrap();
            let mut st = Stepper::new();
            while w.tick() < 3 && !w.phase().is_final() {
                st.step(&mut w);
            }
            let closed = gap < 2.0 * (w.params().auv_radius + w.params().route_margin);
            assert_eq!(
                w.outcome() == Outcome::Unreachable,
                closed,
                "case {case}: gap {gap} m"
            );
            if closed {
                let Reason::Unreachable { gap: named, .. } = w.events().last().unwrap().reason
                else {
                    panic!("case {case}");
                };
                assert!(
                    (named - gap).abs() < 0.3,
                    "case {case}: named {named}, drawn {gap}"
                );
            }
        }
    }
}

/// A run cut short by `max_ticks` names its unfinished AUVs, the farthest first, with their
/// distances, as the errors stand; one whose AUVs are all within eps says so.
#[test]
fn a_timeout_names_the_unfinished_auvs_and_how_far() {
    let mut rng = shoal::rng::SimRng::new(3);
    for case in 0..20 {
        let mut s = shoal::preset("sandbox").unwrap();
        s.set_agents(2 + (rng.uniform() * 60.0) as usize);
        s.params.max_ticks = 5 + (rng.uniform() * 400.0) as u32;
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        assert_eq!(w.outcome(), Outcome::Timeout, "case {case}");
        let Reason::Timeout {
            behind,
            farthest,
            eps,
            ..
        } = &w.events().last().unwrap().reason
        else {
            panic!("case {case}: {}", w.events().last().unwrap().why());
        };
        let e = w.errors();
        assert_eq!(
            *behind,
            e.iter().filter(|x| **x >= *eps).count(),
            "case {case}"
        );
        assert_eq!(farthest.len(), (*behind).min(shoal::mission::TIMEOUT_NAMES));
        for (k, &(i, d)) in farthest.iter().enumerate() {
            assert_eq!(d, e[i], "case {case}");
            assert!(
                k == 0 || d <= farthest[k - 1].1,
                "case {case}: farthest first"
            );
        }
        let why = w.events().last().unwrap().why();
        assert!(
            behind == &0 || why.contains(&format!("AUV {}", farthest[0].0)),
            "{why}"
        );
    }
}
