//! A swarm's image recorded instead of drawn, to be drawn on another thread: the page's Web Worker
//! rasteriser (`www/raster-worker.js`) plays a [`Tape`] the page's thread recorded while it walked
//! the scene, so the drawing of a large swarm leaves the frame of the thread that runs the engine.
//!
//! A tape is a flat list of numbers (one `Float64Array` to post, no parsing): each mark is a tag,
//! a count and its numbers, and [`FLUSH`] ends an image (the backend hands one over where the
//! scene has something the image does not take, [`Marks::take`]). Colours are packed as the
//! image's words are (`r | g << 8 | b << 16 | a << 24`), −1 for none. Playing a tape draws exactly
//! what drawing its marks at once would (a test), and a tape cut short or garbled draws what it
//! holds up to the fault, never more: the worker trusts nothing it is posted.

use super::{Marks, Pixels};
use crate::geometry::Vec2;
use crate::scene::Color;

/// Discs: `[DISCS, n, r, fill, stroke, stroke width, x₀, y₀, …]`.
const DISCS: f64 = 1.0;
/// Lines: `[SEGMENTS, n, width, colour, a.x, a.y, b.x, b.y, …]`.
const SEGMENTS: f64 = 2.0;
/// The end of an image: `[FLUSH]`.
const FLUSH: f64 = 3.0;

/// The marks of a swarm's images, in order ([`Marks`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tape {
    words: Vec<f64>,
    /// Where the last image's marks begin (after its last [`FLUSH`]).
    open: usize,
}

fn pack(c: Option<Color>) -> f64 {
    c.map_or(-1.0, |c| {
        f64::from(u32::from_le_bytes([c.0, c.1, c.2, c.3]))
    })
}

fn unpack(w: f64) -> Option<Color> {
    // `as` saturates and sends NaN to 0; anything outside a word is no colour.
    (w >= 0.0 && w <= f64::from(u32::MAX)).then(|| {
        let [r, g, b, a] = (w as u32).to_le_bytes();
        Color(r, g, b, a)
    })
}

impl Tape {
    /// An empty tape.
    pub fn new() -> Tape {
        Tape::default()
    }

    /// Forgets every mark (the buffer stays).
    pub fn clear(&mut self) {
        self.words.clear();
        self.open = 0;
    }

    /// The tape as numbers, to post.
    pub fn words(&self) -> &[f64] {
        &self.words
    }

    /// Ends the image being recorded if it holds a mark (true; the next image's marks follow), as a
    /// backend hands its image over; false, and nothing recorded, if it holds none.
    pub fn flush(&mut self) -> bool {
        if self.words.len() == self.open {
            return false;
        }
        self.words.push(FLUSH);
        self.open = self.words.len();
        true
    }
}

impl Marks for Tape {
    fn discs(
        &mut self,
        centers: impl IntoIterator<Item = Vec2>,
        r: f64,
        fill: Option<Color>,
        stroke: Option<(Color, f64)>,
    ) {
        let head = self.words.len();
        let (sc, sw) = stroke.map_or((None, 0.0), |(c, w)| (Some(c), w));
        self.words.extend([DISCS, 0.0, r, pack(fill), pack(sc), sw]);
        self.words
            .extend(centers.into_iter().flat_map(|c| [c.x, c.y]));
        self.words[head + 1] = ((self.words.len() - head - 6) / 2) as f64;
    }

    fn segments(
        &mut self,
        segments: impl IntoIterator<Item = [Vec2; 2]>,
        width: f64,
        color: Color,
    ) {
        let head = self.words.len();
        self.words.extend([SEGMENTS, 0.0, width, pack(Some(color))]);
        self.words
            .extend(segments.into_iter().flat_map(|[a, b]| [a.x, a.y, b.x, b.y]));
        self.words[head + 1] = ((self.words.len() - head - 4) / 4) as f64;
    }
}

/// Draws the marks of `words` on `marks`, calling `flush` at the end of each image. Stops at the
/// first mark that is not whole (an unknown tag, a count past the end or not a whole number).
fn play<M: Marks>(words: &[f64], marks: &mut M, mut flush: impl FnMut(&mut M)) {
    let mut at = 0;
    while let Some(&tag) = words.get(at) {
        if tag == FLUSH {
            flush(marks);
            at += 1;
            continue;
        }
        let (head, per) = match tag {
            DISCS => (6, 2),
            SEGMENTS => (4, 4),
            _ => return,
        };
        let Some(&n) = words.get(at + 1) else { return };
        let room = (words.len() - at).saturating_sub(head) / per;
        if !(n >= 0.0 && n <= room as f64 && n.fract() == 0.0) || words.len() < at + head {
            return;
        }
        let body = &words[at + head..at + head + per * n as usize];
        let p = &words[at..at + head];
        if tag == DISCS {
            let stroke = unpack(p[4]).map(|c| (c, p[5]));
            let centers = body.chunks_exact(2).map(|c| Vec2::new(c[0], c[1]));
            marks.discs(centers, p[2], unpack(p[3]), stroke);
        } else if let Some(c) = unpack(p[3]) {
            let segments = body
                .chunks_exact(4)
                .map(|s| [Vec2::new(s[0], s[1]), Vec2::new(s[2], s[3])]);
            marks.segments(segments, p[2], c);
        }
        at += head + body.len();
    }
}

