// The playground's loop and wiring. The engine (Rust, compiled to wasm) owns the world and draws it;
// this module only forwards input, runs fixed ticks on a clock, and shows what the engine reports.
import init, { Playground, lastPanic, presetList, randomSeed, shapeList } from './pkg/shoal.js';
import { buildParams, refreshParams } from './params.js';
import { readShared, writeShared, download } from './share.js';

const PHASES = ['forming', 'tracking', 'transforming', 'line', 'restoring', 'arrived', 'stalled'];
// Slots of the packed state buffer (src/web/mod.rs, `slot`).
const S = {
  TICK: 0, PHASE: 1, OUTCOME: 2, MAX_ERROR: 3, MEAN_ERROR: 4, FORMATION_ERROR: 5, CLEARANCE: 6,
  SEPARATION: 7, COLLISIONS: 8, EVENTS: 9, LEADER_X: 10, LEADER_Y: 11, NEAREST_D: 12, NEAREST_J: 13,
  Q_STAR: 14, U_ATT: 15, U_REP: 16, F_ATT: 17, F_REP: 19, F: 21, WATCH: 23, TERMS: 24,
  RUN_CLEARANCE: 32, RUN_SEPARATION: 33, AGENTS: 34, PHASE_TICKS: 35,
};
const TICKS_PER_SECOND = 60;

const $ = (id) => document.getElementById(id);
let wasm, pg;
let playing = false;
let speed = 1;
let acc = 0;
let last = 0;
let seenEvents = 0;
let phaseTicks = []; // [[phase, ticks], …] from the phase changes
let phaseStart = 0;
let frame = 0;
const reducedMotion = window.matchMedia('(prefers-reduced-motion: reduce)').matches;

function fatal(err) {
  playing = false;
  const box = $('fatal');
  const panic = (() => { try { return lastPanic(); } catch { return ''; } })();
  box.textContent = `The engine stopped: ${panic || err}`;
  box.hidden = false;
  $('world').hidden = true;
}

function say(text) { $('message').textContent = text; }

// One call into the engine that may be refused: the message is shown and nothing else changes.
function attempt(fn) {
  try { fn(); say(''); return true; } catch (e) { say(String(e.message || e)); return false; }
}

function state() {
  // A fresh view every time: a view dies when wasm memory grows.
  return new Float64Array(wasm.memory.buffer, pg.statePtr(), pg.stateLen());
}

function fitCanvas(canvas, cssW, cssH) {
  const dpr = window.devicePixelRatio || 1;
  canvas.style.width = `${cssW}px`;
  canvas.style.height = `${cssH}px`;
  canvas.width = Math.round(cssW * dpr);
  canvas.height = Math.round(cssH * dpr);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return ctx;
}

let worldCtx, plotCtx, plotW, plotH;
function layout() {
  const stage = document.querySelector('.stage');
  const w = Math.max(280, Math.floor(stage.clientWidth));
  const h = Math.round(w * 0.6);
  worldCtx = fitCanvas($('world'), w, h);
  pg.resize(w, h);
  plotW = w; plotH = Math.max(200, Math.round(w * 0.32));
  plotCtx = fitCanvas($('plot'), plotW, plotH);
  draw(true);
}

function draw(plot) {
  pg.draw(worldCtx);
  if (plot) pg.drawPlot(plotCtx, plotW, plotH);
}

function syncControls() {
  $('seed').value = String(pg.seed());
  $('shape').value = pg.shapeName();
  $('tracker').value = pg.trackerName();
  $('agents').value = String(state()[S.AGENTS]);
  refreshParams(pg);
  seenEvents = 0;
  phaseTicks = [];
  phaseStart = 0;
  $('log').replaceChildren();
  writeShared(pg);
}

function setPlaying(on) {
  playing = on;
  $('play').textContent = on ? 'Pause' : 'Play';
  $('play').setAttribute('aria-pressed', String(on));
}

function fmt(v, d = 2) { return Number.isFinite(v) ? v.toFixed(d) : '—'; }
function vec(s, k) { return `(${fmt(s[k], 2)}, ${fmt(s[k + 1], 2)})`; }
function len(s, k) { return Math.hypot(s[k], s[k + 1]); }

