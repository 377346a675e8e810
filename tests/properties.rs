//! Property tests over random scenarios: valid ones never panic, never produce NaN or Inf, and never
//! bring an AUV closer than `r_auv` to an obstacle, within `params::SAFE_ENVELOPE` (every option)
//! and across every accepted value of the safety parameters (`the_whole_accepted_range_is_safe`;
//! `tests/tunnelling.rs` aims long steps at thin obstacles); invalid ones are refused with a message
//! that names the field.

use proptest::prelude::*;
use shoal::mission::{Stepper, World};
use shoal::params::{Assignment, Kind, SAFE_ENVELOPE, TABLE};
use shoal::scenario::{preset, Scenario, Tracker};
use shoal::Planar;
use shoal::{Obstacle, Shape, Vec2};

fn envelope(field: &str) -> (f64, f64) {
    let e = SAFE_ENVELOPE.iter().find(|e| e.0 == field).unwrap();
    (e.1, e.2)
}

fn in_envelope(field: &'static str) -> impl Strategy<Value = f64> {
    let (lo, hi) = envelope(field);
    lo..=hi
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    let centre = (30.0..80.0f64, 5.0..55.0f64).prop_map(|(x, y)| Vec2::new(x, y));
    prop_oneof![
        (centre.clone(), 1.0..6.0f64)
            .prop_map(|(center, radius)| Obstacle::Circle { center, radius }),
        (centre.clone(), 1.0..8.0f64, 1.0..6.0f64, -3.2..3.2f64).prop_map(
            |(center, a, ratio, angle)| {
                Obstacle::Ellipse {
                    center,
                    semi_axes: Vec2::new(a, a / ratio),
                    angle,
                }
            }
        ),
        (centre.clone(), 1.0..10.0f64, 1.0..10.0f64, -3.2..3.2f64).prop_map(
            |(center, w, h, angle)| {
                Obstacle::Rectangle {
                    center,
                    size: Vec2::new(w, h),
                    angle,
                }
            }
        ),
        (centre, proptest::collection::vec(2.0..7.0f64, 5..10)).prop_map(|(c, radii)| {
            let n = radii.len();
            Obstacle::Polygon {
                vertices: radii
                    .iter()
                    .enumerate()
                    .map(|(k, r)| {
                        c + Vec2::from_heading(std::f64::consts::TAU * k as f64 / n as f64) * *r
                    })
                    .collect(),
            }
        }),
    ]
}

prop_compose! {
    fn scenario()(
        seed in any::<u64>(),
        agents in 1usize..=12,
        shape in 0usize..8,
        tracker in 0usize..3,
        obstacles in proptest::collection::vec(obstacle(), 0..=6),
        auv_radius in in_envelope("auv_radius"),
        spacing in in_envelope("spacing"),
        step_len in in_envelope("step_len"),
        vmax_ratio in in_envelope("v_max / step_len"),
        w in in_envelope("w"),
        c1 in in_envelope("c1"),
        c2 in in_envelope("c2"),
        eta in in_envelope("eta"),
        q in in_envelope("influence_distance"),
        k_rep in in_envelope("k_rep"),
        flags in any::<[bool; 8]>(),
    ) -> Scenario {
        let mut s = preset("paper").unwrap();
        s.seed = seed;
        s.agents = agents;
        s.shape = Shape::from_name(shoal::formation::SHAPE_NAMES[shape]).unwrap();
        s.tracker = [Tracker::Pso, Tracker::Som, Tracker::SomExclusive][tracker];
        s.obstacles = obstacles;
        let p = &mut s.params;
        p.auv_radius = auv_radius;
        p.spacing = spacing;
        p.step_len = step_len;
        p.v_max = vmax_ratio * step_len;
        p.w = w;
        p.c1 = c1;
        p.c2 = c2;
        p.eta = eta;
        p.influence_distance = q;
        p.k_rep = k_rep;
        p.ge_cui = flags[0];
        p.vortex = flags[1];
        p.escape = flags[2];
        p.trail = flags[3];
        p.morph_ticks = if flags[4] { 30 } else { 0 };
        p.width_aware = flags[5];
        p.assignment = if flags[6] { Assignment::Optimal } else { Assignment::Fixed };
        p.w_final = flags[7].then_some(0.4);
        p.max_ticks = 2500;
        s
    }
}

