// The drive choice of the model panel: the synthetic example (force plate and maps) re-opens
// driven by its pressure maps and back by its plate; asking the plate-less Tekscan insole for
// force-plate drive shows the module's message and keeps the trial as it was.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { assertStatisticsMatch, openViewer, shownAndModuleStatistics, useBrowser } from './viewer_helpers.mjs';

useBrowser();

/** @param {import('playwright-core').Page} page */
const sessionDrive = (page) => page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.drive);

test('the loads can come from the plate or the maps', async () => {
  const { page, problems } = await openViewer();
  assert.equal(await sessionDrive(page), 'force_plate');
  assert.match((await page.textContent('#trial-drive')) ?? '', /force plate/);

  await page.selectOption('#drive', 'pressure');
  await page.waitForFunction(() => /** @type {any} */ (window).stancelab.viewer.session.drive === 'pressure', undefined, {
    timeout: 30_000,
  });
  assert.match((await page.textContent('#trial-drive')) ?? '', /pressure/);
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  // Force and CoP errors of a pressure-driven trial say they are matched by construction.
  const notes = () => page.locator('#stats-summary dd.by-construction').count();
  assert.equal(await notes(), 4);

  await page.selectOption('#drive', 'force_plate');
  await page.waitForFunction(() => /** @type {any} */ (window).stancelab.viewer.session.drive === 'force_plate', undefined, {
    timeout: 30_000,
  });
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  assert.equal(await notes(), 0);

  // The Tekscan insole has no plate: force-plate drive is refused, the trial stays.
  await page.selectOption('#example', { index: 1 });
  await page.click('#open-example');
  await page.waitForFunction(() => document.getElementById('trial-file')?.textContent === 'FrasP01R.asf', undefined, {
    timeout: 30_000,
  });
  const before = await page.evaluate(() => JSON.stringify(/** @type {any} */ (window).stancelab.viewer.session.session.statistics()));
  await page.selectOption('#drive', 'force_plate');
  await page.waitForSelector('#load-error:not([hidden])', { timeout: 30_000 });
  assert.match((await page.textContent('#load-error')) ?? '', /no force plate/);
  assert.equal(await page.textContent('#trial-file'), 'FrasP01R.asf');
  assert.equal(await page.inputValue('#drive'), '');
  const after = await page.evaluate(() => JSON.stringify(/** @type {any} */ (window).stancelab.viewer.session.session.statistics()));
  assert.equal(after, before, 'the open trial is unchanged');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the side can be set when the trial does not say it, and the notes say what the footprint read', async () => {
  const { page, problems } = await openViewer();
  await page.selectOption('#example', { index: 1 });
  await page.click('#open-example');
  await page.waitForFunction(() => document.getElementById('trial-file')?.textContent === 'FrasP01R.asf', undefined, {
    timeout: 30_000,
  });
  // The insole does not name the foot; its footprint reads right.
  assert.equal(await page.textContent('#trial-side'), 'right');
  assert.match((await page.textContent('#notes')) ?? '', /the trial does not say which foot/);
  await page.selectOption('#side', 'left');
  await page.waitForFunction(() => document.getElementById('trial-side')?.textContent === 'left', undefined, { timeout: 30_000 });
  assert.match((await page.textContent('#notes')) ?? '', /the left foot, as set; the footprint's cues: .*\(they disagree\)/);
  assert.equal(await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.side), 'left');
  // Back to automatic: read from the footprint again.
  await page.selectOption('#side', '');
  await page.waitForFunction(() => document.getElementById('trial-side')?.textContent === 'right', undefined, { timeout: 30_000 });
  assert.equal(await page.inputValue('#side'), '');
  assert.deepEqual(problems, []);
  await page.close();
});
