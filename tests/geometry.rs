//! Signed distances and gradients of every obstacle kind against brute-force sampling of the
//! boundary, ellipses up to 10:1 (docs/METHOD.md §7).

use shoal::obstacle::{Obstacle, Prepared};
use shoal::rng::SimRng;
use shoal::Planar;
use shoal::Vec2;

/// Closest boundary distance by dense sampling of a parametric boundary, refined by golden-section
/// search around the best sample.
fn brute(boundary: &dyn Fn(f64) -> Vec2, q: Vec2, samples: usize) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..samples {
        let t = k as f64 / samples as f64;
        let d = boundary(t).distance(q);
        if d < best.0 {
            best = (d, t);
        }
    }
    let h = 1.0 / samples as f64;
    let (mut a, mut b) = (best.1 - h, best.1 + h);
    let f = |t: f64| boundary(t.rem_euclid(1.0)).distance(q);
    let g = 0.618_033_988_749_894_9;
    for _ in 0..100 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    f(0.5 * (a + b)).min(best.0)
}

fn ellipse_boundary(c: Vec2, ax: Vec2, angle: f64) -> impl Fn(f64) -> Vec2 {
    move |t: f64| {
        let a = std::f64::consts::TAU * t;
        c + Vec2::new(ax.x * libm::cos(a), ax.y * libm::sin(a)).rotated_by(angle)
    }
}

fn polyline_boundary(vs: Vec<Vec2>) -> impl Fn(f64) -> Vec2 {
    move |t: f64| {
        let n = vs.len();
        let s = t * n as f64;
        let i = (s.floor() as usize).min(n - 1);
        vs[i].lerp_monotonic(vs[(i + 1) % n], s - i as f64)
    }
}

fn check_gradient(o: &Prepared, q: Vec2) {
    let h = 1e-6;
    let fd = Vec2::new(
        (o.distance(q + Vec2::new(h, 0.0)) - o.distance(q - Vec2::new(h, 0.0))) / (2.0 * h),
        (o.distance(q + Vec2::new(0.0, h)) - o.distance(q - Vec2::new(0.0, h))) / (2.0 * h),
    );
    // Skip points on the medial axis, where the distance has a kink.
    if (fd.length() - 1.0).abs() > 1e-3 {
        return;
    }
    let n = o.probe(q).normal;
    assert!((n.length() - 1.0).abs() < 1e-9, "normal not unit at {q:?}");
    assert!(
        (n - fd).length() < 1e-3,
        "normal {n:?} vs finite difference {fd:?} at {q:?}"
    );
}

#[test]
fn ellipse_true_distance_up_to_ten_to_one() {
    let mut rng = SimRng::new(11);
    for ratio in [1.0, 2.0, 4.0, 7.0, 10.0] {
        for _ in 0..6 {
            let a = rng.range(1.0, 12.0);
            let ax = Vec2::new(a, a / ratio);
            let c = Vec2::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0));
            let angle = rng.range(-3.0, 3.0);
            let o = Obstacle::Ellipse {
                center: c,
                semi_axes: ax,
                angle,
            };
            let prep = Prepared::new(&o);
            let boundary = ellipse_boundary(c, ax, angle);
            for _ in 0..40 {
                let q = c + Vec2::new(rng.range(-2.0 * a, 2.0 * a), rng.range(-2.0 * a, 2.0 * a));
                let got = prep.distance(q);
                let want = brute(&boundary, q, 4000);
                let local = (q - c).rotated_by(-angle);
                let inside =
                    (local.x / ax.x) * (local.x / ax.x) + (local.y / ax.y) * (local.y / ax.y) < 1.0;
                assert_eq!(got < 0.0, inside, "sign at {q:?} for {o:?}");
                assert!(
                    (got.abs() - want).abs() <= 1e-6,
                    "ratio {ratio}: |{got}| vs {want} at {q:?} for {o:?}"
                );
                check_gradient(&prep, q);
            }
        }
    }
}

