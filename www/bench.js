// `?bench` exposes timing hooks for benches/page.mjs (frame cost, step cost); nothing else uses them.
import { app } from './engine.js';
import { BenchWorld } from './pkg/shoal.js';
import { canvases, clock, setPlaying } from './loop.js';
import { updateEvents, updatePanels } from './panels.js';

const OVERLAYS = ['trails', 'formation', 'rings', 'field', 'labels', 'heat', 'forces', 'pso'];

export function installBench() {
  const { pg } = app;
  globalThis.shoalBench = {
    // Average ms of one frame's work as the loop does it: one tick, the world drawn, the plot and the
    // text panels every 6th frame; with the split by part. Frames are real animation frames, so the
    // canvas is presented between them as in use. A large swarm's image is drawn in the page's
    // Web Worker (raster.js) unless `here`: `raster` says how many tapes it drew in those frames
    // and its ms a tape (smoothed), work off the page's thread.
    async frame(agents, frames, off = [], here = false) {
      pg.setRaster(here ? null : app.raster);
      pg.setAgents(String(agents));
      for (const o of OVERLAYS) pg.setOverlay(o, !off.includes(o));
      pg.step(300);
      // Drawn a few frames first, so that a worker drawing the swarm has sent back its first image
      // (until then the page draws it as well): what is timed is the frame as it goes on.
      const { width, height } = canvases.world.canvas;
      const r0 = app.raster && { posted: app.raster.posted, drawn: app.raster.drawn };
      // Settled: no tape posted (the swarm is drawn here), or the worker's images fit and come
      // from this world (two tapes posted before may still have been in flight).
      const settled = () => here || !r0 || app.raster.posted === r0.posted
        || (app.raster.drawn >= r0.drawn + 3 && app.raster.fresh(width, height));
      for (let k = 0; k < 30 && (k < 3 || !settled()); k++) {
        await new Promise((r) => requestAnimationFrame(r));
        pg.draw(canvases.world);
      }
      const drawn0 = app.raster?.drawn ?? 0;
      const parts = { step: 0, world: 0, plot: 0, panels: 0 };
      let total = 0;
      for (let k = 0; k < frames; k++) {
        await new Promise((r) => requestAnimationFrame(r));
        const t0 = performance.now();
        let t = t0;
        pg.step(1);
        parts.step += performance.now() - t; t = performance.now();
        pg.draw(canvases.world);
        parts.world += performance.now() - t; t = performance.now();
        if (k % 6 === 0) pg.drawPlot(canvases.plot, canvases.plotW, canvases.plotH);
        parts.plot += performance.now() - t; t = performance.now();
        updateEvents();
        if (k % 6 === 0) updatePanels();
        parts.panels += performance.now() - t;
        total += performance.now() - t0;
      }
      for (const key of Object.keys(parts)) parts[key] /= frames;
      const raster = { tapes: (app.raster?.drawn ?? 0) - drawn0, ms: app.raster?.ms ?? 0 };
      pg.setRaster(app.raster);
      return { total: total / frames, parts, raster };
    },
    // The page's own loop playing at `speed` for `ms`: the gaps between animation frames (what a
    // user sees, the browser's painting included), the long tasks (main-thread work over 50 ms) and
    // the tapes the worker drew (new images of a large swarm) in the while.
    async paced(agents, ms, speed = 16, off = []) {
      pg.setAgents(String(agents));
      for (const o of OVERLAYS) pg.setOverlay(o, !off.includes(o));
      clock.speed = speed;
      setPlaying(true);
      const longs = [];
      const po = new PerformanceObserver((l) => l.getEntries().forEach((e) => longs.push(e.duration)));
      po.observe({ type: 'longtask' });
      // A second to settle (the first frames measure the tick's cost), then the record.
      await new Promise((r) => setTimeout(r, 1000));
      longs.length = 0;
      const drawn0 = app.raster?.drawn ?? 0;
      const gaps = [];
      let last = performance.now();
      const t0 = last;
      while (last - t0 < ms) {
        await new Promise((r) => requestAnimationFrame(r));
        const now = performance.now();
        gaps.push(now - last);
        last = now;
      }
      po.disconnect();
      setPlaying(false);
      const tapes = (app.raster?.drawn ?? 0) - drawn0;
      gaps.sort((a, b) => a - b);
      const q = (f) => gaps[Math.min(gaps.length - 1, Math.floor(f * gaps.length))];
      return { frames: gaps.length, median: q(0.5), p95: q(0.95), max: gaps[gaps.length - 1], long: longs.length, longMax: Math.max(0, ...longs), tapes };
    },
    // ns per AUV-step of the engine alone in wasm (a world and its stepper, no session): in the
    // benchmark world with `obstacles` obstacles (`shoal bench --agents N --obstacles M` natively),
    // or in the paper's world with `obstacles` null (`shoal bench --preset paper --agents N`), after
    // a 10-tick warm-up.
    engine(agents, steps, obstacles = null) {
      const w = obstacles === null ? new BenchWorld('paper', agents) : BenchWorld.benchmark(agents, obstacles);
      w.step(10);
      const t0 = performance.now();
      const ran = w.step(steps);
      const ns = ((performance.now() - t0) * 1e6) / (ran * agents);
      w.free();
      return ns;
    },
    // ns per AUV-step of the playground's step in wasm (the session's: with its trajectory log,
    // timeline and packed state), after a 10-tick warm-up.
    step(agents, steps) {
      pg.setAgents(String(agents));
      pg.step(10);
      const t0 = performance.now();
      const ran = pg.step(steps);
      return ((performance.now() - t0) * 1e6) / (ran * agents);
    },
  };
}
