//! The moving world: currents, moving obstacles, failures with a new leader, vehicles with
//! limits, and the scenario format that carries them. Each preset's story, the failures that must
//! be reported, and random worlds with all of it switched on.

use shoal::current::{Current, Vortex};
use shoal::mission::{Outcome, Phase, Reason};
use shoal::motion::{Motion, Path};
use shoal::report::Summary;
use shoal::rng::SimRng;
use shoal::vehicle::{Failure, Vehicle};
use shoal::{preset, Planar, Scenario, Stepper, Vec2, World};

#[path = "common/pinned.rs"]
mod pinned;

fn run(s: Scenario) -> World {
    let mut w = World::new(s).unwrap();
    Stepper::new().run_to_end(&mut w);
    w
}

fn phases(w: &World) -> Vec<Phase> {
    w.phase_changes().map(|e| e.phase).collect()
}

#[test]
fn ocean_current_still_passes_the_gap() {
    let w = run(preset("ocean-current").unwrap());
    assert_eq!(w.outcome(), Outcome::Arrived);
    assert_eq!(w.collisions(), 0);
    assert_eq!(w.auv_contacts(), 0);
    let p = phases(&w);
    for phase in [Phase::Line, Phase::Restoring, Phase::Arrived] {
        assert!(p.contains(&phase), "{phase:?} missing from {p:?}");
    }
    // The current really drifts them: the same run in still water is another trajectory.
    let mut still = preset("ocean-current").unwrap();
    still.current = None;
    assert_ne!(run(still).hash(), w.hash());
}

#[test]
fn allowing_for_the_current_tracks_closer_than_fighting_it_by_feedback() {
    let mean_error = |aware: bool| {
        let mut s = preset("ocean-current").unwrap();
        s.params.current_aware = aware;
        let mut w = World::new(s).unwrap();
        let mut st = Stepper::new();
        let mut sum = 0.0;
        for _ in 0..600 {
            st.step(&mut w);
            sum += w.sample().mean_error;
        }
        sum / 600.0
    };
    let (aware, blind) = (mean_error(true), mean_error(false));
    assert!(aware < blind, "aware {aware} vs blind {blind}");
}

#[test]
fn moving_obstacles_are_passed_without_a_touch_over_twenty_seeds() {
    for seed in 1..=20 {
        let mut s = preset("moving-obstacles").unwrap();
        s.seed = seed;
        let w = run(s);
        assert_eq!(w.outcome(), Outcome::Arrived, "seed {seed}");
        assert_eq!(w.collisions(), 0, "seed {seed}");
        assert_eq!(w.auv_contacts(), 0, "seed {seed}");
        // The patrol did move: its pose at the end is not where it started.
        let o = &w.obstacles()[2];
        assert!(o.mover().is_some());
        assert_ne!(o.obstacle().center(), o.origin().center(), "seed {seed}");
    }
}

#[test]
fn the_leader_fails_in_the_gap_and_a_new_one_brings_the_rest_home() {
    let w = run(preset("leader-failure").unwrap());
    assert_eq!(w.outcome(), Outcome::Arrived);
    assert_eq!(w.failed(), &[0]);
    assert_eq!(w.live(), 3);
    assert_eq!(w.collisions(), 0);
    assert_eq!(w.auv_contacts(), 0);
    let changes = w.leader_changes();
    assert_eq!(changes.len(), 1);
    assert_eq!((changes[0].from, changes[0].step), (0, 430));
    let to = changes[0].to;
    assert_eq!(w.leader(), to);
    assert_eq!(
        w.slot_of()[to],
        0,
        "the new leader tracks the leader key point"
    );
    // The rule: the live AUV nearest the leader key point.
    let failed_at = w
        .events()
        .iter()
        .find(|e| matches!(e.reason, Reason::Failed { .. }))
        .unwrap();
    assert_eq!(failed_at.tick, 430);
    assert!(w.events().iter().any(|e| matches!(
        e.reason,
        Reason::NewLeader { from: 0, to: t, .. } if t == to
    )));
    // The failed AUV stayed where it stopped, as an obstacle of its hull's size.
    let wreck = w.obstacles().iter().find(|o| o.wreck() == Some(0)).unwrap();
    assert_eq!(wreck.obstacle().center(), w.positions()[0]);
    // It is not an obstacle of the scenario: a reset runs the same.
    let again = run(w.scenario());
    assert_eq!(again.hash(), w.hash());
    // The report carries both.
    let j: serde_json::Value = serde_json::from_str(&Summary::of(&w).to_json()).unwrap();
    assert_eq!(j["failed"], serde_json::json!([0]));
    assert_eq!(j["leader_changes"][0]["from"], 0);
    assert_eq!(j["leader_changes"][0]["to"], to);
    assert!(j["leader_changes"][0]["why"]
        .as_str()
        .unwrap()
        .contains("leads now"));
}

