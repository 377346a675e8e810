//! The shapes for any N (docs/METHOD.md §2): every shape's family, from one AUV to the engine's
//! limit, is N distinct key points at least a spacing apart with the leader at the origin; every
//! shape but the line is compact (no key point farther from the centroid than 1.5·s·√N); a filled
//! shape's dashed lines join lattice neighbours, one spacing apart, into one connected framework. In
//! metres at the default parameters, a filled shape's farthest AUV is within 1.5·(3·r_auv)·√N of
//! the centroid.

use proptest::prelude::*;
use shoal::formation::{Shape, SHAPE_NAMES};
use shoal::params::Params;
use shoal::scenario::MAX_AGENTS;
use shoal::Vec2;

/// The spacing the compactness bound is stated for: three hull radii of the paper's AUV.
const S: f64 = 1.5;

fn shapes() -> Vec<Shape> {
    let mut v: Vec<Shape> = SHAPE_NAMES
        .iter()
        .map(|n| Shape::from_name(n).unwrap())
        .collect();
    v.push(Shape::Custom(vec![
        Vec2::new(2.0, 1.0),
        Vec2::new(-1.0, 3.0),
        Vec2::new(-1.0, -1.0),
        Vec2::new(-4.0, 1.0),
    ]));
    v
}

fn offsets(shape: &Shape, n: usize) -> Vec<Vec2> {
    let mut o = Vec::new();
    shape.offsets_into(n, S, &mut o);
    o
}

/// The farthest key point from the centroid, over s·√n.
fn spread(o: &[Vec2]) -> f64 {
    let c = o.iter().fold(Vec2::ZERO, |a, b| a + *b) / o.len() as f64;
    let far = o.iter().map(|p| p.distance(c)).fold(0.0, f64::max);
    far / (S * (o.len() as f64).sqrt())
}

/// The closest two key points (a sweep along x: O(n log n) for the large N).
fn closest(o: &[Vec2]) -> f64 {
    let mut v = o.to_vec();
    v.sort_by(|a, b| a.x.total_cmp(&b.x));
    let mut best = f64::INFINITY;
    for i in 0..v.len() {
        for q in &v[i + 1..] {
            if q.x - v[i].x >= best {
                break;
            }
            best = best.min(v[i].distance(*q));
        }
    }
    best
}

fn check(shape: &Shape, n: usize) {
    let o = offsets(shape, n);
    let name = shape.name();
    let mut laid = Vec::new();
    if n % 7 == 0 || n > 500 {
        let edges = shape.layout_into(n, S, &mut laid);
        assert!(
            laid == o && edges == shape.edges(n, S),
            "{name} n={n}: layout_into"
        );
    }
    assert_eq!(o.len(), n, "{name} n={n}");
    assert_eq!(o[0], Vec2::ZERO, "{name} n={n}: the leader's key point");
    // Today's ring of 7 to 12 has chords of 0.967 s; every filled shape keeps a whole spacing.
    let least = if shape.fills(n) {
        S * (1.0 - 1e-9)
    } else {
        0.96 * S
    };
    assert!(
        closest(&o) >= least,
        "{name} n={n}: {} < {least}",
        closest(&o)
    );
    if *shape != Shape::Line {
        assert!(spread(&o) <= 1.5, "{name} n={n}: spread {:.3}", spread(&o));
        // In metres at the default parameters: the farthest key point from the centroid within
        // 1.5·s·√N, s = 3·r_auv once the shape fills (its pitch 2·r_auv + g_f), and s = the paper's
        // spacing while it is its outline (the paper's own 4 AUVs are 4 m apart).
        let p = Params::default();
        let pitch = shape.pitch(n, p.spacing, p.fill_spacing());
        let s = if shape.fills(n) {
            3.0 * p.auv_radius
        } else {
            p.spacing
        };
        let far = spread(&o) * pitch;
        assert!(far <= 1.5 * s, "{name} n={n}: {far:.3}·√N m > 1.5·{s}·√N");
    }
}

#[test]
fn every_shape_fits_every_n_up_to_five_hundred() {
    for shape in shapes() {
        for n in 1..=500 {
            check(&shape, n);
        }
    }
}

