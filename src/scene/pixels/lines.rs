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
    /// is not finite, or shorter than a millionth of a pixel, draws nothing.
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
        // The colour at each of 256 coverages, worked out once.
        let base = Premul::of(color);
        let shades: Vec<Cell> = (0..=255)
            .map(|q| Cell::of(base.times(q as f32 / 255.0)))
            .collect();
        for [a, b] in segments {
            if a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite() {
                self.line(a, b, w, &shades);
            }
        }
    }

    /// One segment of [`Pixels::segments`]: along its major axis a column (or row) at a time, the
    /// pixels within half the width (and half a pixel) of the line, by their distance to it.
    fn line(&mut self, a: Vec2, b: Vec2, w: f32, shades: &[Cell]) {
        let d = b - a;
        let len = d.length();
        // (`len` is NaN or infinite only for coordinates near f64's limits: nothing to draw.)
        if !len.is_finite() || len <= 1e-6 {
            return;
        }
        // Swap axes so that x is the major one (the pixel index swaps back).
        let steep = d.y.abs() > d.x.abs();
        let (a, b) = if steep {
            (Vec2::new(a.y, a.x), Vec2::new(b.y, b.x))
        } else {
            (a, b)
        };
        let (a, b) = if a.x <= b.x { (a, b) } else { (b, a) };
        let (major, minor) = if steep {
            (self.height, self.width)
        } else {
            (self.width, self.height)
        };
        let slope = (b.y - a.y) / (b.x - a.x).max(1e-12);
        // Distance to the line per unit of minor-axis offset, and the reach in the minor axis.
        let k = ((b.x - a.x) / len) as f32;
        let half = w / 2.0 + 0.5;
        let reach = (half / k) as f64;
        let full = w.min(1.0);
        let clamp = |v: f64, n: usize| v.clamp(0.0, n as f64) as usize;
        let (c0, c1) = (clamp(a.x.floor(), major), clamp(b.x.floor() + 1.0, major));
        let (mut lo, mut hi) = (usize::MAX, 0);
        let (mut mlo, mut mhi) = (usize::MAX, 0);
        for c in c0..c1 {
            // The line's minor coordinate at this column's centre (kept within the segment).
            let x = (c as f64 + 0.5).clamp(a.x, b.x);
            let y = a.y + (x - a.x) * slope;
            let (r0, r1) = (
                clamp((y - reach).floor(), minor),
                clamp((y + reach).floor() + 1.0, minor),
            );
            for r in r0..r1 {
                let dist = ((r as f64 + 0.5 - y).abs() as f32) * k;
                let cover = (half - dist).clamp(0.0, full);
                let q = (cover * 255.0 + 0.5) as usize;
                if q == 0 {
                    continue;
                }
                let at = if steep {
                    c * self.width + r
                } else {
                    r * self.width + c
                };
                shades[q.min(255)].over(&mut self.pre[at]);
                (lo, hi, mlo, mhi) = (lo.min(c), hi.max(c + 1), mlo.min(r), mhi.max(r + 1));
            }
        }
        if lo < hi {
            self.touch(if steep {
                [mlo, lo, mhi, hi]
            } else {
                [lo, mlo, hi, mhi]
            });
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
            let (a, b) = (
                Vec2::new(rng.range(5.0, 95.0), rng.range(5.0, 95.0)),
                Vec2::new(rng.range(5.0, 95.0), rng.range(5.0, 95.0)),
            );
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
