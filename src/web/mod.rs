//! The browser binding (wasm32 only): every `#[wasm_bindgen]` item of the crate lives here.
//!
//! [`Playground`] owns a [`World`] and forwards to the core: it implements nothing of the method
//! itself (the habit of rapier.js). Edits that the core refuses come back as a `JsError` whose message
//! names what is wrong; the running world is unchanged. Per frame nothing is serialised: what the page
//! reads each frame is one packed `f64` buffer ([`Playground::state_ptr`], layout in [`slot`]), read
//! through a fresh `Float64Array` view over the wasm memory. Scenarios and parameters cross as JSON.

mod canvas;

use crate::geometry::Planar;
use crate::geometry::Vec2;
use crate::mission::{Phase, Stepper, World};
use crate::obstacle::Obstacle;
use crate::scenario::{preset, Scenario, Tracker};
use crate::scene::{self, Overlays, Scene, View};
use crate::{apf, Shape};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::CanvasRenderingContext2d;

thread_local! {
    static LAST_PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Installs the panic hook (once): the message is kept for [`last_panic`] so the page can show
/// what broke in place of a frozen picture (the habit of egui's web runner).
fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            let msg = info.to_string();
            LAST_PANIC.with(|p| *p.borrow_mut() = msg);
        }));
    });
}

/// The message of the last panic, or an empty string.
#[wasm_bindgen(js_name = lastPanic)]
pub fn last_panic() -> String {
    LAST_PANIC.with(|p| p.borrow().clone())
}

/// The names of the presets, as a JSON array of `[name, description]`.
#[wasm_bindgen(js_name = presetList)]
pub fn preset_list() -> String {
    serde_json::to_string(crate::scenario::PRESETS).unwrap_or_default()
}

/// The names of the built-in shapes, as a JSON array.
#[wasm_bindgen(js_name = shapeList)]
pub fn shape_list() -> String {
    serde_json::to_string(crate::formation::SHAPE_NAMES).unwrap_or_default()
}

/// The numeric parameter ranges, as JSON `[[name, lo, hi, unit], …]`.
#[wasm_bindgen(js_name = paramRanges)]
pub fn param_ranges() -> String {
    serde_json::to_string(crate::params::RANGES).unwrap_or_default()
}

/// A fresh random seed (the only use of OS entropy, at the web edge).
#[wasm_bindgen(js_name = randomSeed)]
pub fn random_seed() -> f64 {
    let mut b = [0u8; 4];
    if getrandom::fill(&mut b).is_err() {
        return 1.0;
    }
    u32::from_le_bytes(b) as f64
}

/// Offsets in the packed state buffer.
pub mod slot {
    /// Ticks run.
    pub const TICK: usize = 0;
    /// Phase: 0 forming, 1 tracking, 2 transforming, 3 line, 4 restoring, 5 arrived, 6 stalled.
    pub const PHASE: usize = 1;
    /// Outcome: 0 running, 1 arrived, 2 stalled, 3 timeout.
    pub const OUTCOME: usize = 2;
    /// Largest tracking error this tick, m.
    pub const MAX_ERROR: usize = 3;
    /// Mean tracking error, m.
    pub const MEAN_ERROR: usize = 4;
    /// Formation error, m.
    pub const FORMATION_ERROR: usize = 5;
    /// Smallest clearance this tick (capped at Q* + r_auv), m.
    pub const CLEARANCE: usize = 6;
    /// Smallest separation this tick (capped at the spacing), m.
    pub const SEPARATION: usize = 7;
    /// AUV-ticks in collision so far.
    pub const COLLISIONS: usize = 8;
    /// Events recorded so far (fetch new ones with `event(k)`).
    pub const EVENTS: usize = 9;
    /// Leader key point, m.
    pub const LEADER_X: usize = 10;
    /// Leader key point, m.
    pub const LEADER_Y: usize = 11;
    /// Hull distance from the leader key point to the nearest obstacle, m (−1: none near).
    pub const NEAREST_D: usize = 12;
    /// Index of that obstacle (−1: none).
    pub const NEAREST_J: usize = 13;
    /// `Q*`, m.
    pub const Q_STAR: usize = 14;
    /// `U_att` at the leader key point.
    pub const U_ATT: usize = 15;
    /// `Σ U_rep` at the leader key point.
    pub const U_REP: usize = 16;
    /// `F_att` (x, y).
    pub const F_ATT: usize = 17;
    /// `F_rep` (x, y).
    pub const F_REP: usize = 19;
    /// `F` total (x, y).
    pub const F: usize = 21;
    /// The watched AUV's index.
    pub const WATCH: usize = 23;
    /// Its PSO terms: inertia, cognitive, social, repulsion (x, y each).
    pub const TERMS: usize = 24;
    /// Smallest clearance so far, m.
    pub const RUN_CLEARANCE: usize = 32;
    /// Smallest separation so far, m.
    pub const RUN_SEPARATION: usize = 33;
    /// Number of AUVs.
    pub const AGENTS: usize = 34;
    /// Ticks in the current phase.
    pub const PHASE_TICKS: usize = 35;
    /// Length of the buffer.
    pub const LEN: usize = 36;
}

