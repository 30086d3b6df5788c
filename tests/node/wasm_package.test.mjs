// Loads pkg/ exactly as an embedding page or script would: import the ES module that
// `wasm-pack build --target web` wrote, then initSync() with the .wasm bytes read from disk.
// Build pkg/ first: ./scripts/build-wasm.sh (./scripts/test.sh does it); support.mjs loads it.

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { PKG_DIR as pkgDir, wasm } from './support.mjs';

/** Unit square in z = 0, m, as two counter-clockwise triangles. */
const SQUARE_M = new Float64Array([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]);
const SQUARE_TRIANGLES = new Uint32Array([0, 1, 2, 0, 2, 3]);

test('version() is the version wasm-pack wrote into pkg/package.json', () => {
  const pkgJson = JSON.parse(readFileSync(new URL('package.json', pkgDir), 'utf8'));
  assert.equal(wasm.version(), pkgJson.version);
});

test('the unit square has area 1 m2', () => {
  // 0.5 + 0.5 from products of 0 and 1: exact in IEEE 754.
  assert.equal(wasm.mesh_area(SQUARE_M, SQUARE_TRIANGLES), 1);
});

test('a regular 64-gon fan has the closed-form area (n/2) r^2 sin(2 pi / n)', () => {
  const n = 64;
  const radiusM = 0.05;
  const positions = [0, 0, 0];
  const triangles = [];
  for (let k = 0; k < n; k += 1) {
    const angle = (2 * Math.PI * k) / n;
    positions.push(radiusM * Math.cos(angle), radiusM * Math.sin(angle), 0);
    triangles.push(0, 1 + k, 1 + ((k + 1) % n));
  }
  const expectedM2 = (n / 2) * radiusM ** 2 * Math.sin((2 * Math.PI) / n);
  const areaM2 = wasm.mesh_area(new Float64Array(positions), new Uint32Array(triangles));
  // 64 triangles, each rounded at ~1e-16 relative, and JS's cos/sin vs the closed form:
  // 1e-12 relative is far above rounding and far below a wrong triangle (1/64 of the area).
  assert.ok(
    Math.abs(areaM2 - expectedM2) <= 1e-12 * expectedM2,
    `area ${areaM2} m2, expected ${expectedM2} m2`,
  );
});

test('a bad mesh throws an Error with the Rust message', () => {
  assert.throws(() => wasm.mesh_area(SQUARE_M, new Uint32Array([0, 1, 9])), {
    name: 'Error',
    message: 'triangle 0 refers to vertex 9 but the mesh has only 4 vertices',
  });
  assert.throws(() => wasm.mesh_area(SQUARE_M.subarray(0, 11), SQUARE_TRIANGLES), {
    message: /^positions has 11 numbers, which is not a multiple of 3/,
  });
  assert.throws(() => wasm.mesh_area(new Float64Array(), new Uint32Array()), {
    message: /^the mesh is empty/,
  });
});

test('the module keeps working after an error (no poisoned state)', () => {
  assert.throws(() => wasm.mesh_area(SQUARE_M, new Uint32Array([0, 0, 1])));
  assert.equal(wasm.mesh_area(SQUARE_M, SQUARE_TRIANGLES), 1);
});
