//! Thin lines on a [`Pixels`]: a swarm's trails, the formation's edges and the headings, stepped
//! along each segment's major axis.

use super::{Cell, Pixels, Premul};
use crate::geometry::Vec2;
use crate::scene::Color;

impl Pixels {
    /// The widest line [`Pixels::segments`] draws, pixels (wider ones are drawn this wide).
    pub const MAX_LINE: f64 = 4.0;

    /// Draws a line `width` pixels wide (at most [`Pixels::MAX_LINE`]) in `color` along each segment `[a, b]`, ends
    /// square, edges smoothed as the discs' are. Where two segments meet or cross, a translucent
    /// colour is laid twice (the canvas would lay a path's once). A segment with a coordinate that
    /// is not finite, or shorter than a millionth of a pixel, draws nothing. One up to 8 px long is
    /// stamped (`strokes.rs`): its ends are placed to an eighth of a pixel, so one shorter than a
    /// sixteenth may draw nothing either.
    pub fn segments(
        &mut self,
        segments: impl IntoIterator<Item = [Vec2; 2]>,
        width: f64,
        color: Color,
    ) {
        if width.is_nan() || width <= 0.0 {
            return;
        }
        let w = width.min(Self::MAX_LINE) as f32;
        let mut kept = std::mem::take(&mut self.shades);
        let shades = kept.of(color);
        for [a, b] in segments {
            let finite = a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite();
            if finite && !self.stroke(a, b, w, shades) {
                self.line(a, b, w, shades);
            }
        }
        self.shades = kept;
    }

    /// One segment of [`Pixels::segments`], walked ([`walk`]) and laid on the image.
    pub(super) fn line(&mut self, a: Vec2, b: Vec2, w: f32, shades: &[Cell]) {
        let width = self.width;
        let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
        let pre = &mut self.pre;
        walk(a, b, w, (self.width, self.height), |x, y, q| {
            shades[q as usize].over(&mut pre[y * width + x]);
            if q != 0 {
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x + 1), y1.max(y + 1));
            }
        });
        if x0 < x1 {
            self.touch([x0, y0, x1, y1]);
        }
    }
}

/// The shades ([`shades`]) of the colours drawn lately, up to [`Shades::MAX`]: a swarm's trails are
/// dozens of paths in a few colours (64 trails: working out each path's shades again was about a
/// quarter of their drawing in the browser).
#[derive(Clone, Debug, Default)]
pub(super) struct Shades(Vec<(Color, Vec<Cell>)>);

impl Shades {
    /// Most colours kept; past it they are forgotten and worked out again as they come.
    const MAX: usize = 16;

    /// The shades of `color`, worked out now if it is new.
    fn of(&mut self, color: Color) -> &[Cell] {
        let k = match self.0.iter().position(|(c, _)| *c == color) {
            Some(k) => k,
            None => {
                if self.0.len() >= Self::MAX {
                    self.0.clear();
                }
                self.0.push((color, shades(color)));
                self.0.len() - 1
            }
        };
        &self.0[k].1
    }
}

/// `color` at each of 256 coverages.
pub(super) fn shades(color: Color) -> Vec<Cell> {
    let base = Premul::of(color);
    (0..=255)
        .map(|q| Cell::of(base.times(q as f32 / 255.0)))
        .collect()
}

