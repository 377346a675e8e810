//! Ocean currents (beyond the paper, its stated future work): a field `u(x, t)` in m/tick that
//! carries every AUV after its command (`vehicle.rs`), the same for the whole run.
//!
//! - `uniform`: `u0` everywhere, always.
//! - `tidal`: `u0·(1 + a·sin(2πt/T))`, a uniform flow that swells and slackens with period `T` ticks.
//! - `shear`: `u0·clamp((x − c)·n / L, −1, 1)` with `n` the unit normal to the left of `u0`: still
//!   water on the line through `c` along the flow, full speed `|u0|` at `L` metres to its left and
//!   reversed at `L` to its right (bounded, unlike a pure linear shear, so no far corner of a world
//!   runs at a thousand metres a tick).
//! - `eddies`: a sum of Lamb–Oseen vortices, each `u_θ = Γ/(2πr)·(1 − exp(−r²/r_c²))` about its
//!   centre (anticlockwise for `Γ > 0`), still at the centre, fastest (≈ 0.638·Γ/(2π·r_c)) at
//!   r ≈ 1.12·r_c.
//!
//! Only plain arithmetic and `libm` enter, so a current runs bit for bit alike natively and in wasm.

use crate::error::{check_range, Error};
use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};

/// Most vortices in an `eddies` current.
pub const MAX_VORTICES: usize = 32;
/// Largest current component, m/tick (the largest `v_max` is 10).
pub const MAX_SPEED: f64 = 20.0;

/// One Lamb–Oseen vortex.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vortex {
    /// Its centre, m.
    pub center: Vec2,
    /// Its circulation `Γ`, m²/tick (positive: anticlockwise).
    pub circulation: f64,
    /// Its core radius `r_c`, m.
    pub core: f64,
}

/// A current field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", try_from = "CurrentFile")]
pub enum Current {
    /// The same flow everywhere, always.
    Uniform {
        /// `u0`, m/tick.
        velocity: Vec2,
    },
    /// A uniform flow whose speed varies in time: `u0·(1 + a·sin(2πt/T))`.
    Tidal {
        /// `u0`, m/tick.
        velocity: Vec2,
        /// `a`, the relative swing.
        amplitude: f64,
        /// `T`, ticks.
        period: f64,
    },
    /// A flow whose speed varies across it: `u0·clamp((x − c)·n / L, −1, 1)`.
    Shear {
        /// `u0`, the flow at full speed, m/tick.
        velocity: Vec2,
        /// `c`, a point of the still line, m.
        center: Vec2,
        /// `L`, the distance across the flow to full speed, m.
        width: f64,
    },
    /// A sum of Lamb–Oseen vortices.
    Eddies {
        /// The vortices.
        vortices: Vec<Vortex>,
    },
}

/// A current as a file holds it, read flat (`tagged.rs`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentFile {
    kind: String,
    velocity: Option<Vec2>,
    amplitude: Option<f64>,
    period: Option<f64>,
    center: Option<Vec2>,
    width: Option<f64>,
    vortices: Option<Vec<Vortex>>,
}

impl TryFrom<CurrentFile> for Current {
    type Error = String;
    fn try_from(f: CurrentFile) -> Result<Current, String> {
        use crate::tagged::{need, only, unknown};
        let k = f.kind.as_str();
        let what = "current";
        let present = [
            ("velocity", f.velocity.is_some()),
            ("amplitude", f.amplitude.is_some()),
            ("period", f.period.is_some()),
            ("center", f.center.is_some()),
            ("width", f.width.is_some()),
            ("vortices", f.vortices.is_some()),
        ];
        let allowed: &[&str] = match k {
            "uniform" => &["velocity"],
            "tidal" => &["velocity", "amplitude", "period"],
            "shear" => &["velocity", "center", "width"],
            "eddies" => &["vortices"],
            _ => return Err(unknown(what, k, &Current::KINDS)),
        };
        only(what, k, &present, allowed)?;
        let velocity = || need(f.velocity, k, what, "velocity");
        Ok(match k {
            "uniform" => Current::Uniform {
                velocity: velocity()?,
            },
            "tidal" => Current::Tidal {
                velocity: velocity()?,
                amplitude: need(f.amplitude, k, what, "amplitude")?,
                period: need(f.period, k, what, "period")?,
            },
            "shear" => Current::Shear {
                velocity: velocity()?,
                center: need(f.center, k, what, "center")?,
                width: need(f.width, k, what, "width")?,
            },
            _ => Current::Eddies {
                vortices: need(f.vortices, k, what, "vortices")?,
            },
        })
    }
}

impl Current {
    /// The kinds, as the file and the page name them.
    pub const KINDS: [&'static str; 4] = ["uniform", "tidal", "shear", "eddies"];

    /// The kind's name.
    pub fn kind(&self) -> &'static str {
        match self {
            Current::Uniform { .. } => "uniform",
            Current::Tidal { .. } => "tidal",
            Current::Shear { .. } => "shear",
            Current::Eddies { .. } => "eddies",
        }
    }

