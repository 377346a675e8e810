//! Short segments stamped: a swarm's headings and trails are thousands of segments of a few pixels
//! each, most alike up to where they start. A segment up to [`Strokes::MAX_LEN`] pixels long is
//! drawn from its cells (pixel offsets and coverages), walked once ([`walk`]) for its start's
//! quarter-pixel phase, its vector to an eighth of a pixel and its width, and kept from frame to
//! frame. So a short segment is drawn up to an eighth of a pixel from where it was asked, as a disc
//! is drawn at a quarter-pixel phase (`discs.rs`).

use super::lines::walk;
use super::{Cell, Pixels};
use crate::geometry::Vec2;
// A hash map with a fixed hasher (`KeyHash`): never iterated, and with no random state its order
// would not differ between runs anyway. It keeps what a drawing looks up, nothing a run computes.
#[allow(clippy::disallowed_types)]
use std::collections::HashMap;

/// The cells of the short segments drawn so far, by their key ([`Strokes::key`]).
#[derive(Clone, Debug, Default)]
pub(super) struct Strokes {
    /// Where each key's cells lie in `cells`, and the box they cover relative to the start's pixel.
    #[allow(clippy::disallowed_types)]
    index: HashMap<u64, Stroke, KeyHash>,
    /// Every stroke's cells, one after another: `dx`, `dy` (bytes, offsets from the start's pixel,
    /// two's complement) and the coverage in the third byte.
    cells: Vec<u32>,
}

/// One stroke's run in [`Strokes::cells`] and its box `[x0, y0, x1, y1)` about the start's pixel.
#[derive(Clone, Copy, Debug)]
struct Stroke {
    start: u32,
    len: u32,
    area: [i32; 4],
}

impl Strokes {
    /// The longest segment stamped, pixels (longer ones are walked where they lie).
    pub(super) const MAX_LEN: f64 = 8.0;
    /// Most cells kept (4 MiB); past it the strokes are forgotten and walked again as they come (a
    /// change of zoom or width makes new ones). The paper's world with 10,000 AUVs drawn for 1,200
    /// ticks, headings and trails, kept 16,500 strokes of 140,613 cells.
    const MAX_CELLS: usize = 1 << 20;
    /// The margin of the walk's own image about the start, pixels (more than a stroke reaches).
    const MARGIN: f64 = 16.0;

    /// The start's pixel and the stroke's key, or `None` when `[a, b]` is not short or lies far
    /// from an image `width` × `height` (a short one that far draws nothing).
    fn key(a: Vec2, b: Vec2, w: f32, (width, height): (usize, usize)) -> Option<([i64; 2], u64)> {
        let d = b - a;
        let near = a.x > -Self::MARGIN
            && a.y > -Self::MARGIN
            && a.x < width as f64 + Self::MARGIN
            && a.y < height as f64 + Self::MARGIN;
        if !near || d.length_squared() > Self::MAX_LEN * Self::MAX_LEN {
            return None;
        }
        // Rounded to a quarter (the start) and an eighth (the vector) of a pixel: truncations of
        // values made positive (the start lies within the margin, the vector within ±8 px).
        let quarter = |v: f64| (4.0 * (v + Self::MARGIN) + 0.5) as i64 - 4 * Self::MARGIN as i64;
        let eighth = |v: f64| (8.0 * (v + Self::MAX_LEN) + 0.5) as i64 - 8 * Self::MAX_LEN as i64;
        let (qx, qy) = (quarter(a.x), quarter(a.y));
        let (ex, ey) = (eighth(d.x), eighth(d.y));
        let key = (ex + 128) as u64
            | ((ey + 128) as u64) << 8
            | ((qx & 3) as u64) << 16
            | ((qy & 3) as u64) << 18
            | u64::from(w.to_bits()) << 32;
        Some(([qx >> 2, qy >> 2], key))
    }

    /// The stroke of `key`, walked now if it is new.
    fn get(&mut self, key: u64, w: f32) -> Stroke {
        if let Some(s) = self.index.get(&key) {
            return *s;
        }
        if self.cells.len() > Self::MAX_CELLS {
            self.index.clear();
            self.cells.clear();
        }
        // The key's segment, from the start's phase in a small image of its own.
        let back = |bits: u64| ((bits & 255) as i64 - 128) as f64 / 8.0;
        let m = Self::MARGIN;
        let a = Vec2::new(
            m + ((key >> 16) & 3) as f64 / 4.0,
            m + ((key >> 18) & 3) as f64 / 4.0,
        );
        let b = a + Vec2::new(back(key), back(key >> 8));
        let start = self.cells.len() as u32;
        let mut area = [i32::MAX, i32::MAX, i32::MIN, i32::MIN];
        let cells = &mut self.cells;
        let side = 2 * m as usize;
        walk(a, b, w, (side, side), |x, y, q| {
            if q != 0 {
                let (dx, dy) = (x as i32 - m as i32, y as i32 - m as i32);
                cells.push((dx as u8 as u32) | (dy as u8 as u32) << 8 | q << 16);
                area = [
                    area[0].min(dx),
                    area[1].min(dy),
                    area[2].max(dx + 1),
                    area[3].max(dy + 1),
                ];
            }
        });
        let s = Stroke {
            start,
            len: self.cells.len() as u32 - start,
            area,
        };
        self.index.insert(key, s);
        s
    }
}