#[test]
fn every_shape_fits_thousands_and_the_engine_limit() {
    for shape in shapes() {
        for n in [1000, 2500, 10_000, MAX_AGENTS] {
            check(&shape, n);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Any N, any built-in shape.
    #[test]
    fn any_n_fits(pick in 0..SHAPE_NAMES.len(), n in 1..=MAX_AGENTS) {
        check(&Shape::from_name(SHAPE_NAMES[pick]).unwrap(), n);
    }

    /// Custom offsets, compact ones, filled round to any N: the given ones first, as given.
    #[test]
    fn custom_offsets_fill_round(
        given in prop::collection::vec((-6.0..6.0f64, -6.0..6.0f64), 1..12),
        n in 1..3000usize,
    ) {
        let given: Vec<Vec2> = given.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
        let shape = Shape::Custom(given.clone());
        let o = offsets(&shape, n);
        prop_assert_eq!(o.len(), n);
        for (k, g) in given.iter().enumerate().take(n) {
            prop_assert_eq!(o[k], *g - given[0]);
        }
        // The fill keeps a spacing from the given offsets and among its own points.
        let fill = &o[given.len().min(n)..];
        for (i, p) in fill.iter().enumerate() {
            for q in o.iter().take(given.len().min(n)).chain(&fill[i + 1..]) {
                prop_assert!(p.distance(*q) >= S * 0.999);
            }
        }
        if n > 4 * given.len() {
            prop_assert!(spread(&o) <= 1.5, "spread {}", spread(&o));
        }
    }
}

/// A filled shape's edges join key points one spacing apart (a ring's go round each ring) and
/// make one connected framework; the rigid shape and the triangle with at least 2N − 3 edges (the
/// count of a minimally rigid one: their outlines lie along the lattice, so every cell is a triangle).
#[test]
fn filled_shapes_are_connected_frameworks_of_neighbours() {
    for shape in shapes() {
        if shape == Shape::Line || shape == Shape::Square {
            continue;
        }
        let first = shape.outline_size() + 1;
        for n in (first..first + 200).chain([1000, 5000]) {
            let o = offsets(&shape, n);
            let e = shape.edges(n, S);
            // A ring's edges go round it: the outer ring's few points may be far apart.
            let longest = if shape == Shape::Ring {
                f64::INFINITY
            } else {
                1.0 + 1e-9
            };
            // A custom shape's given offsets are joined in their order, whatever their distance.
            let given = if matches!(shape, Shape::Custom(_)) {
                first - 1
            } else {
                0
            };
            for &(a, b) in &e {
                assert!(a < b && b < n, "{} n={n}: edge ({a}, {b})", shape.name());
                if a < given {
                    continue;
                }
                let d = o[a].distance(o[b]) / S;
                assert!(
                    d >= 1.0 - 1e-9 && d <= longest,
                    "{} n={n}: {d}",
                    shape.name()
                );
            }
            if shape == Shape::Ring || matches!(shape, Shape::Custom(_)) {
                continue;
            }
            if shape == Shape::Rigid || shape == Shape::Triangle {
                assert!(
                    e.len() >= 2 * n - 3,
                    "{} n={n}: {} edges",
                    shape.name(),
                    e.len()
                );
            }
            // Connected: a union-find over the edges leaves one set.
            let mut up: Vec<usize> = (0..n).collect();
            fn root(up: &mut [usize], mut i: usize) -> usize {
                while up[i] != i {
                    up[i] = up[up[i]];
                    i = up[i];
                }
                i
            }
            for &(a, b) in &e {
                let (ra, rb) = (root(&mut up, a), root(&mut up, b));
                up[ra] = rb;
            }
            let sets = (0..n).filter(|&i| root(&mut up, i) == i).count();
            assert_eq!(sets, 1, "{} n={n}", shape.name());
        }
    }
}

/// The paper's sizes keep the paper's offsets: the rigid quadrilateral and Fig. 5's triangle.
#[test]
fn the_papers_shapes_are_unchanged_at_four() {
    let s = 4.0;
    let mut o = Vec::new();
    Shape::Rigid.offsets_into(4, s, &mut o);
    assert_eq!(
        o,
        [
            Vec2::ZERO,
            Vec2::new(-4.0, 3.2),
            Vec2::new(-4.0, -3.2),
            Vec2::new(-8.0, 3.2)
        ]
    );
    assert_eq!(Shape::Rigid.edges(4, 4.0).len(), 5);
    Shape::Triangle.offsets_into(4, s, &mut o);
    assert_eq!(o.len(), 4);
    assert!(o
        .iter()
        .all(|p| (p.x == 0.0) || (p.x + 0.866_025_403_784_438_6 * 8.0).abs() < 1e-9));
}

/// The pictures in docs/shapes/ are what `shoal figures --shapes` writes today.
#[test]
fn the_shape_pictures_in_the_docs_are_current() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/shapes");
    for (name, svg) in shoal::figures::families(&shoal::Params::default()) {
        let kept = std::fs::read_to_string(dir.join(&name)).unwrap_or_default();
        assert!(
            kept == svg,
            "docs/shapes/{name} is not current: run `cargo run --release -- figures --shapes --out docs/shapes`"
        );
    }
}
