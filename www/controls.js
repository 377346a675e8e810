// The controls: pointer and keyboard on the canvas, the run's buttons, the scenario's choices, the
// obstacle buttons, overlays, sharing and exports. Each forwards to the engine; a refusal is shown
// and nothing else changes.
import { $, app, attempt, say } from './engine.js';
import { clock, draw, layout, setPlaying } from './loop.js';
import { refreshParams } from './params.js';
import { resetPanels, updateEvents, updatePanels } from './panels.js';
import { LINK_CAP, download, link, writeShared } from './share.js';
import { vetted } from './budget.js';
import { failSelected, syncMoving, wireMoving } from './moving.js';
import { wireFigures } from './figures.js';
import { followA, restartCompare, wireCompare } from './compare.js';
import { wireTrials } from './trials.js';
import { presetList, randomSeed } from './pkg/shoal.js';

const EDIT_KEYS = ['ArrowLeft', 'ArrowRight', 'ArrowUp', 'ArrowDown', '+', '=', '-', '_', 'r', 'R', 'Delete', 'Backspace'];

/**
 * The shape preview: the running shape laid out for its N (the leader ringed, ahead to the right),
 * scaled to the little canvas; its label says the shape, N and its extent.
 */
function drawShapePreview() {
  const c = $('shape-preview');
  const ctx = c.getContext('2d');
  const xy = app.pg.shapePreview();
  const n = xy.length / 2;
  let [x0, x1, y0, y1] = [0, 0, 0, 0];
  for (let k = 0; k < n; k++) {
    x0 = Math.min(x0, xy[2 * k]); x1 = Math.max(x1, xy[2 * k]);
    y0 = Math.min(y0, xy[2 * k + 1]); y1 = Math.max(y1, xy[2 * k + 1]);
  }
  const span = Math.max(x1 - x0, y1 - y0, 1e-9);
  const pad = 6;
  const scale = (c.width - 2 * pad) / span;
  const r = Math.max(0.7, Math.min(4, 0.35 * scale * 4 / Math.max(1, Math.sqrt(n) / 2)));
  ctx.clearRect(0, 0, c.width, c.height);
  ctx.fillStyle = '#2a6fdb';
  // +x ahead drawn to the right, +y (left) up; centred.
  const ox = pad + (span - (x1 - x0)) / 2 * scale - x0 * scale;
  const oy = pad + (span - (y1 - y0)) / 2 * scale + y1 * scale;
  for (let k = 0; k < n; k++) {
    const px = ox + xy[2 * k] * scale;
    const py = oy - xy[2 * k + 1] * scale;
    ctx.fillRect(px - r / 2, py - r / 2, r, r);
  }
  ctx.strokeStyle = '#d33';
  ctx.beginPath();
  ctx.arc(ox, oy, Math.max(3, r), 0, 2 * Math.PI);
  ctx.stroke();
  c.setAttribute('aria-label', `The ${app.pg.shapeName()} shape for ${n} AUVs, ${(x1 - x0).toFixed(0)} × ${(y1 - y0).toFixed(0)} m`);
}

/** The scenario's fields show the running values (after a restart, or a refusal). */
function showRunning() {
  const { pg } = app;
  drawShapePreview();
  $('seed').value = pg.seed();
  $('shape').value = pg.shapeName();
  $('tracker').value = pg.trackerName();
  $('agents').value = String(JSON.parse(pg.scenarioCompact()).agents);
  for (const f of ['seed', 'agents', 'custom']) $(`${f}-error`).textContent = '';
}

/**
 * The controls show the running scenario (after a restart of any kind); Compare's side B starts
 * again from it unless `rebuildB` is false (Compare itself restarted side A from side B's start).
 */
export function syncControls(rebuildB = true) {
  if (rebuildB) restartCompare();
  showRunning();
  syncMoving();
  refreshParams();
  resetPanels();
  writeShared(app.pg);
}

