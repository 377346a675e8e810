//! The built-in presets (the paper's figures, the field's traps, the moving world) and the step
//! benchmark's scenario.

use super::{Scenario, Start, Tracker, VERSION};
use crate::current::Current;
use crate::error::Error;
use crate::formation::Shape;
use crate::geometry::{Bounds, Vec2};
use crate::motion::{Motion, Path};
use crate::obstacle::Obstacle;
use crate::params::Params;
use crate::vehicle::{Failure, Vehicle};

/// The built-in presets: `(name, what it shows)`.
pub const PRESETS: &[(&str, &str)] = &[
    ("paper", "The paper's Figs. 1 and 3: four AUVs form the rigid shape, become a line to pass the gap between an ellipse and a rectangle, and restore the shape after it."),
    ("triangle", "The paper's Fig. 5: the improved PSO forms the triangle from random starts; every error goes to zero."),
    ("som-failure", "The paper's Fig. 4: with SOM on the rigid shape one AUV wins two key points and hangs between them; switch the tracker to pso to see all converge."),
    ("local-minimum", "An APF trap: a cup-shaped obstacle faces the formation and the field has a minimum inside it. The run stalls; turn on escape (a virtual sub-goal) to get out."),
    ("slalom", "Three gaps in a row, offset from one another: the formation collapses to the line and restores it at each, and the leader's APF path weaves."),
    ("gnron", "Goal nearly touching an obstacle (GNRON): the classic repulsion keeps the leader from the goal; turn on Ge–Cui repulsion to reach it."),
    ("ocean-current", "The paper's world in a cross-current: the water runs at 0.08 m/tick towards the rectangle, a third of the AUVs' top speed. Commands allow for the current (current_aware), so the line still passes the gap; switch current_aware off to see the drift the PSO alone must fight."),
    ("moving-obstacles", "A patrol crosses the way out of the gap, up and down, while the formation passes: the field and the guard use the obstacles where they are now."),
    ("leader-failure", "The leader fails in the gap: it stops there, an obstacle to the others, the live AUV nearest the leader key point takes the lead, and the virtual formation re-forms for three."),
    ("sandbox", "Open water to draw your own world in, with the engine's full guidance (a route when the field fails, detours for AUVs left behind, the formation waiting for them, unreachable worlds named). Switch the route off to see what the paper's pure APF does in the same world."),
];

