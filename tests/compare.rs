//! Compare: side B is side A's run with one thing changed, stepped in lockstep; each
//! side is the plain run of its own scenario (so the CLI's `--tracker` / `--param` give its hash);
//! B makes A's edits at A's ticks (but its own setting); a variant that changes nothing or names a
//! bad value is refused by name.

use shoal::session::{Recording, Variant};
use shoal::worlds::random_world;
use shoal::{preset, Scenario, Session, Stepper, Vec2, World};

fn plain_run(s: &Scenario, ticks: u64) -> (u64, u64) {
    let mut w = World::new(s.clone()).unwrap();
    let mut st = Stepper::new();
    while w.tick() < ticks && !w.is_done() {
        st.step(&mut w);
    }
    (w.tick(), w.hash())
}

fn lockstep(a: &mut Session, b: &mut Session, v: &Variant, ticks: u32) {
    b.follow(a, v).ok();
    a.step(ticks);
    b.step(ticks);
}

#[test]
fn each_side_is_the_plain_run_of_its_setting() {
    let variants = [
        ("tracker", "som"),
        ("param", "w=0.9"),
        ("param", "c2 = 2.0"),
        ("guidance", ""),
    ];
    let mut compared = 0;
    for k in 0..12u64 {
        let s = if k < 3 {
            preset(["paper", "sandbox", "local-minimum"][k as usize]).unwrap()
        } else {
            random_world(500 + k)
        };
        let (kind, value) = variants[k as usize % variants.len()];
        let v = Variant::parse(kind, value).unwrap();
        let mut a = Session::new(s.clone()).unwrap();
        let Ok(mut b) = a.compare_side(&v) else {
            // (SOM refuses some worlds, e.g. a current: named, checked below.)
            continue;
        };
        for _ in 0..30 {
            lockstep(&mut a, &mut b, &v, 100);
        }
        let sb = v.scenario(&s).unwrap();
        assert_eq!(
            plain_run(&s, 3000),
            (a.world().tick(), a.world().hash()),
            "world {k} A"
        );
        assert_eq!(
            plain_run(&sb, 3000),
            (b.world().tick(), b.world().hash()),
            "world {k} B ({kind} {value})"
        );
        // B is the scenario the CLI's overrides make.
        match kind {
            "tracker" => assert_eq!(sb.tracker.name(), value),
            "param" => {
                let (n, x) = value.split_once('=').unwrap();
                assert_eq!(sb.params, s.params.set(n.trim(), x.trim()).unwrap());
            }
            _ => assert_ne!(sb.params.is_pure(), s.params.is_pure()),
        }
        compared += 1;
    }
    assert!(compared >= 10, "{compared} of 12 worlds compared");
}

#[test]
fn side_b_makes_side_a_edits_at_the_same_ticks_but_keeps_its_setting() {
    let v = Variant::parse("param", "w=0.8").unwrap();
    let mut a = Session::from_preset("paper").unwrap();
    let mut b = a.compare_side(&v).unwrap();
    lockstep(&mut a, &mut b, &v, 40);
    // A drag of obstacle 0 by the pointer, a parameter, and w itself (which B keeps at 0.8).
    let c = a.obstacle_center_px(0).unwrap();
    a.pointer_down(c);
    a.pointer_move(c + Vec2::new(6.0, 0.0)).unwrap();
    a.pointer_up();
    lockstep(&mut a, &mut b, &v, 25);
    a.set_param("c1", "0.7").unwrap();
    a.set_param("w", "0.3").unwrap();
    lockstep(&mut a, &mut b, &v, 25);
    a.paper_params().unwrap();
    lockstep(&mut a, &mut b, &v, 100);
    assert_eq!(b.world().obstacle(0), a.world().obstacle(0));
    assert_eq!(b.world().params().c1, a.world().params().c1);
    assert_eq!(b.world().params().w, 0.8, "B keeps its own w");
    let ticks = |s: &Session| {
        Recording::from_json(&s.link_json())
            .unwrap()
            .edits
            .iter()
            .map(|e| e.tick)
            .collect::<Vec<_>>()
    };
    assert_eq!(ticks(&a), [40, 65, 65, 90]);
    assert_eq!(ticks(&b), [40, 65, 90], "the same ticks, but A's w");
    // B's own recording makes B's run again.
    let mut again = Session::from_preset("paper").unwrap();
    again.load_json(&b.link_json()).unwrap();
    again.step(190);
    assert_eq!(again.hash_hex(), b.hash_hex());
}

#[test]
fn a_variant_that_changes_nothing_or_is_bad_is_refused_by_name() {
    let s = preset("paper").unwrap();
    let a = Session::new(s.clone()).unwrap();
    let same = Variant::parse("tracker", "pso").unwrap();
    let w9 = Variant::parse("param", "w=0.9").unwrap();
    assert_eq!(w9.describe_a(&s), "w = 0.5");
    assert_eq!(w9.describe(&s), "w = 0.9");
    let vortex = Variant::parse("param", "vortex=true").unwrap();
    assert_eq!(vortex.describe_a(&s), "vortex = false");
    assert_eq!(same.describe_a(&s), "pso");
    let e = a.compare_side(&same).unwrap_err().to_string();
    assert!(
        e.starts_with("compare.value: side B would be side A"),
        "{e}"
    );
    let w = format!("w={}", s.params.w);
    let e = a
        .compare_side(&Variant::parse("param", &w).unwrap())
        .unwrap_err();
    assert!(e.to_string().starts_with("compare.value"), "{e}");
    for (kind, value, at) in [
        ("tracker", "ant-colony", "compare.value"),
        ("param", "w", "compare.value"),
        ("param", "w=9", "compare.value"),
        ("param", "omega=1", "compare.value"),
        ("colour", "red", "compare.kind"),
    ] {
        let e = Variant::parse(kind, value).unwrap_err();
        assert_eq!(e.field.as_deref(), Some(at), "{kind} {value}: {e}");
    }
    // SOM with a current: side B is refused, naming why.
    let mut c = Session::from_preset("ocean-current").unwrap();
    c.step(1);
    let e = c
        .compare_side(&Variant::parse("tracker", "som").unwrap())
        .unwrap_err();
    assert!(e.to_string().contains("current"), "{e}");
}

#[test]
fn side_b_of_an_opened_recording_makes_its_edits_too() {
    // A recording with drags at ticks 0 and 150, opened; Compare builds B from it.
    let mut rec = Session::from_preset("paper").unwrap();
    let c = rec.obstacle_center_px(0).unwrap();
    rec.pointer_down(c);
    rec.pointer_move(c + Vec2::new(0.0, -6.0)).unwrap();
    rec.pointer_up();
    rec.step(150);
    rec.set_param("c1", "0.8").unwrap();
    let link = rec.link_json();
    let mut a = Session::from_preset("sandbox").unwrap();
    a.load_json(&link).unwrap();
    let v = Variant::parse("tracker", "som").unwrap();
    let mut b = a.compare_side(&v).unwrap();
    assert_eq!(
        b.world().obstacle(0),
        a.world().obstacle(0),
        "the tick-0 drag"
    );
    for _ in 0..4 {
        lockstep(&mut a, &mut b, &v, 100);
    }
    assert_eq!(b.world().params().c1, 0.8, "the edit at tick 150");
    assert_eq!(b.recorded_edits(), 2);
}
