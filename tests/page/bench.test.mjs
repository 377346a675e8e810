// Page tests of the lab bench: a shared link that makes a run again with its drags,
// Compare mode, Lessons, the obstacle's handles. Run by `cargo xtask test` like playground.test.mjs.
import { test, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { SHOTS, run, open, audit, sharedScenario } from './helpers.mjs';

/** The CLI's trajectory hash for the paper preset with these flags (built by the native tests). */
function cliHash(...flags) {
  const cli = new globalThis.URL('../../target/release/shoal', import.meta.url).pathname;
  return JSON.parse(execFileSync(cli, ['run', '--preset', 'paper', '--json', ...flags], { encoding: 'utf8' })).hash;
}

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
  // The same run as a file: Export run with edits.
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Export run with edits' }).click()]);
  const file = await dl.path();
  const [end, hash] = await runToEnd(page);
  const again = await open(url);
  const [end2, hash2] = await runToEnd(again);
  assert.equal(end2, end);
  assert.equal(hash2, hash, 'the link made the run again with its drags');
  // Imported in another fresh page, the file makes it again too.
  await again.locator('#import-json').setInputFiles(file);
  await again.waitForFunction(async () => { const { app, state } = await import('./engine.js'); return state()[app.S.TICK] < 5; });
  const [end3, hash3] = await runToEnd(again);
  assert.equal(end3, end);
  assert.equal(hash3, hash, 'the exported run made the run again with its drags');
  await again.close();
});

/** Runs both sides of Compare to their ends; their hashes. */
async function runBothToEnd(p) {
  return p.evaluate(async () => {
    const { app } = await import('./engine.js');
    const { setPlaying } = await import('./loop.js');
    setPlaying(false);
    while (app.pg.step(2000) + app.b.step(2000) > 0);
    return [app.pg.hashHex(), app.b.hashHex()];
  });
}

test("Compare runs two settings side by side from one start; each side's hash is the CLI's", async () => {
  await page.getByLabel('B differs in').selectOption('tracker');
  await page.getByLabel("B's value").fill('som');
  await page.getByRole('button', { name: 'Compare' }).click();
  assert.equal(await page.locator('#view-b').isVisible(), true);
  assert.match(await page.locator('#caption-b').textContent(), /^B: som$/);
  assert.match(await page.locator('#caption-a').textContent(), /^A: pso$/);
  await page.waitForTimeout(500);
  const [wa, wb] = await Promise.all(['#world', '#world-b'].map((id) => page.locator(id).boundingBox()));
  assert.ok(Math.abs(wa.width - wb.width) < 1 && wb.x > wa.x + wa.width - 1, 'side by side, the same size');
  assert.equal(await page.locator('#compare-table tbody tr').count(), 9);
  await page.screenshot({ path: `${SHOTS}compare.png` });
  assert.deepEqual(await audit(page), []);
  assert.deepEqual(await runBothToEnd(page), [cliHash(), cliHash('--tracker', 'som')]);
  const cells = await page.locator('#compare-table tbody tr').nth(2).locator('td').allTextContents();
  await page.waitForFunction(() => document.querySelector('#compare-table tbody tr:nth-child(9) td').textContent.length === 16);
  assert.equal(cells.length, 2);
  // One parameter: w = 0.9 on side B.
  await page.getByLabel('B differs in').selectOption('param');
  assert.equal(await page.getByLabel("B's value").inputValue(), 'w=0.9');
  assert.deepEqual(await runBothToEnd(page), [cliHash(), cliHash('--param', 'w=0.9')]);
  // A value that changes nothing is refused beside the field; Compare goes on as it was.
  await page.getByLabel("B's value").fill('w=0.5');
  await page.getByLabel("B's value").press('Enter');
  assert.match(await page.locator('#compare-error').textContent(), /^compare\.value: side B would be side A/);
  assert.equal(await page.locator('#view-b').isVisible(), true);
  await page.getByRole('button', { name: 'Stop comparing' }).click();
  assert.equal(await page.locator('#view-b').isVisible(), false);
});

