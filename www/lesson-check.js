// The lessons file's form and its conditions, apart from the page so node tests read it too.
//
// A condition is an object with one key:
//   {"event": KIND, "what"?: W}   an event of that reason kind since the step opened (`what` for
//                                 `converged`: formed, line_formed, restored)
//   {"phase": P}                  the run is in phase P (forming, tracking, line, stalled, …)
//   {"outcome": O}                the run ended so (arrived, stalled, timeout, unreachable)
//   {"tracker": T}                the tracker is T (pso, som, som-exclusive)
//   {"param": NAME, "not": V}     the parameter differs from V;  {"param": NAME, "is": V} equals V
//   {"overlay": NAME}             that overlay is on
//   {"compare": true}             Compare is on
//   {"edited": true}              the run has a recorded edit
//   {"all": [C, …]}, {"any": [C, …]}

const KEYS = ['event', 'phase', 'outcome', 'tracker', 'param', 'overlay', 'compare', 'edited', 'all', 'any'];
const EXTRA = { event: ['what'], param: ['not', 'is'] };

/** The first fault of a condition, as `path: what is wrong`, or '' when it is well formed. */
export function conditionFault(c, path) {
  if (c === null || typeof c !== 'object' || Array.isArray(c)) return `${path}: must be an object with one of ${KEYS.join(', ')}`;
  const main = Object.keys(c).filter((k) => KEYS.includes(k));
  if (main.length !== 1) return `${path}: must have exactly one of ${KEYS.join(', ')}, got ${JSON.stringify(Object.keys(c))}`;
  const [k] = main;
  const stray = Object.keys(c).find((x) => x !== k && !(EXTRA[k] || []).includes(x));
  if (stray) return `${path}.${stray}: unknown member beside "${k}"`;
  if (k === 'all' || k === 'any') {
    if (!Array.isArray(c[k]) || c[k].length === 0) return `${path}.${k}: must be a list of conditions`;
    for (let i = 0; i < c[k].length; i++) {
      const f = conditionFault(c[k][i], `${path}.${k}[${i}]`);
      if (f) return f;
    }
    return '';
  }
  if (k === 'compare' || k === 'edited') return c[k] === true ? '' : `${path}.${k}: must be true`;
  if (typeof c[k] !== 'string' || !c[k]) return `${path}.${k}: must be a name`;
  if (k === 'param' && !('not' in c) && !('is' in c)) return `${path}: a param condition needs "not" or "is"`;
  return '';
}

/** The first fault of a lessons file (parsed), as `path: what is wrong`, or ''. */
export function lessonsFault(file, presets) {
  if (!file || !Array.isArray(file.lessons)) return 'lessons: must be a list';
  const ids = new Set();
  for (let i = 0; i < file.lessons.length; i++) {
    const l = file.lessons[i];
    const at = `lessons[${i}]`;
    if (typeof l?.id !== 'string' || !/^[a-z0-9-]+$/.test(l.id)) return `${at}.id: must be lower-case letters, digits and -`;
    if (ids.has(l.id)) return `${at}.id: "${l.id}" is taken`;
    ids.add(l.id);
    if (typeof l.title !== 'string') return `${at}.title: must be text`;
    if (!Array.isArray(l.steps) || l.steps.length === 0) return `${at}.steps: must be a list of steps`;
    for (let k = 0; k < l.steps.length; k++) {
      const s = l.steps[k];
      const sp = `${at}.steps[${k}]`;
      for (const f of ['title', 'preset', 'watch', 'try', 'well_done']) if (typeof s?.[f] !== 'string') return `${sp}.${f}: must be text`;
      if (!presets.includes(s.preset)) return `${sp}.preset: "${s.preset}" is not a preset (${presets.join(', ')})`;
      if (s.params !== undefined && (typeof s.params !== 'object' || Array.isArray(s.params))) return `${sp}.params: must be an object of name: value`;
      const f = conditionFault(s.done, `${sp}.done`);
      if (f) return f;
    }
  }
  return '';
}

/**
 * Whether condition `c` holds for `run`: {events: [{reason: {kind, what?}}], phase, outcome, tracker,
 * params: {name: value}, overlays: Set, compare, edits}.
 */
export function holds(c, run) {
  if (c.all) return c.all.every((x) => holds(x, run));
  if (c.any) return c.any.some((x) => holds(x, run));
  if (c.event) return run.events.some((e) => e.reason.kind === c.event && (c.what === undefined || e.reason.what === c.what));
  if (c.phase) return run.phase === c.phase;
  if (c.outcome) return run.outcome === c.outcome;
  if (c.tracker) return run.tracker === c.tracker;
  if (c.param) return 'is' in c ? run.params[c.param] === c.is : run.params[c.param] !== c.not;
  if (c.overlay) return run.overlays.has(c.overlay);
  if (c.compare) return run.compare;
  if (c.edited) return run.edits > 0;
  return false;
}
