//! Discs and thin lines rasterised in software, for a canvas backend drawing a swarm.
//!
//! Why: the browser's 2D canvas records each path and fills it later, and a path of many discs is
//! filled as one shape whose every sub-path joins one scan conversion. In headless Chromium
//! without a GPU, 10,000 discs of 3 px filled as one path held the main thread 37 ms a frame,
//! stroked and filled 46 ms (the same discs as 10,000 separate paths: 17 ms filled, 37 ms with
//! their outlines); written into an RGBA image and drawn as one picture, 16,384 of them kept
//! 60 frames a second. So a backend with many discs to draw asks a [`Pixels`] for them and blits it;
//! the swarm's lines (trails, the formation's edges, headings: tens of thousands of segments) go
//! into the same image, so that it is blitted once.
//!
//! The image is RGBA, 8 bits a channel, held premultiplied by alpha (so laying a pixel over
//! another is a multiply and an add) and handed out straight, as the web's `ImageData` wants it;
//! transparent where nothing was drawn. Each disc is drawn as a canvas would: its fill out to the
//! radius, then its outline centred on the radius, both blended over what is there (source-over),
//! edges smoothed by the share of each pixel the shape covers (estimated from the distance of the
//! pixel's centre: a one-pixel ramp). Nothing here reads the engine; nothing a run computes depends
//! on it.

use super::Color;
use crate::geometry::Vec2;

/// An RGBA image to draw discs on, with the rectangle drawn on since it was last cleared.
#[derive(Clone, Debug, Default)]
pub struct Pixels {
    width: usize,
    height: usize,
    /// Premultiplied RGBA, row by row from the top, a pixel's four bytes in one word (little-endian:
    /// red in the low byte), so an opaque pixel is written in one store.
    pre: Vec<u32>,
    /// `[x0, y0, x1, y1)` in pixels: all that is not transparent lies inside.
    dirty: Option<[usize; 4]>,
}

/// A colour premultiplied by its alpha, each channel 0–1.
#[derive(Clone, Copy)]
struct Premul([f32; 4]);

impl Premul {
    const NONE: Premul = Premul([0.0; 4]);

    fn of(c: Color) -> Premul {
        const BYTE: f32 = 1.0 / 255.0;
        let a = c.3 as f32 * BYTE;
        let k = a * BYTE;
        Premul([c.0 as f32 * k, c.1 as f32 * k, c.2 as f32 * k, a])
    }

    /// This colour at `share` of its strength.
    fn times(self, share: f32) -> Premul {
        Premul(self.0.map(|v| v * share))
    }

    /// `self` over `under` (source-over).
    fn over(self, under: Premul) -> Premul {
        let k = 1.0 - self.0[3];
        Premul(std::array::from_fn(|i| self.0[i] + under.0[i] * k))
    }

    /// As premultiplied bytes.
    fn bytes(self) -> [u8; 4] {
        // `as u8` saturates; + 0.5 rounds (`round` is a call into libm on wasm and plain x86-64).
        self.0.map(|v| (v * 255.0 + 0.5) as u8)
    }
}