#[test]
fn ellipse_points_on_the_axes_and_at_the_centre() {
    let o = Prepared::new(&Obstacle::Ellipse {
        center: Vec2::ZERO,
        semi_axes: Vec2::new(10.0, 1.0),
        angle: 0.0,
    });
    assert!((o.distance(Vec2::ZERO) + 1.0).abs() < 1e-12);
    assert!((o.distance(Vec2::new(12.0, 0.0)) - 2.0).abs() < 1e-12);
    assert!((o.distance(Vec2::new(0.0, 3.0)) - 2.0).abs() < 1e-12);
    // On the major axis inside, near the tip: the closest point is off the axis.
    let boundary = ellipse_boundary(Vec2::ZERO, Vec2::new(10.0, 1.0), 0.0);
    let q = Vec2::new(9.5, 0.0);
    assert!((o.distance(q).abs() - brute(&boundary, q, 8000)).abs() < 1e-6);
}

#[test]
fn rotated_rectangles_against_sampling() {
    let mut rng = SimRng::new(12);
    for _ in 0..20 {
        let size = Vec2::new(rng.range(0.5, 20.0), rng.range(0.5, 20.0));
        let c = Vec2::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0));
        let angle = rng.range(-3.0, 3.0);
        let o = Obstacle::Rectangle {
            center: c,
            size,
            angle,
        };
        let prep = Prepared::new(&o);
        let h = size * 0.5;
        let corners: Vec<Vec2> = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
            .iter()
            .map(|(sx, sy)| c + Vec2::new(sx * h.x, sy * h.y).rotated_by(angle))
            .collect();
        let boundary = polyline_boundary(corners);
        for _ in 0..40 {
            let q = c + Vec2::new(rng.range(-25.0, 25.0), rng.range(-25.0, 25.0));
            let local = (q - c).rotated_by(-angle);
            let inside = local.x.abs() < h.x && local.y.abs() < h.y;
            let got = prep.distance(q);
            assert_eq!(got < 0.0, inside);
            assert!((got.abs() - brute(&boundary, q, 4000)).abs() < 1e-6);
            check_gradient(&prep, q);
        }
    }
}

#[test]
fn concave_polygons_against_sampling() {
    let mut rng = SimRng::new(13);
    for _ in 0..20 {
        // A random star: concave in general, simple by construction.
        let n = 5 + (rng.uniform() * 8.0) as usize;
        let c = Vec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
        let vs: Vec<Vec2> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                c + Vec2::from_heading(a) * rng.range(2.0, 8.0)
            })
            .collect();
        let o = Obstacle::Polygon {
            vertices: vs.clone(),
        };
        o.validate("p").unwrap();
        let prep = Prepared::new(&o);
        let boundary = polyline_boundary(vs.clone());
        for _ in 0..40 {
            let q = c + Vec2::new(rng.range(-12.0, 12.0), rng.range(-12.0, 12.0));
            // Winding number, independently of the engine's crossing test.
            let mut wind = 0.0;
            for i in 0..n {
                let (a, b) = (vs[i] - q, vs[(i + 1) % n] - q);
                wind += libm::atan2(a.perp_dot(b), a.dot(b));
            }
            let inside = wind.abs() > 1.0;
            let got = prep.distance(q);
            assert_eq!(got < 0.0, inside, "sign at {q:?}");
            assert!((got.abs() - brute(&boundary, q, 8000)).abs() < 1e-6);
            check_gradient(&prep, q);
        }
    }
}

#[test]
fn circles_against_sampling() {
    let mut rng = SimRng::new(14);
    for _ in 0..20 {
        let r = rng.range(0.2, 10.0);
        let c = Vec2::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0));
        let prep = Prepared::new(&Obstacle::Circle {
            center: c,
            radius: r,
        });
        let boundary = ellipse_boundary(c, Vec2::new(r, r), 0.0);
        for _ in 0..20 {
            let q = c + Vec2::new(rng.range(-15.0, 15.0), rng.range(-15.0, 15.0));
            let got = prep.distance(q);
            assert!((got.abs() - brute(&boundary, q, 2000)).abs() < 1e-6);
            assert_eq!(got < 0.0, q.distance(c) < r);
            check_gradient(&prep, q);
        }
    }
}
