// The wasm package and the native CLI give the same numbers for the same mesh and poses:
// `contactStance` in Node against `stancelab contact --law dem` (relative 1e-12: both run the
// same f64 code; only the platform's libm could differ, and this path uses none).

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { cliPath, ROOT as root, wasm } from './support.mjs';

const cli = cliPath();

const meshPath = new URL('tests/peer/opensim/test_body.obj', root).pathname;
const posesPath = new URL('tests/peer/opensim/rocking_poses.csv', root).pathname;

/**
 * @param {number} a
 * @param {number} b
 * @param {number} scale
 */
function close(a, b, scale) {
  return Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(scale));
}

for (const dissipation of [0, 0.5]) {
  test(`contactStance equals the native CLI (dissipation ${dissipation} s/m)`, () => {
    const native = JSON.parse(
      execFileSync(cli, [
        'contact', '--mesh', meshPath, '--poses', posesPath, '--law', 'dem',
        '--stiffness', '2e7', '--dissipation', String(dissipation),
      ], { encoding: 'utf8' }),
    );
    const out = wasm.contactStance(readFileSync(meshPath), 'test_body.obj', readFileSync(posesPath), 2e7, dissipation);
    assert.ok(out instanceof Float64Array);
    assert.equal(out.length, native.frames.length * 8);
    let loaded = 0;
    native.frames.forEach((/** @type {any} */ f, /** @type {number} */ i) => {
      const row = out.subarray(i * 8, i * 8 + 8);
      const fz = f.force[2];
      assert.ok(close(row[0], f.t, 1), `t of frame ${i}`);
      for (let k = 0; k < 3; k += 1) assert.ok(close(row[1 + k], f.force[k], fz), `force ${k} of frame ${i}`);
      assert.ok(close(row[6], f.contact_area, 1), `area of frame ${i}`);
      if (f.cop === null) {
        assert.ok(Number.isNaN(row[4]) && Number.isNaN(row[5]));
      } else {
        loaded += 1;
        assert.ok(close(row[4], f.cop[0], 1) && close(row[5], f.cop[1], 1), `cop of frame ${i}`);
      }
    });
    assert.ok(loaded > 100, `only ${loaded} loaded frames`);
  });
}

test('a bad poses file is a JS Error with the reason, and the module keeps working', () => {
  assert.throws(
    () => wasm.contactStance(readFileSync(meshPath), 'test_body.obj', new TextEncoder().encode('t,x\n0,0\n'), 2e7, 0),
    (/** @type {unknown} */ e) => e instanceof Error && /qw/.test(e.message),
  );
  const out = wasm.contactStance(readFileSync(meshPath), 'test_body.obj', readFileSync(posesPath), 2e7, 0);
  assert.equal(out.length % 8, 0);
});

test('DefaultStance maps carry the simulated vertical force and free their memory', () => {
  const stance = new wasm.DefaultStance('right', 4e7, 0.3);
  const summary = stance.summary();
  const k = 75;
  const map = stance.pressureMapKpa(k);
  assert.equal(map.length, stance.rows * stance.cols);
  const cellArea = stance.pitchM * stance.pitchM;
  const mappedN = map.reduce((/** @type {number} */ s, /** @type {number} */ v) => s + v, 0) * 1e3 * cellArea;
  // The map is f32 kPa: 1e-5 relative covers its rounding over ~600 loaded cells.
  assert.ok(Math.abs(mappedN - summary[k * 6 + 1]) < 1e-5 * summary[k * 6 + 1], `${mappedN} vs ${summary[k * 6 + 1]}`);
  assert.throws(() => stance.pressureMapKpa(stance.frameCount), /does not exist/);
  stance.free();
  // A freed handle is unusable (wasm-bindgen nulls its pointer), not silently reused.
  assert.throws(() => stance.summary());
});