export function showAbout() {
  const found = presetList().find(([n]) => n === $('preset').value);
  $('preset-about').textContent = found ? found[1] : '';
}

function pointerXY(ev) {
  const r = $('world').getBoundingClientRect();
  return [ev.clientX - r.left, ev.clientY - r.top];
}

/** The camera's keys (with Alt): + and − zoom about the middle, arrows pan. Returns whether it was one. */
function camera(key) {
  const { pg } = app;
  const c = $('world').getBoundingClientRect();
  const pans = { ArrowLeft: [40, 0], ArrowRight: [-40, 0], ArrowUp: [0, 40], ArrowDown: [0, -40] };
  if (key === '+' || key === '=') pg.zoomAt(c.width / 2, c.height / 2, 1.25);
  else if (key === '-' || key === '_') pg.zoomAt(c.width / 2, c.height / 2, 0.8);
  else if (pans[key]) pg.pan(...pans[key]);
  else return false;
  $('follow').checked = pg.following();
  draw(false);
  return true;
}

/**
 * Two fingers on the canvas pinch-zoom about their midpoint and pan with it; a second finger ends
 * whatever the first was dragging.
 */
const touches = new Map();
let pinch = null;

function pinchState() {
  const [a, b] = [...touches.values()];
  return { mid: [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2], d: Math.hypot(a[0] - b[0], a[1] - b[1]) };
}

function wireCanvas() {
  const { pg } = app;
  const canvas = $('world');
  canvas.addEventListener('pointerdown', (ev) => {
    try { canvas.setPointerCapture(ev.pointerId); } catch { /* a pointer the page cannot capture */ }
    canvas.focus();
    if (ev.pointerType === 'touch') {
      touches.set(ev.pointerId, pointerXY(ev));
      if (touches.size === 2) { pg.pointerUp(); pinch = pinchState(); return; }
      if (touches.size > 2) return;
    }
    $('selection').textContent = pg.pointerDown(...pointerXY(ev));
    $('motion-kind').value = pg.motionKind();
  });
  canvas.addEventListener('pointermove', (ev) => {
    if (touches.has(ev.pointerId)) touches.set(ev.pointerId, pointerXY(ev));
    if (pinch && touches.size === 2) {
      const now = pinchState();
      if (pinch.d > 0 && now.d > 0) pg.zoomAt(...now.mid, now.d / pinch.d);
      pg.pan(now.mid[0] - pinch.mid[0], now.mid[1] - pinch.mid[1]);
      pinch = now;
      draw(false);
      return;
    }
    try { pg.pointerMove(...pointerXY(ev)); } catch (e) { say(String(e.message || e)); }
    // What a press here would do: resize, rotate, move a vertex or an object, or pan.
    if (ev.buttons === 0) canvas.style.cursor = pg.cursorAt(...pointerXY(ev));
  });
  const up = (ev) => {
    touches.delete(ev.pointerId);
    if (pinch) { if (touches.size < 2) pinch = null; return; }
    pg.pointerUp();
    writeShared(pg);
  };
  canvas.addEventListener('pointerup', up);
  canvas.addEventListener('pointercancel', up);
  canvas.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    pg.zoomAt(...pointerXY(ev), Math.exp(-ev.deltaY * 0.0015));
    draw(false);
  }, { passive: false });
  canvas.addEventListener('keydown', (ev) => {
    if (ev.altKey && camera(ev.key)) { ev.preventDefault(); return; }
    if (ev.key === 'Tab' && !ev.shiftKey) {
      const before = $('selection').textContent;
      const now = pg.selectNext();
      // After the last object, let Tab leave the canvas.
      if (before === 'start' && now !== 'start') return;
      $('selection').textContent = now;
      ev.preventDefault();
      return;
    }
    if (ev.key === 'f' || ev.key === 'F') {
      ev.preventDefault();
      failSelected();
      return;
    }
    if (EDIT_KEYS.includes(ev.key)) {
      ev.preventDefault();
      if (attempt(() => pg.key(ev.key, ev.shiftKey))) writeShared(pg);
      $('selection').textContent = pg.describe();
    }
  });
}

