//! Plane geometry: the vector type, the angle helpers, the world's bounds.
//!
//! The vector type is glam's `DVec2` (named [`Vec2`] here: every vector of the method is a point or a
//! displacement in the plane, in metres). Determinism is pinned bit for bit (`ARCHITECTURE.md`,
//! "Determinism"), so the core uses only the part of glam that is plain IEEE arithmetic, correctly
//! rounded on every target: `+ − × ÷`, `sqrt`, `dot`, `length`, `distance`, `perp`, `perp_dot`,
//! `lerp_monotonic`. glam's trigonometry (`from_angle`, `to_angle`, `rotate_towards`, …) goes through
//! std, whose precision is unspecified per platform, and its `normalize*` and `clamp_length*` multiply
//! by a reciprocal where the pinned runs divide; `clippy.toml` refuses all of those in this crate. What
//! the method needs beyond plain arithmetic is the [`Planar`] trait below, with `libm` for every
//! transcendental and no `mul_add`.

use serde::{Deserialize, Serialize};

/// A point or displacement in the plane, in metres: glam's `DVec2`. Scenario files write it as
/// `[x, y]`. `x` is east (or "ahead" in a formation's own frame), `y` north (or "to the left").
pub type Vec2 = glam::DVec2;

/// What the method needs of a plane vector beyond glam's plain arithmetic, each operation in the exact
/// order the pinned trajectories were made with (and every transcendental through `libm`).
pub trait Planar: Sized {
    /// The unit vector at heading `a` (radians, counter-clockwise from +x), by `libm::cos`/`sin`.
    fn from_heading(a: f64) -> Self;
    /// The heading of `self` in (−π, π], by `libm::atan2`.
    fn heading(self) -> f64;
    /// The unit vector along `self` (divided by its length), or zero when `self` is zero or not
    /// finite: never a division by a zero length.
    fn unit_or_zero(self) -> Self;
    /// `self` shortened to at most `max` in length, keeping its direction: the PSO's clamp by norm,
    /// `v · (max / |v|)`.
    fn clamp_norm(self, max: f64) -> Self;
    /// `self` rotated by the angle whose cosine and sine are given.
    fn rotate_cs(self, c: f64, s: f64) -> Self;
    /// `self` rotated by `a` radians (cosine and sine by `libm`).
    fn rotated_by(self, a: f64) -> Self;
}

impl Planar for Vec2 {
    fn from_heading(a: f64) -> Vec2 {
        Vec2::new(libm::cos(a), libm::sin(a))
    }

    fn heading(self) -> f64 {
        libm::atan2(self.y, self.x)
    }

    fn unit_or_zero(self) -> Vec2 {
        let l = self.length();
        if l > 0.0 && l.is_finite() {
            self / l
        } else {
            Vec2::ZERO
        }
    }

    fn clamp_norm(self, max: f64) -> Vec2 {
        let l2 = self.length_squared();
        if l2 > max * max {
            self * (max / l2.sqrt())
        } else {
            self
        }
    }

    fn rotate_cs(self, c: f64, s: f64) -> Vec2 {
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }

    fn rotated_by(self, a: f64) -> Vec2 {
        self.rotate_cs(libm::cos(a), libm::sin(a))
    }
}

/// An angle wrapped into [−π, π).
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if !a.is_finite() {
        return 0.0;
    }
    let w = a - TAU * libm::floor((a + PI) / TAU);
    // Rounding can land exactly on π; fold it back so the range stays half-open.
    if w >= PI {
        w - TAU
    } else {
        w
    }
}

/// `3t² − 2t³` for `t` in [0, 1] (clamped): the smooth morph's easing.
pub fn smoothstep(t: f64) -> f64 {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    t * t * (3.0 - 2.0 * t)
}

/// An axis-aligned rectangle: the world's drawing bounds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower-left corner.
    pub min: Vec2,
    /// Upper-right corner.
    pub max: Vec2,
}

impl Bounds {
    /// Width and height.
    pub fn size(&self) -> Vec2 {
        self.max - self.min
    }

    /// Whether `p` lies inside or on the edge.
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// The rectangle shrunk by `by` on every side (to its centre line where it is narrower than
    /// `2·by`).
    pub fn shrunk(&self, by: f64) -> Bounds {
        let c = (self.min + self.max) * 0.5;
        Bounds {
            min: (self.min + Vec2::splat(by)).min(c),
            max: (self.max - Vec2::splat(by)).max(c),
        }
    }

    /// The nearest point of the rectangle to `p` (`p` itself inside).
    pub fn clamp(&self, p: Vec2) -> Vec2 {
        p.max(self.min).min(self.max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_is_half_open() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI) + PI).abs() < 1e-12);
        assert!((wrap_angle(-3.0 * PI) + PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
        assert!((wrap_angle(2.0 * PI + 0.25) - 0.25).abs() < 1e-12);
        assert_eq!(wrap_angle(f64::NAN), 0.0);
    }

    #[test]
    fn unit_or_zero_never_divides_by_zero() {
        assert_eq!(Vec2::ZERO.unit_or_zero(), Vec2::ZERO);
        assert_eq!(Vec2::new(f64::INFINITY, 0.0).unit_or_zero(), Vec2::ZERO);
        assert_eq!(Vec2::new(f64::NAN, 1.0).unit_or_zero(), Vec2::ZERO);
        let n = Vec2::new(3.0, 4.0).unit_or_zero();
        assert_eq!(n, Vec2::new(3.0 / 5.0, 4.0 / 5.0), "divides, bit for bit");
    }

    #[test]
    fn clamp_norm_keeps_heading() {
        let v = Vec2::new(3.0, 4.0).clamp_norm(1.0);
        assert!((v.length() - 1.0).abs() < 1e-15);
        assert!((v.x / v.y - 0.75).abs() < 1e-15);
        assert_eq!(Vec2::new(0.1, 0.1).clamp_norm(1.0), Vec2::new(0.1, 0.1));
    }

    #[test]
    fn rotation_and_heading_agree() {
        let v = Vec2::new(2.0, 0.0).rotated_by(0.75);
        assert!((v.heading() - 0.75).abs() < 1e-15);
        assert!((v.length() - 2.0).abs() < 1e-15);
        assert_eq!(Vec2::from_heading(0.0), Vec2::X);
        // rotate_cs is glam's complex product by (c, s): the same products in the same order.
        let (c, s) = (libm::cos(0.3), libm::sin(0.3));
        let w = Vec2::new(1.25, -0.5);
        assert_eq!(w.rotate_cs(c, s), w.rotate(Vec2::new(c, s)));
    }

    #[test]
    fn scenario_files_keep_the_pair_form() {
        let v: Vec2 = serde_json::from_str("[1.5, -2]").unwrap();
        assert_eq!(v, Vec2::new(1.5, -2.0));
        assert_eq!(serde_json::to_string(&v).unwrap(), "[1.5,-2.0]");
        assert!(serde_json::from_str::<Vec2>("[1]").is_err());
    }
}
