//! Discs and thin lines rasterised in software, for a canvas backend drawing a swarm.
//!
//! Why: the browser's 2D canvas records each path and fills it later, and a path of many discs is
//! filled as one shape whose every sub-path joins one scan conversion: with thousands of discs
//! that is far slower than writing them into an RGBA image and drawing it as one picture
//! (docs/PERFORMANCE.md has the figures). So a backend with many discs to draw asks a [`Pixels`] for them and blits it;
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
//!
//! The image and its hand-over are here; `discs.rs` draws discs (stamped from cells worked out once
//! per look), `lines.rs` thin lines (walked along each segment's major axis), `strokes.rs` short
//! segments (stamped from cells walked once), `swarm.rs` which of a scene's items the image takes,
//! `tape.rs` those items recorded, to be drawn on another thread.
//! What is worked out once (the discs' stamps, the lines' shades, the strokes) is kept from frame
//! to frame, bounded.

mod discs;
mod lines;
mod strokes;
mod swarm;
mod tape;

pub use swarm::{Marks, SWARM_LAYERS};
pub use tape::Tape;

use super::Color;
use crate::geometry::Vec2;

/// An RGBA image to draw discs and lines on, with the rectangle drawn on since it was last cleared.
#[derive(Clone, Debug, Default)]
pub struct Pixels {
    width: usize,
    height: usize,
    /// Premultiplied RGBA, row by row from the top, a pixel's four bytes in one word (little-endian:
    /// red in the low byte), so an opaque pixel is written in one store.
    pre: Vec<u32>,
    /// `[x0, y0, x1, y1)` in pixels: all that is not transparent lies inside.
    dirty: Option<[usize; 4]>,
    /// The short segments' cells, kept from frame to frame (`strokes.rs`).
    strokes: strokes::Strokes,
    /// The small discs' stamps by their look, kept from frame to frame (`discs.rs`).
    stamps: discs::Stamps,
    /// The lines' shades by their colour, kept from frame to frame (`lines.rs`).
    shades: lines::Shades,
}