/**
 * A control whose change restarts the run: on success the controls follow the new scenario; a
 * refusal of a typed field (`field`: seed, agents, custom) is shown beside it, and the field shows
 * the running value again (the custom points stay, to be mended).
 */
function restartOn(id, event, fn, field) {
  $(id).addEventListener(event, () => {
    if (attempt(fn)) { syncControls(); return; }
    if (!field) return;
    const why = $('message').textContent;
    const keep = field === 'custom' ? $('custom').value : null;
    showRunning();
    if (keep !== null) $('custom').value = keep;
    $(`${field}-error`).textContent = why;
  });
}

export function wire() {
  const { pg } = app;
  wireCanvas();
  $('play').addEventListener('click', () => setPlaying(!clock.playing));
  $('step').addEventListener('click', () => { setPlaying(false); followA(); pg.step(1); app.b?.step(1); });
  restartOn('reset', 'click', () => pg.reset());
  restartOn('seed', 'change', () => pg.setSeed($('seed').value), 'seed');
  restartOn('newseed', 'click', () => pg.setSeed(randomSeed()));
  $('speed').addEventListener('change', () => { clock.speed = Number($('speed').value); });
  const middle = () => { const c = $('world').getBoundingClientRect(); return [c.width / 2, c.height / 2]; };
  $('zoom-in').addEventListener('click', () => { pg.zoomAt(...middle(), 1.5); draw(false); });
  $('zoom-out').addEventListener('click', () => { pg.zoomAt(...middle(), 1 / 1.5); draw(false); });
  $('fit-world').addEventListener('click', () => { pg.fitWorld(); $('follow').checked = false; draw(false); });
  $('follow').addEventListener('change', () => { pg.setFollow($('follow').checked); draw(false); });
  // Scrubbing pauses and takes the run back (or forward) to the tick; it goes on from there.
  $('timeline').addEventListener('input', () => {
    setPlaying(false);
    pg.scrub(Number($('timeline').value));
    app.b?.scrub(Number($('timeline').value));
    resetPanels();
    updateEvents();
    updatePanels();
    draw(true);
  });
  $('preset').addEventListener('change', () => {
    if (attempt(() => pg.loadPreset($('preset').value))) syncControls();
    showAbout();
  });
  $('new-world').addEventListener('click', () => {
    if (attempt(() => pg.loadPreset('sandbox'))) { $('preset').value = 'sandbox'; showAbout(); syncControls(); }
  });
  restartOn('shape', 'change', () => pg.setShape($('shape').value));
  restartOn('custom-apply', 'click', () => pg.setCustomShape($('custom').value), 'custom');
  $('place').addEventListener('click', () => {
    const placing = pg.placedCount() < 0;
    $('place').textContent = placing ? 'Done placing' : 'Place key points';
    $('place').setAttribute('aria-pressed', String(placing));
    if (placing) pg.startPlacing();
    else if (attempt(() => pg.finishPlacing())) syncControls();
  });
  const agents = $('agents');
  $('agents-limit').textContent = `1–${app.LIMITS.agents}`;
  restartOn('agents', 'change', () => {
    const size = () => { const s = JSON.parse(pg.scenarioCompact()); const b = s.bounds; return [b.max[0] - b.min[0], b.max[1] - b.min[1], s.obstacles.length]; };
    const [w0, h0, n0] = size();
    pg.setAgents(agents.value);
    const [w, h, n] = size();
    const walls = n > n0 ? ` Its old edge stays a wall beside the obstacles at it (${n - n0} added), so a wall drawn to the edge still closes the way.` : '';
    // A swarm too large for the world gets a larger one (Scenario::set_agents): say so, or the
    // view's change of scale looks like a zoom.
    if (w !== w0 || h !== h0) {
      queueMicrotask(() => say(`The world grew from ${w0.toFixed(0)} × ${h0.toFixed(0)} m to ${w.toFixed(0)} × ${h.toFixed(0)} m to hold ${agents.value.trim()} AUVs: each has a square of 3 hull radii to start in, and the formation fits at the start and, turned any way, at the goal (the edge is a wall); the obstacles and the goal stay where they were.${walls}`));
    }
  }, 'agents');
  restartOn('tracker', 'change', () => pg.setTracker($('tracker').value));
  document.querySelectorAll('[data-add]').forEach((b) => b.addEventListener('click', () => {
    attempt(() => { $('selection').textContent = pg.addObstacle(b.dataset.add); });
    writeShared(pg);
  }));
  document.querySelectorAll('[data-key]').forEach((b) => b.addEventListener('click', () => {
    if (!pg.describe()) { say('Select an obstacle first (click it, or Select next).'); return; }
    if (attempt(() => pg.key(b.dataset.key, false))) writeShared(pg);
  }));
  $('select-next').addEventListener('click', () => {
    $('selection').textContent = pg.selectNext();
    $('motion-kind').value = pg.motionKind();
  });
  $('delete').addEventListener('click', () => {
    attempt(() => pg.key('Delete', false));
    $('selection').textContent = pg.describe();
    writeShared(pg);
  });
  document.querySelectorAll('[data-overlay]').forEach((c) => c.addEventListener('change', () => {
    attempt(() => pg.setOverlay(c.dataset.overlay, c.checked));
    draw(false);
  }));
  $('paper-values').addEventListener('click', () => { attempt(() => pg.paperParams()); refreshParams(); writeShared(pg); });
  wireSharing();
  wireMoving();
  wireFigures();
  wireCompare(() => syncControls(false));
  wireTrials();
  window.addEventListener('resize', layout);
}