impl Pixels {
    /// Draws `[a, b]` from its stroke if it is short ([`Strokes::MAX_LEN`]); false, and nothing
    /// drawn, if it is not.
    pub(super) fn stroke(&mut self, a: Vec2, b: Vec2, w: f32, shades: &[Cell]) -> bool {
        let size = (self.width, self.height);
        let Some(([px, py], key)) = Strokes::key(a, b, w, size) else {
            return false;
        };
        let s = self.strokes.get(key, w);
        if s.len == 0 {
            return true; // (too short to draw: nothing walked)
        }
        let (width, height) = (self.width as i64, self.height as i64);
        let cells = &self.strokes.cells[s.start as usize..(s.start + s.len) as usize];
        let offset = |cell: u32| {
            let (dx, dy) = (cell as u8 as i8, (cell >> 8) as u8 as i8);
            (px + i64::from(dx), py + i64::from(dy))
        };
        // The stroke's box on the image.
        let [x0, y0, x1, y1] = s.area.map(i64::from);
        let (x0, y0, x1, y1) = (px + x0, py + y0, px + x1, py + y1);
        if x0 >= 0 && y0 >= 0 && x1 <= width && y1 <= height {
            // Wholly inside: no cell needs a test, and the box is the stroke's.
            for &cell in cells {
                let (x, y) = offset(cell);
                shades[(cell >> 16) as usize].over(&mut self.pre[(y * width + x) as usize]);
            }
            self.touch([x0, y0, x1, y1].map(|v| v as usize));
        } else {
            // Across the edge: the cells inside, and the box of those.
            let mut area = [i64::MAX, i64::MAX, i64::MIN, i64::MIN];
            for &cell in cells {
                let (x, y) = offset(cell);
                if x >= 0 && y >= 0 && x < width && y < height {
                    shades[(cell >> 16) as usize].over(&mut self.pre[(y * width + x) as usize]);
                    area = [
                        area[0].min(x),
                        area[1].min(y),
                        area[2].max(x + 1),
                        area[3].max(y + 1),
                    ];
                }
            }
            if area[0] < area[2] {
                self.touch(area.map(|v| v as usize));
            }
        }
        true
    }
}

/// A quick hash for [`Strokes`]' keys (the standard one's keyed hashing costs more than a short
/// stroke's drawing): a multiply and a shift.
#[derive(Clone, Copy, Debug, Default)]
struct KeyHash(u64);

impl std::hash::Hasher for KeyHash {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn write_u64(&mut self, v: u64) {
        let x = (v ^ v >> 32).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        self.0 = x ^ x >> 29;
    }
}

impl std::hash::BuildHasher for KeyHash {
    type Hasher = KeyHash;
    fn build_hasher(&self) -> KeyHash {
        KeyHash(0)
    }
}

#[cfg(test)]
mod tests {
    use super::super::lines::shades;
    use super::*;
    use crate::scene::Color;

    /// A short segment starting on a quarter pixel with its vector in eighths is stamped exactly as
    /// it is walked, over what was there, also where it leaves the image.
    #[test]
    fn a_stamped_stroke_equals_the_walked_one_on_its_grid() {
        let mut rng = crate::rng::SimRng::new(11);
        let (mut stamped, mut walked) = (Pixels::new(), Pixels::new());
        stamped.resize(40, 30);
        walked.resize(40, 30);
        for k in 0..2000 {
            let c = shades(Color(
                rng.range(0.0, 255.0) as u8,
                40,
                200,
                [255, 140][k % 2],
            ));
            let w = [1.0f32, 1.5, 2.5][k % 3];
            let a = Vec2::new(
                (rng.range(-12.0, 52.0) * 4.0).round() / 4.0,
                (rng.range(-12.0, 42.0) * 4.0).round() / 4.0,
            );
            let d = Vec2::new(
                (rng.range(-5.6, 5.6) * 8.0).round() / 8.0,
                (rng.range(-5.6, 5.6) * 8.0).round() / 8.0,
            );
            assert!(stamped.stroke(a, a + d, w, &c), "{a:?} + {d:?} is short");
            walked.line(a, a + d, w, &c);
            assert_eq!(stamped.pre, walked.pre, "{a:?} + {d:?} at {w}");
            assert_eq!(stamped.dirty, walked.dirty, "{a:?} + {d:?} at {w}");
            if k % 50 == 49 {
                stamped.clear();
                walked.clear();
            }
        }
        // The strokes were kept: the same one again comes from the store (no cell is added) and
        // still draws as walked.
        let (a, d, c) = (
            Vec2::new(20.25, 10.5),
            Vec2::new(3.375, -1.25),
            shades(Color::rgb(9, 9, 9)),
        );
        stamped.stroke(a, a + d, 1.5, &c);
        let kept = stamped.strokes.cells.len();
        assert!(stamped.stroke(a, a + d, 1.5, &c));
        assert_eq!(stamped.strokes.cells.len(), kept);
        walked.line(a, a + d, 1.5, &c);
        walked.line(a, a + d, 1.5, &c);
        assert_eq!(stamped.pre, walked.pre);
    }

    /// Long segments, and short ones far from the image, are not stamped; the store is bounded.
    #[test]
    fn long_and_far_segments_are_walked_and_the_store_stays_bounded() {
        let mut p = Pixels::new();
        p.resize(50, 50);
        let c = shades(Color::rgb(0, 0, 0));
        let v = Vec2::new;
        assert!(!p.stroke(v(1.0, 1.0), v(10.0, 1.0), 1.0, &c));
        assert!(!p.stroke(v(-40.0, 5.0), v(-36.0, 5.0), 1.0, &c));
        assert!(!p.stroke(v(5.0, 90.0), v(6.0, 91.0), 1.0, &c));
        assert_eq!(p.dirty(), None);
        let mut rng = crate::rng::SimRng::new(2);
        for _ in 0..120_000 {
            let a = v(rng.range(0.0, 50.0), rng.range(0.0, 50.0));
            let d = v(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
            p.stroke(a, a + d, rng.range(0.5, 4.0) as f32, &c);
            assert!(p.strokes.cells.len() <= Strokes::MAX_CELLS + 200);
        }
    }
}
