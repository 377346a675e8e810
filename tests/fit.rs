//! Formations that fit the world (docs/SHAPES.md, docs/METHOD.md §2 and §5): the paper's world
//! with every N from 2 to 64 in every shape arrives with no collision and no contact between AUVs.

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
