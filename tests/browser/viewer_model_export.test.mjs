// The viewer's model panel and exports (headless Chromium): a parameter change re-simulates
// and the statistics follow, a bad value keeps the previous model; PNG, CSV and JSON exports
// hold the module's numbers.

import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { test } from 'node:test';

import { OUTPUT_DIR } from './support.mjs';
import { assertStatisticsMatch, openViewer, shownAndModuleStatistics, useBrowser } from './viewer_helpers.mjs';

useBrowser();

test('a model change re-simulates: the statistics follow, a bad value keeps the previous model', async () => {
  const { page, problems } = await openViewer();
  const before = await shownAndModuleStatistics(page);
  const stiffness = '#model-law-stiffness_pa_per_m';
  const k = Number(await page.inputValue(stiffness));
  await page.fill(stiffness, String(3 * k));
  await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.modelPanel.settled);
  const after = await shownAndModuleStatistics(page);
  assertStatisticsMatch(after);
  assert.notDeepEqual(after.module, before.module, 'a 3x stiffer law changes the statistics');
  const model = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.session.model());
  assert.equal(model.law.stiffness_pa_per_m, 3 * k);

  await page.fill(stiffness, '-1');
  await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.modelPanel.settled);
  assert.match((await page.textContent('#model-status')) ?? '', /^Not applied, the previous model stays: \S/);
  const kept = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.session.model());
  assert.equal(kept.law.stiffness_pa_per_m, 3 * k);
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  assert.deepEqual(problems, []);
  await page.close();
});

test('exports: maps as PNG, statistics and series as CSV, results as JSON', async () => {
  const { page, problems } = await openViewer();
  /** @param {string} button */
  const save = async (button) => {
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
    const path = join(OUTPUT_DIR, download.suggestedFilename());
    await download.saveAs(path);
    return { name: download.suggestedFilename(), bytes: await readFile(path) };
  };
  const png = await save('#export-png');
  assert.match(png.name, /^synthetic_maps_frame\d+\.png$/);
  assert.deepEqual([...png.bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  // Annotated: wider than the three maps (the two legends) and taller (the header lines).
  const maps = await page.evaluate(() =>
    ['map-measured', 'map-simulated', 'map-difference'].map((id) => {
      const c = /** @type {HTMLCanvasElement} */ (document.getElementById(id));
      return [c.width, c.height];
    }),
  );
  const [pngWidth, pngHeight] = [png.bytes.readUInt32BE(16), png.bytes.readUInt32BE(20)];
  assert.ok(pngWidth >= maps.reduce((sum, [w]) => sum + w, 0) + 2 * 16 + 2 * 110, `${pngWidth} px wide`);
  assert.ok(pngHeight >= Math.max(...maps.map(([, h]) => h)) + 3 * 18, `${pngHeight} px high`);

  const module = await page.evaluate(() => {
    const session = /** @type {any} */ (window).stancelab.viewer.session;
    return { statistics: session.session.statistics(), frames: session.frameCount, force: Array.from(session.series.measuredForceN) };
  });
  const statsFile = (await save('#export-stats-csv')).bytes.toString('utf8').split('\n');
  // A metadata header of comment lines (pandas: read_csv(..., comment='#')): trial, time, model, scales.
  const meta = statsFile.filter((line) => line.startsWith('# '));
  assert.equal(meta.length, 3);
  assert.match(meta[0], /^# stancelab [\d.]+: trial synthetic\.stlb, stance 1 \(\d+-\d+ ms\), right foot, loads from the force plate$/);
  assert.match(meta[1], /model dem, k [\d.]+ MPa\/m/);
  assert.match(meta[2], /^# pressure scale 0-\d+ kPa, difference ±\d+ kPa/);
  const stats = statsFile.filter((line) => !line.startsWith('#'));
  assert.equal(stats[0].split(',')[0], 'instant');
  // Header, one line per instant and area, then the summary.
  assert.equal(stats.indexOf(''), 1 + module.statistics.instants.length);
  const firstPeak = Number(stats[1].split(',')[3]);
  assert.equal(firstPeak, module.statistics.instants[0].measured_peak_kpa, 'unrounded numbers');

  const series = (await save('#export-series-csv')).bytes.toString('utf8').trim().split('\n').filter((line) => !line.startsWith('#'));
  assert.equal(series.length, 1 + module.frames);
  const forceColumn = series[0].split(',').indexOf('measured_force_n');
  assert.ok(forceColumn > 0);
  assert.equal(Number(series[1 + 10].split(',')[forceColumn]), module.force[10]);

  const json = JSON.parse((await save('#export-json')).bytes.toString('utf8'));
  assert.equal(typeof json, 'object');
  assert.ok(JSON.stringify(json).includes('peak_error_pct'), 'the results hold the seed 000 metrics');
  assert.deepEqual(problems, []);
  await page.close();
});
