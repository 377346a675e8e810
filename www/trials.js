// The Trials panel: many seeds of the running scenario, or random worlds, in a Web Worker
// (trials-worker.js) with a progress bar and Cancel; then the success rate, the ticks-to-arrive
// histogram and the min-clearance distribution, the statistics as `shoal trials` prints them, the
// results hash (the CLI prints the same for the same seeds) and a CSV export.
import { $, app } from './engine.js';
import { download } from './share.js';
import { trialsSummary } from './pkg/shoal.js';

/** The last batch: its header line and runs (JSON lines), and whether it is whole. */
export const results = { header: '', lines: [], done: false, count: 0 };
let worker = null;

const COLUMNS = ['seed', 'outcome', 'ticks', 'collisions', 'auv_contacts', 'min_clearance', 'max_final_error',
  'form_ticks', 'mean_error', 'min_separation', 'overlap', 'reason'];

function busy(on) {
  $('trials-run').disabled = on;
  $('trials-cancel').disabled = !on;
  $('trials-csv').disabled = on || !results.done;
}

function stop(status) {
  worker?.terminate();
  worker = null;
  busy(false);
  $('trials-status').textContent = status;
}

/** Bars of `values` in `bins` over [lo, hi] in the box (x, y, w, h) of the context, titled. */
function histogram(ctx, [x, y, w, h], values, title, unit) {
  ctx.fillStyle = '#222';
  ctx.font = '11px system-ui, sans-serif';
  ctx.fillText(title, x, y + 10);
  if (values.length === 0) { ctx.fillText('(none)', x, y + 30); return; }
  // (Loops, not Math.min(...values): a batch may hold a million runs, past any argument list.)
  let [lo, hi] = [Infinity, -Infinity];
  for (const v of values) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  const bins = 16;
  const counts = new Array(bins).fill(0);
  for (const v of values) counts[Math.min(bins - 1, Math.floor(((v - lo) / (hi - lo || 1)) * bins))]++;
  const top = counts.reduce((a, b) => Math.max(a, b), 0);
  const [px, py, pw, ph] = [x, y + 16, w, h - 32];
  ctx.fillStyle = '#1f5fd6';
  counts.forEach((c, i) => {
    const bh = (c / top) * ph;
    ctx.fillRect(px + (i * pw) / bins + 1, py + ph - bh, pw / bins - 2, bh);
  });
  ctx.fillStyle = '#444';
  ctx.fillText(`${lo.toFixed(unit === 'ticks' ? 0 : 2)}`, px, py + ph + 12);
  const right = `${hi.toFixed(unit === 'ticks' ? 0 : 2)} ${unit}`;
  ctx.fillText(right, px + pw - ctx.measureText(right).width, py + ph + 12);
}

function plot(runs) {
  const canvas = $('trials-plot');
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth || 300;
  const h = 260;
  canvas.width = Math.round(w * dpr);
  canvas.height = Math.round(h * dpr);
  canvas.style.height = `${h}px`;
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, w, h);
  const arrived = runs.filter((r) => r.outcome === 'arrived');
  const rate = runs.length ? arrived.length / runs.length : 0;
  ctx.fillStyle = '#222';
  ctx.font = '11px system-ui, sans-serif';
  ctx.fillText(`success rate ${(100 * rate).toFixed(1)} % (${arrived.length} of ${runs.length})`, 8, 14);
  ctx.fillStyle = '#e3e3e3';
  ctx.fillRect(8, 20, w - 16, 10);
  ctx.fillStyle = '#2e7d32';
  ctx.fillRect(8, 20, (w - 16) * rate, 10);
  histogram(ctx, [8, 40, w - 16, 105], arrived.map((r) => r.ticks), 'ticks to arrive', 'ticks');
  const clear = runs.map((r) => r.min_clearance).filter((c) => c !== null);
  histogram(ctx, [8, 150, w - 16, 105], clear, 'min clearance per run', 'm');
}

function finish() {
  const text = [results.header, ...results.lines].join('\n') + '\n';
  let summary;
  try { summary = JSON.parse(trialsSummary(text)); } catch (e) { stop(''); $('trials-error').textContent = String(e.message || e); return; }
  results.done = true;
  results.hash = summary.hash;
  $('trials-text').textContent = `${JSON.parse(results.header).title}\n${summary.text}results hash: ${summary.hash}`;
  plot(results.lines.map((l) => JSON.parse(l)));
  stop(`done: ${results.lines.length} runs`);
}

function start() {
  const count = Number($('trials-count').value.trim());
  $('trials-error').textContent = '';
  if (!Number.isInteger(count) || count < 1) {
    $('trials-error').textContent = `trials.count: must be a whole number of runs, at least 1, got ${JSON.stringify($('trials-count').value)}`;
    return;
  }
  worker?.terminate();
  worker = new Worker(new globalThis.URL('./trials-worker.js', import.meta.url), { type: 'module' });
  Object.assign(results, { header: '', lines: [], done: false, count });
  $('trials-progress').value = 0;
  $('trials-status').textContent = 'running…';
  busy(true);
  worker.onmessage = ({ data }) => {
    if (data.error) { stop(''); $('trials-error').textContent = data.error; return; }
    if (data.header) results.header = data.header;
    if (data.lines) {
      results.lines.push(...data.lines);
      $('trials-progress').value = results.lines.length / count;
      $('trials-status').textContent = `${results.lines.length} of ${count} runs`;
    }
    if (data.done) finish();
  };
  worker.postMessage({
    json: app.pg.scenarioCompact(),
    worlds: $('trials-of').value === 'worlds',
    first: $('trials-first').value.trim(),
    count,
  });
}

function csv() {
  const rows = results.lines.map((l) => {
    const r = JSON.parse(l);
    return COLUMNS.map((c) => (r[c] === null ? 'inf' : String(r[c]))).join(',');
  });
  download('shoal-trials.csv', `${COLUMNS.join(',')}\n${rows.join('\n')}\n`, 'text/csv');
}

export function wireTrials() {
  $('trials-run').addEventListener('click', start);
  $('trials-cancel').addEventListener('click', () => stop(`cancelled after ${results.lines.length} of ${results.count} runs`));
  $('trials-csv').addEventListener('click', csv);
}
