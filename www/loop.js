// The loop: fixed ticks on the clock (the frame rate never changes a run), the world drawn every
// frame, the plot and text panels a few times a second.
import { $, app, fatal } from './engine.js';
import { updateEvents, updatePanels } from './panels.js';
import { followA, updateCompare } from './compare.js';
import { checkLesson } from './lessons.js';

const TICKS_PER_SECOND = 60;
/** Most ticks one frame runs, so a long pause or a top speed never freezes the page. */
const MAX_TICKS_PER_FRAME = 2000;

/**
 * The engine's share of a frame, ms: ticks beyond it wait for the next frame, so input, buttons and
 * the banner keep answering at any size of world. When the chosen speed needs more, the run goes
 * slower than real time and the page says so beside the speed control.
 */
const STEP_BUDGET_MS = 16;

export const clock = { playing: false, speed: 1, acc: 0, last: 0, frame: 0, msPerTick: 0, rate: 0, behind: false };

export function setPlaying(on) {
  clock.playing = on;
  $('play').textContent = on ? 'Pause' : 'Play';
  $('play').setAttribute('aria-pressed', String(on));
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

/** The canvases' contexts and the plot's size in CSS pixels. */
export const canvases = { world: null, worldB: null, plot: null, plotW: 0, plotH: 0 };

export function layout() {
  const stage = document.querySelector('.stage');
  const full = Math.max(280, Math.floor(stage.clientWidth));
  // Compare: the two sides share the stage's width (8 px apart).
  const w = app.b ? Math.max(140, Math.floor((full - 8) / 2)) : full;
  // As large as the screen allows: the stage's width, and no taller than the window below the
  // header (the world is fitted inside, so a wide screen shows it whole without scrolling).
  const room = window.innerHeight - (stage.getBoundingClientRect().top + window.scrollY) - 16;
  const h = Math.max(200, Math.min(Math.round(w * 0.6), Math.floor(room)));
  canvases.world = fitCanvas($('world'), w, h);
  app.pg.resize(w, h);
  if (app.b) {
    canvases.worldB = fitCanvas($('world-b'), w, h);
    app.b.resize(w, h);
  }
  canvases.plotW = full;
  canvases.plotH = Math.max(200, Math.round(full * 0.32));
  canvases.plot = fitCanvas($('plot'), canvases.plotW, canvases.plotH);
  draw(true);
}

export function draw(plot) {
  app.pg.draw(canvases.world);
  if (app.b) app.b.draw(canvases.worldB);
  if (!plot) return;
  if (app.b) app.pg.drawComparePlot(app.b, canvases.plot, canvases.plotW, canvases.plotH);
  else app.pg.drawPlot(canvases.plot, canvases.plotW, canvases.plotH);
}

function tick(now) {
  if ($('fatal').hidden === false) return;
  try {
    const dt = Math.min(0.1, (now - clock.last) / 1000);
    clock.last = now;
    // Compare: side B makes side A's new edits before any tick of this frame.
    followA();
    if (clock.playing) {
      clock.acc += dt * TICKS_PER_SECOND * clock.speed;
      const want = Math.min(MAX_TICKS_PER_FRAME, Math.floor(clock.acc));
      // As many ticks as the budget affords at the measured cost (one, to measure, at first).
      const afford = clock.msPerTick > 0 ? Math.max(1, Math.floor(STEP_BUDGET_MS / clock.msPerTick)) : 1;
      const n = Math.min(want, afford);
      // Behind: the debt is dropped, not caught up in a burst later.
      clock.acc = want > n ? 0 : clock.acc - n;
      clock.behind = want > n;
      if (n > 0) {
        const t0 = performance.now();
        // Compare: side B the same ticks (lockstep); the run stops when both have ended.
        const ran = Math.max(app.pg.step(n), app.b ? app.b.step(n) : 0);
        const ms = (performance.now() - t0) / Math.max(1, ran);
        clock.msPerTick = clock.msPerTick > 0 ? 0.8 * clock.msPerTick + 0.2 * ms : ms;
        if (ran < n) setPlaying(false);
      }
      if (dt > 0) clock.rate = 0.9 * clock.rate + 0.1 * (n / dt);
    } else {
      clock.behind = false;
    }
    clock.frame++;
    const slow = clock.frame % 6 === 0 || !clock.playing;
    draw(slow);
    updateEvents();
    // Text panels at 10 Hz: enough to read, and no layout work in most frames.
    if (slow) {
      updatePanels();
      updateCompare();
      checkLesson();
      $('speed-note').textContent = clock.behind
        ? `slower than real time: ${(clock.rate / TICKS_PER_SECOND).toFixed(2)}× (the engine needs ${clock.msPerTick.toFixed(1)} ms a tick)`
        : '';
    }
  } catch (e) {
    setPlaying(false);
    fatal(e);
    return;
  }
  requestAnimationFrame(tick);
}

export function startLoop() {
  clock.last = performance.now();
  requestAnimationFrame(tick);
}