impl Pixels {
    /// An empty image of no size.
    pub fn new() -> Pixels {
        Pixels::default()
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// Makes the image `width` × `height` pixels (at most 8192 each) and transparent.
    pub fn resize(&mut self, width: usize, height: usize) {
        let (width, height) = (width.min(8192), height.min(8192));
        if (width, height) != (self.width, self.height) {
            self.width = width;
            self.height = height;
            self.pre = vec![0; width * height];
            self.dirty = None;
        } else {
            self.clear();
        }
    }

    /// Writes the pixels of the rectangle `(x, y, width, height)` (as [`Pixels::dirty`] gives it;
    /// clamped to the image) as straight RGBA words (red in the low byte) into `out`, an image of
    /// this one's size, at their places; the rest of `out` is left as it was.
    pub fn straight(&self, (x, y, w, h): (usize, usize, usize, usize), out: &mut [u32]) {
        let (x1, y1) = ((x + w).min(self.width), (y + h).min(self.height));
        let (x0, y0) = (x.min(x1), y.min(y1));
        if out.len() < self.pre.len() {
            return;
        }
        for row in y0..y1 {
            let k = row * self.width;
            for (&px, o) in self.pre[k + x0..k + x1]
                .iter()
                .zip(&mut out[k + x0..k + x1])
            {
                let a = px >> 24;
                // Transparent and opaque pixels are the same either way.
                *o = if a == 0 || a == 255 {
                    px
                } else {
                    let c = |v: u32| ((v & 255) * 255 + a / 2) / a;
                    c(px) | c(px >> 8) << 8 | c(px >> 16) << 16 | a << 24
                };
            }
        }
    }

    /// The rectangle drawn on since the last clear, as `(x, y, width, height)`; `None` when nothing was.
    pub fn dirty(&self) -> Option<(usize, usize, usize, usize)> {
        self.dirty
            .map(|[x0, y0, x1, y1]| (x0, y0, x1 - x0, y1 - y0))
    }

    /// Makes what was drawn transparent again (only the rectangle drawn on is touched).
    pub fn clear(&mut self) {
        if let Some([x0, y0, x1, y1]) = self.dirty.take() {
            for y in y0..y1 {
                let row = y * self.width;
                self.pre[row + x0..row + x1].fill(0);
            }
        }
    }

    /// Draws a disc of radius `r` (pixels) about each of `centers`, all alike: filled with `fill`,
    /// then outlined with `stroke` (a colour and a line width centred on the radius), either
    /// optional. A centre that is not finite draws nothing; nor does a size that is not finite or not
    /// positive.
    pub fn discs(
        &mut self,
        centers: impl IntoIterator<Item = Vec2>,
        r: f64,
        fill: Option<Color>,
        stroke: Option<(Color, f64)>,
    ) {
        let Some(look) = Look::new(r, fill, stroke) else {
            return;
        };
        // Small discs (a swarm's) are stamped from their pixels worked out once per phase; a large
        // one pixel by pixel.
        let stamp = (look.outer <= Stamp::MAX_OUTER).then(|| Stamp::new(&look));
        for c in centers {
            if !(c.x.is_finite() && c.y.is_finite()) {
                continue;
            }
            match &stamp {
                Some(s) => self.stamp(s, c),
                None => self.shade(&look, c),
            }
        }
    }

    /// Draws a line `width` pixels wide (at most 4) in `color` along each segment `[a, b]`, ends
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
        let w = width.min(4.0) as f32;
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

    /// Grows the dirty rectangle by `[x0, y0, x1, y1)`.
    fn touch(&mut self, [x0, y0, x1, y1]: [usize; 4]) {
        self.dirty = Some(match self.dirty {
            None => [x0, y0, x1, y1],
            Some([a, b, c, d]) => [a.min(x0), b.min(y0), c.max(x1), d.max(y1)],
        });
    }

    /// The pixels `[lo, hi)` of the image holds, in each axis, clamped to it; `None` if none.
    fn span(&self, lo: [f64; 2], hi: [f64; 2]) -> Option<[usize; 4]> {
        let clamp = |v: f64, n: usize| v.clamp(0.0, n as f64) as usize;
        let r = [
            clamp(lo[0], self.width),
            clamp(lo[1], self.height),
            clamp(hi[0], self.width),
            clamp(hi[1], self.height),
        ];
        (r[0] < r[2] && r[1] < r[3]).then_some(r)
    }

    /// Stamps `stamp` about `c`.
    fn stamp(&mut self, stamp: &Stamp, c: Vec2) {
        // The centre to the nearest 1 / PHASES of a pixel: the pixel it lies in, and the phase.
        let n = Stamp::PHASES as f64;
        let (qx, qy) = ((c.x * n + 0.5).floor(), (c.y * n + 0.5).floor());
        let (fx, fy) = ((qx / n).floor(), (qy / n).floor());
        let phase = |q: f64, f: f64| ((q - f * n) as usize).min(Stamp::PHASES - 1);
        let (cells, spans) = stamp.phase(phase(qx, fx), phase(qy, fy));
        let o = stamp.reach as f64;
        let n = stamp.size as f64;
        let Some(area) = self.span([fx - o, fy - o], [fx - o + n, fy - o + n]) else {
            return;
        };
        self.touch(area);
        let [x0, y0, x1, y1] = area;
        // The stamp's first row and column in the image (both can lie above and left of it).
        let (sx, sy) = (
            (x0 as f64 - (fx - o)) as usize,
            (y0 as f64 - (fy - o)) as usize,
        );
        let (width, size) = (self.width, stamp.size);
        for y in y0..y1 {
            // Only the row's cells that draw anything, and only those inside the image.
            let r = y - y0 + sy;
            let (a, b) = spans[r];
            let (lo, hi) = (a.max(sx), b.min(sx + x1 - x0));
            if lo >= hi {
                continue;
            }
            let from = &cells[r * size + lo..r * size + hi];
            let at = y * width + x0 + lo - sx;
            for (c, px) in from.iter().zip(&mut self.pre[at..at + hi - lo]) {
                c.over(px);
            }
        }
    }

    /// Draws one disc of `look` about `c`, working out every pixel.
    fn shade(&mut self, look: &Look, c: Vec2) {
        let o = look.outer as f64 + 0.5;
        let Some(area) = self.span(
            [(c.x - o).floor(), (c.y - o).floor()],
            [(c.x + o).ceil(), (c.y + o).ceil()],
        ) else {
            return;
        };
        self.touch(area);
        let [x0, y0, x1, y1] = area;
        let width = self.width;
        for y in y0..y1 {
            let dy = (y as f64 + 0.5 - c.y) as f32;
            let row = &mut self.pre[y * width + x0..y * width + x1];
            for (i, px) in row.iter_mut().enumerate() {
                let dx = ((x0 + i) as f64 + 0.5 - c.x) as f32;
                Cell::of(look.at(dx * dx + dy * dy)).over(px);
            }
        }
    }
}

/// The share of a pixel whose centre lies `d` from the centre of a disc of radius `r` that the
/// disc covers (0 outside `r + ½`, 1 inside `r − ½`).
fn coverage(r: f32, d: f32) -> f32 {
    (r - d + 0.5).clamp(0.0, 1.0)
}

/// How a disc looks: its colour at each distance from its centre.
struct Look {
    r: f32,
    /// Half the outline's width.
    half: f32,
    /// Its farthest reach, the outline's outer edge.
    outer: f32,
    fill: Option<Premul>,
    stroke: Option<Premul>,
}

impl Look {
    fn new(r: f64, fill: Option<Color>, stroke: Option<(Color, f64)>) -> Option<Look> {
        let half = stroke.map_or(0.0, |(_, w)| w.max(0.0) / 2.0);
        let outer = r + half;
        (r > 0.0 && outer.is_finite()).then(|| Look {
            r: r as f32,
            half: half as f32,
            outer: outer as f32,
            fill: fill.map(Premul::of),
            stroke: stroke.map(|(s, _)| Premul::of(s)),
        })
    }