    /// A current of `kind` with its main flow `u0` (for the eddies, the speed sets the circulation of
    /// one vortex at `at` with a 6 m core, anticlockwise, fastest at about `|u0|`): what the page's
    /// controls make.
    pub fn example(kind: &str, u0: Vec2, at: Vec2) -> Result<Current, Error> {
        Ok(match kind {
            "uniform" => Current::Uniform { velocity: u0 },
            "tidal" => Current::Tidal {
                velocity: u0,
                amplitude: 0.5,
                period: 400.0,
            },
            "shear" => Current::Shear {
                velocity: u0,
                center: at,
                width: 20.0,
            },
            "eddies" => Current::Eddies {
                vortices: vec![Vortex {
                    center: at,
                    circulation: u0.length() * 2.0 * std::f64::consts::PI * 6.0 / 0.638,
                    core: 6.0,
                }],
            },
            _ => {
                return Err(Error::field(
                    "current.kind",
                    format!(
                        "unknown current {kind:?}; expected one of {}",
                        Current::KINDS.join(", ")
                    ),
                ))
            }
        })
    }

    /// `u(x, t)`, m/tick.
    pub fn at(&self, x: Vec2, tick: u64) -> Vec2 {
        match self {
            Current::Uniform { velocity } => *velocity,
            Current::Tidal {
                velocity,
                amplitude,
                period,
            } => {
                let phase = 2.0 * std::f64::consts::PI * (tick as f64 / period);
                *velocity * (1.0 + amplitude * libm::sin(phase))
            }
            Current::Shear {
                velocity,
                center,
                width,
            } => {
                let len = velocity.length();
                if len == 0.0 {
                    return Vec2::ZERO;
                }
                let n = Vec2::new(-velocity.y, velocity.x) / len;
                let k = ((x - *center).dot(n) / width).clamp(-1.0, 1.0);
                *velocity * k
            }
            Current::Eddies { vortices } => {
                let mut u = Vec2::ZERO;
                for v in vortices {
                    let d = x - v.center;
                    let r2 = d.length_squared();
                    if r2 == 0.0 {
                        continue;
                    }
                    // u_θ/r = Γ/(2π r²)·(1 − exp(−r²/r_c²)); times the perpendicular of d.
                    let k = v.circulation / (2.0 * std::f64::consts::PI * r2)
                        * (1.0 - libm::exp(-r2 / (v.core * v.core)));
                    u += Vec2::new(-d.y, d.x) * k;
                }
                u
            }
        }
    }

    /// An upper bound on `|u|` anywhere, at any time, m/tick (the budget's and the guard's reach).
    pub fn speed_bound(&self) -> f64 {
        match self {
            Current::Uniform { velocity } | Current::Shear { velocity, .. } => velocity.length(),
            Current::Tidal {
                velocity,
                amplitude,
                ..
            } => velocity.length() * (1.0 + amplitude.abs()),
            Current::Eddies { vortices } => vortices
                .iter()
                .map(|v| 0.64 * v.circulation.abs() / (2.0 * std::f64::consts::PI * v.core))
                .sum(),
        }
    }

    /// Checks every number by its field (`current.velocity[0]`, `current.vortices[2].core`, …).
    pub fn validate(&self) -> Result<(), Error> {
        let velocity = |v: &Vec2| {
            check_range("current.velocity[0]", v.x, -MAX_SPEED, MAX_SPEED, "m/tick")?;
            check_range("current.velocity[1]", v.y, -MAX_SPEED, MAX_SPEED, "m/tick")
        };
        match self {
            Current::Uniform { velocity: v } => velocity(v),
            Current::Tidal {
                velocity: v,
                amplitude,
                period,
            } => {
                velocity(v)?;
                check_range("current.amplitude", *amplitude, 0.0, 4.0, "")?;
                check_range("current.period", *period, 1.0, 1e9, "ticks")
            }
            Current::Shear {
                velocity: v,
                center,
                width,
            } => {
                velocity(v)?;
                check_range("current.center[0]", center.x, -1e6, 1e6, "m")?;
                check_range("current.center[1]", center.y, -1e6, 1e6, "m")?;
                check_range("current.width", *width, 0.01, 1e6, "m")
            }
            Current::Eddies { vortices } => {
                if vortices.is_empty() || vortices.len() > MAX_VORTICES {
                    return Err(Error::field(
                        "current.vortices",
                        format!(
                            "must have 1 to {MAX_VORTICES} vortices, got {}",
                            vortices.len()
                        ),
                    ));
                }
                for (k, v) in vortices.iter().enumerate() {
                    let f = |name: &str| format!("current.vortices[{k}].{name}");
                    check_range(&f("center[0]"), v.center.x, -1e6, 1e6, "m")?;
                    check_range(&f("center[1]"), v.center.y, -1e6, 1e6, "m")?;
                    check_range(&f("circulation"), v.circulation, -1e4, 1e4, "m²/tick")?;
                    check_range(&f("core"), v.core, 0.1, 1e4, "m")?;
                }
                Ok(())
            }
        }
    }

