//! Static obstacles (docs/METHOD.md §7): circle, ellipse, rotatable rectangle and simple polygon (convex or
//! not), each with a signed distance `D(q)` (negative inside) and its outward unit gradient `n(q)`.
//!
//! [`Obstacle`] is the description a scenario file holds; [`Prepared`] is the same shape with what a
//! query needs computed once (cosine and sine of the angle, a bounding circle, the polygon's
//! orientation), so a per-tick query does no trigonometry (`prepared.rs`).
//!
//! The ellipse uses its true Euclidean distance: the closest point solves Eberly's equation
//! `F(t) = (e0·y0/(t+e0²))² + (e1·y1/(t+e1²))² − 1 = 0` ("Distance from a point to an ellipse", 2013)
//! for the largest root. `F` is convex and decreasing on `t > −e1²` and positive at the lower bound
//! `t0 = −e1² + e1·y1`, so Newton's method from `t0` climbs to the root monotonically; it reaches
//! machine precision in a handful of steps (the tests check 1e-6 m at 10:1). The closed-form
//! "scaled radius" approximation is off by metres at 4:1 and is not used anywhere.

mod grid;
mod prepared;

pub use grid::{each, Each, ObstacleGrid};
pub use prepared::Prepared;

use crate::error::{check_range, Error};
use crate::geometry::Planar;
use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};

/// A static obstacle, as a scenario file describes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", try_from = "ObstacleFile")]
pub enum Obstacle {
    /// A disc.
    Circle {
        /// Centre, m.
        center: Vec2,
        /// Radius, m.
        radius: f64,
    },
    /// An ellipse, rotated by `angle` (radians, counter-clockwise).
    Ellipse {
        /// Centre, m.
        center: Vec2,
        /// Semi-axes `[a, b]` along the ellipse's own x and y, m.
        semi_axes: Vec2,
        /// Rotation, rad.
        #[serde(default)]
        angle: f64,
    },
    /// A rectangle, rotated by `angle` (radians, counter-clockwise).
    Rectangle {
        /// Centre, m.
        center: Vec2,
        /// Full width and height `[w, h]` along its own axes, m.
        size: Vec2,
        /// Rotation, rad.
        #[serde(default)]
        angle: f64,
    },
    /// A simple polygon, convex or concave, vertices in either order.
    Polygon {
        /// Vertices, m; at least 3, at most [`MAX_POLYGON_VERTICES`].
        vertices: Vec<Vec2>,
    },
}

/// An obstacle as a file holds it, read flat (`tagged.rs`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleFile {
    kind: String,
    center: Option<Vec2>,
    radius: Option<f64>,
    semi_axes: Option<Vec2>,
    size: Option<Vec2>,
    angle: Option<f64>,
    vertices: Option<Vec<Vec2>>,
}

impl TryFrom<ObstacleFile> for Obstacle {
    type Error = String;
    fn try_from(f: ObstacleFile) -> Result<Obstacle, String> {
        use crate::tagged::{need, only, unknown};
        let k = f.kind.as_str();
        let present = [
            ("center", f.center.is_some()),
            ("radius", f.radius.is_some()),
            ("semi_axes", f.semi_axes.is_some()),
            ("size", f.size.is_some()),
            ("angle", f.angle.is_some()),
            ("vertices", f.vertices.is_some()),
        ];
        let what = "obstacle";
        let allowed: &[&str] = match k {
            "circle" => &["center", "radius"],
            "ellipse" => &["center", "semi_axes", "angle"],
            "rectangle" => &["center", "size", "angle"],
            "polygon" => &["vertices"],
            _ => return Err(unknown(what, k, &Obstacle::KINDS)),
        };
        only(what, k, &present, allowed)?;
        let center = || need(f.center, k, what, "center");
        Ok(match k {
            "circle" => Obstacle::Circle {
                center: center()?,
                radius: need(f.radius, k, what, "radius")?,
            },
            "ellipse" => Obstacle::Ellipse {
                center: center()?,
                semi_axes: need(f.semi_axes, k, what, "semi_axes")?,
                angle: f.angle.unwrap_or(0.0),
            },
            "rectangle" => Obstacle::Rectangle {
                center: center()?,
                size: need(f.size, k, what, "size")?,
                angle: f.angle.unwrap_or(0.0),
            },
            _ => Obstacle::Polygon {
                vertices: need(f.vertices, k, what, "vertices")?,
            },
        })
    }
}

