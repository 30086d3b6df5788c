// Model edits never block the page (headless Chromium): a stiffness typed digit by digit is
// simulated in a worker, each newer value cancelling the stale one, the busy state shown; the
// page's longest task stays short and the model and statistics shown at the end are the
// typed ones. A new trial starts from the default model unless "keep this model" is ticked.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { assertStatisticsMatch, openViewer, shownAndModuleStatistics, useBrowser } from './viewer_helpers.mjs';

useBrowser();

/** The longest task the page may run while a stiffness is typed, ms. */
const LONGEST_TASK_MS = 100;

test('typing a stiffness digit by digit never blocks the page; the typed model ends up shown', async () => {
  const { page, problems } = await openViewer();
  await page.evaluate(() => {
    const w = /** @type {any} */ (window);
    w.longTasksMs = [];
    new PerformanceObserver((list) => {
      for (const entry of list.getEntries()) w.longTasksMs.push(entry.duration);
    }).observe({ type: 'longtask' });
  });
  const stiffness = '#model-law-stiffness_pa_per_m';
  await page.click(stiffness, { clickCount: 3 });
  await page.keyboard.press('Backspace');
  let sawBusy = false;
  // Three keys a second: each pause is longer than the panel's wait, so every prefix
  // (4, 40, 400, ...) starts a simulation that the next key makes stale.
  for (const key of '40000000') {
    await page.keyboard.type(key);
    await page.waitForTimeout(333);
    sawBusy ||= (await page.getAttribute('#model-form', 'aria-busy')) === 'true';
  }
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /^Simulated and compared in \d+ ms\.$/.test(document.getElementById('model-status')?.textContent ?? ''), undefined, { timeout: 120_000 });
  const result = await page.evaluate(() => {
    const w = /** @type {any} */ (window);
    return {
      k: w.stancelab.viewer.session.session.model().law.stiffness_pa_per_m,
      workers: w.stancelab.viewer.session.simulator.started,
      longest: Math.max(0, ...w.longTasksMs),
      busy: document.getElementById('model-form')?.getAttribute('aria-busy'),
      last: w.stancelab.viewer.lastApplyMs,
    };
  });
  const last = result.last;
  console.log(
    `typing a stiffness: longest page task ${result.longest.toFixed(0)} ms, ${result.workers} simulation workers started; ` +
      `last change: worker ${last.workerMs.toFixed(0)} ms, compare here ${last.adoptMs.toFixed(0)} ms, redraw ${last.redraw.toFixed(0)} ms`,
  );
  assert.equal(result.k, 4e7);
  assert.ok(sawBusy, 'the panel showed it was busy while typing');
  assert.equal(result.busy, 'false');
  assert.ok(result.workers > 1, 'stale simulations were cut short');
  assert.ok(result.longest <= LONGEST_TASK_MS, `a task of ${result.longest} ms blocked the page`);
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  assert.deepEqual(problems, []);
  await page.close();
});

test('a new trial starts from the default model, or keeps the current one when asked', async () => {
  const { page, problems } = await openViewer();
  const stiffness = '#model-law-stiffness_pa_per_m';
  const k = Number(await page.inputValue(stiffness));
  const changeAndSettle = async (/** @type {number} */ value) => {
    await page.fill(stiffness, String(value));
    await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.modelPanel.settled);
  };
  const reopen = () =>
    page.evaluate(async () => {
      const w = /** @type {any} */ (window);
      const session = w.stancelab.viewer.session;
      await w.stancelab.viewer.open(session.bytes, 'another.stlb', {});
      return w.stancelab.viewer.session.session.model().law.stiffness_pa_per_m;
    });
  await changeAndSettle(3 * k);
  assert.equal(await reopen(), k, 'the default model, not the previous trial’s');
  assert.equal(Number(await page.inputValue(stiffness)), k);
  await changeAndSettle(2 * k);
  await page.check('#keep-model');
  assert.equal(await reopen(), 2 * k, 'kept when asked');
  assert.deepEqual(problems, []);
  await page.close();
});

test('Undo goes back through the models applied, Default model resets', async () => {
  const { page, problems } = await openViewer();
  const stiffness = '#model-law-stiffness_pa_per_m';
  const k = Number(await page.inputValue(stiffness));
  const settle = () => page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.modelPanel.settled);
  const pageK = () => page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.session.model().law.stiffness_pa_per_m);
  assert.equal(await page.isDisabled('#model-undo'), true, 'nothing to undo on a fresh trial');
  await page.fill(stiffness, String(3 * k));
  await settle();
  await page.fill(stiffness, String(2 * k));
  await settle();
  assert.equal(await pageK(), 2 * k);
  await page.click('#model-undo');
  await settle();
  assert.equal(await pageK(), 3 * k);
  assert.equal(Number(await page.inputValue(stiffness)), 3 * k, 'the panel shows the model undone to');
  await page.click('#model-default');
  await settle();
  assert.equal(await pageK(), k);
  await page.click('#model-undo');
  await settle();
  assert.equal(await pageK(), 3 * k, 'the reset can be undone');
  await page.click('#model-undo');
  await settle();
  assert.equal(await pageK(), k);
  assert.equal(await page.isDisabled('#model-undo'), true, 'back at the trial’s first model');
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  assert.deepEqual(problems, []);
  await page.close();
});
