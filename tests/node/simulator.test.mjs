// A `Simulator` (what the page's simulation worker holds) prepares the trial as a `Session`
// does; a session that adopts its maps (`adoptSimulation`) holds what `setModel` would have
// given, number for number, and refuses maps that cannot be its own without losing its model.

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { ROOT, wasm } from './support.mjs';

const bytes = readFileSync(new URL('examples/synthetic.stlb', ROOT).pathname);
const model = { law: { kind: 'linear', stiffness_pa_per_m: 1.4e7, dissipation_s_per_m: 0.4 } };

test('adopting a Simulator’s maps is setModel, number for number', () => {
  const trial = wasm.Trial.fromBytes(bytes, 'synthetic.stlb', undefined);
  const simulator = new wasm.Simulator(trial, {});
  const adopted = new wasm.Session(trial, {});
  const set = new wasm.Session(trial, {});
  try {
    const framesPa = simulator.simulate(model);
    assert.ok(framesPa instanceof Float64Array);
    assert.equal(framesPa.length, adopted.frameCount * adopted.rows * adopted.cols);
    adopted.adoptSimulation(model, framesPa);
    set.setModel(model);
    assert.deepEqual(adopted.model(), set.model());
    assert.deepEqual(adopted.statistics(), set.statistics());
    assert.deepEqual(adopted.series('force_n', 'simulated'), set.series('force_n', 'simulated'));
    for (const f of [0, Math.floor(set.frameCount / 2), set.frameCount - 1]) {
      assert.deepEqual(adopted.simulatedFrameView(f).slice(), set.simulatedFrameView(f).slice());
    }
  } finally {
    simulator.free();
    adopted.free();
    set.free();
    trial.free();
  }
});

test('maps of another size, or with a negative pressure, are refused and the session keeps its model', () => {
  const trial = wasm.Trial.fromBytes(bytes, 'synthetic.stlb', undefined);
  const session = new wasm.Session(trial, {});
  try {
    const before = session.statistics();
    const size = session.frameCount * session.rows * session.cols;
    assert.throws(() => session.adoptSimulation(model, new Float64Array(size - 1)), {
      message: `simulated maps not taken: ${size - 1} values, but this session's maps have ${size} (frames x rows x cols); simulate with a session of the same trial, stance and drive`,
    });
    const negative = new Float64Array(size);
    negative[5] = -2;
    assert.throws(() => session.adoptSimulation(model, negative), /value 5 is -2; pressures are finite and not negative/);
    assert.throws(() => session.adoptSimulation({ law: { kind: 'cubic' } }, new Float64Array(size)), /unknown variant `cubic`/);
    assert.deepEqual(session.statistics(), before);
    assert.equal(session.model().law.stiffness_pa_per_m, wasm.defaultModel('linear').law.stiffness_pa_per_m);
    assert.throws(() => new wasm.Simulator(trial, { model }), /unknown field `model`/);
  } finally {
    session.free();
    trial.free();
  }
});
