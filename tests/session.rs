//! The page's editing, tested natively through the core's `Session`: each edit takes effect, and
//! each refused edit returns a message naming its field and leaves the run bit-identical (the same
//! scenario, the same state, and the same trajectory to the end). A property test drives random
//! sequences of edits, good and bad, against a twin that replays only the accepted ones.

use proptest::prelude::*;
use shoal::session::{slot, Pick, Session};
use shoal::{Obstacle, Vec2};

/// A session on the paper preset, paused at `tick`, in a 600 × 400 px view.
fn paper_at(tick: u32) -> Session {
    let mut s = Session::from_preset("paper").unwrap();
    s.resize(600.0, 400.0);
    s.step(tick);
    s
}

/// Everything a refused edit must leave alone.
fn fingerprint(s: &Session) -> (String, String, Vec<u64>, Option<Pick>) {
    (
        s.scenario_compact(),
        s.hash_hex(),
        s.state().iter().map(|v| v.to_bits()).collect(),
        s.selected(),
    )
}

/// Runs a clone to the end and returns its hash.
fn finish(s: &Session) -> String {
    let mut s = s.clone();
    s.step(u32::MAX);
    s.hash_hex()
}

/// Asserts that `edit` is refused naming `field`, and that nothing changed.
fn refused(
    s: &mut Session,
    field: &str,
    edit: impl FnOnce(&mut Session) -> Result<(), shoal::Error>,
) {
    let before = fingerprint(s);
    let end = finish(s);
    let e = edit(s).expect_err("the edit should be refused");
    assert!(
        e.field.as_deref().is_some_and(|f| f.starts_with(field)),
        "{e} should name {field}"
    );
    assert_eq!(fingerprint(s), before, "{e}: the session changed");
    assert_eq!(finish(s), end, "{e}: the run changed");
}

fn px_of(s: &Session, at: Vec2) -> Vec2 {
    s.view().px(at)
}

#[test]
fn hit_test_finds_the_goal_obstacles_and_start() {
    let s = paper_at(0);
    assert_eq!(s.hit(s.world().goal()), Some(Pick::Goal));
    for j in 0..2 {
        let c = s.world().obstacle(j).unwrap().center();
        assert_eq!(s.hit(c), Some(Pick::Obstacle(j)));
    }
    assert_eq!(s.hit(s.scenario().start.leader), Some(Pick::Start));
    assert_eq!(s.hit(Vec2::new(50.0, 55.0)), None);
}

#[test]
fn dragging_an_obstacle_moves_it_by_the_pointer_in_metres() {
    let mut s = paper_at(100);
    let c = s.world().obstacle(1).unwrap().center();
    let from = px_of(&s, c);
    assert_eq!(s.pointer_down(from), "obstacle 1 (rectangle)");
    for k in 1..=10 {
        s.pointer_move(from + Vec2::new(3.0 * k as f64, -2.0 * k as f64))
            .unwrap();
    }
    s.pointer_up();
    let scale = s.view().scale;
    let moved = s.world().obstacle(1).unwrap().center() - c;
    assert!((moved.x - 30.0 / scale).abs() < 1e-9 && (moved.y - 20.0 / scale).abs() < 1e-9);
    // Written back into the scenario a reset returns to, and the field caches invalidated.
    assert_eq!(s.scenario().obstacles[1].center(), c + moved);
    let v = s.field_version();
    s.reset().unwrap();
    assert_eq!(s.world().obstacle(1).unwrap().center(), c + moved);
    assert!(s.field_version() > v);
}

#[test]
fn dragging_the_goal_and_the_start() {
    let mut s = paper_at(50);
    let g = s.world().goal();
    s.pointer_down(px_of(&s, g));
    s.pointer_move(px_of(&s, g) + Vec2::new(0.0, -12.0))
        .unwrap();
    s.pointer_up();
    assert!(s.world().goal().y > g.y);
    assert_eq!(s.world().tick(), 50, "moving the goal keeps the run going");
    let start = s.scenario().start.leader;
    s.pointer_down(px_of(&s, start));
    s.pointer_move(px_of(&s, start) + Vec2::new(0.0, 12.0))
        .unwrap();
    assert!(s.scenario().start.leader.y < start.y);
    assert_eq!(s.world().tick(), 0, "moving the start restarts");
    assert_eq!(s.selected(), Some(Pick::Start), "and keeps it selected");
}