test('a lesson link opens its step; doing what it asks marks it done, and Next goes on', async () => {
  const p = await open(`${new globalThis.URL(page.url()).origin}/?lesson=paper&step=4`);
  await p.waitForFunction(() => document.getElementById('lesson-title').textContent.startsWith('Step 4 of 7'));
  assert.equal(await p.getByLabel('Tracker').inputValue(), 'som');
  assert.equal(await p.getByLabel('Preset').inputValue(), 'som-failure');
  await p.waitForTimeout(1000);
  assert.equal(await p.locator('#lesson-status').getAttribute('data-done'), 'false', 'SOM does not form the shape');
  await p.getByLabel('Tracker').selectOption('pso');
  await p.waitForFunction(() => document.getElementById('lesson-status').dataset.done === 'true', null, { timeout: 15000 });
  assert.match(await p.locator('#lesson-progress').textContent(), /^1 of 7 steps done/);
  await p.screenshot({ path: `${SHOTS}lesson.png` });
  assert.deepEqual(await audit(p), []);
  await p.getByRole('button', { name: 'Next step' }).click();
  assert.match(await p.locator('#lesson-title').textContent(), /^Step 5 of 7: A local minimum/);
  assert.equal(new globalThis.URL(p.url()).searchParams.get('step'), '5');
  assert.equal(await p.getByLabel('Preset').inputValue(), 'local-minimum');
  // Step 2 asks for the heat map and another Q*: not done until both.
  await p.getByLabel('Lesson', { exact: true }).selectOption('paper');
  await p.getByRole('button', { name: 'Next step' }).click();
  assert.match(await p.locator('#lesson-title').textContent(), /^Step 2 of 7/);
  await p.getByLabel('Potential-field heat map').check();
  await p.waitForTimeout(400);
  assert.equal(await p.locator('#lesson-status').getAttribute('data-done'), 'false');
  await p.getByRole('textbox', { name: /^Q\* — obstacle-effect/ }).fill('10');
  await p.getByRole('textbox', { name: /^Q\* — obstacle-effect/ }).press('Enter');
  await p.waitForFunction(() => document.getElementById('lesson-status').dataset.done === 'true');
  await p.close();
});

test('a link to a lesson that does not exist says so and the page runs', async () => {
  const p = await open(`${new globalThis.URL(page.url()).origin}/?lesson=nope`);
  await p.waitForFunction(() => document.getElementById('lesson-error').textContent.length > 0);
  assert.match(await p.locator('#lesson-error').textContent(), /^lesson: no lesson "nope"; the lessons are paper/);
  await p.close();
});

test("the selected obstacle's handles resize and rotate it with the pointer", async () => {
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.locator('#world').scrollIntoViewIfNeeded();
  const box = await page.locator('#world').boundingBox();
  const px = (name) => page.evaluate(async (n) => JSON.parse((await import('./engine.js')).app.pg.handlesJson()).find((h) => h.handle === n), name);
  const [cx, cy] = await page.evaluate(async () => (await import('./engine.js')).app.pg.obstacleCenterPx(1));
  await page.mouse.click(box.x + cx, box.y + cy);
  const before = (await sharedScenario(page)).obstacles[1];
  assert.equal(before.kind, 'rectangle');
  const r = await px('resize');
  await page.mouse.move(box.x + r.x, box.y + r.y);
  assert.equal(await page.locator('#world').evaluate((c) => c.style.cursor), 'nwse-resize');
  await page.mouse.down();
  // Twice as far from the centre: twice the size.
  for (let k = 1; k <= 8; k++) await page.mouse.move(box.x + r.x + (r.x - cx) * k / 8, box.y + r.y + (r.y - cy) * k / 8);
  await page.mouse.up();
  const grown = (await sharedScenario(page)).obstacles[1];
  assert.ok(Math.abs(grown.size[0] / before.size[0] - 2) < 0.01, `${grown.size} from ${before.size}`);
  await page.screenshot({ path: `${SHOTS}handles.png` });
  assert.deepEqual(await audit(page), [], 'with an obstacle selected and resized');
  // The rotate handle, a quarter turn about the centre.
  const t = await px('rotate');
  const [dx, dy] = [t.x - cx, t.y - cy];
  await page.mouse.move(box.x + t.x, box.y + t.y);
  await page.mouse.down();
  for (let k = 1; k <= 8; k++) {
    const a = (-Math.PI / 2) * (k / 8); // counter-clockwise on the screen (y down)
    await page.mouse.move(box.x + cx + dx * Math.cos(a) - dy * Math.sin(a), box.y + cy + dx * Math.sin(a) + dy * Math.cos(a));
  }
  await page.mouse.up();
  const turned = (await sharedScenario(page)).obstacles[1];
  assert.ok(Math.abs(turned.angle - (before.angle + Math.PI / 2)) < 0.02, `angle ${turned.angle}`);
});

test('dark mode follows the system, passes the audit, and the panels fold', async () => {
  const p = await run.browser.newPage({ viewport: { width: 1400, height: 1000 }, colorScheme: 'dark' });
  p.on('pageerror', (e) => run.problems.push(`pageerror: ${e.message}`));
  await p.goto(page.url());
  await p.waitForFunction(() => document.getElementById('banner').dataset.phase !== 'loading');
  const bg = await p.evaluate(() => getComputedStyle(document.documentElement).backgroundColor);
  assert.equal(bg, 'rgb(20, 22, 26)', 'the dark background');
  await p.getByLabel('Potential-field heat map').check();
  await p.waitForTimeout(300);
  await p.evaluate(() => window.scrollTo(0, 0));
  await p.screenshot({ path: `${SHOTS}dark.png` });
  assert.deepEqual(await audit(p), []);
  // A panel folds by its heading and opens again.
  const params = p.locator('#params');
  await params.locator('summary').click();
  assert.equal(await params.evaluate((d) => d.open), false);
  assert.equal(await p.getByRole('button', { name: 'Paper values' }).isVisible(), false);
  await params.locator('summary').click();
  assert.equal(await p.getByRole('button', { name: 'Paper values' }).isVisible(), true);
  await p.close();
});

