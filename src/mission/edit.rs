//! Changes a user makes to a running world: obstacles moved, resized, added or removed, the goal
//! moved, parameters changed. Each is checked first; a refused edit returns the field-naming
//! [`Error`] and changes nothing, so the run goes on bit for bit as before.
//!
//! Every change is also a value, an [`Edit`]: the playground records them with their ticks (so a
//! scrub or a shared link replays a run with its drags) and replays them in a second world (the
//! Compare mode), through [`World::apply`].

use super::obstacles::{dry_run, Slot};
use super::world::{nearest_limit, World};
use crate::apf;
use crate::current::Current;
use crate::error::Error;
use crate::motion::Path;
use crate::obstacle::{Obstacle, Prepared};
use crate::params::Params;
use crate::scenario::{Tracker, MAX_OBSTACLES, VERSION};
use crate::Vec2;
use serde::{Deserialize, Serialize};

/// One change to a running world, as data (tagged by `kind` in JSON, read flat: `tagged.rs`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", try_from = "EditFile")]
pub enum Edit {
    /// Obstacle `index` replaced (moved, resized, rotated).
    Obstacle {
        /// Which.
        index: usize,
        /// Its new shape and pose.
        obstacle: Obstacle,
    },
    /// An obstacle added (before the wrecks).
    Add {
        /// The new obstacle.
        obstacle: Obstacle,
    },
    /// Obstacle `index` removed.
    Remove {
        /// Which.
        index: usize,
    },
    /// Obstacle `index` set moving along `path` from where it is (`None`: stopped).
    Motion {
        /// Which.
        index: usize,
        /// Its path.
        path: Option<Path>,
    },
    /// The water's current (`None`: still water).
    Current {
        /// The new current.
        current: Option<Current>,
    },
    /// The goal moved.
    Goal {
        /// Where to.
        goal: Vec2,
    },
    /// One parameter set from text (see [`Params::set`]).
    Param {
        /// Its name in the scenario file's `params`.
        name: String,
        /// Its value as typed.
        value: String,
    },
    /// Every parameter at once ("Paper values").
    Params {
        /// The new values.
        params: Box<Params>,
    },
    /// AUV `auv` fails now.
    Fail {
        /// Which.
        auv: usize,
    },
}

/// An edit as a file holds it, read flat (`tagged.rs`): a missing `path` or `current` is `null`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EditFile {
    kind: String,
    index: Option<usize>,
    obstacle: Option<Obstacle>,
    path: Option<Path>,
    current: Option<Current>,
    goal: Option<Vec2>,
    name: Option<String>,
    value: Option<String>,
    params: Option<Box<Params>>,
    auv: Option<usize>,
}

impl Edit {
    /// The kinds, as files name them.
    pub const KINDS: [&'static str; 9] = [
        "obstacle", "add", "remove", "motion", "current", "goal", "param", "params", "fail",
    ];
}

impl TryFrom<EditFile> for Edit {
    type Error = String;
    fn try_from(f: EditFile) -> Result<Edit, String> {
        use crate::tagged::{need, only, unknown};
        let k = f.kind.as_str();
        let what = "edit";
        let present = [
            ("index", f.index.is_some()),
            ("obstacle", f.obstacle.is_some()),
            ("path", f.path.is_some()),
            ("current", f.current.is_some()),
            ("goal", f.goal.is_some()),
            ("name", f.name.is_some()),
            ("value", f.value.is_some()),
            ("params", f.params.is_some()),
            ("auv", f.auv.is_some()),
        ];
        let allowed: &[&str] = match k {
            "obstacle" => &["index", "obstacle"],
            "add" => &["obstacle"],
            "remove" => &["index"],
            "motion" => &["index", "path"],
            "current" => &["current"],
            "goal" => &["goal"],
            "param" => &["name", "value"],
            "params" => &["params"],
            "fail" => &["auv"],
            _ => return Err(unknown(what, k, &Edit::KINDS)),
        };
        only(what, k, &present, allowed)?;
        let index = || need(f.index, k, what, "index");
        Ok(match k {
            "obstacle" => Edit::Obstacle {
                index: index()?,
                obstacle: need(f.obstacle, k, what, "obstacle")?,
            },
            "add" => Edit::Add {
                obstacle: need(f.obstacle, k, what, "obstacle")?,
            },
            "remove" => Edit::Remove { index: index()? },
            "motion" => Edit::Motion {
                index: index()?,
                path: f.path,
            },
            "current" => Edit::Current { current: f.current },
            "goal" => Edit::Goal {
                goal: need(f.goal, k, what, "goal")?,
            },
            "param" => Edit::Param {
                name: need(f.name, k, what, "name")?,
                value: need(f.value, k, what, "value")?,
            },
            "params" => Edit::Params {
                params: need(f.params, k, what, "params")?,
            },
            _ => Edit::Fail {
                auv: need(f.auv, k, what, "auv")?,
            },
        })
    }
}