#[test]
fn a_current_stronger_than_v_max_ends_the_run_with_its_reason() {
    let mut s = preset("ocean-current").unwrap();
    s.current = Some(Current::Uniform {
        velocity: Vec2::new(0.0, -0.3),
    });
    let w = run(s);
    assert_eq!(w.outcome(), Outcome::Stalled);
    let last = w.events().last().unwrap();
    match last.reason {
        Reason::Overpowered { speed, v_max, .. } => assert!(speed > v_max),
        ref r => panic!("ended by {r:?}"),
    }
    assert!(last
        .why()
        .contains("faster than it can move through the water"));
}

#[test]
fn version_one_files_run_as_before_and_refuse_the_new_fields() {
    for (name, hash) in pinned::PINNED {
        let mut v: serde_json::Value =
            serde_json::from_str(&preset(name).unwrap().to_json()).unwrap();
        if v.get("current").is_some() || v.get("motions").is_some() || v.get("failures").is_some() {
            continue;
        }
        v["version"] = 1.into();
        let s = Scenario::from_json(&v.to_string()).unwrap();
        assert_eq!(run(s).hash(), *hash, "{name} as a version-1 file");
    }
    let mut v: serde_json::Value =
        serde_json::from_str(&preset("ocean-current").unwrap().to_json()).unwrap();
    v["version"] = 1.into();
    let e = Scenario::from_json(&v.to_string()).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("current"));
    v["version"] = 3.into();
    let e = Scenario::from_json(&v.to_string()).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("version"));
}

