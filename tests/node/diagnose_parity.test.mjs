// The diagnosis in wasm (the page's Diagnose panel, `diagnoseTrial`) and natively
// (`stancelab diagnose --json`) is the same computation to the last bit: every
// transcendental function goes through the pure-Rust libm on both targets (clippy.toml
// forbids std's), and the optimiser's path does not depend on how many threads evaluate its
// Jacobian columns. Work run side by side natively (candidates, finalists) runs on forks of
// the simulation cache that are joined in the work's order, so even the counts of contact
// simulations run are the same. The whole report is compared, numbers exactly.

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { ROOT, cliJson, firstDifference, wasm } from './support.mjs';

test('the wasm diagnosis of the example trial is the native one, number for number', () => {
  const path = new URL('examples/synthetic.stlb', ROOT).pathname;
  let native = cliJson(['diagnose', path, '--json']);
  delete native.trial;
  delete native.seconds;

  const trial = wasm.Trial.fromBytes(readFileSync(path), 'synthetic.stlb');
  let report;
  try {
    const result = wasm.diagnoseTrial(trial, undefined, undefined);
    report = JSON.parse(result.json());
    result.free();
  } finally {
    trial.free();
  }
  const nativeTotal = native.simulations;
  assert.equal(firstDifference(report, native, 0), null);
  assert.deepEqual(report, native);
  // The report is not trivially equal: it holds a fitted stiffness and simulations run.
  assert.ok(native.final_calibration.parameters.stiffness_pa_per_m.value > 0);
  assert.ok(nativeTotal > 10);
});
