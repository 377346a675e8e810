// Where the engine's time goes in the browser: Chromium's sampling profiler over the engine alone
// (`BenchWorld::benchmark`, the work of `shoal bench --agents N --obstacles M`), the functions with
// the most self time. Build with the names kept, serve, then run:
//   cargo xtask build --names && cargo xtask serve --port 8123   (in another shell)
//   node benches/wasm-profile.mjs [N/M] [http://127.0.0.1:8123/]     (default 1024/2)
// Without --names the wasm functions show as wasm-function[k]. (This is how the size-optimised
// build's un-inlined closures and iterator adapters were found: docs/PERFORMANCE.md.)
import { chromium } from 'playwright-core';

const args = process.argv.slice(2);
const [n, m] = (args.find((a) => a.includes('/') && !a.startsWith('http')) || '1024/2').split('/').map(Number);
const url = args.find((a) => a.startsWith('http')) || 'http://127.0.0.1:8123/';
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu'] });
const page = await browser.newPage();
await page.goto(`${url}?bench`);
await page.waitForFunction(() => document.getElementById('banner').dataset.phase !== 'loading' && globalThis.shoalBench);
const steps = Math.max(50, Math.round(2e6 / n));
// Warm up: V8 compiles hot wasm functions again with its optimising tier.
await page.evaluate(([n, m, s]) => { for (let k = 0; k < 4; k++) globalThis.shoalBench.engine(n, s, m); }, [n, m, Math.ceil(steps / 4)]);
const cdp = await page.context().newCDPSession(page);
await cdp.send('Profiler.enable');
await cdp.send('Profiler.setSamplingInterval', { interval: 50 });
await cdp.send('Profiler.start');
const ns = await page.evaluate(([n, m, s]) => globalThis.shoalBench.engine(n, s, m), [n, m, steps]);
const { profile } = await cdp.send('Profiler.stop');
await browser.close();
const byId = new Map(profile.nodes.map((node) => [node.id, node]));
const self = new Map();
let total = 0;
profile.samples.forEach((id, k) => {
  const name = byId.get(id).callFrame.functionName || '(anonymous)';
  self.set(name, (self.get(name) || 0) + profile.timeDeltas[k]);
  total += profile.timeDeltas[k];
});
console.log(`${n} AUVs, ${m} obstacles, ${steps} ticks: ${ns.toFixed(1)} ns per AUV-step; self time:`);
for (const [name, t] of [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 16)) {
  console.log(`${((100 * t) / total).toFixed(1).padStart(5)} %  ${name.replace(/::h[0-9a-f]{16}$/, '').slice(0, 120)}`);
}