#[test]
fn the_keyboard_selects_moves_resizes_rotates_and_deletes() {
    let mut s = paper_at(10);
    assert_eq!(s.select_next(), "obstacle 0 (ellipse)");
    let o = s.world().obstacle(0).unwrap().clone();
    s.key("ArrowUp", true).unwrap();
    assert_eq!(
        s.world().obstacle(0).unwrap(),
        &o.translated(Vec2::new(0.0, 5.0))
    );
    s.key("ArrowLeft", false).unwrap();
    s.key("+", false).unwrap();
    s.key("r", false).unwrap();
    let want = o
        .translated(Vec2::new(0.0, 5.0))
        .translated(Vec2::new(-0.5, 0.0))
        .scaled(1.1)
        .rotated(10f64.to_radians());
    assert_eq!(s.world().obstacle(0).unwrap(), &want);
    s.key("Delete", false).unwrap();
    assert_eq!(s.world().obstacles().len(), 1);
    assert_eq!(s.scenario().obstacles.len(), 1);
    assert_eq!(s.selected(), None);
    // Tab goes round: the remaining obstacle, the goal, the start, and back.
    let names: Vec<String> = (0..4).map(|_| s.select_next()).collect();
    assert_eq!(
        names,
        [
            "obstacle 0 (rectangle)",
            "goal",
            "start",
            "obstacle 0 (rectangle)"
        ]
    );
    // Keys with nothing selected, or keys that mean nothing, change nothing.
    let before = fingerprint(&s);
    s.key("x", false).unwrap();
    assert_eq!(fingerprint(&s), before);
}

#[test]
fn every_obstacle_kind_can_be_added() {
    let mut s = paper_at(0);
    for (k, kind) in Obstacle::KINDS.iter().enumerate() {
        let said = s.add_obstacle(kind).unwrap();
        assert_eq!(said, format!("obstacle {} ({kind})", 2 + k));
        assert_eq!(s.world().obstacle(2 + k).unwrap().kind(), *kind);
    }
    assert_eq!(s.scenario().obstacles.len(), 6);
}

#[test]
fn key_points_placed_by_clicks_make_a_custom_shape() {
    let mut s = paper_at(0);
    s.start_placing();
    let pts = [
        Vec2::new(20.0, 30.0),
        Vec2::new(16.0, 33.0),
        Vec2::new(16.0, 27.0),
    ];
    for p in pts {
        s.pointer_down(px_of(&s, p));
    }
    assert_eq!(s.placed().unwrap().len(), 3);
    s.finish_placing().unwrap();
    assert_eq!(s.world().agents(), 3);
    let shoal::Shape::Custom(offsets) = &s.scenario().shape else {
        panic!("not custom");
    };
    for (o, p) in offsets.iter().zip(pts) {
        // The paper's start heads along +x, so offsets are the clicks relative to the first.
        assert!((*o - (p - pts[0])).length() < 1e-9, "{o:?}");
    }
    assert!(s.placed().is_none());
}

#[test]
fn restarting_edits_take_effect() {
    let mut s = paper_at(30);
    s.set_seed("18446744073709551615").unwrap();
    assert_eq!(s.scenario().seed, u64::MAX);
    s.set_shape("wedge").unwrap();
    s.set_tracker("som-exclusive").unwrap();
    s.set_agents("9").unwrap();
    assert_eq!(s.world().agents(), 9);
    assert_eq!(s.world().shape().name(), "wedge");
    assert_eq!(s.world().tracker().name(), "som-exclusive");
    s.set_custom_shape("[[0,0],[-4,3],[-4,-3]]").unwrap();
    assert_eq!(s.world().shape().name(), "custom");
    assert_eq!(s.world().tick(), 0);
    // Export and import: the same scenario, the same run.
    let text = s.scenario_json();
    let mut t = Session::from_preset("triangle").unwrap();
    t.load_json(&text).unwrap();
    assert_eq!(t.scenario(), s.scenario());
    assert_eq!(finish(&t), finish(&s));
}

