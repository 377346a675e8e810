//! The engine alone in the browser, for `benches/page.mjs`: a world and its stepper with nothing of
//! the session around them (no trajectory log, timeline or packed state), the same work
//! `shoal bench --agents N --obstacles M` (or `--preset P`) times natively, so the two figures compare
//! like with like.

use super::js;
use crate::mission::{Stepper, World};
use wasm_bindgen::prelude::*;

/// A preset's world with `agents` AUVs and its stepper.
#[wasm_bindgen]
pub struct BenchWorld {
    world: World,
    stepper: Stepper,
}

impl BenchWorld {
    fn of(s: crate::scenario::Scenario) -> Result<BenchWorld, JsError> {
        Ok(BenchWorld {
            world: World::new(s).map_err(js)?,
            stepper: Stepper::new(),
        })
    }
}

#[wasm_bindgen]
impl BenchWorld {
    /// Preset `name` with `agents` AUVs (its start box grown to hold them, as the CLI's).
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str, agents: usize) -> Result<BenchWorld, JsError> {
        let mut s = crate::scenario::preset(name).map_err(js)?;
        s.set_agents(agents);
        BenchWorld::of(s)
    }

    /// The benchmark world (`shoal bench`'s): the paper's world with `agents` AUVs and `obstacles`
    /// obstacles and a goal so far away that the run never ends.
    pub fn benchmark(agents: usize, obstacles: usize) -> Result<BenchWorld, JsError> {
        BenchWorld::of(crate::scenario::bench_scenario(agents, obstacles).map_err(js)?)
    }

    /// Runs `ticks` ticks (fewer once the run has ended); how many ran.
    pub fn step(&mut self, ticks: u32) -> u32 {
        let mut ran = 0;
        while ran < ticks && !self.world.is_done() {
            self.stepper.step(&mut self.world);
            ran += 1;
        }
        ran
    }
}

/// The software rasteriser alone (how the page draws a swarm): `frames` frames of
/// [`crate::scene::DiscBench`] with `n` discs, for `benches/page.mjs` to time.
#[wasm_bindgen(js_name = benchDiscs)]
pub fn bench_discs(n: usize, frames: u32) {
    let mut b = crate::scene::DiscBench::new(n);
    for _ in 0..frames {
        b.frame();
    }
}
