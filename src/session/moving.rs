//! The moving world's edits in the playground: the current (kind, strength, direction), the
//! selected obstacle's motion, and failing the selected AUV (the page's "Fail this AUV").

use super::pointer::Pick;
use super::Session;
use crate::current::Current;
use crate::error::{check_range, Error};
use crate::geometry::Vec2;
use crate::mission::Edit;
use crate::motion::Path;

impl Session {
    /// Sets the current: `kind` one of [`Current::KINDS`] or `none`, `speed` in m/tick (its main
    /// flow, or the eddy's fastest water), `direction_deg` the flow's heading (an eddy sits at the
    /// middle of the world). Live, from the next tick. Refused, with the running current kept, when
    /// out of range.
    pub fn set_current(&mut self, kind: &str, speed: f64, direction_deg: f64) -> Result<(), Error> {
        if kind == "none" {
            return self.edit(Edit::Current { current: None }).map(drop);
        }
        check_range(
            "current.speed",
            speed,
            0.0,
            crate::current::MAX_SPEED,
            "m/tick",
        )?;
        check_range("current.direction", direction_deg, -360.0, 360.0, "°")?;
        let b = self.world.bounds();
        let mid = (b.min + b.max) * 0.5;
        let dir = direction_deg.to_radians();
        let c = match self.world.current() {
            Some(c) if c.kind() == kind => c.with_flow(speed, dir),
            _ => Current::example(kind, Vec2::new(speed, 0.0), mid)?.with_flow(speed, dir),
        };
        self.edit(Edit::Current { current: Some(c) }).map(drop)
    }

    /// The current as the page's controls show it: `{"kind", "speed", "direction_deg"}` (kind
    /// `none` in still water).
    pub fn current_json(&self) -> String {
        match self.world.current() {
            None => serde_json::json!({"kind": "none", "speed": 0.0, "direction_deg": 0.0}),
            Some(c) => serde_json::json!({
                "kind": c.kind(),
                "speed": c.speed(),
                "direction_deg": c.direction().to_degrees(),
            }),
        }
        .to_string()
    }

    /// Sets the selected obstacle moving: `kind` one of [`Path::KINDS`] (see [`Path::example`]) at
    /// `speed` m/tick, or `none` to stop it where it is. Refused when nothing movable is selected or
    /// the path leaves the world.
    pub fn set_motion(&mut self, kind: &str, speed: f64) -> Result<(), Error> {
        let Some(Pick::Obstacle(j)) = self.selected else {
            return Err(Error::field("motion", "select an obstacle first"));
        };
        if kind == "none" {
            return self
                .edit(Edit::Motion {
                    index: j,
                    path: None,
                })
                .map(drop);
        }
        check_range(
            "motion.speed",
            speed,
            0.0,
            crate::motion::MAX_SPEED,
            "m/tick",
        )?;
        let c = self.pick_point(Pick::Obstacle(j));
        let path = Path::example(kind, c, speed)?;
        self.edit(Edit::Motion {
            index: j,
            path: Some(path),
        })
        .map(drop)
    }

    /// The selected obstacle's motion kind (`none` when it stands still or nothing is selected).
    pub fn motion_kind(&self) -> &'static str {
        match self.selected {
            Some(Pick::Obstacle(j)) => self
                .world
                .obstacles()
                .get(j)
                .and_then(|s| s.mover())
                .map_or("none", |m| m.path().kind()),
            _ => "none",
        }
    }

    /// Fails the selected AUV now (see [`crate::World::fail`]). Refused when no AUV is selected.
    pub fn fail_selected(&mut self) -> Result<String, Error> {
        let Some(Pick::Auv(i)) = self.selected else {
            return Err(Error::field("auv", "select an AUV first (click it)"));
        };
        self.edit(Edit::Fail { auv: i })?;
        Ok(self
            .world
            .events()
            .iter()
            .rev()
            .take(2)
            .map(|e| e.why())
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join("; "))
    }
}
