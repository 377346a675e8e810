//! The run's record: a link carries the scenario at tick 0 and every edit with its tick,
//! and opening it makes the run again with its drags, bit for bit; a scrub back and a play forward
//! makes the later edits again; an edit after a scrub starts a branch; a hostile recording is
//! refused naming its field, and an edit that no longer fits is dropped with its reason.

#[path = "common/fuzz.rs"]
mod fuzz;

use shoal::rng::SimRng;
use shoal::session::{Pick, Recording, MAX_LOGGED};
use shoal::worlds::random_world;
use shoal::{preset, Session, Vec2};

/// Random edits of every kind the keyboard, the pointer and the panels make, at random ticks, for
/// `ticks` ticks. Refused edits are fine (they change nothing and are not recorded).
fn edit_at_random(s: &mut Session, rng: &mut SimRng, ticks: u64) {
    let end = s.world().tick() + ticks;
    while s.world().tick() < end && !s.world().is_done() {
        s.step(rng.range(1.0, 60.0) as u32);
        let m = s.world().obstacles().len();
        match (rng.uniform() * 8.0) as u32 {
            0 | 1 if m > 0 => {
                // A drag of an obstacle by a few pointer moves (one tick: the moves coalesce).
                let j = (rng.uniform() * m as f64) as usize % m;
                let Some(c) = s.obstacle_center_px(j) else {
                    continue;
                };
                s.pointer_down(c);
                if s.selected() == Some(Pick::Obstacle(j)) {
                    for k in 1..=3 {
                        let _ = s.pointer_move(c + Vec2::new(4.0 * k as f64, -3.0 * k as f64));
                    }
                }
                s.pointer_up();
            }
            2 => {
                s.select_next();
                let key = ["+", "-", "r", "R", "ArrowUp", "ArrowLeft"]
                    [(rng.uniform() * 6.0) as usize % 6];
                let _ = s.key(key, rng.uniform() < 0.5);
            }
            3 => {
                let w = format!("{:.3}", rng.range(0.3, 0.9));
                let _ = s.set_param("w", &w);
            }
            4 => {
                let _ = s.set_current("uniform", rng.range(0.0, 0.08), rng.range(-180.0, 180.0));
            }
            5 => {
                let _ = s.add_obstacle(
                    ["circle", "ellipse", "rectangle", "polygon"]
                        [(rng.uniform() * 4.0) as usize % 4],
                );
            }
            6 => {
                let n = s.world().agents();
                let i = (rng.uniform() * n as f64) as usize % n;
                s.pointer_down(s.view().px(s.world().positions()[i]));
                s.pointer_up();
                let _ = s.fail_selected();
            }
            _ => {
                let _ = s.paper_params();
            }
        }
    }
}

/// Opens `link` in a fresh session and runs it to `tick`.
fn reopened(link: &str, tick: u64) -> Session {
    let mut s = Session::from_preset("sandbox").unwrap();
    s.load_json(link).unwrap();
    while s.world().tick() < tick && !s.world().is_done() {
        s.step((tick - s.world().tick()).min(500) as u32);
    }
    s
}

#[test]
fn a_link_makes_the_run_again_with_its_edits() {
    let mut rng = SimRng::new(7);
    let mut with_edits = 0;
    for k in 0..24u64 {
        let scenario = if k % 3 == 0 {
            preset(["paper", "sandbox", "slalom"][(k / 3) as usize % 3]).unwrap()
        } else {
            random_world(1000 + k)
        };
        let mut s = Session::new(scenario).unwrap();
        edit_at_random(&mut s, &mut rng, 300 + 40 * k);
        let link = s.link_json();
        if s.recorded_edits() > 0 {
            with_edits += 1;
            assert!(
                link.contains("\"edits\""),
                "world {k}: the link carries the edits"
            );
        }
        // Onwards to the end, or 3,000 ticks: the reopened link must agree all the way.
        s.step(3_000);
        let t = s.world().tick();
        let again = reopened(&link, t);
        assert_eq!(again.world().tick(), t, "world {k}");
        assert_eq!(
            again.hash_hex(),
            s.hash_hex(),
            "world {k}: the link's run differs"
        );
        assert_eq!(again.replay_refused(), None, "world {k}");
        assert_eq!(again.world().obstacles().len(), s.world().obstacles().len());
    }
    assert!(
        with_edits >= 20,
        "most worlds were edited ({with_edits} of 24)"
    );
}

