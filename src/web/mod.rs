//! The browser binding (wasm32 only): every `#[wasm_bindgen]` item of the crate lives here.
//!
//! [`Playground`] is a newtype over the core's [`Session`] and forwards to it: it implements nothing
//! of the method or of the editing itself (the habit of rapier.js). What it adds is the web's own:
//! the Canvas 2D backend (`canvas.rs`), the heat map cached in an offscreen canvas, the address of
//! the packed state buffer (read through a fresh `Float64Array` view each frame; layout from
//! [`state_layout`]), `JsError`s carrying the core's field-naming messages, and a panic hook whose
//! message the page shows. Scenarios cross as JSON text (the CLI's file format, parsed with
//! `float_roundtrip`); the tables the page reads at start cross as JS values by serde-wasm-bindgen.

mod bench;
mod canvas;
mod compare;
mod swarm;
mod trials;

use crate::scene::Scene;
use crate::session::{self, Session};
use crate::Vec2;
use std::cell::RefCell;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

thread_local! {
    static LAST_PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

#[wasm_bindgen]
extern "C" {
    /// The JS `Error` type, for its `stack` (a panic's message keeps where it happened).
    type JsStack;
    #[wasm_bindgen(constructor, js_class = "Error")]
    fn new() -> JsStack;
    #[wasm_bindgen(method, getter, structural)]
    fn stack(this: &JsStack) -> String;
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn console_error(msg: &str);
}

/// Installs the panic hook (once): the message, with the JS stack where it happened, is kept for
/// [`last_panic`] so the page can show what broke in place of a frozen picture (the habit of egui's
/// web runner) and written to the console; then the previous hook runs as it would have.
fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let msg = format!("{info}\n\nStack:\n{}", JsStack::new().stack());
            console_error(&msg);
            LAST_PANIC.with(|p| *p.borrow_mut() = msg);
            previous(info);
        }));
    });
}

/// The message of the last panic, or an empty string.
#[wasm_bindgen(js_name = lastPanic)]
pub fn last_panic() -> String {
    LAST_PANIC.with(|p| p.borrow().clone())
}

/// A core table as a plain JS value (objects, not `Map`s), by serde-wasm-bindgen: for the tables the
/// page reads once at start, never per frame.
fn to_js<T: serde::Serialize + ?Sized>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

/// The presets, as an array of `[name, description]`.
#[wasm_bindgen(js_name = presetList)]
pub fn preset_list() -> Result<JsValue, JsError> {
    to_js(crate::scenario::PRESETS)
}

/// The names of the built-in shapes.
#[wasm_bindgen(js_name = shapeList)]
pub fn shape_list() -> Result<JsValue, JsError> {
    to_js(crate::formation::SHAPE_NAMES)
}

/// Every parameter with its symbol, words, formula, unit, allowed values (also in words, as the
/// refusals say them) and slider (the page builds its controls from it).
#[wasm_bindgen(js_name = paramTable)]
pub fn param_table() -> Result<JsValue, JsError> {
    #[derive(serde::Serialize)]
    struct Row {
        #[serde(flatten)]
        info: &'static crate::params::Info,
        allowed: String,
    }
    let rows: Vec<Row> = crate::params::TABLE
        .iter()
        .map(|info| Row {
            info,
            allowed: info.kind.allowed(),
        })
        .collect();
    to_js(&rows)
}

/// What a scenario file or link would cost the page before it opens (`budget.rs`): `{cost: {tick_ms,
/// setup_ms, agents, obstacles, vertices}, fits, bearable, reduced, budget_ms, block_ms}`, `reduced`
/// the most AUVs that fit. Throws the scenario's refusal when it is not one.
#[wasm_bindgen(js_name = scenarioCost)]
pub fn scenario_cost(json: &str) -> Result<JsValue, JsError> {
    use crate::budget::Cost;
    let s = crate::session::Recording::from_json(json)
        .map_err(js)?
        .scenario;
    let cost = Cost::of(&s);
    to_js(&serde_json::json!({
        "cost": cost,
        "fits": cost.fits(),
        "bearable": cost.bearable(),
        "reduced": Cost::agents_that_fit(&s),
        "budget_ms": crate::budget::TICK_BUDGET_MS,
        "block_ms": crate::budget::BLOCK_MS,
    }))
}

