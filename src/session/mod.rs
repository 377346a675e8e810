//! A playground session: everything the page does to a run, in pure Rust, tested natively.
//!
//! A [`Session`] owns the running [`World`] and its [`Stepper`], the scenario a reset returns to,
//! the canvas size (so pointer input can be hit-tested in pixels), the overlays, the selection and
//! the version of the field caches. Every edit the page offers is a method here that returns the
//! field-naming [`Error`] when refused, and then leaves the run bit-identical: the browser binding
//! (`src/web/`) only forwards to it, draws its scene and hands the page its packed state.
//!
//! Two funnels keep the session's parts in step: `Session::restart` (a new world from a scenario:
//! preset, import, seed, shape, tracker, N, start) and `Session::edit` (a change to the running
//! world: obstacles, goal, parameters), which writes the change back into the scenario a reset
//! returns to and bumps the field version.

mod camera;
mod compare;
mod handles;
mod moving;
mod pointer;
mod record;
mod state;
mod timeline;

pub use camera::{Camera, ZOOM_RANGE};
pub use compare::Variant;
pub use handles::Handle;
pub use record::{Logged, Recording, MAX_LOGGED};
pub use timeline::{Timeline, MAX_SNAPSHOTS};

pub use pointer::Pick;
pub use state::{layout, slot, LAYOUT};

use crate::error::Error;
use crate::formation::{Shape, MAX_CUSTOM_OFFSETS};
use crate::geometry::{Planar, Vec2};
use crate::mission::{Edit, Stepper, World};
use crate::obstacle::MAX_POLYGON_VERTICES;
use crate::scenario::{preset, Scenario, Tracker, MAX_AGENTS, MAX_OBSTACLES, MAX_OPTIMAL_AGENTS};
use crate::scene::{self, Overlays, Scene, View};
use crate::trace::TraceLog;

/// Margin around the world in the view, CSS pixels.
const VIEW_MARGIN: f64 = 12.0;

/// The limits of the core (`{"agents": …, "obstacles": …, …}`): the page allows what the core
/// allows and says the limit.
pub fn limits() -> serde_json::Value {
    serde_json::json!({
        "agents": MAX_AGENTS,
        "optimal_agents": MAX_OPTIMAL_AGENTS,
        "obstacles": MAX_OBSTACLES,
        "polygon_vertices": MAX_POLYGON_VERTICES,
        "shape_points": MAX_CUSTOM_OFFSETS,
        "file_bytes": crate::scenario::MAX_FILE_BYTES,
    })
}

/// One playground run and the user's view of it.
#[derive(Clone, Debug)]
pub struct Session {
    world: World,
    stepper: Stepper,
    /// The scenario a reset returns to (edits of obstacles, goal, start and parameters go here too).
    initial: Scenario,
    width: f64,
    height: f64,
    overlays: Overlays,
    selected: Option<Pick>,
    drag: Option<(Pick, Vec2)>,
    /// Panning by a drag on open water: the last pointer pixel.
    panning: Option<Vec2>,
    /// Where the camera looks (`None`: the world fitted).
    camera: Option<Camera>,
    /// Key points placed by clicks for a custom shape (world coordinates), while placing.
    placing: Option<Vec<Vec2>>,
    /// Bumped by every change to what the potential field depends on (a cache key).
    field_version: u64,
    /// Failed AUVs when the caches were last drawn.
    wrecks: usize,
    state: Vec<f64>,
    /// The run's trajectory so far, for the trajectory export (bounded memory).
    trace: TraceLog,
    /// Snapshots to take the run back to any tick it reached (`timeline.rs`).
    timeline: Timeline,
    /// The scenario the run started from and every edit with its tick (`record.rs`).
    record: record::Record,
    /// The obstacles' Q* rings, computed once per field version (drawing is `&self`).
    rings: std::cell::RefCell<scene::RingCache>,
}

impl Session {
    /// A session on a scenario (validated), in an 800 × 480 px view.
    pub fn new(s: Scenario) -> Result<Session, Error> {
        let world = World::new(s.clone())?;
        let mut session = Session {
            trace: TraceLog::starting(&world),
            timeline: Timeline::starting(&world),
            record: record::Record::starting(&s),
            rings: Default::default(),
            world,
            stepper: Stepper::new(),
            initial: s,
            width: 800.0,
            height: 480.0,
            overlays: Overlays::default(),
            selected: None,
            drag: None,
            panning: None,
            camera: None,
            placing: None,
            field_version: 0,
            wrecks: 0,
            state: vec![0.0; slot::LEN],
        };
        session.pack();
        Ok(session)
    }

