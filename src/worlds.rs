//! Random worlds, for trials and tests: worlds nobody tuned, each named by its seed.
//!
//! A world is built from its own seeded generator, so `random_world(s)` is the same world on every
//! machine. Its parts, drawn in this order:
//!
//! - a rectangle 100–160 m wide and 60–100 m high; the leader's start in the left fifth, the goal in
//!   the right fifth, at any height away from the edges;
//! - 2 to 32 AUVs in any built-in shape, starting at random in a box behind the leader;
//! - one of three layouts: a **gap** (two obstacles of any kind and rotation facing each other across
//!   the straight line from start to goal, 1.2 to 15 m apart), a **field** (3 to 16 obstacles of
//!   every kind, star-shaped polygons among them, concave ones too, anywhere between start and goal),
//!   or a gap inside a field;
//! - every obstacle kept clear of the start box, and of the goal by the formation's extent plus `Q*`
//!   (room to form the shape there; an obstacle that would cover either is drawn again, at most 32
//!   times, then left out).
//!
//! The parameters are the engine's defaults: the worlds test the method as a user meets it.

use crate::formation::{Shape, SHAPE_NAMES};
use crate::geometry::{Bounds, Planar, Vec2};
use crate::obstacle::{Obstacle, Prepared};
use crate::params::Params;
use crate::rng::SimRng;
use crate::scenario::{Scenario, Start, Tracker, VERSION};

/// The layouts a random world may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Two obstacles facing each other across the line from start to goal.
    Gap,
    /// Scattered obstacles.
    Field,
    /// A gap inside a field.
    GapInField,
}

impl Layout {
    /// The layout's name.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Gap => "gap",
            Layout::Field => "field",
            Layout::GapInField => "gap-in-field",
        }
    }
}

/// Narrowest and widest gap of the gap layouts, m.
pub const GAP_RANGE: (f64, f64) = (1.2, 15.0);
/// Fewest and most AUVs.
pub const AGENT_RANGE: (usize, usize) = (2, 32);

fn pick<T: Copy>(rng: &mut SimRng, items: &[T]) -> T {
    let k = ((rng.uniform() * items.len() as f64) as usize).min(items.len() - 1);
    items[k]
}

fn count(rng: &mut SimRng, lo: usize, hi: usize) -> usize {
    lo + ((rng.uniform() * (hi - lo + 1) as f64) as usize).min(hi - lo)
}

/// An obstacle of a random kind, size and rotation, centred at the origin.
fn random_obstacle(rng: &mut SimRng, size: f64) -> Obstacle {
    let angle = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
    match count(rng, 0, 4) {
        0 => Obstacle::Circle {
            center: Vec2::ZERO,
            radius: size * rng.range(0.4, 1.0),
        },
        1 => Obstacle::Ellipse {
            center: Vec2::ZERO,
            semi_axes: Vec2::new(size, size * rng.range(0.2, 1.0)),
            angle,
        },
        2 => Obstacle::Rectangle {
            center: Vec2::ZERO,
            size: Vec2::new(2.0 * size, 2.0 * size * rng.range(0.15, 1.0)),
            angle,
        },
        3 => {
            // Star-shaped: radii vary around the centre, so the outline is often concave.
            let n = count(rng, 5, 10);
            let vertices = (0..n)
                .map(|k| {
                    let a = angle + std::f64::consts::TAU * k as f64 / n as f64;
                    Vec2::from_heading(a) * (size * rng.range(0.35, 1.0))
                })
                .collect();
            Obstacle::Polygon { vertices }
        }
        _ => {
            // A cup: a U of three bars, open on one side (a trap for the field when it faces the
            // formation).
            let (w, t) = (size, (0.25 * size).max(0.6));
            let local = [
                Vec2::new(-w, -w),
                Vec2::new(w, -w),
                Vec2::new(w, w),
                Vec2::new(w - t, w),
                Vec2::new(w - t, -w + t),
                Vec2::new(-w + t, -w + t),
                Vec2::new(-w + t, w),
                Vec2::new(-w, w),
            ];
            Obstacle::Polygon {
                vertices: local.iter().map(|v| v.rotated_by(angle)).collect(),
            }
        }
    }
}

/// A random world; the same seed gives the same world everywhere.
pub fn random_world(seed: u64) -> Scenario {
    random_world_with(seed).0
}

