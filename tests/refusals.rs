//! Trust nothing: scenario files from strangers. Every refusal names its field and what it must be,
//! type errors included; numbers in messages print short; a value at a documented bound passes; a
//! start inside an obstacle, a start box with no room and points outside the world are refused by
//! name. And a fuzzer over thousands of mutated files: no panic, no NaN, every refusal naming a field.

use serde_json::{json, Value};
use shoal::mission::{Stepper, World};
use shoal::params::{Kind, TABLE};
use shoal::rng::SimRng;
use shoal::{Error, Scenario};

fn paper() -> Value {
    serde_json::from_str(&shoal::preset("paper").unwrap().to_json()).unwrap()
}

fn refuse(v: &Value) -> Error {
    Scenario::from_json(&v.to_string()).expect_err("refused")
}

#[test]
fn a_wrong_type_names_the_field_its_range_and_what_it_got() {
    let mut v = paper();
    v["params"]["w"] = json!("0.5");
    let e = refuse(&v);
    assert_eq!(e.field.as_deref(), Some("params.w"));
    assert!(
        e.message
            .starts_with("must be a number in [0, 1.2], got the string \"0.5\" (line "),
        "{e}"
    );
    assert_eq!(
        e.message.matches("line").count(),
        1,
        "the position once: {e}"
    );
    let cases = [
        (
            "/params/route",
            json!(1),
            "params.route",
            "must be true or false, got 1",
        ),
        (
            "/params/max_ticks",
            json!(-3),
            "params.max_ticks",
            "must be a whole number in [1, 100000000], got -3",
        ),
        (
            "/params/assignment",
            json!(null),
            "params.assignment",
            "must be one of fixed, optimal",
        ),
        (
            "/agents",
            json!(4.5),
            "agents",
            "must be a whole number in [1, 16384], got 4.5",
        ),
        ("/seed", json!("7"), "seed", "got the string \"7\""),
        ("/goal", json!([1.0]), "goal", ""),
        (
            "/goal/0",
            json!([]),
            "goal[0]",
            "must be a number, got a list",
        ),
        (
            // An obstacle is read flat (`tagged.rs`): the path reaches its member.
            "/obstacles/0/semi_axes",
            json!({}),
            "obstacles[0].semi_axes",
            "must be a point [x, y] of two numbers, got an object",
        ),
        (
            "/tracker",
            json!("psox"),
            "tracker",
            "unknown variant `psox`",
        ),
    ];
    for (at, bad, field, says) in cases {
        let mut v = paper();
        *v.pointer_mut(at).unwrap() = bad;
        let e = refuse(&v);
        assert_eq!(e.field.as_deref(), Some(field), "{at}: {e}");
        assert!(e.message.contains(says), "{at}: {e}");
    }
}

#[test]
fn a_file_cut_short_says_it_is_not_json_where() {
    let e = Scenario::from_json("{\"version\": 1,").unwrap_err();
    assert_eq!(e.field, None);
    assert!(
        e.message.starts_with("scenario JSON: EOF while parsing"),
        "{e}"
    );
    assert!(e.message.contains("(line 1, column 14)"), "{e}");
}

#[test]
fn out_of_range_numbers_print_short_and_a_documented_bound_is_accepted() {
    let text = paper().to_string().replace("\"w\":0.5", "\"w\":1e309");
    let e = Scenario::from_json(&text).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("params.w"));
    assert!(e.message.contains("too large"), "{e}");
    let p = shoal::Params::default();
    let e = p.set("w", "1e300").unwrap_err().to_string();
    assert!(e.ends_with("got 1e300"), "{e}");
    let e = p.set("w", "1e309").unwrap_err().to_string();
    assert!(e.contains("params.w") && e.contains("[0, 1.2]"), "{e}");
    // v_max ≥ 1.5 × step_len: exactly 0.15 at step_len 0.1 (which computes as 0.15000000000000002).
    assert!(p.set("v_max", "0.15").is_ok());
    let e = p.set("v_max", "0.149").unwrap_err().to_string();
    assert!(e.contains("= 0.15 m/tick"), "{e}");
    // Every message of a refused field at a huge value is short.
    for i in TABLE {
        if let Kind::Real { .. } = i.kind {
            let e = p.set(i.name, "-1e300").unwrap_err().to_string();
            assert!(!has_long_number(&e), "{e}");
        }
    }
}