    /// A session on a preset.
    pub fn from_preset(name: &str) -> Result<Session, Error> {
        Session::new(preset(name)?)
    }

    /// The running world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The scenario a reset returns to, with every edit.
    pub fn scenario(&self) -> &Scenario {
        &self.initial
    }

    /// The overlays in force.
    pub fn overlays(&self) -> Overlays {
        self.overlays
    }

    /// The live error plot's title.
    const PLOT_TITLE: &str = "Tracking error per AUV";

    /// What the heat map and other field caches depend on: it changes with every edit of the
    /// obstacles, goal, parameters or view.
    pub fn field_version(&self) -> u64 {
        self.field_version
    }

    /// A new world from `s`; refused with nothing changed when `s` is invalid. The selection and
    /// any placing end.
    pub(super) fn restart(&mut self, s: Scenario) -> Result<(), Error> {
        self.world = World::new(s.clone())?;
        self.trace = TraceLog::starting(&self.world);
        self.timeline = Timeline::starting(&self.world);
        self.record_restart(&s);
        self.initial = s;
        self.wrecks = 0;
        self.field_version += 1;
        self.selected = None;
        self.drag = None;
        self.pack();
        Ok(())
    }

    /// A new world from the scenario as `f` changes it (a copy: refused, nothing changes).
    pub(super) fn restart_with(
        &mut self,
        f: impl FnOnce(&mut Scenario) -> Result<(), Error>,
    ) -> Result<(), Error> {
        let mut s = self.initial.clone();
        f(&mut s)?;
        self.restart(s)
    }

    /// A change to the running world; on success it is recorded at this tick and written back
    /// into the scenario a reset returns to. Returns the obstacle an [`Edit::Add`] put in.
    fn edit(&mut self, e: Edit) -> Result<Option<usize>, Error> {
        let out = self.world.apply(&e)?;
        self.record_edit(e);
        self.timeline.edited(&self.world);
        self.trace.truncate_after(self.world.tick());
        self.fold_edits();
        self.pack();
        Ok(out)
    }

    /// Writes what edits change (obstacles, goal, parameters, the moving world) back into the
    /// scenario a reset returns to.
    fn fold_edits(&mut self) {
        let now = self.world.scenario();
        self.initial.obstacles = now.obstacles;
        self.initial.goal = now.goal;
        self.initial.params = now.params;
        self.initial.version = now.version;
        self.initial.current = now.current;
        self.initial.motions = now.motions;
        self.initial.failures = now.failures;
        self.field_version += 1;
    }

    /// Loads a preset; on error the running scenario stays.
    pub fn load_preset(&mut self, name: &str) -> Result<(), Error> {
        self.restart(preset(name)?)
    }

    /// The scenario (with every edit) as a pretty scenario file.
    pub fn scenario_json(&self) -> String {
        self.initial.to_json()
    }

    /// The scenario as compact JSON (for the URL).
    pub fn scenario_compact(&self) -> String {
        serde_json::to_string(&self.initial).unwrap_or_default()
    }

    /// Restarts the run from the start of the scenario.
    pub fn reset(&mut self) -> Result<(), Error> {
        self.restart(self.initial.clone())
    }

    /// Sets the seed from text (a whole number from 0 to 2^64 − 1) and restarts.
    pub fn set_seed(&mut self, text: &str) -> Result<(), Error> {
        let t = text.trim();
        let seed = t.parse::<u64>().map_err(|_| {
            Error::field(
                "seed",
                format!("must be a whole number from 0 to {}, got {t:?}", u64::MAX),
            )
        })?;
        self.restart_with(|s| {
            s.seed = seed;
            Ok(())
        })
    }

    /// Sets the formation shape by name and restarts on the same seed.
    pub fn set_shape(&mut self, name: &str) -> Result<(), Error> {
        self.restart_with(|s| {
            s.shape = Shape::from_name(name)?;
            s.grow_for_formation();
            Ok(())
        })
    }

    /// Sets custom key point offsets (leader frame, m) from JSON `[[x, y], …]` and restarts.
    pub fn set_custom_shape(&mut self, json: &str) -> Result<(), Error> {
        let offsets: Vec<Vec2> = serde_json::from_str(json)
            .map_err(|e| Error::field("shape.custom", format!("{e}; expected [[x, y], …]")))?;
        self.restart_with(|s| {
            s.shape = Shape::Custom(offsets);
            s.grow_for_formation();
            Ok(())
        })
    }