/// Largest accepted polygon.
pub const MAX_POLYGON_VERTICES: usize = 256;
/// Largest accepted size of any obstacle dimension, m.
pub const MAX_SIZE: f64 = 10_000.0;
/// Largest accepted coordinate, m.
pub const MAX_COORD: f64 = 1.0e6;

/// The result of a distance query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    /// Signed distance from the query point to the boundary, m: negative inside.
    pub distance: f64,
    /// Outward unit normal at the closest boundary point (the gradient of the signed distance).
    pub normal: Vec2,
}

impl Obstacle {
    /// The point that drags, rotates and scales the obstacle: its centre (a polygon's vertex mean).
    pub fn center(&self) -> Vec2 {
        match self {
            Obstacle::Circle { center, .. }
            | Obstacle::Ellipse { center, .. }
            | Obstacle::Rectangle { center, .. } => *center,
            Obstacle::Polygon { vertices } => {
                let mut s = Vec2::ZERO;
                for v in vertices {
                    s += *v;
                }
                s / vertices.len().max(1) as f64
            }
        }
    }

    /// The obstacle kinds, as [`Obstacle::kind`] and [`Obstacle::example`] name them.
    pub const KINDS: [&'static str; 4] = ["circle", "ellipse", "rectangle", "polygon"];

    /// An example obstacle of a kind (one of [`Obstacle::KINDS`]) about `c`: what the page's "add"
    /// buttons place.
    pub fn example(kind: &str, c: Vec2) -> Result<Obstacle, Error> {
        Ok(match kind {
            "circle" => Obstacle::Circle {
                center: c,
                radius: 3.0,
            },
            "ellipse" => Obstacle::Ellipse {
                center: c,
                semi_axes: Vec2::new(5.0, 2.5),
                angle: 0.3,
            },
            "rectangle" => Obstacle::Rectangle {
                center: c,
                size: Vec2::new(6.0, 4.0),
                angle: 0.0,
            },
            "polygon" => Obstacle::Polygon {
                vertices: vec![
                    c + Vec2::new(-4.0, -3.0),
                    c + Vec2::new(4.0, -3.0),
                    c + Vec2::new(4.0, 3.0),
                    c + Vec2::new(0.0, 0.5),
                    c + Vec2::new(-4.0, 3.0),
                ],
            },
            _ => {
                return Err(Error::field(
                    "obstacle",
                    format!(
                        "unknown obstacle kind {kind:?}; expected {}",
                        Self::KINDS.join(", ")
                    ),
                ))
            }
        })
    }

    /// Short name of the kind, as in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            Obstacle::Circle { .. } => "circle",
            Obstacle::Ellipse { .. } => "ellipse",
            Obstacle::Rectangle { .. } => "rectangle",
            Obstacle::Polygon { .. } => "polygon",
        }
    }

    /// The obstacle moved by `delta`.
    pub fn translated(&self, delta: Vec2) -> Obstacle {
        let mut o = self.clone();
        match &mut o {
            Obstacle::Circle { center, .. }
            | Obstacle::Ellipse { center, .. }
            | Obstacle::Rectangle { center, .. } => *center += delta,
            Obstacle::Polygon { vertices } => vertices.iter_mut().for_each(|v| *v += delta),
        }
        o
    }

    /// The obstacle scaled by `k` about its centre.
    pub fn scaled(&self, k: f64) -> Obstacle {
        let mut o = self.clone();
        let c = self.center();
        match &mut o {
            Obstacle::Circle { radius, .. } => *radius *= k,
            Obstacle::Ellipse { semi_axes, .. } => *semi_axes *= k,
            Obstacle::Rectangle { size, .. } => *size *= k,
            Obstacle::Polygon { vertices } => {
                vertices.iter_mut().for_each(|v| *v = c + (*v - c) * k)
            }
        }
        o
    }

    /// The obstacle rotated by `da` radians about its centre (a circle is unchanged).
    pub fn rotated(&self, da: f64) -> Obstacle {
        let mut o = self.clone();
        let c = self.center();
        match &mut o {
            Obstacle::Circle { .. } => {}
            Obstacle::Ellipse { angle, .. } | Obstacle::Rectangle { angle, .. } => {
                *angle = crate::geometry::wrap_angle(*angle + da)
            }
            Obstacle::Polygon { vertices } => {
                let (cs, sn) = (libm::cos(da), libm::sin(da));
                vertices
                    .iter_mut()
                    .for_each(|v| *v = c + (*v - c).rotate_cs(cs, sn))
            }
        }
        o
    }

    /// Checks every field; `path` names the obstacle in messages (e.g. `obstacles[1]`).
    pub fn validate(&self, path: &str) -> Result<(), Error> {
        let point = |p: Vec2, field: &str| -> Result<(), Error> {
            check_range(
                &format!("{path}.{field}[0]"),
                p.x,
                -MAX_COORD,
                MAX_COORD,
                "m",
            )?;
            check_range(
                &format!("{path}.{field}[1]"),
                p.y,
                -MAX_COORD,
                MAX_COORD,
                "m",
            )
        };
        let positive = |v: f64, field: &str| -> Result<(), Error> {
            if v.is_finite() && v > 0.0 && v <= MAX_SIZE {
                Ok(())
            } else {
                Err(Error::field(
                    format!("{path}.{field}"),
                    format!(
                        "must be a number in (0, {MAX_SIZE}] m, got {}",
                        crate::error::num(v)
                    ),
                ))
            }
        };
        let angle = |a: f64| check_range(&format!("{path}.angle"), a, -1.0e3, 1.0e3, "rad");
        match self {
            Obstacle::Circle { center, radius } => {
                point(*center, "center")?;
                positive(*radius, "radius")
            }
            Obstacle::Ellipse {
                center,
                semi_axes,
                angle: a,
            } => {
                point(*center, "center")?;
                positive(semi_axes.x, "semi_axes[0]")?;
                positive(semi_axes.y, "semi_axes[1]")?;
                let ratio = semi_axes.x.max(semi_axes.y) / semi_axes.x.min(semi_axes.y);
                if ratio > 100.0 {
                    return Err(Error::field(
                        format!("{path}.semi_axes"),
                        format!("axis ratio must be at most 100:1, got {ratio:.1}:1"),
                    ));
                }
                angle(*a)
            }
            Obstacle::Rectangle {
                center,
                size,
                angle: a,
            } => {
                point(*center, "center")?;
                positive(size.x, "size[0]")?;
                positive(size.y, "size[1]")?;
                angle(*a)
            }
            Obstacle::Polygon { vertices } => {
                let n = vertices.len();
                if !(3..=MAX_POLYGON_VERTICES).contains(&n) {
                    return Err(Error::field(
                        format!("{path}.vertices"),
                        format!("must have 3 to {MAX_POLYGON_VERTICES} points, got {n}"),
                    ));
                }
                for (i, v) in vertices.iter().enumerate() {
                    point(*v, &format!("vertices[{i}]"))?;
                }
                if let Some((i, j)) = self_intersection(vertices) {
                    return Err(Error::field(
                        format!("{path}.vertices"),
                        format!("edges {i} and {j} cross: the polygon must be simple"),
                    ));
                }
                if signed_area(vertices).abs() < 1e-9 {
                    return Err(Error::field(
                        format!("{path}.vertices"),
                        "the polygon has no area".to_string(),
                    ));
                }
                let extent = vertices
                    .iter()
                    .map(|v| v.distance(self.center()))
                    .fold(0.0, f64::max);
                positive(extent, "vertices (extent)")
            }
        }
    }
}