impl Edit {
    /// Whether `self` replaces `other` when both happen at the same tick (a drag's many moves of
    /// one obstacle, a slider's many values of one parameter): only the last need be kept.
    pub fn supersedes(&self, other: &Edit) -> bool {
        use Edit::*;
        match (self, other) {
            (Obstacle { index: a, .. }, Obstacle { index: b, .. }) => a == b,
            (Motion { index: a, .. }, Motion { index: b, .. }) => a == b,
            (Param { name: a, .. }, Param { name: b, .. }) => a == b,
            (Current { .. }, Current { .. }) | (Goal { .. }, Goal { .. }) => true,
            (Params { .. }, Params { .. } | Param { .. }) => true,
            _ => false,
        }
    }
}

impl World {
    /// Applies an edit (each kind checked as its method below checks it). Returns the obstacle an
    /// [`Edit::Add`] put in (its index), `None` for the other kinds.
    pub fn apply(&mut self, e: &Edit) -> Result<Option<usize>, Error> {
        let out = self.apply_checked(e);
        if out.is_ok() {
            // An edit made may change where the key points must move out of the obstacles (a
            // refused one changes nothing, and a recording holds only the edits made).
            self.formation.clear_memo.forget();
        }
        out
    }

    fn apply_checked(&mut self, e: &Edit) -> Result<Option<usize>, Error> {
        match e {
            Edit::Obstacle { index, obstacle } => self.set_obstacle(*index, obstacle.clone()),
            Edit::Add { obstacle } => return self.add_obstacle(obstacle.clone()).map(Some),
            Edit::Remove { index } => self.remove_obstacle(*index),
            Edit::Motion { index, path } => self.set_motion(*index, path.clone()),
            Edit::Current { current } => self.set_current(current.clone()),
            Edit::Goal { goal } => self.set_goal(*goal),
            Edit::Param { name, value } => {
                let p = self.params().set(name, value)?;
                self.set_params(p)
            }
            Edit::Params { params } => self.set_params((**params).clone()),
            Edit::Fail { auv } => self.fail(*auv),
        }
        .map(|()| None)
    }

    /// Obstacle `j`, if there is one and it is not a failed AUV's wreck (which stays where it
    /// stopped).
    fn editable(&self, j: usize) -> Result<&Slot, Error> {
        let Some(slot) = self.slots.get(j) else {
            return Err(Error::field(
                "obstacle",
                format!("no obstacle {j}: there are {}", self.slots.len()),
            ));
        };
        if let Some(auv) = slot.wreck() {
            return Err(Error::field(
                "obstacle",
                format!("obstacle {j} is failed AUV {auv}: it stays where it stopped"),
            ));
        }
        Ok(slot)
    }

    /// Replaces obstacle `j` (it stays met and keeps its vortex sense). Refused, with nothing
    /// changed, when the new obstacle is invalid or would sit on an AUV or on the goal.
    pub fn set_obstacle(&mut self, j: usize, o: Obstacle) -> Result<(), Error> {
        let old = self.editable(j)?;
        self.check_obstacle(j, &o)?;
        if let Some(m) = old.mover() {
            let d = o.center() - old.obstacle().center();
            m.path().translated(d).validate(
                &format!("obstacles[{j}].motion"),
                m.start() + d,
                &self.setup.bounds,
            )?;
        }
        self.slots[j] = old.replaced(o);
        self.refresh_view();
        Ok(())
    }

    /// Sets obstacle `j` moving along `path` from where it is now (its motion's clock starts now),
    /// or (`None`) standing still where it is. Refused, with nothing changed, for a path that leaves
    /// the world or a failed AUV's wreck.
    pub fn set_motion(&mut self, j: usize, path: Option<Path>) -> Result<(), Error> {
        let old = self.editable(j)?;
        let slot = match path {
            Some(path) => {
                path.validate(
                    &format!("obstacles[{j}].motion"),
                    old.obstacle().center(),
                    &self.setup.bounds,
                )?;
                old.still().moving(path, self.setup.seed, j, self.tick)
            }
            None => old.still(),
        };
        self.setup.version = VERSION;
        self.slots[j] = slot;
        self.refresh_view();
        Ok(())
    }