/// The scenario JSON with `agents` AUVs instead (explicit starts cut to as many): the reduced form a
/// budget prompt offers. Throws the scenario's refusal when it is not one.
#[wasm_bindgen(js_name = withAgents)]
pub fn with_agents(json: &str, agents: usize) -> Result<String, JsError> {
    // (A recording's edits may name AUVs the reduced form lacks: it opens without them.)
    let mut s = crate::session::Recording::from_json(json)
        .map_err(js)?
        .scenario;
    s.agents = agents;
    if let Some(ps) = &mut s.start.positions {
        ps.truncate(agents);
    }
    s.validate().map_err(js)?;
    Ok(s.to_json())
}

/// The packed state's layout, and the phase and outcome names (read once at start).
#[wasm_bindgen(js_name = stateLayout)]
pub fn state_layout() -> Result<JsValue, JsError> {
    to_js(&session::layout())
}

/// The core's limits (AUVs, obstacles, polygon vertices, shape points).
#[wasm_bindgen]
pub fn limits() -> Result<JsValue, JsError> {
    to_js(&session::limits())
}

/// A fresh random seed (the only use of OS entropy, at the web edge), as decimal text.
#[wasm_bindgen(js_name = randomSeed)]
pub fn random_seed() -> String {
    let mut b = [0u8; 4];
    if getrandom::fill(&mut b).is_err() {
        return "1".into();
    }
    u32::from_le_bytes(b).to_string()
}

fn js(e: crate::Error) -> JsError {
    JsError::new(&e.to_string())
}

/// The playground: a session, its view on a canvas, and the canvas's caches.
#[wasm_bindgen]
pub struct Playground {
    s: Session,
    scene: Scene,
    /// The heat map, drawn once into an offscreen canvas and reused until the field changes, and
    /// its legend (drawn over everything).
    heat: Option<(HeatKey, HtmlCanvasElement, Scene)>,
    /// As a Compare mode's side B: what it changes.
    variant: Option<crate::session::Variant>,
    /// The page's rasteriser in a Web Worker, for a large swarm's image (`swarm.rs`).
    raster: Option<swarm::Raster>,
}

/// What the heat map depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
struct HeatKey {
    version: u64,
    goal: Vec2,
}

#[wasm_bindgen]
impl Playground {
    /// A playground on a preset (`"paper"` by default in the page).
    #[wasm_bindgen(constructor)]
    pub fn new(preset_name: &str) -> Result<Playground, JsError> {
        install_panic_hook();
        Ok(Playground {
            s: Session::from_preset(preset_name).map_err(js)?,
            scene: Scene::default(),
            heat: None,
            variant: None,
            raster: None,
        })
    }

    /// Draws a large swarm's image through `raster` (`www/raster.js`), or here again (`null`).
    #[wasm_bindgen(js_name = setRaster)]
    pub fn set_raster(&mut self, raster: Option<swarm::Raster>) {
        self.raster = raster;
    }

    /// Loads a preset; on error the running scenario stays.
    #[wasm_bindgen(js_name = loadPreset)]
    pub fn load_preset(&mut self, name: &str) -> Result<(), JsError> {
        self.s.load_preset(name).map_err(js)
    }

    /// Loads a scenario file (the CLI's format); on error the running scenario stays.
    #[wasm_bindgen(js_name = loadJson)]
    pub fn load_json(&mut self, text: &str) -> Result<(), JsError> {
        self.s.load_json(text).map_err(js)
    }

    /// The scenario as it is now (with every edit), as a scenario file.
    #[wasm_bindgen(js_name = scenarioJson)]
    pub fn scenario_json(&self) -> String {
        self.s.scenario_json()
    }

    /// What a link carries: the recording (scenario at tick 0 and every edit) or the scenario.
    #[wasm_bindgen(js_name = linkJson)]
    pub fn link_json(&self) -> String {
        self.s.link_json()
    }

    /// Why a recorded edit (a link's) could not be made again at its tick; empty when none.
    #[wasm_bindgen(js_name = replayRefused)]
    pub fn replay_refused(&self) -> String {
        self.s.replay_refused().unwrap_or_default().to_string()
    }

    /// Edits recorded in this run.
    #[wasm_bindgen(js_name = recordedEdits)]
    pub fn recorded_edits(&self) -> usize {
        self.s.recorded_edits()
    }