    /// The main flow's speed, m/tick: `|u0|`, or for eddies the fastest water (the page's
    /// strength control).
    pub fn speed(&self) -> f64 {
        match self {
            Current::Uniform { velocity }
            | Current::Tidal { velocity, .. }
            | Current::Shear { velocity, .. } => velocity.length(),
            Current::Eddies { .. } => self.speed_bound(),
        }
    }

    /// The main flow's direction, rad (eddies: 0).
    pub fn direction(&self) -> f64 {
        match self {
            Current::Uniform { velocity }
            | Current::Tidal { velocity, .. }
            | Current::Shear { velocity, .. } => crate::geometry::Planar::heading(*velocity),
            Current::Eddies { .. } => 0.0,
        }
    }

    /// The same current with its main flow at `speed` and turned to `direction` (rad): the page's
    /// strength and direction controls. Eddies keep their places and senses; their circulations
    /// scale so the fastest water runs at about `speed`.
    pub fn with_flow(&self, speed: f64, direction: f64) -> Current {
        let u0 = <Vec2 as crate::geometry::Planar>::from_heading(direction) * speed;
        match self {
            Current::Uniform { .. } => Current::Uniform { velocity: u0 },
            Current::Tidal {
                amplitude, period, ..
            } => Current::Tidal {
                velocity: u0,
                amplitude: *amplitude,
                period: *period,
            },
            Current::Shear { center, width, .. } => Current::Shear {
                velocity: u0,
                center: *center,
                width: *width,
            },
            Current::Eddies { vortices } => {
                let now = self.speed_bound();
                let k = if now > 0.0 { speed / now } else { 0.0 };
                Current::Eddies {
                    vortices: vortices
                        .iter()
                        .map(|v| Vortex {
                            circulation: v.circulation * k,
                            ..v.clone()
                        })
                        .collect(),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_flows_as_documented() {
        let u0 = Vec2::new(0.2, 0.0);
        assert_eq!(
            Current::Uniform { velocity: u0 }.at(Vec2::new(5.0, 5.0), 9),
            u0
        );
        let tidal = Current::Tidal {
            velocity: u0,
            amplitude: 0.5,
            period: 100.0,
        };
        assert_eq!(tidal.at(Vec2::ZERO, 0), u0);
        assert!((tidal.at(Vec2::ZERO, 25).x - 0.3).abs() < 1e-12);
        let shear = Current::Shear {
            velocity: u0,
            center: Vec2::new(0.0, 10.0),
            width: 10.0,
        };
        assert_eq!(shear.at(Vec2::new(3.0, 10.0), 0), Vec2::ZERO);
        assert!((shear.at(Vec2::new(3.0, 15.0), 0).x - 0.1).abs() < 1e-12);
        assert_eq!(shear.at(Vec2::new(3.0, 90.0), 0), u0);
        assert_eq!(shear.at(Vec2::new(3.0, -90.0), 0), -u0);
        let eddy = Current::Eddies {
            vortices: vec![Vortex {
                center: Vec2::ZERO,
                circulation: 10.0,
                core: 2.0,
            }],
        };
        assert_eq!(eddy.at(Vec2::ZERO, 0), Vec2::ZERO);
        let u = eddy.at(Vec2::new(2.24, 0.0), 0);
        // Anticlockwise: +y on the +x axis, near the fastest ring.
        assert!(u.x.abs() < 1e-12 && u.y > 0.0);
        assert!(u.y <= eddy.speed_bound() && u.y > 0.95 * eddy.speed_bound());
        // Far away, the free vortex Γ/(2πr).
        let far = eddy.at(Vec2::new(100.0, 0.0), 0).y;
        assert!((far - 10.0 / (2.0 * std::f64::consts::PI * 100.0)).abs() < 1e-12);
    }

    #[test]
    fn refusals_name_the_field() {
        let bad = Current::Eddies {
            vortices: vec![Vortex {
                center: Vec2::ZERO,
                circulation: 1.0,
                core: 0.0,
            }],
        };
        let e = bad.validate().unwrap_err();
        assert_eq!(e.field.as_deref(), Some("current.vortices[0].core"));
        let e = Current::Uniform {
            velocity: Vec2::new(f64::NAN, 0.0),
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.field.as_deref(), Some("current.velocity[0]"));
    }

    #[test]
    fn with_flow_sets_the_fastest_water() {
        for kind in Current::KINDS {
            let c = Current::example(kind, Vec2::new(0.1, 0.0), Vec2::new(50.0, 30.0)).unwrap();
            let c = c.with_flow(0.3, 1.0);
            assert!((c.speed() - 0.3).abs() < 1e-9, "{kind}");
            if kind != "eddies" {
                assert!((c.direction() - 1.0).abs() < 1e-12, "{kind}");
            }
        }
    }
}
