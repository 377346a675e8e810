// Compare: side B beside side A, from the same seed and world at tick 0, differing in the tracker,
// one parameter, or the guidance (the engine's `session/compare.rs`). The loop steps both in
// lockstep and B makes A's edits at the same ticks; the plot draws both runs' errors (B dashed)
// and the table has a column each.
import { $, app, say, state } from './engine.js';
import { layout } from './loop.js';

/** B's value when the kind changes: the other tracker, a parameter to try, nothing. */
const DEFAULT_VALUE = {
  tracker: () => (app.pg.trackerName() === 'pso' ? 'som' : 'pso'),
  param: () => 'w=0.9',
  guidance: () => '',
};

function fmt(v, d = 2) { return Number.isFinite(v) ? v.toFixed(d) : '—'; }

/** The table's rows: a name and what it reads from a side. */
const ROWS = [
  ['tick', (s) => String(s[app.S.TICK])],
  ['phase', (s) => app.PHASES[s[app.S.PHASE]]],
  ['outcome', (s) => app.OUTCOMES[s[app.S.OUTCOME]]],
  ['max / mean tracking error (m)', (s) => `${fmt(s[app.S.MAX_ERROR], 3)} / ${fmt(s[app.S.MEAN_ERROR], 3)}`],
  ['min clearance, run (m)', (s) => fmt(s[app.S.RUN_CLEARANCE])],
  ['min separation, run (m)', (s) => fmt(s[app.S.RUN_SEPARATION])],
  ['collisions (AUV-ticks)', (s) => String(s[app.S.COLLISIONS])],
  ['total path length (m)', (s, pg) => fmt(Array.from(pg.pathLengths()).reduce((a, b) => a + b, 0), 1)],
  ['trajectory hash', (s, pg) => pg.hashHex()],
];

/** Builds side B from side A as it is now, and starts both again at tick 0. Returns whether it could. */
function build() {
  const { pg } = app;
  let b;
  try {
    b = pg.compareSide($('compare-kind').value, $('compare-value').value);
  } catch (e) {
    $('compare-error').textContent = String(e.message || e);
    return false;
  }
  $('compare-error').textContent = '';
  app.b?.free();
  app.b = b;
  const [la, lb] = b.compareLabels(pg);
  $('caption-a').textContent = `A: ${la}`;
  $('caption-b').textContent = `B: ${lb}`;
  return true;
}

function show(on) {
  $('compare').setAttribute('aria-pressed', String(on));
  $('compare').textContent = on ? 'Stop comparing' : 'Compare';
  $('view-b').hidden = !on;
  $('caption-a').hidden = !on;
  $('compare-table').hidden = !on;
  layout();
}

/** Turns Compare on (both sides from tick 0: side A restarts) or off. Returns whether A restarted. */
export function setCompare(on) {
  if (on) {
    // (Side A starts again from its world as edited, and side B from that: both at tick 0.)
    if (!build()) return false;
    app.pg.reset();
    build();
  } else {
    app.b?.free();
    app.b = null;
  }
  show(on);
  return on;
}

/** After side A restarted (a preset, a seed, a shape…): side B again from its new scenario. */
export function restartCompare() {
  if (app.b && !build()) setCompare(false);
}

let lastRefusal = '';
/** Before a frame's ticks: B makes A's new edits (a refusal is said once). */
export function followA() {
  if (!app.b) return;
  const why = app.b.follow(app.pg);
  if (why && why !== lastRefusal) say(why);
  lastRefusal = why;
}

/** The table, a column each (at the panels' rate). */
export function updateCompare() {
  if (!app.b) return;
  const sa = Array.from(state());
  const sb = Array.from(state(app.b));
  const body = $('compare-table').tBodies[0];
  if (body.rows.length !== ROWS.length) {
    body.replaceChildren(...ROWS.map(([name]) => {
      const tr = document.createElement('tr');
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = name;
      tr.append(th, document.createElement('td'), document.createElement('td'));
      return tr;
    }));
  }
  ROWS.forEach(([, read], k) => {
    body.rows[k].cells[1].textContent = read(sa, app.pg);
    body.rows[k].cells[2].textContent = read(sb, app.b);
  });
}

/** The kind and value fields; `restarted` runs after Compare restarted side A. */
export function wireCompare(restarted) {
  $('compare-kind').addEventListener('change', () => {
    const kind = $('compare-kind').value;
    $('compare-value').value = DEFAULT_VALUE[kind]();
    $('compare-value').disabled = kind === 'guidance';
    if (app.b && setCompare(true)) restarted();
  });
  $('compare').addEventListener('click', () => { if (setCompare(!app.b)) restarted(); });
  $('compare-value').addEventListener('change', () => { if (app.b && setCompare(true)) restarted(); });
}
