//! # Shoal
//!
//! Formation tracking and obstacle avoidance after Yue Li, "Formation Tracking and Obstacle Avoidance
//! based on Improved PSO and Artificial Potential Field Method" (ICJE 7(7), 2021): a group of AUVs
//! tracks a virtual formation with an improved particle swarm optimiser (each AUV's global best is its
//! own key point), the leader key point avoids obstacles by an artificial potential field, and the
//! formation turns from its rigid shape into a line to pass a narrow gap, then restores its shape.
//!
//! The core is pure, exact and deterministic: same scenario and seed, same trajectory bit for bit, on
//! every target. It never reads a clock or OS entropy.
//!
//! ```
//! use shoal::{preset, Stepper, World};
//! let mut world = World::new(preset("paper").unwrap()).unwrap();
//! Stepper::new().run_to_end(&mut world);
//! assert_eq!(world.outcome().name(), "arrived");
//! ```
//!
//! Modules, in the order the method builds up:
//! [`geometry`] → [`obstacle`] → [`apf`] (formulas 1–3) → [`formation`] (formula 4's key points) →
//! [`pso`] and [`som`] (the trackers) → [`mission`] (Algorithm 2) → [`metrics`]; [`scenario`] and
//! [`params`] are the data; [`scene`], [`svg`] and [`figures`] draw; [`report`] and [`trials`] summarise;
//! [`trace`] writes the trajectories out. Beyond the paper, the moving world: [`current`] (the
//! water's flow), [`motion`] (obstacles that move), [`vehicle`] (limits, and failures).

pub mod apf;
pub mod assignment;
pub mod bounded;
pub mod budget;
pub mod current;
pub mod error;
pub mod formation;
pub mod geometry;
pub mod metrics;
pub mod mission;
pub mod motion;
pub mod nearest;
pub mod obstacle;
pub mod pairs;
pub mod params;
pub mod pso;
pub mod rng;
pub mod route;
pub mod scenario;
pub mod separation;
pub mod session;
pub mod shard;
pub mod som;
pub mod vehicle;

pub use error::Error;
pub use formation::Shape;
pub use geometry::{Planar, Vec2};
pub use mission::{Event, Outcome, Phase, Stepper, World};
pub use obstacle::Obstacle;
pub use params::Params;
pub use scenario::{preset, Scenario, Tracker, PRESETS};
pub use session::Session;
pub mod figures;
pub mod plot;
pub mod report;
pub mod scene;
pub mod svg;
pub mod tagged;
pub mod trace;
pub mod trials;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod worlds;
