//! Static obstacles (docs/METHOD.md §7): circle, ellipse, rotatable rectangle and simple polygon (convex or
//! not), each with a signed distance `D(q)` (negative inside) and its outward unit gradient `n(q)`.
//!
//! [`Obstacle`] is the description a scenario file holds; [`Prepared`] is the same shape with what a
//! query needs computed once (cosine and sine of the angle, a bounding circle, the polygon's
//! orientation), so a per-tick query does no trigonometry.
//!
//! The ellipse uses its true Euclidean distance: the closest point solves Eberly's equation
//! `F(t) = (e0·y0/(t+e0²))² + (e1·y1/(t+e1²))² − 1 = 0` ("Distance from a point to an ellipse", 2013)
//! for the largest root. `F` is convex and decreasing on `t > −e1²` and positive at the lower bound
//! `t0 = −e1² + e1·y1`, so Newton's method from `t0` climbs to the root monotonically; it reaches
//! machine precision in a handful of steps (the tests check 1e-6 m at 10:1). The closed-form
//! "scaled radius" approximation is off by metres at 4:1 and is not used anywhere.

use crate::error::{check_range, Error};
use crate::geometry::Planar;
use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};

/// A static obstacle, as a scenario file describes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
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
                    format!("must be a number in (0, {MAX_SIZE}] m, got {v}"),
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

/// An obstacle ready for queries.
#[derive(Clone, Debug)]
pub struct Prepared {
    geom: Geom,
    /// Centre of the bounding circle.
    pub center: Vec2,
    /// Radius of a circle about `center` that contains the obstacle.
    pub bound_radius: f64,
}

#[derive(Clone, Debug)]
enum Geom {
    Circle {
        radius: f64,
    },
    Ellipse {
        /// Semi-axes ordered so that `e0 >= e1`.
        e0: f64,
        e1: f64,
        /// Rotation of the `e0` axis.
        cos: f64,
        sin: f64,
    },
    Rectangle {
        half: Vec2,
        cos: f64,
        sin: f64,
    },
    Polygon {
        vertices: Vec<Vec2>,
        /// +1 when the vertices run counter-clockwise.
        orientation: f64,
    },
}

impl AsRef<Prepared> for Prepared {
    fn as_ref(&self) -> &Prepared {
        self
    }
}

impl Prepared {
    /// Prepares a (validated) obstacle.
    pub fn new(o: &Obstacle) -> Prepared {
        let center = o.center();
        match o {
            Obstacle::Circle { radius, .. } => Prepared {
                geom: Geom::Circle { radius: *radius },
                center,
                bound_radius: *radius,
            },
            Obstacle::Ellipse {
                semi_axes, angle, ..
            } => {
                let (mut a, b) = (*angle, semi_axes);
                let (e0, e1) = if b.x >= b.y {
                    (b.x, b.y)
                } else {
                    a += std::f64::consts::FRAC_PI_2;
                    (b.y, b.x)
                };
                Prepared {
                    geom: Geom::Ellipse {
                        e0,
                        e1,
                        cos: libm::cos(a),
                        sin: libm::sin(a),
                    },
                    center,
                    bound_radius: e0,
                }
            }
            Obstacle::Rectangle { size, angle, .. } => Prepared {
                geom: Geom::Rectangle {
                    half: *size * 0.5,
                    cos: libm::cos(*angle),
                    sin: libm::sin(*angle),
                },
                center,
                bound_radius: (*size * 0.5).length(),
            },
            Obstacle::Polygon { vertices } => Prepared {
                bound_radius: vertices
                    .iter()
                    .map(|v| v.distance(center))
                    .fold(0.0, f64::max),
                geom: Geom::Polygon {
                    vertices: vertices.clone(),
                    orientation: if signed_area(vertices) >= 0.0 {
                        1.0
                    } else {
                        -1.0
                    },
                },
                center,
            },
        }
    }

    /// A lower bound of the signed distance, from the bounding circle alone (cheap culling).
    #[inline]
    pub fn distance_lower_bound(&self, q: Vec2) -> f64 {
        q.distance(self.center) - self.bound_radius
    }

    /// Whether `q` is within `extra` of the bounding circle (squared distances: no square root).
    #[inline]
    pub fn within(&self, q: Vec2, extra: f64) -> bool {
        let r = self.bound_radius + extra;
        q.distance_squared(self.center) <= r * r
    }

