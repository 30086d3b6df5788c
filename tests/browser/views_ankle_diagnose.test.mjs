// The page's Ankle and Diagnose tabs in headless Chromium: the ankle view draws seed 002's
// stance from the module, and the Diagnose panel runs the workflow in a Web Worker, can be
// cancelled, shows the sole it ran on with its relief, hands its final model to the page, and
// leaves the page as it was when it fails.

import assert from 'node:assert/strict';
import { join } from 'node:path';
import { test } from 'node:test';

import { OUTPUT_DIR } from './support.mjs';
import { openViewer, useBrowser } from './viewer_helpers.mjs';

useBrowser();

test('the Ankle tab shows the talar pressure of the default stance', async () => {
  const { page, problems } = await openViewer();
  await page.click('#tab-ankle');
  const readout = page.locator('#panel-ankle [data-role="readout"]');
  await readout.waitFor({ timeout: 60_000 });
  await page.waitForFunction(
    () => /MPa/.test(document.querySelector('#panel-ankle [data-role="readout"]')?.textContent ?? ''),
    undefined,
    { timeout: 60_000 },
  );
  const text = (await readout.textContent()) ?? '';
  const peak = Number(/peak ([\d.]+) MPa/.exec(text)?.[1]);
  // Seed 002's literature range for the peak (1.9-14 MPa) at the view's start point (78 %).
  assert.ok(peak > 1.9 && peak < 14, `peak ${peak} MPa in "${text}"`);
  // The readout is the module's own summary at that point.
  const expected = await page.evaluate(() => {
    const wasm = /** @type {any} */ (window).stancelab.wasm;
    const stance = new wasm.AnkleStance('{}');
    const points = stance.points();
    const k = Math.round(0.78 * (points - 1));
    const summary = JSON.parse(stance.summariesJson('edem'))[k];
    stance.free();
    return summary.peak_pressure_pa / 1e6;
  });
  assert.equal(peak.toFixed(2), expected.toFixed(2));
  assert.ok((await page.locator('#panel-ankle .uplot').count()) >= 1, 'EDEM/DEM contact-area chart');
  // The plan view has its orientation and its colour scale: the top tick is the largest peak
  // over the stance of either model (the module's summaries).
  const scale = await page.evaluate(() => {
    const wasm = /** @type {any} */ (window).stancelab.wasm;
    const stance = new wasm.AnkleStance('{}');
    const peaks = ['edem', 'dem'].flatMap((m) => JSON.parse(stance.summariesJson(m)).map((/** @type {any} */ p) => p.peak_pressure_pa));
    stance.free();
    const ticks = [...document.querySelectorAll('#panel-ankle [data-role="talus-ticks"] span')].map((t) => t.textContent);
    const labels = [...document.querySelectorAll('#panel-ankle .ankle-plan .axis-label')].map((t) => t.textContent);
    return { maxMpa: Math.max(...peaks) / 1e6, ticks, labels };
  });
  assert.deepEqual(scale.ticks, [`${scale.maxMpa.toFixed(2)} MPa`, `${(scale.maxMpa / 2).toFixed(2)} MPa`, '0 MPa']);
  assert.deepEqual(scale.labels, ['anterior ↑', 'medial →']);
  await page.screenshot({ path: join(OUTPUT_DIR, 'ankle-view.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the Diagnose panel runs in a worker, cancels, and proposes its final model for the page', async () => {
  const { page, problems } = await openViewer();
  await page.click('#tab-diagnose');
  const run = page.locator('#panel-diagnose button', { hasText: 'Diagnose' });
  const cancel = page.locator('#panel-diagnose button', { hasText: 'Cancel' });
  const status = page.locator('#panel-diagnose .diagnose-status');
  await run.waitFor({ timeout: 30_000 });

  await run.click();
  await page.waitForFunction(
    () => /^Step/.test(document.querySelector('#panel-diagnose .diagnose-status')?.textContent ?? ''),
    undefined,
    { timeout: 60_000 },
  );
  await cancel.click();
  assert.equal(await status.textContent(), 'Cancelled.');

  const before = await page.evaluate(() => JSON.stringify(/** @type {any} */ (window).stancelab.viewer.session.session.model()));
  const started = Date.now();
  await run.click();
  await page.waitForFunction(
    () => /^(Named|No missing effect)/.test(document.querySelector('#panel-diagnose .diagnose-status')?.textContent ?? ''),
    undefined,
    { timeout: 240_000 },
  );
  const seconds = (Date.now() - started) / 1000;
  const text = (await status.textContent()) ?? '';
  console.log(`diagnose in the browser: ${seconds.toFixed(1)} s: ${text}`);
  // The synthetic example was made with 1 s/m of dissipation and k = 1e7 Pa/m; the page starts
  // from the undamped default model, so damping must be named.
  assert.match(text, /^Named: .*damping/);
  // Proposed, not applied: the page keeps its model until the user applies the final one.
  const apply = page.locator('#panel-diagnose [data-role="apply"] button');
  assert.match((await page.locator('#panel-diagnose [data-role="apply"] p').textContent()) ?? '', /^Final model: k [\d.]+ MPa\/m, dissipation [\d.]+ s\/m/);
  assert.equal(await page.evaluate(() => JSON.stringify(/** @type {any} */ (window).stancelab.viewer.session.session.model())), before);
  await apply.click();
  assert.equal(await apply.textContent(), 'Applied to the page');
  await page.waitForFunction(
    (old) => JSON.stringify(/** @type {any} */ (window).stancelab.viewer.session.session.model()) !== old,
    before,
    { timeout: 30_000 },
  );
  const model = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.session.model());
  assert.ok(model.law.dissipation_s_per_m > 0, JSON.stringify(model));
  assert.ok((await page.locator('#panel-diagnose canvas.diagnose-map').count()) >= 2, 'residual maps before and after');
  // In plain words: the effect's meaning, parameters with units, areas by name, no raw JSON;
  // the residual maps at the size of the page's maps.
  const panelText = (await page.locator('#panel-diagnose .diagnose-results').textContent()) ?? '';
  assert.match(panelText, /Step 1: damping: the tissue loses energy/);
  assert.match(panelText, /dissipation [\d.]+ s\/m \((± [\d.]+|no standard error)\)/);
  assert.doesNotMatch(panelText, /[{}"]/, 'no JSON in the panel');
  const mapWidth = await page.locator('#panel-diagnose canvas.diagnose-map').first().evaluate((c) => c.getBoundingClientRect().width);
  assert.ok(mapWidth >= 100, `residual map ${mapWidth} px wide`);
  await page.screenshot({ path: join(OUTPUT_DIR, 'diagnose-panel.png'), fullPage: true });

  await checkSoleSection(page, model);
  assert.deepEqual(problems, []);
  await page.close();
});

/**
 * After a diagnosis on the example (default: personalised sole): the panel names the sole the
 * final model runs on. With no relief fitted (on the example the named damping brings the
 * error to the noise floor) it gives the generic sole's held-out RMSE and draws no map;
 * with one, the held-out RMSE on the generic and on the personal sole, and the final model's
 * relief over the sole outline the module gives, on its own scale.
 * @param {import('playwright-core').Page} page
 * @param {any} model the page's model after the diagnosis
 */
async function checkSoleSection(page, model) {
  const sole = (await page.locator('#panel-diagnose [data-role="sole"]').textContent()) ?? '';
  console.log(`diagnose sole: ${sole}`);
  // No relief fitted (the catalogue explained the misfit down to the noise floor): the panel
  // says so with the generic sole's error, draws no map, and the page model has no relief.
  const generic_only = /^Sole: generic \(the parametric sole, no relief fitted\)\. Held-out RMSE on the generic sole ([\d.]+) kPa\.$/.exec(sole);
  if (generic_only !== null) {
    const g = Number(generic_only[1]);
    assert.ok(g > 0.5 && g < 200, sole);
    assert.equal(await page.locator('#panel-diagnose canvas.relief-map').count(), 0);
    assert.equal(model.relief ?? null, null, 'no relief on the page model');
    return;
  }
  const rmse = /generic sole ([\d.]+) kPa, (?:on the personal sole|with the personal fit) ([\d.]+) kPa/.exec(sole);
  assert.ok(rmse !== null, sole);
  const [generic, personal] = [Number(rmse[1]), Number(rmse[2])];
  // Held-out pressure RMSE of a walking stance: a few to a few tens of kPa on either sole.
  assert.ok(generic > 0.5 && generic < 200 && personal > 0.5 && personal < 200, sole);
  const heights = /** @type {number[]} */ (model.relief?.heights_m ?? []);
  const personalised = heights.some((h) => h !== 0);
  // The sentence names the sole the page now simulates: the final model reached the page with
  // its relief (or without one).
  assert.equal(sole.startsWith('Sole: personalised'), personalised, `${sole}; page model relief: ${heights.length} heights`);

  const drawn = await page.evaluate(() => {
    const canvas = /** @type {HTMLCanvasElement | null} */ (document.querySelector('#panel-diagnose canvas.relief-map'));
    if (canvas === null) return null;
    const pixels = canvas.getContext('2d')?.getImageData(0, 0, canvas.width, canvas.height).data ?? new Uint8ClampedArray();
    let [opaque, painted] = [0, 0];
    for (let i = 3; i < pixels.length; i += 4) {
      opaque += pixels[i] === 255 ? 1 : 0;
      painted += pixels[i] > 0 ? 1 : 0;
    }
    return { width: canvas.width, height: canvas.height, opaque, painted, limitMm: Number(canvas.dataset.limitMm) };
  });
  assert.ok(drawn !== null, 'a relief map');
  // The module's sole outline sets the extent (1200 px/m): a foot of about 0.26 x 0.1 m, heel
  // to toes across, its outline (about 0.7 m long, 840 px) stroked 1.5 px wide, antialiased.
  assert.ok(drawn.width > 250 && drawn.width < 400 && drawn.height > 80 && drawn.height < drawn.width, `${drawn.width} x ${drawn.height}`);
  assert.ok(drawn.painted > 800, `${drawn.painted} pixels painted: the outline`);
  const legend = (await page.locator('#panel-diagnose .relief-legend').textContent()) ?? '';
  assert.match(legend, /^lowered \u2212[\d.]+ mm.*\+[\d.]+ mm raised$/);
  const caption = (await page.locator('#panel-diagnose .relief-figure figcaption').textContent()) ?? '';
  if (personalised) {
    const maxMm = Math.max(...heights.map((h) => Math.abs(h))) * 1e3;
    assert.ok(drawn.limitMm >= maxMm && drawn.limitMm < 2.5 * maxMm, `limit ${drawn.limitMm} mm for ${maxMm} mm`);
    const nodePx = (1200 * model.relief.pitch_m) ** 2;
    const nonzero = heights.filter((h) => h !== 0).length;
    assert.ok(drawn.opaque > 0.5 * nonzero * nodePx, `${drawn.opaque} opaque pixels for ${nonzero} nodes`);
    assert.match(caption, new RegExp(`^Personal plantar relief of the final model.*: ${nonzero} of ${heights.length} nodes`));
  } else {
    assert.match(caption, /the sole stays the generic one\.$/);
  }
}

test('a failing diagnosis leaves the open trial and the current model as they are', async () => {
  const { page, problems } = await openViewer();
  // The worker fails as the module's errors make it fail: first an error message after a
  // progress report (a stance too short, a model that cannot be simulated), then an exception
  // the worker does not catch.
  const workers = [
    `self.onmessage = () => {
       self.postMessage({ type: 'progress', progress: { step: 0, stage: 'calibrating the base model', fraction_of_step: 0 } });
       self.postMessage({ type: 'error', message: 'the stance has 3 frames; calibration needs at least 10' });
     };`,
    `throw new Error('the worker could not start');`,
  ];
  let served = 0;
  await page.route('**/web/diagnose_worker.js', (route) =>
    route.fulfill({ contentType: 'text/javascript', body: workers[Math.min(served++, workers.length - 1)] }),
  );
  await page.click('#tab-diagnose');
  const run = page.locator('#panel-diagnose button', { hasText: 'Diagnose' });
  await run.waitFor({ timeout: 30_000 });
  const state = () =>
    page.evaluate(() => {
      const viewer = /** @type {any} */ (window).stancelab.viewer;
      return {
        file: viewer.session.fileName,
        model: JSON.stringify(viewer.session.session.model()),
        panel: JSON.stringify(viewer.modelPanel.model),
        statistics: JSON.stringify(viewer.session.session.statistics()),
        same: viewer.session === /** @type {any} */ (window).openSession,
      };
    });
  await page.evaluate(() => {
    /** @type {any} */ (window).openSession = /** @type {any} */ (window).stancelab.viewer.session;
  });
  const before = await state();
  for (const expected of [/^Error: the stance has 3 frames/, /^Error: .*the worker could not start/]) {
    await run.click();
    await page.waitForFunction(
      () => /^Error/.test(document.querySelector('#panel-diagnose .diagnose-status')?.textContent ?? ''),
      undefined,
      { timeout: 30_000 },
    );
    assert.match((await page.locator('#panel-diagnose .diagnose-status').textContent()) ?? '', expected);
    assert.deepEqual(await state(), before);
    assert.equal(await run.isEnabled(), true, 'the panel can run again');
    assert.equal(await page.locator('#panel-diagnose .diagnose-results > *').count(), 0, 'no results shown');
  }
  assert.equal(served, 2);
  assert.deepEqual(problems.filter((p) => !p.includes('the worker could not start')), []);
  await page.close();
});

test('a kept personal outline is named, drawn over the dashed generic one, and reaches the model panel', async () => {
  const { page, problems } = await openViewer();
  // A worker that answers as the module does when the diagnosis ended on a personal outline
  // and no relief: the diagnosis JSON, the final model with its outline, the generic and the
  // personal outline of the sole (an ellipse 0.26 x 0.09 m and the same 10 % wider).
  const worker = `self.onmessage = () => {
    const n = 64, generic = new Float64Array(2 * n), personal = new Float64Array(2 * n);
    for (let i = 0; i < n; i += 1) {
      const a = (2 * Math.PI * i) / n;
      generic[2 * i] = personal[2 * i] = 0.13 + 0.13 * Math.cos(a);
      generic[2 * i + 1] = 0.045 * Math.sin(a);
      personal[2 * i + 1] = 0.0495 * Math.sin(a);
    }
    const outline = { stations_m: [0.02, 0.24], shift_m: [0, 0], scale: [1.1, 1.1] };
    const calibration = { rmse_held_out_kpa: 4.2 };
    const d = {
      steps: [], no_missing_effect: false, unexplained: null, personalised: null,
      base: { rmse_held_out_kpa: 6.5 }, final_calibration: calibration,
      outline: { warp: outline, calibration, kept: true, generic_bands: [],
        notes: ['outline kept generic at 25-58 % of the foot\\'s length: not in full contact across (arch, toes)'] },
      final_model: { outline },
    };
    self.postMessage({ type: 'done', json: JSON.stringify(d), finalModel: JSON.stringify({ outline }), rows: 2, cols: 2,
      frames: 1, before: new Float32Array(4), after: new Float32Array(4), outline: generic, personalOutline: personal });
  };`;
  await page.route('**/web/diagnose_worker.js', (route) => route.fulfill({ contentType: 'text/javascript', body: worker }));
  await page.click('#tab-diagnose');
  await page.locator('#panel-diagnose button', { hasText: 'Diagnose' }).click();
  const sole = page.locator('#panel-diagnose [data-role="sole"]');
  await sole.waitFor({ timeout: 30_000 });
  assert.match((await page.locator('#panel-diagnose [data-role="apply"] p').textContent()) ?? '', /^Final model: the personal outline\./);
  await page.locator('#panel-diagnose [data-role="apply"] button').click();
  const text = (await sole.textContent()) ?? '';
  assert.match(text, /^Sole: personal outline \(no relief fitted\)\. Held-out RMSE on the generic sole 6\.50 kPa\. Personal outline \(the plan fitted to the footprint\) kept: held-out RMSE 4\.20 kPa\. outline kept generic at 25-58 %/);
  const canvas = page.locator('#panel-diagnose canvas.relief-map');
  assert.equal(await canvas.getAttribute('data-personal-outline'), 'true');
  // The wider personal ellipse sets the extent: 0.26 m + margins across, 0.099 m + margins up.
  const size = await canvas.evaluate((c) => [/** @type {HTMLCanvasElement} */ (c).width, /** @type {HTMLCanvasElement} */ (c).height]);
  assert.ok(size[1] > 0.099 * 1200 && size[1] < 0.099 * 1200 + 60, `${size}`);
  assert.match((await page.locator('#panel-diagnose .relief-figure figcaption').textContent()) ?? '', /the personal outline solid, the generic one dashed/);
  // The final model reached the page with its outline, shown as a switch that is on.
  await page.waitForFunction(() => /** @type {any} */ (window).stancelab.viewer.modelPanel.model.outline !== undefined, undefined, { timeout: 30_000 });
  const toggle = page.locator('#model-outline');
  assert.equal(await toggle.isChecked(), true);
  assert.match((await page.locator('label[for="model-outline"]').textContent()) ?? '', /^personal outline \(widths up to 10 % changed/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the same trial diagnosed on a fresh page and after another trial was open gives the same report', async () => {
  const { page, problems } = await openViewer();
  const diagnose = async () => {
    await page.click('#tab-diagnose');
    const run = page.locator('#panel-diagnose button', { hasText: 'Diagnose' });
    await run.waitFor({ timeout: 30_000 });
    await run.click();
    await page.waitForFunction(
      () => /^(Named|No missing effect|Nothing named)/.test(document.querySelector('#panel-diagnose .diagnose-status')?.textContent ?? ''),
      undefined,
      { timeout: 240_000 },
    );
    const text = (await page.locator('#panel-diagnose .diagnose-results').textContent()) ?? '';
    await page.click('#tab-compare');
    return text;
  };
  const fresh = await diagnose();
  // Another trial with another model, then the first one again.
  await page.selectOption('#example', { index: 1 });
  await page.click('#open-example');
  await page.waitForFunction(() => document.getElementById('trial-file')?.textContent === 'FrasP01R.asf', undefined, { timeout: 30_000 });
  const k = Number(await page.inputValue('#model-law-stiffness_pa_per_m'));
  await page.fill('#model-law-stiffness_pa_per_m', String(3 * k));
  await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.modelPanel.settled);
  await page.selectOption('#example', { index: 0 });
  await page.click('#open-example');
  await page.waitForFunction(() => document.getElementById('trial-file')?.textContent === 'synthetic.stlb', undefined, { timeout: 30_000 });
  const again = await diagnose();
  assert.ok(fresh.length > 200, fresh);
  assert.equal(again, fresh);
  assert.deepEqual(problems, []);
  await page.close();
});