impl Pixels {
    /// Plays the tape `words` on this image (its marks, up to any that is not whole), handing each image over as it ends: `f` gets its
    /// number (from 0) and what [`Pixels::hand_over`] gives, when it drew anything.
    pub fn play(
        &mut self,
        words: &[f64],
        mut f: impl FnMut(usize, (usize, usize, usize, usize), &[u32]),
    ) {
        let mut image = 0;
        play(words, self, |px| {
            px.hand_over(|bounds, pixels| f(image, bounds, pixels));
            image += 1;
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SimRng;

    /// Random marks of random looks: drawn at once, and recorded then played, on an image of each.
    fn marks(rng: &mut SimRng, on: &mut impl Marks) {
        let colour = |rng: &mut SimRng| {
            let b = |rng: &mut SimRng| rng.range(0.0, 255.99) as u8;
            Color(
                b(rng),
                b(rng),
                b(rng),
                [255, 128, 0, b(rng)][rng.range(0.0, 3.99) as usize],
            )
        };
        for _ in 0..12 {
            let n = rng.range(0.0, 40.0) as usize;
            let at = |rng: &mut SimRng| Vec2::new(rng.range(-10.0, 90.0), rng.range(-10.0, 70.0));
            if rng.range(0.0, 1.0) < 0.5 {
                let fill = (rng.range(0.0, 1.0) < 0.8).then(|| colour(rng));
                let stroke =
                    (rng.range(0.0, 1.0) < 0.5).then(|| (colour(rng), rng.range(0.5, 2.0)));
                let centers: Vec<Vec2> = (0..n).map(|_| at(rng)).collect();
                on.discs(centers, rng.range(0.5, 6.0), fill, stroke);
            } else {
                let segments: Vec<[Vec2; 2]> = (0..n).map(|_| [at(rng), at(rng)]).collect();
                on.segments(segments, rng.range(0.3, 3.0), colour(rng));
            }
        }
    }

    /// A [`Marks`] that draws nothing: counts a tape's images as [`Pixels::play`] ends them.
    struct Count;

    impl Marks for Count {
        fn discs(
            &mut self,
            _: impl IntoIterator<Item = Vec2>,
            _: f64,
            _: Option<Color>,
            _: Option<(Color, f64)>,
        ) {
        }
        fn segments(&mut self, _: impl IntoIterator<Item = [Vec2; 2]>, _: f64, _: Color) {}
    }

    fn count_images(words: &[f64]) -> usize {
        let mut n = 0;
        play(words, &mut Count, |_| n += 1);
        n
    }

    /// Each image handed over, as (its number, its box, its straight pixels).
    type Images = Vec<(usize, (usize, usize, usize, usize), Vec<u32>)>;

    /// A tape played draws, image by image, exactly what its marks drawn at once draw, for random
    /// marks of every kind; a hand-over with nothing to hand over ends no image.
    #[test]
    fn a_tape_played_draws_what_its_marks_draw() {
        let mut rng = SimRng::new(11);
        for case in 0..40 {
            let (mut now, mut tape) = (Pixels::new(), Tape::new());
            now.resize(80, 60);
            let mut want: Images = Vec::new();
            let mut images = 0;
            for part in 0..1 + case % 4 {
                let drawing = (case + part) % 4 != 3;
                if drawing {
                    let seed = rng.range(0.0, 1e9) as u64;
                    marks(&mut SimRng::new(seed), &mut now);
                    marks(&mut SimRng::new(seed), &mut tape);
                }
                now.hand_over(|b, px| want.push((images, b, px.to_vec())));
                assert_eq!(tape.flush(), drawing, "case {case}, part {part}");
                images += usize::from(drawing);
            }
            assert_eq!(count_images(tape.words()), images);
            let mut later = Pixels::new();
            later.resize(80, 60);
            let mut got: Images = Vec::new();
            later.play(tape.words(), |k, b, px| got.push((k, b, px.to_vec())));
            assert!(!want.is_empty(), "case {case} drew something");
            assert_eq!(got, want, "case {case}");
        }
    }

    /// A tape cut anywhere, or with a number garbled anywhere, never panics and draws no more than
    /// the whole tape's images.
    #[test]
    fn a_broken_tape_draws_at_most_what_it_holds() {
        let mut rng = SimRng::new(5);
        let mut tape = Tape::new();
        marks(&mut rng, &mut tape);
        tape.flush();
        marks(&mut rng, &mut tape);
        tape.flush();
        let words = tape.words().to_vec();
        let mut px = Pixels::new();
        px.resize(80, 60);
        for cut in 0..words.len() {
            let mut n = 0;
            px.play(&words[..cut], |_, _, _| n += 1);
            assert!(n <= 2, "cut at {cut}");
        }
        for (k, bad) in (0..words.len()).zip(
            [f64::NAN, -1.0, 1e300, 2.5, 7.0, f64::INFINITY]
                .iter()
                .cycle(),
        ) {
            let mut w = words.clone();
            w[k] = *bad;
            let mut n = 0;
            px.play(&w, |_, _, _| n += 1);
            assert!(n <= 2, "word {k} as {bad}");
        }
    }
}