#[test]
fn a_parameter_set_by_name_is_live_and_kept_for_reset() {
    let mut s = paper_at(200);
    s.set_param("influence_distance", "9.5").unwrap();
    assert_eq!(s.world().params().influence_distance, 9.5);
    assert_eq!(s.state()[slot::Q_STAR], 9.5);
    assert_eq!(s.world().tick(), 200);
    s.set_param("vortex", "true").unwrap();
    s.set_param("assignment", "optimal").unwrap();
    s.reset().unwrap();
    assert!(s.world().params().vortex && s.world().params().influence_distance == 9.5);
    s.paper_params().unwrap();
    assert_eq!(*s.world().params(), shoal::Params::default().pure());
}

#[test]
fn refused_edits_name_their_field_and_change_nothing() {
    let mut s = paper_at(120);
    // An obstacle dragged onto an AUV.
    let auv = s.world().positions()[2];
    let c = s.world().obstacle(0).unwrap().center();
    s.pointer_down(px_of(&s, c));
    refused(&mut s, "obstacles[0]", |s| {
        s.pointer_move(px_of(s, c) + (px_of(s, auv) - px_of(s, c)))
    });
    s.pointer_up();
    // The goal dragged into an obstacle.
    let g = s.world().goal();
    s.pointer_down(px_of(&s, g));
    let inside = s.world().obstacle(1).unwrap().center();
    refused(&mut s, "obstacles[1]", |s| {
        s.pointer_move(px_of(s, g) + (px_of(s, inside) - px_of(s, g)))
    });
    s.pointer_up();
    refused(&mut s, "params.v_max", |s| s.set_param("v_max", "0.05"));
    refused(&mut s, "params.w", |s| s.set_param("w", "abc"));
    refused(&mut s, "params.nope", |s| s.set_param("nope", "1"));
    refused(&mut s, "seed", |s| s.set_seed("-1"));
    refused(&mut s, "seed", |s| s.set_seed("abc"));
    refused(&mut s, "agents", |s| s.set_agents("0"));
    refused(&mut s, "agents", |s| s.set_agents("16385"));
    refused(&mut s, "shape", |s| s.set_shape("blob"));
    refused(&mut s, "shape.custom", |s| {
        s.set_custom_shape("[[0,0],[1]]")
    });
    refused(&mut s, "tracker", |s| s.set_tracker("ga"));
    refused(&mut s, "obstacle", |s| s.add_obstacle("star").map(|_| ()));
    refused(&mut s, "overlay", |s| s.set_overlay("glow", true));
    let mut bad = s.scenario().clone();
    bad.params.v_max = 0.01;
    refused(&mut s, "params.v_max", |s| s.load_json(&bad.to_json()));
    refused(&mut s, "preset", |s| s.load_preset("nope"));
    s.start_placing();
    refused(&mut s, "shape.custom", |s| {
        let r = s.finish_placing();
        // Placing ends either way; nothing else changed.
        assert!(s.placed().is_none());
        r
    });
}