/// What a pointer or the keyboard has selected.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Pick {
    Obstacle(usize),
    Goal,
    Start,
}

/// The playground: a world, its view on a canvas, and the edits a user makes.
#[wasm_bindgen]
pub struct Playground {
    world: World,
    stepper: Stepper,
    /// The scenario a reset returns to (edits of obstacles, goal, start and parameters go here too).
    initial: Scenario,
    width: f64,
    height: f64,
    overlays: Overlays,
    selected: Option<Pick>,
    drag: Option<(Pick, Vec2)>,
    state: Vec<f64>,
    scene: Scene,
    /// The heat map, drawn once into an offscreen canvas and reused until the field changes.
    heat: Option<(HeatKey, web_sys::HtmlCanvasElement)>,
    /// Bumped by every edit that changes the potential field.
    field_version: u64,
    /// Key points placed by clicks for a custom shape (world coordinates), while placing.
    placing: Option<Vec<Vec2>>,
}

/// What the heat map depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
struct HeatKey {
    version: u64,
    goal: Vec2,
    width: f64,
    height: f64,
}

fn js_err(e: crate::Error) -> JsError {
    JsError::new(&e.to_string())
}

fn phase_code(p: Phase) -> f64 {
    match p {
        Phase::Forming => 0.0,
        Phase::Tracking => 1.0,
        Phase::Transforming => 2.0,
        Phase::Line => 3.0,
        Phase::Restoring => 4.0,
        Phase::Arrived => 5.0,
        Phase::Stalled => 6.0,
    }
}

#[wasm_bindgen]
impl Playground {
    /// A playground on a preset (`"paper"` by default in the page).
    #[wasm_bindgen(constructor)]
    pub fn new(preset_name: &str) -> Result<Playground, JsError> {
        install_panic_hook();
        let s = preset(preset_name).map_err(js_err)?;
        let world = World::new(s.clone()).map_err(js_err)?;
        let mut p = Playground {
            world,
            stepper: Stepper::new(),
            initial: s,
            width: 800.0,
            height: 480.0,
            overlays: Overlays::default(),
            selected: None,
            drag: None,
            state: vec![0.0; slot::LEN],
            scene: Scene::default(),
            heat: None,
            field_version: 0,
            placing: None,
        };
        p.update_state();
        Ok(p)
    }

    fn restart(&mut self, s: Scenario) -> Result<(), JsError> {
        let world = World::new(s.clone()).map_err(js_err)?;
        self.world = world;
        self.initial = s;
        self.field_version += 1;
        self.selected = None;
        self.drag = None;
        self.update_state();
        Ok(())
    }

    /// Loads a preset; on error the running scenario stays.
    #[wasm_bindgen(js_name = loadPreset)]
    pub fn load_preset(&mut self, name: &str) -> Result<(), JsError> {
        let s = preset(name).map_err(js_err)?;
        self.restart(s)
    }

    /// Loads a scenario file (the CLI's format); on error the running scenario stays.
    #[wasm_bindgen(js_name = loadJson)]
    pub fn load_json(&mut self, text: &str) -> Result<(), JsError> {
        let s = Scenario::from_json(text).map_err(js_err)?;
        self.restart(s)
    }

    /// The scenario as it is now (with every edit), as a scenario file.
    #[wasm_bindgen(js_name = scenarioJson)]
    pub fn scenario_json(&self) -> String {
        self.initial.to_json()
    }

    /// The scenario as compact JSON (for the URL).
    #[wasm_bindgen(js_name = scenarioCompact)]
    pub fn scenario_compact(&self) -> String {
        serde_json::to_string(&self.initial).unwrap_or_default()
    }

