//! Editing a running world (moving, resizing, adding and removing obstacles, moving the goal,
//! changing parameters): good edits take effect, bad ones are refused with a message and change
//! nothing, so the running scenario stays.

use shoal::mission::{Outcome, Stepper, World};
use shoal::scenario::preset;
use shoal::{Obstacle, Vec2};

fn paper_at(tick: u64) -> (World, Stepper) {
    let mut w = World::new(preset("paper").unwrap()).unwrap();
    let mut st = Stepper::new();
    while w.tick() < tick {
        st.step(&mut w);
    }
    (w, st)
}

#[test]
fn an_obstacle_dropped_on_an_auv_is_refused_and_nothing_changes() {
    let (mut w, mut st) = paper_at(100);
    let (mut reference, mut st2) = paper_at(100);
    let on_auv = Obstacle::Circle {
        center: w.positions()[2],
        radius: 1.0,
    };
    let e = w.set_obstacle(0, on_auv.clone()).unwrap_err().to_string();
    assert!(e.contains("obstacles[0]") && e.contains("AUV 2"), "{e}");
    let e = w.add_obstacle(on_auv).unwrap_err().to_string();
    assert!(e.contains("AUV 2"), "{e}");
    assert_eq!(w.scenario().obstacles, reference.scenario().obstacles);
    st.run_to_end(&mut w);
    st2.run_to_end(&mut reference);
    assert_eq!(
        w.hash(),
        reference.hash(),
        "a refused edit must not change the run"
    );
}

#[test]
fn moving_and_resizing_obstacles_changes_the_run() {
    let (mut w, mut st) = paper_at(100);
    let moved = w.scenario().obstacles[0]
        .translated(Vec2::new(0.0, 4.0))
        .scaled(0.8)
        .rotated(0.3);
    w.set_obstacle(0, moved.clone()).unwrap();
    assert_eq!(w.scenario().obstacles[0], moved);
    let j = w
        .add_obstacle(Obstacle::Circle {
            center: Vec2::new(70.0, 45.0),
            radius: 2.0,
        })
        .unwrap();
    assert_eq!(j, 2);
    w.remove_obstacle(1).unwrap();
    assert_eq!(w.obstacles().len(), 2);
    st.run_to_end(&mut w);
    assert_eq!(w.outcome(), Outcome::Arrived);
    assert_eq!(w.collisions(), 0);
    assert!(w
        .remove_obstacle(9)
        .unwrap_err()
        .to_string()
        .contains("no obstacle 9"));
}

#[test]
fn bad_parameters_and_goals_are_refused_and_the_run_goes_on() {
    let (mut w, mut st) = paper_at(50);
    let before = w.params().clone();
    let mut bad = before.clone();
    bad.v_max = 0.1;
    let e = w.set_params(bad).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("params.v_max"));
    assert_eq!(*w.params(), before);
    let e = w.set_goal(Vec2::new(50.0, 38.5)).unwrap_err().to_string();
    assert!(e.contains("covers the goal"), "{e}");
    assert_eq!(w.goal(), Vec2::new(90.0, 30.0));
    let mut good = before;
    good.step_len = 0.12;
    w.set_params(good).unwrap();
    w.set_goal(Vec2::new(92.0, 32.0)).unwrap();
    st.run_to_end(&mut w);
    assert_eq!(w.outcome(), Outcome::Arrived);
    assert!(w.leader_key().distance(Vec2::new(92.0, 32.0)) < 0.2);
}

#[test]
fn the_leaders_planned_path_reacts_to_a_drag_at_once() {
    let (mut w, _) = paper_at(60);
    let mut before = Vec::new();
    w.leader_preview(4000, &mut before);
    // From the start it reaches the goal through the gap, clear of both obstacles.
    assert_eq!(*before.last().unwrap(), w.goal());
    assert!(before.iter().all(|q| w
        .obstacles()
        .iter()
        .all(|o| o.body().distance(*q) > w.params().auv_radius)));
    let tick = w.tick();
    // Close the gap with a third obstacle: paused (no step), the plan changes.
    w.add_obstacle(Obstacle::Circle {
        center: Vec2::new(50.0, 30.0),
        radius: 2.0,
    })
    .unwrap();
    let mut after = Vec::new();
    w.leader_preview(4000, &mut after);
    assert_eq!(w.tick(), tick);
    assert_ne!(before, after);
    assert!(after
        .iter()
        .all(|q| w.obstacles()[2].body().distance(*q) > 0.0));
}
