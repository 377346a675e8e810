//! Moving obstacles (beyond the paper, its stated future work). An obstacle with a [`Motion`] keeps
//! its shape and translates; its centre at tick `t` follows the motion's path:
//!
//! - `linear`: constant velocity, reflecting at the world's edges (the centre stays inside);
//! - `patrol`: from where it starts through its waypoints and back, at a constant speed, forever;
//! - `orbit`: round a centre, a full turn every `period` ticks (negative: clockwise);
//! - `random-walk`: a seeded walk at a constant speed whose heading turns by a uniform amount in
//!   `±turn` each tick, reflecting at the edges. Its generator is its own, seeded from the
//!   scenario's seed and the obstacle's index, so adding one never changes the AUVs' random numbers.
//!
//! The first three are closed forms of the tick; the walk is stepped once a tick. The file gives
//! an obstacle where it is at tick 0; the world moves it before the leader and the AUVs move.

use crate::error::{check_count, check_range, Error};
use crate::geometry::{Bounds, Planar, Vec2};
use crate::rng::SimRng;
use serde::{Deserialize, Serialize};

/// Most waypoints of a patrol.
pub const MAX_WAYPOINTS: usize = 64;
/// Largest obstacle speed, m/tick.
pub const MAX_SPEED: f64 = 20.0;

/// The path an obstacle's centre follows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", try_from = "PathFile")]
pub enum Path {
    /// Constant velocity, reflecting at the world's edges.
    Linear {
        /// m/tick.
        velocity: Vec2,
    },
    /// Back and forth through the waypoints.
    Patrol {
        /// The corners after the start, m.
        waypoints: Vec<Vec2>,
        /// m/tick.
        speed: f64,
    },
    /// Round a centre.
    Orbit {
        /// m.
        center: Vec2,
        /// Ticks a turn (negative: clockwise).
        period: f64,
    },
    /// A seeded random walk.
    RandomWalk {
        /// m/tick.
        speed: f64,
        /// Largest turn a tick, rad.
        turn: f64,
    },
}

/// One obstacle's motion, as a scenario file gives it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// The obstacle's index in `obstacles`.
    pub obstacle: usize,
    /// Its path.
    pub path: Path,
}

/// A path as a file holds it, read flat (`tagged.rs`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathFile {
    kind: String,
    velocity: Option<Vec2>,
    waypoints: Option<Vec<Vec2>>,
    speed: Option<f64>,
    center: Option<Vec2>,
    period: Option<f64>,
    turn: Option<f64>,
}

impl TryFrom<PathFile> for Path {
    type Error = String;
    fn try_from(f: PathFile) -> Result<Path, String> {
        use crate::tagged::{need, only, unknown};
        let k = f.kind.as_str();
        let what = "motion";
        let present = [
            ("velocity", f.velocity.is_some()),
            ("waypoints", f.waypoints.is_some()),
            ("speed", f.speed.is_some()),
            ("center", f.center.is_some()),
            ("period", f.period.is_some()),
            ("turn", f.turn.is_some()),
        ];
        let allowed: &[&str] = match k {
            "linear" => &["velocity"],
            "patrol" => &["waypoints", "speed"],
            "orbit" => &["center", "period"],
            "random-walk" => &["speed", "turn"],
            _ => return Err(unknown(what, k, &Path::KINDS)),
        };
        only(what, k, &present, allowed)?;
        let speed = || need(f.speed, k, what, "speed");
        Ok(match k {
            "linear" => Path::Linear {
                velocity: need(f.velocity, k, what, "velocity")?,
            },
            "patrol" => Path::Patrol {
                waypoints: need(f.waypoints, k, what, "waypoints")?,
                speed: speed()?,
            },
            "orbit" => Path::Orbit {
                center: need(f.center, k, what, "center")?,
                period: need(f.period, k, what, "period")?,
            },
            _ => Path::RandomWalk {
                speed: speed()?,
                turn: need(f.turn, k, what, "turn")?,
            },
        })
    }
}

impl Path {
    /// The kinds, as the file and the page name them.
    pub const KINDS: [&'static str; 4] = ["linear", "patrol", "orbit", "random-walk"];

    /// The kind's name.
    pub fn kind(&self) -> &'static str {
        match self {
            Path::Linear { .. } => "linear",
            Path::Patrol { .. } => "patrol",
            Path::Orbit { .. } => "orbit",
            Path::RandomWalk { .. } => "random-walk",
        }
    }

