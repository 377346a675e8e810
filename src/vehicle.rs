//! The vehicles: the paper's point mass, or a unicycle with limits (beyond the paper); and the
//! failures a scenario schedules.
//!
//! A point mass goes where the tracker's step says (within `v_max`). A unicycle has a heading `θ`
//! and a speed `s`; the tracker's step `v` is its command: it turns towards `atan2(v)` by at most
//! `turn_rate` a tick and changes its speed by at most `accel` a tick towards `|v|·max(0, cos δ)`,
//! `δ` the turn still to make (ours: it slows for a sharp turn instead of driving on the wrong
//! way at full speed), capped at `v_max`; it moves `s` along its new heading.
//!
//! The no-penetration guard comes after the vehicle and may stop it faster than `accel` allows:
//! safety over limits.

use crate::error::{check_range, Error};
use crate::geometry::{wrap_angle, Planar, Vec2};
use serde::{Deserialize, Serialize};

/// How the AUVs move.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", try_from = "VehicleFile")]
pub enum Vehicle {
    /// The paper's: the tracker's step is the motion.
    #[default]
    PointMass,
    /// A heading and a speed with limits.
    Unicycle {
        /// Largest turn a tick, rad.
        turn_rate: f64,
        /// Largest change of speed a tick, m/tick².
        accel: f64,
    },
}

/// A vehicle as a file holds it, read flat (`tagged.rs`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    kind: String,
    turn_rate: Option<f64>,
    accel: Option<f64>,
}

impl TryFrom<VehicleFile> for Vehicle {
    type Error = String;
    fn try_from(f: VehicleFile) -> Result<Vehicle, String> {
        use crate::tagged::{need, only, unknown};
        let k = f.kind.as_str();
        let what = "vehicle";
        let present = [
            ("turn_rate", f.turn_rate.is_some()),
            ("accel", f.accel.is_some()),
        ];
        match k {
            "point-mass" => {
                only(what, k, &present, &[])?;
                Ok(Vehicle::PointMass)
            }
            "unicycle" => Ok(Vehicle::Unicycle {
                turn_rate: need(f.turn_rate, k, what, "turn_rate")?,
                accel: need(f.accel, k, what, "accel")?,
            }),
            _ => Err(unknown(what, k, &Vehicle::KINDS)),
        }
    }
}

impl Vehicle {
    /// The kinds, as the file and the CLI name them.
    pub const KINDS: [&'static str; 2] = ["point-mass", "unicycle"];

    /// A unicycle that turns 0.25 rad and gains 0.05 m/tick a tick (a vehicle of the paper's scale
    /// that turns about in 13 ticks and reaches its top speed in 10).
    pub const UNICYCLE: Vehicle = Vehicle::Unicycle {
        turn_rate: 0.25,
        accel: 0.05,
    };

    /// Whether this is the paper's point mass (then a file leaves it out).
    pub fn is_point_mass(&self) -> bool {
        *self == Vehicle::PointMass
    }

    /// The kind's name.
    pub fn kind(&self) -> &'static str {
        match self {
            Vehicle::PointMass => "point-mass",
            Vehicle::Unicycle { .. } => "unicycle",
        }
    }

    /// The vehicle of a kind, with the defaults above.
    pub fn from_name(s: &str) -> Result<Vehicle, Error> {
        match s {
            "point-mass" => Ok(Vehicle::PointMass),
            "unicycle" => Ok(Vehicle::UNICYCLE),
            _ => Err(Error::field(
                "vehicle",
                format!("unknown vehicle {s:?}; expected point-mass or unicycle"),
            )),
        }
    }

    /// Checks the limits by name.
    pub fn validate(&self) -> Result<(), Error> {
        if let Vehicle::Unicycle { turn_rate, accel } = self {
            check_range(
                "vehicle.turn_rate",
                *turn_rate,
                1e-3,
                std::f64::consts::PI,
                "rad/tick",
            )?;
            check_range("vehicle.accel", *accel, 1e-4, 10.0, "m/tick²")?;
        }
        Ok(())
    }