fn has_long_number(text: &str) -> bool {
    let mut run = 0;
    for c in text.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        if run > 24 {
            return true;
        }
    }
    false
}

#[test]
fn starts_and_goals_inside_obstacles_or_outside_the_world_are_refused_by_name() {
    // An explicit start inside the ellipse.
    let mut v = paper();
    v["start"]["positions"] = json!([[14.0, 30.0], [50.0, 38.5], [10.0, 30.0], [10.0, 26.0]]);
    let e = refuse(&v);
    assert_eq!(e.field.as_deref(), Some("obstacles[0]"), "{e}");
    assert!(e.message.contains("start.positions[1]"), "{e}");
    // A start box wholly inside the rectangle (the leader's start elsewhere).
    let mut v = paper();
    v["start"]["area_center"] = json!([50.0, 22.5]);
    v["start"]["area_half"] = json!([3.0, 2.0]);
    let e = refuse(&v);
    assert_eq!(e.field.as_deref(), Some("start.area_center"), "{e}");
    assert!(e.message.contains("obstacles[1] covers its centre"), "{e}");
    // Half in it is room enough.
    v["start"]["area_center"] = json!([50.0, 15.0]);
    v["start"]["area_half"] = json!([3.0, 4.0]);
    assert!(Scenario::from_json(&v.to_string()).is_ok());
    // Points outside the world.
    for (at, field) in [("/goal", "goal"), ("/start/leader", "start.leader")] {
        let mut v = paper();
        *v.pointer_mut(at).unwrap() = json!([120.0, 30.0]);
        let e = refuse(&v);
        assert_eq!(e.field.as_deref(), Some(field), "{e}");
        assert!(e.message.contains("outside the world"), "{e}");
    }
    // Obstacles may reach past the world.
    let mut v = paper();
    v["obstacles"][0]["center"] = json!([99.0, 59.0]);
    assert!(Scenario::from_json(&v.to_string()).is_ok());
}

#[path = "common/fuzz.rs"]
mod fuzz;
use fuzz::{mutate, pick};

#[test]
fn fuzzed_scenario_files_never_panic_never_give_nan_and_every_refusal_names_a_field() {
    let mut bases: Vec<Value> = shoal::scenario::PRESETS
        .iter()
        .map(|(name, _)| serde_json::from_str(&shoal::preset(name).unwrap().to_json()).unwrap())
        .collect();
    for seed in 1..=4 {
        bases.push(serde_json::from_str(&shoal::worlds::random_world(seed).to_json()).unwrap());
    }
    let (mut refused, mut ran) = (0, 0);
    let mut st = Stepper::new();
    for case in 0..3000u64 {
        let mut rng = SimRng::new(case);
        let base = pick(&mut rng, &bases).clone();
        let (text, what) = mutate(&base, &mut rng);
        let outcome = Scenario::from_json(&text).and_then(World::new);
        match outcome {
            Err(e) => {
                refused += 1;
                assert!(
                    e.field.is_some(),
                    "case {case} ({what}): the refusal names no field: {e}"
                );
                assert!(!e.message.is_empty());
                assert!(!has_long_number(&e.message), "case {case} ({what}): {e}");
            }
            Ok(mut w) => {
                ran += 1;
                // Enough ticks to leave the start; none for the largest swarms, built only (a tick
                // of 16,384 AUVs under SOM takes up to a second: the work budget's concern).
                let ticks = if w.positions().len() > 256 { 0 } else { 150 };
                for _ in 0..ticks {
                    st.step(&mut w);
                }
                assert!(
                    w.positions().iter().all(|p| p.is_finite())
                        && w.errors().iter().all(|e| e.is_finite()),
                    "case {case} ({what}): not finite"
                );
            }
        }
    }
    eprintln!("fuzz: refused {refused}, ran {ran}");
    // Both sides were exercised (measured: 2,147 refused, 853 ran).
    assert!(refused > 500 && ran > 500, "refused {refused}, ran {ran}");
}