    /// The scenario as it is now (with every edit), as compact JSON.
    #[wasm_bindgen(js_name = scenarioCompact)]
    pub fn scenario_compact(&self) -> String {
        self.s.scenario_compact()
    }

    /// Restarts the run from the start of the current scenario.
    pub fn reset(&mut self) -> Result<(), JsError> {
        self.s.reset().map_err(js)
    }

    /// The seed, as decimal text (exact for every u64).
    pub fn seed(&self) -> String {
        self.s.scenario().seed.to_string()
    }

    /// Sets the seed from decimal text and restarts.
    #[wasm_bindgen(js_name = setSeed)]
    pub fn set_seed(&mut self, text: &str) -> Result<(), JsError> {
        self.s.set_seed(text).map_err(js)
    }

    /// Sets the formation shape by name and restarts on the same seed.
    #[wasm_bindgen(js_name = setShape)]
    pub fn set_shape(&mut self, name: &str) -> Result<(), JsError> {
        self.s.set_shape(name).map_err(js)
    }

    /// Sets custom key point offsets (leader frame, m) as JSON `[[x, y], …]` and restarts.
    #[wasm_bindgen(js_name = setCustomShape)]
    pub fn set_custom_shape(&mut self, json: &str) -> Result<(), JsError> {
        self.s.set_custom_shape(json).map_err(js)
    }

    /// Starts placing key points by clicks.
    #[wasm_bindgen(js_name = startPlacing)]
    pub fn start_placing(&mut self) {
        self.s.start_placing();
    }

    /// How many key points have been placed (−1 when not placing).
    #[wasm_bindgen(js_name = placedCount)]
    pub fn placed_count(&self) -> i32 {
        self.s.placed().map_or(-1, |p| p.len() as i32)
    }

    /// Ends placing: the placed points become the custom shape and the run restarts.
    #[wasm_bindgen(js_name = finishPlacing)]
    pub fn finish_placing(&mut self) -> Result<(), JsError> {
        self.s.finish_placing().map_err(js)
    }

    /// The current shape's name.
    #[wasm_bindgen(js_name = shapeName)]
    pub fn shape_name(&self) -> String {
        self.s.scenario().shape.name().to_string()
    }

    /// The running scenario's shape for its N, as the formation is laid out (the leader's frame,
    /// +x ahead): `[x0, y0, x1, y1, …]`, m. The page's shape preview draws it.
    #[wasm_bindgen(js_name = shapePreview)]
    pub fn shape_preview(&self) -> Vec<f64> {
        let s = self.s.scenario();
        let mut o = Vec::new();
        s.shape.offsets_into(s.agents, s.pitch(), &mut o);
        o.iter().flat_map(|p| [p.x, p.y]).collect()
    }

    /// Sets the tracker (`pso`, `som`, `som-exclusive`) and restarts on the same seed.
    #[wasm_bindgen(js_name = setTracker)]
    pub fn set_tracker(&mut self, name: &str) -> Result<(), JsError> {
        self.s.set_tracker(name).map_err(js)
    }

    /// The tracker's name.
    #[wasm_bindgen(js_name = trackerName)]
    pub fn tracker_name(&self) -> String {
        self.s.scenario().tracker.name().to_string()
    }

    /// Sets the number of AUVs from text and restarts with random starts.
    #[wasm_bindgen(js_name = setAgents)]
    pub fn set_agents(&mut self, text: &str) -> Result<(), JsError> {
        self.s.set_agents(text).map_err(js)
    }

    /// The parameters as JSON.
    #[wasm_bindgen(js_name = paramsJson)]
    pub fn params_json(&self) -> String {
        serde_json::to_string(self.s.world().params()).unwrap_or_default()
    }

    /// Sets one parameter by its scenario-file name from text, live. On error the running values
    /// stay.
    #[wasm_bindgen(js_name = setParam)]
    pub fn set_param(&mut self, name: &str, text: &str) -> Result<(), JsError> {
        self.s.set_param(name, text).map_err(js)
    }

    /// Resets every parameter to the preset's values, live.
    #[wasm_bindgen(js_name = paperParams)]
    pub fn paper_params(&mut self) -> Result<(), JsError> {
        self.s.paper_params().map_err(js)
    }

