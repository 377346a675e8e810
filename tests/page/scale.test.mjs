// Page tests of scale (issue 11): a swarm at the core's limit, typed into the AUV field, gets a
// world that holds it, runs, and keeps the page answering; when the engine cannot keep up with the
// chosen speed the run goes slower than real time and the page says so beside the speed control.
// Run by `cargo xtask test` like playground.test.mjs.
import { test, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { SHOTS, run, open, inputWait, sharedScenario, toPage } from './helpers.mjs';

let page;
beforeEach(async () => { run.problems = []; page = await open(); });
afterEach(async () => {
  await page.close();
  assert.deepEqual(run.problems, [], 'the page logged errors');
});

/** Plays (or pauses) through the button, whatever the state was. */
async function play(p, on) {
  if ((await p.locator('#play').getAttribute('aria-pressed')) !== String(on)) await p.locator('#play').click();
}

const tick = (p) => p.evaluate(async () => { const { app, state } = await import('./engine.js'); return state()[app.S.TICK]; });

test('the most AUVs the core allows run in the page, slower than real time, and input keeps answering', async () => {
  const limit = await page.evaluate(async () => (await import('./pkg/shoal.js')).limits().agents);
  assert.ok(limit >= 10000, `the core's limit ${limit}`);
  const agents = page.getByLabel('AUVs', { exact: true });
  await agents.fill(String(limit));
  await agents.press('Enter');
  assert.equal(await page.locator('#agents-error').textContent(), '');
  // The page says why the view's scale changed.
  await page.waitForFunction(() => /The world grew from 100 × 60 m to \d+ × \d+ m to hold \d+ AUVs/.test(document.getElementById('message').textContent));
  const s = await sharedScenario(page);
  assert.equal(s.agents, limit);
  // The world grew to hold them (the paper's is 100 × 60 m), with its obstacles and goal as they were.
  const [w, h] = [s.bounds.max[0] - s.bounds.min[0], s.bounds.max[1] - s.bounds.min[1]];
  assert.ok(w * h >= limit * 1.5 * 1.5, `a ${w} × ${h} m world for ${limit} AUVs`);
  assert.deepEqual(s.goal, [90, 30]);
  assert.equal(s.obstacles.length, 2);
  await page.locator('#speed').selectOption('16');
  await play(page, true);
  const t0 = await tick(page);
  // 16× asks for 960 ticks a second; a tick of this swarm takes milliseconds, so the loop runs
  // what a frame's budget affords and says how far behind it is.
  await page.waitForFunction(() => /slower than real time: [0-9.]+×/.test(document.getElementById('speed-note').textContent), null, { timeout: 20000 });
  // The page keeps answering, though not always within a frame: at this size the tick is 7–9 ms in
  // wasm and the swarm's drawing 12–17 ms, and input measured 52–102 ms here (three rounds of 40
  // probes; 100–203 before the swarm was drawn in software, README "Performance"). 300 ms is
  // "answers", with room for a slow machine.
  const wait = await inputWait(page);
  assert.ok(wait < 300, `input answered within 300 ms while ${limit} AUVs run (${wait.toFixed(0)} ms)`);
  const t1 = await tick(page);
  assert.ok(t1 > t0 + 5, `the run goes on: tick ${t0} -> ${t1}`);
  // Every AUV is where the engine says, finite, inside the grown world.
  const ok = await page.evaluate(async () => {
    const { app } = await import('./engine.js');
    const rows = app.pg.trajectoryCsv().trim().split('\n');
    const last = rows[rows.length - 1].split(',')[0];
    return rows.filter((r) => r.startsWith(`${last},`)).map((r) => r.split(',').slice(2, 4).map(Number));
  });
  assert.equal(ok.length, limit);
  assert.ok(ok.every(([x, y]) => Number.isFinite(x) && Number.isFinite(y)));
  await page.screenshot({ path: `${SHOTS}swarm-${limit}.png` });
  // Back at the paper's scale, the note goes once the loop keeps up.
  await page.locator('#speed').selectOption('1');
  await agents.fill('4');
  await agents.press('Enter');
  await play(page, true);
  await page.waitForFunction(() => document.getElementById('speed-note').textContent === '', null, { timeout: 20000 });
});

test('a swarm drawn in software shows every AUV where the engine has it', async () => {
  // Past 1,024 discs a frame the page draws them into an image of its own (scene/pixels.rs); this
  // reads the canvas back at each AUV's centre.
  const agents = page.getByLabel('AUVs', { exact: true });
  await agents.fill('3000');
  await agents.press('Enter');
  await page.waitForFunction(() => document.getElementById('agents-error').textContent === '');
  const s = await sharedScenario(page);
  assert.equal(s.agents, 3000);
  const positions = await page.evaluate(async () => {
    const { app } = await import('./engine.js');
    const rows = app.pg.trajectoryCsv().trim().split('\n');
    const last = rows[rows.length - 1].split(',')[0];
    return rows.filter((r) => r.startsWith(`${last},`)).map((r) => r.split(',').slice(2, 4).map(Number));
  });
  assert.equal(positions.length, 3000);
  const box = await page.locator('#world').boundingBox();
  const points = [];
  for (const [x, y] of positions) {
    const at = await toPage(page, s, x, y);
    points.push([at.x - box.x, at.y - box.y]);
  }
  // The world's top-left corner (no AUV, obstacle or goal near it) gives the water's colour.
  const corner = await toPage(page, s, s.bounds.min[0] + 0.5, s.bounds.max[1] - 0.5);
  points.push([corner.x - box.x, corner.y - box.y]);
  const colours = await page.evaluate(async (points) => {
    await new Promise((r) => requestAnimationFrame(r));
    const c = document.getElementById('world');
    const k = c.width / c.getBoundingClientRect().width;
    const img = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    return points.map(([x, y]) => {
      const i = (Math.floor(y * k) * c.width + Math.floor(x * k)) * 4;
      return Array.from(img.data.slice(i, i + 4)).join(',');
    });
  }, points);
  const water = colours.pop();
  const shown = colours.filter((c) => c !== water && c !== '255,255,255,255' && c.endsWith(',255'));
  // Neighbours' outlines may cover a centre here and there; nearly all must show an AUV's fill.
  assert.ok(shown.length >= 0.9 * colours.length, `${shown.length} of ${colours.length} AUV centres drawn (water ${water})`);
  assert.ok(new Set(shown).size >= 4, `the AUVs' colours: ${[...new Set(shown)].join(' ')}`);
});