#[test]
fn a_scrub_back_makes_the_later_edits_again_until_a_new_edit_branches() {
    let mut rng = SimRng::new(11);
    for k in 0..8u64 {
        let mut s = Session::new(random_world(2000 + k)).unwrap();
        edit_at_random(&mut s, &mut rng, 600);
        let (t, edits, end) = (s.world().tick(), s.recorded_edits(), s.hash_hex());
        if edits == 0 {
            continue;
        }
        s.scrub(t / 3);
        s.step((t - s.world().tick()) as u32);
        assert_eq!(s.world().tick(), t);
        assert_eq!(
            s.hash_hex(),
            end,
            "world {k}: played forward again, the same run"
        );
        assert_eq!(
            s.recorded_edits(),
            edits,
            "world {k}: no edit lost or doubled"
        );
        // Back to the start and a new edit: every later edit goes.
        s.scrub(0);
        let _ = s.set_param("w", "0.61");
        assert!(s.recorded_edits() <= 1, "world {k}: a branch from tick 0");
    }
}

#[test]
fn a_paused_drag_is_one_edit_and_a_link_without_edits_is_the_scenario() {
    let mut s = Session::from_preset("paper").unwrap();
    assert!(!s.link_json().contains("\"edits\""));
    let c = s.obstacle_center_px(0).unwrap();
    s.pointer_down(c);
    for k in 1..=40 {
        s.pointer_move(c + Vec2::new(k as f64, 0.0)).unwrap();
    }
    s.pointer_up();
    assert_eq!(s.recorded_edits(), 1, "40 moves at one tick keep the last");
    s.step(10);
    s.set_param("w", "0.6").unwrap();
    s.set_param("w", "0.7").unwrap();
    s.set_param("c1", "0.4").unwrap();
    assert_eq!(s.recorded_edits(), 3);
    let r = Recording::from_json(&s.link_json()).unwrap();
    assert_eq!(
        r.edits.iter().map(|e| e.tick).collect::<Vec<_>>(),
        [0, 10, 10]
    );
}

#[test]
fn hostile_recordings_are_refused_by_name_and_a_stale_edit_is_dropped() {
    let mut s = Session::from_preset("paper").unwrap();
    s.step(50);
    s.set_param("w", "0.6").unwrap();
    s.step(50);
    s.set_param("w", "0.7").unwrap();
    let good = s.link_json();
    let v: serde_json::Value = serde_json::from_str(&good).unwrap();
    let with = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = v.clone();
        f(&mut v);
        v.to_string()
    };
    let refused = |text: String| {
        let mut t = Session::from_preset("sandbox").unwrap();
        let before = t.hash_hex();
        let e = t.load_json(&text).unwrap_err();
        assert_eq!(t.hash_hex(), before, "the running scenario stays");
        assert_eq!(t.scenario().name, "sandbox");
        e.to_string()
    };
    let e = refused(with(&|v| v["edits"][1]["tick"] = 10.into()));
    assert!(e.starts_with("edits[1].tick:"), "{e}");
    let e = refused(with(&|v| v["edits"][0]["tick"] = 1e12.into()));
    assert!(e.starts_with("edits[0].tick:"), "{e}");
    let e = refused(with(&|v| v["edits"][0]["edit"]["kind"] = "teleport".into()));
    assert!(e.starts_with("edits[0].edit"), "{e}");
    let e = refused(with(&|v| v["scenario"]["params"]["w"] = 9.into()));
    assert!(e.starts_with("scenario.params.w:"), "{e}");
    let e = refused(with(&|v| v["extra"] = 1.into()));
    assert!(e.contains("extra"), "{e}");
    let many = with(&|v| {
        let one = v["edits"][0].clone();
        v["edits"] = serde_json::Value::Array(vec![one; MAX_LOGGED + 1]);
    });
    assert!(refused(many).starts_with("edits:"));
    // An edit that cannot be made at its tick: dropped, with the ones after it, and said.
    let stale = with(&|v| {
        v["edits"][0]["edit"] = serde_json::json!({"kind": "fail", "auv": 99});
    });
    let mut t = Session::from_preset("sandbox").unwrap();
    t.load_json(&stale).unwrap();
    t.step(200);
    let why = t.replay_refused().expect("the stale edit is reported");
    assert!(why.contains("tick 50") && why.contains("auv"), "{why}");
    assert_eq!(t.recorded_edits(), 0);
    assert!(t.world().positions().iter().all(|p| p.is_finite()));
}