    /// Restarts the run from the start of the current scenario.
    pub fn reset(&mut self) -> Result<(), JsError> {
        self.restart(self.initial.clone())
    }

    /// The seed.
    pub fn seed(&self) -> f64 {
        self.initial.seed as f64
    }

    /// Sets the seed (a whole number from 0 to 2^53) and restarts.
    #[wasm_bindgen(js_name = setSeed)]
    pub fn set_seed(&mut self, seed: f64) -> Result<(), JsError> {
        if !((0.0..=9_007_199_254_740_992.0).contains(&seed) && seed.fract() == 0.0) {
            return Err(JsError::new(&format!(
                "seed: must be a whole number from 0 to 9007199254740992, got {seed}"
            )));
        }
        let mut s = self.initial.clone();
        s.seed = seed as u64;
        self.restart(s)
    }

    /// Sets the formation shape by name and restarts on the same seed.
    #[wasm_bindgen(js_name = setShape)]
    pub fn set_shape(&mut self, name: &str) -> Result<(), JsError> {
        let mut s = self.initial.clone();
        s.shape = Shape::from_name(name).map_err(js_err)?;
        self.restart(s)
    }

    /// Sets custom key point offsets (leader frame, m) as JSON `[[x, y], …]` and restarts.
    #[wasm_bindgen(js_name = setCustomShape)]
    pub fn set_custom_shape(&mut self, json: &str) -> Result<(), JsError> {
        let offsets: Vec<Vec2> =
            serde_json::from_str(json).map_err(|e| JsError::new(&format!("shape.custom: {e}")))?;
        let mut s = self.initial.clone();
        s.shape = Shape::Custom(offsets);
        self.restart(s)
    }

    /// Starts placing key points by clicks: each `pointerDown` then adds one (the first is the
    /// leader's) instead of selecting.
    #[wasm_bindgen(js_name = startPlacing)]
    pub fn start_placing(&mut self) {
        self.placing = Some(Vec::new());
        self.selected = None;
        self.drag = None;
    }

    /// How many key points have been placed (−1 when not placing).
    #[wasm_bindgen(js_name = placedCount)]
    pub fn placed_count(&self) -> i32 {
        self.placing.as_ref().map_or(-1, |p| p.len() as i32)
    }

    /// Ends placing: the placed points become the custom shape, as offsets in the leader's frame at
    /// the start (heading towards the goal), and the run restarts. Refused with fewer than one point
    /// or more AUVs' worth than the shapes allow; placing stops either way.
    #[wasm_bindgen(js_name = finishPlacing)]
    pub fn finish_placing(&mut self) -> Result<(), JsError> {
        let pts = self.placing.take().unwrap_or_default();
        let Some(first) = pts.first().copied() else {
            return Err(JsError::new(
                "shape.custom: place at least one key point (the leader's) first",
            ));
        };
        let heading = self.initial.initial_heading();
        let offsets: Vec<Vec2> = pts
            .iter()
            .map(|p| (*p - first).rotated_by(-heading))
            .collect();
        let mut s = self.initial.clone();
        s.agents = offsets.len();
        s.start.positions = None;
        s.shape = Shape::Custom(offsets);
        s.validate().map_err(js_err)?;
        self.restart(s)
    }

    /// The current shape's name.
    #[wasm_bindgen(js_name = shapeName)]
    pub fn shape_name(&self) -> String {
        self.initial.shape.name().to_string()
    }

    /// Sets the tracker (`pso`, `som`, `som-exclusive`) and restarts on the same seed.
    #[wasm_bindgen(js_name = setTracker)]
    pub fn set_tracker(&mut self, name: &str) -> Result<(), JsError> {
        let mut s = self.initial.clone();
        s.tracker = Tracker::from_name(name).map_err(js_err)?;
        self.restart(s)
    }

    /// The tracker's name.
    #[wasm_bindgen(js_name = trackerName)]
    pub fn tracker_name(&self) -> String {
        self.initial.tracker.name().to_string()
    }

    /// Sets the number of AUVs (1–64 in the page) and restarts with random starts.
    #[wasm_bindgen(js_name = setAgents)]
    pub fn set_agents(&mut self, n: f64) -> Result<(), JsError> {
        let mut s = self.initial.clone();
        if !(n.is_finite() && n.fract() == 0.0 && (1.0..=256.0).contains(&n)) {
            return Err(JsError::new(&format!(
                "agents: must be a whole number in [1, 256], got {n}"
            )));
        }
        s.agents = n as usize;
        s.start.positions = None;
        self.restart(s)
    }

