// The parameter controls, built from the engine's own table (`paramTable()`: name, symbol, words,
// formula, unit, allowed values, slider span): a slider and a number field per numeric parameter the
// page shows, a switch per option, a choice list for the assignment. The engine parses and validates
// every value; a refused one shows its message beside the field and the run keeps the last good one.
import { app } from './engine.js';
import { paramTable } from './pkg/shoal.js';

let table = [];

function id(name) { return `param-${name}`; }

function label(p) {
  if (p.kind.type === 'switch') return `${p.what} (${p.formula})`;
  const unit = p.unit ? `, ${p.unit}` : '';
  return `${p.symbol} — ${p.what}; ${p.formula}${unit}`;
}

function errorBox() {
  const err = document.createElement('span');
  err.className = 'param-error';
  err.setAttribute('aria-live', 'polite');
  return err;
}

export function buildParams(box, changed) {
  table = paramTable().filter((p) => p.page);
  const set = (name, text, err) => {
    try {
      app.pg.setParam(name, text);
      err.textContent = '';
      changed();
    } catch (e) {
      err.textContent = String(e.message || e);
    }
    refreshParams();
  };
  for (const p of table) {
    const t = p.kind.type;
    const row = document.createElement(t === 'switch' ? 'label' : 'div');
    const err = errorBox();
    if (t === 'real' || t === 'count') {
      const [lo, hi, step] = p.page;
      row.className = 'param';
      const l = document.createElement('label');
      l.htmlFor = id(p.name);
      l.textContent = label(p);
      const range = document.createElement('input');
      range.type = 'range';
      Object.assign(range, { min: lo, max: hi, step });
      range.setAttribute('aria-label', `${p.symbol} slider`);
      const num = document.createElement('input');
      // A text field: the engine reads exactly what was typed (a number field turns `abc` into
      // nothing) and names the allowed range when it refuses.
      num.type = 'text';
      num.inputMode = t === 'count' ? 'numeric' : 'decimal';
      num.autocomplete = 'off';
      num.id = id(p.name);
      num.title = p.allowed;
      range.addEventListener('input', () => set(p.name, range.value, err));
      num.addEventListener('change', () => set(p.name, num.value, err));
      row.append(l, range, num, err);
    } else if (t === 'choice') {
      row.className = 'param';
      const l = document.createElement('label');
      l.htmlFor = id(p.name);
      l.textContent = label(p);
      const sel = document.createElement('select');
      sel.id = id(p.name);
      sel.append(...p.kind.of.map((v) => new Option(v, v)));
      sel.addEventListener('change', () => set(p.name, sel.value, err));
      row.append(l, sel, err);
    } else {
      row.className = 'switch';
      const c = document.createElement('input');
      c.type = 'checkbox';
      c.id = id(p.name);
      c.addEventListener('change', () => set(p.name, String(c.checked), err));
      row.append(c, ` ${label(p)}`, err);
    }
    box.append(row);
  }
}

/** Shows the running values (after any change, refused or not). */
export function refreshParams() {
  const v = JSON.parse(app.pg.paramsJson());
  for (const p of table) {
    const el = document.getElementById(id(p.name));
    if (!el) continue;
    const t = p.kind.type;
    if (t === 'switch') el.checked = Boolean(v[p.name]);
    else if (t === 'choice') el.value = v[p.name];
    else {
      el.value = String(v[p.name]);
      el.previousElementSibling.value = String(v[p.name]);
    }
  }
}