    /// Runs up to `ticks` ticks; returns how many ran (fewer once the run has ended).
    pub fn step(&mut self, ticks: u32) -> u32 {
        self.s.step(ticks)
    }

    /// Runs to the end (or `max` ticks) and returns the trajectory hash as hex.
    #[wasm_bindgen(js_name = runToEnd)]
    pub fn run_to_end(&mut self, max: u32) -> String {
        self.s.step(max);
        self.s.hash_hex()
    }

    /// The trajectory hash so far, as 16 hex digits.
    #[wasm_bindgen(js_name = hashHex)]
    pub fn hash_hex(&self) -> String {
        self.s.hash_hex()
    }

    /// Address of the packed state buffer in wasm memory (layout: `stateLayout()`).
    #[wasm_bindgen(js_name = statePtr)]
    pub fn state_ptr(&self) -> *const f64 {
        self.s.state().as_ptr()
    }

    /// Length of the packed state buffer.
    #[wasm_bindgen(js_name = stateLen)]
    pub fn state_len(&self) -> usize {
        self.s.state().len()
    }

    /// Path length per AUV so far, m.
    #[wasm_bindgen(js_name = pathLengths)]
    pub fn path_lengths(&self) -> Vec<f64> {
        self.s.world().path_lengths().to_vec()
    }

    /// Event `k` as JSON `{"tick", "phase", "change", "why", "reason"}`.
    pub fn event(&self, k: usize) -> String {
        self.s.event_json(k)
    }

    /// The current phase's name.
    pub fn phase(&self) -> String {
        self.s.world().phase().name().to_string()
    }

    /// The step of Algorithm 2 the current phase carries out.
    #[wasm_bindgen(js_name = algorithmStep)]
    pub fn algorithm_step(&self) -> String {
        self.s.world().phase().algorithm_step().to_string()
    }

    /// Sets the canvas size in CSS pixels.
    pub fn resize(&mut self, width: f64, height: f64) {
        self.s.resize(width, height);
    }

    /// Switches an overlay by name.
    #[wasm_bindgen(js_name = setOverlay)]
    pub fn set_overlay(&mut self, name: &str, on: bool) -> Result<(), JsError> {
        self.s.set_overlay(name, on).map_err(js)
    }

    /// Draws the view on a 2D context whose transform already maps CSS pixels.
    pub fn draw(&mut self, ctx: &CanvasRenderingContext2d) {
        use crate::scene::Layer;
        let mut scene = std::mem::take(&mut self.scene);
        self.s.scene_into(&mut scene);
        canvas::draw_layers(ctx, &scene, |l| l == Layer::Background);
        let heat = self.s.overlays().heat_map;
        if heat {
            if let Some(img) = self.heat_image() {
                let (w, h) = self.s.size();
                let _ = ctx.draw_image_with_html_canvas_element_and_dw_and_dh(&img, 0.0, 0.0, w, h);
            }
        }
        scene.background = None;
        let raster = self.raster.as_ref();
        canvas::draw_with(ctx, &scene, |l| l != Layer::Background, raster);
        if let Some((_, _, legend)) = self.heat.as_ref().filter(|_| heat) {
            canvas::draw(ctx, legend);
        }
        self.scene = scene;
    }

    /// The heat map as an offscreen canvas, redrawn only when the field has changed.
    fn heat_image(&mut self) -> Option<HtmlCanvasElement> {
        let key = HeatKey {
            version: self.s.field_version(),
            goal: self.s.world().current_goal(),
        };
        if let Some((k, img, _)) = &self.heat {
            if *k == key {
                return Some(img.clone());
            }
        }
        let (w, h) = self.s.size();
        let doc = web_sys::window()?.document()?;
        let img: HtmlCanvasElement = doc.create_element("canvas").ok()?.dyn_into().ok()?;
        img.set_width(w.ceil() as u32);
        img.set_height(h.ceil() as u32);
        let ctx: CanvasRenderingContext2d = img.get_context("2d").ok()??.dyn_into().ok()?;
        let mut heat = self.s.heat_scene();
        canvas::draw_layers(&ctx, &heat, |l| l != crate::scene::Layer::Labels);
        heat.items
            .retain(|i| i.layer == crate::scene::Layer::Labels);
        heat.background = None;
        self.heat = Some((key, img.clone(), heat));
        Some(img)
    }

