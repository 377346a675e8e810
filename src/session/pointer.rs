//! Pointer and keyboard editing: what is under a pointer, dragging it, the keyboard's moves,
//! resizes, rotations and deletions of the selection, adding obstacles, placing key points. Pointer
//! positions are canvas pixels (CSS); the tolerances are in pixels, so hitting feels the same at any
//! scale.

use super::handles::Handle;
use super::Session;
use crate::error::Error;
use crate::formation::MAX_CUSTOM_OFFSETS;
use crate::geometry::Vec2;
use crate::mission::Edit;
use crate::obstacle::Obstacle;

/// What a pointer or the keyboard has selected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// Obstacle `j`.
    Obstacle(usize),
    /// The goal.
    Goal,
    /// The start (the leader's start and the start box with it).
    Start,
    /// AUV `i` (to fail it; it is not dragged).
    Auv(usize),
    /// A handle of obstacle `j`, while dragged (the selection stays the obstacle).
    Handle(usize, Handle),
}

/// Pick radius around the goal and the start, px; obstacles are hit within half of it.
const HIT_PX: f64 = 10.0;
/// Hover radius around an AUV (to watch its PSO terms), px.
const HOVER_PX: f64 = 12.0;
/// The keyboard's move, m (with Shift: [`BIG_MOVE_M`]).
const MOVE_M: f64 = 0.5;
const BIG_MOVE_M: f64 = 5.0;
/// The keyboard's resize factor and rotation.
const SCALE: f64 = 1.1;
const TURN_DEG: f64 = 10.0;

impl Session {
    /// What lies under world point `at` within the pick tolerance: the goal first; a working AUV
    /// whose hull the point is on; the obstacles from the top (last drawn) down, failed AUVs' wrecks
    /// aside (they stay where they stopped); then the start or a working AUV, the nearer.
    pub fn hit(&self, at: Vec2) -> Option<Pick> {
        let tol = HIT_PX / self.view().scale;
        if at.distance(self.world.goal()) <= tol {
            return Some(Pick::Goal);
        }
        let auv = self
            .auv_under(at)
            .filter(|&i| !self.world.has_failed(i))
            .map(|i| (i, self.world.positions()[i].distance(at)));
        let start = at.distance(self.initial.start.leader);
        let hull = self.world.params().auv_radius.max(0.3 * tol);
        if let Some((i, d)) = auv.filter(|a| a.1 <= hull) {
            // The leader sits on the start while the shape forms: the nearer of the two.
            return Some(if start <= tol && start < d {
                Pick::Start
            } else {
                Pick::Auv(i)
            });
        }
        for (j, o) in self.world.obstacles().iter().enumerate().rev() {
            if o.wreck().is_none() && o.body().distance(at) <= tol * 0.5 {
                return Some(Pick::Obstacle(j));
            }
        }
        // An AUV or the start, whichever is nearer (the AUVs start about the start).
        match auv {
            Some((i, d)) if d < start => Some(Pick::Auv(i)),
            _ if start <= tol => Some(Pick::Start),
            Some((i, _)) => Some(Pick::Auv(i)),
            None => None,
        }
    }