    /// A lower bound of the signed distance, tighter than the bounding circle for elongated shapes:
    /// the distance to the shape's bounding box in its own frame (exact for circles).
    #[inline]
    pub fn box_lower_bound(&self, q: Vec2) -> f64 {
        let local = |cos: f64, sin: f64, h: Vec2| {
            let p = (q - self.center).rotate_cs(cos, -sin);
            let dx = p.x.abs() - h.x;
            let dy = p.y.abs() - h.y;
            if dx > 0.0 && dy > 0.0 {
                (dx * dx + dy * dy).sqrt()
            } else {
                dx.max(dy).max(0.0)
            }
        };
        match &self.geom {
            Geom::Circle { radius } => q.distance(self.center) - radius,
            Geom::Ellipse { e0, e1, cos, sin } => local(*cos, *sin, Vec2::new(*e0, *e1)),
            Geom::Rectangle { half, cos, sin } => local(*cos, *sin, *half),
            Geom::Polygon { .. } => self.distance_lower_bound(q),
        }
    }

    /// Signed distance and outward normal at `q`.
    pub fn probe(&self, q: Vec2) -> Probe {
        match &self.geom {
            Geom::Circle { radius } => {
                let d = q - self.center;
                let l = d.length();
                let normal = if l > 0.0 { d / l } else { Vec2::new(1.0, 0.0) };
                Probe {
                    distance: l - radius,
                    normal,
                }
            }
            Geom::Ellipse { e0, e1, cos, sin } => {
                let p = (q - self.center).rotate_cs(*cos, -*sin);
                let (d, n) = ellipse_probe(*e0, *e1, p);
                Probe {
                    distance: d,
                    normal: n.rotate_cs(*cos, *sin),
                }
            }
            Geom::Rectangle { half, cos, sin } => {
                let p = (q - self.center).rotate_cs(*cos, -*sin);
                let (d, n) = box_probe(*half, p);
                Probe {
                    distance: d,
                    normal: n.rotate_cs(*cos, *sin),
                }
            }
            Geom::Polygon {
                vertices,
                orientation,
            } => polygon_probe(vertices, *orientation, q),
        }
    }

    /// Signed distance only.
    pub fn distance(&self, q: Vec2) -> f64 {
        self.probe(q).distance
    }