    /// The parameters as JSON.
    #[wasm_bindgen(js_name = paramsJson)]
    pub fn params_json(&self) -> String {
        serde_json::to_string(self.world.params()).unwrap_or_default()
    }

    /// Sets one parameter by its scenario-file name, live. `value` is JSON text (`0.3`, `true`,
    /// `"optimal"`, `null`). On error the running values stay.
    #[wasm_bindgen(js_name = setParam)]
    pub fn set_param(&mut self, name: &str, value: &str) -> Result<(), JsError> {
        let mut v =
            serde_json::to_value(self.world.params()).map_err(|e| JsError::new(&e.to_string()))?;
        if v.get(name).is_none() {
            return Err(JsError::new(&format!("params.{name}: no such parameter")));
        }
        let parsed: serde_json::Value = serde_json::from_str(value)
            .map_err(|_| JsError::new(&format!("params.{name}: {value:?} is not a value")))?;
        v[name] = parsed;
        let p: crate::Params =
            serde_json::from_value(v).map_err(|e| JsError::new(&format!("params.{name}: {e}")))?;
        self.world.set_params(p.clone()).map_err(js_err)?;
        self.initial.params = p;
        self.field_version += 1;
        self.update_state();
        Ok(())
    }

    /// Resets every parameter to the paper's values (the defaults), live.
    #[wasm_bindgen(js_name = paperParams)]
    pub fn paper_params(&mut self) -> Result<(), JsError> {
        let p = preset(&self.initial.name)
            .map(|s| s.params)
            .unwrap_or_default();
        self.world.set_params(p.clone()).map_err(js_err)?;
        self.initial.params = p;
        self.field_version += 1;
        Ok(())
    }

    /// Runs up to `ticks` ticks (fixed ticks: the frame rate never changes a run). Returns how many
    /// ran (fewer once the run has ended).
    pub fn step(&mut self, ticks: u32) -> u32 {
        let mut ran = 0;
        for _ in 0..ticks {
            if self.world.is_done() {
                break;
            }
            self.stepper.step(&mut self.world);
            ran += 1;
        }
        self.update_state();
        ran
    }

    /// Runs to the end (or `max` ticks) and returns the trajectory hash as hex.
    #[wasm_bindgen(js_name = runToEnd)]
    pub fn run_to_end(&mut self, max: u32) -> String {
        self.step(max);
        self.hash_hex()
    }

    /// The trajectory hash so far, as 16 hex digits.
    #[wasm_bindgen(js_name = hashHex)]
    pub fn hash_hex(&self) -> String {
        format!("{:016x}", self.world.hash())
    }

    /// Address of the packed state buffer in wasm memory (layout: [`slot`]; length `stateLen()`).
    #[wasm_bindgen(js_name = statePtr)]
    pub fn state_ptr(&self) -> *const f64 {
        self.state.as_ptr()
    }

    /// Length of the packed state buffer.
    #[wasm_bindgen(js_name = stateLen)]
    pub fn state_len(&self) -> usize {
        self.state.len()
    }