    /// Draws the live tracking-error plot on a context of `width × height` CSS pixels.
    #[wasm_bindgen(js_name = drawPlot)]
    pub fn draw_plot(&self, ctx: &CanvasRenderingContext2d, width: f64, height: f64) {
        canvas::draw(ctx, &self.s.plot_scene(width, height));
    }

    /// The paper's Figs. 1–5 for `seed`, as `[[file name, caption, SVG], …]` (the CLI's files).
    pub fn figures(&self, seed: f64) -> Result<JsValue, JsError> {
        let seed = if seed.is_finite() && seed >= 0.0 {
            seed as u64
        } else {
            1
        };
        let all = crate::figures::all(seed).map_err(js)?;
        let out: Vec<(&str, &str, String)> = all
            .into_iter()
            .zip(crate::figures::CAPTIONS)
            .map(|((name, svg), caption)| (name, caption, svg))
            .collect();
        serde_wasm_bindgen::to_value(&out).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Zooms by `factor` about canvas pixel `(x, y)` (1 to 64 times the fitted world).
    #[wasm_bindgen(js_name = zoomAt)]
    pub fn zoom_at(&mut self, x: f64, y: f64, factor: f64) {
        self.s.zoom_at(Vec2::new(x, y), factor);
    }

    /// Moves the view by `(dx, dy)` pixels.
    pub fn pan(&mut self, dx: f64, dy: f64) {
        self.s.pan(dx, dy);
    }

    /// Follows the formation, or stops.
    #[wasm_bindgen(js_name = setFollow)]
    pub fn set_follow(&mut self, on: bool) {
        self.s.set_follow(on);
    }

    /// Whether the view follows the formation.
    pub fn following(&self) -> bool {
        self.s.following()
    }

    /// Shows the whole world again.
    #[wasm_bindgen(js_name = fitWorld)]
    pub fn fit_world(&mut self) {
        self.s.fit_world();
    }

    /// Pixels per metre in the view now.
    #[wasm_bindgen(js_name = viewScale)]
    pub fn view_scale(&self) -> f64 {
        self.s.view().scale
    }

    /// Takes the run to tick `t` (within `timelineSpan`); it goes on from there.
    pub fn scrub(&mut self, t: f64) {
        if t.is_finite() && t >= 0.0 {
            self.s.scrub(t as u64);
        }
    }

    /// The ticks the timeline reaches, `[earliest, furthest]`.
    #[wasm_bindgen(js_name = timelineSpan)]
    pub fn timeline_span(&self) -> Vec<f64> {
        let (a, b) = self.s.timeline_span();
        vec![a as f64, b as f64]
    }

    /// The error plot's plotting area at that size, `[left, top, width, height]` in CSS pixels, and
    /// the number of legend entries after them.
    #[wasm_bindgen(js_name = plotArea)]
    pub fn plot_area(&self, width: f64, height: f64) -> Vec<f64> {
        let f = self.s.plot_frame(width, height);
        vec![f.left, f.top, f.width, f.height, f.legend.len() as f64]
    }

    /// Pointer pressed at CSS pixel `(x, y)`; returns what was picked or placed, in words.
    #[wasm_bindgen(js_name = pointerDown)]
    pub fn pointer_down(&mut self, x: f64, y: f64) -> String {
        self.s.pointer_down(Vec2::new(x, y))
    }

    /// Pointer moved to `(x, y)`; a refused move throws with the reason.
    #[wasm_bindgen(js_name = pointerMove)]
    pub fn pointer_move(&mut self, x: f64, y: f64) -> Result<(), JsError> {
        self.s.pointer_move(Vec2::new(x, y)).map_err(js)
    }

    /// The cursor for a pointer at `(x, y)` px (`nwse-resize`, `alias`, `crosshair`, `move`, …).
    #[wasm_bindgen(js_name = cursorAt)]
    pub fn cursor_at(&self, x: f64, y: f64) -> String {
        self.s.cursor_at(Vec2::new(x, y)).to_string()
    }

    /// The selected obstacle's handles in canvas pixels: `[{"handle", "x", "y"}]`.
    #[wasm_bindgen(js_name = handlesJson)]
    pub fn handles_json(&self) -> String {
        self.s.handles_json()
    }

    /// Pointer released.
    #[wasm_bindgen(js_name = pointerUp)]
    pub fn pointer_up(&mut self) {
        self.s.pointer_up();
    }

    /// What is selected, in words (empty when nothing is).
    pub fn describe(&self) -> String {
        self.s.describe()
    }

    /// Selects the next object (Tab).
    #[wasm_bindgen(js_name = selectNext)]
    pub fn select_next(&mut self) -> String {
        self.s.select_next()
    }

    /// A keyboard edit of the selection (arrows, `+`/`-`, `r`/`R`, `Delete`).
    pub fn key(&mut self, key: &str, big: bool) -> Result<(), JsError> {
        self.s.key(key, big).map_err(js)
    }

    /// Sets the current (`none`, `uniform`, `tidal`, `shear`, `eddies`) at `speed` m/tick towards
    /// `direction_deg`, live. On error the running current stays.
    #[wasm_bindgen(js_name = setCurrent)]
    pub fn set_current(
        &mut self,
        kind: &str,
        speed: f64,
        direction_deg: f64,
    ) -> Result<(), JsError> {
        self.s.set_current(kind, speed, direction_deg).map_err(js)
    }

    /// The current as `{"kind", "speed", "direction_deg"}`.
    #[wasm_bindgen(js_name = currentJson)]
    pub fn current_json(&self) -> String {
        self.s.current_json()
    }

    /// Sets the selected obstacle moving (`none`, `linear`, `patrol`, `orbit`, `random-walk`) at
    /// `speed` m/tick, live.
    #[wasm_bindgen(js_name = setMotion)]
    pub fn set_motion(&mut self, kind: &str, speed: f64) -> Result<(), JsError> {
        self.s.set_motion(kind, speed).map_err(js)
    }

    /// The selected obstacle's motion kind (`none` if it stands still).
    #[wasm_bindgen(js_name = motionKind)]
    pub fn motion_kind(&self) -> String {
        self.s.motion_kind().to_string()
    }

    /// Fails the selected AUV now; returns what happened in words.
    #[wasm_bindgen(js_name = failSelected)]
    pub fn fail_selected(&mut self) -> Result<String, JsError> {
        self.s.fail_selected().map_err(js)
    }

    /// The AUV that leads now.
    pub fn leader(&self) -> usize {
        self.s.world().leader()
    }

    /// Adds an obstacle of a kind and selects it; returns the selection in words.
    #[wasm_bindgen(js_name = addObstacle)]
    pub fn add_obstacle(&mut self, kind: &str) -> Result<String, JsError> {
        self.s.add_obstacle(kind).map_err(js)
    }

    /// The centre of obstacle `j` in CSS pixels, as `[x, y]` (empty: no such obstacle).
    #[wasm_bindgen(js_name = obstacleCenterPx)]
    pub fn obstacle_center_px(&self, j: usize) -> Vec<f64> {
        self.s
            .obstacle_center_px(j)
            .map_or_else(Vec::new, |p| vec![p.x, p.y])
    }

    /// The centre of obstacle `j` in metres, as `[x, y]`.
    #[wasm_bindgen(js_name = obstacleCenter)]
    pub fn obstacle_center(&self, j: usize) -> Vec<f64> {
        self.s
            .world()
            .obstacle(j)
            .map_or_else(Vec::new, |o| vec![o.center().x, o.center().y])
    }

    /// The world rectangle in CSS pixels, as `[x0, y0, x1, y1]`.
    #[wasm_bindgen(js_name = worldRectPx)]
    pub fn world_rect_px(&self) -> Vec<f64> {
        let (a, c) = self.s.world_rect_px();
        vec![a.x, a.y, c.x, c.y]
    }

    /// The view as an SVG document.
    #[wasm_bindgen(js_name = exportSvg)]
    pub fn export_svg(&self) -> String {
        self.s.export_svg()
    }

    /// Every AUV's trajectory so far as CSV (the format of `shoal run --trace`).
    #[wasm_bindgen(js_name = trajectoryCsv)]
    pub fn trajectory_csv(&self) -> String {
        self.s.trajectory_csv()
    }

    /// The run's metrics history as CSV.
    #[wasm_bindgen(js_name = metricsCsv)]
    pub fn metrics_csv(&self) -> String {
        self.s.metrics_csv()
    }
}
