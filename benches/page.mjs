// Page benchmarks (ARCHITECTURE.md, "Budgets"), not tests: frame time at the paper's scale, with 256, 1,000 and 10,000 AUVs (the
// swarm's image in the page's Web Worker, and at 10,000 also on the page's thread), frames as
// played (1,000 to 16,384 AUVs at 1x and 16x), the software rasteriser for a swarm, the
// wasm step cost (the playground's, and the engine alone in the paper's and the benchmark world at N = 4…16,384), and the gzipped size of wasm + glue. Run after `cargo xtask serve`:
//   node benches/page.mjs [http://127.0.0.1:8000/]
import { chromium } from 'playwright-core';
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';

const url = process.argv[2] || 'http://127.0.0.1:8000/';
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run'],
});
const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
const t0 = Date.now();
await page.goto(`${url}?bench`);
await page.waitForFunction(() => document.getElementById('banner').dataset.phase !== 'loading' && globalThis.shoalBench);
const firstFrameMs = Date.now() - t0;
const r = await page.evaluate(async () => ({
  frame4: await globalThis.shoalBench.frame(4, 300),
  frame256: await globalThis.shoalBench.frame(256, 120),
  step4: globalThis.shoalBench.step(4, 700),
  step256: globalThis.shoalBench.step(256, 2000),
  engine4: globalThis.shoalBench.engine(4, 700),
  engine256: globalThis.shoalBench.engine(256, 2000),
  // Large swarms, with the trails and the virtual formation drawn (the other overlays off).
  frame1k: await globalThis.shoalBench.frame(1000, 30, ['rings', 'field', 'labels', 'heat', 'forces', 'pso']),
  // (30 frames at 10,000: ten averaged too few for this machine's noise to settle, the budget's line.)
  frame10k: await globalThis.shoalBench.frame(10000, 30, ['rings', 'field', 'labels', 'heat', 'forces', 'pso']),
  frame10kHere: await globalThis.shoalBench.frame(10000, 30, ['rings', 'field', 'labels', 'heat', 'forces', 'pso'], true),
  frame16k: await globalThis.shoalBench.frame(16384, 20, ['rings', 'field', 'labels', 'heat', 'forces', 'pso']),
  // The benchmark world (`shoal bench --agents N --obstacles M`), the engine alone: the best of
  // three, each after 10 ticks of warm-up.
  grid: Object.fromEntries([4, 64, 1024, 16384].flatMap((n) => [2, 20].map((m) => {
    const steps = Math.max(100, Math.min(4000, Math.round(4e6 / n)));
    let best = Infinity;
    for (let k = 0; k < 3; k++) best = Math.min(best, globalThis.shoalBench.engine(n, steps, m));
    return [`${n}/${m}`, best];
  }))),
}));
// What a user sees: the page's own loop playing for 4 s (after 1 s to settle), the gaps between
// animation frames (the browser's painting included) and the long tasks, at 1x and 16x.
r.paced = {};
for (const n of [1000, 10000, 16384]) {
  for (const speed of [1, 16]) {
    r.paced[`${n} at ${speed}x`] = await page.evaluate(([n, speed]) => globalThis.shoalBench.paced(n, 4000, speed, ['rings', 'field', 'labels', 'heat', 'forces', 'pso']), [n, speed]);
  }
}
// The software rasteriser for a swarm alone (scene/pixels.rs): 10,000 outlined discs a frame, best of 5.
r.discs = await page.evaluate(async () => {
  const { benchDiscs } = await import('./pkg/shoal.js');
  benchDiscs(10000, 5);
  let best = Infinity;
  for (let k = 0; k < 5; k++) {
    const t0 = performance.now();
    benchDiscs(10000, 20);
    best = Math.min(best, (performance.now() - t0) / 20);
  }
  return best;
});
await browser.close();
const gz = (f) => gzipSync(readFileSync(new URL(`../www/pkg/${f}`, import.meta.url)), { level: 9 }).length;
console.log(`first frame (load to banner): ${firstFrameMs} ms`);
const parts = (f) => Object.entries(f.parts).map(([k, v]) => `${k} ${v.toFixed(2)}`).join(', ');
console.log(`frame, paper scale (4 AUVs, all overlays): ${r.frame4.total.toFixed(2)} ms (${parts(r.frame4)})`);
console.log(`frame, 256 AUVs (all overlays): ${r.frame256.total.toFixed(2)} ms (${parts(r.frame256)})`);
console.log(`frame, 1,000 AUVs (trails, virtual formation): ${r.frame1k.total.toFixed(2)} ms (${parts(r.frame1k)})`);
const worker = (f) => `; the worker drew ${f.raster.tapes} tapes in ${f.frames} frames, ${f.raster.ms.toFixed(1)} ms a tape`;
r.frame10k.frames = 30;
r.frame16k.frames = 20;
console.log(`frame, 10,000 AUVs (trails, virtual formation): ${r.frame10k.total.toFixed(2)} ms (${parts(r.frame10k)}${worker(r.frame10k)})`);
console.log(`frame, 10,000 AUVs, the swarm drawn on the page's thread: ${r.frame10kHere.total.toFixed(2)} ms (${parts(r.frame10kHere)})`);
console.log(`frame, 16,384 AUVs (trails, virtual formation): ${r.frame16k.total.toFixed(2)} ms (${parts(r.frame16k)}${worker(r.frame16k)})`);
for (const [key, f] of Object.entries(r.paced)) {
  console.log(`playing, ${key} (trails, virtual formation): frames ${f.median.toFixed(1)} ms apart (median), 95th percentile ${f.p95.toFixed(1)}, longest ${f.max.toFixed(1)}; ${f.long} long tasks (longest ${f.longMax.toFixed(0)} ms); ${f.frames} frames, ${f.tapes} tapes drawn by the worker`);
}
console.log(`10,000 discs drawn in software (wasm): ${r.discs.toFixed(2)} ms a frame`);
console.log(`wasm step, paper preset, the session's: 4 AUVs ${r.step4.toFixed(1)} ns, 256 AUVs ${r.step256.toFixed(1)} ns per AUV-step`);
console.log(`wasm step, paper preset, the engine alone (as shoal bench natively): 4 AUVs ${r.engine4.toFixed(1)} ns, 256 AUVs ${r.engine256.toFixed(1)} ns per AUV-step`);
console.log(`wasm step, benchmark world, the engine alone (as shoal bench --agents N --obstacles M), ns per AUV-step: ${Object.entries(r.grid).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(', ')}`);
console.log(`gzipped: wasm ${(gz('shoal_bg.wasm') / 1024).toFixed(1)} KiB + glue ${(gz('shoal.js') / 1024).toFixed(1)} KiB`);