fn all_finite(w: &World) -> bool {
    w.positions()
        .iter()
        .chain(w.velocities())
        .chain(w.pbest())
        .chain(w.key_points())
        .all(|v| v.is_finite())
        && w.leader_key().is_finite()
        && w.heading().is_finite()
        && w.errors().iter().all(|e| e.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn valid_scenarios_stay_finite_and_clear(s in scenario()) {
        // Layouts that cover the goal or the start are refused, not run: that is validation's job.
        prop_assume!(s.validate().is_ok());
        let r = s.params.auv_radius;
        let mut w = World::new(s).unwrap();
        let mut st = Stepper::new();
        prop_assert!(all_finite(&w));
        while !w.is_done() {
            st.step(&mut w);
            prop_assert!(all_finite(&w), "non-finite state at tick {}", w.tick());
            prop_assert_eq!(w.sample().collisions, 0, "collision at tick {}, clearance {}", w.tick(), w.sample().min_clearance);
        }
        prop_assert!(w.min_clearance() >= r);
        prop_assert_eq!(w.quarantined(), 0);
    }

    #[test]
    fn out_of_range_parameters_are_refused_by_name(k in 0usize..TABLE.len(), below in any::<bool>(), by in 0.001..1000.0f64) {
        let (field, lo, hi) = match TABLE[k].kind {
            Kind::Real { lo, hi } | Kind::MaybeReal { lo, hi } => (TABLE[k].name, lo, hi),
            Kind::Count { lo, hi } => (TABLE[k].name, lo as f64, hi as f64),
            Kind::Switch | Kind::Choice { .. } => return Ok(()),
        };
        let mut v = serde_json::to_value(preset("paper").unwrap()).unwrap();
        v["params"][field] = if let Kind::Count { .. } = TABLE[k].kind {
            // Whole numbers stay whole; below 0 is a type error, not a range error.
            if below && lo < 1.0 {
                return Ok(());
            }
            let bad = if below { lo - 1.0 } else { hi + by.ceil() };
            serde_json::json!(bad as u64)
        } else {
            serde_json::json!(if below { lo - by } else { hi + by })
        };
        let e = Scenario::from_json(&v.to_string()).unwrap_err();
        prop_assert_eq!(e.field.as_deref(), Some(&*format!("params.{field}")), "{}", e);
    }

    #[test]
    fn broken_obstacles_are_refused_by_name(which in 0usize..4, value in -100.0..0.0f64) {
        let mut s = preset("paper").unwrap();
        let (o, field) = match which {
            0 => (Obstacle::Circle { center: Vec2::new(30.0, 50.0), radius: value }, "radius"),
            1 => (Obstacle::Ellipse { center: Vec2::new(30.0, 50.0), semi_axes: Vec2::new(2.0, value), angle: 0.0 }, "semi_axes[1]"),
            2 => (Obstacle::Rectangle { center: Vec2::new(30.0, 50.0), size: Vec2::new(value, 1.0), angle: 0.0 }, "size[0]"),
            _ => (Obstacle::Polygon { vertices: vec![Vec2::new(30.0, 50.0), Vec2::new(31.0, 50.0 + value * 0.0)] }, "vertices"),
        };
        s.obstacles.push(o);
        let e = Scenario::from_json(&s.to_json()).unwrap_err();
        let want = format!("obstacles[2].{field}");
        prop_assert_eq!(e.field.as_deref(), Some(&*want), "{}", e);
    }

    #[test]
    fn garbage_json_is_refused_with_a_position(cut in 1usize..400) {
        let text = preset("paper").unwrap().to_json();
        let cut = cut.min(text.len() - 1);
        let e = Scenario::from_json(&text[..cut]).unwrap_err().to_string();
        prop_assert!(e.contains("line") && e.contains("column"), "{}", e);
    }
}

/// Every accepted value, not only the envelope: the safety parameters drawn across their whole
/// accepted ranges (`params::TABLE`; log-uniform where a range spans decades), random obstacles and
/// options. What validation refuses is skipped; whatever runs never touches an obstacle (counted on
/// the swept steps) and stays finite.
/// Steps `w` to its end, every state finite.
fn run_finite(st: &mut Stepper, w: &mut World, case: u64) {
    while !w.is_done() {
        st.step(w);
        assert!(
            all_finite(w),
            "case {case}: non-finite at tick {}",
            w.tick()
        );
    }
}

#[test]
fn the_whole_accepted_range_is_safe() {
    use shoal::rng::SimRng;
    let range = |name: &str| match shoal::params::info(name).unwrap().kind {
        Kind::Real { lo, hi } | Kind::MaybeReal { lo, hi } => (lo, hi),
        _ => unreachable!(),
    };
    let draw = |rng: &mut SimRng, name: &str| {
        let (lo, hi) = range(name);
        if lo > 0.0 && hi / lo > 100.0 {
            libm::exp(rng.range(libm::log(lo), libm::log(hi)))
        } else {
            rng.range(lo, hi)
        }
    };
    let mut ran = 0;
    let mut st = Stepper::new();
    for case in 0..400u64 {
        let mut rng = SimRng::new(case);
        let mut s = preset("sandbox").unwrap();
        s.seed = case;
        s.agents = 1 + (rng.uniform() * 10.0) as usize;
        s.tracker = [Tracker::Pso, Tracker::Som, Tracker::SomExclusive][case as usize % 3];
        let p = &mut s.params;
        for name in [
            "auv_radius",
            "spacing",
            "step_len",
            "influence_distance",
            "k_rep",
            "d_min",
            "eta",
            "w",
        ] {
            let v = draw(&mut rng, name);
            *p = p.set(name, &v.to_string()).unwrap_or(p.clone());
        }
        let ratio = rng.range(1.5, 40.0);
        *p = p
            .set("v_max", &(ratio * p.step_len).to_string())
            .unwrap_or(p.clone());
        p.route = rng.uniform() < 0.5;
        p.max_ticks = 300;
        let k = (rng.uniform() * 8.0) as usize;
        s.obstacles = (0..k)
            .map(|_| {
                let center = Vec2::new(rng.range(20.0, 90.0), rng.range(5.0, 55.0));
                match (rng.uniform() * 3.0) as u32 {
                    0 => Obstacle::Circle {
                        center,
                        radius: rng.range(0.05, 6.0),
                    },
                    1 => {
                        let a = rng.range(0.5, 8.0);
                        Obstacle::Ellipse {
                            center,
                            semi_axes: Vec2::new(a, a * rng.range(0.011, 1.0)),
                            angle: rng.range(-3.0, 3.0),
                        }
                    }
                    _ => Obstacle::Rectangle {
                        center,
                        size: Vec2::new(rng.range(0.05, 10.0), rng.range(0.05, 10.0)),
                        angle: rng.range(-3.0, 3.0),
                    },
                }
            })
            .collect();
        let Ok(mut w) = World::new(s) else { continue };
        ran += 1;
        run_finite(&mut st, &mut w, case);
        assert_eq!(w.collisions(), 0, "case {case}: {:?}", w.params());
        assert!(w.min_clearance() >= w.params().auv_radius, "case {case}");
    }
    assert!(ran >= 150, "{ran} of 400 ran");
}

/// The moving world over its accepted ranges: currents of every kind from still water to faster
/// than `v_max`, up to three failures, either vehicle with limits drawn from their ranges, and up to
/// two obstacles moving at up to twice `v_max`. Whatever runs stays finite, ends with a reason,
/// never lets two hulls overlap, and never touches an obstacle unnamed: a touch happens only where a
/// moving obstacle ran into an AUV (a `run_into` note), never in a still world.
#[test]
fn the_moving_worlds_accepted_range_is_safe() {
    use shoal::current::Current;
    use shoal::mission::Reason;
    use shoal::motion::{Motion, Path};
    use shoal::rng::SimRng;
    use shoal::vehicle::{Failure, Vehicle};
    let mut st = Stepper::new();
    let (mut ran, mut overpowered) = (0, 0);
    for case in 0..160u64 {
        let mut rng = SimRng::new(case ^ 0x5eed);
        let mut s = preset("sandbox").unwrap();
        s.version = 2;
        s.seed = case;
        s.agents = 2 + (rng.uniform() * 8.0) as usize;
        s.params.max_ticks = 400;
        let v_max = s.params.v_max;
        let mid = Vec2::new(50.0, 30.0);
        let kind = Current::KINDS[(rng.uniform() * 4.0) as usize % 4];
        let speed = rng.range(0.0, 1.2) * v_max;
        s.current = Some(
            Current::example(kind, Vec2::new(speed, 0.0), mid)
                .unwrap()
                .with_flow(speed, rng.range(-3.1, 3.1)),
        );
        for k in 0..(rng.uniform() * 3.0) as usize {
            s.obstacles.push(Obstacle::Circle {
                center: Vec2::new(rng.range(30.0, 70.0), rng.range(10.0, 50.0)),
                radius: rng.range(0.5, 4.0),
            });
            if rng.uniform() < 0.7 {
                let c = s.obstacles[k].center();
                let path = Path::example(
                    Path::KINDS[(rng.uniform() * 4.0) as usize % 4],
                    c,
                    rng.range(0.0, 2.0) * v_max,
                )
                .unwrap();
                s.motions.push(Motion { obstacle: k, path });
            }
        }
        for k in 0..(rng.uniform() * 4.0) as usize {
            let auv = (rng.uniform() * s.agents as f64) as usize;
            s.failures.push(Failure {
                auv,
                step: 1 + (rng.uniform() * 300.0) as u64 + k as u64,
            });
        }
        if rng.uniform() < 0.5 {
            s.vehicle = Vehicle::Unicycle {
                turn_rate: libm::exp(rng.range(libm::log(1e-3), libm::log(std::f64::consts::PI))),
                accel: libm::exp(rng.range(libm::log(1e-4), libm::log(10.0))),
            };
        }
        let moving = !s.motions.is_empty();
        let Ok(mut w) = World::new(s) else { continue };
        ran += 1;
        run_finite(&mut st, &mut w, case);
        let named = |f: fn(&Reason) -> bool| w.events().iter().any(|e| f(&e.reason));
        assert!(
            !w.events().is_empty() && w.outcome().name() != "running",
            "case {case}"
        );
        assert_eq!(w.auv_contacts(), 0, "case {case}");
        if w.collisions() > 0 {
            assert!(moving, "case {case}: a touch in a still world");
            assert!(
                named(|r| matches!(r, Reason::RunInto { .. })),
                "case {case}: unnamed"
            );
        }
        if named(|r| matches!(r, Reason::Overpowered { .. })) {
            overpowered += 1;
        }
    }
    eprintln!("moving world cases: {ran} ran, {overpowered} overpowered");
    assert!(ran >= 100, "{ran} of 160 ran");
    assert!(overpowered > 0, "no case drew a current past v_max");
}
