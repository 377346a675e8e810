//! A large swarm's image on its way to the page's canvas (`canvas.rs` walks the scene and gives it
//! each item). Past [`PIXELS_ABOVE`] discs the swarm is drawn in software ([`Pixels`]) and blitted;
//! past [`WORKER_ABOVE`], when the page has started its rasteriser in a Web Worker ([`Raster`],
//! `www/raster.js`), the page's thread only records what the image would draw ([`Tape`]) and posts
//! it, and shows the images the worker sent back last: the drawing leaves the thread that runs the
//! engine, and the image shown is one or two frames behind it (two tapes may be in flight). Until
//! the worker has sent back an image of the canvas's size, the page's thread draws it too.
//!
//! The worker's side is [`SwarmRaster`]: it plays a tape on its own [`Pixels`] (the same code, so
//! the same pixels: a page test compares them) and hands each image to the worker's script, which
//! sends its pixels back to the page.

use crate::scene::{Item, Marks, Pixels, Tape};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::CanvasRenderingContext2d as Ctx;

/// Past this many discs in a scene, its discs (and the swarm's lines and circles,
/// [`crate::scene::SWARM_LAYERS`]) are drawn in software ([`Pixels`]) and blitted: the canvas's own
/// fill of thousands of discs costs the browser's rasteriser far more (see `scene/pixels.rs`; the
/// measurements behind this threshold and the next two are in docs/PERFORMANCE.md, "The drawing").
const PIXELS_ABOVE: usize = 1024;

/// Past this many discs the image is drawn by the worker, when there is one: below it, the page's
/// thread draws a frame within its budget without the worker's frame or two of lag.
const WORKER_ABOVE: usize = 8192;

/// How many offscreen canvases the image takes turns through. Chromium keeps a snapshot of a canvas
/// drawn onto another until the next frame is painted, so writing that canvas again sooner copies
/// its whole bitmap first. Three: a canvas is written again a frame and a half later at the most.
const TURNS: usize = 3;

#[wasm_bindgen]
extern "C" {
    /// The page's rasteriser in a Web Worker (`www/raster.js`).
    pub type Raster;
    /// Whether the worker is up (and has not failed).
    #[wasm_bindgen(method)]
    fn ready(this: &Raster) -> bool;
    /// Whether the worker is up and can take a tape now.
    #[wasm_bindgen(method)]
    fn idle(this: &Raster) -> bool;
    /// Whether the images the worker drew last are of an image `width × height`.
    #[wasm_bindgen(method)]
    fn fresh(this: &Raster, width: u32, height: u32) -> bool;
    /// Posts (a copy of) `tape`, to be drawn on an image `width × height`.
    #[wasm_bindgen(method)]
    fn post(this: &Raster, tape: &[f64], width: u32, height: u32);
    /// Draws image `k` of those the worker drew last onto `ctx`, in device pixels.
    #[wasm_bindgen(method)]
    fn show(this: &Raster, ctx: &Ctx, k: u32);
    /// Drops the images the worker drew last (the swarm is drawn here again: they would be stale
    /// when the worker takes over again).
    #[wasm_bindgen(method)]
    fn forget(this: &Raster);
}

/// The image discs are drawn on in software and the offscreen canvases it goes through on its way
/// to the page's canvas, in turn ([`TURNS`]); the tape recorded for the worker and the last one
/// posted. Kept from frame to frame (one per thread; the page has one).
struct Swarm {
    pixels: Pixels,
    canvases: Vec<(web_sys::HtmlCanvasElement, Ctx)>,
    turn: usize,
    tape: Tape,
    posted: Vec<f64>,
}

thread_local! {
    static SWARM: std::cell::RefCell<Option<Swarm>> = const { std::cell::RefCell::new(None) };
}