#[test]
fn new_fields_are_refused_by_name() {
    let cases: &[(&str, &str, serde_json::Value)] = &[
        (
            "/current",
            "current.velocity[1]",
            serde_json::json!({"kind": "uniform", "velocity": [0.0, 1e9]}),
        ),
        (
            "/current",
            "current.vortices",
            serde_json::json!({"kind": "eddies", "vortices": []}),
        ),
        (
            "/current",
            "current.speed",
            serde_json::json!({"kind": "uniform", "velocity": [0, 0], "speed": 1}),
        ),
        (
            "/current",
            "current",
            serde_json::json!({"kind": "uniform", "velocity": [0, 0], "amplitude": 1}),
        ),
        (
            "/current",
            "current",
            serde_json::json!({"kind": "tidal", "velocity": [0, 0]}),
        ),
        (
            "/vehicle",
            "vehicle",
            serde_json::json!({"kind": "bicycle"}),
        ),
        (
            "/motions",
            "motions[0].obstacle",
            serde_json::json!([{"obstacle": 9, "path": {"kind": "linear", "velocity": [0.1, 0]}}]),
        ),
        (
            "/motions",
            "motions[0].path.waypoints[0]",
            serde_json::json!([{"obstacle": 0, "path": {"kind": "patrol", "waypoints": [[500, 0]], "speed": 0.1}}]),
        ),
        (
            "/motions",
            "motions[0].path.period",
            serde_json::json!([{"obstacle": 0, "path": {"kind": "orbit", "center": [50, 30], "period": 0}}]),
        ),
        (
            "/failures",
            "failures[0].auv",
            serde_json::json!([{"auv": 4, "step": 10}]),
        ),
        (
            "/failures",
            "failures[1].auv",
            serde_json::json!([{"auv": 1, "step": 10}, {"auv": 1, "step": 20}]),
        ),
        (
            "/failures",
            "failures[0].step",
            serde_json::json!([{"auv": 1, "step": 0}]),
        ),
        (
            "/failures",
            "failures",
            serde_json::json!([{"auv": 0, "step": 1}, {"auv": 1, "step": 1}, {"auv": 2, "step": 1}, {"auv": 3, "step": 1}]),
        ),
        (
            "/vehicle",
            "vehicle.accel",
            serde_json::json!({"kind": "unicycle", "turn_rate": 0.2, "accel": -1}),
        ),
    ];
    for (at, field, value) in cases {
        let mut v: serde_json::Value =
            serde_json::from_str(&preset("paper").unwrap().to_json()).unwrap();
        v[&at[1..]] = value.clone();
        let e = Scenario::from_json(&v.to_string()).unwrap_err();
        assert_eq!(e.field.as_deref(), Some(*field), "{at} = {value}: {e}");
    }
    // Each failed AUV becomes an obstacle: as many as obstacles may be, at most.
    let mut s = preset("paper").unwrap();
    s.version = 2;
    s.agents = 300;
    s.failures = (0..257).map(|auv| Failure { auv, step: 10 }).collect();
    let e = s.validate().unwrap_err();
    assert_eq!(e.field.as_deref(), Some("failures"));
    assert!(e.message.contains("at most 256"), "{e}");
    // The SOM baseline has no commands to drift, limit or stop.
    let mut s = preset("som-failure").unwrap();
    s.version = 2;
    s.vehicle = Vehicle::UNICYCLE;
    assert_eq!(s.validate().unwrap_err().field.as_deref(), Some("vehicle"));
}

#[test]
fn unicycles_keep_their_limits_and_still_arrive() {
    let mut s = preset("paper").unwrap();
    s.version = 2;
    s.vehicle = Vehicle::UNICYCLE;
    let Vehicle::Unicycle { turn_rate, accel } = s.vehicle else {
        unreachable!()
    };
    let mut w = World::new(s).unwrap();
    let mut st = Stepper::new();
    let mut before: Vec<(f64, Vec2)> = Vec::new();
    while !w.is_done() {
        st.step(&mut w);
        let now: Vec<(f64, Vec2)> = w
            .headings()
            .iter()
            .zip(w.velocities())
            .map(|(h, v)| (*h, *v))
            .collect();
        for (k, ((h0, v0), (h1, v1))) in before.iter().zip(&now).enumerate() {
            let turn = shoal::geometry::wrap_angle(h1 - h0).abs();
            assert!(turn <= turn_rate + 1e-12, "AUV {k} turned {turn}");
            // Speeding up is limited; the guard may stop it short, never push it faster.
            assert!(
                v1.length() <= v0.length() + accel + 1e-9,
                "AUV {k} at tick {}",
                w.tick()
            );
        }
        before = now;
    }
    assert_eq!(w.outcome(), Outcome::Arrived);
    assert_eq!(w.collisions(), 0);
    // A point mass and a unicycle are different vehicles.
    assert_ne!(w.hash(), pinned::PINNED[0].1);
}

/// The fastest moving obstacle of [`moving_world`], as a share of `v_max`.
const MOTION_SHARE: f64 = 0.4;

