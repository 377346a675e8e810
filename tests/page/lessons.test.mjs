// The lessons file (www/lessons.json) and its checker (www/lesson-check.js), without a browser:
// every lesson is well formed and names real presets; a fault is named by its path; conditions hold
// when they should.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { conditionFault, holds, lessonsFault } from '../../www/lesson-check.js';

const file = JSON.parse(readFileSync(new globalThis.URL('../../www/lessons.json', import.meta.url), 'utf8'));
const cli = new globalThis.URL('../../target/release/shoal', import.meta.url).pathname;
const presets = execFileSync(cli, ['presets'], { encoding: 'utf8' }).split('\n').map((l) => l.split(/\s+/)[0]).filter(Boolean);

test('the lessons file is well formed and its steps load real presets', () => {
  assert.ok(presets.includes('paper') && presets.includes('som-failure'), presets.join(','));
  assert.equal(lessonsFault(file, presets), '');
  const steps = file.lessons.find((l) => l.id === 'paper').steps;
  assert.ok(steps.length >= 6 && steps.length <= 8, `${steps.length} steps`);
});

test('a fault in a lesson is named by its path', () => {
  const bad = (f) => { const c = structuredClone(file); f(c); return lessonsFault(c, presets); };
  assert.match(bad((c) => { c.lessons[0].steps[2].preset = 'atlantis'; }), /^lessons\[0\]\.steps\[2\]\.preset: "atlantis" is not a preset/);
  assert.match(bad((c) => { c.lessons[0].steps[1].done = { evnt: 'x' }; }), /^lessons\[0\]\.steps\[1\]\.done: must have exactly one of/);
  assert.match(bad((c) => { c.lessons[0].steps[1].done = { all: [{ phase: 'line' }, { param: 'w' }] }; }), /^lessons\[0\]\.steps\[1\]\.done\.all\[1\]: a param condition needs/);
  assert.match(bad((c) => { c.lessons[0].steps[0].done = { event: 'converged', wat: 'formed' }; }), /done\.wat: unknown member/);
  assert.match(bad((c) => { c.lessons.push(structuredClone(c.lessons[0])); }), /^lessons\[1\]\.id: "paper" is taken/);
  assert.match(bad((c) => { delete c.lessons[0].steps[3].watch; }), /^lessons\[0\]\.steps\[3\]\.watch: must be text/);
  assert.equal(conditionFault({ compare: false }, 'c'), 'c.compare: must be true');
});

test('conditions hold when the run says so', () => {
  const run = {
    events: [{ reason: { kind: 'start' } }, { reason: { kind: 'converged', what: 'formed' } }],
    phase: 'tracking', outcome: 'running', tracker: 'pso', params: { influence_distance: 8, escape: false },
    overlays: new Set(['trails']), compare: false, edits: 0,
  };
  assert.equal(holds({ event: 'converged', what: 'formed' }, run), true);
  assert.equal(holds({ event: 'converged', what: 'restored' }, run), false);
  assert.equal(holds({ all: [{ tracker: 'pso' }, { phase: 'tracking' }] }, run), true);
  assert.equal(holds({ any: [{ phase: 'stalled' }, { outcome: 'arrived' }] }, run), false);
  assert.equal(holds({ param: 'influence_distance', not: 8 }, run), false);
  assert.equal(holds({ param: 'escape', is: false }, run), true);
  assert.equal(holds({ overlay: 'heat' }, run), false);
  assert.equal(holds({ compare: true }, { ...run, compare: true }), true);
  assert.equal(holds({ edited: true }, run), false);
});