    /// The disc's own colour at a pixel whose centre lies `√d2` from its centre: the outline over
    /// the fill, each at the share of the pixel it covers.
    fn at(&self, d2: f32) -> Premul {
        let far = self.outer + 0.5;
        if d2 >= far * far {
            return Premul::NONE;
        }
        let d = d2.sqrt();
        let f = self
            .fill
            .map_or(Premul::NONE, |f| f.times(coverage(self.r, d)));
        match self.stroke {
            Some(s) => {
                let ring = coverage(self.r + self.half, d) - coverage(self.r - self.half, d);
                s.times(ring.max(0.0)).over(f)
            }
            None => f,
        }
    }
}

/// A pixel of a disc as premultiplied RGBA in one word (as [`Pixels`] holds them), ready to lay
/// over a pixel of the image.
#[derive(Clone, Copy)]
struct Cell(u32);

impl Cell {
    fn of(c: Premul) -> Cell {
        Cell(u32::from_le_bytes(c.bytes()))
    }

    /// Lays this cell over the premultiplied pixel `px` (source-over): `px · (255 − α) / 255 +
    /// cell`, a channel at a time, two channels to one multiply (each is 16 bits of the word wide).
    #[inline(always)]
    fn over(self, px: &mut u32) {
        let sa = self.0 >> 24;
        if sa == 255 {
            *px = self.0;
        } else if sa != 0 {
            let k = 255 - sa;
            let lanes = |d: u32| {
                let x = d * k + 0x0080_0080;
                ((x + ((x >> 8) & 0x00ff_00ff)) >> 8) & 0x00ff_00ff
            };
            let d = *px;
            *px = self.0 + (lanes(d & 0x00ff_00ff) | (lanes((d >> 8) & 0x00ff_00ff) << 8));
        }
    }
}

/// A small disc's cells worked out once at each of `PHASES` × `PHASES` offsets of its centre
/// within a pixel (a centre is placed to the nearest quarter of a pixel).
struct Stamp {
    /// Cells from the centre's pixel to the stamp's first row and column.
    reach: usize,
    /// Cells a side.
    size: usize,
    cells: Vec<Cell>,
    /// For each row of each phase, the cells that draw anything: `[first, end)`.
    spans: Vec<(usize, usize)>,
}

impl Stamp {
    const PHASES: usize = 4;
    /// Discs reaching farther than this (pixels) are shaded pixel by pixel.
    const MAX_OUTER: f32 = 24.0;

