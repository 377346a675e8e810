//! The Canvas 2D backend: draws a [`Scene`] on a `CanvasRenderingContext2d`.

use super::swarm::{Image, Raster};
use crate::geometry::Vec2;
use crate::scene::{Anchor, Color, Prim, Scene, Style};
use crate::svg::arrow_head;
use wasm_bindgen::JsValue;
use web_sys::CanvasRenderingContext2d as Ctx;

// A batch of one kind of sub-path crosses from wasm into JS once, as one array of coordinates, and
// the loop of canvas calls runs in JS: 10,000 AUVs are 20,000 calls (a move and an arc each), which
// cost about twice as much made one by one from wasm.
#[wasm_bindgen::prelude::wasm_bindgen(inline_js = r#"
export function discs(ctx, xy, r) {
  for (let k = 0; k + 1 < xy.length; k += 2) {
    ctx.moveTo(xy[k] + r, xy[k + 1]);
    ctx.arc(xy[k], xy[k + 1], r, 0, 2 * Math.PI);
  }
}
export function segments(ctx, xy) {
  for (let k = 0; k + 3 < xy.length; k += 4) {
    ctx.moveTo(xy[k], xy[k + 1]);
    ctx.lineTo(xy[k + 2], xy[k + 3]);
  }
}
export function polyline(ctx, xy) {
  ctx.moveTo(xy[0], xy[1]);
  for (let k = 2; k + 1 < xy.length; k += 2) ctx.lineTo(xy[k], xy[k + 1]);
}
"#)]
extern "C" {
    /// Adds a disc of radius `r` at each `(x, y)` of `xy` to the current path.
    fn discs(ctx: &Ctx, xy: &[f64], r: f64);
    /// Adds a segment for each `(x0, y0, x1, y1)` of `xy` to the current path.
    fn segments(ctx: &Ctx, xy: &[f64]);
    /// Adds the polyline through the points of `xy` to the current path.
    fn polyline(ctx: &Ctx, xy: &[f64]);
}

/// `points` as one flat array of coordinates, in `buf`.
fn flat<'a>(buf: &'a mut Vec<f64>, points: &[Vec2]) -> &'a [f64] {
    buf.clear();
    buf.extend(points.iter().flat_map(|p| [p.x, p.y]));
    buf
}

/// The context's style as last set, so a run of items in one style crosses into JS once, not per item.
#[derive(Default)]
struct Current {
    fill: Option<crate::scene::Color>,
    stroke: Option<(crate::scene::Color, u64)>,
    dash: Option<Option<(u64, u64)>>,
}

fn apply(ctx: &Ctx, st: &Style, cur: &mut Current) {
    if let Some(c) = st.fill {
        if cur.fill != Some(c) {
            ctx.set_fill_style_str(&c.css());
            cur.fill = Some(c);
        }
    }
    if let Some(c) = st.stroke {
        let key = (c, st.width.to_bits());
        if cur.stroke != Some(key) {
            ctx.set_stroke_style_str(&c.css());
            ctx.set_line_width(st.width);
            cur.stroke = Some(key);
        }
    }
    let dash = st.dash.map(|(a, b)| (a.to_bits(), b.to_bits()));
    if cur.dash != Some(dash) {
        let arr = js_sys::Array::new();
        if let Some((on, off)) = st.dash {
            arr.push(&JsValue::from_f64(on));
            arr.push(&JsValue::from_f64(off));
        }
        let _ = ctx.set_line_dash(&arr);
        cur.dash = Some(dash);
    }
}

fn finish(ctx: &Ctx, st: &Style) {
    if st.fill.is_some() {
        ctx.fill();
    }
    if st.stroke.is_some() {
        ctx.stroke();
    }
}

/// A grid of colours drawn over `min`–`max`, smoothly interpolated by the browser (an image of one
/// pixel per cell, scaled).
fn raster(ctx: &Ctx, min: Vec2, max: Vec2, (nx, ny): (usize, usize), cells: &[Color]) {
    use wasm_bindgen::JsCast;
    if nx == 0 || ny == 0 || cells.len() < nx * ny {
        return;
    }
    let data: Vec<u8> = cells[..nx * ny]
        .iter()
        .flat_map(|c| [c.0, c.1, c.2, c.3])
        .collect();
    let Ok(img) = web_sys::ImageData::new_with_u8_clamped_array_and_sh(
        wasm_bindgen::Clamped(&data),
        nx as u32,
        ny as u32,
    ) else {
        return;
    };
    let Some(doc) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Some(tmp) = doc
        .create_element("canvas")
        .ok()
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
    else {
        return;
    };
    tmp.set_width(nx as u32);
    tmp.set_height(ny as u32);
    let Some(t) = tmp
        .get_context("2d")
        .ok()
        .flatten()
        .and_then(|c| c.dyn_into::<Ctx>().ok())
    else {
        return;
    };
    let _ = t.put_image_data(&img, 0.0, 0.0);
    ctx.set_image_smoothing_enabled(true);
    let _ = ctx.draw_image_with_html_canvas_element_and_dw_and_dh(
        &tmp,
        min.x,
        min.y,
        max.x - min.x,
        max.y - min.y,
    );
}