    /// The AUV nearest world point `at` within the hover tolerance.
    fn auv_under(&self, at: Vec2) -> Option<usize> {
        let tol = HOVER_PX / self.view().scale;
        self.world
            .positions()
            .iter()
            .enumerate()
            .map(|(i, p)| (i, p.distance(at)))
            .filter(|(_, d)| *d <= tol)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// The selection.
    pub fn selected(&self) -> Option<Pick> {
        self.selected
    }

    /// Where a pick is, m.
    pub(super) fn pick_point(&self, pick: Pick) -> Vec2 {
        match pick {
            Pick::Obstacle(j) | Pick::Handle(j, _) => {
                self.world.obstacle(j).map_or(Vec2::ZERO, |o| o.center())
            }
            Pick::Goal => self.world.goal(),
            Pick::Start => self.initial.start.leader,
            Pick::Auv(i) => self.world.positions().get(i).copied().unwrap_or(Vec2::ZERO),
        }
    }

    /// Pointer pressed at canvas pixel `px`: while placing, adds a key point; otherwise selects and
    /// starts dragging what is under it. Returns what happened in words (`"obstacle 1 (rectangle)"`,
    /// `"goal"`, `"start"`, `"key point 3 placed"`), or an empty string.
    pub fn pointer_down(&mut self, px: Vec2) -> String {
        let at = self.view().world(px);
        if let Some(pts) = &mut self.placing {
            if pts.len() < MAX_CUSTOM_OFFSETS {
                pts.push(at);
            }
            return format!("key point {} placed", pts.len());
        }
        // A handle of the selected obstacle first: the selection stays, the handle is dragged.
        if let Some(h) = self.handle_under(at) {
            self.drag = Some((h, at));
            self.panning = None;
            return self.describe();
        }
        self.selected = self.hit(at);
        if let Some(Pick::Auv(i)) = self.selected {
            self.world.set_watch(i);
        }
        self.drag = self
            .selected
            .filter(|p| !matches!(p, Pick::Auv(_)))
            .map(|p| (p, at));
        // A drag on open water pans the view.
        self.panning = self.selected.is_none().then_some(px);
        self.describe()
    }

    /// Pointer moved to canvas pixel `px`: moves what is dragged, or (not dragging) watches the AUV
    /// under it. A refused move (an obstacle onto an AUV, the goal into an obstacle) returns the
    /// reason; the object stays where it was and the drag goes on from there.
    pub fn pointer_move(&mut self, px: Vec2) -> Result<(), Error> {
        if let Some(from) = self.panning {
            self.pan(px.x - from.x, px.y - from.y);
            self.panning = Some(px);
            return Ok(());
        }
        let at = self.view().world(px);
        if let Some((pick, from)) = self.drag {
            match pick {
                Pick::Handle(j, h) => self.drag_handle(j, h, from, at)?,
                _ => self.move_pick(pick, at - from)?,
            }
            self.drag = Some((pick, at));
            return Ok(());
        }
        if let Some(i) = self.auv_under(at) {
            self.world.set_watch(i);
        }
        Ok(())
    }

    /// Pointer released: the drag ends.
    pub fn pointer_up(&mut self) {
        self.drag = None;
        self.panning = None;
    }

    fn move_pick(&mut self, pick: Pick, delta: Vec2) -> Result<(), Error> {
        match pick {
            Pick::Obstacle(j) => {
                let o = self.obstacle(j)?.translated(delta);
                self.edit(Edit::Obstacle {
                    index: j,
                    obstacle: o,
                })
                .map(drop)
            }
            Pick::Goal => {
                let g = self.world.goal() + delta;
                self.edit(Edit::Goal { goal: g }).map(drop)
            }
            Pick::Start => {
                let sel = self.selected;
                self.restart_with(|s| {
                    s.start.leader += delta;
                    s.start.area_center += delta;
                    if let Some(ps) = &mut s.start.positions {
                        ps.iter_mut().for_each(|p| *p += delta);
                    }
                    Ok(())
                })?;
                self.selected = sel;
                Ok(())
            }
            // (A handle is dragged from a point: see `pointer_move`.)
            Pick::Handle(..) | Pick::Auv(_) => Ok(()),
        }
    }

    fn obstacle(&self, j: usize) -> Result<&Obstacle, Error> {
        self.world
            .obstacle(j)
            .ok_or_else(|| Error::field("obstacle", format!("no obstacle {j}")))
    }

    /// What is selected, in words (empty when nothing is).
    pub fn describe(&self) -> String {
        match self.selected {
            Some(Pick::Obstacle(j)) => self
                .world
                .obstacle(j)
                .map_or_else(String::new, |o| format!("obstacle {j} ({})", o.kind())),
            Some(Pick::Goal) => "goal".into(),
            Some(Pick::Handle(j, h)) => format!("obstacle {j}'s {} handle", h.name()),
            Some(Pick::Start) => "start".into(),
            Some(Pick::Auv(i)) => {
                let role = if self.world.leader() == i {
                    ", the leader"
                } else {
                    ""
                };
                format!("AUV {i}{role} (F fails it)")
            }
            None => String::new(),
        }
    }

    /// Selects the next object (Tab): obstacles in order, then the goal, then the start, then round.
    pub fn select_next(&mut self) -> String {
        let m = self.world.obstacles().len();
        let k = match self.selected {
            None => 0,
            Some(Pick::Obstacle(j)) => j + 1,
            Some(Pick::Goal) => m + 1,
            Some(Pick::Start) | Some(Pick::Auv(_)) | Some(Pick::Handle(..)) => 0,
        };
        self.selected = Some(match k {
            k if k < m => Pick::Obstacle(k),
            k if k == m => Pick::Goal,
            _ => Pick::Start,
        });
        self.describe()
    }

    /// A keyboard edit of the selection: `ArrowLeft/Right/Up/Down` move it by 0.5 m (with `big`,
    /// 5 m); on an obstacle `+`/`-` scale it by 10 %, `r`/`R` rotate it by ±10°, `Delete` removes it.
    /// Other keys, or no selection, change nothing.
    pub fn key(&mut self, key: &str, big: bool) -> Result<(), Error> {
        let Some(pick) = self.selected else {
            return Ok(());
        };
        let d = if big { BIG_MOVE_M } else { MOVE_M };
        let delta = match key {
            "ArrowLeft" => Some(Vec2::new(-d, 0.0)),
            "ArrowRight" => Some(Vec2::new(d, 0.0)),
            "ArrowUp" => Some(Vec2::new(0.0, d)),
            "ArrowDown" => Some(Vec2::new(0.0, -d)),
            _ => None,
        };
        if let Pick::Auv(_) = pick {
            if key == "f" || key == "F" {
                self.fail_selected()?;
            }
            return Ok(());
        }
        if let Some(delta) = delta {
            return self.move_pick(pick, delta);
        }
        let Pick::Obstacle(j) = pick else {
            return Ok(());
        };
        let o = self.obstacle(j)?;
        let turn = TURN_DEG.to_radians();
        let changed = match key {
            "+" | "=" => o.scaled(SCALE),
            "-" | "_" => o.scaled(1.0 / SCALE),
            "r" => o.rotated(turn),
            "R" => o.rotated(-turn),
            "Delete" | "Backspace" => {
                self.edit(Edit::Remove { index: j })?;
                self.selected = None;
                return Ok(());
            }
            _ => return Ok(()),
        };
        self.edit(Edit::Obstacle {
            index: j,
            obstacle: changed,
        })
        .map(drop)
    }

    /// Adds an example obstacle of a kind (`circle`, `ellipse`, `rectangle`, `polygon`) above the
    /// middle of the world and selects it. Returns the selection in words.
    pub fn add_obstacle(&mut self, kind: &str) -> Result<String, Error> {
        let b = self.world.bounds();
        let c = (b.min + b.max) * 0.5 + Vec2::new(0.0, (b.max.y - b.min.y) * 0.3);
        let o = Obstacle::example(kind, c)?;
        let j = self.edit(Edit::Add { obstacle: o })?.unwrap_or(0);
        self.selected = Some(Pick::Obstacle(j));
        Ok(self.describe())
    }

    /// Starts placing key points by clicks: each [`Session::pointer_down`] then adds one (the first
    /// is the leader's) instead of selecting.
    pub fn start_placing(&mut self) {
        self.placing = Some(Vec::new());
        self.selected = None;
        self.drag = None;
    }
}