/// A random moving world within the envelope the engine promises to keep safe: a random world
/// (`worlds.rs`) with a current of at most 40 % of `v_max`, up to two obstacles moving at most
/// 40 % of `v_max`, up to two failures, and either vehicle.
fn moving_world(seed: u64) -> Scenario {
    let mut s = shoal::worlds::random_world(seed);
    let mut rng = SimRng::new(seed ^ 0xa5a5);
    let v_max = s.params.v_max;
    s.version = 2;
    let speed = rng.range(0.0, 0.4) * v_max;
    let dir = rng.range(-3.1, 3.1);
    let at = (s.start.leader + s.goal) * 0.5 + Vec2::new(0.0, rng.range(-10.0, 10.0));
    let kind = Current::KINDS[(rng.uniform() * 4.0) as usize % 4];
    s.current = Some(
        Current::example(kind, Vec2::new(speed, 0.0), at)
            .unwrap()
            .with_flow(speed, dir),
    );
    // Convex obstacles move (a moving cup can scoop an AUV into its pocket, out of the guard's
    // reach: counted and named, outside the envelope).
    let convex: Vec<usize> = (0..s.obstacles.len())
        .filter(|&j| s.obstacles[j].kind() != "polygon")
        .take(2)
        .collect();
    for j in convex {
        let c = s.obstacles[j].center();
        let path = Path::example(
            Path::KINDS[(rng.uniform() * 4.0) as usize % 4],
            c,
            rng.range(0.05, MOTION_SHARE) * v_max,
        )
        .unwrap();
        if path.validate("m", c, &s.bounds).is_ok() {
            s.motions.push(Motion { obstacle: j, path });
        }
    }
    for k in 0..(rng.uniform() * 3.0) as usize {
        let auv = (rng.uniform() * s.agents as f64) as usize;
        if s.failures.iter().all(|f| f.auv != auv) && s.failures.len() + 1 < s.agents {
            s.failures.push(Failure {
                auv,
                step: 100 + 150 * k as u64,
            });
        }
    }
    if rng.uniform() < 0.5 {
        s.vehicle = Vehicle::UNICYCLE;
    }
    s
}

#[test]
fn random_moving_worlds_never_panic_nor_give_nan_and_every_contact_is_named() {
    let (mut arrived, mut touched) = (0, 0);
    for seed in 1..=60 {
        let s = moving_world(seed);
        s.validate().unwrap();
        let w = run(s);
        assert!(w.positions().iter().all(|x| x.is_finite()), "world {seed}");
        assert!(w.sample().max_error.is_finite(), "world {seed}");
        assert!(w.is_done() && !w.events().is_empty(), "world {seed}");
        assert_eq!(w.auv_contacts(), 0, "world {seed}");
        if w.collisions() > 0 {
            // Only a moving obstacle may touch, and then it is named.
            touched += 1;
            assert!(
                w.events()
                    .iter()
                    .any(|e| matches!(e.reason, Reason::RunInto { .. })),
                "world {seed}: {} collisions, none named",
                w.collisions()
            );
        }
        if w.outcome() == Outcome::Arrived {
            arrived += 1;
        }
    }
    assert!(arrived >= 50, "{arrived} of 60 arrived");
    // Measured: 12 of these 60 worlds see a moving obstacle touch an AUV (closing a gap against a
    // wall or another obstacle with the AUV in it), every one named above; 6 when every shape was
    // an outline or a strip (the filled shapes are wider, so more of them are in a patrol's way).
    assert!(touched <= 12, "{touched} of 60 touched");
}

#[test]
fn still_worlds_with_currents_and_failures_are_touch_free() {
    for seed in 100..=140 {
        let mut s = moving_world(seed);
        s.motions.clear();
        let w = run(s);
        assert_eq!(w.collisions(), 0, "world {seed}");
        assert_eq!(w.auv_contacts(), 0, "world {seed}");
    }
}

#[test]
fn an_eddy_turns_the_way_its_circulation_says() {
    let c = Current::Eddies {
        vortices: vec![Vortex {
            center: Vec2::new(50.0, 30.0),
            circulation: -5.0,
            core: 4.0,
        }],
    };
    // Clockwise: −y on the +x side.
    assert!(c.at(Vec2::new(55.0, 30.0), 0).y < 0.0);
}