impl Swarm {
    fn new() -> Option<Swarm> {
        let doc = web_sys::window()?.document()?;
        let mut canvases = Vec::with_capacity(TURNS);
        for _ in 0..TURNS {
            let canvas: web_sys::HtmlCanvasElement =
                doc.create_element("canvas").ok()?.dyn_into().ok()?;
            let ctx = canvas.get_context("2d").ok()??.dyn_into().ok()?;
            canvases.push((canvas, ctx));
        }
        Some(Swarm {
            pixels: Pixels::new(),
            canvases,
            turn: 0,
            tape: Tape::new(),
            posted: Vec::new(),
        })
    }

    /// Readies an image of the size of `target`'s canvas (and the canvases it goes through).
    fn fit(&mut self, (w, h): (u32, u32)) {
        for (canvas, _) in &self.canvases {
            if canvas.width() != w || canvas.height() != h {
                canvas.set_width(w);
                canvas.set_height(h);
            }
        }
        self.pixels.resize(w as usize, h as usize);
    }

    /// Draws what was drawn on the image onto `target` (in device pixels, inside its clip) and clears it.
    fn flush(&mut self, target: &Ctx) {
        let (canvas, ctx) = &self.canvases[self.turn];
        let mut drawn = None;
        let (width, height) = self.pixels.size();
        self.pixels.hand_over(|bounds, words| {
            if put(ctx, (width as u32, height as u32), bounds, words).is_some() {
                drawn = Some(bounds);
            }
        });
        let Some((x, y, w, h)) = drawn else {
            return;
        };
        self.turn = (self.turn + 1) % TURNS;
        let [x, y, w, h] = [x as f64, y as f64, w as f64, h as f64];
        target.save();
        let _ = target.set_transform(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
        let _ = target
            .draw_image_with_html_canvas_element_and_sw_and_sh_and_dx_and_dy_and_dw_and_dh(
                canvas, x, y, w, h, x, y, w, h,
            );
        target.restore();
    }
}

/// `words` (an image `size` wide and high, straight RGBA) as an `ImageData` over wasm's memory,
/// made and used before anything could grow (and detach) it: the image goes without a copy into JS.
fn view(words: &[u32], (width, height): (u32, u32)) -> Option<web_sys::ImageData> {
    let memory: js_sys::WebAssembly::Memory = wasm_bindgen::memory().unchecked_into();
    let bytes = js_sys::Uint8ClampedArray::new_with_byte_offset_and_length(
        &memory.buffer(),
        words.as_ptr() as u32,
        4 * words.len() as u32,
    );
    web_sys::ImageData::new_with_js_u8_clamped_array_and_sh(&bytes, width, height).ok()
}

/// Puts the rectangle `(x, y, w, h)` of the image `words` on `ctx` at its place.
fn put(
    ctx: &Ctx,
    size: (u32, u32),
    (x, y, w, h): (usize, usize, usize, usize),
    words: &[u32],
) -> Option<()> {
    let img = view(words, size)?;
    let [x, y, w, h] = [x as f64, y as f64, w as f64, h as f64];
    ctx.put_image_data_with_dirty_x_and_dirty_y_and_dirty_width_and_dirty_height(
        &img, 0.0, 0.0, x, y, w, h,
    )
    .ok()
}

/// A frame's swarm image, as [`Swarm`] draws it (`now`) or the worker will (`later`).
pub struct Image<'a> {
    swarm: Swarm,
    /// Device pixels to a pixel of the scene.
    k: f64,
    later: Option<&'a Raster>,
    /// Draw here too (no worker, or none of its images fits yet).
    now: bool,
    /// The images recorded for the worker so far this frame.
    images: u32,
}

