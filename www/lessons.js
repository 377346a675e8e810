// The Lessons panel: a lesson (from lessons.json, data a teacher can extend) walks a class through
// the paper step by step. A step loads its preset, says what to watch and what to try, and notices
// when it is done (its condition, `lesson-check.js`, checked at the panels' rate); a link
// `?lesson=ID&step=N` opens a step directly.
import { $, app, attempt, say, state } from './engine.js';
import { holds, lessonsFault } from './lesson-check.js';
import { presetList } from './pkg/shoal.js';

/** The lessons, the open one and step, the events seen since the step opened, the steps done. */
const now = { lessons: [], lesson: null, step: -1, events: [], seen: 0, tick: 0, done: new Set(), restart: null };

/** The run as the conditions read it. */
function runNow() {
  const { pg, S } = app;
  const s = state();
  const n = s[S.EVENTS];
  // A restart or a scrub back: the run's events are read again (what was seen stays seen).
  if (s[S.TICK] < now.tick || n < now.seen) now.seen = 0;
  now.tick = s[S.TICK];
  for (let k = now.seen; k < n; k++) now.events.push(JSON.parse(pg.event(k)));
  now.seen = n;
  const overlays = new Set(Array.from(document.querySelectorAll('[data-overlay]:checked'), (c) => c.dataset.overlay));
  return {
    events: now.events,
    phase: app.PHASES[s[S.PHASE]],
    outcome: app.OUTCOMES[s[S.OUTCOME]],
    tracker: pg.trackerName(),
    params: JSON.parse(pg.paramsJson()),
    overlays,
    compare: app.b !== null,
    edits: pg.recordedEdits(),
  };
}

function lessonUrl() {
  const u = new globalThis.URL(location.href);
  if (now.lesson) {
    u.searchParams.set('lesson', now.lesson.id);
    u.searchParams.set('step', String(now.step + 1));
  } else {
    u.searchParams.delete('lesson');
    u.searchParams.delete('step');
  }
  history.replaceState(null, '', u);
}

function render() {
  const l = now.lesson;
  $('lesson-step').hidden = !l;
  if (!l) return;
  const s = l.steps[now.step];
  $('lesson-title').textContent = `Step ${now.step + 1} of ${l.steps.length}: ${s.title}`;
  $('lesson-watch').textContent = s.watch;
  $('lesson-try').textContent = s.try;
  const done = now.done.has(now.step);
  $('lesson-status').textContent = done ? `Done ✓ ${s.well_done}` : 'Not done yet.';
  $('lesson-status').dataset.done = String(done);
  $('lesson-progress').textContent = `${now.done.size} of ${l.steps.length} steps done`;
  $('lesson-prev').disabled = now.step === 0;
  $('lesson-next').disabled = now.step === l.steps.length - 1;
  $('lesson-next').classList.toggle('primary', done);
}

/** Opens step `k` of the open lesson: its preset, tracker and parameters, from tick 0. */
function openStep(k) {
  const l = now.lesson;
  now.step = Math.max(0, Math.min(l.steps.length - 1, k));
  const s = l.steps[now.step];
  const { pg } = app;
  const ok = attempt(() => {
    pg.loadPreset(s.preset);
    if (s.tracker) pg.setTracker(s.tracker);
    for (const [name, v] of Object.entries(s.params || {})) pg.setParam(name, String(v));
  });
  $('preset').value = s.preset;
  now.restart?.();
  if (!ok) say(`This step's settings were refused: ${$('message').textContent}`);
  now.events = [];
  now.seen = 0;
  lessonUrl();
  render();
}

function openLesson(id, step) {
  now.lesson = now.lessons.find((l) => l.id === id) || null;
  now.done = new Set();
  $('lesson').value = now.lesson ? now.lesson.id : '';
  if (now.lesson) openStep(step);
  else { lessonUrl(); render(); }
}

/** At the panels' rate: is the open step done now? */
export function checkLesson() {
  const l = now.lesson;
  if (!l || now.done.has(now.step)) return;
  if (holds(l.steps[now.step].done, runNow())) {
    now.done.add(now.step);
    render();
  }
}

/**
 * Loads the lessons and opens the one a link names. `restarted` runs after a step restarts the run
 * (the controls follow the new scenario).
 */
export async function startLessons(restarted) {
  now.restart = restarted;
  let file;
  try {
    file = await (await fetch(new globalThis.URL('./lessons.json', import.meta.url))).json();
  } catch (e) {
    $('lesson-error').textContent = `lessons.json could not be read: ${e.message || e}`;
    return;
  }
  const fault = lessonsFault(file, presetList().map(([n]) => n));
  if (fault) { $('lesson-error').textContent = `lessons.json: ${fault}`; return; }
  now.lessons = file.lessons;
  $('lesson').append(...now.lessons.map((l) => new Option(l.title, l.id)));
  $('lesson').addEventListener('change', () => openLesson($('lesson').value, 0));
  $('lesson-prev').addEventListener('click', () => openStep(now.step - 1));
  $('lesson-next').addEventListener('click', () => openStep(now.step + 1));
  $('lesson-start').addEventListener('click', () => openStep(now.step));
  const q = new URLSearchParams(location.search);
  if (q.has('lesson')) {
    const id = q.get('lesson');
    if (!now.lessons.some((l) => l.id === id)) { $('lesson-error').textContent = `lesson: no lesson "${id}"; the lessons are ${now.lessons.map((l) => l.id).join(', ')}`; return; }
    const step = Number.parseInt(q.get('step') || '1', 10);
    openLesson(id, Number.isFinite(step) ? step - 1 : 0);
  }
}
