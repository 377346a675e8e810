// Page tests of the lab bench (issue 10): a shared link that makes a run again with its drags,
// Compare mode, Lessons, the obstacle's handles. Run by `cargo xtask test` like playground.test.mjs.
import { test, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { SHOTS, run, open } from './helpers.mjs';

let page;
beforeEach(async () => { run.problems = []; page = await open(); });
afterEach(async () => {
  await page.close();
  assert.deepEqual(run.problems, [], 'the page logged errors');
});

/** Runs the page's engine to the end of its run (paused first); its tick and trajectory hash. */
async function runToEnd(p) {
  return p.evaluate(async () => {
    const { app, state } = await import('./engine.js');
    const { setPlaying } = await import('./loop.js');
    setPlaying(false);
    while (app.pg.step(2000) > 0);
    return [state()[app.S.TICK], app.pg.hashHex()];
  });
}

const tick = (p) => p.evaluate(async () => { const { app, state } = await import('./engine.js'); return state()[app.S.TICK]; });

test('a shared link made after drags in a running world makes the same run again', async () => {
  await page.getByLabel('Speed', { exact: true }).selectOption('4');
  await page.waitForFunction(async () => { const { app, state } = await import('./engine.js'); return state()[app.S.TICK] > 120; });
  // Two drags of obstacle 1 while the run goes on, at different ticks.
  const box = await page.locator('#world').boundingBox();
  const drag = async (dy) => {
    const [cx, cy] = await page.evaluate(async () => (await import('./engine.js')).app.pg.obstacleCenterPx(1));
    await page.mouse.move(box.x + cx, box.y + cy);
    await page.mouse.down();
    for (let k = 1; k <= 6; k++) await page.mouse.move(box.x + cx + k, box.y + cy + dy * k);
    await page.mouse.up();
  };
  await drag(2);
  const t1 = await tick(page);
  await page.waitForFunction(async (t) => { const { app, state } = await import('./engine.js'); return state()[app.S.TICK] > t + 60; }, t1);
  await drag(-2);
  const edits = await page.evaluate(async () => (await import('./engine.js')).app.pg.recordedEdits());
  assert.ok(edits >= 2, `${edits} edits recorded`);
  await page.getByRole('button', { name: 'Copy link' }).click();
  await page.waitForFunction(() => document.getElementById('message').textContent.startsWith('Link'));
  const url = page.url();
  assert.match(url, /#v2=/);
  const [end, hash] = await runToEnd(page);
  const again = await open(url);
  const [end2, hash2] = await runToEnd(again);
  assert.equal(end2, end);
  assert.equal(hash2, hash, 'the link made the run again with its drags');
  await again.close();
});