    fn new(look: &Look) -> Stamp {
        // A pixel `i` from the centre's (at 0…¾ within its own) is touched only if its centre lies
        // within `outer + ½`: −outer − 1 < i < outer + ¾, so `ceil(outer)` either side holds it.
        let reach = look.outer.ceil() as usize;
        let size = 2 * reach + 1;
        let mut cells = Vec::with_capacity(Self::PHASES * Self::PHASES * size * size);
        for py in 0..Self::PHASES {
            for px in 0..Self::PHASES {
                let at = |p: usize| reach as f32 + p as f32 / Self::PHASES as f32;
                let (cx, cy) = (at(px), at(py));
                for y in 0..size {
                    for x in 0..size {
                        let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
                        cells.push(Cell::of(look.at(dx * dx + dy * dy)));
                    }
                }
            }
        }
        let spans = cells
            .chunks_exact(size)
            .map(|row| {
                let drawn = |c: &Cell| c.0 >> 24 != 0;
                match row.iter().position(drawn) {
                    Some(a) => (a, size - row.iter().rev().position(drawn).unwrap_or(0)),
                    None => (0, 0),
                }
            })
            .collect();
        Stamp {
            reach,
            size,
            cells,
            spans,
        }
    }

    /// The cells for a centre at phase `(px, py)`, and their rows' spans.
    fn phase(&self, px: usize, py: usize) -> (&[Cell], &[(usize, usize)]) {
        let (n, k) = (self.size * self.size, py * Self::PHASES + px);
        (
            &self.cells[k * n..][..n],
            &self.spans[k * self.size..][..self.size],
        )
    }
}

/// A benchmark of [`Pixels`] (natively in `benches/step.rs`, in the browser through
/// `benches/page.mjs`): `n` outlined discs of 2.5 px, a swarm's, at the same random places on an
/// 1100 × 660 image, drawn and cleared each frame.
pub struct DiscBench {
    pixels: Pixels,
    centers: Vec<Vec2>,
}

impl DiscBench {
    /// The image and the places.
    pub fn new(n: usize) -> DiscBench {
        let mut rng = crate::rng::SimRng::new(1);
        let centers = (0..n)
            .map(|_| Vec2::new(rng.range(0.0, 1100.0), rng.range(0.0, 660.0)))
            .collect();
        let mut pixels = Pixels::new();
        pixels.resize(1100, 660);
        DiscBench { pixels, centers }
    }

