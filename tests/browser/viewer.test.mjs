// The viewer in headless Chromium (web/index.html over the wasm package): it opens the shipped
// synthetic example on load, shows the module's statistics, scrubs to each instant, plays, and
// steps with the arrow keys, with no console error or failed request; and its view tabs.

import assert from 'node:assert/strict';
import { join } from 'node:path';
import { test } from 'node:test';

import { OUTPUT_DIR } from './support.mjs';
import { assertStatisticsMatch, openViewer, shownAndModuleStatistics, useBrowser } from './viewer_helpers.mjs';

useBrowser();

test('the viewer opens the synthetic example, scrubs to each instant and shows the module statistics', async () => {
  const { page, problems } = await openViewer();
  assert.equal(await page.textContent('#trial-file'), 'synthetic.stlb');
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  // The pressure legend runs from viridis(0) at the bottom to viridis(1) at the top.
  const [top, bottom] = await page.evaluate(() => {
    const canvas = /** @type {HTMLCanvasElement} */ (document.getElementById('legend-pressure'));
    const context = canvas.getContext('2d');
    if (context === null) throw new Error('no 2D context');
    const column = context.getImageData(Math.floor(canvas.width / 2), 0, 1, canvas.height).data;
    return [[...column.slice(0, 4)], [...column.slice(-4)]];
  });
  assert.deepEqual(top, [0xfd, 0xe7, 0x25, 255]);
  assert.deepEqual(bottom, [0x44, 0x01, 0x54, 255]);

  const instants = await page.evaluate(() => {
    const session = /** @type {any} */ (window).stancelab.viewer.session;
    return { instants: session.session.instants(), first: session.first };
  });
  assert.deepEqual(
    instants.instants.map((/** @type {{ name: string }} */ i) => i.name),
    ['IC', 'LR', 'MS', 'PO'],
  );
  // The buttons say how each instant was found: the synthetic trial has its plate and the
  // regions' forces (seed 000), and its markers.
  const titles = await page.$$eval('#instants button', (buttons) => buttons.map((b) => /** @type {HTMLElement} */ (b).title));
  assert.match(titles[1], /^loading response \(peak of the hindfoot force\): frame \d+$/);
  assert.match(titles[2], /^midstance \(the foot markers at their lowest\): frame \d+$/);
  assert.match(titles[3], /^push-off \(peak of the forefoot force\): frame \d+$/);
  for (const instant of instants.instants) {
    await page.click(`#instants button[data-instant="${instant.name}"]`);
    const shown = await page.evaluate(() => ({
      frame: /** @type {any} */ (window).stancelab.viewer.frame,
      slider: Number(/** @type {HTMLInputElement} */ (document.getElementById('frame')).value),
      timeMs: Number(document.getElementById('time-ms')?.textContent),
      percent: Number(document.getElementById('time-percent')?.textContent),
    }));
    const stanceFrame = instant.frame - instants.first;
    assert.equal(shown.frame, stanceFrame, instant.name);
    assert.equal(shown.slider, stanceFrame, instant.name);
    const expected = await page.evaluate((k) => {
      const session = /** @type {any} */ (window).stancelab.viewer.session;
      const t = session.timesS;
      return { ms: (t[k] - t[0]) * 1e3, percent: (100 * (t[k] - t[0])) / (t[t.length - 1] - t[0]) };
    }, stanceFrame);
    // Shown rounded to 1 ms and 0.1 %.
    assert.ok(Math.abs(shown.timeMs - expected.ms) <= 0.5, `${instant.name}: ${shown.timeMs} ms`);
    assert.ok(Math.abs(shown.percent - expected.percent) <= 0.05 + 1e-9, `${instant.name}: ${shown.percent} %`);
    await page.screenshot({ path: join(OUTPUT_DIR, `viewer-${instant.name}.png`) });
  }

  // Play advances the frames by itself until paused. From the first frame at 0.1x the stance
  // plays for several seconds, so the pause below cannot race the end of the stance (which
  // pauses by itself).
  await page.selectOption('#speed', '0.1');
  await page.locator('#frame').fill('0');
  assert.equal(await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame), 0);
  const playFrom = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame);
  await page.click('#play');
  assert.equal(await page.getAttribute('#play', 'aria-pressed'), 'true');
  await page.waitForFunction(
    (from) => /** @type {any} */ (window).stancelab.viewer.frame !== from,
    playFrom,
    { timeout: 10_000 },
  );
  await page.click('#play');
  assert.equal(await page.getAttribute('#play', 'aria-pressed'), 'false');

  // Arrow keys step one frame; the statistics do not depend on the frame.
  const before = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame);
  await page.focus('#frame');
  await page.keyboard.press('ArrowLeft');
  assert.equal(await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame), before - 1);
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  assert.equal(await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame), before + 1);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the view tabs switch panels by click and arrow keys, and mount their module once', async () => {
  const { page } = await openViewer();
  // Console output is not checked here: a tab whose module is not in this build (web/ankle.js,
  // web/diagnose.js come from other work) is a 404 and a note in its panel, by design.
  await page.click('#tab-diagnose');
  assert.equal(await page.getAttribute('#tab-diagnose', 'aria-selected'), 'true');
  assert.equal(await page.getAttribute('#panel-compare', 'hidden'), '');
  assert.equal(await page.getAttribute('#panel-diagnose', 'hidden'), null);
  await page.waitForFunction(() => (document.getElementById('panel-diagnose')?.childNodes.length ?? 0) > 0);
  const frame = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame);
  await page.focus('#tab-diagnose');
  await page.keyboard.press('ArrowRight'); // wraps round to Compare
  assert.equal(await page.getAttribute('#tab-compare', 'aria-selected'), 'true');
  assert.equal(await page.getAttribute('#panel-compare', 'hidden'), null);
  assert.equal(await page.getAttribute('#panel-diagnose', 'hidden'), '');
  // Arrows on a tab belong to the tabs: focus moved, the frame did not.
  assert.equal(await page.evaluate(() => document.activeElement?.id), 'tab-compare');
  assert.equal(await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame), frame);
  await page.close();
});