/// The straight RGBA of a premultiplied pixel: `round(v·255 / a)` a channel, by a multiply with the
/// rounded-up reciprocal `⌈2³² / a⌉` and a shift (`v·255 + a/2 < 2¹⁶`, so its error, under 2⁻¹⁶,
/// never reaches the next multiple of `a`). A transparent pixel (0 for 0) and an opaque one (the
/// division by 255 is exact) come out as they were. Inlined by force: the size-optimised wasm
/// called it for every pixel (docs/PERFORMANCE.md, drawing a swarm).
#[inline(always)]
fn straight(px: u32) -> u32 {
    const INVERSE: [u64; 256] = {
        let mut t = [0; 256];
        let mut a = 1;
        while a < 256 {
            t[a] = (1u64 << 32).div_ceil(a as u64);
            a += 1;
        }
        t
    };
    let a = px >> 24;
    let inv = INVERSE[a as usize];
    let c = |v: u32| ((u64::from((v & 255) * 255 + a / 2) * inv) >> 32) as u32;
    c(px) | c(px >> 8) << 8 | c(px >> 16) << 16 | a << 24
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

    /// Hands the image over as straight RGBA words (red in the low byte), as the web's `ImageData`
    /// wants it: the rectangle drawn on (as [`Pixels::dirty`] gives it) is un-premultiplied in place
    /// and `f` gets it with the whole image, row by row (outside the rectangle all is transparent);
    /// then the image is cleared. Nothing when nothing was drawn. In place: no second image is
    /// written.
    pub fn hand_over(&mut self, f: impl FnOnce((usize, usize, usize, usize), &[u32])) {
        let Some(rect @ (x, y, w, h)) = self.dirty() else {
            return;
        };
        for row in y..y + h {
            let k = row * self.width;
            // Four pixels at a time, skipped when all four are clear (the water between a swarm's
            // AUVs and trails), and no test for the translucent ones: a swarm's edges scatter
            // them, and a test a pixel cost more than the multiply (docs/PERFORMANCE.md).
            let mut quads = self.pre[k + x..k + x + w].chunks_exact_mut(4);
            for q in &mut quads {
                if q[0] | q[1] | q[2] | q[3] != 0 {
                    for px in q {
                        *px = straight(*px);
                    }
                }
            }
            for px in quads.into_remainder() {
                *px = straight(*px);
            }
        }
        f(rect, &self.pre);
        self.clear();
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
}

/// A pixel of a disc as premultiplied RGBA in one word (as [`Pixels`] holds them), ready to lay
/// over a pixel of the image.
#[derive(Clone, Copy, Debug)]
struct Cell(u32);

impl Cell {
    fn of(c: Premul) -> Cell {
        Cell(u32::from_le_bytes(c.bytes()))
    }

    /// Lays this cell over the premultiplied pixel `px` (source-over): `px · (255 − α) / 255 +
    /// cell`, a channel at a time, two channels to one multiply (each is 16 bits of the word wide).
    /// Exact at both ends: an opaque cell gives itself, a clear one leaves `px` as it was. No branch,
    /// for the lines, whose walk lays clear cells among the others unpredictably ([`Cell::lay`]'s
    /// tests cost the lines more than they save, measured in headless Chromium: docs/PERFORMANCE.md).
    #[inline(always)]
    fn over(self, px: &mut u32) {
        let k = 255 - (self.0 >> 24);
        let lanes = |d: u32| {
            let x = d * k + 0x0080_0080;
            ((x + ((x >> 8) & 0x00ff_00ff)) >> 8) & 0x00ff_00ff
        };
        let d = *px;
        *px = self.0 + (lanes(d & 0x00ff_00ff) | (lanes((d >> 8) & 0x00ff_00ff) << 8));
    }

    /// [`Cell::over`], an opaque cell as a store and a clear one as nothing: for the discs, whose
    /// stamps are mostly opaque inside: faster so where the image is drawn, in the browser
    /// (natively the reverse; docs/PERFORMANCE.md).
    #[inline(always)]
    fn lay(self, px: &mut u32) {
        match self.0 >> 24 {
            255 => *px = self.0,
            0 => {}
            _ => self.over(px),
        }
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
    pub(super) fn at(p: &Pixels, x: usize, y: usize) -> [u8; 4] {
        straight(p.pre[y * p.width + x]).to_le_bytes()
    }

    /// A disc filled with `color`, without an outline.
    fn fill(p: &mut Pixels, (x, y): (f64, f64), r: f64, color: Color) {
        p.discs([Vec2::new(x, y)], r, Some(color), None);
    }

    /// The hand-over gives the straight pixels at their places, transparent beyond the dirty box,
    /// and leaves the image clear.
    #[test]
    fn hand_over_gives_the_straight_image_and_clears_it() {
        let mut p = Pixels::new();
        p.resize(40, 30);
        fill(&mut p, (12.0, 9.0), 5.0, Color(200, 40, 10, 120));
        fill(&mut p, (20.0, 14.0), 3.0, Color(0, 90, 250, 255));
        let want: Vec<[u8; 4]> = (0..30)
            .flat_map(|y| (0..40).map(move |x| (x, y)))
            .map(|(x, y)| at(&p, x, y))
            .collect();
        let dirty = p.dirty();
        let mut got = None;
        p.hand_over(|rect, words| got = Some((rect, words.to_vec())));
        let (rect, words) = got.expect("something was drawn");
        assert_eq!(Some(rect), dirty);
        let words: Vec<[u8; 4]> = words.iter().map(|w| w.to_le_bytes()).collect();
        assert_eq!(words, want);
        assert!(want.iter().any(|c| c[3] == 120) && want.iter().any(|c| c[3] == 255));
        assert!(p.pre.iter().all(|&w| w == 0));
        assert_eq!(p.dirty(), None);
        let mut called = false;
        p.hand_over(|_, _| called = true);
        assert!(!called, "nothing drawn, nothing handed over");
    }

    /// The reciprocal's rounding equals the division's for every alpha and channel value.
    #[test]
    fn straight_divides_exactly() {
        let div = |v: u32, a: u32| (v * 255 + a / 2) / a.max(1);
        for a in 0..=255u32 {
            for v in 0..=a {
                let (g, b) = (a - v, v / 2);
                let px = v | g << 8 | b << 16 | a << 24;
                let got = straight(px).to_le_bytes();
                let want = [div(v, a), div(g, a), div(b, a), a].map(|c| c as u8);
                assert_eq!(got, want, "a={a} v={v}");
                if a == 255 {
                    assert_eq!(straight(px), px, "opaque is as it was");
                }
            }
        }
        assert_eq!(straight(0), 0);
    }

    /// The alpha drawn in all, in pixels' worth.
    pub(super) fn ink(p: &Pixels) -> f64 {
        p.pre.iter().map(|c| (c >> 24) as f64 / 255.0).sum()
    }

    #[test]
    fn translucent_colours_blend_source_over() {
        let mut p = Pixels::new();
        p.resize(10, 10);
        fill(&mut p, (5.0, 5.0), 4.0, Color(0, 0, 255, 255));
        fill(&mut p, (5.0, 5.0), 4.0, Color(255, 0, 0, 128));
        let c = at(&p, 5, 5);
        assert_eq!(c[3], 255);
        assert!(
            (c[0] as i32 - 128).abs() <= 1 && (c[2] as i32 - 127).abs() <= 1,
            "{c:?}"
        );
        // Over nothing, a translucent colour keeps its colour and its alpha.
        let mut q = Pixels::new();
        q.resize(10, 10);
        fill(&mut q, (5.0, 5.0), 4.0, Color(10, 20, 30, 100));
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
                let (mut px, mut laid) = (word(d), word(d));
                Cell(word(s)).over(&mut px);
                Cell(word(s)).lay(&mut laid);
                let want: [u32; 4] =
                    std::array::from_fn(|i| s[i] + (d[i] * (255 - sa) + 127) / 255);
                assert_eq!(px, word(want), "{s:?} over {d:?}");
                assert_eq!(laid, px, "{s:?} laid on {d:?}");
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

    /// What is kept from item to item (the discs' stamps, the lines' shades and strokes) draws
    /// exactly what an image that keeps nothing draws, also past the most looks and colours kept.
    #[test]
    fn what_is_kept_between_items_draws_as_a_fresh_image_does() {
        let mut rng = crate::rng::SimRng::new(9);
        // 36 looks that share radii, fills and outline widths (so a look known by less than all
        // three is drawn as another), and 20 colours of lines.
        let fills = [
            Color::rgb(200, 30, 30),
            Color(20, 90, 200, 160),
            Color::rgb(0, 0, 0),
            Color(9, 9, 9, 90),
        ];
        let looks: Vec<(f64, Color, f64)> = (0..36)
            .map(|k| {
                (
                    [2.0, 3.5, 5.0][k % 3],
                    fills[k / 3 % 4],
                    [0.0, 1.0, 2.0][k / 12],
                )
            })
            .collect();
        let colours: Vec<Color> = (0..20)
            .map(|k| Color(k * 12, 200 - k * 9, 90, [255, 130][k as usize % 2]))
            .collect();
        let mut p = Pixels::new();
        p.resize(48, 40);
        for k in 0..300 {
            let (r, c, w) = looks[rng.range(0.0, 36.0) as usize % 36];
            let at = Vec2::new(rng.range(-4.0, 52.0), rng.range(-4.0, 44.0));
            let mut fresh = Pixels {
                strokes: Default::default(),
                stamps: Default::default(),
                shades: Default::default(),
                ..p.clone()
            };
            let d = Vec2::new(rng.range(-6.0, 6.0), rng.range(-6.0, 6.0));
            for q in [&mut p, &mut fresh] {
                if k % 2 == 0 {
                    let stroke = (w > 0.0).then_some((Color::rgb(255, 255, 255), w));
                    q.discs([at, at + Vec2::new(r, 1.0)], r, Some(c), stroke);
                } else {
                    let c = colours[k % 20];
                    q.segments([[at, at + d], [at + d, at + d * 3.0]], 0.5 + w, c);
                }
            }
            assert_eq!(p.pre, fresh.pre, "item {k}");
            assert_eq!(p.dirty, fresh.dirty, "item {k}");
        }
    }
}