impl<'a> Image<'a> {
    /// The image for a scene `scene_width` wide with `discs` discs on `target`, if it has enough
    /// discs for one.
    pub fn start(
        target: &Ctx,
        scene_width: f64,
        discs: usize,
        raster: Option<&'a Raster>,
    ) -> Option<Image<'a>> {
        let later = raster.filter(|r| discs > WORKER_ABOVE && r.ready());
        if let (Some(r), None) = (raster, later) {
            // The worker's images are of a swarm no longer shown (whatever its size now): the
            // frame the worker takes over again draws here too, and posts its tape.
            r.forget();
        }
        if discs <= PIXELS_ABOVE {
            return None;
        }
        let c = target.canvas()?;
        let size = (c.width(), c.height());
        let mut swarm = SWARM.with(|s| s.borrow_mut().take()).or_else(Swarm::new)?;
        let now = later.is_none_or(|r| !r.fresh(size.0, size.1));
        swarm.fit(size);
        swarm.tape.clear();
        Some(Image {
            swarm,
            k: size.0 as f64 / scene_width.max(1.0),
            later,
            now,
            images: 0,
        })
    }

    /// Takes `item` if it is what the image takes ([`Marks::take`]).
    pub fn take(&mut self, item: &Item) -> bool {
        // Both take the same items.
        let later = self.later.is_some() && self.swarm.tape.take(item, self.k);
        let now = self.now && self.swarm.pixels.take(item, self.k);
        later || now
    }

    /// Draws what the image holds so far onto `target`: this frame's, or the worker's image of the
    /// same place in its last tape.
    pub fn flush(&mut self, target: &Ctx) {
        if self.now {
            self.swarm.flush(target);
        }
        if let Some(r) = self.later {
            if self.swarm.tape.flush() {
                if !self.now {
                    r.show(target, self.images);
                }
                self.images += 1;
            }
        }
    }

    /// The last flush; posts the frame's tape when the worker is free and it differs from the
    /// last one posted (or what the worker drew does not fit), and keeps the buffers for the next
    /// frame.
    pub fn finish(mut self, target: &Ctx) {
        self.flush(target);
        let sw = &mut self.swarm;
        if let Some(r) = self.later.filter(|r| r.idle()) {
            if self.now || sw.tape.words() != sw.posted.as_slice() {
                let (w, h) = sw.pixels.size();
                r.post(sw.tape.words(), w as u32, h as u32);
                sw.posted.clear();
                sw.posted.extend_from_slice(sw.tape.words());
            }
        }
        SWARM.with(|s| *s.borrow_mut() = Some(self.swarm));
    }
}

/// The worker's side (`www/raster-worker.js`): plays the tapes the page posts.
#[wasm_bindgen]
pub struct SwarmRaster {
    pixels: Pixels,
}

/// The largest image a tape is played on, pixels (an 8K screen's): the worker trusts no size it is
/// posted.
const MAX_PIXELS: u64 = 7680 * 4320;

#[wasm_bindgen]
impl SwarmRaster {
    /// An image of no size yet.
    #[wasm_bindgen(constructor)]
    pub fn new() -> SwarmRaster {
        SwarmRaster {
            pixels: Pixels::new(),
        }
    }

    /// Plays `tape` on an image `width × height` and calls `put(k, image, [x, y, w, h])` for each
    /// of its images that drew anything: `k` its number from 0, `image` an `ImageData` of the whole
    /// image (over wasm's memory: valid during the call only), the rectangle drawn on.
    pub fn play(
        &mut self,
        tape: &[f64],
        width: u32,
        height: u32,
        put: &js_sys::Function,
    ) -> Result<(), JsError> {
        if u64::from(width) * u64::from(height) > MAX_PIXELS {
            return Err(JsError::new(&format!(
                "an image of {width} × {height} pixels is larger than the rasteriser draws ({MAX_PIXELS} pixels)"
            )));
        }
        self.pixels.resize(width as usize, height as usize);
        let mut failed = None;
        self.pixels.play(tape, |k, (x, y, w, h), words| {
            let Some(img) = view(words, (width, height)) else {
                return;
            };
            let at = js_sys::Array::of4(&x.into(), &y.into(), &w.into(), &h.into());
            if let Err(e) = put.call3(&JsValue::NULL, &(k as u32).into(), &img, &at) {
                failed.get_or_insert(e);
            }
        });
        match failed {
            Some(e) => Err(JsError::new(&format!("{e:?}"))),
            None => Ok(()),
        }
    }
}

impl Default for SwarmRaster {
    fn default() -> SwarmRaster {
        SwarmRaster::new()
    }
}
