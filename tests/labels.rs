//! Labels that never overlap: Fig. 3's phase labels, for many seeds and worlds, meet
//! neither each other nor a path; the AUV numbers of a crowded swarm never overlap.

use shoal::figures::fig3_scene;
use shoal::scene::{text_box, Layer, Prim, Scene};
use shoal::worlds::random_world;
use shoal::{preset, Vec2};

fn labels(sc: &Scene, keep: impl Fn(&str) -> bool) -> Vec<[Vec2; 2]> {
    sc.items
        .iter()
        .filter_map(|i| match &i.prim {
            Prim::Text {
                at,
                text,
                size,
                vertical: false,
                ..
            } if keep(text) => Some(text_box(*at, text, *size)),
            _ => None,
        })
        .collect()
}

fn disjoint(boxes: &[[Vec2; 2]]) -> bool {
    (0..boxes.len()).all(|i| {
        (0..i).all(|j| {
            let (a, b) = (boxes[i], boxes[j]);
            !(a[0].x < b[1].x && b[0].x < a[1].x && a[0].y < b[1].y && b[0].y < a[1].y)
        })
    })
}

#[test]
fn fig3_phase_labels_meet_neither_each_other_nor_a_path() {
    let mut worlds: Vec<_> = (1..=6)
        .map(|seed| {
            let mut s = preset("paper").unwrap();
            s.seed = seed;
            s
        })
        .collect();
    worlds.extend((0..6).map(|k| random_world(300 + k)));
    for (k, s) in worlds.iter().enumerate() {
        let sc = fig3_scene(s).unwrap();
        let boxes = labels(&sc, |t| t.contains("(t="));
        assert!(!boxes.is_empty(), "world {k}");
        assert!(disjoint(&boxes), "world {k}: labels overlap");
        let on_a_path = sc
            .items
            .iter()
            .filter(|i| i.layer == Layer::Paths)
            .filter_map(|i| match &i.prim {
                Prim::Path { points, .. } => Some(points),
                _ => None,
            })
            .flatten()
            .filter(|p| {
                boxes
                    .iter()
                    .any(|b| p.x > b[0].x && p.x < b[1].x && p.y > b[0].y && p.y < b[1].y)
            })
            .count();
        assert_eq!(on_a_path, 0, "world {k}: a label sits on a path");
    }
}

#[test]
fn auv_numbers_in_a_crowd_never_overlap() {
    for n in [8, 24, 64] {
        let mut s = shoal::Session::from_preset("sandbox").unwrap();
        s.set_agents(&n.to_string()).unwrap();
        s.step(30);
        let mut sc = Scene::default();
        s.scene_into(&mut sc);
        let boxes = labels(&sc, |t| t.parse::<usize>().is_ok());
        assert!(boxes.len() > n / 2, "{n} AUVs: {} numbers", boxes.len());
        assert!(disjoint(&boxes), "{n} AUVs: numbers overlap");
    }
}
