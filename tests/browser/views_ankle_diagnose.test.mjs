// The page's Ankle and Diagnose tabs in headless Chromium: the ankle view draws seed 002's
// stance from the module, and the Diagnose panel runs the workflow in a Web Worker, can be
// cancelled, and hands its final model to the page.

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
  await page.screenshot({ path: join(OUTPUT_DIR, 'ankle-view.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the Diagnose panel runs in a worker, cancels, and sets the page model', async () => {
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
  await page.waitForFunction(
    (old) => JSON.stringify(/** @type {any} */ (window).stancelab.viewer.session.session.model()) !== old,
    before,
    { timeout: 30_000 },
  );
  const model = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.session.model());
  assert.ok(model.law.dissipation_s_per_m > 0, JSON.stringify(model));
  assert.ok((await page.locator('#panel-diagnose canvas.diagnose-map').count()) >= 2, 'residual maps before and after');
  await page.screenshot({ path: join(OUTPUT_DIR, 'diagnose-panel.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});