    /// Sets the water's current (`None`: still water) from the next tick on. Refused, with the
    /// running current kept, when out of range or with the SOM tracker.
    pub fn set_current(&mut self, current: Option<Current>) -> Result<(), Error> {
        if let Some(c) = &current {
            c.validate()?;
            if self.setup.tracker != Tracker::Pso {
                return Err(Error::field(
                    "current",
                    format!("needs the pso tracker, got {}", self.setup.tracker.name()),
                ));
            }
        }
        self.setup.version = VERSION;
        self.setup.current = current;
        Ok(())
    }

    /// Adds an obstacle (same checks as [`World::set_obstacle`]). Returns its index.
    pub fn add_obstacle(&mut self, o: Obstacle) -> Result<usize, Error> {
        let j = self.slots.len();
        if j >= MAX_OBSTACLES {
            return Err(Error::field(
                "obstacles",
                format!("at most {MAX_OBSTACLES} obstacles"),
            ));
        }
        self.check_obstacle(j, &o)?;
        // Before the wrecks, so the scenario's obstacles keep the slots' order.
        let at = self
            .slots
            .iter()
            .position(|s| s.wreck().is_some())
            .unwrap_or(j);
        self.slots.insert(at, Slot::new(o));
        let j = at;
        self.refresh_view();
        Ok(j)
    }

    /// Removes obstacle `j`.
    pub fn remove_obstacle(&mut self, j: usize) -> Result<(), Error> {
        self.editable(j)?;
        self.slots.remove(j);
        self.refresh_view();
        Ok(())
    }

    fn check_obstacle(&self, j: usize, o: &Obstacle) -> Result<(), Error> {
        let path = format!("obstacles[{j}]");
        o.validate(&path)?;
        let prep = Prepared::new(o);
        let r = self.params().auv_radius;
        for (i, x) in self.swarm.positions.iter().enumerate() {
            if prep.distance(*x) < r {
                return Err(Error::field(
                    path,
                    format!(
                        "would sit on AUV {i} at ({:.1}, {:.1}); an obstacle must stay at least r_auv = {r} m clear of every AUV",
                        x.x, x.y
                    ),
                ));
            }
        }
        if prep.distance(self.setup.goal) < r {
            return Err(Error::field(path, "would cover the goal"));
        }
        Ok(())
    }

    /// Moves the goal. Refused when it would lie inside an obstacle or outside the coordinate range.
    pub fn set_goal(&mut self, goal: Vec2) -> Result<(), Error> {
        let mut s = self.scenario();
        s.goal = goal;
        // (A route may take the leader past the world's edge, where a start may not lie.)
        if s.bounds.contains(self.formation.leader_key) {
            s.start.leader = self.formation.leader_key;
        }
        s.validate()?;
        self.setup.goal = goal;
        self.refresh_view();
        Ok(())
    }

    /// Replaces the parameters mid-run. Refused, with the running values kept, when invalid.
    pub fn set_params(&mut self, p: Params) -> Result<(), Error> {
        p.validate()?;
        p.check_agents(self.agents())?;
        let pitch = self.setup.pitch();
        self.setup.params = p;
        if self.setup.pitch() != pitch {
            self.formation.respace(self.setup.pitch());
        }
        self.guidance.restart_window(self.setup.params.stall_window);
        Ok(())
    }

    /// Recomputes what the view shows of the leader (its field and nearest obstacle) after an
    /// edit, so a paused run reacts at once. The trajectory does not depend on it: both are
    /// recomputed before use on the next tick, and the vortex senses are left as they were.
    pub(super) fn refresh_view(&mut self) {
        // A route planned for the old world is planned again on the next tick; an unreachable run
        // goes on.
        self.guidance.replan = !self.guidance.route.is_empty();
        self.guidance.check = self.setup.params.route;
        self.reopen();
        let p = &self.setup.params;
        let q = self.formation.leader_key;
        self.nearest = apf::nearest(&self.slots, q, p, nearest_limit(p));
        let mut dry = dry_run(&self.slots);
        self.field = apf::leader_field(&mut dry, q, self.current_goal(), p);
    }
}