    fn update_state(&mut self) {
        let w = &self.world;
        let p = w.params();
        let s = &mut self.state;
        s[slot::TICK] = w.tick() as f64;
        s[slot::PHASE] = phase_code(w.phase());
        s[slot::OUTCOME] = match w.outcome() {
            crate::Outcome::Running => 0.0,
            crate::Outcome::Arrived => 1.0,
            crate::Outcome::Stalled => 2.0,
            crate::Outcome::Timeout => 3.0,
        };
        s[slot::MAX_ERROR] = w.sample().max_error;
        s[slot::MEAN_ERROR] = w.sample().mean_error;
        s[slot::FORMATION_ERROR] = w.sample().formation_error;
        s[slot::CLEARANCE] = w.sample().min_clearance;
        s[slot::SEPARATION] = w.sample().min_separation;
        s[slot::COLLISIONS] = w.collisions() as f64;
        s[slot::EVENTS] = w.events().len() as f64;
        s[slot::LEADER_X] = w.leader_key().x;
        s[slot::LEADER_Y] = w.leader_key().y;
        let (j, d) = w.nearest().map_or((-1.0, -1.0), |(j, d)| (j as f64, d));
        s[slot::NEAREST_D] = d;
        s[slot::NEAREST_J] = j;
        s[slot::Q_STAR] = p.influence_distance;
        let goal = w.current_goal();
        s[slot::U_ATT] = apf::attractive_potential(w.leader_key(), goal, p);
        s[slot::U_REP] = apf::potential(&w.obstacles(), w.leader_key(), goal, p) - s[slot::U_ATT];
        for (k, v) in [w.field().attraction, w.field().repulsion, w.field().total]
            .iter()
            .enumerate()
        {
            s[slot::F_ATT + 2 * k] = v.x;
            s[slot::F_ATT + 2 * k + 1] = v.y;
        }
        s[slot::WATCH] = w.watch() as f64;
        let t = w.terms();
        for (k, v) in [t.inertia, t.cognitive, t.social, t.repulsion]
            .iter()
            .enumerate()
        {
            s[slot::TERMS + 2 * k] = v.x;
            s[slot::TERMS + 2 * k + 1] = v.y;
        }
        s[slot::RUN_CLEARANCE] = w.min_clearance();
        s[slot::RUN_SEPARATION] = w.min_separation();
        s[slot::AGENTS] = w.agents() as f64;
        s[slot::PHASE_TICKS] = (w.tick() - w.phase_start()) as f64;
    }

    /// Path length per AUV so far, m (for the metrics panel, a few times a second).
    #[wasm_bindgen(js_name = pathLengths)]
    pub fn path_lengths(&self) -> Vec<f64> {
        self.world.path_lengths().clone()
    }

    /// Event `k` as JSON `{"tick", "phase", "change", "why"}` (fetched only when the count grows).
    pub fn event(&self, k: usize) -> String {
        self.world.events().get(k).map_or_else(String::new, |e| {
            serde_json::json!({
                "tick": e.tick,
                "phase": e.phase.name(),
                "change": e.change,
                "why": e.why,
            })
            .to_string()
        })
    }

    /// The current phase's name.
    pub fn phase(&self) -> String {
        self.world.phase().name().to_string()
    }

    /// The step of Algorithm 2 the current phase carries out.
    #[wasm_bindgen(js_name = algorithmStep)]
    pub fn algorithm_step(&self) -> String {
        self.world.phase().algorithm_step().to_string()
    }

    /// Sets the canvas size in CSS pixels.
    pub fn resize(&mut self, width: f64, height: f64) {
        if width.is_finite() && height.is_finite() && width >= 50.0 && height >= 50.0 {
            self.width = width;
            self.height = height;
            self.field_version += 1;
        }
    }

    /// Switches an overlay: `trails`, `formation`, `rings`, `field`, `labels`, `heat`, `forces`, `pso`.
    #[wasm_bindgen(js_name = setOverlay)]
    pub fn set_overlay(&mut self, name: &str, on: bool) -> Result<(), JsError> {
        let o = &mut self.overlays;
        match name {
            "trails" => o.trails = on,
            "formation" => o.formation = on,
            "rings" => o.rings = on,
            "field" => o.field_direction = on,
            "labels" => o.labels = on,
            "heat" => o.heat_map = on,
            "forces" => o.forces = on,
            "pso" => o.pso_terms = on,
            _ => return Err(JsError::new(&format!("unknown overlay {name:?}"))),
        }
        Ok(())
    }

    fn view(&self) -> View {
        View::fit(self.world.bounds(), self.width, self.height, 12.0)
    }