/// Signed area of a polygon: positive when its vertices run counter-clockwise.
pub fn signed_area(vs: &[Vec2]) -> f64 {
    let n = vs.len();
    (0..n).map(|i| vs[i].perp_dot(vs[(i + 1) % n])).sum::<f64>() * 0.5
}

fn segments_cross(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let o = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp_dot(r - p);
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // Touching or collinear overlap also makes the polygon non-simple.
    let on = |p: Vec2, q: Vec2, r: Vec2| {
        o(p, q, r) == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(c, d, a) || on(c, d, b) || on(a, b, c) || on(a, b, d)
}

/// The first pair of non-adjacent edges that cross, if any.
fn self_intersection(vs: &[Vec2]) -> Option<(usize, usize)> {
    let n = vs.len();
    for i in 0..n {
        for j in i + 1..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                continue;
            }
            if segments_cross(vs[i], vs[(i + 1) % n], vs[j], vs[(j + 1) % n]) {
                return Some((i, j));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_validation_names_the_crossing_edges() {
        let bowtie = Obstacle::Polygon {
            vertices: vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(2.0, 2.0),
                Vec2::new(2.0, 0.0),
                Vec2::new(0.0, 2.0),
            ],
        };
        let e = bowtie.validate("obstacles[0]").unwrap_err().to_string();
        assert!(e.contains("obstacles[0].vertices"), "{e}");
        assert!(e.contains("cross"), "{e}");
    }
}
