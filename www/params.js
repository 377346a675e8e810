// The parameter controls: a slider and a number field per numeric parameter, each labelled with its
// symbol and the formula it belongs to; switches for the options. The engine validates every value;
// a refused one shows its message beside the field and the run keeps the last good value.

// [name in the scenario file, symbol, what it is, slider min, max, step]
export const PARAMS = [
  ['xi', 'ξ', 'attractive gain, formula (2)', 0.1, 5, 0.1],
  ['d_star', 'd*', 'attraction bound distance, formula (2), m', 1, 40, 0.5],
  ['eta', 'η', 'repulsive gain, formula (3)', 0, 100, 1],
  ['influence_distance', 'Q*', 'obstacle-effect distance, formula (3) and Algorithm 2, m', 1, 20, 0.5],
  ['d_min', 'd_min', 'smallest distance in the repulsion, m', 0.01, 0.5, 0.01],
  ['k_rep', 'k_rep', 'repulsion every AUV feels', 0, 0.1, 0.001],
  ['step_len', 'step', 'key-point step per tick, formula (4), m', 0.02, 0.5, 0.01],
  ['v_max', 'v_max', 'largest AUV step per tick (≥ 1.5 × step), m', 0.03, 1, 0.01],
  ['w', 'w', 'PSO inertia weight', 0, 1.2, 0.01],
  ['c1', 'c1', 'PSO cognitive gain (towards pbest)', 0, 4, 0.05],
  ['c2', 'c2', 'PSO social gain (towards the own key point)', 0.05, 4, 0.05],
  ['spacing', 's', 'key-point spacing of every shape, m', 1, 10, 0.1],
  ['auv_radius', 'r_auv', 'AUV safety radius, m', 0.1, 2, 0.05],
  ['hysteresis', 'h', 'restore only beyond Q* + h, m', 0, 10, 0.5],
  ['morph_ticks', 'M', 'smooth morph length, ticks (0: switch at once, the paper)', 0, 200, 1],
];

const SWITCHES = [
  ['ge_cui', 'Ge–Cui goal-aware repulsion'],
  ['vortex', 'Vortex (rotational) repulsion'],
  ['escape', 'Escape stalls by a virtual sub-goal'],
  ['trail', 'Line followers on the leader’s path'],
  ['width_aware', 'Collapse only where the corridor is too narrow'],
];

function id(name) { return `param-${name}`; }

export function buildParams(box, pg, attempt, changed) {
  for (const [name, sym, what, lo, hi, step] of PARAMS) {
    const row = document.createElement('div');
    row.className = 'param';
    const label = document.createElement('label');
    label.htmlFor = id(name);
    label.textContent = `${sym} — ${what}`;
    const range = document.createElement('input');
    range.type = 'range';
    Object.assign(range, { min: lo, max: hi, step });
    range.setAttribute('aria-label', `${sym} slider`);
    const num = document.createElement('input');
    num.type = 'number';
    num.id = id(name);
    num.step = String(step);
    const err = document.createElement('span');
    err.className = 'param-error';
    err.setAttribute('aria-live', 'polite');
    const set = (text) => {
      try {
        pg.setParam(name, text);
        err.textContent = '';
        changed();
      } catch (e) {
        err.textContent = String(e.message || e);
      }
      refreshParams(pg);
    };
    range.addEventListener('input', () => set(range.value));
    num.addEventListener('change', () => set(num.value === '' ? 'null' : num.value));
    row.append(label, range, num, err);
    box.append(row);
  }
  const assignment = document.createElement('div');
  assignment.className = 'param';
  const al = document.createElement('label');
  al.htmlFor = id('assignment');
  al.textContent = 'Assignment of AUVs to key points';
  const sel = document.createElement('select');
  sel.id = id('assignment');
  sel.append(new Option('fixed (the paper)', 'fixed'), new Option('optimal (Hungarian)', 'optimal'));
  sel.addEventListener('change', () => attempt(() => { pg.setParam('assignment', JSON.stringify(sel.value)); changed(); }));
  assignment.append(al, sel);
  box.append(assignment);
  for (const [name, text] of SWITCHES) {
    const l = document.createElement('label');
    l.className = 'switch';
    const c = document.createElement('input');
    c.type = 'checkbox';
    c.id = id(name);
    c.addEventListener('change', () => attempt(() => { pg.setParam(name, String(c.checked)); changed(); }));
    l.append(c, ` ${text}`);
    box.append(l);
  }
}

export function refreshParams(pg) {
  const p = JSON.parse(pg.paramsJson());
  for (const [name] of PARAMS) {
    const num = document.getElementById(id(name));
    if (!num) continue;
    num.value = String(p[name]);
    num.previousElementSibling.value = String(p[name]);
  }
  for (const [name] of SWITCHES) {
    const c = document.getElementById(id(name));
    if (c) c.checked = Boolean(p[name]);
  }
  const a = document.getElementById(id('assignment'));
  if (a) a.value = p.assignment;
}