#[test]
fn the_cli_runs_a_recording_as_recorded() {
    let mut rng = SimRng::new(21);
    let mut s = Session::new(random_world(77)).unwrap();
    edit_at_random(&mut s, &mut rng, 400);
    assert!(s.recorded_edits() > 0);
    let link = s.link_json();
    while s.step(5_000) > 0 {}
    let path = std::env::temp_dir().join(format!("shoal-recording-{}.json", std::process::id()));
    std::fs::write(&path, &link).unwrap();
    let run = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
            .args(["run", "--json", "--scenario", path.to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["hash"], s.hash_hex());
    assert_eq!(v["steps"], s.world().tick());
    let refused = run(&["--seed", "3"]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("is a recording"));
}

#[test]
fn fuzzed_recordings_never_panic_never_give_nan_and_every_refusal_names_a_field() {
    // Recordings with edits of many kinds, from presets and random worlds.
    let mut rng = SimRng::new(33);
    let mut bases = Vec::new();
    for k in 0..6u64 {
        let mut s = Session::new(if k < 2 {
            preset(["paper", "moving-obstacles"][k as usize]).unwrap()
        } else {
            random_world(900 + k)
        })
        .unwrap();
        edit_at_random(&mut s, &mut rng, 300);
        let v: serde_json::Value = serde_json::from_str(&s.link_json()).unwrap();
        if v.get("edits").is_some() {
            bases.push(v);
        }
    }
    assert!(bases.len() >= 4);
    let (mut refused, mut ran, mut dropped) = (0, 0, 0);
    for case in 0..1500u64 {
        let mut rng = SimRng::new(case);
        let base = fuzz::pick(&mut rng, &bases).clone();
        let (text, what) = fuzz::mutate(&base, &mut rng);
        let mut s = Session::from_preset("sandbox").unwrap();
        let before = s.hash_hex();
        match s.load_json(&text) {
            Err(e) => {
                refused += 1;
                assert!(
                    e.field.is_some(),
                    "case {case} ({what}): names no field: {e}"
                );
                assert_eq!(
                    s.hash_hex(),
                    before,
                    "case {case}: the running scenario stays"
                );
            }
            Ok(()) => {
                ran += 1;
                let ticks = if s.world().agents() > 256 { 0 } else { 400 };
                s.step(ticks);
                dropped += usize::from(s.replay_refused().is_some());
                assert!(
                    s.world().positions().iter().all(|p| p.is_finite()),
                    "case {case} ({what}): not finite"
                );
            }
        }
    }
    eprintln!(
        "recording fuzz: refused {refused}, ran {ran} ({dropped} with an edit dropped at its tick)"
    );
    assert!(refused > 200 && ran > 200, "refused {refused}, ran {ran}");
}
