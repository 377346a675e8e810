//! Direct manipulation: the selected obstacle's resize handle scales it about its centre
//! by how much farther the pointer is, its rotate handle turns it by the angle the pointer swept,
//! a polygon's vertex follows the pointer; a refused change leaves it as it was; random drags never
//! make an invalid obstacle.

use shoal::rng::SimRng;
use shoal::session::{Handle, Pick};
use shoal::{Obstacle, Planar, Session, Vec2};

/// A session with one selected obstacle of `kind`, paused at tick 0.
fn with(kind: &str) -> (Session, usize) {
    let mut s = Session::from_preset("sandbox").unwrap();
    s.add_obstacle(kind).unwrap();
    let Some(Pick::Obstacle(j)) = s.selected() else {
        panic!("selected")
    };
    (s, j)
}

fn handle(s: &Session, j: usize, h: Handle) -> Vec2 {
    s.handles(j)
        .into_iter()
        .find(|(k, _)| *k == h)
        .map(|(_, p)| p)
        .expect("the handle")
}

/// A drag from world point `from` to `to` through the pointer (in pixels), in a few moves.
fn drag(s: &mut Session, from: Vec2, to: Vec2) {
    let v = s.view();
    let (a, b) = (v.px(from), v.px(to));
    s.pointer_down(a);
    for k in 1..=4 {
        let _ = s.pointer_move(a + (b - a) * (k as f64 / 4.0));
    }
    s.pointer_up();
}

fn obstacle(s: &Session, j: usize) -> Obstacle {
    s.world().obstacle(j).unwrap().clone()
}

#[test]
fn the_resize_handle_scales_about_the_centre() {
    for kind in ["circle", "ellipse", "rectangle", "polygon"] {
        let (mut s, j) = with(kind);
        let before = obstacle(&s, j);
        let c = before.center();
        let h = handle(&s, j, Handle::Resize);
        let to = c + (h - c) * 1.5;
        drag(&mut s, h, to);
        let after = obstacle(&s, j);
        let want = before.scaled(1.5);
        let close = |a: &Obstacle, b: &Obstacle| {
            (a.center() - b.center()).length() < 1e-6
                && (handle_of(a) - handle_of(b)).length() < 1e-6
        };
        assert!(close(&after, &want), "{kind}: {after:?} against {want:?}");
        assert_eq!(
            s.selected(),
            Some(Pick::Obstacle(j)),
            "{kind}: the selection stays"
        );
        assert_eq!(
            s.recorded_edits(),
            2,
            "{kind}: the add and one drag (coalesced)"
        );
    }
}

/// The obstacle's far corner (for a polygon, the sum of its vertices): two obstacles with the same
/// centre and the same far corner have the same size and turn.
fn handle_of(o: &Obstacle) -> Vec2 {
    match o {
        Obstacle::Circle { center, radius } => *center + Vec2::splat(*radius),
        Obstacle::Ellipse {
            center,
            semi_axes,
            angle,
        } => *center + semi_axes.rotated_by(*angle),
        Obstacle::Rectangle {
            center,
            size,
            angle,
        } => *center + (*size * 0.5).rotated_by(*angle),
        Obstacle::Polygon { vertices } => vertices.iter().fold(Vec2::ZERO, |a, v| a + *v),
    }
}

#[test]
fn the_rotate_handle_turns_by_the_swept_angle() {
    for kind in ["ellipse", "rectangle", "polygon"] {
        let (mut s, j) = with(kind);
        let before = obstacle(&s, j);
        let c = before.center();
        let h = handle(&s, j, Handle::Rotate);
        // A quarter turn counter-clockwise about the centre.
        let to = c + (h - c).rotated_by(std::f64::consts::FRAC_PI_2);
        drag(&mut s, h, to);
        let want = before.rotated(std::f64::consts::FRAC_PI_2);
        let after = obstacle(&s, j);
        assert!(
            (handle_of(&after) - handle_of(&want)).length() < 1e-6,
            "{kind}: {after:?} against {want:?}"
        );
    }
    let (s, j) = with("circle");
    assert!(
        s.handles(j).iter().all(|(h, _)| *h != Handle::Rotate),
        "a circle has no rotate handle"
    );
}

#[test]
fn a_polygon_vertex_follows_the_pointer() {
    let (mut s, j) = with("polygon");
    let Obstacle::Polygon { vertices: before } = obstacle(&s, j) else {
        panic!()
    };
    let k = 1;
    let from = handle(&s, j, Handle::Vertex(k));
    assert_eq!(from, before[k]);
    let d = Vec2::new(1.5, -0.75);
    drag(&mut s, from, from + d);
    let Obstacle::Polygon { vertices: after } = obstacle(&s, j) else {
        panic!()
    };
    for (i, (a, b)) in after.iter().zip(&before).enumerate() {
        let moved = if i == k { d } else { Vec2::ZERO };
        assert!(
            (*a - *b - moved).length() < 1e-9,
            "vertex {i}: {a} from {b}"
        );
    }
}

#[test]
fn a_handle_drag_onto_an_auv_is_refused_and_random_drags_stay_valid() {
    // Grow an obstacle over the AUVs: refused, the obstacle as it was.
    let (mut s, j) = with("circle");
    let before = obstacle(&s, j);
    let c = before.center();
    let auv = s.world().positions()[0];
    let h = handle(&s, j, Handle::Resize);
    let Obstacle::Circle { radius, .. } = before else {
        panic!()
    };
    // (The handle is the box's corner: scaled by k, the radius is k·r.)
    let to = c + (h - c) * ((auv - c).length() * 1.2 / radius);
    let v = s.view();
    s.pointer_down(v.px(h));
    let refused = s.pointer_move(v.px(to));
    s.pointer_up();
    let why = refused
        .expect_err("growing over AUV 0 is refused")
        .to_string();
    assert!(why.contains("would sit on AUV"), "{why}");
    assert_eq!(obstacle(&s, j), before);
    // Random drags of random handles: every obstacle kept is valid, nothing is NaN.
    let mut rng = SimRng::new(5);
    for round in 0..200 {
        let kind = ["circle", "ellipse", "rectangle", "polygon"][round % 4];
        let (mut s, j) = with(kind);
        for _ in 0..6 {
            let hs = s.handles(j);
            let (_, p) = hs[(rng.uniform() * hs.len() as f64) as usize % hs.len()];
            let to = p + Vec2::new(rng.range(-30.0, 30.0), rng.range(-30.0, 30.0));
            drag(&mut s, p, to);
            s.step(3);
        }
        let o = obstacle(&s, j);
        o.validate("o").unwrap();
        assert!(s.world().positions().iter().all(|p| p.is_finite()));
    }
}
