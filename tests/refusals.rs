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
            "must be a whole number, 0 or more, got 4.5",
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

// ---- the fuzzer ----------------------------------------------------------------------------

/// Every leaf's JSON pointer, and every object member's (for removal and duplication).
fn pointers(v: &Value, at: String, leaves: &mut Vec<String>, members: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = format!("{at}/{k}");
                members.push(p.clone());
                pointers(x, p, leaves, members);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                pointers(x, format!("{at}/{i}"), leaves, members);
            }
        }
        _ => leaves.push(at),
    }
}

fn pick<'a, T>(rng: &mut SimRng, items: &'a [T]) -> &'a T {
    &items[((rng.uniform() * items.len() as f64) as usize).min(items.len() - 1)]
}

/// A mutated scenario file (as text: some mutations are not JSON values), and what was done.
fn mutate(base: &Value, rng: &mut SimRng) -> (String, String) {
    let mut v = base.clone();
    let (mut leaves, mut members) = (Vec::new(), Vec::new());
    pointers(&v, String::new(), &mut leaves, &mut members);
    const MARK: &str = "\"@@MARK@@\"";
    let mut raw: Option<&str> = None;
    let what = match (rng.uniform() * 7.0) as u32 {
        0 => {
            let at = pick(rng, &leaves).clone();
            let old = v.pointer(&at).unwrap().clone();
            let swaps = [
                json!(old.to_string()),
                Value::Null,
                json!(true),
                json!([]),
                json!({}),
                json!("abc"),
                json!([old.clone(), old]),
            ];
            *v.pointer_mut(&at).unwrap() = pick(rng, &swaps).clone();
            format!("type swap at {at}")
        }
        1 => {
            let nums: Vec<&String> = leaves
                .iter()
                .filter(|p| v.pointer(p).unwrap().is_number())
                .collect();
            let at = (*pick(rng, &nums)).clone();
            let extremes = [
                1e308, -1e308, 1e-308, 5e-324, 0.0, -0.0, -1.0, 1e15, -1e15, 0.5, 1e6,
            ];
            if rng.uniform() < 0.3 {
                raw = Some(*pick(
                    rng,
                    &[
                        "1e999",
                        "-1e999",
                        "NaN",
                        "Infinity",
                        "-Infinity",
                        "1e-999",
                        "01",
                        "+1",
                        ".5",
                    ],
                ));
                *v.pointer_mut(&at).unwrap() = json!("@@MARK@@");
            } else {
                *v.pointer_mut(&at).unwrap() = json!(*pick(rng, &extremes));
            }
            format!("extreme number at {at}")
        }
        2 => {
            let at = pick(rng, &members).clone();
            let (parent, key) = at.rsplit_once('/').unwrap();
            if let Some(Value::Object(m)) = v.pointer_mut(parent) {
                m.remove(key);
            }
            format!("removed {at}")
        }
        3 => {
            // A duplicate member: the text gets `"key": value` twice in one object.
            let at = pick(rng, &members).clone();
            let (parent, key) = at.rsplit_once('/').unwrap();
            let dup = v.pointer(&at).unwrap().clone();
            if let Some(Value::Object(m)) = v.pointer_mut(parent) {
                m.insert("@@DUP@@".to_string(), dup);
            }
            let text = v
                .to_string()
                .replacen("\"@@DUP@@\"", &format!("\"{key}\""), 1);
            return (text, format!("duplicated {at}"));
        }
        4 => {
            let polys = [
                json!([[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]]),
                json!([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]),
                json!([[0.0, 0.0], [5.0, 0.0]]),
                json!([[0.0, 0.0], [4.0, 4.0], [4.0, 0.0], [0.0, 4.0]]),
                json!([[30.0, 30.0], [30.000000001, 30.0], [30.0, 30.000000001]]),
                json!((0..300)
                    .map(|k| [
                        40.0 + libm::cos(k as f64 * 0.1),
                        10.0 + libm::sin(k as f64 * 0.1)
                    ])
                    .collect::<Vec<_>>()),
                json!([[1e300, 0.0], [-1e300, 0.0], [0.0, 1e300]]),
            ];
            let o = json!({"kind": "polygon", "vertices": pick(rng, &polys).clone()});
            match v["obstacles"].as_array_mut() {
                Some(a) if !a.is_empty() && rng.uniform() < 0.5 => a[0] = o,
                Some(a) => a.push(o),
                None => {}
            }
            "degenerate polygon".to_string()
        }
        5 => {
            let i = pick(rng, TABLE);
            let value = match i.kind {
                Kind::Real { lo, hi } | Kind::MaybeReal { lo, hi } => {
                    let eps = 1e-9 + 1e-3 * (hi - lo);
                    json!(*pick(rng, &[lo, hi, lo - eps, hi + eps, 0.5 * (lo + hi)]))
                }
                Kind::Count { lo, hi } => json!(*pick(
                    rng,
                    &[lo, hi, lo.saturating_sub(1), hi + 1, u64::MAX]
                )),
                Kind::Switch => json!(*pick(rng, &["yes", "true"])),
                Kind::Choice { of } => json!(*pick(rng, &[of[0], "nope"])),
            };
            v["params"][i.name] = value;
            format!("params.{} at or past its bound", i.name)
        }
        _ => {
            let n = *pick(rng, &[0u64, 1, 2, 256, 16_384, 16_385, 1_000_000]);
            v["agents"] = json!(n);
            format!("agents = {n}")
        }
    };
    let mut text = v.to_string();
    if let Some(r) = raw {
        text = text.replacen(MARK, r, 1);
    }
    (text, what)
}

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