/// Prints the random moving worlds that did not arrive or were touched, with why (for measuring
/// the numbers in docs/GUIDE.md: `cargo test --release --test moving_world print -- --ignored
/// --nocapture`).
#[test]
#[ignore]
fn print_moving_worlds() {
    for seed in 1..=60 {
        let s = moving_world(seed);
        let desc = format!(
            "{} v={} m={} f={}",
            s.current.as_ref().map_or("", |c| c.kind()),
            s.vehicle.kind(),
            s.motions.len(),
            s.failures.len()
        );
        let kinds: Vec<&str> = s.motions.iter().map(|m| m.path.kind()).collect();
        let w = run(s);
        if w.outcome() != Outcome::Arrived {
            println!(
                "{seed} {desc}: {} {}",
                w.outcome().name(),
                w.events().last().unwrap().why()
            );
        }
        if w.collisions() > 0 {
            let hit: Vec<String> = w
                .events()
                .iter()
                .filter(|e| matches!(e.reason, Reason::RunInto { .. }))
                .map(|e| format!("{} {:?} {}", e.tick, e.phase, e.why()))
                .collect();
            println!("{seed} {kinds:?} collisions {} {hit:?}", w.collisions());
        }
    }
}

#[test]
fn the_playground_sets_currents_motions_and_failures_and_a_refusal_changes_nothing() {
    use shoal::Session;
    let mut s = Session::from_preset("paper").unwrap();
    let mut twin = Session::from_preset("paper").unwrap();
    s.step(120);
    twin.step(120);
    // Refused: out of range, unknown kind, nothing selected. The run goes on bit for bit.
    let e = s.set_current("uniform", 99.0, 0.0).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("current.speed"));
    assert!(s.set_current("vortex", 0.1, 0.0).is_err());
    assert_eq!(
        s.set_motion("orbit", 0.05).unwrap_err().field.as_deref(),
        Some("motion")
    );
    assert_eq!(s.fail_selected().unwrap_err().field.as_deref(), Some("auv"));
    s.step(50);
    twin.step(50);
    assert_eq!(s.hash_hex(), twin.hash_hex());
    // Accepted: each is in the scenario a reset returns to.
    s.set_current("tidal", 0.1, -90.0).unwrap();
    let c: serde_json::Value = serde_json::from_str(&s.current_json()).unwrap();
    assert_eq!(c["kind"], "tidal");
    assert!((c["speed"].as_f64().unwrap() - 0.1).abs() < 1e-12);
    assert!((c["direction_deg"].as_f64().unwrap() + 90.0).abs() < 1e-9);
    s.select_next();
    s.set_motion("orbit", 0.05).unwrap();
    assert_eq!(s.motion_kind(), "orbit");
    let px = s.view().px(s.world().positions()[0]);
    s.pointer_down(px);
    s.pointer_up();
    assert!(
        s.describe().starts_with("AUV 0, the leader"),
        "{}",
        s.describe()
    );
    s.fail_selected().unwrap();
    assert_ne!(s.world().leader(), 0);
    assert_eq!(s.fail_selected().unwrap_err().field.as_deref(), Some("auv"));
    let scenario = s.scenario().clone();
    assert_eq!(scenario.version, 2);
    assert_eq!(scenario.current.as_ref().map(|c| c.kind()), Some("tidal"));
    assert_eq!(scenario.motions.len(), 1);
    assert_eq!(scenario.failures, vec![Failure { auv: 0, step: 171 }]);
    // The failed AUV's wreck is not an obstacle to move.
    let wreck = s.world().obstacles().len() - 1;
    let mut w = s.world().clone();
    let moved = w.obstacle(wreck).unwrap().translated(Vec2::X);
    let e = w.set_obstacle(wreck, moved).unwrap_err();
    assert!(e.message.contains("failed AUV 0"), "{e}");
    assert!(w.remove_obstacle(wreck).is_err());
}

