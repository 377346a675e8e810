// The work budget of a scenario from a stranger (a share link, a file): before it opens, the
// engine's estimate of a tick and of the set-up (`scenarioCost`, src/budget.rs). Within the budget
// it opens at once; beyond, the page says what it costs and offers it with fewer AUVs, or anyway
// when even that blocks no frame for more than 50 ms, or keeps what runs.
import { $ } from './engine.js';
import { scenarioCost, withAgents } from './pkg/shoal.js';

const ms = (x) => (x < 10 ? x.toFixed(1) : Math.round(x).toLocaleString('en'));

/**
 * The JSON to open: `json` itself, or reduced, or null to keep the running scenario. Throws the
 * engine's refusal when `json` is not a scenario.
 */
export async function vetted(json, from) {
  const c = scenarioCost(json);
  if (c.fits) return json;
  const box = $('budget');
  const { cost } = c;
  $('budget-text').textContent = `${from} costs about ${ms(cost.tick_ms)} ms a tick, ${ms(cost.draw_ms)} ms to draw and ${ms(cost.setup_ms)} ms to set up `
    + `(${cost.agents.toLocaleString('en')} AUVs, ${cost.obstacles} obstacles, ${cost.vertices.toLocaleString('en')} vertices): `
    + `more than the ${c.budget_ms} ms a frame the page allows.`
    + (c.bearable ? '' : ` Opened as it is, it would hold the page for longer than ${c.block_ms} ms at a time, so only the reduced form is offered.`);
  const reduced = c.reduced !== null && c.reduced !== undefined;
  if (reduced) $('budget-reduced').textContent = `Open with ${c.reduced.toLocaleString('en')} AUVs`;
  $('budget-reduced').hidden = !reduced;
  $('budget-anyway').hidden = !c.bearable;
  if (!reduced && !c.bearable) $('budget-text').textContent += ' Its obstacles alone cost that much: the CLI (`shoal run`) runs it.';
  box.hidden = false;
  (reduced ? $('budget-reduced') : $('budget-keep')).focus();
  const choice = await new Promise((resolve) => {
    const pick = (v) => () => resolve(v);
    $('budget-reduced').onclick = pick('reduced');
    $('budget-anyway').onclick = pick('anyway');
    $('budget-keep').onclick = pick('keep');
  });
  box.hidden = true;
  if (choice === 'reduced') return withAgents(json, c.reduced);
  return choice === 'anyway' ? json : null;
}