// New events go to the phase log and the banner every frame (cheap: only when the count grew).
function updateEvents() {
  const s = state();
  const n = s[S.EVENTS];
  for (let k = seenEvents; k < n; k++) {
    const e = JSON.parse(pg.event(k));
    const li = document.createElement('li');
    li.textContent = `t=${e.tick} ${e.change ? e.phase : 'note'}: ${e.why}`;
    $('log').append(li);
    if (e.change) {
      if (phaseTicks.length) phaseTicks[phaseTicks.length - 1][1] = e.tick - phaseStart;
      phaseTicks.push([e.phase, 0]);
      phaseStart = e.tick;
      const b = $('banner');
      b.dataset.phase = e.phase;
      b.textContent = `${e.phase} — ${e.why}`;
    }
  }
  seenEvents = n;
  if (phaseTicks.length) phaseTicks[phaseTicks.length - 1][1] = s[S.TICK] - phaseStart;
}

function updatePanels() {
  const s = state();
  const phase = PHASES[s[S.PHASE]];
  const outcome = ['running', 'arrived', 'stalled', 'timeout'][s[S.OUTCOME]];
  const m = [
    ['tick', `${s[S.TICK]} (${phase}, ${s[S.PHASE_TICKS]} ticks in it)`],
    ['outcome', outcome],
    ['max / mean tracking error', `${fmt(s[S.MAX_ERROR], 3)} / ${fmt(s[S.MEAN_ERROR], 3)} m`],
    ['formation error', `${fmt(s[S.FORMATION_ERROR], 3)} m`],
    ['min clearance now / run', `${fmt(s[S.CLEARANCE])} / ${fmt(s[S.RUN_CLEARANCE])} m`],
    ['min separation now / run', `${fmt(s[S.SEPARATION])} / ${fmt(s[S.RUN_SEPARATION])} m`],
    ['collisions', `${s[S.COLLISIONS]} AUV-ticks`],
    ['path lengths', Array.from(pg.pathLengths(), (l) => l.toFixed(1)).slice(0, 12).join(' ') + ' m'],
    ['ticks per phase', phaseTicks.map(([p, t]) => `${p} ${t}`).join(', ')],
    ['trajectory hash', pg.hashHex()],
  ];
  fill($('metrics'), m, (dl) => {
    const dt = document.createElement('dt');
    const dd = document.createElement('dd');
    dl.append(dt, dd);
  }, (dl, k, [name, v]) => { dl.children[2 * k].textContent = name; dl.children[2 * k + 1].textContent = v; });
  const d = s[S.NEAREST_D];
  const q = s[S.Q_STAR];
  const w = s[S.WATCH];
  const lines = [
    `Algorithm 2 — ${pg.algorithmStep()}`,
    `Leader key point ${vec(s, S.LEADER_X)} m; nearest obstacle ${d < 0 ? 'beyond 2(Q*+h)' : `${fmt(d)} m (hull)`} ${d >= 0 && d <= q ? '≤' : '>'} Q* = ${fmt(q, 1)} m`,
    `(2) U_att = ½ξρ² (bounded beyond d*) = ${fmt(s[S.U_ATT], 2)};  F_att = ${vec(s, S.F_ATT)}, |F_att| = ${fmt(len(s, S.F_ATT))}`,
    `(3) U_rep = ½η(1/D − 1/Q*)² = ${fmt(s[S.U_REP], 3)};  F_rep = ${vec(s, S.F_REP)}, |F_rep| = ${fmt(len(s, S.F_REP))}`,
    `(1) F = F_att + F_rep = ${vec(s, S.F)};  (4) Tar_k(n) = Tar_k(n−1) + step·F/|F|`,
    `PSO, AUV ${w + 1} (hover an AUV): v ← w·v ${vec(s, S.TERMS)} + c1·r1⊙(pbest − x) ${vec(s, S.TERMS + 2)} + c2·r2⊙(Tar − x) ${vec(s, S.TERMS + 4)} + k_rep·F_rep ${vec(s, S.TERMS + 6)}`,
  ];
  fill($('learn'), lines, (box) => box.append(document.createElement('p')),
    (box, k, t) => { box.children[k].textContent = t; });
}

// Updates a panel's text in place (nodes made once), touching only what changed.
function fill(box, rows, make, set) {
  while (box.children.length < rows.length * (box.tagName === 'DL' ? 2 : 1)) make(box);
  rows.forEach((row, k) => {
    const key = JSON.stringify(row);
    if (box.dataset[`r${k}`] !== key) { set(box, k, row); box.dataset[`r${k}`] = key; }
  });
}

