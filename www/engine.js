// The engine's handle and what the page learns from it once, at start: the packed state's layout,
// the phase and outcome names, the core's limits. Every other module reads these from here, so the
// page holds no copy of an engine table.
import init, { Playground, lastPanic, limits, stateLayout } from './pkg/shoal.js';

export const $ = (id) => document.getElementById(id);

/**
 * The running app: the wasm module, the playground handle (side A), Compare's side B when it is on
 * (`compare.js`), the swarm's rasteriser in a worker (`raster.js`), the layout and limits.
 */
export const app = { wasm: null, pg: null, b: null, raster: null, S: null, PHASES: [], OUTCOMES: [], LIMITS: {} };

export async function startEngine() {
  app.wasm = await init();
  const layout = stateLayout();
  app.S = layout.slots;
  app.PHASES = layout.phases;
  app.OUTCOMES = layout.outcomes;
  app.LIMITS = limits();
  app.pg = new Playground('paper');
  if (app.pg.stateLen() !== layout.len) throw new Error('packed state length differs from its layout');
}

/** The packed state of `pg`, through a fresh view every time: a view dies when wasm memory grows. */
export function state(pg = app.pg) {
  return new Float64Array(app.wasm.memory.buffer, pg.statePtr(), pg.stateLen());
}

export function say(text) { $('message').textContent = text; }

/** One call into the engine that may be refused: the message is shown and nothing else changes. */
export function attempt(fn) {
  try { fn(); say(''); return true; } catch (e) { say(String(e.message || e)); return false; }
}

/** Shows what broke in place of the canvas (the engine's panic message when there is one). */
export function fatal(err) {
  const box = $('fatal');
  const panic = (() => { try { return lastPanic(); } catch { return ''; } })();
  box.textContent = `The engine stopped: ${panic || err}`;
  box.hidden = false;
  $('world').hidden = true;
}