/// A random world and its layout.
pub fn random_world_with(seed: u64) -> (Scenario, Layout) {
    let mut rng = SimRng::new(seed ^ 0x5157_4f52_4c44_5321);
    let (w, h) = (rng.range(100.0, 160.0), rng.range(60.0, 100.0));
    let leader = Vec2::new(rng.range(12.0, 0.2 * w), rng.range(0.25 * h, 0.75 * h));
    let goal = Vec2::new(rng.range(0.8 * w, w - 8.0), rng.range(0.2 * h, 0.8 * h));
    let agents = count(&mut rng, AGENT_RANGE.0, AGENT_RANGE.1);
    let shape = Shape::from_name(pick(&mut rng, SHAPE_NAMES)).unwrap_or_default();
    let layout = pick(&mut rng, &[Layout::Gap, Layout::Field, Layout::GapInField]);
    let params = Params::default();
    let half = 6.0 + (agents as f64).sqrt();
    let start = Start {
        leader,
        heading: None,
        area_center: leader - (goal - leader).unit_or_zero() * (half - 2.0),
        area_half: Vec2::new(half, half),
        positions: None,
    };
    let mut s = Scenario {
        version: VERSION,
        name: format!("random-{seed}"),
        description: format!(
            "A random world (seed {seed}): {} layout, {agents} AUVs in the {} shape.",
            layout.name(),
            shape.name()
        ),
        seed,
        agents,
        shape,
        tracker: Tracker::Pso,
        start,
        goal,
        obstacles: Vec::new(),
        bounds: Bounds {
            min: Vec2::ZERO,
            max: Vec2::new(w, h),
        },
        drawn: None,
        params,
        current: None,
        motions: Vec::new(),
        failures: Vec::new(),
        vehicle: crate::vehicle::Vehicle::PointMass,
    };
    if layout != Layout::Gap {
        let n = count(&mut rng, 3, 16);
        for _ in 0..n {
            place(&mut s, &mut rng, |rng, s| {
                let size = rng.range(1.0, 8.0);
                let at = Vec2::new(
                    rng.range(0.25 * w, 0.75 * w),
                    rng.range(5.0, s.bounds.max.y - 5.0),
                );
                vec![random_obstacle(rng, size).translated(at)]
            });
        }
    }
    if layout != Layout::Field {
        place(&mut s, &mut rng, |rng, s| {
            let t = rng.range(0.35, 0.65);
            let at = s.start.leader.lerp_monotonic(s.goal, t);
            let across = (s.goal - s.start.leader).unit_or_zero().perp();
            let gap = rng.range(GAP_RANGE.0, GAP_RANGE.1);
            [1.0, -1.0]
                .iter()
                .map(|&side| {
                    let size = rng.range(4.0, 12.0);
                    let o = random_obstacle(rng, size);
                    // The obstacle's extent towards the gap, so its surface sits gap/2 from the line.
                    let reach = Prepared::new(&o).support(across * -side);
                    o.translated(at + across * (side * (0.5 * gap + reach)))
                })
                .collect()
        });
    }
    (s, layout)
}

/// Whether obstacle `o` (prepared `p`) reaches into the box of centre `c` and half size `h`.
fn covers_box(c: Vec2, h: Vec2, o: &Obstacle, p: &Prepared) -> bool {
    let corners = [
        c + Vec2::new(-h.x, -h.y),
        c + Vec2::new(h.x, -h.y),
        c + Vec2::new(h.x, h.y),
        c + Vec2::new(-h.x, h.y),
    ];
    let inside_box = |q: Vec2| (q - c).abs().cmplt(h).all();
    corners.iter().any(|q| p.distance(*q) < 0.0)
        || inside_box(o.center())
        || p.distance(c) < h.x.max(h.y)
}

/// Fewest and most AUVs of a crowded world.
pub const CROWD_RANGE: (usize, usize) = (2, 1000);

