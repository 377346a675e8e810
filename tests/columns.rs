//! Passing a gap as the widest column that fits (docs/METHOD.md §2): random walls across the paper's
//! world with a gap of random width and depth, random shapes and swarms. Every run arrives with no
//! collision and no contact; the column that passed the gap has the most lanes the gap holds (and no
//! more), and the switch names the width it was decided on. Hundreds and a thousand pass too.

use shoal::formation::{lanes_for, needed_width, Shape, SHAPE_NAMES};
use shoal::mission::{Reason, Stepper, World};
use shoal::rng::SimRng;
use shoal::scenario::{preset, Scenario};
use shoal::{Obstacle, Outcome, Vec2};

/// A world for `n` AUVs in `shape` (the paper's parameters) with a wall across it, a gap of `width`
/// in it, `depth` thick: room before the wall and after it for the whole formation and Q* more, and
/// across it for the formation twice over.
fn gap_world(width: f64, depth: f64, n: usize, shape: Shape, seed: u64) -> Scenario {
    let mut s = preset("paper").unwrap();
    s.seed = seed;
    s.shape = shape;
    let mut o = Vec::new();
    s.shape.offsets_into(n, s.params.spacing, &mut o);
    let (lo, hi) = o
        .iter()
        .fold((Vec2::ZERO, Vec2::ZERO), |(a, b), p| (a.min(*p), b.max(*p)));
    let room = (hi - lo) + Vec2::splat(2.0 * s.params.auv_radius + s.params.influence_distance);
    let across = (2.0 * room.y).max(60.0);
    let start = room.x + 10.0;
    let wall = start + room.x + 20.0;
    let goal = wall + depth / 2.0 + room.x + 20.0;
    s.bounds.min = Vec2::ZERO;
    s.bounds.max = Vec2::new(goal + 10.0, across);
    let mid = across / 2.0;
    s.start.leader = Vec2::new(start, mid);
    s.start.area_center = Vec2::new(start - room.x / 2.0, mid);
    s.goal = Vec2::new(goal, mid);
    s.set_agents(n);
    let (top, bottom) = (mid + width / 2.0, mid - width / 2.0);
    s.obstacles = vec![
        Obstacle::Rectangle {
            center: Vec2::new(wall, (top + across) / 2.0),
            size: Vec2::new(depth, across - top),
            angle: 0.0,
        },
        Obstacle::Rectangle {
            center: Vec2::new(wall, bottom / 2.0),
            size: Vec2::new(depth, bottom),
            angle: 0.0,
        },
    ];
    s
}

