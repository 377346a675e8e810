// What the page tests share: the browser, opening the page (console errors collected), the
// scenario a link carries, world ↔ page coordinates, the accessibility audit.
import { before, after } from 'node:test';
import { mkdirSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { chromium } from 'playwright-core';

export const URL = process.env.SHOAL_URL || 'http://127.0.0.1:8000/';
export const SHOTS = new globalThis.URL('../../target/page-shots/', import.meta.url).pathname;
mkdirSync(SHOTS, { recursive: true });

/** The browser, and what the open pages logged as errors or warnings (a test clears it). */
export const run = { browser: null, problems: [] };

before(async () => {
  run.browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run'],
  });
});
after(async () => { await run.browser?.close(); });

export async function open(url = URL, viewport = { width: 1400, height: 1000 }, before = null) {
  const p = await run.browser.newPage({ viewport });
  p.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') run.problems.push(`${m.type()}: ${m.text()}`); });
  p.on('pageerror', (e) => run.problems.push(`pageerror: ${e.message}`));
  // A script to run in the page before its own (a browser without some feature, say).
  if (before) await p.addInitScript(before);
  await p.goto(url);
  await p.waitForFunction(() => document.getElementById('banner').dataset.phase !== 'loading');
  return p;
}

/**
 * The scenario the page's URL carries, once the page's last write has landed: as edited, i.e. the
 * link opened in a fresh engine and run to its last recorded edit (a link carries the scenario at
 * tick 0 and every edit with its tick once anything was edited).
 */
export async function sharedScenario(p) {
  return p.evaluate(async () => {
    const share = await import('./share.js');
    const { Playground } = await import('./pkg/shoal.js');
    await share.written();
    const text = await share.readShared();
    const r = JSON.parse(text);
    if (!r.edits) return r;
    const other = new Playground('sandbox');
    other.loadJson(text);
    other.step(r.edits.at(-1).tick);
    const s = JSON.parse(other.scenarioCompact());
    other.free();
    return s;
  });
}

/** World metres → page pixels, the engine's View::fit with its 12 px margin. */
export async function toPage(p, scenario, x, y) {
  const box = await p.locator('#world').boundingBox();
  const b = scenario.bounds;
  const [w, h] = [b.max[0] - b.min[0], b.max[1] - b.min[1]];
  const scale = Math.min((box.width - 24) / w, (box.height - 24) / h);
  const ox = (box.width - w * scale) / 2;
  const oy = (box.height - h * scale) / 2;
  return { x: box.x + ox + (x - b.min[0]) * scale, y: box.y + oy + (b.max[1] - y) * scale, scale };
}

export function centre(o) {
  if (o.center) return o.center;
  const n = o.vertices.length;
  return o.vertices.reduce((a, v) => [a[0] + v[0] / n, a[1] + v[1] / n], [0, 0]);
}

/** axe-core's audit of the page as it is now: the violations, each with its rule and nodes. */
export async function audit(p) {
  const axe = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
  await p.evaluate(axe);
  return p.evaluate(async () => {
    // eslint-disable-next-line no-undef
    const r = await axe.run(document);
    return r.violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`);
  });
}


/**
 * How long input waits: the longest a task queued at 40 moments over about 2 s waited for the main
 * thread (what a click waits before its handler runs; playwright's own click adds its round trips,
 * several frames).
 */
export function inputWait(p) {
  return p.evaluate(() => new Promise((done) => {
    const waits = [];
    const probe = () => {
      const t0 = performance.now();
      const ch = new MessageChannel();
      ch.port1.onmessage = () => {
        waits.push(performance.now() - t0);
        if (waits.length < 40) setTimeout(probe, 37 + (waits.length * 13) % 29); else done(Math.max(...waits));
      };
      ch.port2.postMessage(0);
    };
    probe();
  }));
}

/**
 * The banner's phases from now until the run ends (arrived, stalled, unreachable) or `ms` pass:
 * every change, even several within one frame (each record carries the value it replaced).
 */
export function phasesUntilEnd(p, ms) {
  return p.evaluate((ms) => new Promise((resolve) => {
    const b = document.getElementById('banner');
    const phases = [b.dataset.phase];
    const ended = () => ['arrived', 'stalled', 'unreachable'].includes(b.dataset.phase);
    new MutationObserver((records) => {
      for (const r of records) {
        const next = records[records.indexOf(r) + 1];
        const value = next ? next.oldValue : b.dataset.phase;
        if (phases[phases.length - 1] !== value) phases.push(value);
      }
      if (ended()) resolve(phases);
    }).observe(b, { attributes: true, attributeFilter: ['data-phase'], attributeOldValue: true });
    setTimeout(() => resolve(phases), ms);
  }), ms);
}
