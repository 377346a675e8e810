//! Discs on a [`Pixels`]: each disc's look (its colour at each distance from its centre) worked
//! out once per item, and for a swarm's small discs stamped from cells computed once per
//! quarter-pixel phase of the centre.

use super::{Cell, Pixels, Premul};
use crate::geometry::Vec2;
use crate::scene::Color;

impl Pixels {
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
        // Small discs (a swarm's) are stamped from their pixels worked out once per phase (and kept
        // for the next frame's discs of the same look); a large one pixel by pixel.
        let key = (r.to_bits(), fill, stroke.map(|(c, w)| (c, w.to_bits())));
        let mut stamps = std::mem::take(&mut self.stamps);
        let stamp = (look.outer <= Stamp::MAX_OUTER).then(|| stamps.get(key, &look));
        for c in centers {
            if !(c.x.is_finite() && c.y.is_finite()) {
                continue;
            }
            match stamp {
                Some(s) => self.stamp(s, c),
                None => self.shade(&look, c),
            }
        }
        self.stamps = stamps;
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
                c.lay(px);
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
                Cell::of(look.at(dx * dx + dy * dy)).lay(px);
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

/// What a look is known by: its radius and outline width (as bits) and its colours.
type LookKey = (u64, Option<Color>, Option<(Color, u64)>);

/// The stamps of the looks drawn lately (a swarm's few colours), up to [`Stamps::MAX`].
#[derive(Clone, Debug, Default)]
pub(super) struct Stamps(Vec<(LookKey, Stamp)>);

impl Stamps {
    /// Most looks kept; past it they are forgotten and worked out again as they come.
    const MAX: usize = 32;

    /// The stamp of `look`, known by `key`, worked out now if it is new.
    fn get(&mut self, key: LookKey, look: &Look) -> &Stamp {
        let k = match self.0.iter().position(|(k, _)| *k == key) {
            Some(k) => k,
            None => {
                if self.0.len() >= Self::MAX {
                    self.0.clear();
                }
                self.0.push((key, Stamp::new(look)));
                self.0.len() - 1
            }
        };
        &self.0[k].1
    }
}

/// A small disc's cells worked out once at each of `PHASES` × `PHASES` offsets of its centre
/// within a pixel (a centre is placed to the nearest quarter of a pixel).
#[derive(Clone, Debug)]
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

#[cfg(test)]
mod tests {
    use super::super::tests::{at, ink};
    use super::*;

    #[test]
    fn a_disc_covers_its_area_and_nothing_beyond() {
        let red = Color::rgb(255, 0, 0);
        for r in [0.6, 1.0, 2.5, 3.7, 10.0] {
            let mut p = Pixels::new();
            p.resize(40, 40);
            p.discs([Vec2::new(20.3, 19.6)], r, Some(red), None);
            let alpha = ink(&p);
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