    /// Draws the world on a 2D context whose transform already maps CSS pixels (the page scales it
    /// for the device pixel ratio).
    pub fn draw(&mut self, ctx: &CanvasRenderingContext2d) {
        use crate::scene::Layer;
        let view = self.view();
        let mut scene = std::mem::take(&mut self.scene);
        scene.items.clear();
        scene.width = self.width;
        scene.height = self.height;
        scene.background = Some(crate::scene::Color::rgb(255, 255, 255));
        let heat = self.overlays.heat_map;
        let ov = Overlays {
            heat_map: false,
            ..self.overlays
        };
        scene::draw_world(&mut scene, &view, &self.world, ov);
        if let Some(pick) = self.selected {
            self.push_selection(&mut scene, &view, pick);
        }
        if let Some(pts) = &self.placing {
            use crate::scene::{palette, Anchor, Prim, Style};
            for (k, p) in pts.iter().enumerate() {
                scene.push(
                    Layer::Labels,
                    Prim::Circle {
                        center: view.px(*p),
                        radius: 5.0,
                    },
                    Style::fill(palette::KEY).with_stroke(palette::INK, 1.0),
                );
                scene.text(
                    view.px(*p) + Vec2::new(7.0, -6.0),
                    format!("{}", k + 1),
                    11.0,
                    Anchor::Start,
                );
            }
        }
        canvas::draw_layers(ctx, &scene, |l| l == Layer::Background);
        if heat {
            if let Some(img) = self.heat_image(&view) {
                let _ = ctx.draw_image_with_html_canvas_element_and_dw_and_dh(
                    &img,
                    0.0,
                    0.0,
                    self.width,
                    self.height,
                );
            }
        }
        scene.background = None;
        canvas::draw_layers(ctx, &scene, |l| l != Layer::Background);
        self.scene = scene;
    }

    /// The heat map as an offscreen canvas, redrawn only when the field has changed.
    fn heat_image(&mut self, view: &View) -> Option<web_sys::HtmlCanvasElement> {
        let key = HeatKey {
            version: self.field_version,
            goal: self.world.current_goal(),
            width: self.width,
            height: self.height,
        };
        if let Some((k, img)) = &self.heat {
            if *k == key {
                return Some(img.clone());
            }
        }
        let doc = web_sys::window()?.document()?;
        let img: web_sys::HtmlCanvasElement = doc.create_element("canvas").ok()?.dyn_into().ok()?;
        img.set_width(self.width.ceil() as u32);
        img.set_height(self.height.ceil() as u32);
        let ctx: CanvasRenderingContext2d = img.get_context("2d").ok()??.dyn_into().ok()?;
        let mut s = Scene::new(self.width, self.height);
        s.background = None;
        scene::push_heat_map(&mut s, view, &self.world);
        canvas::draw(&ctx, &s);
        self.heat = Some((key, img.clone()));
        Some(img)
    }

    fn push_selection(&self, scene: &mut Scene, view: &View, pick: Pick) {
        use crate::scene::{palette, Layer, Prim, Style};
        let at = self.pick_point(pick);
        scene.push(
            Layer::Labels,
            Prim::Circle {
                center: view.px(at),
                radius: 10.0,
            },
            Style::stroke(palette::INK, 2.0).dashed(3.0, 3.0),
        );
        if let Pick::Obstacle(j) = pick {
            if let Some(o) = self.world.scenario.obstacles.get(j) {
                scene::push_obstacle(scene, view, o, true);
            }
        }
    }

    /// Draws the live tracking-error plot (the paper's Figs. 4 and 5) on a context of `width × height`
    /// CSS pixels.
    #[wasm_bindgen(js_name = drawPlot)]
    pub fn draw_plot(&self, ctx: &CanvasRenderingContext2d, width: f64, height: f64) {
        let s = crate::figures::error_plot(&self.world, "Tracking error per AUV", width, height);
        canvas::draw(ctx, &s);
    }

    fn pick_point(&self, pick: Pick) -> Vec2 {
        match pick {
            Pick::Obstacle(j) => self
                .world
                .scenario
                .obstacles
                .get(j)
                .map_or(Vec2::ZERO, |o| o.center()),
            Pick::Goal => self.world.goal(),
            Pick::Start => self.initial.start.leader,
        }
    }

    fn hit(&self, at: Vec2) -> Option<Pick> {
        let tol = 10.0 / self.view().scale;
        if at.distance(self.world.goal()) <= tol {
            return Some(Pick::Goal);
        }
        for (j, o) in self.world.obstacles().iter().enumerate().rev() {
            if o.distance(at) <= tol * 0.5 {
                return Some(Pick::Obstacle(j));
            }
        }
        if at.distance(self.initial.start.leader) <= tol {
            return Some(Pick::Start);
        }
        None
    }

    /// Pointer pressed at CSS pixel `(x, y)`: selects and starts dragging what is under it. Returns
    /// what was picked (`"obstacle 1 (rectangle)"`, `"goal"`, `"start"`) or an empty string.
    #[wasm_bindgen(js_name = pointerDown)]
    pub fn pointer_down(&mut self, x: f64, y: f64) -> String {
        let at = self.view().world(Vec2::new(x, y));
        if let Some(pts) = &mut self.placing {
            if pts.len() < crate::formation::MAX_SHAPE_POINTS {
                pts.push(at);
            }
            return format!("key point {} placed", pts.len());
        }
        self.selected = self.hit(at);
        self.drag = self.selected.map(|p| (p, at));
        self.describe()
    }