/// Draws `scene` with the context's current transform (the caller scales for the device pixel ratio).
pub fn draw(ctx: &Ctx, scene: &Scene) {
    draw_layers(ctx, scene, |_| true);
}

/// Draws the scene's background and the items whose layer passes `keep`.
pub fn draw_layers(ctx: &Ctx, scene: &Scene, keep: impl Fn(crate::scene::Layer) -> bool) {
    draw_with(ctx, scene, keep, None);
}

/// [`draw_layers`], a large swarm's image drawn by `worker` when there is one (`swarm.rs`).
pub fn draw_with(
    ctx: &Ctx,
    scene: &Scene,
    keep: impl Fn(crate::scene::Layer) -> bool,
    worker: Option<&Raster>,
) {
    if let Some(bg) = scene.background {
        ctx.set_fill_style_str(&bg.css());
        ctx.fill_rect(0.0, 0.0, scene.width, scene.height);
    }
    ctx.set_line_cap("round");
    ctx.set_line_join("round");
    let mut cur = Current::default();
    let mut clipped = false;
    let mut buf = Vec::new();
    let items: Vec<_> = scene
        .ordered()
        .into_iter()
        .filter(|i| keep(i.layer))
        .collect();
    let disc_count: usize = items
        .iter()
        .map(|i| match &i.prim {
            Prim::Discs { centers, .. } => centers.len(),
            _ => 0,
        })
        .sum();
    let mut swarm = Image::start(ctx, scene.width, disc_count, worker);
    for item in items {
        if let Some(sw) = swarm.as_mut() {
            // What the image takes it draws; anything else (or the clip's edge) flushes it first.
            let crossing = scene.clip.is_some() && item.layer.clipped() != clipped;
            if !crossing && sw.take(item) {
                continue;
            }
            sw.flush(ctx);
        }
        // Into and out of the clip (layers are in order: one run of clipped layers).
        if let Some([a, b]) = scene.clip {
            if item.layer.clipped() != clipped {
                if clipped {
                    ctx.restore();
                } else {
                    ctx.save();
                    ctx.begin_path();
                    ctx.rect(a.x, a.y, b.x - a.x, b.y - a.y);
                    ctx.clip();
                }
                clipped = !clipped;
                cur = Current::default();
            }
        }
        let st = &item.style;
        apply(ctx, st, &mut cur);
        match &item.prim {
            Prim::Discs { centers, radius } => {
                ctx.begin_path();
                discs(ctx, flat(&mut buf, centers), *radius);
                finish(ctx, st);
            }
            Prim::Circle { center, radius } => {
                ctx.begin_path();
                let _ = ctx.arc(center.x, center.y, *radius, 0.0, std::f64::consts::TAU);
                finish(ctx, st);
            }
            Prim::Path { points, closed } => {
                if points.len() < 2 {
                    continue;
                }
                ctx.begin_path();
                polyline(ctx, flat(&mut buf, points));
                if *closed {
                    ctx.close_path();
                }
                finish(ctx, st);
            }
            Prim::Segments { points } => {
                ctx.begin_path();
                segments(ctx, flat(&mut buf, points));
                if st.stroke.is_some() {
                    ctx.stroke();
                }
            }
            Prim::Raster {
                min,
                max,
                nx,
                ny,
                cells,
            } => raster(ctx, *min, *max, (*nx, *ny), cells),
            Prim::Arrow { from, to } => {
                let (l, r) = arrow_head(*from, *to);
                ctx.begin_path();
                ctx.move_to(from.x, from.y);
                ctx.line_to(to.x, to.y);
                ctx.move_to(l.x, l.y);
                ctx.line_to(to.x, to.y);
                ctx.line_to(r.x, r.y);
                ctx.stroke();
            }
            Prim::Text {
                at,
                text,
                size,
                anchor,
                vertical,
            } => {
                cur.fill = None; // text sets its own font; keep the fill honest after a save/restore
                ctx.set_fill_style_str(&st.fill.map(|c| c.css()).unwrap_or_else(|| "#222".into()));
                ctx.set_font(&format!("{size:.0}px system-ui, sans-serif"));
                ctx.set_text_align(match anchor {
                    Anchor::Start => "start",
                    Anchor::Middle => "center",
                    Anchor::End => "end",
                });
                if *vertical {
                    ctx.save();
                    let _ = ctx.translate(at.x, at.y);
                    let _ = ctx.rotate(-std::f64::consts::FRAC_PI_2);
                    let _ = ctx.fill_text(text, 0.0, 0.0);
                    ctx.restore();
                } else {
                    let _ = ctx.fill_text(text, at.x, at.y);
                }
            }
        }
    }
    if let Some(sw) = swarm {
        sw.finish(ctx);
    }
    if clipped {
        ctx.restore();
    }
    let _ = ctx.set_line_dash(&js_sys::Array::new());
}
