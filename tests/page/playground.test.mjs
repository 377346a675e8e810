// Page tests: the served playground in Debian's Chromium, driven by playwright-core as a user would.
// Run by `cargo xtask test`, which builds and serves the site and sets SHOAL_URL. Screenshots go to
// target/page-shots/ for a person to look at.
import { test, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, mkdtempSync, openSync, closeSync, truncateSync, rmSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { randomBytes } from 'node:crypto';
import { URL, SHOTS, run, open, sharedScenario as shared, toPage, centre, audit as axeAudit, inputWait, phasesUntilEnd } from './helpers.mjs';

let page;
const sharedScenario = (p = page) => shared(p);
const audit = (p = page) => axeAudit(p);

beforeEach(async () => { run.problems = []; page = await open(); });
afterEach(async () => {
  await page.close();
  assert.deepEqual(run.problems, [], 'the page logged errors');
});

test('loads the paper scenario and plays it, with no console error', async () => {
  await page.waitForFunction(() => Number(document.querySelector('#metrics dd')?.textContent.split(' ')[0]) > 30);
  const s = await sharedScenario();
  assert.equal(s.name, 'paper');
  assert.equal(s.obstacles.length, 2);
  assert.equal(await page.getByRole('button', { name: 'Pause' }).count(), 1);
  await page.screenshot({ path: `${SHOTS}paper-start.png` });
});

test('a shape is picked through its label', async () => {
  await page.getByLabel('Formation', { exact: true }).selectOption('wedge');
  assert.equal((await sharedScenario()).shape, 'wedge');
  await page.getByLabel('Tracker', { exact: true }).selectOption('som');
  assert.equal((await sharedScenario()).tracker, 'som');
  await page.getByLabel('AUVs', { exact: true }).fill('9');
  await page.getByLabel('AUVs', { exact: true }).press('Enter');
  assert.equal((await sharedScenario()).agents, 9);
  await page.screenshot({ path: `${SHOTS}wedge-som-9.png` });
  await page.getByRole('button', { name: 'New seed' }).click();
  const seeded = await sharedScenario();
  assert.ok(Number.isInteger(seeded.seed) && seeded.seed >= 0);
  assert.equal(await page.getByLabel('Seed', { exact: true }).inputValue(), String(seeded.seed));
});

test('key points placed by clicks make a custom shape', async () => {
  await page.getByRole('button', { name: 'Pause' }).click();
  const s = await sharedScenario();
  await page.getByRole('button', { name: 'Place key points' }).click();
  const pts = [[20, 30], [16, 33], [16, 27], [12, 30], [8, 30]];
  for (const [x, y] of pts) {
    const at = await toPage(page, s, x, y);
    await page.mouse.click(at.x, at.y);
  }
  await page.getByRole('button', { name: 'Done placing' }).click();
  const custom = await sharedScenario();
  assert.equal(custom.agents, 5);
  const offsets = custom.shape.custom;
  assert.equal(offsets.length, 5);
  // Heading +x at the paper's start: offsets are the clicks relative to the first.
  for (let k = 0; k < 5; k++) {
    assert.ok(Math.abs(offsets[k][0] - (pts[k][0] - 20)) < 0.3, `x of ${k}: ${offsets[k]}`);
    assert.ok(Math.abs(offsets[k][1] - (pts[k][1] - 30)) < 0.3, `y of ${k}: ${offsets[k]}`);
  }
  assert.equal(await page.getByLabel('Formation', { exact: true }).inputValue(), 'custom');
});

test('an obstacle dragged with the mouse moves', async () => {
  await page.getByRole('button', { name: 'Pause' }).click();
  const s = await sharedScenario();
  const [cx, cy] = centre(s.obstacles[1]);
  const from = await toPage(page, s, cx, cy);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(from.x + 6 * k, from.y + 3 * k);
  await page.mouse.up();
  const moved = await sharedScenario();
  const [mx, my] = centre(moved.obstacles[1]);
  assert.ok(Math.abs(mx - cx - 60 / from.scale) < 0.05, `x moved ${mx - cx} m`);
  assert.ok(Math.abs(my - cy + 30 / from.scale) < 0.05, `y moved ${my - cy} m`);
  assert.deepEqual(moved.obstacles[0], s.obstacles[0]);
  await page.screenshot({ path: `${SHOTS}dragged.png` });
});

test('keyboard: Tab selects, arrows move, Delete removes', async () => {
  await page.getByRole('button', { name: 'Pause' }).click();
  const s = await sharedScenario();
  await page.locator('#world').focus();
  await page.keyboard.press('Tab');
  assert.equal(await page.locator('#selection').textContent(), 'obstacle 0 (ellipse)');
  await page.keyboard.press('Shift+ArrowUp');
  const up = await sharedScenario();
  assert.ok(Math.abs(up.obstacles[0].center[1] - s.obstacles[0].center[1] - 5) < 1e-9);
  await page.keyboard.press('Delete');
  assert.equal((await sharedScenario()).obstacles.length, 1);
});

test('the paper preset at top speed goes through line and back', async () => {
  await page.getByLabel('Speed', { exact: true }).selectOption('16');
  const seen = await phasesUntilEnd(page, 20000);
  const i = seen.indexOf('line');
  assert.ok(i > 0, `no line phase in ${seen}`);
  assert.ok(seen.indexOf('transforming') > 0 && seen.indexOf('transforming') < i, `no transforming before the line in ${seen}`);
  assert.ok(seen.indexOf('restoring', i) > i, `no restoring after the line in ${seen}`);
  assert.equal(seen[seen.length - 1], 'arrived', `${seen}`);
  const log = await page.locator('#log').textContent();
  assert.match(log, /≤ Q\* = 8 m; free width [\d.]+ m ahead → line/);
  // The shipped build (optimised for size) gives the native trajectory, bit for bit.
  const pinned = readFileSync(new globalThis.URL('../common/pinned.rs', import.meta.url), 'utf8');
  const want = pinned.match(/\("paper", 0x([0-9a-f]{16})\)/)[1];
  await page.waitForFunction((h) => document.getElementById('metrics').textContent.includes(h), want, { timeout: 5000 });
  await page.screenshot({ path: `${SHOTS}paper-arrived.png`, fullPage: true });
});

test('a shared URL reopens the same scenario', async () => {
  await page.getByLabel('Seed', { exact: true }).fill('7');
  await page.getByLabel('Seed', { exact: true }).press('Enter');
  await page.getByLabel('Formation', { exact: true }).selectOption('ring');
  await page.getByLabel(/Q\*/).first().fill('9.5');
  await page.getByLabel(/Q\*/).first().press('Enter');
  const s = await sharedScenario();
  const url = page.url();
  assert.match(url, /#v2=/);
  assert.equal(s.seed, 7);
  assert.equal(s.params.influence_distance, 9.5);
  const again = await open(url);
  assert.deepEqual(await sharedScenario(again), s);
  assert.equal(await again.getByLabel('Formation', { exact: true }).inputValue(), 'ring');
  assert.equal(await again.getByLabel('Seed', { exact: true }).inputValue(), '7');
  await again.close();
});

test('a bad scenario import shows a message and keeps the running scenario', async () => {
  const s = await sharedScenario();
  const bad = { ...s, params: { ...s.params, v_max: 0.01 } };
  await page.locator('#import-json').setInputFiles({ name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(bad)) });
  await page.waitForFunction(() => document.getElementById('message').textContent.length > 0);
  assert.match(await page.locator('#message').textContent(), /params\.v_max/);
  await page.locator('#import-json').setInputFiles({ name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"version": 1,') });
  await page.waitForFunction(() => /JSON/.test(document.getElementById('message').textContent));
  assert.deepEqual(await sharedScenario(), s);
  // A file past the cap is refused by its size, unread.
  const cap = await page.evaluate(async () => (await import('./engine.js')).app.LIMITS.file_bytes);
  const huge = `${tmpdir()}/shoal-huge-${process.pid}.json`;
  closeSync(openSync(huge, 'w'));
  truncateSync(huge, cap + 1); // a sparse file: nothing written
  await page.locator('#import-json').setInputFiles(huge);
  rmSync(huge);
  await page.waitForFunction(() => /larger than a scenario file may be/.test(document.getElementById('message').textContent));
  assert.deepEqual(await sharedScenario(), s);
});

test('a bad parameter is refused beside its field and the run goes on', async () => {
  const field = page.getByLabel(/v_max/).first();
  await field.fill('0.05');
  await field.press('Enter');
  const err = page.locator('.param-error').filter({ hasText: 'params.v_max' });
  assert.equal(await err.count(), 1);
  assert.equal((await sharedScenario()).params.v_max, 0.25);
  assert.equal(await field.inputValue(), '0.25');
});

test('the controls come from the engine: its parameter table, its AUV limit, its refusals', async () => {
  const table = await page.evaluate(async () => (await import('./pkg/shoal.js')).paramTable());
  const sliders = table.filter((p) => p.page && (p.kind.type === 'real' || p.kind.type === 'count'));
  assert.ok(sliders.length >= 10);
  assert.equal(await page.locator('#params input[type=range]').count(), sliders.length);
  for (const p of sliders) {
    assert.equal(await page.locator(`#param-${p.name}`).getAttribute('title'), p.allowed, p.name);
  }
  const limit = await page.evaluate(async () => (await import('./pkg/shoal.js')).limits().agents);
  assert.match(await page.locator('#agents-limit').textContent(), new RegExp(`1–${limit}`));
  // A seed that is not a whole number is refused by name beside its field, which shows the running
  // seed again; the run keeps its seed. Every u64 is exact (text, never a JS number).
  const seed = page.getByLabel('Seed', { exact: true });
  for (const bad of ['1.5', 'abc', '', '18446744073709551616']) {
    const before = await seed.inputValue();
    await seed.fill(bad);
    await seed.press('Enter');
    await seed.blur();
    assert.match(await page.locator('#seed-error').textContent(), /^seed: must be a whole number/, bad);
    assert.equal(await seed.inputValue(), before, bad);
  }
  await seed.fill('18446744073709551615');
  await seed.press('Enter');
  assert.equal(await page.locator('#seed-error').textContent(), '');
  assert.equal(await seed.inputValue(), '18446744073709551615');
  await seed.fill('1');
  await seed.press('Enter');
  // The AUV field, likewise.
  const agents = page.getByLabel('AUVs', { exact: true });
  await agents.fill(String(limit + 1));
  await agents.press('Enter');
  assert.match(await page.locator('#agents-error').textContent(), /agents/);
  assert.notEqual(await agents.inputValue(), String(limit + 1));
  // A refused parameter names itself beside its field (the engine's parser, as for --param).
  const w = page.locator('#param-w');
  await w.fill('7');
  await w.press('Enter');
  assert.equal(await page.locator('.param-error').filter({ hasText: 'params.w:' }).count(), 1);
  assert.equal(await w.inputValue(), '0.5');
});

test('a wall across the world ends the run unreachable, and deleting it lets the run go on', async () => {
  await page.getByRole('button', { name: 'New world' }).click();
  const sandbox = await sharedScenario();
  assert.equal(sandbox.name, 'sandbox');
  assert.equal(sandbox.params.route, true);
  const walled = { ...sandbox, obstacles: [{ kind: 'rectangle', center: [60, 30], size: [2, 120], angle: 0 }] };
  await page.locator('#import-json').setInputFiles({ name: 'wall.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(walled)) });
  await page.getByLabel('Speed', { exact: true }).selectOption('16');
  await page.waitForFunction(() => document.getElementById('banner').dataset.phase === 'unreachable', null, { timeout: 30000 });
  assert.match(await page.locator('#banner').textContent(), /no route to the goal even in line: .* between obstacle 0 and the world's edge, and the line needs 1\.50 m/);
  await page.screenshot({ path: `${SHOTS}unreachable.png` });
  await page.locator('#world').focus();
  await page.keyboard.press('Tab');
  assert.equal(await page.locator('#selection').textContent(), 'obstacle 0 (rectangle)');
  await page.keyboard.press('Delete');
  // The run had ended (the loop paused); with the wall gone it goes on from where it was.
  await page.waitForFunction(() => document.getElementById('banner').dataset.phase !== 'unreachable');
  await page.getByRole('button', { name: 'Play' }).click();
  await page.waitForFunction(() => document.getElementById('banner').dataset.phase === 'arrived', null, { timeout: 30000 });
  assert.match(await page.locator('#log').textContent(), /the world changed: the run goes on/);
});

test('a broken shared link falls back with a message', async () => {
  const p = await open(`${URL}#s=not-base64-json`);
  assert.match(await p.locator('#message').textContent(), /refused/);
  assert.equal((await sharedScenario(p)).name, 'paper');
  await p.close();
});

test('links saved on 2026-12-15 open: both versions, the same scenario', async () => {
  // tests/page/links.json: a version-1 link (plain base64url, the format until this day) and a
  // version-2 link (compressed), saved by the page of that day, and what they carry.
  const saved = JSON.parse(readFileSync(new globalThis.URL('./links.json', import.meta.url), 'utf8'));
  for (const fragment of [saved.v1, saved.v2]) {
    const p = await open(`${URL}#${fragment}`);
    assert.equal(await p.locator('#message').textContent(), '', fragment.slice(0, 3));
    const s = await sharedScenario(p);
    for (const [k, v] of Object.entries(saved.carries)) {
      // Parameters added since that day join with their defaults; every saved one keeps its value.
      if (k === 'params') for (const [n, x] of Object.entries(v)) assert.deepEqual(s.params[n], x, n);
      else assert.deepEqual(s[k], v, k);
    }
    await p.close();
  }
  assert.ok(saved.v2.length < 0.6 * saved.v1.length, 'version 2 is compressed');
});

test('a scenario too large for a link says so and writes no stale link', async () => {
  const s = await sharedScenario();
  // 200,000 characters that do not compress below the cap (random bytes in base64).
  const noise = randomBytes(150000).toString('base64');
  const big = { ...s, description: noise };
  await page.locator('#import-json').setInputFiles({ name: 'big.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(big)) });
  await page.evaluate(async () => (await import('./share.js')).written());
  await page.getByRole('button', { name: 'Copy link' }).click();
  await page.waitForFunction(() => /too large for a link/.test(document.getElementById('message').textContent));
  assert.match(await page.locator('#message').textContent(), /Export JSON/);
  assert.equal(new globalThis.URL(page.url()).hash, '');
});

test('the trajectories export holds every AUV at every tick so far, as the CLI writes it', async () => {
  await page.getByLabel('Speed', { exact: true }).selectOption('8');
  await page.waitForFunction(() => Number((/tick\s*(\d+) \(/.exec(document.getElementById('metrics').textContent) || [0, 0])[1]) > 100, null, { timeout: 20000 });
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Export trajectories CSV' }).click()]);
  const lines = readFileSync(await dl.path(), 'utf8').trim().split('\n');
  assert.equal(lines[0], 'tick,auv,x_m,y_m,phase,error_m');
  const rows = lines.slice(1).map((l) => l.split(','));
  const ticks = [...new Set(rows.map((r) => Number(r[0])))];
  assert.ok(ticks.length > 50, `${ticks.length} ticks`);
  assert.deepEqual(ticks, ticks.map((_, k) => k), 'every tick from 0');
  assert.equal(rows.length, 4 * ticks.length, 'a row per AUV per tick');
  assert.ok(rows.every((r) => Number.isFinite(Number(r[2])) && Number.isFinite(Number(r[3]))));
});

test('a link beyond the work budget asks first, and the page answers clicks all along', async () => {
  const s = await sharedScenario();
  const heavy = { ...s, agents: 16384 };
  const link = `s=${Buffer.from(JSON.stringify(heavy)).toString('base64url')}`;
  // (Not `open`: the page asks before it starts, so its banner still says loading.)
  const p = await run.browser.newPage({ viewport: { width: 1400, height: 1000 } });
  p.on('pageerror', (e) => run.problems.push(`pageerror: ${e.message}`));
  await p.goto(`${URL}#${link}`);
  await p.locator('#budget').waitFor({ state: 'visible' });
  assert.match(await p.locator('#budget-text').textContent(), /16,384 AUVs/);
  // Too heavy even to open anyway (a tick over 50 ms): only the reduced form is offered.
  assert.equal(await p.locator('#budget-anyway').isVisible(), false);
  const answered = () => inputWait(p);
  assert.ok(await answered() < 200, 'input answered within 200 ms while asking');
  const offered = Number((await p.locator('#budget-reduced').textContent()).replace(/[^0-9]/g, ''));
  assert.ok(offered > 4 && offered < 16384, `${offered}`);
  await p.locator('#budget-reduced').click();
  await p.waitForFunction(() => document.getElementById('banner').dataset.phase !== 'loading');
  assert.equal((await sharedScenario(p)).agents, offered);
  const wait = await answered();
  assert.ok(wait < 200, `input answered within 200 ms while running (${wait} ms)`);
  await p.locator('#play').click();
  await p.close();
});

/** AUV positions now, from the page's own trajectory log (its last rows). */
async function positions(p = page) {
  return p.evaluate(async () => {
    const { app } = await import('./engine.js');
    const rows = app.pg.trajectoryCsv().trim().split('\n').slice(1).map((r) => r.split(','));
    const last = rows[rows.length - 1][0];
    return rows.filter((r) => r[0] === last).map((r) => [Number(r[2]), Number(r[3])]);
  });
}

test('the current is set through its labelled controls, drifts the run and is drawn', async () => {
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Current', { exact: true }).selectOption('uniform');
  await page.getByLabel('Current direction (°)').fill('-90');
  await page.getByLabel('Current speed (m/tick)').fill('0.12');
  const s = await sharedScenario();
  assert.equal(s.version, 2);
  assert.equal(s.current.kind, 'uniform');
  assert.ok(Math.abs(s.current.velocity[1] + 0.12) < 1e-9 && Math.abs(s.current.velocity[0]) < 1e-9, JSON.stringify(s.current));
  // The overlay draws it: the canvas differs with and without it.
  const canvas = page.locator('#world');
  const on = await canvas.screenshot();
  await page.getByLabel('Current and moving paths').uncheck();
  const off = await canvas.screenshot();
  assert.notDeepEqual(on, off);
  await page.getByLabel('Current and moving paths').check();
  await page.screenshot({ path: `${SHOTS}current.png` });
  // A current past what an AUV can stem ends the run with the reason, by name.
  await page.getByLabel('Current speed (m/tick)').fill('0.4');
  await page.getByRole('button', { name: 'Play' }).click();
  await page.waitForFunction(() => document.getElementById('banner').dataset.phase === 'stalled', null, { timeout: 10000 });
  assert.match(await page.locator('#banner').textContent(), /faster than it can move through the water/);
});

test('"Fail this AUV" on the leader elects a new one and the banner says so', async () => {
  // Once the shape has formed and moves on, the leader has left the start (which a click there
  // would pick).
  await page.waitForFunction(() => document.getElementById('banner').dataset.phase === 'tracking', null, { timeout: 15000 });
  await page.waitForTimeout(600);
  await page.getByRole('button', { name: 'Pause' }).click();
  const s = await sharedScenario();
  const [x, y] = (await positions())[0];
  const at = await toPage(page, s, x, y);
  await page.mouse.click(at.x, at.y);
  assert.match(await page.locator('#selection').textContent(), /^AUV 0, the leader/);
  await page.getByRole('button', { name: 'Fail this AUV' }).click();
  const banner = await page.locator('#banner').textContent();
  assert.match(banner, /AUV \d leads now \(AUV 0 failed\)/);
  const log = await page.locator('#log').textContent();
  assert.match(log, /AUV 0 failed at/);
  const after = await sharedScenario();
  assert.equal(after.failures.length, 1);
  assert.equal(after.failures[0].auv, 0);
  // The key does the same for another AUV; a failed one cannot fail twice.
  const [x1, y1] = (await positions())[2];
  // The button is far down the panel: bring the canvas back into view before clicking on it.
  await page.locator('#world').scrollIntoViewIfNeeded();
  const at1 = await toPage(page, s, x1, y1);
  await page.mouse.click(at1.x, at1.y);
  assert.match(await page.locator('#selection').textContent(), /^AUV 2/);
  await page.keyboard.press('f');
  assert.equal((await sharedScenario()).failures.length, 2);
  await page.getByRole('button', { name: 'Play' }).click();
  await page.waitForTimeout(500);
  await page.screenshot({ path: `${SHOTS}failed.png` });
});

test('a moving obstacle dragged takes its path along', async () => {
  await page.getByLabel('Preset').selectOption('moving-obstacles');
  await page.waitForTimeout(400);
  await page.getByRole('button', { name: 'Pause' }).click();
  const s = await sharedScenario();
  assert.equal(s.motions[0].obstacle, 2);
  // The patrol has moved from its start: drag it where it is now (the file keeps its start).
  await page.waitForTimeout(300);
  const here = await page.evaluate(async () => {
    const { app } = await import('./engine.js');
    return Array.from(app.pg.obstacleCenter(2));
  });
  assert.notDeepEqual(here, centre(s.obstacles[2]));
  const from = await toPage(page, s, ...here);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(from.x - 4 * k, from.y);
  await page.mouse.up();
  const moved = await sharedScenario();
  const dx = -40 / from.scale;
  assert.ok(Math.abs(centre(moved.obstacles[2])[0] - centre(s.obstacles[2])[0] - dx) < 0.05, 'the obstacle moved');
  assert.ok(Math.abs(moved.motions[0].path.waypoints[0][0] - s.motions[0].path.waypoints[0][0] - dx) < 0.05, 'its path moved with it');
  assert.equal(await page.getByLabel('Selected obstacle moves').inputValue(), 'patrol');
  // Its motion is edited through its label: stopped, it stands where it is.
  await page.getByLabel('Selected obstacle moves').selectOption('none');
  assert.equal((await sharedScenario()).motions, undefined);
});

test('at 32 AUVs the error plot keeps 70 % of its canvas, with max, mean, median and the watched AUV', async () => {
  await page.getByLabel('AUVs', { exact: true }).fill('32');
  await page.getByLabel('AUVs', { exact: true }).press('Enter');
  await page.waitForTimeout(800);
  const [area, legend, w, h] = await page.evaluate(async () => {
    const { app } = await import('./engine.js');
    const { canvases } = await import('./loop.js');
    const [, , pw, ph, n] = app.pg.plotArea(canvases.plotW, canvases.plotH);
    return [pw * ph, n, canvases.plotW, canvases.plotH];
  });
  assert.ok(area >= 0.7 * w * h, `plotting area ${area} of ${w} × ${h}`);
  assert.equal(legend, 4);
  await page.locator('#plot').screenshot({ path: `${SHOTS}plot-32.png` });
  // The panel's long list is a summary that expands.
  assert.match(await page.locator('#metrics').textContent(), /min [\d.]+, median [\d.]+, max [\d.]+ m over 32 AUVs/);
  await page.getByText("Every AUV's path length").click();
  await page.waitForFunction(() => document.getElementById('paths-list').textContent.includes('32: '));
});

test('the timeline scrubs back to a tick: the same run as a fresh one stopped there, and it goes on', async () => {
  await page.getByLabel('Speed', { exact: true }).selectOption('8');
  await page.waitForFunction(() => Number(document.getElementById('timeline').max) >= 400, null, { timeout: 15000 });
  await page.getByLabel('Timeline (tick)').fill('200');
  assert.equal(await page.getByRole('button', { name: 'Play' }).count(), 1, 'scrubbing pauses');
  const scrubbed = await page.evaluate(async () => {
    const { app, state } = await import('./engine.js');
    return [state()[app.S.TICK], app.pg.hashHex()];
  });
  assert.equal(scrubbed[0], 200);
  await page.screenshot({ path: `${SHOTS}timeline.png` });
  const fresh = await page.evaluate(async () => {
    const { app } = await import('./engine.js');
    app.pg.reset();
    app.pg.step(200);
    return app.pg.hashHex();
  });
  assert.equal(scrubbed[1], fresh);
});

test('an accessibility audit (axe-core) finds no violation, at rest and in use', async () => {
  assert.deepEqual(await audit(), []);
  // With the moving world's controls in use, an AUV selected, the path list open, scrubbed back.
  await page.getByLabel('Current', { exact: true }).selectOption('eddies');
  await page.getByText("Every AUV's path length").click();
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Timeline (tick)').fill('10');
  assert.deepEqual(await audit(), []);
  // The audit sees what it should: an input with no label is a violation.
  await page.evaluate(() => document.querySelector('main').append(Object.assign(document.createElement('input'), { id: 'unlabelled' })));
  assert.ok((await audit()).some((v) => v.startsWith('label:')), 'an unlabelled input passed the audit');
});

test('after zoom and pan, a drag moves the obstacle under the pointer', async () => {
  await page.getByRole('button', { name: 'Pause' }).click();
  const viewScale = () => page.evaluate(async () => (await import('./engine.js')).app.pg.viewScale());
  const fit = await viewScale();
  await page.getByRole('button', { name: 'Zoom in' }).click();
  await page.getByRole('button', { name: 'Zoom in' }).click();
  await page.locator('#world').focus();
  await page.keyboard.press('Alt+ArrowLeft');
  const before = await sharedScenario();
  const [cx, cy, scale] = await page.evaluate(async () => {
    const { app } = await import('./engine.js');
    return [...app.pg.obstacleCenterPx(1), app.pg.viewScale()];
  });
  assert.ok(scale > 2 * fit, `zoomed: ${scale} px/m`);
  const box = await page.locator('#world').boundingBox();
  await page.mouse.move(box.x + cx, box.y + cy);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(box.x + cx + 3 * k, box.y + cy);
  await page.mouse.up();
  const after = await sharedScenario();
  const dx = centre(after.obstacles[1])[0] - centre(before.obstacles[1])[0];
  assert.ok(Math.abs(dx - 30 / scale) < 0.02, `moved ${dx} m, expected ${30 / scale}`);
  await page.screenshot({ path: `${SHOTS}zoomed.png` });
  await page.getByRole('button', { name: 'Fit world' }).click();
  assert.equal(await viewScale(), fit);
});

test("the paper's figures run in the page, each with its caption, the same SVG as the CLI writes", async () => {
  await page.getByRole('button', { name: "Run and show the paper's figures" }).click();
  const figs = page.locator('#figures figure');
  assert.equal(await figs.count(), 5);
  const shown = await page.evaluate(() => Array.from(document.querySelectorAll('#figures img'), (i) => [i.dataset.file, decodeURIComponent(i.src.split(',').slice(1).join(','))]));
  // The CLI's `shoal figures` (built by the native tests before these run), seed 1.
  const cli = new globalThis.URL('../../target/release/shoal', import.meta.url).pathname;
  const out = mkdtempSync(`${tmpdir()}/shoal-figs-`);
  execFileSync(cli, ['figures', '--out', out, '--seed', '1']);
  for (const [file, svg] of shown) assert.equal(svg, readFileSync(`${out}/${file}`, 'utf8'), file);
  assert.match(await figs.nth(3).locator('figcaption').textContent(), /^Fig\. 4 — SOM/);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download fig5-pso-errors.svg' }).click()]);
  assert.equal(dl.suggestedFilename(), 'fig5-pso-errors.svg');
  await page.locator('#figures').screenshot({ path: `${SHOTS}figures.png` });
  assert.deepEqual(await audit(), [], 'the figures view passes the audit');
});

test('a phone-sized screen gets a usable layout', async () => {
  const p = await open(URL, { width: 390, height: 844 });
  const box = await p.locator('#world').boundingBox();
  assert.ok(box.width <= 390 && box.width > 300, `canvas ${box.width} px wide`);
  await p.screenshot({ path: `${SHOTS}phone.png`, fullPage: false });
  await p.close();
});

test('the deployable folder works under a sub-path', { skip: !process.env.SHOAL_DIST_URL }, async () => {
  const p = await open(process.env.SHOAL_DIST_URL);
  await p.waitForFunction(() => Number(document.querySelector('#metrics dd')?.textContent.split(' ')[0]) > 10);
  assert.equal((await sharedScenario(p)).name, 'paper');
  await p.close();
});
