// What the page shows of the run: the phase banner and log (every event, each frame), the metrics
// and the Learn panel (formulas 1–4 and the PSO update with live values).
import { $, app, say, state } from './engine.js';

/** Events shown so far, and the ticks each phase took (from the phase changes). */
const seen = { events: 0, phaseTicks: [], phaseStart: 0, refused: '' };

/** Forgets what was shown (after a restart). */
export function resetPanels() {
  seen.events = 0;
  seen.phaseTicks = [];
  seen.phaseStart = 0;
  $('log').replaceChildren();
}

function fmt(v, d = 2) { return Number.isFinite(v) ? v.toFixed(d) : '—'; }
function vec(s, k) { return `(${fmt(s[k], 2)}, ${fmt(s[k + 1], 2)})`; }
function len(s, k) { return Math.hypot(s[k], s[k + 1]); }

/** Notes the banner shows too: who failed, who leads now, an obstacle that ran into an AUV. */
const NEWS = ['failed', 'new_leader', 'run_into'];

/** New events go to the phase log and the banner (cheap: only when the count grew). */
export function updateEvents() {
  const s = state();
  const { S } = app;
  const n = s[S.EVENTS];
  for (let k = seen.events; k < n; k++) {
    const e = JSON.parse(app.pg.event(k));
    const li = document.createElement('li');
    li.textContent = `t=${e.tick} ${e.change ? e.phase : 'note'}: ${e.why}`;
    li.dataset.kind = e.reason.kind;
    $('log').append(li);
    if (!e.change && NEWS.includes(e.reason.kind)) {
      const b = $('banner');
      b.textContent = `${app.PHASES[s[S.PHASE]]} — ${e.why}`;
    }
    if (e.change) {
      const pt = seen.phaseTicks;
      if (pt.length) pt[pt.length - 1][1] = e.tick - seen.phaseStart;
      pt.push([e.phase, 0]);
      seen.phaseStart = e.tick;
      const b = $('banner');
      b.dataset.phase = e.phase;
      b.textContent = `${e.phase} — ${e.why}`;
    }
  }
  seen.events = n;
  const pt = seen.phaseTicks;
  if (pt.length) pt[pt.length - 1][1] = s[S.TICK] - seen.phaseStart;
}

/** Every path length up to 8 AUVs; beyond, min, median and max (the full list expands below). */
function pathSummary(lengths) {
  const open = $('paths-all').open;
  if (open) $('paths-list').textContent = Array.from(lengths, (l, i) => `${i + 1}: ${l.toFixed(1)}`).join('  ') + ' m';
  if (lengths.length <= 8) return Array.from(lengths, (l) => l.toFixed(1)).join(' ') + ' m';
  // A typed array sorts by value natively (a JS array with a comparator took most of this
  // panel's time at 10,000 AUVs).
  const sorted = lengths.slice().sort();
  const mid = sorted[Math.floor(sorted.length / 2)];
  return `min ${sorted[0].toFixed(1)}, median ${mid.toFixed(1)}, max ${sorted[sorted.length - 1].toFixed(1)} m over ${lengths.length} AUVs`;
}

/** The timeline slider follows the run (not while it is being dragged). */
function syncTimeline(tick) {
  const t = $('timeline');
  const [lo, hi] = app.pg.timelineSpan();
  t.min = String(lo);
  t.max = String(hi);
  if (!t.matches(':active')) t.value = String(tick);
  $('timeline-out').textContent = t.value;
}

export function updatePanels() {
  const s = state();
  const { S, pg } = app;
  syncTimeline(s[S.TICK]);
  const phase = app.PHASES[s[S.PHASE]];
  const m = [
    ['tick', `${s[S.TICK]} (${phase}, ${s[S.PHASE_TICKS]} ticks in it)`],
    ['outcome', app.OUTCOMES[s[S.OUTCOME]]],
    ['max / mean tracking error', `${fmt(s[S.MAX_ERROR], 3)} / ${fmt(s[S.MEAN_ERROR], 3)} m`],
    ['formation error', `${fmt(s[S.FORMATION_ERROR], 3)} m`],
    ['min clearance now / run', `${fmt(s[S.CLEARANCE])} / ${fmt(s[S.RUN_CLEARANCE])} m`],
    ['min separation now / run', `${fmt(s[S.SEPARATION])} / ${fmt(s[S.RUN_SEPARATION])} m`],
    ['collisions', `${s[S.COLLISIONS]} AUV-ticks`],
    ['path lengths', pathSummary(pg.pathLengths())],
    ['ticks per phase', seen.phaseTicks.map(([p, t]) => `${p} ${t}`).join(', ')],
    ['trajectory hash', pg.hashHex()],
    ['edits recorded', `${pg.recordedEdits()} (the link carries them)`],
  ];
  const refused = pg.replayRefused();
  if (refused && refused !== seen.refused) { seen.refused = refused; say(`The link's run: ${refused}`); }
  fill($('metrics'), m, (dl) => {
    dl.append(document.createElement('dt'), document.createElement('dd'));
  }, (dl, k, [name, v]) => { dl.children[2 * k].textContent = name; dl.children[2 * k + 1].textContent = v; });
  const d = s[S.NEAREST_D];
  const q = s[S.Q_STAR];
  const w = s[S.WATCH];
  const lines = [
    `Algorithm 2 — ${pg.algorithmStep()}`,
    `Leader key point ${vec(s, S.LEADER)} m; nearest obstacle ${d < 0 ? 'beyond 2(Q*+h)' : `${fmt(d)} m (hull)`} ${d >= 0 && d <= q ? '≤' : '>'} Q* = ${fmt(q, 1)} m`,
    `(2) U_att = ½ξρ² (bounded beyond d*) = ${fmt(s[S.U_ATT], 2)};  F_att = ${vec(s, S.F_ATT)}, |F_att| = ${fmt(len(s, S.F_ATT))}`,
    `(3) U_rep = ½η(1/D − 1/Q*)² = ${fmt(s[S.U_REP], 3)};  F_rep = ${vec(s, S.F_REP)}, |F_rep| = ${fmt(len(s, S.F_REP))}`,
    `(1) F = F_att + F_rep = ${vec(s, S.F)};  (4) Tar_k(n) = Tar_k(n−1) + step·F/|F|`,
    `PSO, AUV ${w + 1} (hover an AUV): v ← w·v ${vec(s, S.TERMS)} + c1·r1⊙(pbest − x) ${vec(s, S.TERMS + 2)} + c2·r2⊙(Tar − x) ${vec(s, S.TERMS + 4)} + k_rep·F_rep ${vec(s, S.TERMS + 6)}`,
  ];
  fill($('learn'), lines, (box) => box.append(document.createElement('p')),
    (box, k, t) => { box.children[k].textContent = t; });
}

/** Updates a panel's text in place (nodes made once), touching only what changed. */
function fill(box, rows, make, set) {
  while (box.children.length < rows.length * (box.tagName === 'DL' ? 2 : 1)) make(box);
  rows.forEach((row, k) => {
    const key = JSON.stringify(row);
    if (box.dataset[`r${k}`] !== key) { set(box, k, row); box.dataset[`r${k}`] = key; }
  });
}