    /// The motion for the command `cmd` (already within `v_max`) towards a point `reach` away (the
    /// key point), updating the heading and speed.
    ///
    /// A unicycle also holds its speed to what lets it turn onto the point (ours): a point `reach`
    /// away and `δ` off the heading lies on the circle through the vehicle tangent to its heading,
    /// of radius `reach / (2·|sin δ|)`; faster than `turn_rate` times that radius the vehicle
    /// cannot turn onto it and circles the point instead of reaching it. Heading straight for the
    /// point (δ = 0) nothing holds it back, so it keeps up with a key point that moves.
    pub fn track(
        &self,
        cmd: Vec2,
        reach: f64,
        heading: &mut f64,
        speed: &mut f64,
        v_max: f64,
    ) -> Vec2 {
        let Vehicle::Unicycle { turn_rate, accel } = *self else {
            return cmd;
        };
        let want = cmd.length();
        let (mut left, mut onto) = (0.0, f64::INFINITY);
        if want > 0.0 {
            let delta = wrap_angle(cmd.heading() - *heading);
            let turn = delta.clamp(-turn_rate, turn_rate);
            *heading = wrap_angle(*heading + turn);
            left = delta - turn;
            let off = libm::fabs(libm::sin(delta));
            if off > 0.0 {
                onto = turn_rate * reach / (2.0 * off);
            }
        }
        let target = (want * libm::cos(left).max(0.0)).min(onto);
        *speed = (*speed + (target - *speed).clamp(-accel, accel)).clamp(0.0, v_max);
        Vec2::from_heading(*heading) * *speed
    }
}

/// An AUV that fails at a tick: it stops where it is and becomes an obstacle of its hull's size.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Failure {
    /// Which AUV.
    pub auv: usize,
    /// At which tick (≥ 1).
    pub step: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unicycle_turns_and_speeds_up_within_its_limits() {
        let v = Vehicle::UNICYCLE;
        let (mut h, mut s) = (0.0, 0.0);
        // Asked to go straight back: it turns at its rate and does not drive off the wrong way.
        let m = v.track(Vec2::new(-0.5, 0.0), 50.0, &mut h, &mut s, 0.5);
        assert!((h.abs() - 0.25).abs() < 1e-12 && s == 0.0 && m == Vec2::ZERO);
        let mut last = s;
        for _ in 0..40 {
            v.track(Vec2::new(-0.5, 0.0), 50.0, &mut h, &mut s, 0.5);
            assert!(s - last <= 0.05 + 1e-12 && s <= 0.5);
            last = s;
        }
        assert!((h.abs() - std::f64::consts::PI).abs() < 1e-9 && (s - 0.5).abs() < 1e-12);
        assert_eq!(
            Vehicle::PointMass.track(Vec2::new(0.1, 0.2), 1.0, &mut h, &mut s, 0.5),
            Vec2::new(0.1, 0.2)
        );
    }

    #[test]
    fn a_unicycle_slows_to_turn_onto_a_near_point_and_keeps_its_speed_heading_straight_for_it() {
        let v = Vehicle::UNICYCLE;
        // 1 m away, 0.3 rad off: on a circle of radius 1 / (2 sin 0.3) m, which 0.25 rad a tick
        // holds only at 0.25 / (2 sin 0.3) m/tick.
        let (mut h, mut s) = (0.0, 0.5);
        for _ in 0..20 {
            v.track(Vec2::from_heading(0.3) * 0.5, 1.0, &mut h, &mut s, 0.5);
            h = 0.0; // (the point stays as far off)
        }
        let want = 0.25 / (2.0 * libm::sin(0.3));
        assert!((s - want).abs() < 1e-12, "{s} against {want}");
        // Straight ahead, however near: full speed.
        let (mut h, mut s) = (0.0, 0.5);
        v.track(Vec2::new(0.5, 0.0), 0.01, &mut h, &mut s, 0.5);
        assert_eq!(s, 0.5);
    }

    #[test]
    fn limits_are_checked_by_name() {
        let e = Vehicle::Unicycle {
            turn_rate: 0.0,
            accel: 0.1,
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.field.as_deref(), Some("vehicle.turn_rate"));
    }
}
