// The playground's entry: start the engine, build the controls from its tables, open a shared link
// if there is one, and start the loop. The engine (Rust, compiled to wasm) owns the world, the
// editing and the drawing; the modules here forward input and show what it reports:
//   engine.js   the handle, the packed state's layout and the core's limits, messages
//   loop.js     fixed ticks on the clock, drawing, canvas sizes
//   controls.js pointer, keyboard, buttons, choices, sharing and exports
//   panels.js   banner, phase log, metrics, Learn
//   params.js   the parameter controls, from the engine's table
//   share.js    the scenario in the URL; downloads
//   budget.js   what a link or file costs before it opens
//   bench.js    timing hooks for benches/page.mjs (with ?bench)
//   compare.js  Compare: side B beside side A
//   lessons.js  the Lessons panel (lessons.json, conditions in lesson-check.js)
//   trials.js   the Trials panel (a batch in a Web Worker, trials-worker.js)
//   raster.js   a large swarm's image drawn in a Web Worker (raster-worker.js)
import { $, app, fatal, say, startEngine } from './engine.js';
import { layout, setPlaying, startLoop } from './loop.js';
import { showAbout, syncControls, wire } from './controls.js';
import { buildParams } from './params.js';
import { readShared, writeShared } from './share.js';
import { vetted } from './budget.js';
import { installBench } from './bench.js';
import { startLessons } from './lessons.js';
import { startRaster } from './raster.js';
import { presetList, shapeList } from './pkg/shoal.js';

async function main() {
  try {
    await startEngine();
    const { pg } = app;
    app.raster = startRaster();
    pg.setRaster(app.raster);
    const presets = presetList();
    $('preset').replaceChildren(...presets.map(([n]) => new Option(n, n)));
    $('shape').replaceChildren(...shapeList().map((n) => new Option(n, n)), new Option('custom', 'custom'));
    const shared = await readShared();
    if (shared) {
      try {
        const open = await vetted(shared, 'This link');
        if (open) pg.loadJson(open);
      } catch (e) { say(`The link's scenario was refused (${e.message || e}); showing the paper's.`); }
    }
    const name = JSON.parse(pg.scenarioCompact()).name;
    $('preset').value = presets.some(([n]) => n === name) ? name : 'paper';
    showAbout();
    buildParams($('params'), () => writeShared(pg));
    wire();
    syncControls();
    await startLessons(() => { showAbout(); syncControls(); });
    layout();
    const bench = new URLSearchParams(location.search).has('bench');
    if (bench) installBench();
    const reducedMotion = window.matchMedia('(prefers-reduced-motion: reduce)').matches;
    setPlaying(!reducedMotion && !bench);
    startLoop();
  } catch (e) {
    fatal(e);
  }
}

main();