function tick(now) {
  if ($('fatal').hidden === false) return;
  try {
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    if (playing) {
      acc += dt * TICKS_PER_SECOND * speed;
      const n = Math.min(2000, Math.floor(acc));
      acc -= n;
      if (n > 0 && pg.step(n) < n) setPlaying(false);
    }
    frame++;
    draw(frame % 6 === 0 || !playing);
    updateEvents();
    // Text panels at 10 Hz: enough to read, and no layout work in most frames.
    if (frame % 6 === 0 || !playing) updatePanels();
  } catch (e) {
    fatal(e);
    return;
  }
  requestAnimationFrame(tick);
}

function pointerXY(ev) {
  const r = $('world').getBoundingClientRect();
  return [ev.clientX - r.left, ev.clientY - r.top];
}

function wire() {
  const canvas = $('world');
  canvas.addEventListener('pointerdown', (ev) => {
    canvas.setPointerCapture(ev.pointerId);
    canvas.focus();
    const [x, y] = pointerXY(ev);
    $('selection').textContent = pg.pointerDown(x, y);
  });
  canvas.addEventListener('pointermove', (ev) => {
    const [x, y] = pointerXY(ev);
    try { pg.pointerMove(x, y); } catch (e) { say(String(e.message || e)); }
  });
  const up = () => { pg.pointerUp(); writeShared(pg); };
  canvas.addEventListener('pointerup', up);
  canvas.addEventListener('pointercancel', up);
  canvas.addEventListener('keydown', (ev) => {
    if (ev.key === 'Tab' && !ev.shiftKey) {
      const before = $('selection').textContent;
      const now = pg.selectNext();
      // After the last object, let Tab leave the canvas.
      if (before === 'start' && now !== 'start') return;
      $('selection').textContent = now;
      ev.preventDefault();
      return;
    }
    if (['ArrowLeft', 'ArrowRight', 'ArrowUp', 'ArrowDown', '+', '=', '-', '_', 'r', 'R', 'Delete', 'Backspace'].includes(ev.key)) {
      ev.preventDefault();
      if (attempt(() => pg.key(ev.key, ev.shiftKey))) writeShared(pg);
      $('selection').textContent = pg.describe();
    }
  });
  $('play').addEventListener('click', () => setPlaying(!playing));
  $('step').addEventListener('click', () => { setPlaying(false); pg.step(1); });
  $('reset').addEventListener('click', () => { attempt(() => pg.reset()); syncControls(); });
  $('seed').addEventListener('change', () => { if (attempt(() => pg.setSeed(Number($('seed').value)))) syncControls(); });
  $('newseed').addEventListener('click', () => { attempt(() => pg.setSeed(randomSeed())); syncControls(); });
  $('speed').addEventListener('change', () => { speed = Number($('speed').value); });
  $('preset').addEventListener('change', () => {
    if (attempt(() => pg.loadPreset($('preset').value))) syncControls();
    showAbout();
  });
  $('shape').addEventListener('change', () => { if (attempt(() => pg.setShape($('shape').value))) syncControls(); });
  $('custom-apply').addEventListener('click', () => { if (attempt(() => pg.setCustomShape($('custom').value))) syncControls(); });
  $('place').addEventListener('click', () => {
    if (pg.placedCount() < 0) {
      pg.startPlacing();
      $('place').textContent = 'Done placing';
      $('place').setAttribute('aria-pressed', 'true');
    } else {
      $('place').textContent = 'Place key points';
      $('place').setAttribute('aria-pressed', 'false');
      if (attempt(() => pg.finishPlacing())) syncControls();
    }
  });
  $('agents').addEventListener('change', () => { if (attempt(() => pg.setAgents(Number($('agents').value)))) syncControls(); });
  $('tracker').addEventListener('change', () => { if (attempt(() => pg.setTracker($('tracker').value))) syncControls(); });
  document.querySelectorAll('[data-add]').forEach((b) => b.addEventListener('click', () => {
    attempt(() => { $('selection').textContent = pg.addObstacle(b.dataset.add); });
    writeShared(pg);
  }));
  document.querySelectorAll('[data-key]').forEach((b) => b.addEventListener('click', () => {
    if (!pg.describe()) { say('Select an obstacle first (click it, or Select next).'); return; }
    if (attempt(() => pg.key(b.dataset.key, false))) writeShared(pg);
  }));
  $('select-next').addEventListener('click', () => { $('selection').textContent = pg.selectNext(); });
  $('delete').addEventListener('click', () => { attempt(() => pg.key('Delete', false)); $('selection').textContent = pg.describe(); writeShared(pg); });
  document.querySelectorAll('[data-overlay]').forEach((c) => c.addEventListener('change', () => {
    attempt(() => pg.setOverlay(c.dataset.overlay, c.checked));
  }));
  $('paper-values').addEventListener('click', () => { attempt(() => pg.paperParams()); refreshParams(pg); writeShared(pg); });
  $('copy-link').addEventListener('click', async () => {
    writeShared(pg);
    try { await navigator.clipboard.writeText(location.href); say('Link copied.'); } catch { say(`Link: ${location.href}`); }
  });
  $('export-json').addEventListener('click', () => download('shoal-scenario.json', pg.scenarioJson(), 'application/json'));
  $('export-svg').addEventListener('click', () => download('shoal-view.svg', pg.exportSvg(), 'image/svg+xml'));
  $('export-csv').addEventListener('click', () => download('shoal-metrics.csv', pg.metricsCsv(), 'text/csv'));
  $('export-png').addEventListener('click', () => $('world').toBlob((b) => download('shoal-view.png', b, 'image/png')));
  $('import-json').addEventListener('change', async (ev) => {
    const f = ev.target.files[0];
    if (!f) return;
    const text = await f.text();
    if (attempt(() => pg.loadJson(text))) syncControls();
    else say(`Import refused, the running scenario stays: ${$('message').textContent}`);
    ev.target.value = '';
  });
  window.addEventListener('resize', layout);
}