    /// A path of `kind` for an obstacle at `c` moving at `speed` (the page's motion control): linear
    /// along +y, a patrol 16 m along +y and back, an orbit of 8 m radius about a point 8 m in −x
    /// (its period from the speed), a walk turning up to 0.3 rad a tick.
    pub fn example(kind: &str, c: Vec2, speed: f64) -> Result<Path, Error> {
        Ok(match kind {
            "linear" => Path::Linear {
                velocity: Vec2::new(0.0, speed),
            },
            "patrol" => Path::Patrol {
                waypoints: vec![c + Vec2::new(0.0, 16.0)],
                speed,
            },
            "orbit" => Path::Orbit {
                center: c - Vec2::new(8.0, 0.0),
                period: (2.0 * std::f64::consts::PI * 8.0 / speed.max(1e-3)).min(1e9),
            },
            "random-walk" => Path::RandomWalk { speed, turn: 0.3 },
            _ => {
                return Err(Error::field(
                    "motion.kind",
                    format!(
                        "unknown motion {kind:?}; expected one of {}",
                        Path::KINDS.join(", ")
                    ),
                ))
            }
        })
    }

    /// The same path moved by `d` (a dragged obstacle takes its path along).
    pub fn translated(&self, d: Vec2) -> Path {
        match self {
            Path::Patrol { waypoints, speed } => Path::Patrol {
                waypoints: waypoints.iter().map(|w| *w + d).collect(),
                speed: *speed,
            },
            Path::Orbit { center, period } => Path::Orbit {
                center: *center + d,
                period: *period,
            },
            other => other.clone(),
        }
    }

    /// The speed of the centre, m/tick (an orbit's from its radius about `c`, the start).
    pub fn speed(&self, c: Vec2) -> f64 {
        match self {
            Path::Linear { velocity } => velocity.length(),
            Path::Patrol { speed, .. } | Path::RandomWalk { speed, .. } => *speed,
            Path::Orbit { center, period } => {
                2.0 * std::f64::consts::PI * c.distance(*center) / period.abs()
            }
        }
    }

    /// Checks the path of the obstacle starting at `c` in a world `b`, naming each field under
    /// `field` (`motions[0].path`).
    pub fn validate(&self, field: &str, c: Vec2, b: &Bounds) -> Result<(), Error> {
        let f = |name: &str| format!("{field}.{name}");
        let inside = |name: String, q: Vec2| {
            if b.contains(q) {
                Ok(())
            } else {
                Err(Error::field(
                    name,
                    format!(
                        "({}, {}) lies outside the world: a moving obstacle stays inside it",
                        crate::error::num(q.x),
                        crate::error::num(q.y)
                    ),
                ))
            }
        };
        match self {
            Path::Linear { velocity } => {
                check_range(
                    &f("velocity[0]"),
                    velocity.x,
                    -MAX_SPEED,
                    MAX_SPEED,
                    "m/tick",
                )?;
                check_range(
                    &f("velocity[1]"),
                    velocity.y,
                    -MAX_SPEED,
                    MAX_SPEED,
                    "m/tick",
                )?;
                inside(format!("{field} (the obstacle's centre)"), c)
            }
            Path::Patrol { waypoints, speed } => {
                check_range(&f("speed"), *speed, 0.0, MAX_SPEED, "m/tick")?;
                check_count(
                    &f("waypoints"),
                    waypoints.len() as u64,
                    1,
                    MAX_WAYPOINTS as u64,
                )?;
                inside(format!("{field} (the obstacle's centre)"), c)?;
                for (k, w) in waypoints.iter().enumerate() {
                    check_range(&f(&format!("waypoints[{k}][0]")), w.x, -1e6, 1e6, "m")?;
                    check_range(&f(&format!("waypoints[{k}][1]")), w.y, -1e6, 1e6, "m")?;
                    inside(f(&format!("waypoints[{k}]")), *w)?;
                }
                Ok(())
            }
            Path::Orbit { center, period } => {
                check_range(&f("center[0]"), center.x, -1e6, 1e6, "m")?;
                check_range(&f("center[1]"), center.y, -1e6, 1e6, "m")?;
                check_range(&f("period"), *period, -1e9, 1e9, "ticks")?;
                if period.abs() < 1.0 {
                    return Err(Error::field(
                        f("period"),
                        format!(
                            "must be at least 1 tick a turn either way, got {}",
                            crate::error::num(*period)
                        ),
                    ));
                }
                let r = c.distance(*center);
                for q in [Vec2::X, Vec2::Y, -Vec2::X, -Vec2::Y] {
                    inside(format!("{field} (its circle)"), *center + q * r)?;
                }
                check_range(
                    &f("speed (2π·radius / period)"),
                    self.speed(c),
                    0.0,
                    MAX_SPEED,
                    "m/tick",
                )
            }
            Path::RandomWalk { speed, turn } => {
                check_range(&f("speed"), *speed, 0.0, MAX_SPEED, "m/tick")?;
                check_range(&f("turn"), *turn, 0.0, std::f64::consts::PI, "rad")?;
                inside(format!("{field} (the obstacle's centre)"), c)
            }
        }
    }
}

