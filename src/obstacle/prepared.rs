//! [`Prepared`]: an obstacle with what its queries need computed once, and the queries: signed
//! distance and outward normal (circle, rectangle, the ellipse's true distance by Newton on Eberly's
//! equation, polygon), bounding-circle and box culling, support along a direction.

use super::{signed_area, Obstacle, Probe};
use crate::geometry::{Planar, Vec2};

/// An obstacle ready for queries.
#[derive(Clone, Debug)]
pub struct Prepared {
    geom: Geom,
    /// Centre of the bounding circle.
    pub center: Vec2,
    /// Radius of a circle about `center` that contains the obstacle.
    pub bound_radius: f64,
    /// How far the obstacle moved over the last tick (zero for a still one): the guard and the
    /// collision count test the AUV's step relative to it.
    pub moved: Vec2,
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
                moved: Vec2::ZERO,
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
                    moved: Vec2::ZERO,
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
                moved: Vec2::ZERO,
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
                moved: Vec2::ZERO,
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

    /// Whether `q` is at least `by` from the obstacle (the bounding circle first, the exact
    /// distance only when it cannot tell).
    #[inline]
    pub fn clear_by(&self, q: Vec2, by: f64) -> bool {
        self.distance_lower_bound(q) >= by || self.distance(q) >= by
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

    /// Whether a point moving straight from `a` to `b` comes closer than `reach` to the obstacle
    /// anywhere on the way (a hull of radius `reach` touches it), with `da` and `db` its signed
    /// distances at the ends (or lower bounds of them). What a test of the ends alone misses: a
    /// step long enough to pass through a thin ellipse with both ends clear.
    pub fn path_touches(&self, a: Vec2, b: Vec2, da: f64, db: f64, reach: f64) -> bool {
        self.path_touch(a, b, da, db, reach).is_some()
    }

    /// [`Prepared::path_touches`] with its witness: the distance at a point of the way closer than
    /// `reach` (an end's, when one is), so a count of touches and the least clearance it reports
    /// agree; `None` when the way stays clear.
    ///
    /// The signed distance changes by at most 1 m per metre, so no point of the segment is closer
    /// than `(da + db − |ab|) / 2`: most steps are settled by that alone. Otherwise conservative
    /// advancement: from a point at distance `c` the next `c − reach` metres are clear, so the march
    /// steps by that, at most 64 times (a path that grazes `reach` so closely that 64 steps do not
    /// pass counts as touching, at the distance last found: the answer errs only towards caution).
    pub fn path_touch(&self, a: Vec2, b: Vec2, da: f64, db: f64, reach: f64) -> Option<f64> {
        let len = a.distance(b);
        if da < reach || db < reach {
            return Some(da.min(db));
        }
        if 0.5 * (da + db - len) >= reach || self.distance_lower_bound(a) - len >= reach {
            return None;
        }
        let dir = (b - a).unit_or_zero();
        let mut t = 0.0;
        let mut c = da;
        for _ in 0..64 {
            t += c - reach;
            if t >= len {
                return None;
            }
            c = self.distance(a + dir * t);
            if c < reach {
                return Some(c);
            }
        }
        Some(c)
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
    fn support_of_a_rotated_rectangle() {
        let r = Prepared::new(&Obstacle::Rectangle {
            center: Vec2::new(10.0, 0.0),
            size: Vec2::new(2.0, 2.0),
            angle: std::f64::consts::FRAC_PI_4,
        });
        assert!((r.support(Vec2::new(1.0, 0.0)) - (10.0 + 2f64.sqrt())).abs() < 1e-12);
    }
}