    /// Pointer moved to `(x, y)`: moves what is dragged. A refused move (an obstacle onto an AUV, the
    /// goal into an obstacle) throws with the reason; the object stays where it was.
    #[wasm_bindgen(js_name = pointerMove)]
    pub fn pointer_move(&mut self, x: f64, y: f64) -> Result<(), JsError> {
        let at = self.view().world(Vec2::new(x, y));
        if let Some((pick, from)) = self.drag {
            let delta = at - from;
            self.move_pick(pick, delta)?;
            self.drag = Some((pick, at));
        } else {
            // Hover: watch the AUV under the pointer for the learn panel.
            let tol = 12.0 / self.view().scale;
            if let Some((i, _)) = self
                .world
                .positions
                .iter()
                .enumerate()
                .map(|(i, p)| (i, p.distance(at)))
                .filter(|(_, d)| *d <= tol)
                .min_by(|a, b| a.1.total_cmp(&b.1))
            {
                self.world.watch() = i;
            }
        }
        Ok(())
    }

    /// Pointer released.
    #[wasm_bindgen(js_name = pointerUp)]
    pub fn pointer_up(&mut self) {
        self.drag = None;
    }

    fn move_pick(&mut self, pick: Pick, delta: Vec2) -> Result<(), JsError> {
        match pick {
            Pick::Obstacle(j) => {
                let o = self.world.scenario.obstacles[j].translated(delta);
                self.set_obstacle(j, o)
            }
            Pick::Goal => {
                let g = self.world.goal() + delta;
                self.world.set_goal(g).map_err(js_err)?;
                self.initial.goal = g;
                Ok(())
            }
            Pick::Start => {
                let mut s = self.initial.clone();
                s.start.leader += delta;
                s.start.area_center += delta;
                if let Some(ps) = &mut s.start.positions {
                    ps.iter_mut().for_each(|p| *p += delta);
                }
                s.validate().map_err(js_err)?;
                let sel = self.selected;
                self.restart(s)?;
                self.selected = sel;
                Ok(())
            }
        }
    }

    fn set_obstacle(&mut self, j: usize, o: Obstacle) -> Result<(), JsError> {
        self.world.set_obstacle(j, o.clone()).map_err(js_err)?;
        self.initial.obstacles[j] = o;
        self.field_version += 1;
        Ok(())
    }

    /// What is selected, in words (empty when nothing is).
    pub fn describe(&self) -> String {
        match self.selected {
            Some(Pick::Obstacle(j)) => self
                .world
                .scenario
                .obstacles
                .get(j)
                .map_or_else(String::new, |o| format!("obstacle {j} ({})", o.kind())),
            Some(Pick::Goal) => "goal".into(),
            Some(Pick::Start) => "start".into(),
            None => String::new(),
        }
    }

    /// Selects the next object (Tab): obstacles in order, then the goal, then the start.
    #[wasm_bindgen(js_name = selectNext)]
    pub fn select_next(&mut self) -> String {
        let m = self.world.obstacles().len();
        let order: Vec<Pick> = (0..m)
            .map(Pick::Obstacle)
            .chain([Pick::Goal, Pick::Start])
            .collect();
        let k = self
            .selected
            .and_then(|p| order.iter().position(|q| *q == p))
            .map_or(0, |k| (k + 1) % order.len());
        self.selected = Some(order[k]);
        self.describe()
    }