#[test]
fn a_gap_is_passed_by_the_widest_column_it_holds() {
    let mut lanes_seen = std::collections::BTreeSet::new();
    let mut failed = Vec::new();
    for case in 0..200u64 {
        let mut rng = SimRng::new(1000 + case);
        let width = rng.range(3.0, 30.0);
        let depth = rng.range(2.0, 20.0);
        let n = 5 + (rng.uniform() * 60.0) as usize;
        let shape = Shape::from_name(SHAPE_NAMES[(rng.uniform() * 8.0) as usize % 8]).unwrap();
        let s = gap_world(width, depth, n, shape.clone(), case + 1);
        let (p, pitch) = (s.params.clone(), s.pitch());
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        let what = format!(
            "case {case}: {} × {n}, gap {width:.1} m × {depth:.1} m",
            shape.name()
        );
        if w.outcome() != Outcome::Arrived || w.collisions() + w.auv_contacts() > 0 {
            failed.push(format!(
                "{what}: {} after {} ticks, {} collisions, {} contacts",
                w.outcome().name(),
                w.tick(),
                w.collisions(),
                w.auv_contacts()
            ));
            continue;
        }
        // The narrowest column of the run is the one that went through the gap.
        let narrowest = w
            .events()
            .iter()
            .filter_map(|e| match e.reason {
                Reason::Collapse { width, lanes, .. } => Some((lanes, width)),
                _ => None,
            })
            .min_by_key(|c| c.0);
        let Some((lanes, measured)) = narrowest else {
            // No switch: only the line, or a formation that fits the gap whole, goes through as it is.
            let wide = needed_width(2, pitch, p.auv_radius, p.width_margin);
            assert!(shape == Shape::Line || width > wide, "{what}: no column");
            continue;
        };
        lanes_seen.insert(lanes);
        let fit = lanes_for(n, width, pitch, p.auv_radius, p.width_margin);
        assert!(
            lanes == 1 || needed_width(lanes, pitch, p.auv_radius, p.width_margin) <= width,
            "{what}: {lanes} lanes do not fit"
        );
        assert!(lanes + 1 >= fit, "{what}: {lanes} lanes where {fit} fit");
        assert!(
            (measured - width).abs() < 0.5 || lanes == fit,
            "{what}: measured {measured:.2} m"
        );
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
    // The cases span the line and wider columns.
    assert!(
        lanes_seen.contains(&1) && lanes_seen.len() >= 3,
        "{lanes_seen:?}"
    );
}

#[test]
fn the_papers_four_auvs_pass_the_gap_in_line() {
    let mut w = World::new(preset("paper").unwrap()).unwrap();
    Stepper::new().run_to_end(&mut w);
    let lanes: Vec<usize> = w
        .events()
        .iter()
        .filter_map(|e| match e.reason {
            Reason::Collapse { lanes, .. } => Some(lanes),
            _ => None,
        })
        .collect();
    assert_eq!(lanes, [1]);
    assert!(w.events().iter().any(|e| e.shape == Shape::Line));
}

/// Swarms of 100 to 256 through random gaps: every one arrives, none collides, none touches.
#[test]
fn hundreds_pass_random_gaps() {
    let (mut late, mut touched) = (Vec::new(), Vec::new());
    for case in 0..24u64 {
        let mut rng = SimRng::new(5000 + case);
        let width = rng.range(3.0, 40.0);
        let depth = rng.range(2.0, 20.0);
        let n = 100 + (rng.uniform() * 157.0) as usize;
        let shape = Shape::from_name(SHAPE_NAMES[(rng.uniform() * 8.0) as usize % 8]).unwrap();
        let mut w = World::new(gap_world(width, depth, n, shape.clone(), case + 1)).unwrap();
        Stepper::new().run_to_end(&mut w);
        let what = format!("case {case}: {} × {n}, gap {width:.1} m", shape.name());
        assert_eq!(w.collisions(), 0, "{what}");
        if w.outcome() != Outcome::Arrived {
            late.push(format!("{what}: {}", w.outcome().name()));
        }
        if w.auv_contacts() > 0 {
            touched.push(format!("{what}: {} contacts", w.auv_contacts()));
        }
    }
    assert!(late.is_empty(), "{late:?}");
    assert!(touched.is_empty(), "{touched:?}");
}

/// A thousand AUVs through random gaps 10 to 40 m wide (a column of several lanes, several hundred
/// metres long): each arrives, none collides, none touches.
#[test]
fn a_thousand_pass_random_gaps() {
    for case in 0..2u64 {
        let mut rng = SimRng::new(9000 + case);
        let width = rng.range(10.0, 40.0);
        let depth = rng.range(2.0, 20.0);
        let shape = Shape::from_name(SHAPE_NAMES[(rng.uniform() * 8.0) as usize % 8]).unwrap();
        let mut w = World::new(gap_world(width, depth, 1000, shape.clone(), case + 1)).unwrap();
        Stepper::new().run_to_end(&mut w);
        let what = format!("case {case}: {} × 1000, gap {width:.1} m", shape.name());
        assert_eq!(w.outcome(), Outcome::Arrived, "{what}");
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "{what}");
    }
}

/// A gap slanted to the way (its walls turned 0.2 to 0.7 rad): the column has no more lanes than
/// the gap's own width holds (measured across the gap, not across the heading, where it looks wider
/// by 1 / cos of the slant), and the run arrives without a touch.
#[test]
fn a_slanted_gap_gets_no_more_lanes_than_its_width_holds() {
    let mut wide_enough = 0;
    for case in 0..16u64 {
        let mut rng = SimRng::new(7000 + case);
        let width = rng.range(6.0, 16.0);
        let slant = rng.range(0.2, 0.7) * if case % 2 == 0 { 1.0 } else { -1.0 };
        let n = 30 + (rng.uniform() * 70.0) as usize;
        let mut s = gap_world(width, 3.0, n, Shape::Rigid, case + 1);
        let (across, wall) = (s.bounds.max.y, s.obstacles[0].center().x);
        let mid = across / 2.0;
        let up = Vec2::new(-libm::sin(slant), libm::cos(slant));
        let long = 2.0 * (mid - width / 2.0) / libm::cos(slant);
        let c = Vec2::new(wall, mid);
        s.obstacles = [1.0, -1.0]
            .map(|side| Obstacle::Rectangle {
                center: c + up * (side * (width / 2.0 + long / 2.0)),
                size: Vec2::new(3.0, long),
                angle: slant,
            })
            .to_vec();
        let (p, pitch) = (s.params.clone(), s.pitch());
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        let what = format!("case {case}: {n} AUVs, gap {width:.1} m slanted {slant:.2} rad");
        let through = w
            .events()
            .iter()
            .filter_map(|e| match e.reason {
                Reason::Collapse { lanes, .. } => Some(lanes),
                _ => None,
            })
            .min()
            .unwrap_or(0);
        assert!(
            through <= 1
                || needed_width(through, pitch, p.auv_radius, p.width_margin) <= 1.01 * width,
            "{what}: {through} lanes"
        );
        if lanes_for(n, width, pitch, p.auv_radius, p.width_margin) > 1 {
            wide_enough += 1;
        }
        assert_eq!(w.outcome(), Outcome::Arrived, "{what}");
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "{what}");
    }
    assert!(wide_enough >= 8, "only {wide_enough} gaps hold a column");
}
