// A personal plantar relief in the page (headless Chromium): a model with one stays the page's
// model through the model panel, its switch and a reopen of the same foot, and the Diagnose
// panel's relief map is drawn in plan view on its diverging scale.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openViewer, useBrowser } from './viewer_helpers.mjs';

useBrowser();

/**
 * A relief over a 0.27 x 0.12 m plan around the example's foot: the midfoot raised 4 mm, the
 * metatarsal heads lowered 1.5 mm, in bands across the sole (5 mm nodes).
 */
function bandRelief() {
  const [cols, rows, pitch] = [56, 25, 0.005];
  const heights = [];
  for (let r = 0; r < rows; r += 1) {
    for (let c = 0; c < cols; c += 1) {
      const x = (c * pitch) / 0.26;
      const band = (/** @type {number} */ centre, /** @type {number} */ width) => Math.exp(-(((x - centre) / width) ** 2));
      heights.push(0.004 * band(0.45, 0.08) - 0.0015 * band(0.72, 0.05));
    }
  }
  return { origin_m: [0, -0.06], pitch_m: pitch, cols, rows, heights_m: heights };
}

test('a model with a personal relief stays the page model through the model panel and a reopen', async () => {
  const { page, problems } = await openViewer();
  const pageModel = () => page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.session.model());
  const statistics = () => page.evaluate(() => JSON.stringify(/** @type {any} */ (window).stancelab.viewer.session.session.statistics()));
  const settled = () => page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.modelPanel.settled);
  const generic = await statistics();
  const relief = bandRelief();
  // What the Diagnose panel's onModel does with the final model (web/main.js).
  await page.evaluate(async (r) => {
    const v = /** @type {any} */ (window).stancelab.viewer;
    const model = { ...v.session.model, relief: r };
    v.modelPanel.show(model);
    await v.applyModel(model);
  }, relief);
  let model = await pageModel();
  assert.deepEqual(model.relief, relief, 'every height back from the module');
  assert.notEqual(await statistics(), generic, 'the relief is simulated');

  // The model panel offers it as one switch (no field per raster number) and keeps it
  // through a parameter change.
  assert.equal(await page.isChecked('#model-relief'), true);
  assert.match((await page.textContent('label[for="model-relief"]')) ?? '', /^personal plantar relief \(\d+ nodes, -1\.5 to \+4\.0 mm\)$/);
  assert.equal(await page.locator('[id^="model-relief-"]').count(), 0, 'no input per relief number');
  const stiffness = '#model-law-stiffness_pa_per_m';
  const k = Number(await page.inputValue(stiffness));
  await page.fill(stiffness, String(1.5 * k));
  await settled();
  model = await pageModel();
  assert.equal(model.law.stiffness_pa_per_m, 1.5 * k);
  assert.deepEqual(model.relief, relief, 'a parameter change keeps the relief');
  const shaped = await statistics();
  await page.uncheck('#model-relief');
  await settled();
  assert.equal((await pageModel()).relief, undefined, 'switched off: the generic sole');
  assert.notEqual(await statistics(), shaped);
  await page.check('#model-relief');
  await settled();
  assert.deepEqual((await pageModel()).relief, relief, 'switched on again');
  assert.equal(await statistics(), shaped, 'the same model, the same numbers');

  // Reopening the same file (another drive) keeps it; another file, with "keep this model"
  // ticked, opens with the rest of the model but without it.
  await page.selectOption('#drive', 'pressure');
  await page.waitForFunction(() => /** @type {any} */ (window).stancelab.viewer.session.drive === 'pressure');
  assert.deepEqual((await pageModel()).relief, relief, 'the same foot keeps its relief');
  await page.check('#keep-model');
  await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.loader.openUrl('../examples/tekscan/FrasP01R.asf'));
  await page.waitForFunction(() => /** @type {any} */ (window).stancelab.viewer.session.fileName.endsWith('.asf'));
  model = await pageModel();
  assert.equal(model.relief, undefined, 'another foot opens without it');
  assert.equal(model.law.stiffness_pa_per_m, 1.5 * k, 'the rest of the model carries over');
  assert.equal(await page.locator('#model-relief').count(), 0);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the relief map is drawn in plan view: heel left, medial (+y, right foot) up, raised and lowered apart', async () => {
  const { page, problems } = await openViewer();
  const seen = await page.evaluate(async () => {
    const m = await import(new URL('relief_map.js', location.href).href);
    // Two nodes on a 5 mm raster: +3 mm near the heel on the +y side, -3 mm under the forefoot
    // on the -y side; everything else zero.
    const [cols, rows, pitch] = [50, 20, 0.005];
    const heights = new Array(cols * rows).fill(0);
    heights[15 * cols + 5] = 0.003; // x = 0.025 m, y = +0.025 m
    heights[4 * cols + 40] = -0.003; // x = 0.2 m, y = -0.03 m
    const relief = { origin_m: [0, -0.05], pitch_m: pitch, cols, rows, heights_m: heights };
    const canvas = document.createElement('canvas');
    const limitMm = m.drawRelief(canvas, relief, null);
    const pixels = canvas.getContext('2d')?.getImageData(0, 0, canvas.width, canvas.height).data ?? new Uint8ClampedArray();
    /** @param {number} x @param {number} y sole frame, m */
    const at = (x, y) => {
      // drawRelief's mapping: the extent of the two node squares plus its 4 mm margin.
      const x0 = 0.025 - 0.0025 - 0.004;
      const y1 = 0.025 + 0.0025 + 0.004;
      const i = 4 * (Math.floor((y1 - y) * 1200) * canvas.width + Math.floor((x - x0) * 1200));
      return [...pixels.subarray(i, i + 4)];
    };
    const table = new Uint8Array(/** @type {Uint32Array} */ (m.RELIEF_TABLE).buffer);
    const entry = (/** @type {number} */ i) => [...table.subarray(4 * i, 4 * i + 4)];
    return {
      limitMm,
      size: [canvas.width, canvas.height],
      raised: at(0.025, 0.025),
      lowered: at(0.2, -0.03),
      between: at(0.1, 0),
      // +3 of 5 mm is entry round(0.8 x 255) = 204 of the ramp, -3 mm entry 51.
      plus3: entry(204),
      minus3: entry(51),
    };
  });
  assert.equal(seen.limitMm, 5, '3 mm on a 1-2-5 scale');
  // Extent: x 0.0185-0.2065 m, y -0.0365-0.0315 m at 1200 px/m.
  assert.deepEqual(seen.size, [Math.ceil(0.188 * 1200), Math.ceil(0.068 * 1200)]);
  assert.deepEqual(seen.raised, seen.plus3, 'the raised node at the heel, top left');
  assert.deepEqual(seen.lowered, seen.minus3, 'the lowered node under the forefoot, bottom right');
  assert.deepEqual(seen.between, [0, 0, 0, 0], 'zero nodes are transparent');
  assert.ok(seen.plus3[2] > seen.plus3[0] && seen.minus3[0] > seen.minus3[2], 'raised blue-green, lowered brown');
  assert.deepEqual(problems, []);
  await page.close();
});