    /// A keyboard edit of the selection: `ArrowLeft/Right/Up/Down` move it by 0.5 m (with `big`, 5 m),
    /// `+`/`-` scale an obstacle by 10 %, `r`/`R` rotate it by ±10°, `Delete` removes it.
    pub fn key(&mut self, key: &str, big: bool) -> Result<(), JsError> {
        let Some(pick) = self.selected else {
            return Ok(());
        };
        let d = if big { 5.0 } else { 0.5 };
        let delta = match key {
            "ArrowLeft" => Some(Vec2::new(-d, 0.0)),
            "ArrowRight" => Some(Vec2::new(d, 0.0)),
            "ArrowUp" => Some(Vec2::new(0.0, d)),
            "ArrowDown" => Some(Vec2::new(0.0, -d)),
            _ => None,
        };
        if let Some(delta) = delta {
            return self.move_pick(pick, delta);
        }
        let Pick::Obstacle(j) = pick else {
            return Ok(());
        };
        let o = &self.world.scenario.obstacles[j];
        match key {
            "+" | "=" => self.set_obstacle(j, o.scaled(1.1)),
            "-" | "_" => self.set_obstacle(j, o.scaled(1.0 / 1.1)),
            "r" => self.set_obstacle(j, o.rotated(10f64.to_radians())),
            "R" => self.set_obstacle(j, o.rotated(-10f64.to_radians())),
            "Delete" | "Backspace" => {
                self.world.remove_obstacle(j).map_err(js_err)?;
                self.initial.obstacles.remove(j);
                self.field_version += 1;
                self.selected = None;
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// Adds an obstacle of a kind (`circle`, `ellipse`, `rectangle`, `polygon`) at the view's centre
    /// (or where it fits) and selects it.
    #[wasm_bindgen(js_name = addObstacle)]
    pub fn add_obstacle(&mut self, kind: &str) -> Result<String, JsError> {
        let b = self.world.bounds();
        let c = (b.min + b.max) * 0.5 + Vec2::new(0.0, (b.max.y - b.min.y) * 0.3);
        let o = match kind {
            "circle" => Obstacle::Circle {
                center: c,
                radius: 3.0,
            },
            "ellipse" => Obstacle::Ellipse {
                center: c,
                semi_axes: Vec2::new(5.0, 2.5),
                angle: 0.3,
            },
            "rectangle" => Obstacle::Rectangle {
                center: c,
                size: Vec2::new(6.0, 4.0),
                angle: 0.0,
            },
            "polygon" => Obstacle::Polygon {
                vertices: vec![
                    c + Vec2::new(-4.0, -3.0),
                    c + Vec2::new(4.0, -3.0),
                    c + Vec2::new(4.0, 3.0),
                    c + Vec2::new(0.0, 0.5),
                    c + Vec2::new(-4.0, 3.0),
                ],
            },
            _ => {
                return Err(JsError::new(&format!(
                    "unknown obstacle kind {kind:?}; expected circle, ellipse, rectangle or polygon"
                )))
            }
        };
        let j = self.world.add_obstacle(o.clone()).map_err(js_err)?;
        self.initial.obstacles.push(o);
        self.field_version += 1;
        self.selected = Some(Pick::Obstacle(j));
        Ok(self.describe())
    }

    /// The centre of obstacle `j` in CSS pixels, as `[x, y]` (for tests and the page's hints).
    #[wasm_bindgen(js_name = obstacleCenterPx)]
    pub fn obstacle_center_px(&self, j: usize) -> Vec<f64> {
        self.world
            .scenario
            .obstacles
            .get(j)
            .map_or_else(Vec::new, |o| {
                let p = self.view().px(o.center());
                vec![p.x, p.y]
            })
    }

    /// The centre of obstacle `j` in metres, as `[x, y]`.
    #[wasm_bindgen(js_name = obstacleCenter)]
    pub fn obstacle_center(&self, j: usize) -> Vec<f64> {
        self.world
            .scenario
            .obstacles
            .get(j)
            .map_or_else(Vec::new, |o| vec![o.center().x, o.center().y])
    }

    /// The world rectangle in CSS pixels, as `[x0, y0, x1, y1]`.
    #[wasm_bindgen(js_name = worldRectPx)]
    pub fn world_rect_px(&self) -> Vec<f64> {
        let v = self.view();
        let b = self.world.bounds();
        let (a, c) = (
            v.px(Vec2::new(b.min.x, b.max.y)),
            v.px(Vec2::new(b.max.x, b.min.y)),
        );
        vec![a.x, a.y, c.x, c.y]
    }

    /// The view as an SVG document.
    #[wasm_bindgen(js_name = exportSvg)]
    pub fn export_svg(&self) -> String {
        crate::svg::to_svg(&scene::world_scene(
            &self.world,
            self.width,
            self.height,
            self.overlays,
        ))
    }

    /// The run's metrics history as CSV (one row per kept sample).
    #[wasm_bindgen(js_name = metricsCsv)]
    pub fn metrics_csv(&self) -> String {
        crate::report::history_csv(&self.world)
    }
}
