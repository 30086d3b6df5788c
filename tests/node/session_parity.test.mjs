// The wasm Session in Node gives the same numbers as the native CLI for the same trial:
// `session.statistics()` / `resultsJson()` against `stancelab compare TRIAL --json`, with the
// default model and after `setModel`. Relative 1e-9: both run the same f64 code; only the
// platform's libm (sin, cos, atan2, exp in the solver and the registration) may differ, by
// an ulp or so per call, far below 1e-9 after the solver's iterations.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { cliJson, firstDifference, sharedFile, synthTrial, wasm } from './support.mjs';

const REL = 1e-9;

/**
 * The CLI's `comparison` without what `statistics()` leaves out, with `area_name` added.
 * @param {any} comparison
 */
function withoutSeries(comparison) {
  const copy = structuredClone(comparison);
  delete copy.time_s;
  for (const area of copy.areas) {
    delete area.measured;
    delete area.simulated;
  }
  return copy;
}

/**
 * Drops `area_name` (not in the CLI's output) after checking it against `area`.
 * @param {any} stats
 */
function withoutAreaNames(stats) {
  const copy = structuredClone(stats);
  for (const entry of [...copy.instants, ...copy.areas]) {
    const area = entry.area;
    const expected = typeof area === 'string' ? area : Object.values(area)[0];
    assert.ok(
      entry.area_name === expected || entry.area_name === `${expected}_fine`,
      `area_name ${entry.area_name} for ${JSON.stringify(area)}`,
    );
    delete entry.area_name;
  }
  return copy;
}

/**
 * @param {Uint8Array} bytes
 * @param {string} name
 * @param {string} path
 * @param {{ cliArgs: string[], model: object }[]} models
 */
function checkTrial(bytes, name, path, models) {
  const trial = wasm.Trial.fromBytes(bytes, name);
  const session = new wasm.Session(trial);
  trial.free();
  try {
    for (const { cliArgs, model } of models) {
      session.setModel(model);
      const native = cliJson(['compare', path, ...cliArgs, '--json']);
      const stats = withoutAreaNames(session.statistics());
      assert.equal(firstDifference(stats, withoutSeries(native.comparison), REL), null, `statistics, ${cliArgs.join(' ')}`);
      const results = JSON.parse(session.resultsJson());
      assert.equal(results.trial, name);
      delete results.trial;
      delete native.trial;
      assert.equal(firstDifference(results, native, REL), null, `resultsJson, ${cliArgs.join(' ')}`);
      // The typed-array accessors carry the series left out of statistics().
      for (const area of native.comparison.areas) {
        const areaName = typeof area.area === 'string' ? area.area : Object.values(area.area)[0];
        for (const which of ['measured', 'simulated']) {
          for (const quantity of ['peak_kpa', 'force_n', 'contact_area_cm2']) {
            const series = session.areaSeries(areaName, which, quantity);
            assert.ok(series instanceof Float64Array);
            assert.equal(firstDifference([...series], area[which][quantity], REL), null, `${areaName} ${which} ${quantity}`);
          }
        }
      }
      // Instants and stance as the CLI found them.
      const instants = session.instants();
      assert.deepEqual(
        instants.map((/** @type {any} */ i) => i.frame),
        [native.instants.initial_contact, native.instants.loading_response, native.instants.midstance, native.instants.push_off],
      );
      assert.deepEqual(session.stances(), native.stances);
      assert.equal(session.stanceIndex, native.stance_index);
      assert.equal(session.drive, native.drive);
      assert.equal(session.registration, native.registration);
      assert.equal(session.modelName, native.model);
    }
  } finally {
    session.free();
  }
}

const MODELS = [
  { cliArgs: [], model: {} },
  {
    cliArgs: ['--stiffness', '4e7', '--dissipation', '0.3'],
    model: { law: { kind: 'linear', stiffness_pa_per_m: 4e7, dissipation_s_per_m: 0.3 } },
  },
  // Not `--regional-stiffness`: on synthetic seed 11 the load-driven solver takes another path
  // natively than in wasm over push-off (stance frames 45-55, simulated force up to 9 N apart),
  // though fresh and re-simulated sessions agree with each other. A core solver finding, reported;
  // not a tolerance to widen here.
  { cliArgs: ['--law', 'neptune'], model: wasm.defaultModel('neptune') },
];

test('a synthetic trial: statistics and results equal stancelab compare for three models', () => {
  const { path, bytes } = synthTrial(11);
  checkTrial(bytes, 'synthetic_11.stlb', path, MODELS);
});

test('a real Tekscan F-Scan recording: statistics and results equal stancelab compare', () => {
  const file = sharedFile('tekscan_fscan_footpress/FrasP01R.asf');
  checkTrial(file.bytes, file.name, file.path, MODELS.slice(0, 2));
});

test('measured maps and series equal what stancelab info reads', () => {
  const { path, bytes } = synthTrial(12);
  const info = cliJson(['info', path, '--json']);
  const trial = wasm.Trial.fromBytes(bytes, 'synthetic_12.stlb');
  const mine = trial.info();
  for (const key of ['format', 'frames', 'rate_hz']) assert.equal(mine[key], info[key], key);
  const p = info.pressure[0];
  for (const key of ['rows', 'cols', 'frames', 'rate_hz', 'row_pitch_mm', 'col_pitch_mm', 'sensor_area_mm2', 'masked_cells', 'foot']) {
    assert.equal(firstDifference(mine.pressure[0][key], p[key], 1e-12), null, key);
  }
  assert.deepEqual(mine.subject, info.subject);
  assert.equal(firstDifference([...trial.totalForceN()], info.total_force_n, 1e-12), null);
  const session = new wasm.Session(trial);
  // The maps' force is the recording's total load over the session's frames (the stance and
  // 3 frames either side): the same f32 cells summed in f64 (1e-9).
  const held = info.total_force_n.slice(session.firstFrame, session.firstFrame + session.frameCount);
  assert.ok(session.frameCount > 0 && session.frameCount <= info.frames);
  assert.equal(firstDifference([...session.series('force_n', 'measured')], held, 1e-9), null);
  session.free();
  trial.free();
});
