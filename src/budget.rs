//! What a scenario will cost before it runs: a share link or a file is input from a stranger, and a
//! page that opens one must know whether a tick fits a frame before it blocks on it.
//!
//! The estimate is a model fitted to measurements (its coefficients are in the functions below;
//! the figures they were fitted to are in docs/PERFORMANCE.md, "The cost model"; it errs high
//! where it errs): a cost of its own per tick, per AUV-step and per other AUV within the pair
//! guard's reach (2·r_auv + R_sep + 2·v_max: the neighbour count is what crowds cost), per obstacle,
//! under SOM per grid search (`nearest.rs`), the page's wasm step a fixed factor of the native one;
//! and a frame's drawing per frame, per AUV, per obstacle with its Q* ring and per polygon vertex.
//!
//! The neighbour count assumes the crowd of the start box (the densest a run usually is). The
//! set-up: the random starts (each tested against at most 256 placed ones and every obstacle), the
//! obstacles' prepared geometry, and with the route on the first tick's check for a way (a cost per
//! obstacle vertex, a circle counting 4).

use crate::obstacle::Obstacle;
use crate::scenario::{Scenario, Tracker};

/// The wasm step over the native one, measured in headless Chromium (docs/PERFORMANCE.md).
const WASM_FACTOR: f64 = 2.0;
/// What the page allows a frame's tick and drawing (ms) without asking: a frame at 60 Hz.
pub const TICK_BUDGET_MS: f64 = 16.0;
/// What the page allows the set-up (ms) without asking.
pub const SETUP_BUDGET_MS: f64 = 50.0;
/// The longest the page may block its main thread (ms): beyond, not even "open anyway".
pub const BLOCK_MS: f64 = 50.0;

/// The estimated cost of a scenario in the page.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Cost {
    /// One tick, ms.
    pub tick_ms: f64,
    /// Drawing one frame, ms.
    pub draw_ms: f64,
    /// Building the world (random starts, prepared obstacles), ms.
    pub setup_ms: f64,
    /// AUVs.
    pub agents: usize,
    /// Obstacles.
    pub obstacles: usize,
    /// Polygon vertices in all.
    pub vertices: usize,
}

fn vertices(o: &Obstacle) -> usize {
    match o {
        Obstacle::Polygon { vertices } => vertices.len(),
        _ => 4,
    }
}

impl Cost {
    /// The estimate for `s` (validated or not: nothing here can fail).
    pub fn of(s: &Scenario) -> Cost {
        Cost::with_agents(s, s.agents)
    }

    fn with_agents(s: &Scenario, n: usize) -> Cost {
        let p = &s.params;
        let nf = n as f64;
        let reach = 2.0 * p.auv_radius + p.sep_range + 2.0 * p.v_max;
        let h = s.start.area_half;
        let area = (4.0 * h.x * h.y).max(std::f64::consts::PI * reach * reach);
        let neighbours = (nf * std::f64::consts::PI * reach * reach / area).min(nf);
        let m = s.obstacles.len() as f64;
        let som = if s.tracker == Tracker::Pso {
            0.0
        } else {
            1.4 * nf
        };
        let per_auv_ns = 60.0 + 35.0 * neighbours + 5.0 * m + som;
        let v: usize = s.obstacles.iter().map(vertices).sum();
        let polygon_vertices: usize = s
            .obstacles
            .iter()
            .filter(|o| matches!(o, Obstacle::Polygon { .. }))
            .map(vertices)
            .sum();
        let starts_ns = if s.start.positions.is_some() {
            0.0
        } else {
            nf * (3.0 * nf.min(256.0) + 10.0 * m)
        };
        let route_ns = if p.route { 9000.0 * v as f64 } else { 0.0 };
        let setup_ns = starts_ns + 30.0 * v as f64 + route_ns;
        Cost {
            tick_ms: WASM_FACTOR * (1000.0 + nf * per_auv_ns) * 1e-6,
            draw_ms: 1.5 + nf * 1.0e-3 + 0.02 * m + 0.5e-3 * polygon_vertices as f64,
            setup_ms: WASM_FACTOR * setup_ns * 1e-6,
            agents: n,
            obstacles: s.obstacles.len(),
            vertices: v,
        }
    }

    /// Whether it fits the page's budget (a tick and its drawing a frame, a quick set-up).
    pub fn fits(&self) -> bool {
        self.tick_ms + self.draw_ms <= TICK_BUDGET_MS && self.setup_ms <= SETUP_BUDGET_MS
    }

    /// Whether the page may open it anyway without blocking longer than [`BLOCK_MS`] (it then runs
    /// slower than real time).
    pub fn bearable(&self) -> bool {
        self.tick_ms + self.draw_ms <= BLOCK_MS && self.setup_ms <= BLOCK_MS
    }

    /// The most AUVs with which `s` fits the budget (the reduced scenario to offer), or `None` when
    /// even one AUV does not (the obstacles alone cost too much).
    pub fn agents_that_fit(s: &Scenario) -> Option<usize> {
        let (mut lo, mut hi) = (1, s.agents.max(1));
        while lo < hi {
            let mid = lo + (hi - lo).div_ceil(2);
            if Cost::with_agents(s, mid).fits() {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        Cost::with_agents(s, lo).fits().then_some(lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_presets_fit_and_a_crowd_or_som_at_scale_does_not() {
        for (name, _) in crate::scenario::PRESETS {
            let s = crate::preset(name).unwrap();
            assert!(Cost::of(&s).fits(), "{name}: {:?}", Cost::of(&s));
        }
        let mut s = crate::preset("paper").unwrap();
        s.agents = 16_384;
        let c = Cost::of(&s);
        assert!(!c.fits() && !c.bearable(), "{c:?}");
        let k = Cost::agents_that_fit(&s).unwrap();
        assert!(k > 4 && k < 16_384, "{k}");
        s.agents = k;
        assert!(Cost::of(&s).fits());
        s.agents = k + 1;
        assert!(!Cost::of(&s).fits());
        // The benchmark world's spread swarm: 512 fit, under either tracker; 16,384 under PSO do not
        // fit a frame (their drawing alone is over it) but may be opened anyway, and with 256
        // obstacles they are bearable no more.
        let mut b = crate::scenario::bench_scenario(512, 2).unwrap();
        assert!(Cost::of(&b).fits(), "{:?}", Cost::of(&b));
        b.tracker = Tracker::Som;
        assert!(Cost::of(&b).fits(), "{:?}", Cost::of(&b));
        let b = crate::scenario::bench_scenario(16_384, 2).unwrap();
        let c = Cost::of(&b);
        assert!(!c.fits() && c.bearable(), "{c:?}");
        let b = crate::scenario::bench_scenario(16_384, 256).unwrap();
        let c = Cost::of(&b);
        assert!(!c.fits() && !c.bearable(), "{c:?}");
        // The paper's world with 10,000 AUVs in the box (and the world) grown to hold them.
        let mut s = crate::preset("paper").unwrap();
        s.set_agents(10_000);
        assert!(Cost::of(&s).bearable(), "{:?}", Cost::of(&s));
    }
}
