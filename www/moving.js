// The moving world's controls: the current (kind, speed, direction), the selected obstacle's
// motion, and "Fail this AUV" (a button, and F on the canvas). Each forwards to the engine; a
// refusal is shown beside its control and the running world stays.
import { $, app, attempt } from './engine.js';
import { writeShared } from './share.js';

/** Runs `fn`; on a refusal shows the message beside the control (`id`-error). */
function tried(id, fn) {
  const ok = attempt(fn);
  $(`${id}-error`).textContent = ok ? '' : $('message').textContent;
  if (ok) writeShared(app.pg);
  return ok;
}

function showValue(id, v) { $(`${id}-out`).textContent = v; }

/** The controls show the running world's current and the selection's motion. */
export function syncMoving() {
  const c = JSON.parse(app.pg.currentJson());
  $('current-kind').value = c.kind;
  if (c.kind !== 'none') {
    $('current-speed').value = String(Math.round(c.speed * 1000) / 1000);
    $('current-dir').value = String(Math.round(c.direction_deg));
  }
  showValue('current-speed', $('current-speed').value);
  showValue('current-dir', $('current-dir').value);
  $('motion-kind').value = app.pg.motionKind();
  for (const id of ['current', 'motion', 'fail']) $(`${id}-error`).textContent = '';
}

function applyCurrent() {
  const kind = $('current-kind').value;
  const speed = Number($('current-speed').value);
  const dir = Number($('current-dir').value);
  showValue('current-speed', $('current-speed').value);
  showValue('current-dir', $('current-dir').value);
  if (!tried('current', () => app.pg.setCurrent(kind, speed, dir))) syncMoving();
}

export function failSelected() {
  let words = '';
  if (tried('fail', () => { words = app.pg.failSelected(); })) {
    $('fail-error').textContent = words;
    $('selection').textContent = app.pg.describe();
  }
}

export function wireMoving() {
  $('current-kind').addEventListener('change', applyCurrent);
  $('current-speed').addEventListener('input', applyCurrent);
  $('current-dir').addEventListener('input', applyCurrent);
  $('motion-kind').addEventListener('change', () => {
    const speed = Number($('motion-speed').value);
    if (!tried('motion', () => app.pg.setMotion($('motion-kind').value, speed))) {
      $('motion-kind').value = app.pg.motionKind();
    }
  });
  $('fail-auv').addEventListener('click', failSelected);
}