/// The pixels of a line `w` wide along `[a, b]` inside `[0, width) × [0, height)`, each given to
/// `lay(x, y, q)` with its coverage `q` of 255: along the segment's major axis a column (or row) at
/// a time, the pixels within half the width (and half a pixel) of the line, by their distance to
/// it. Some of a column's pixels come with `q` 0 (the line misses them): laying a clear shade is a
/// no-op, cheaper than a branch the rows' coverage makes unpredictable. Every distance is measured
/// from `a`, so a segment moved by whole pixels covers the same pixels moved (`strokes.rs` keeps
/// the cells of short ones by that).
pub(super) fn walk(
    a: Vec2,
    b: Vec2,
    w: f32,
    (width, height): (usize, usize),
    mut lay: impl FnMut(usize, usize, u32),
) {
    let d = b - a;
    let len = d.length();
    // (`len` is NaN or infinite only for coordinates near f64's limits: nothing to draw.)
    if !len.is_finite() || len <= 1e-6 {
        return;
    }
    // Swap axes so that x is the major one (the pixel swaps back).
    let steep = d.y.abs() > d.x.abs();
    let (a, b) = if steep {
        (Vec2::new(a.y, a.x), Vec2::new(b.y, b.x))
    } else {
        (a, b)
    };
    let (a, b) = if a.x <= b.x { (a, b) } else { (b, a) };
    let (major, minor) = if steep {
        (height, width)
    } else {
        (width, height)
    };
    let slope = (b.y - a.y) / (b.x - a.x).max(1e-12);
    // Distance to the line per unit of minor-axis offset, and the reach in the minor axis.
    let k = ((b.x - a.x) / len) as f32;
    let half = w / 2.0 + 0.5;
    let reach = (half / k) as f64;
    let full = w.min(1.0);
    // `⌊v⌋` and `⌊v⌋ + 1` clamped to `[0, n]`, without a call to `floor` (natively a call):
    // truncation is the floor of a non-negative `v`, and a negative one clamps to 0 either way.
    let from = |v: f64, n: usize| (v.max(0.0) as usize).min(n);
    let to = |v: f64, n: usize| ((v + 1.0).max(0.0) as usize).min(n);
    for c in from(a.x, major)..to(b.x, major) {
        // The line's minor offset from `a` at this column's centre (kept within the segment).
        let rise = ((c as f64 + 0.5).clamp(a.x, b.x) - a.x) * slope;
        let y = a.y + rise;
        let r0 = from(y - reach, minor);
        // The signed minor distance of row `r`'s centre from the line, a row further each step.
        let mut dist = ((r0 as f64 + 0.5 - a.y) - rise) as f32;
        for r in r0..to(y + reach, minor) {
            let cover = (half - dist.abs() * k).clamp(0.0, full);
            dist += 1.0;
            let q = ((cover * 255.0 + 0.5) as u32).min(255);
            if steep {
                lay(r, c, q);
            } else {
                lay(c, r, q);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{at, ink};
    use super::*;

    #[test]
    fn a_line_lays_its_length_times_its_width() {
        let grey = Color::rgb(90, 90, 90);
        let mut rng = crate::rng::SimRng::new(5);
        for k in 0..200 {
            let a = Vec2::new(rng.range(5.0, 95.0), rng.range(5.0, 95.0));
            // Every other one short (a stamped stroke, up to an eighth of a pixel off).
            let b = if k % 2 == 0 {
                Vec2::new(rng.range(5.0, 95.0), rng.range(5.0, 95.0))
            } else {
                a + Vec2::new(rng.range(-5.6, 5.6), rng.range(-5.6, 5.6))
            };
            let w = [1.0, 1.4, 2.5][k % 3];
            let mut p = Pixels::new();
            p.resize(100, 100);
            p.segments([[a, b]], w, grey);
            let want = (b - a).length() * w;
            let got = ink(&p);
            // Square ends: up to a pixel's worth more or less at each end.
            assert!(
                (got - want).abs() <= 0.06 * want + 2.0 * w + 1.0,
                "{a:?}–{b:?} at {w}: {got} against {want}"
            );
            // Nothing farther from the segment than half its width and a pixel.
            for y in 0..100 {
                for x in 0..100 {
                    let q = Vec2::new(x as f64 + 0.5, y as f64 + 0.5);
                    let t = ((q - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                    if (q - (a + (b - a) * t)).length() > w / 2.0 + 1.5 {
                        assert_eq!(p.pre[y * 100 + x], 0, "{a:?}–{b:?}: pixel {x}, {y}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_one_pixel_line_on_a_pixel_row_fills_that_row_alone() {
        // A black line one pixel wide from `a` to `b` on a clear 20 × 20 image.
        let line = |a: (f64, f64), b: (f64, f64)| {
            let mut p = Pixels::new();
            p.resize(20, 20);
            let (a, b) = (Vec2::new(a.0, a.1), Vec2::new(b.0, b.1));
            p.segments([[a, b]], 1.0, Color::rgb(0, 0, 0));
            p
        };
        let p = line((2.0, 7.5), (17.0, 7.5));
        for x in 3..17 {
            assert_eq!(at(&p, x, 7), [0, 0, 0, 255]);
            assert_eq!(at(&p, x, 6), [0; 4]);
            assert_eq!(at(&p, x, 8), [0; 4]);
        }
        // The same line standing up.
        let q = line((7.5, 17.0), (7.5, 2.0));
        for y in 3..17 {
            assert_eq!(at(&q, 7, y), [0, 0, 0, 255]);
            assert_eq!(at(&q, 6, y), [0; 4]);
        }
        assert_eq!(q.dirty(), Some((7, 2, 1, 16)));
    }

    #[test]
    fn lines_that_cannot_be_drawn_draw_nothing_and_far_ones_stay_bounded() {
        let mut p = Pixels::new();
        p.resize(16, 16);
        let c = Color::rgb(1, 2, 3);
        let v = Vec2::new;
        for seg in [
            [v(f64::NAN, 1.0), v(3.0, 3.0)],
            [v(1.0, 1.0), v(f64::INFINITY, 3.0)],
            [v(4.0, 4.0), v(4.0, 4.0)],
            [v(-50.0, -50.0), v(-10.0, -40.0)],
            [v(1e300, 3.0), v(2e300, 3.0)],
        ] {
            p.segments([seg], 1.0, c);
        }
        p.segments([[v(1.0, 1.0), v(9.0, 9.0)]], f64::NAN, c);
        p.segments([[v(1.0, 1.0), v(9.0, 9.0)]], -1.0, c);
        assert_eq!(p.dirty(), None);
        // A line through the image from far outside it draws only what lies inside.
        p.segments([[v(-1e12, 8.0), v(1e12, 8.2)]], 1.0, c);
        assert_eq!(p.dirty().map(|d| (d.0, d.2)), Some((0, 16)));
    }
}