    /// Sets the tracker (`pso`, `som`, `som-exclusive`) and restarts on the same seed.
    pub fn set_tracker(&mut self, name: &str) -> Result<(), Error> {
        self.restart_with(|s| {
            s.tracker = Tracker::from_name(name)?;
            Ok(())
        })
    }

    /// Sets the number of AUVs from text (1 to the core's limit) and restarts with random starts (the
    /// start box grown to hold them, [`Scenario::set_agents`]).
    pub fn set_agents(&mut self, text: &str) -> Result<(), Error> {
        let t = text.trim();
        let n = t
            .parse::<usize>()
            .ok()
            .filter(|n| (1..=MAX_AGENTS).contains(n))
            .ok_or_else(|| {
                Error::field(
                    "agents",
                    format!("must be a whole number from 1 to {MAX_AGENTS}, got {t:?}"),
                )
            })?;
        self.restart_with(|s| {
            s.set_agents(n);
            Ok(())
        })
    }

    /// Sets one parameter by name from text, live (see [`crate::Params::set`]). On error the
    /// running values stay.
    pub fn set_param(&mut self, name: &str, text: &str) -> Result<(), Error> {
        self.edit(Edit::Param {
            name: name.into(),
            value: text.into(),
        })?;
        Ok(())
    }

    /// Resets every parameter to the preset's values (the paper's, for the paper's presets), live.
    pub fn paper_params(&mut self) -> Result<(), Error> {
        let p = preset(&self.initial.name)
            .map(|s| s.params)
            .unwrap_or_default();
        self.edit(Edit::Params {
            params: Box::new(p),
        })?;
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
            self.trace.record(&self.world);
            self.timeline.ticked(&self.world);
            self.make_due_edits();
            ran += 1;
        }
        // Moving obstacles and new wrecks change what the field caches drew.
        let moving = self.world.obstacles().iter().any(|o| o.mover().is_some());
        if ran > 0 && (moving || self.following() || self.world.failed().len() != self.wrecks) {
            self.wrecks = self.world.failed().len();
            self.field_version += 1;
        }
        self.pack();
        ran
    }

    /// Every AUV's trajectory so far as CSV (`tick,auv,x_m,y_m,phase,error_m`, the format of
    /// `shoal run --trace`): every tick of a short run, evenly thinned in a long one.
    pub fn trajectory_csv(&self) -> String {
        self.trace.csv()
    }

    /// The trajectory hash so far, as 16 hex digits.
    pub fn hash_hex(&self) -> String {
        format!("{:016x}", self.world.hash())
    }

    /// Event `k` as JSON `{"tick", "phase", "change", "why", "reason"}` (empty when there is none).
    pub fn event_json(&self, k: usize) -> String {
        self.world.events().get(k).map_or_else(String::new, |e| {
            serde_json::json!({
                "tick": e.tick,
                "phase": e.phase.name(),
                "change": e.change,
                "why": e.why(),
                "reason": e.reason.to_json(),
            })
            .to_string()
        })
    }

    /// Sets the canvas size in CSS pixels (ignored below 50 × 50 or when not finite).
    pub fn resize(&mut self, width: f64, height: f64) {
        if width.is_finite() && height.is_finite() && width >= 50.0 && height >= 50.0 {
            self.width = width;
            self.height = height;
            self.field_version += 1;
        }
    }

    /// The canvas size in CSS pixels.
    pub fn size(&self) -> (f64, f64) {
        (self.width, self.height)
    }

    /// Switches an overlay by name (`trails`, `formation`, `rings`, `field`, `labels`, `heat`,
    /// `forces`, `pso`).
    pub fn set_overlay(&mut self, name: &str, on: bool) -> Result<(), Error> {
        self.overlays.set(name, on)
    }

    /// World metres ↔ canvas pixels.
    pub fn view(&self) -> View {
        self.camera_view(View::fit(
            self.world.bounds(),
            self.width,
            self.height,
            VIEW_MARGIN,
        ))
    }

    /// The view as a scene, every overlay but the heat map (which the canvas caches apart; see
    /// [`Session::field_version`]), with the selection and the key points being placed.
    pub fn scene_into(&self, scene: &mut Scene) {
        use crate::scene::{palette, Anchor, Color, Layer, Prim, Style};
        let view = self.view();
        scene.items.clear();
        scene.width = self.width;
        scene.height = self.height;
        scene.background = Some(Color::rgb(255, 255, 255));
        let ov = Overlays {
            heat_map: false,
            ..self.overlays
        };
        let mut rings = self.rings.borrow_mut();
        // A bounded share of outlining a frame: one ring of a 256-vertex polygon, or hundreds of
        // simple ones (docs/PERFORMANCE.md, "The drawing").
        let rings = rings.get(&self.world, self.field_version, Some(500_000));
        scene::draw_world(scene, &view, &self.world, ov, rings);
        if let Some(pick) = self.selected {
            scene.push(
                Layer::Labels,
                Prim::Circle {
                    center: view.px(self.pick_point(pick)),
                    radius: 10.0,
                },
                Style::stroke(palette::INK, 2.0).dashed(3.0, 3.0),
            );
            if let Pick::Obstacle(j) = pick {
                if let Some(o) = self.world.obstacle(j) {
                    scene::push_obstacle(scene, &view, o, true);
                }
                self.push_handles(scene, j);
            }
        }
        for (k, p) in self.placing.iter().flatten().enumerate() {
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

    /// The heat map alone, as a scene of the canvas's size.
    pub fn heat_scene(&self) -> Scene {
        let mut s = Scene::new(self.width, self.height);
        s.background = None;
        let (a, b) = self.world_rect_px();
        s.clip = Some([a, b]);
        scene::push_heat_map(&mut s, &self.view(), &self.world);
        s
    }

    /// The live tracking-error plot (the paper's Figs. 4 and 5) as a scene of `width × height`.
    pub fn plot_scene(&self, width: f64, height: f64) -> Scene {
        crate::figures::error_plot(&self.world, Self::PLOT_TITLE, width, height)
    }

    /// Where the error plot of that size puts its plotting area and legend.
    pub fn plot_frame(&self, width: f64, height: f64) -> crate::plot::Frame {
        let series = crate::figures::error_series(&self.world);
        let labels: Vec<&str> = series.iter().map(|s| s.label.as_str()).collect();
        let spec = crate::figures::error_spec(&self.world, Self::PLOT_TITLE, width, height);
        crate::plot::frame(&spec, &labels)
    }

    /// The view as an SVG document (every overlay in force).
    pub fn export_svg(&self) -> String {
        crate::svg::to_svg(&scene::world_scene(
            &self.world,
            self.width,
            self.height,
            self.overlays,
        ))
    }

    /// The run's metrics history as CSV (one row per kept sample).
    pub fn metrics_csv(&self) -> String {
        crate::report::history_csv(&self.world)
    }

    /// The centre of obstacle `j` in canvas pixels (`None`: no such obstacle).
    pub fn obstacle_center_px(&self, j: usize) -> Option<Vec2> {
        self.world.obstacle(j).map(|o| self.view().px(o.center()))
    }

    /// The world rectangle in canvas pixels: top-left and bottom-right corners.
    pub fn world_rect_px(&self) -> (Vec2, Vec2) {
        let v = self.view();
        let b = self.world.bounds();
        (
            v.px(Vec2::new(b.min.x, b.max.y)),
            v.px(Vec2::new(b.max.x, b.min.y)),
        )
    }

    /// Key points placed for a custom shape so far (`None` when not placing).
    pub fn placed(&self) -> Option<&[Vec2]> {
        self.placing.as_deref()
    }

    /// Ends placing: the placed points become the custom shape, as offsets in the leader's frame at
    /// the start (heading towards the goal), and the run restarts. Refused when no point was placed;
    /// placing stops either way.
    pub fn finish_placing(&mut self) -> Result<(), Error> {
        let pts = self.placing.take().unwrap_or_default();
        let Some(first) = pts.first().copied() else {
            return Err(Error::field(
                "shape.custom",
                "place at least one key point (the leader's) first",
            ));
        };
        let heading = self.initial.initial_heading();
        let offsets: Vec<Vec2> = pts
            .iter()
            .map(|p| (*p - first).rotated_by(-heading))
            .collect();
        self.restart_with(|s| {
            s.agents = offsets.len();
            s.start.positions = None;
            s.shape = Shape::Custom(offsets);
            s.grow_for_formation();
            Ok(())
        })
    }
}