/// A moving obstacle's state in a run: where its centre started, its path, and a walk's own state.
#[derive(Clone, Debug)]
pub struct Mover {
    path: Path,
    /// The tick its clock starts (0 for a motion from the file; the tick of the edit otherwise).
    since: u64,
    start: Vec2,
    at: Vec2,
    heading: f64,
    rng: SimRng,
}

/// The generator of obstacle `j`'s walk: its own stream for the scenario's seed.
fn walk_rng(seed: u64, j: usize) -> SimRng {
    SimRng::new(seed ^ (j as u64 + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

impl Mover {
    /// The mover of obstacle `j` (its centre at tick `since` is `start`) in a run seeded `seed`.
    pub fn new(path: Path, start: Vec2, seed: u64, j: usize, since: u64) -> Mover {
        let mut rng = walk_rng(seed, j);
        let heading = match path {
            Path::RandomWalk { .. } => rng.range(-std::f64::consts::PI, std::f64::consts::PI),
            _ => 0.0,
        };
        Mover {
            path,
            since,
            start,
            at: start,
            heading,
            rng,
        }
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Where the centre started (tick 0).
    pub fn start(&self) -> Vec2 {
        self.start
    }

    /// The same mover moved by `d`, path and all (a drag).
    pub fn translated(&self, d: Vec2) -> Mover {
        Mover {
            path: self.path.translated(d),
            since: self.since,
            start: self.start + d,
            at: self.at + d,
            heading: self.heading,
            rng: self.rng.clone(),
        }
    }

    /// The centre at `tick` (call once a tick, in order: a walk steps on each call).
    pub fn advance(&mut self, tick: u64, b: &Bounds) -> Vec2 {
        let t = tick.saturating_sub(self.since) as f64;
        self.at = match &self.path {
            Path::Linear { velocity } => Vec2::new(
                reflect(self.start.x + velocity.x * t, b.min.x, b.max.x),
                reflect(self.start.y + velocity.y * t, b.min.y, b.max.y),
            ),
            Path::Patrol { waypoints, speed } => along(self.start, waypoints, speed * t),
            Path::Orbit { center, period } => {
                let a = 2.0 * std::f64::consts::PI * (t / period);
                *center + (self.start - *center).rotate_cs(libm::cos(a), libm::sin(a))
            }
            Path::RandomWalk { speed, turn } => {
                self.heading += self.rng.range(-turn, *turn);
                let mut q = self.at + Vec2::from_heading(self.heading) * *speed;
                if q.x < b.min.x || q.x > b.max.x {
                    q.x = reflect(q.x, b.min.x, b.max.x);
                    self.heading = std::f64::consts::PI - self.heading;
                }
                if q.y < b.min.y || q.y > b.max.y {
                    q.y = reflect(q.y, b.min.y, b.max.y);
                    self.heading = -self.heading;
                }
                self.heading = crate::geometry::wrap_angle(self.heading);
                q
            }
        };
        self.at
    }
}

/// `x` folded into `[lo, hi]` as a ball bouncing between two walls.
fn reflect(x: f64, lo: f64, hi: f64) -> f64 {
    let w = hi - lo;
    if w.is_nan() || w <= 0.0 || !x.is_finite() {
        return lo.max(x.min(hi));
    }
    let z = (x - lo).rem_euclid(2.0 * w);
    lo + if z > w { 2.0 * w - z } else { z }
}

/// The point at arc length `s` along start → waypoints → back to start (ping-pong).
fn along(start: Vec2, waypoints: &[Vec2], s: f64) -> Vec2 {
    let mut total = 0.0;
    let mut prev = start;
    for w in waypoints {
        total += prev.distance(*w);
        prev = *w;
    }
    if total.is_nan() || total <= 0.0 || !s.is_finite() {
        return start;
    }
    let mut s = s.rem_euclid(2.0 * total);
    if s > total {
        s = 2.0 * total - s;
    }
    let mut prev = start;
    for w in waypoints {
        let seg = prev.distance(*w);
        if s <= seg && seg > 0.0 {
            return prev + (*w - prev) * (s / seg);
        }
        s -= seg;
        prev = *w;
    }
    prev
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world() -> Bounds {
        Bounds {
            min: Vec2::ZERO,
            max: Vec2::new(100.0, 60.0),
        }
    }

    #[test]
    fn linear_reflects_at_the_edges() {
        let mut m = Mover::new(
            Path::Linear {
                velocity: Vec2::new(1.0, 0.0),
            },
            Vec2::new(90.0, 30.0),
            1,
            0,
            0,
        );
        assert_eq!(m.advance(5, &world()), Vec2::new(95.0, 30.0));
        assert_eq!(m.advance(15, &world()), Vec2::new(95.0, 30.0));
        assert_eq!(m.advance(210, &world()), Vec2::new(100.0, 30.0));
    }

    #[test]
    fn a_patrol_goes_and_comes_back() {
        let path = Path::Patrol {
            waypoints: vec![Vec2::new(10.0, 0.0), Vec2::new(10.0, 10.0)],
            speed: 1.0,
        };
        let mut m = Mover::new(path, Vec2::ZERO, 1, 0, 0);
        let b = world();
        assert_eq!(m.advance(5, &b), Vec2::new(5.0, 0.0));
        assert_eq!(m.advance(15, &b), Vec2::new(10.0, 5.0));
        assert_eq!(m.advance(25, &b), Vec2::new(10.0, 5.0));
        assert_eq!(m.advance(40, &b), Vec2::ZERO);
    }

    #[test]
    fn an_orbit_keeps_its_radius_and_a_walk_stays_inside() {
        let b = world();
        let mut m = Mover::new(
            Path::Orbit {
                center: Vec2::new(50.0, 30.0),
                period: 100.0,
            },
            Vec2::new(60.0, 30.0),
            1,
            0,
            0,
        );
        let q = m.advance(25, &b);
        assert!((q - Vec2::new(50.0, 40.0)).length() < 1e-9, "{q:?}");
        let mut w = Mover::new(
            Path::RandomWalk {
                speed: 2.0,
                turn: 0.5,
            },
            Vec2::new(5.0, 5.0),
            7,
            3,
            0,
        );
        let mut last = w.start();
        for t in 1..5000 {
            let q = w.advance(t, &b);
            assert!(b.contains(q), "{q:?}");
            assert!(q.distance(last) <= 2.0 + 1e-9);
            last = q;
        }
        // Its own stream: another obstacle index walks elsewhere.
        let mut other = Mover::new(w.path().clone(), Vec2::new(5.0, 5.0), 7, 4, 0);
        assert_ne!(
            other.advance(1, &b),
            Mover::new(w.path().clone(), Vec2::new(5.0, 5.0), 7, 3, 0).advance(1, &b)
        );
    }

    #[test]
    fn refusals_name_the_field() {
        let b = world();
        let p = Path::Patrol {
            waypoints: vec![Vec2::new(200.0, 0.0)],
            speed: 1.0,
        };
        let e = p
            .validate("motions[0].path", Vec2::new(5.0, 5.0), &b)
            .unwrap_err();
        assert_eq!(e.field.as_deref(), Some("motions[0].path.waypoints[0]"));
        let p = Path::Orbit {
            center: Vec2::new(50.0, 30.0),
            period: 0.5,
        };
        let e = p
            .validate("motions[1].path", Vec2::new(55.0, 30.0), &b)
            .unwrap_err();
        assert_eq!(e.field.as_deref(), Some("motions[1].path.period"));
    }
}