/// Explicit starts whose hulls overlap (coincident ones included) are refused, naming a pair that
/// does; starts 2·r_auv apart or more pass. Random sets of 2 to 3,000 starts on a grid, one pair
/// pulled together.
#[test]
fn overlapping_explicit_starts_are_refused_naming_the_pair() {
    let mut rng = SimRng::new(77);
    for case in 0..40 {
        let n = 2 + (rng.uniform() * rng.uniform() * 3000.0) as usize;
        let cols = (n as f64).sqrt().ceil() as usize;
        // 1.2 m apart in a square grid about the paper's start: room for hulls of 0.5 m.
        let mut ps: Vec<[f64; 2]> = (0..n)
            .map(|i| [2.0 + (i % cols) as f64 * 1.2, 2.0 + (i / cols) as f64 * 1.2])
            .collect();
        let mut v = paper();
        v["obstacles"] = json!([]);
        v["agents"] = json!(n);
        v["bounds"]["max"] = json!([
            100.0f64.max(4.0 + cols as f64 * 1.2),
            100.0f64.max(4.0 + cols as f64 * 1.2)
        ]);
        v["start"]["leader"] = json!(ps[0]);
        v["start"]["positions"] = json!(ps);
        if let Err(e) = Scenario::from_json(&v.to_string()) {
            panic!("case {case} ({n} apart): {e}");
        }
        let (a, b) = (
            (rng.uniform() * n as f64) as usize % n,
            (rng.uniform() * n as f64) as usize % n,
        );
        if a == b {
            continue;
        }
        let gap = [0.0, 0.3, 0.99][case % 3];
        ps[b] = [ps[a][0] + gap, ps[a][1]];
        v["start"]["positions"] = json!(ps);
        let e = refuse(&v);
        assert_eq!(
            e.field.as_deref(),
            Some("start.positions"),
            "case {case}: {e}"
        );
        assert!(e.message.contains("overlap"), "case {case}: {e}");
    }
}

/// A custom shape with two key points nearer each other than the guard keeps two hulls (identical
/// offsets included) is refused naming them, from a file and on the page's path (`Session`); the
/// same shape spread out runs.
#[test]
fn a_custom_shape_with_key_points_too_close_is_refused() {
    let mut rng = SimRng::new(5);
    for case in 0..30 {
        let n = 2 + (rng.uniform() * 60.0) as usize;
        let mut offsets: Vec<[f64; 2]> = (0..n)
            .map(|i| [-((i / 5) as f64) * 2.0, (i % 5) as f64 * 2.0])
            .collect();
        let mut v = paper();
        v["agents"] = json!(n);
        v["shape"] = json!({ "custom": offsets });
        if let Err(e) = Scenario::from_json(&v.to_string()) {
            panic!("case {case}: spread out: {e}");
        }
        let j = 1 + (rng.uniform() * (n - 1) as f64) as usize % (n - 1);
        let i = (j + 1) % n;
        offsets[j] = [offsets[i][0] + [0.0, 0.4, 1.0][case % 3], offsets[i][1]];
        v["shape"] = json!({ "custom": offsets });
        let e = refuse(&v);
        assert_eq!(e.field.as_deref(), Some("shape.custom"), "case {case}: {e}");
        assert!(e.message.contains("apart"), "case {case}: {e}");
    }
    let mut s = shoal::Session::new(shoal::preset("paper").unwrap()).unwrap();
    let e = s
        .set_custom_shape("[[0, 0], [-2, 1], [-2, 1], [-4, 0]]")
        .expect_err("refused");
    assert_eq!(e.field.as_deref(), Some("shape.custom"), "{e}");
    assert_eq!(
        s.scenario().shape,
        shoal::preset("paper").unwrap().shape,
        "the run stays"
    );
}

/// The world as drawn (`drawn`, kept when the world grew) must be a rectangle inside `bounds`.
#[test]
fn a_drawn_world_outside_its_bounds_is_refused() {
    for drawn in [
        json!({"min": [-10.0, 0.0], "max": [100.0, 60.0]}),
        json!({"min": [0.0, 0.0], "max": [100.0, 70.0]}),
        json!({"min": [50.0, 0.0], "max": [40.0, 60.0]}),
    ] {
        let mut v = paper();
        v["drawn"] = drawn;
        let e = refuse(&v);
        assert_eq!(e.field.as_deref(), Some("drawn"), "{e}");
    }
    let mut v = paper();
    v["drawn"] = json!({"min": [10.0, 10.0], "max": [90.0, 50.0]});
    assert!(Scenario::from_json(&v.to_string()).is_ok());
}