/// A crowded world (`trials --worlds crowded`): the random world of `seed` with 2 to 1,000 AUVs (as
/// many worlds in each decade of N), its start box and world grown for them
/// ([`Scenario::set_agents`]; the obstacles the grown box would cover left out), and 1 to 4 circles
/// near the goal over key points of the formation there, the goal itself clear by two hulls.
pub fn crowded_world(seed: u64) -> Scenario {
    let mut s = random_world(seed);
    let mut rng = SimRng::new(seed ^ 0x4352_4f57_4445_4421);
    let (lo, hi) = (CROWD_RANGE.0 as f64, CROWD_RANGE.1 as f64);
    let n = libm::round(lo * libm::pow(hi / lo, rng.uniform())) as usize;
    s.set_agents(n.clamp(CROWD_RANGE.0, CROWD_RANGE.1));
    s.name = format!("crowded-{seed}");
    let r = s.params.auv_radius;
    let (c, h) = (
        s.start.area_center,
        s.start.area_half + Vec2::splat(2.0 * r + 1.0),
    );
    s.obstacles
        .retain(|o| !covers_box(c, h, o, &Prepared::new(o)));
    let mut offsets = Vec::new();
    s.shape.offsets_into(s.agents, s.pitch(), &mut offsets);
    let heading = s.initial_heading();
    for _ in 0..count(&mut rng, 1, 4) {
        let k = count(&mut rng, 1, s.agents.max(2) - 1).min(s.agents - 1);
        let jitter = Vec2::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
        let center = s.goal + offsets[k].rotated_by(heading) + jitter;
        let radius = rng.range(0.8, 2.5);
        if center.distance(s.goal) - radius < 4.0 * r {
            continue;
        }
        let mut next = s.clone();
        next.obstacles.push(Obstacle::Circle { center, radius });
        if next.validate().is_ok() {
            s = next;
        }
    }
    s.description = format!(
        "A crowded world (seed {seed}): {} AUVs in the {} shape, {} obstacles, clutter at the goal.",
        s.agents,
        s.shape.name(),
        s.obstacles.len()
    );
    s
}

/// Adds what `make` draws, when it keeps the start box and the goal clear and the scenario stays
/// valid; tries at most 32 times.
fn place(
    s: &mut Scenario,
    rng: &mut SimRng,
    mut make: impl FnMut(&mut SimRng, &Scenario) -> Vec<Obstacle>,
) {
    let r = s.params.auv_radius;
    let box_corner = s.start.area_half + Vec2::splat(2.0 * r + 1.0);
    // Room for the formation at the goal: its whole shape, with Q* around it.
    let mut offsets = Vec::new();
    s.shape.offsets_into(s.agents, s.pitch(), &mut offsets);
    let extent = offsets.iter().map(|o| o.length()).fold(0.0, f64::max);
    let room = extent + r + s.params.influence_distance;
    for _ in 0..32 {
        let new = make(rng, s);
        let clear = new.iter().all(|o| {
            let p = Prepared::new(o);
            // Clear of the start box and of the goal.
            !covers_box(s.start.area_center, box_corner, o, &p)
                && p.distance(s.goal) > room
                && p.distance(s.start.leader) > 2.0 * r
        });
        if !clear {
            continue;
        }
        let mut next = s.clone();
        next.obstacles.extend(new.iter().cloned());
        if next.validate().is_ok() {
            *s = next;
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worlds_are_valid_varied_and_repeatable() {
        let mut layouts = [0usize; 3];
        let mut kinds = std::collections::BTreeSet::new();
        for seed in 0..200 {
            let (s, layout) = random_world_with(seed);
            s.validate().unwrap();
            assert_eq!(random_world(seed), s, "seed {seed} is not repeatable");
            layouts[layout as usize] += 1;
            assert!((AGENT_RANGE.0..=AGENT_RANGE.1).contains(&s.agents));
            for o in &s.obstacles {
                kinds.insert(o.kind());
                let p = Prepared::new(o);
                assert!(p.distance(s.goal) > 2.0 * s.params.auv_radius);
                assert!(p.distance(s.start.area_center) > 0.0);
            }
        }
        assert!(layouts.iter().all(|&n| n > 30), "{layouts:?}");
        assert_eq!(kinds.len(), 4, "{kinds:?}");
    }

    #[test]
    fn a_gap_is_as_wide_as_drawn() {
        // Across the line from start to goal, between the two gap obstacles.
        for seed in 0..100 {
            let (s, layout) = random_world_with(seed);
            if layout != Layout::Gap || s.obstacles.len() != 2 {
                continue;
            }
            let a = Prepared::new(&s.obstacles[0]);
            let b = Prepared::new(&s.obstacles[1]);
            let across = (s.goal - s.start.leader).unit_or_zero().perp();
            let (sa, sb) = (a.support(-across), b.support(across));
            let width = -(sa + sb);
            assert!(
                width >= GAP_RANGE.0 - 1e-9 && width <= GAP_RANGE.1 + 1e-9,
                "seed {seed}: {width}"
            );
        }
    }
}
