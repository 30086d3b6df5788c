// The pure part of web/relief_map.js (relief -> pixels, the scale's limit), run in Node: the
// browser test covers drawing on a real canvas.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { rgb } from 'd3-color';
import { interpolateBrBG } from 'd3-scale-chromatic';

import { hasRelief, niceLimitMm, RELIEF_TABLE, reliefPixels, reliefSummary } from '../../web/relief_map.js';

/** @param {number} pixel a packed RGBA pixel @returns {number[]} */
const bytes = (pixel) => [...new Uint8Array(Uint32Array.of(pixel).buffer)];

test('the scale limit is 1, 2 or 5 x 10^k mm at or above the largest height', () => {
  assert.deepEqual([0, 0.4, 1, 1.2, 3, 4, 5, 12, Number.NaN].map(niceLimitMm), [1, 0.5, 1, 2, 5, 5, 5, 20, 1]);
});

test('the table runs from BrBG(0), brown (lowered), to BrBG(1), blue-green (raised)', () => {
  const ends = [interpolateBrBG(0), interpolateBrBG(1)].map((css) => {
    const c = rgb(css);
    return [c.r, c.g, c.b, 255];
  });
  assert.deepEqual(bytes(RELIEF_TABLE[0]), ends[0]);
  assert.deepEqual(bytes(RELIEF_TABLE[RELIEF_TABLE.length - 1]), ends[1]);
});

test('pixels: seen from above (last row on top), zero nodes transparent, symmetric, clamped', () => {
  // 2 rows x 3 cols; row 0 is y = origin (the bottom of the image).
  const relief = {
    origin_m: /** @type {[number, number]} */ ([0, 0]),
    pitch_m: 0.005,
    cols: 3,
    rows: 2,
    heights_m: [0.002, -0.002, 0, 0.009, 0, -0.0005],
  };
  const summary = reliefSummary(relief);
  assert.deepEqual(summary, { nonzero: 4, nodes: 6, minMm: -2, maxMm: 9, limitMm: 10 });
  const pixels = reliefPixels(relief, 2);
  const top = RELIEF_TABLE.length - 1;
  const at = (/** @type {number} */ t) => RELIEF_TABLE[Math.round(t * top)];
  // Image row 0 is relief row 1: +9 mm clamped to the top, 0 transparent, -0.5 mm at 3/8.
  assert.deepEqual([...pixels.subarray(0, 3)], [RELIEF_TABLE[top], 0, at(0.375)]);
  // Image row 1 is relief row 0: +-2 mm at the two ends.
  assert.deepEqual([...pixels.subarray(3, 6)], [RELIEF_TABLE[top], RELIEF_TABLE[0], 0]);
  assert.throws(() => reliefPixels({ ...relief, heights_m: [0] }, 2), /1 heights, expected 2 x 3 = 6/);
  assert.equal(hasRelief({ relief }), true);
  assert.equal(hasRelief({ relief: { ...relief, heights_m: [0, 0, 0, 0, 0, 0] } }), false);
  assert.equal(hasRelief({ law: { kind: 'linear' } }), false);
});
