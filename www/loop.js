// The loop: fixed ticks on the clock (the frame rate never changes a run), the world drawn every
// frame, the plot and text panels a few times a second.
import { $, app, fatal } from './engine.js';
import { updateEvents, updatePanels } from './panels.js';

const TICKS_PER_SECOND = 60;
/** Most ticks one frame runs, so a long pause or a top speed never freezes the page. */
const MAX_TICKS_PER_FRAME = 2000;

export const clock = { playing: false, speed: 1, acc: 0, last: 0, frame: 0 };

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
export const canvases = { world: null, plot: null, plotW: 0, plotH: 0 };

export function layout() {
  const stage = document.querySelector('.stage');
  const w = Math.max(280, Math.floor(stage.clientWidth));
  const h = Math.round(w * 0.6);
  canvases.world = fitCanvas($('world'), w, h);
  app.pg.resize(w, h);
  canvases.plotW = w;
  canvases.plotH = Math.max(200, Math.round(w * 0.32));
  canvases.plot = fitCanvas($('plot'), canvases.plotW, canvases.plotH);
  draw(true);
}

export function draw(plot) {
  app.pg.draw(canvases.world);
  if (plot) app.pg.drawPlot(canvases.plot, canvases.plotW, canvases.plotH);
}

function tick(now) {
  if ($('fatal').hidden === false) return;
  try {
    const dt = Math.min(0.1, (now - clock.last) / 1000);
    clock.last = now;
    if (clock.playing) {
      clock.acc += dt * TICKS_PER_SECOND * clock.speed;
      const n = Math.min(MAX_TICKS_PER_FRAME, Math.floor(clock.acc));
      clock.acc -= n;
      if (n > 0 && app.pg.step(n) < n) setPlaying(false);
    }
    clock.frame++;
    const slow = clock.frame % 6 === 0 || !clock.playing;
    draw(slow);
    updateEvents();
    // Text panels at 10 Hz: enough to read, and no layout work in most frames.
    if (slow) updatePanels();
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