/// One thing a user may do, good or bad.
#[derive(Clone, Debug)]
enum Op {
    Step(u32),
    Drag(usize, f64, f64),
    DragGoal(f64, f64),
    Key(usize, &'static str, bool),
    Add(&'static str),
    Param(&'static str, String),
    Seed(String),
}

fn op() -> impl Strategy<Value = Op> {
    let keys = prop::sample::select(vec![
        "ArrowLeft",
        "ArrowRight",
        "ArrowUp",
        "ArrowDown",
        "+",
        "-",
        "r",
        "R",
        "Delete",
        "x",
    ]);
    let kinds = prop::sample::select(vec!["circle", "ellipse", "rectangle", "polygon", "blob"]);
    let names = prop::sample::select(vec![
        "w",
        "c1",
        "eta",
        "influence_distance",
        "v_max",
        "spacing",
        "vortex",
        "nope",
    ]);
    let values = prop::sample::select(vec![
        "0.3", "0.7", "1.2", "9", "-1", "abc", "true", "", "1e309",
    ]);
    prop_oneof![
        (1u32..200).prop_map(Op::Step),
        (0usize..6, -60.0..60.0f64, -60.0..60.0f64).prop_map(|(j, x, y)| Op::Drag(j, x, y)),
        (-80.0..80.0f64, -80.0..80.0f64).prop_map(|(x, y)| Op::DragGoal(x, y)),
        (0usize..4, keys, any::<bool>()).prop_map(|(j, k, big)| Op::Key(j, k, big)),
        kinds.prop_map(Op::Add),
        (names, values).prop_map(|(n, v)| Op::Param(n, v.to_string())),
        prop_oneof![
            Just("7".to_string()),
            Just("x".to_string()),
            Just("3".to_string())
        ]
        .prop_map(Op::Seed),
    ]
}

/// Applies `op`; `Ok(true)` when it was an edit that could be refused and was accepted.
fn apply(s: &mut Session, op: &Op) -> Result<(), shoal::Error> {
    match op {
        Op::Step(n) => {
            s.step(*n);
            Ok(())
        }
        Op::Drag(j, dx, dy) => {
            let Some(c) = s.obstacle_center_px(*j) else {
                return Ok(());
            };
            // The same selection in both twins first: a selected obstacle's handles are hit
            // before anything under them.
            while s.selected() != Some(Pick::Obstacle(*j)) {
                s.select_next();
            }
            s.pointer_down(c);
            let r = s.pointer_move(c + Vec2::new(*dx, *dy));
            s.pointer_up();
            r
        }
        Op::DragGoal(dx, dy) => {
            let g = s.view().px(s.world().goal());
            while s.selected() != Some(Pick::Goal) {
                s.select_next();
            }
            s.pointer_down(g);
            let r = s.pointer_move(g + Vec2::new(*dx, *dy));
            s.pointer_up();
            r
        }
        Op::Key(j, k, big) => {
            // Keys on obstacle j only (a refused drag leaves its obstacle selected in `s` and not
            // in the twin, which skipped it: keys on "whatever is selected" would differ).
            if s.world().obstacles().len() <= *j {
                return Ok(());
            }
            while s.selected() != Some(Pick::Obstacle(*j)) {
                s.select_next();
            }
            s.key(k, *big)
        }
        Op::Add(kind) => s.add_obstacle(kind).map(|_| ()),
        Op::Param(n, v) => s.set_param(n, v),
        Op::Seed(t) => s.set_seed(t),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn refused_edits_have_no_effect_in_any_sequence(ops in proptest::collection::vec(op(), 1..24)) {
        let mut s = paper_at(0);
        let mut twin = paper_at(0);
        for op in &ops {
            let before = fingerprint(&s);
            match apply(&mut s, op) {
                Ok(()) => {
                    // The twin does the same; a pointer op's selection may differ, nothing else.
                    prop_assert!(apply(&mut twin, op).is_ok());
                }
                Err(e) => {
                    prop_assert!(e.field.is_some(), "{} names no field", e);
                    prop_assert_eq!(&fingerprint(&s).0, &before.0, "{}", e);
                    prop_assert_eq!(&fingerprint(&s).1, &before.1, "{}", e);
                    prop_assert_eq!(&fingerprint(&s).2, &before.2, "{}", e);
                }
            }
            prop_assert!(s.state().iter().all(|v| v.is_finite()));
        }
        prop_assert_eq!(s.scenario_compact(), twin.scenario_compact());
        prop_assert_eq!(finish(&s), finish(&twin));
    }
}