/// Patrols up to half again as fast as the AUVs, in random worlds: some touch. A run with a
/// collision or a contact never ends `arrived` (it ends `arrived_unsafe`, saying how, or another
/// way), a success rate counts safe arrivals only, and a report with a collision has a least
/// clearance below the hull (with a contact, a least separation below two hulls).
#[test]
fn a_touch_on_the_way_is_never_a_success_and_the_report_agrees_with_itself() {
    let mut trials = Vec::new();
    let mut unsafe_arrivals = 0;
    for seed in 500..560 {
        let mut s = moving_world(seed);
        let mut rng = SimRng::new(seed);
        for m in &mut s.motions {
            let fast = rng.range(0.5, 1.5) * s.params.v_max;
            match &mut m.path {
                Path::Patrol { speed, .. } | Path::RandomWalk { speed, .. } => *speed = fast,
                Path::Linear { velocity } => *velocity = velocity.unit_or_zero() * fast,
                Path::Orbit { .. } => {}
            }
        }
        let r = s.params.auv_radius;
        let w = run(s.clone());
        let touched = w.collisions() + w.auv_contacts() > 0;
        assert_eq!(
            w.outcome() == Outcome::Arrived,
            w.phase() == Phase::Arrived && !touched,
            "world {seed}"
        );
        if w.collisions() > 0 {
            assert!(
                w.min_clearance() < r,
                "world {seed}: {} collisions, least clearance {}",
                w.collisions(),
                w.min_clearance()
            );
        }
        if w.auv_contacts() > 0 {
            assert!(w.min_separation() < 2.0 * r, "world {seed}");
        }
        if w.outcome() == Outcome::ArrivedUnsafe {
            unsafe_arrivals += 1;
            let end = w.events().last().unwrap().why();
            assert!(end.contains("not safely"), "world {seed}: {end}");
        }
        trials.push(shoal::trials::run_scenario(s, &mut Stepper::new()).unwrap());
    }
    assert!(
        unsafe_arrivals > 0,
        "no patrol touched: the test has nothing to check"
    );
    let stats = shoal::trials::Stats::of(&trials);
    let safe = trials
        .iter()
        .filter(|t| t.outcome == Outcome::Arrived)
        .count();
    assert_eq!(stats.arrived, safe);
    assert_eq!(stats.arrived_unsafe, unsafe_arrivals);
    assert_eq!(stats.success_rate, safe as f64 / trials.len() as f64);
}

/// Unicycles in random worlds (every layout, 2 to 32 AUVs) arrive at the point mass's rate, form
/// without circling their key points (forming takes them about as long), and never touch; and on
/// the presets no seed ends in a stall the turning made.
#[test]
fn unicycles_arrive_at_the_point_masss_rate_and_form_without_circling() {
    let batch = |vehicle: Vehicle| {
        shoal::trials::run_many(
            3001,
            150,
            2,
            |_| {},
            |seed| {
                let mut s = shoal::worlds::random_world(seed);
                s.version = 2;
                s.vehicle = vehicle;
                Ok(s)
            },
        )
        .unwrap()
    };
    let (uni, mass) = (batch(Vehicle::UNICYCLE), batch(Vehicle::PointMass));
    let arrived =
        |ts: &[shoal::trials::Trial]| ts.iter().filter(|t| t.outcome == Outcome::Arrived).count();
    let (a, b) = (arrived(&uni), arrived(&mass));
    assert!(
        a * 100 >= 97 * uni.len() && a + 3 >= b,
        "unicycles {a}, point masses {b} of 150"
    );
    let median = |ts: &[shoal::trials::Trial]| {
        let mut v: Vec<u64> = ts.iter().map(|t| t.form_ticks).collect();
        v.sort_unstable();
        v[v.len() / 2]
    };
    let (fu, fm) = (median(&uni), median(&mass));
    assert!(
        fu <= 2 * fm + 60,
        "forming: unicycles {fu} ticks, point masses {fm}"
    );
    assert!(uni.iter().all(|t| t.collisions + t.auv_contacts == 0));
    for name in ["paper", "slalom", "triangle"] {
        let mut s = preset(name).unwrap();
        s.version = 2;
        s.vehicle = Vehicle::UNICYCLE;
        let ts = shoal::trials::run_batch(&s, 1, 60, 2, |_| {}).unwrap();
        let stalled: Vec<u64> = (ts.iter())
            .filter(|t| t.outcome != Outcome::Arrived)
            .map(|t| t.seed)
            .collect();
        assert!(
            stalled.is_empty(),
            "{name}: seeds {stalled:?} did not arrive"
        );
    }
}