/// The preset of that name.
pub fn preset(name: &str) -> Result<Scenario, Error> {
    let params = Params::default().pure();
    let base =
        |name: &str, agents: usize, leader: Vec2, goal: Vec2, bounds: (Vec2, Vec2)| Scenario {
            version: VERSION,
            name: name.to_string(),
            description: PRESETS
                .iter()
                .find(|p| p.0 == name)
                .map(|p| p.1.to_string())
                .unwrap_or_default(),
            seed: 1,
            agents,
            shape: Shape::Rigid,
            tracker: Tracker::Pso,
            start: Start {
                leader,
                heading: None,
                area_center: leader - Vec2::new(4.0, 0.0),
                area_half: Vec2::new(6.0, 6.0),
                positions: None,
            },
            goal,
            obstacles: Vec::new(),
            bounds: Bounds {
                min: bounds.0,
                max: bounds.1,
            },
            drawn: None,
            params: params.clone(),
            current: None,
            motions: Vec::new(),
            failures: Vec::new(),
            vehicle: Vehicle::PointMass,
        };
    let world = (Vec2::new(0.0, 0.0), Vec2::new(100.0, 60.0));
    let s = match name {
        "paper" => {
            let mut s = base(name, 4, Vec2::new(14.0, 30.0), Vec2::new(90.0, 30.0), world);
            // A 5 m gap at y = 27.5..32.5: narrower than the rigid shape (6.4 m between centres,
            // 7.4 m with the hulls), wide enough for the line (1 m) with 2 m either side.
            s.obstacles = vec![
                Obstacle::Ellipse {
                    center: Vec2::new(50.0, 38.5),
                    semi_axes: Vec2::new(10.0, 6.0),
                    angle: 0.0,
                },
                Obstacle::Rectangle {
                    center: Vec2::new(50.0, 22.5),
                    size: Vec2::new(16.0, 10.0),
                    angle: 0.0,
                },
            ];
            s
        }
        "triangle" => {
            let mut s = base(
                name,
                4,
                Vec2::new(20.0, 30.0),
                Vec2::new(60.0, 30.0),
                (Vec2::ZERO, Vec2::new(80.0, 60.0)),
            );
            s.shape = Shape::Triangle;
            s.start.area_half = Vec2::new(8.0, 8.0);
            s
        }
        "som-failure" => {
            let mut s = base(
                name,
                4,
                Vec2::new(20.0, 20.0),
                Vec2::new(20.0, 20.0),
                (Vec2::ZERO, Vec2::new(40.0, 40.0)),
            );
            s.tracker = Tracker::Som;
            s.params.max_ticks = 600;
            // A slow learning rate keeps the shared winner close enough to both of its inputs that it
            // keeps winning both (at 0.2 the AUV on T1 would take T3 over).
            s.params.som_beta = 0.05;
            // The paper's pure method: Fig. 4's failure is AUV 3 dragged onto T0 with AUV 0, two
            // AUVs on one key point, which the separation between AUVs would not allow.
            s.params.k_sep = 0.0;
            s.params.separation_guard = false;
            // Key points of the rigid shape (heading +x, s = 4): T0 (20, 20), T1 (16, 23.2),
            // T2 (16, 16.8), T3 (12, 23.2). AUV 2 starts nearer to both T2 and T3 than any other AUV,
            // so it wins both and hangs between them. AUV 3 starts beside AUV 0, inside its
            // neighbourhood: it never wins, but is dragged onto T0 with it.
            s.start.heading = Some(0.0);
            s.start.positions = Some(vec![
                Vec2::new(21.0, 20.5),
                Vec2::new(17.0, 24.0),
                Vec2::new(14.0, 20.0),
                Vec2::new(22.5, 21.5),
            ]);
            s
        }
        "local-minimum" => {
            let mut s = base(name, 4, Vec2::new(14.0, 30.0), Vec2::new(90.0, 30.0), world);
            s.params.max_ticks = 6000;
            // A cup opening towards the start: the goal's pull and the walls' push cancel inside.
            s.obstacles = vec![Obstacle::Polygon {
                vertices: vec![
                    Vec2::new(44.0, 16.0),
                    Vec2::new(60.0, 16.0),
                    Vec2::new(60.0, 44.0),
                    Vec2::new(44.0, 44.0),
                    Vec2::new(44.0, 40.0),
                    Vec2::new(56.0, 40.0),
                    Vec2::new(56.0, 20.0),
                    Vec2::new(44.0, 20.0),
                ],
            }];
            s
        }
        "slalom" => {
            let mut s = base(
                name,
                4,
                Vec2::new(10.0, 30.0),
                Vec2::new(140.0, 30.0),
                (Vec2::ZERO, Vec2::new(150.0, 60.0)),
            );
            for (k, (x, y)) in [(40.0, 31.0), (75.0, 28.0), (110.0, 31.0)]
                .iter()
                .enumerate()
            {
                let (x, y): (f64, f64) = (*x, *y);
                let gap = 5.0;
                let top = if k % 2 == 0 {
                    Obstacle::Ellipse {
                        center: Vec2::new(x, y + gap / 2.0 + 5.0),
                        semi_axes: Vec2::new(7.0, 5.0),
                        angle: 0.0,
                    }
                } else {
                    Obstacle::Rectangle {
                        center: Vec2::new(x, y + gap / 2.0 + 5.0),
                        size: Vec2::new(12.0, 10.0),
                        angle: 0.0,
                    }
                };
                let bottom = Obstacle::Circle {
                    center: Vec2::new(x, y - gap / 2.0 - 5.0),
                    radius: 5.0,
                };
                s.obstacles.push(top);
                s.obstacles.push(bottom);
            }
            s
        }
        "gnron" => {
            let mut s = base(
                name,
                4,
                Vec2::new(14.0, 30.0),
                Vec2::new(70.0, 30.0),
                (Vec2::ZERO, Vec2::new(100.0, 60.0)),
            );
            s.params.max_ticks = 4000;
            s.obstacles = vec![Obstacle::Circle {
                center: Vec2::new(76.0, 30.0),
                radius: 4.0,
            }];
            s
        }
        "ocean-current" | "moving-obstacles" | "leader-failure" => {
            let mut s = base(name, 4, Vec2::new(14.0, 30.0), Vec2::new(90.0, 30.0), world);
            s.obstacles = preset("paper")?.obstacles;
            s.version = VERSION;
            match name {
                "ocean-current" => {
                    s.current = Some(Current::Uniform {
                        velocity: Vec2::new(0.0, -0.08),
                    });
                }
                "moving-obstacles" => {
                    s.params = Params::default();
                    s.obstacles.push(Obstacle::Circle {
                        center: Vec2::new(68.0, 14.0),
                        radius: 2.0,
                    });
                    s.motions = vec![Motion {
                        obstacle: 2,
                        path: Path::Patrol {
                            waypoints: vec![Vec2::new(68.0, 46.0)],
                            speed: 0.08,
                        },
                    }];
                }
                _ => {
                    // The gap 8 m wide (y = 26..34), so the wreck in its middle leaves the others
                    // 3.5 m either side; the engine's full guidance routes them past it.
                    s.params = Params::default();
                    s.obstacles = vec![
                        Obstacle::Ellipse {
                            center: Vec2::new(50.0, 40.0),
                            semi_axes: Vec2::new(10.0, 6.0),
                            angle: 0.0,
                        },
                        Obstacle::Rectangle {
                            center: Vec2::new(50.0, 21.0),
                            size: Vec2::new(16.0, 10.0),
                            angle: 0.0,
                        },
                    ];
                    s.failures = vec![Failure { auv: 0, step: 430 }];
                }
            }
            s
        }
        "sandbox" => {
            // Open water with the engine's full guidance: a route when the field fails, detours,
            // the formation waiting (switch `route` off to see the paper's pure APF in the same
            // world).
            let mut s = base(name, 6, Vec2::new(14.0, 30.0), Vec2::new(86.0, 30.0), world);
            s.params = Params::default();
            s
        }
        _ => {
            return Err(Error::field(
                "preset",
                format!(
                    "unknown preset {name:?}; expected one of {}",
                    PRESETS.iter().map(|p| p.0).collect::<Vec<_>>().join(", ")
                ),
            ))
        }
    };
    Ok(s)
}

