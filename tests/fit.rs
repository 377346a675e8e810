//! Formations that fit the world (docs/SHAPES.md, docs/METHOD.md §2 and §5): the paper's world
//! with every N from 2 to 64 in every shape arrives with no collision and no contact between AUVs;
//! swarms of hundreds and a thousand do in open water, compact.

use shoal::formation::{Shape, SHAPE_NAMES};
use shoal::mission::{Stepper, World};
use shoal::scenario::preset;
use shoal::Outcome;

fn run_paper(shape: &Shape, n: usize) -> World {
    let mut s = preset("paper").unwrap();
    s.shape = shape.clone();
    s.set_agents(n);
    let mut w = World::new(s).unwrap();
    Stepper::new().run_to_end(&mut w);
    w
}

#[test]
fn the_papers_world_takes_every_n_to_64_in_every_shape() {
    let mut failed = Vec::new();
    for name in SHAPE_NAMES {
        let shape = Shape::from_name(name).unwrap();
        for n in 2..=64 {
            let w = run_paper(&shape, n);
            if w.outcome() != Outcome::Arrived || w.collisions() + w.auv_contacts() > 0 {
                failed.push(format!(
                    "{name} × {n}: {} after {} ticks, {} collisions, {} contacts",
                    w.outcome().name(),
                    w.tick(),
                    w.collisions(),
                    w.auv_contacts()
                ));
            }
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// Open water (the sandbox's world, grown for the start box as the page grows it): swarms of
/// hundreds and a thousand form, cross and arrive with no contact, their shape compact.
#[test]
fn swarms_in_open_water_arrive_without_contacts() {
    for (name, n) in [
        ("rigid", 100),
        ("ring", 256),
        ("triangle", 256),
        ("rigid", 1000),
    ] {
        let mut s = preset("sandbox").unwrap();
        s.shape = Shape::from_name(name).unwrap();
        s.set_agents(n);
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        assert_eq!(w.outcome(), Outcome::Arrived, "{name} × {n}");
        assert_eq!(w.collisions() + w.auv_contacts(), 0, "{name} × {n}");
        let x = w.positions();
        let c = x.iter().fold(shoal::Vec2::ZERO, |a, b| a + *b) / n as f64;
        let far = x.iter().map(|p| p.distance(c)).fold(0.0, f64::max);
        let bound = 1.5 * w.params().spacing * (n as f64).sqrt();
        assert!(
            far <= bound,
            "{name} × {n}: {far:.1} m from the centroid > {bound:.1}"
        );
    }
}
