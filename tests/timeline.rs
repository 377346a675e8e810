//! The timeline: a run taken back to any tick it reached is the run a fresh world stepped
//! to that tick would be, bit for bit; an edit is replayed exactly; an edit after a scrub starts a
//! branch; memory stays bounded however long the run.

use shoal::{preset, Scenario, Session, Stepper, World};

fn fresh_hash(s: &Scenario, ticks: u64) -> u64 {
    let mut w = World::new(s.clone()).unwrap();
    let mut st = Stepper::new();
    while w.tick() < ticks && !w.is_done() {
        st.step(&mut w);
    }
    w.hash()
}

/// Moves the goal up 0.5 m, as the keyboard does.
fn nudge_goal(s: &mut Session) {
    while s.describe() != "goal" {
        s.select_next();
    }
    s.key("ArrowUp", false).unwrap();
}

#[test]
fn a_scrub_lands_on_the_fresh_run_at_that_tick() {
    for name in ["paper", "leader-failure", "moving-obstacles"] {
        let s = preset(name).unwrap();
        let mut session = Session::new(s.clone()).unwrap();
        session.step(700);
        let end = session.world().hash();
        assert_eq!(session.timeline_span(), (0, 700));
        for t in [0, 1, 63, 64, 65, 300, 431, 700, 123] {
            session.scrub(t);
            assert_eq!(session.world().tick(), t, "{name}");
            assert_eq!(session.world().hash(), fresh_hash(&s, t), "{name} at {t}");
        }
        // Forward again from a scrub: the same run.
        session.scrub(250);
        session.step(450);
        assert_eq!(session.world().hash(), end, "{name}");
        // Past the span, the furthest tick.
        session.scrub(10_000);
        assert_eq!(session.world().tick(), 700);
    }
}

#[test]
fn edits_replay_exactly_and_an_edit_after_a_scrub_starts_a_branch() {
    let mut s = Session::from_preset("paper").unwrap();
    s.step(200);
    s.select_next();
    s.key("ArrowUp", true).unwrap();
    s.step(100);
    let at_300 = s.world().hash();
    s.step(100);
    s.scrub(300);
    assert_eq!(
        s.world().hash(),
        at_300,
        "the edit at tick 200 was replayed"
    );
    s.scrub(150);
    // Before the edit: the obstacle where it was.
    let before = s.world().obstacle(0).unwrap().center();
    s.scrub(250);
    assert_ne!(s.world().obstacle(0).unwrap().center(), before);
    // An edit now drops the later history.
    s.key("ArrowDown", true).unwrap();
    assert_eq!(s.timeline_span(), (0, 250));
    s.step(50);
    assert_ne!(s.world().hash(), at_300);
    // The trajectory log forgot the dropped ticks too.
    let csv = s.trajectory_csv();
    let last: u64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(last, 300);
}

#[test]
fn a_long_run_keeps_few_snapshots_and_still_scrubs_exactly() {
    // The benchmark's world: its goal 100 km away, so the run goes on for as long as it is stepped.
    let sc = shoal::scenario::bench_scenario(12, 2).unwrap();
    let mut s = Session::new(sc.clone()).unwrap();
    for k in 0..100 {
        s.step(300);
        if k % 10 == 0 {
            // An edit now and then (the goal nudged), each replayed exactly when scrubbed past.
            nudge_goal(&mut s);
        }
    }
    let (lo, hi) = s.timeline_span();
    assert_eq!(lo, 0);
    assert!(hi >= 1000, "{hi}");
    assert!(s.timeline_len() <= shoal::session::MAX_SNAPSHOTS);
    assert!(hi == 30_000 && lo <= 3_000, "{lo}..{hi}");
    // Scrubs land where the run was: its hash at each tick, recorded on a second run the same way.
    let mut twin = Session::new(sc).unwrap();
    let mut at = std::collections::BTreeMap::new();
    for k in 0..100 {
        twin.step(300);
        at.insert(twin.world().tick(), twin.world().hash());
        if k % 10 == 0 {
            nudge_goal(&mut twin);
        }
    }
    for t in [29_700, 15_000, 9_000, 3_300] {
        s.scrub(t);
        assert_eq!(Some(&s.world().hash()), at.get(&t), "at {t}");
    }
}

#[test]
fn the_camera_zooms_about_the_pointer_and_edits_still_hit_in_world_coordinates() {
    use shoal::Vec2;
    let mut s = Session::from_preset("paper").unwrap();
    s.step(50);
    let px = Vec2::new(300.0, 200.0);
    let at = s.view().world(px);
    let fit = s.view().scale;
    s.zoom_at(px, 3.0);
    assert!((s.view().scale - 3.0 * fit).abs() < 1e-9);
    assert!(
        s.view().world(px).distance(at) < 1e-9,
        "the point under the pointer stays"
    );
    s.pan(-40.0, 25.0);
    // Drag obstacle 1 by 30 px right: it moves 30 px / scale metres, under the pointer.
    let c = s.world().obstacle(1).unwrap().center();
    let from = s.view().px(c);
    s.pointer_down(from);
    s.pointer_move(from + Vec2::new(30.0, 0.0)).unwrap();
    s.pointer_up();
    let moved = s.world().obstacle(1).unwrap().center() - c;
    assert!(
        (moved.x - 30.0 / s.view().scale).abs() < 1e-9 && moved.y.abs() < 1e-9,
        "{moved:?}"
    );
    // A drag on open water pans: the world point under the pointer follows it.
    let water = Vec2::new(20.0, 20.0);
    let w0 = s.view().world(water);
    s.pointer_down(water);
    s.pointer_move(water + Vec2::new(50.0, 10.0)).unwrap();
    s.pointer_up();
    assert!(s.view().world(water + Vec2::new(50.0, 10.0)).distance(w0) < 1e-9);
    // Following puts the leader key point at the middle; Fit world shows it all again.
    s.set_follow(true);
    let mid = s.view().px(s.world().leader_key());
    let (w, h) = s.size();
    assert!((mid - Vec2::new(w / 2.0, h / 2.0)).length() < 1e-9);
    s.fit_world();
    assert_eq!(s.view().scale, fit);
    // Hostile numbers change nothing.
    s.zoom_at(Vec2::new(f64::NAN, 0.0), 2.0);
    s.zoom_at(px, f64::INFINITY);
    s.pan(f64::NAN, 1.0);
    assert_eq!(s.view().scale, fit);
}