    /// The support function: the largest projection of any point of the obstacle onto the unit
    /// vector `dir`. "Past the obstacle along the goal direction" compares against this.
    pub fn support(&self, dir: Vec2) -> f64 {
        let c = self.center.dot(dir);
        match &self.geom {
            Geom::Circle { radius } => c + radius,
            Geom::Ellipse { e0, e1, cos, sin } => {
                let d = dir.rotate_cs(*cos, -*sin);
                c + ((e0 * d.x) * (e0 * d.x) + (e1 * d.y) * (e1 * d.y)).sqrt()
            }
            Geom::Rectangle { half, cos, sin } => {
                let d = dir.rotate_cs(*cos, -*sin);
                c + (half.x * d.x).abs() + (half.y * d.y).abs()
            }
            Geom::Polygon { vertices, .. } => vertices
                .iter()
                .map(|v| v.dot(dir))
                .fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

fn sign_of(v: f64) -> f64 {
    if v < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// Signed distance and outward normal of an axis-aligned box of half extents `h` at the origin.
fn box_probe(h: Vec2, p: Vec2) -> (f64, Vec2) {
    let dx = p.x.abs() - h.x;
    let dy = p.y.abs() - h.y;
    if dx > 0.0 || dy > 0.0 {
        let q = Vec2::new(dx.max(0.0), dy.max(0.0));
        let l = q.length();
        (l, Vec2::new(q.x * sign_of(p.x), q.y * sign_of(p.y)) / l)
    } else if dx > dy {
        (dx, Vec2::new(sign_of(p.x), 0.0))
    } else {
        (dy, Vec2::new(0.0, sign_of(p.y)))
    }
}

/// Closest point on the ellipse `(x/e0)² + (y/e1)² = 1` (with `e0 >= e1 > 0`) to a point in the first
/// quadrant, after Eberly.
fn ellipse_closest_first_quadrant(e0: f64, e1: f64, y0: f64, y1: f64) -> Vec2 {
    if y1 > 0.0 {
        if y0 > 0.0 {
            let (a2, b2) = (e0 * e0, e1 * e1);
            let (ey0, ey1) = (e0 * y0, e1 * y1);
            // Both −e1² + e1·y1 and −e0² + e0·y0 are lower bounds of the root with F ≥ 0 there.
            let mut t = (-b2 + ey1).max(-a2 + ey0);
            for _ in 0..100 {
                // Three divisions a step: the two reciprocals and the Newton quotient.
                let (i0, i1) = (1.0 / (t + a2), 1.0 / (t + b2));
                let (r0, r1) = (ey0 * i0, ey1 * i1);
                let f = r0 * r0 + r1 * r1 - 1.0;
                if f <= 0.0 {
                    break;
                }
                let dt = f / (2.0 * (r0 * r0 * i0 + r1 * r1 * i1));
                t += dt;
                // Converged to the last bits of t (quadratic convergence: one more step changes
                // nothing but the final ulp).
                if dt <= 1e-15 * (t + a2) {
                    break;
                }
            }
            Vec2::new(a2 * y0 / (t + a2), b2 * y1 / (t + b2))
        } else {
            Vec2::new(0.0, e1)
        }
    } else {
        let numer = e0 * y0;
        let denom = e0 * e0 - e1 * e1;
        if numer < denom {
            let x0 = e0 * numer / denom;
            let r = x0 / e0;
            Vec2::new(x0, e1 * (1.0 - r * r).max(0.0).sqrt())
        } else {
            Vec2::new(e0, 0.0)
        }
    }
}

/// Signed distance and outward normal of the ellipse with semi-axes `e0 >= e1` at the origin.
fn ellipse_probe(e0: f64, e1: f64, p: Vec2) -> (f64, Vec2) {
    let (sx, sy) = (sign_of(p.x), sign_of(p.y));
    let y = Vec2::new(p.x.abs(), p.y.abs());
    let x = ellipse_closest_first_quadrant(e0, e1, y.x, y.y);
    let inside = (y.x / e0) * (y.x / e0) + (y.y / e1) * (y.y / e1) < 1.0;
    let s = if inside { -1.0 } else { 1.0 };
    let d = y - x;
    let l = d.length();
    let n = if l > 1e-12 {
        d * (s / l)
    } else {
        Vec2::new(x.x / (e0 * e0), x.y / (e1 * e1)).unit_or_zero()
    };
    (s * l, Vec2::new(n.x * sx, n.y * sy))
}

/// Signed distance and outward normal of a simple polygon (even–odd rule for inside).
fn polygon_probe(vs: &[Vec2], orientation: f64, q: Vec2) -> Probe {
    let n = vs.len();
    let mut best = f64::INFINITY;
    let mut closest = vs[0];
    let mut edge_normal = Vec2::new(1.0, 0.0);
    let mut inside = false;
    for i in 0..n {
        let a = vs[i];
        let b = vs[(i + 1) % n];
        let e = b - a;
        let l2 = e.length_squared();
        let t = if l2 > 0.0 {
            ((q - a).dot(e) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let c = a + e * t;
        let d2 = q.distance_squared(c);
        if d2 < best {
            best = d2;
            closest = c;
            // Outward normal of edge a→b for a counter-clockwise polygon is (e.y, −e.x).
            edge_normal = Vec2::new(e.y, -e.x).unit_or_zero() * orientation;
        }
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if q.x < x {
                inside = !inside;
            }
        }
    }
    let l = best.sqrt();
    let s = if inside { -1.0 } else { 1.0 };
    let normal = if l > 1e-12 {
        (q - closest) * (s / l)
    } else {
        edge_normal
    };
    Probe {
        distance: s * l,
        normal,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_distance_and_normal() {
        let c = Prepared::new(&Obstacle::Circle {
            center: Vec2::new(1.0, 1.0),
            radius: 2.0,
        });
        let p = c.probe(Vec2::new(4.0, 1.0));
        assert!((p.distance - 1.0).abs() < 1e-15);
        assert_eq!(p.normal, Vec2::new(1.0, 0.0));
        assert!((c.distance(Vec2::new(1.0, 1.5)) + 1.5).abs() < 1e-15);
        // At the exact centre the normal is still a unit vector.
        assert!((c.probe(Vec2::new(1.0, 1.0)).normal.length() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn rectangle_inside_pushes_out_through_the_nearest_side() {
        let r = Prepared::new(&Obstacle::Rectangle {
            center: Vec2::ZERO,
            size: Vec2::new(4.0, 2.0),
            angle: 0.0,
        });
        let p = r.probe(Vec2::new(0.5, 0.8));
        assert!((p.distance + 0.2).abs() < 1e-12);
        assert_eq!(p.normal, Vec2::new(0.0, 1.0));
    }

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

    #[test]
    fn support_of_a_rotated_rectangle() {
        let r = Prepared::new(&Obstacle::Rectangle {
            center: Vec2::new(10.0, 0.0),
            size: Vec2::new(2.0, 2.0),
            angle: std::f64::consts::FRAC_PI_4,
        });
        assert!((r.support(Vec2::new(1.0, 0.0)) - (10.0 + 2f64.sqrt())).abs() < 1e-12);
    }
}