test('screenshots of the modes not shot elsewhere: heat map, moving world, wide swarm', async () => {
  await page.getByLabel('Potential-field heat map').check();
  await page.waitForTimeout(300);
  await page.locator('#world').screenshot({ path: `${SHOTS}heat.png` });
  await page.getByLabel('Preset').selectOption('moving-obstacles');
  await page.waitForTimeout(600);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: `${SHOTS}moving-obstacles.png` });
  await page.getByLabel('AUVs', { exact: true }).fill('64');
  await page.getByLabel('AUVs', { exact: true }).press('Enter');
  await page.waitForTimeout(800);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: `${SHOTS}swarm-64.png` });
});

test('two fingers pinch-zoom about their midpoint', async () => {
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.locator('#world').scrollIntoViewIfNeeded();
  const box = await page.locator('#world').boundingBox();
  const scale = () => page.evaluate(async () => (await import('./engine.js')).app.pg.viewScale());
  const fit = await scale();
  // Trusted touches through the DevTools protocol (the browser makes them pointer events).
  const cdp = await page.context().newCDPSession(page);
  const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
  const at = (d) => [{ x: cx - d, y: cy, id: 1 }, { x: cx + d, y: cy, id: 2 }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(40) });
  for (let k = 1; k <= 8; k++) await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(40 + 10 * k) });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  const zoomed = await scale();
  assert.ok(Math.abs(zoomed / fit - 3) < 0.15, `pinched from 80 to 240 px apart: ×${zoomed / fit}`);
  // Nothing was dragged by the first finger.
  const edits = await page.evaluate(async () => (await import('./engine.js')).app.pg.recordedEdits());
  assert.equal(edits, 0);
});

test("Trials run in a worker, give the CLI's runs and results hash, and cancel", async () => {
  await page.getByLabel('Runs', { exact: true }).fill('25');
  await page.getByRole('button', { name: 'Run trials' }).click();
  await page.waitForFunction(() => document.getElementById('trials-status').textContent.startsWith('done'), null, { timeout: 60000 });
  const [header, lines, hash] = await page.evaluate(async () => {
    const { results } = await import('./trials.js');
    return [results.header, results.lines, results.hash];
  });
  const cli = new globalThis.URL('../../target/release/shoal', import.meta.url).pathname;
  const jsonl = execFileSync(cli, ['trials', '--preset', 'paper', '--seeds', '25', '--format', 'jsonl'], { encoding: 'utf8' });
  assert.equal([header, ...lines].join('\n') + '\n', jsonl, 'the same runs, line for line');
  const text = execFileSync(cli, ['trials', '--preset', 'paper', '--seeds', '25'], { encoding: 'utf8' });
  assert.ok(text.includes(`results hash: ${hash}`), `${hash} in the CLI's ${text}`);
  assert.match(await page.locator('#trials-text').textContent(), /runs 25: arrived 25/);
  await page.locator('#trials-set').scrollIntoViewIfNeeded();
  await page.locator('#trials-set').screenshot({ path: `${SHOTS}trials.png` });
  assert.deepEqual(await audit(page), []);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Export CSV' }).click()]);
  assert.equal(dl.suggestedFilename(), 'shoal-trials.csv');
  // A large batch, cancelled: it stops where it was and says so; the live run went on meanwhile.
  const tick0 = await page.evaluate(async () => { const { app, state } = await import('./engine.js'); return state()[app.S.TICK]; });
  await page.getByLabel('Runs', { exact: true }).fill('5000');
  await page.getByRole('button', { name: 'Run trials' }).click();
  await page.waitForFunction(() => document.getElementById('trials-progress').value > 0, null, { timeout: 30000 });
  await page.getByRole('button', { name: 'Cancel' }).click();
  const status = await page.locator('#trials-status').textContent();
  assert.match(status, /^cancelled after \d+ of 5000 runs/);
  await page.waitForTimeout(400);
  assert.equal(await page.locator('#trials-status').textContent(), status, 'nothing more came');
  const tick1 = await page.evaluate(async () => { const { app, state } = await import('./engine.js'); return state()[app.S.TICK]; });
  assert.ok(tick1 > tick0, 'the live run kept running');
  // A bad count is refused beside the field.
  await page.getByLabel('Runs', { exact: true }).fill('lots');
  await page.getByRole('button', { name: 'Run trials' }).click();
  assert.match(await page.locator('#trials-error').textContent(), /^trials\.count: /);
});