function wireSharing() {
  const { pg } = app;
  $('copy-link').addEventListener('click', async () => {
    await writeShared(pg);
    if (!link.fits) {
      say(`This run is too large for a link (${Math.ceil(link.length / 1024)} KB compressed, at most ${LINK_CAP / 1024} KB): use Export run with edits (or Export JSON for the world as edited) and share the file instead.`);
      return;
    }
    try { await navigator.clipboard.writeText(location.href); say('Link copied.'); } catch { say(`Link: ${location.href}`); }
  });
  $('export-json').addEventListener('click', () => download('shoal-scenario.json', pg.scenarioJson(), 'application/json'));
  // The run as a link carries it (the scenario at tick 0 and every edit): Import JSON opens it.
  $('export-run').addEventListener('click', () => download('shoal-run.json', pg.linkJson(), 'application/json'));
  $('export-svg').addEventListener('click', () => download('shoal-view.svg', pg.exportSvg(), 'image/svg+xml'));
  $('export-csv').addEventListener('click', () => download('shoal-metrics.csv', pg.metricsCsv(), 'text/csv'));
  $('export-trace').addEventListener('click', () => download('shoal-trajectories.csv', pg.trajectoryCsv(), 'text/csv'));
  $('export-png').addEventListener('click', () => $('world').toBlob((b) => download('shoal-view.png', b, 'image/png')));
  $('import-json').addEventListener('change', async (ev) => {
    const f = ev.target.files[0];
    if (!f) return;
    // Refused by its size before it is read (the CLI's cap too).
    const cap = app.LIMITS.file_bytes;
    if (f.size > cap) {
      ev.target.value = '';
      say(`Import refused, the running scenario stays: ${f.name} is larger than a scenario file may be (${cap / 2 ** 20} MiB).`);
      return;
    }
    const text = await f.text();
    ev.target.value = '';
    let open = null;
    try { open = await vetted(text, 'This file'); } catch (e) { say(`Import refused, the running scenario stays: ${e.message || e}`); return; }
    if (open === null) { say('Import not opened: the running scenario stays.'); return; }
    if (attempt(() => pg.loadJson(open))) syncControls();
    else say(`Import refused, the running scenario stays: ${$('message').textContent}`);
  });
}