// `?bench` exposes timing hooks for benches/page.mjs (frame cost, step cost); nothing else uses them.
function installBench() {
  globalThis.shoalBench = {
    // Average ms of one frame's work as the loop does it: one tick, the world drawn, the plot and the
    // text panels every 6th frame; with the split by part.
    // Frames are real animation frames, so the canvas is presented between them as in use.
    async frame(agents, frames, off = []) {
      pg.setAgents(agents);
      for (const o of ['trails', 'formation', 'rings', 'field', 'labels', 'heat', 'forces', 'pso']) pg.setOverlay(o, !off.includes(o));
      pg.step(300);
      const parts = { step: 0, world: 0, plot: 0, panels: 0 };
      let total = 0;
      for (let k = 0; k < frames; k++) {
        await new Promise((r) => requestAnimationFrame(r));
        const t0 = performance.now();
        let t = t0;
        pg.step(1);
        parts.step += performance.now() - t; t = performance.now();
        pg.draw(worldCtx);
        parts.world += performance.now() - t; t = performance.now();
        if (k % 6 === 0) pg.drawPlot(plotCtx, plotW, plotH);
        parts.plot += performance.now() - t; t = performance.now();
        updateEvents();
        if (k % 6 === 0) updatePanels();
        parts.panels += performance.now() - t;
        total += performance.now() - t0;
      }
      for (const key of Object.keys(parts)) parts[key] /= frames;
      return { total: total / frames, parts };
    },
    // ns per AUV-step of the engine alone in wasm, after a 10-tick warm-up.
    step(agents, steps) {
      pg.setAgents(agents);
      pg.step(10);
      const t0 = performance.now();
      const ran = pg.step(steps);
      return ((performance.now() - t0) * 1e6) / (ran * agents);
    },
  };
}

function showAbout() {
  const list = JSON.parse(presetList());
  const found = list.find(([n]) => n === $('preset').value);
  $('preset-about').textContent = found ? found[1] : '';
}

async function main() {
  try {
    wasm = await init();
    const presets = JSON.parse(presetList());
    $('preset').replaceChildren(...presets.map(([n]) => new Option(n, n)));
    $('shape').replaceChildren(...JSON.parse(shapeList()).map((n) => new Option(n, n)), new Option('custom', 'custom'));
    pg = new Playground('paper');
    const shared = readShared();
    if (shared) {
      try { pg.loadJson(shared); } catch (e) { say(`The link's scenario was refused (${e.message || e}); showing the paper's.`); }
    }
    $('preset').value = presets.some(([n]) => n === JSON.parse(pg.scenarioCompact()).name) ? JSON.parse(pg.scenarioCompact()).name : 'paper';
    showAbout();
    buildParams($('params'), pg, attempt, () => writeShared(pg));
    wire();
    syncControls();
    layout();
    if (new URLSearchParams(location.search).has('bench')) installBench();
    setPlaying(!reducedMotion && !new URLSearchParams(location.search).has('bench'));
    last = performance.now();
    requestAnimationFrame(tick);
  } catch (e) {
    fatal(e);
  }
}

main();
