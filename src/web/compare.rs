//! Compare's bindings (`session/compare.rs`): side B made from side A, following A's edits, both
//! sides in words, and the plot of both runs' errors.

use super::{canvas, js, Playground};
use crate::scene::Scene;
use wasm_bindgen::prelude::*;
use web_sys::CanvasRenderingContext2d;

#[wasm_bindgen]
impl Playground {
    /// Compare mode's side B: this run's scenario with one thing changed (`kind` `tracker`,
    /// `param` or `guidance`; `value` a tracker's name, `name=value`, or unused), at tick 0. Throws
    /// the refusal naming `compare.value` or `compare.kind`.
    #[wasm_bindgen(js_name = compareSide)]
    pub fn compare_side(&self, kind: &str, value: &str) -> Result<Playground, JsError> {
        let v = crate::session::Variant::parse(kind, value).map_err(js)?;
        Ok(Playground {
            s: self.s.compare_side(&v).map_err(js)?,
            scene: Scene::default(),
            heat: None,
            variant: Some(v),
            // Side B draws its swarm here: the worker draws side A's.
            raster: None,
        })
    }

    /// As side B: makes side A's new edits and takes its view. Returns why B could not follow one
    /// (empty when it could, or when this is no side B).
    pub fn follow(&mut self, a: &Playground) -> String {
        match &self.variant {
            Some(v) => self
                .s
                .follow(&a.s, v)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default(),
            None => String::new(),
        }
    }

    /// As side B: both sides in words, `[A, B]`, in the terms of the variant (`pso`, `som`; `w =
    /// 0.5`, `w = 0.9`).
    #[wasm_bindgen(js_name = compareLabels)]
    pub fn compare_labels(&self, a: &Playground) -> Vec<String> {
        self.variant.as_ref().map_or_else(Vec::new, |v| {
            vec![v.describe_a(a.s.scenario()), v.describe(a.s.scenario())]
        })
    }

    /// Draws Compare's plot (this run as A, `b` as B) on a context of `width × height` CSS pixels.
    #[wasm_bindgen(js_name = drawComparePlot)]
    pub fn draw_compare_plot(
        &self,
        b: &Playground,
        ctx: &CanvasRenderingContext2d,
        width: f64,
        height: f64,
    ) {
        let scene =
            crate::figures::compare_plot((self.s.world(), "A"), (b.s.world(), "B"), width, height);
        canvas::draw(ctx, &scene);
    }
}
