// Page tests of scale: a swarm at the core's limit, typed into the AUV field, gets a
// world that holds it, runs, and keeps the page answering; when the engine cannot keep up with the
// chosen speed the run goes slower than real time and the page says so beside the speed control.
// Run by `cargo xtask test` like playground.test.mjs.
import { test, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { SHOTS, URL, open, inputWait, run, sharedScenario, toPage, phasesUntilEnd } from './helpers.mjs';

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

/** The AUVs' positions at the last logged tick, metres. */
const positions = (p) => p.evaluate(async () => {
  const { app } = await import('./engine.js');
  const rows = app.pg.trajectoryCsv().trim().split('\n');
  const last = rows[rows.length - 1].split(',')[0];
  return rows.filter((r) => r.startsWith(`${last},`)).map((r) => r.split(',').slice(2, 4).map(Number));
});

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
  // The page keeps answering: at this size the tick is 7–9 ms in wasm, the engine gets 16 ms of a
  // frame at 16× and the swarm's drawing 12, and input measured 40–62 ms here (three rounds of 40
  // probes; 100–203 before the swarm was drawn in software, docs/PERFORMANCE.md). 200 ms is
  // "answers", with room for a slow machine.
  const wait = await inputWait(page);
  assert.ok(wait < 200, `input answered within 200 ms while ${limit} AUVs run (${wait.toFixed(0)} ms)`);
  const t1 = await tick(page);
  assert.ok(t1 > t0 + 5, `the run goes on: tick ${t0} -> ${t1}`);
  // Every AUV is where the engine says, finite, inside the grown world.
  const ok = await positions(page);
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

/**
 * The colours ("r,g,b,a") of the world canvas's pixels within `reach` pixels of each AUV's centre
 * (a square block), and the water's colour at the world's top-right corner (where the goal's side
 * of the paper's world is empty).
 */
async function around(p, s, reach) {
  // One mapping from metres to the canvas's CSS pixels (View::fit, as toPage has it).
  const box = await p.locator('#world').boundingBox();
  const o = await toPage(p, s, s.bounds.min[0], s.bounds.max[1]);
  const px = ([x, y]) => [o.x - box.x + (x - s.bounds.min[0]) * o.scale, o.y - box.y + (s.bounds.max[1] - y) * o.scale];
  const centres = (await positions(p)).map(px);
  const corner = px([s.bounds.max[0] - 0.5, s.bounds.max[1] - 0.5]);
  return p.evaluate(async ([centres, corner, reach]) => {
    await new Promise((r) => requestAnimationFrame(r));
    const c = document.getElementById('world');
    const k = c.width / c.getBoundingClientRect().width;
    // Read through a copy (the world's canvas is not one to read back from often).
    const copy = document.createElement('canvas');
    [copy.width, copy.height] = [c.width, c.height];
    const g = copy.getContext('2d', { willReadFrequently: true });
    g.drawImage(c, 0, 0);
    const img = g.getImageData(0, 0, c.width, c.height);
    const at = (x, y) => {
      const i = (y * c.width + x) * 4;
      return Array.from(img.data.slice(i, i + 4)).join(',');
    };
    const blocks = centres.map(([x, y]) => {
      const [cx, cy] = [Math.floor(x * k), Math.floor(y * k)];
      const out = [];
      for (let dy = -reach; dy <= reach; dy++) for (let dx = -reach; dx <= reach; dx++) out.push(at(cx + dx, cy + dy));
      return out;
    });
    return { blocks, centres, water: at(Math.floor(corner[0] * k), Math.floor(corner[1] * k)) };
  }, [centres, corner, reach]);
}

/**
 * The fill of each of 8 AUVs drawn by the canvas itself (one of each of the palette's 8 colours):
 * the commonest colour of the 5 × 5 pixels about its centre (its heading's whisker and its outline
 * take a few). Pauses the page.
 */
async function eightFills(p) {
  await play(p, false);
  const agents = p.getByLabel('AUVs', { exact: true });
  await agents.fill('8');
  await agents.press('Enter');
  await p.waitForFunction(() => document.getElementById('agents-error').textContent === '');
  const few = await around(p, await sharedScenario(p), 2);
  const fill = few.blocks.map((b) => {
    const n = new Map();
    for (const c of b) n.set(c, (n.get(c) || 0) + 1);
    return [...n.entries()].sort((a, b) => b[1] - a[1])[0][0];
  });
  assert.equal(new Set(fill).size, 8, `eight colours: ${fill.join(' ')}`);
  assert.ok(!fill.includes(few.water));
  return fill;
}

/**
 * Checks that the `n` AUVs of the world shown are each drawn where the engine has it, and in its
 * colour when `fill` (eightFills) is given.
 */
async function swarmShown(p, n, fill) {
  const s = await sharedScenario(p);
  assert.equal(s.agents, n);
  // 2.5 px discs: their solid fill is the pixels about the centre.
  const many = await around(p, s, 1);
  assert.equal(many.blocks.length, n);
  if (fill) {
    // AUV i wears colour i mod 8, and the colours are drawn in turn, 0 to 7: an AUV that no disc
    // drawn after it covers (none of a later colour, or of its own and a later number, within 6 px:
    // two 2.5 px discs and the block's pixel) shows the very colour the canvas drew for the AUV of
    // that number. (Numbered to suit their slots, neighbours in a crowd have neighbouring numbers.)
    const c = many.centres;
    const covered = c.map(([x, y], i) => c.some(([u, v], j) => {
      const later = j % 8 > i % 8 || (j % 8 === i % 8 && j > i);
      return later && Math.hypot(u - x, v - y) < 6;
    }));
    const wearing = many.blocks.map((b, i) => [b, i % 8, covered[i]]).filter(([, , under]) => !under);
    assert.ok(wearing.length >= 24, `${wearing.length} of ${n} AUVs uncovered`);
    const same = wearing.filter(([b, k]) => b.includes(fill[k])).length;
    assert.ok(same >= 0.9 * wearing.length, `${same} of ${wearing.length} AUVs in the canvas's colours`);
  }
  const drawn = many.blocks.filter((b) => b.some((c) => c !== many.water)).length;
  assert.ok(drawn >= 0.99 * n, `${drawn} of ${n} AUVs drawn (water ${many.water})`);
}

test('a swarm drawn in software shows every AUV where the engine has it, in its colour', async () => {
  // Past 1,024 discs a frame the page draws them into an image of its own (scene/pixels.rs); 8 AUVs
  // are drawn by the canvas itself, so they give the colours to expect. Paused, so the AUVs stay
  // where the log has them.
  const fill = await eightFills(page);
  const agents = page.getByLabel('AUVs', { exact: true });
  await agents.fill('3000');
  await agents.press('Enter');
  await page.waitForFunction(() => document.getElementById('agents-error').textContent === '');
  await swarmShown(page, 3000, fill);
});

/** The world canvas's pixels after the next frame, kept in the page as `globalThis[name]`. */
const keepPixels = (p, name) => p.evaluate(async (name) => {
  await new Promise((r) => requestAnimationFrame(r));
  const c = document.getElementById('world');
  const copy = document.createElement('canvas');
  [copy.width, copy.height] = [c.width, c.height];
  const g = copy.getContext('2d', { willReadFrequently: true });
  g.drawImage(c, 0, 0);
  globalThis[name] = g.getImageData(0, 0, c.width, c.height).data;
}, name);

test('a larger swarm is drawn in a Web Worker, as the page would draw it, where the engine has it after it moved', async () => {
  // Past 8,192 discs (10,000 AUVs and their key points) the image is drawn by the page's
  // rasteriser in a worker (raster.js, src/web/swarm.rs) and shown a frame or two later.
  await play(page, false);
  const agents = page.getByLabel('AUVs', { exact: true });
  await agents.fill('10000');
  await agents.press('Enter');
  await page.waitForFunction(() => document.getElementById('agents-error').textContent === '');
  // It moves (an image of the start would show the AUVs where they were), then stops.
  const t0 = await tick(page);
  await play(page, true);
  await page.waitForFunction(async (t0) => { const { app, state } = await import('./engine.js'); return state()[app.S.TICK] > t0 + 10; }, t0);
  await play(page, false);
  // The worker has caught up when it has drawn nothing new for a few frames.
  const shown = await page.evaluate(async () => {
    const { app } = await import('./engine.js');
    const r = app.raster;
    const frame = () => new Promise((f) => requestAnimationFrame(f));
    for (let still = 0, last = -1; still < 5; await frame()) {
      still = r.pending === 0 && r.drawn === last ? still + 1 : 0;
      last = r.drawn;
    }
    return { failed: r.failed, drawn: r.drawn, shown: r.shown };
  });
  assert.equal(shown.failed, '');
  assert.ok(shown.drawn > 0 && shown.shown > 0, `the worker drew ${shown.drawn} tapes, ${shown.shown} images shown`);
  await swarmShown(page, 10000, null);
  await keepPixels(page, 'byWorker');
  const after = await page.evaluate(async () => (await import('./engine.js')).app.raster.shown);
  assert.ok(after > shown.shown, 'the frames read were drawn from the worker\'s image');
  // The same frame drawn on the page's thread: the very same pixels.
  await page.evaluate(async () => (await import('./engine.js')).app.pg.setRaster(null));
  await keepPixels(page, 'byPage');
  const differ = await page.evaluate(() => {
    let n = 0;
    for (let i = 0; i < globalThis.byPage.length; i += 4) {
      for (let c = 0; c < 4; c++) if (globalThis.byPage[i + c] !== globalThis.byWorker[i + c]) { n++; break; }
    }
    return { n, of: globalThis.byPage.length / 4 };
  });
  assert.equal(differ.n, 0, `${differ.n} of ${differ.of} pixels differ between the worker's image and the page's`);
});

test('a browser that refuses the worker still draws a large swarm, on the page\'s thread', async () => {
  // Before the page's scripts: every Worker refused, as where module workers are not allowed.
  const p = await open(URL, undefined, () => { globalThis.Worker = function Worker() { throw new Error('no workers here'); }; });
  try {
    assert.equal(await p.evaluate(async () => (await import('./engine.js')).app.raster), null);
    await play(p, false);
    const agents = p.getByLabel('AUVs', { exact: true });
    await agents.fill('10000');
    await agents.press('Enter');
    await p.waitForFunction(() => document.getElementById('agents-error').textContent === '');
    assert.equal(await p.locator('#fatal').isHidden(), true);
    await swarmShown(p, 10000, null);
  } finally {
    await p.close();
  }
});

test('the shape preview shows the filled shape for the N typed', async () => {
  const label = () => page.locator('#shape-preview').getAttribute('aria-label');
  assert.match(await label(), /The rigid shape for 4 AUVs, 8 × 6 m/);
  for (const n of [16, 256, 1000]) {
    const agents = page.getByLabel('AUVs', { exact: true });
    await agents.fill(String(n));
    await agents.press('Enter');
    await page.waitForFunction((n) => document.getElementById('shape-preview').getAttribute('aria-label').includes(`for ${n} AUVs`), n);
    // Compact: its extent grows as √N (4 m spacing: within 2 · 1.5 · s · √N across).
    const [, w, h] = /, (\d+) × (\d+) m/.exec(await label()).map(Number);
    assert.ok(Math.max(w, h) <= 2 * 1.5 * 4 * Math.sqrt(n), `${n} AUVs: ${w} × ${h} m`);
    // Drawn: the canvas is not blank.
    const inked = await page.evaluate(() => {
      const c = document.getElementById('shape-preview');
      // Read through a copy (the preview is not a canvas to read back from often).
      const copy = document.createElement('canvas');
      [copy.width, copy.height] = [c.width, c.height];
      const g = copy.getContext('2d', { willReadFrequently: true });
      g.drawImage(c, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      let k = 0;
      for (let i = 3; i < d.length; i += 4) if (d[i] > 0) k++;
      return k;
    });
    assert.ok(inked > 20, `${n} AUVs: ${inked} pixels drawn`);
  }
});

test('swarms of 16 to 10,000 in the paper\'s world form, pass the gap, restore and arrive, and the log names the column', async () => {
  await page.getByLabel('Speed', { exact: true }).selectOption('16');
  for (const n of [16, 64, 256, 1000, 10000]) {
    const agents = page.getByLabel('AUVs', { exact: true });
    await agents.fill(String(n));
    await agents.press('Enter');
    await page.waitForFunction((n) => document.getElementById('shape-preview').getAttribute('aria-label').includes(`for ${n} AUVs`), n);
    await play(page, true);
    const seen = await phasesUntilEnd(page, 90000);
    const t = seen.indexOf('transforming');
    assert.ok(t > 0, `${n} AUVs: no transforming in ${seen}`);
    assert.ok(seen.indexOf('restoring', t) > t, `${n} AUVs: no restoring after the switch in ${seen}`);
    assert.equal(seen[seen.length - 1], 'arrived', `${n} AUVs: ${seen}`);
    const log = await page.locator('#log').textContent();
    assert.match(log, /→ (line|column of \d+ lanes)/, `${n} AUVs: the switch's words`);
    // No two hulls touched (the paper's r_auv is 0.5 m): the run's smallest centre distance.
    const closest = await page.evaluate(async () => { const { app, state } = await import('./engine.js'); return state()[app.S.RUN_SEPARATION]; });
    assert.ok(closest >= 1.0, `${n} AUVs: two centres ${closest} m apart`);
  }
});