/// A scenario for the step benchmark: the paper's world with N AUVs and M obstacles (the paper's
/// ellipse and rectangle first, then circles on a grid away from the start).
pub fn bench_scenario(agents: usize, obstacles: usize) -> Result<Scenario, Error> {
    // The counts first: nothing is built for a count the engine refuses.
    crate::error::check_count("agents", agents as u64, 1, super::MAX_AGENTS as u64)?;
    crate::error::check_count(
        "obstacles",
        obstacles as u64,
        0,
        super::MAX_OBSTACLES as u64,
    )?;
    let mut s = preset("paper")?;
    s.agents = agents;
    s.shape = Shape::Rigid;
    let side = (agents as f64).sqrt() * 1.5;
    s.start.area_half = Vec2::new(side.max(6.0), side.max(6.0));
    s.obstacles.truncate(obstacles);
    let mut k = 0;
    while s.obstacles.len() < obstacles {
        let (i, j) = (k % 6, k / 6);
        s.obstacles.push(Obstacle::Circle {
            center: Vec2::new(62.0 + 6.0 * i as f64, 6.0 + 8.0 * j as f64),
            radius: 1.5,
        });
        k += 1;
    }
    // A goal far beyond the obstacles: the run tracks for a million ticks instead of arriving.
    s.goal = Vec2::new(1.0e5, 30.0);
    s.bounds.max.x = s.goal.x + 10.0;
    s.params.max_ticks = 100_000_000;
    s.validate()?;
    Ok(s)
}