    /// One frame: the discs drawn, then cleared.
    pub fn frame(&mut self) {
        let (fill, white) = (Color::rgb(30, 90, 200), Color::rgb(255, 255, 255));
        let c = self.centers.iter().copied();
        self.pixels.discs(c, 2.5, Some(fill), Some((white, 1.0)));
        self.pixels.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The straight RGBA of pixel `(x, y)`.
    fn at(p: &Pixels, x: usize, y: usize) -> [u8; 4] {
        let mut out = vec![7; p.width * p.height];
        p.straight((x, y, 1, 1), &mut out);
        let k = y * p.width + x;
        let mut others = out[..k].iter().chain(&out[k + 1..]);
        assert!(others.all(|&w| w == 7), "only the rectangle is written");
        out[k].to_le_bytes()
    }

    #[test]
    fn a_disc_covers_its_area_and_nothing_beyond() {
        let red = Color::rgb(255, 0, 0);
        for r in [0.6, 1.0, 2.5, 3.7, 10.0] {
            let mut p = Pixels::new();
            p.resize(40, 40);
            p.discs([Vec2::new(20.3, 19.6)], r, Some(red), None);
            let alpha: f64 = p.pre.iter().map(|c| (c >> 24) as f64 / 255.0).sum();
            let area = std::f64::consts::PI * r * r;
            assert!(
                (alpha - area).abs() < 0.05 * area + 0.5,
                "r {r}: {alpha} against {area}"
            );
            // Nothing farther than r + 1 from the centre, and full colour at the centre.
            for y in 0..40 {
                for x in 0..40 {
                    let d = Vec2::new(x as f64 + 0.5 - 20.3, y as f64 + 0.5 - 19.6).length();
                    if d > r + 1.0 {
                        assert_eq!(at(&p, x, y), [0, 0, 0, 0]);
                    }
                }
            }
            assert_eq!(at(&p, 20, 19)[..3], [255, 0, 0]);
        }
    }

    #[test]
    fn the_outline_lies_over_the_fill_at_the_radius() {
        let (blue, white) = (Color::rgb(0, 0, 255), Color::rgb(255, 255, 255));
        let mut p = Pixels::new();
        p.resize(30, 30);
        p.discs([Vec2::new(15.0, 15.0)], 8.0, Some(blue), Some((white, 2.0)));
        assert_eq!(at(&p, 15, 15), [0, 0, 255, 255], "the fill inside");
        assert_eq!(
            at(&p, 22, 15),
            [255, 255, 255, 255],
            "the outline at the radius (7.5 from the centre)"
        );
        assert_eq!(at(&p, 25, 15), [0, 0, 0, 0], "nothing beyond the outline");
    }

    #[test]
    fn translucent_colours_blend_source_over() {
        let mut p = Pixels::new();
        p.resize(10, 10);
        p.discs(
            [Vec2::new(5.0, 5.0)],
            4.0,
            Some(Color(0, 0, 255, 255)),
            None,
        );
        p.discs(
            [Vec2::new(5.0, 5.0)],
            4.0,
            Some(Color(255, 0, 0, 128)),
            None,
        );
        let c = at(&p, 5, 5);
        assert_eq!(c[3], 255);
        assert!(
            (c[0] as i32 - 128).abs() <= 1 && (c[2] as i32 - 127).abs() <= 1,
            "{c:?}"
        );
        // Over nothing, a translucent colour keeps its colour and its alpha.
        let mut q = Pixels::new();
        q.resize(10, 10);
        q.discs(
            [Vec2::new(5.0, 5.0)],
            4.0,
            Some(Color(10, 20, 30, 100)),
            None,
        );
        // (to within the byte the premultiplied store rounds to)
        let c = at(&q, 5, 5);
        assert_eq!(c[3], 100);
        assert!(
            c.iter()
                .zip([10, 20, 30])
                .all(|(a, b)| (*a as i32 - b).abs() <= 1),
            "{c:?}"
        );
    }

    #[test]
    fn a_cell_over_a_pixel_is_the_rounded_blend_of_each_channel() {
        // Premultiplied: no channel above the alpha. Every alpha, a spread of colours under it.
        let mut rng = crate::rng::SimRng::new(3);
        for sa in 0..=255u32 {
            for _ in 0..64 {
                let mut byte = |hi: u32| (rng.range(0.0, hi as f64 + 1.0) as u32).min(hi);
                let s = [byte(sa), byte(sa), byte(sa), sa];
                let da = byte(255);
                let d = [byte(da), byte(da), byte(da), da];
                let word = |b: [u32; 4]| b.iter().rev().fold(0, |w, &c| (w << 8) | c);
                let mut px = word(d);
                Cell(word(s)).over(&mut px);
                let want: [u32; 4] =
                    std::array::from_fn(|i| s[i] + (d[i] * (255 - sa) + 127) / 255);
                assert_eq!(px, word(want), "{s:?} over {d:?}");
            }
        }
    }

    #[test]
    fn clear_undoes_exactly_what_was_drawn_and_the_dirty_box_holds_it() {
        let mut p = Pixels::new();
        p.resize(64, 48);
        let mut rng = crate::rng::SimRng::new(7);
        for _ in 0..200 {
            let c = Vec2::new(rng.range(-10.0, 74.0), rng.range(-10.0, 58.0));
            p.discs(
                [c],
                rng.range(0.1, 30.0),
                Some(Color(9, 99, 199, 200)),
                Some((Color::rgb(255, 255, 255), 1.0)),
            );
        }
        let (x, y, w, h) = p.dirty().expect("something drawn");
        for yy in 0..48 {
            for xx in 0..64 {
                if at(&p, xx, yy)[3] != 0 {
                    assert!(xx >= x && xx < x + w && yy >= y && yy < y + h);
                }
            }
        }
        p.clear();
        assert!(p.pre.iter().all(|&b| b == 0));
        assert_eq!(p.dirty(), None);
    }

    #[test]
    fn a_stamped_disc_is_the_disc_shaded_pixel_by_pixel() {
        // Centres on the stamp's quarter pixels, sizes up to the largest stamped, every style.
        let mut rng = crate::rng::SimRng::new(11);
        let styles = [
            (Some(Color::rgb(200, 30, 40)), None),
            (None, Some((Color::rgb(255, 255, 255), 1.0))),
            (
                Some(Color(10, 200, 90, 170)),
                Some((Color(255, 255, 255, 200), 1.7)),
            ),
        ];
        for k in 0..120 {
            let (fill, stroke) = styles[k % 3];
            let r = rng.range(0.3, 20.0);
            let q = |v: f64| (v * 4.0).floor() / 4.0;
            let c = Vec2::new(q(rng.range(-5.0, 45.0)), q(rng.range(-5.0, 45.0)));
            let look = Look::new(r, fill, stroke).unwrap();
            assert!(look.outer <= Stamp::MAX_OUTER);
            let (mut a, mut b) = (Pixels::new(), Pixels::new());
            a.resize(40, 40);
            b.resize(40, 40);
            // Over something already drawn, so the blend is checked too.
            for p in [&mut a, &mut b] {
                p.discs(
                    [Vec2::new(20.0, 20.0)],
                    9.0,
                    Some(Color(0, 0, 255, 120)),
                    None,
                );
            }
            a.discs([c], r, fill, stroke);
            b.shade(&look, c);
            assert_eq!(a.pre, b.pre, "disc {k}: r {r} at {c:?}");
            assert_eq!(a.dirty().is_some(), b.dirty().is_some());
        }
    }

    /// The alpha drawn in all, in pixels' worth.
    fn ink(p: &Pixels) -> f64 {
        p.pre.iter().map(|c| (c >> 24) as f64 / 255.0).sum()
    }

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
        let mut p = Pixels::new();
        p.resize(20, 20);
        p.segments(
            [[Vec2::new(2.0, 7.5), Vec2::new(17.0, 7.5)]],
            1.0,
            Color::rgb(0, 0, 0),
        );
        for x in 3..17 {
            assert_eq!(at(&p, x, 7), [0, 0, 0, 255]);
            assert_eq!(at(&p, x, 6), [0; 4]);
            assert_eq!(at(&p, x, 8), [0; 4]);
        }
        // The same line standing up.
        let mut q = Pixels::new();
        q.resize(20, 20);
        q.segments(
            [[Vec2::new(7.5, 17.0), Vec2::new(7.5, 2.0)]],
            1.0,
            Color::rgb(0, 0, 0),
        );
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

    #[test]
    fn what_cannot_be_drawn_draws_nothing() {
        let mut p = Pixels::new();
        p.resize(16, 16);
        let c = Some(Color::rgb(1, 2, 3));
        for (x, y, r) in [
            (f64::NAN, 3.0, 2.0),
            (3.0, f64::INFINITY, 2.0),
            (3.0, 3.0, f64::NAN),
            (3.0, 3.0, -1.0),
            (3.0, 3.0, 0.0),
            (-50.0, 3.0, 2.0),
            (3.0, 1e300, 2.0),
        ] {
            p.discs([Vec2::new(x, y)], r, c, Some((Color::rgb(9, 9, 9), 1.0)));
        }
        p.discs(
            [Vec2::new(8.0, 8.0)],
            2.0,
            c,
            Some((Color::rgb(9, 9, 9), f64::INFINITY)),
        );
        assert_eq!(p.dirty(), None);
        // A disc far larger than the image fills it and stops at its edges.
        p.discs([Vec2::new(8.0, 8.0)], 1e9, c, None);
        assert_eq!(p.dirty(), Some((0, 0, 16, 16)));
        // No size: nothing to draw on.
        let mut e = Pixels::new();
        e.discs([Vec2::new(0.0, 0.0)], 3.0, c, None);
        assert_eq!(e.dirty(), None);
    }
}
