// The Trials panel's worker: runs a batch off the page's thread (the live view keeps its frames),
// one run at a time through the engine's TrialRunner, and posts the runs' JSON lines in chunks (at
// most every 100 ms) so the page can show progress. The page cancels by terminating the worker.
import init, { TrialRunner } from './pkg/shoal.js';

let ready = null;

onmessage = async ({ data }) => {
  ready ??= init();
  try {
    await ready;
    const { json, worlds, first, count } = data;
    const runner = new TrialRunner(json, worlds);
    postMessage({ header: runner.header(first, count) });
    const from = BigInt(first);
    let lines = [];
    let last = performance.now();
    for (let k = 0; k < count; k++) {
      lines.push(runner.run(String(from + BigInt(k))));
      const now = performance.now();
      if (now - last > 100 || k === count - 1) {
        postMessage({ lines });
        lines = [];
        last = now;
      }
    }
    runner.free();
    postMessage({ done: true });
  } catch (e) {
    postMessage({ error: String(e.message || e) });
  }
};
