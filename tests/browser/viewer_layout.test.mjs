// The page's layout and accessibility (headless Chromium): no serious or critical axe-core
// violation on the Compare tab and the Diagnose tab; the maps on the first screen at
// 1440 x 900; no sideways scrolling at 1024 px and at 400 px (a phone).

import assert from 'node:assert/strict';
import { join } from 'node:path';
import { test } from 'node:test';

import { OUTPUT_DIR, REPO_ROOT } from './support.mjs';
import { openViewer, useBrowser } from './viewer_helpers.mjs';

useBrowser();

/**
 * axe-core's serious and critical violations on the page as it is now.
 * @param {import('playwright-core').Page} page
 * @returns {Promise<{ id: string, impact: string, help: string, nodes: string[] }[]>}
 */
async function seriousViolations(page) {
  await page.addScriptTag({ path: join(REPO_ROOT, 'node_modules/axe-core/axe.min.js') });
  return page.evaluate(async () => {
    const axe = /** @type {any} */ (window).axe;
    const result = await axe.run(document, { resultTypes: ['violations'] });
    return result.violations
      .filter((/** @type {any} */ v) => v.impact === 'serious' || v.impact === 'critical')
      .map((/** @type {any} */ v) => ({
        id: v.id,
        impact: v.impact,
        help: v.help,
        nodes: v.nodes.slice(0, 5).map((/** @type {any} */ n) => n.target.join(' ')),
      }));
  });
}

test('no serious or critical accessibility violation (axe-core) on the Compare and Diagnose tabs', async () => {
  const { page, problems } = await openViewer();
  const compare = await seriousViolations(page);
  await page.click('#tab-diagnose');
  await page.locator('#panel-diagnose button', { hasText: 'Diagnose' }).waitFor({ timeout: 30_000 });
  const diagnose = await seriousViolations(page);
  console.log(`axe-core serious/critical violations: Compare ${compare.length}, Diagnose ${diagnose.length}`);
  assert.deepEqual(compare, []);
  assert.deepEqual(diagnose, []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the maps are on the first screen at 1440 x 900, and nothing scrolls sideways at 1024 or 400 px', async () => {
  const { page, problems } = await openViewer();
  await page.setViewportSize({ width: 1440, height: 900 });
  const maps = await page.evaluate(() => {
    const box = (/** @type {string} */ id) => document.getElementById(id)?.getBoundingClientRect();
    return { measured: box('map-measured'), difference: box('map-difference') };
  });
  await page.screenshot({ path: join(OUTPUT_DIR, 'viewer-1440x900.png') });
  assert.ok(maps.measured && maps.measured.bottom <= 900, `measured map bottom at ${maps.measured?.bottom} px`);
  assert.ok(maps.difference && maps.difference.bottom <= 900 && maps.difference.right <= 1440, JSON.stringify(maps.difference));
  for (const width of [1024, 400]) {
    await page.setViewportSize({ width, height: 900 });
    // The charts resize when their ResizeObserver runs: give it a few frames.
    await page.waitForFunction((w) => document.documentElement.scrollWidth <= w, width, { timeout: 5_000 }).catch(() => {});
    const scroll = await page.evaluate(() => document.documentElement.scrollWidth);
    await page.screenshot({ path: join(OUTPUT_DIR, `viewer-${width}.png`), fullPage: true });
    assert.ok(scroll <= width, `page ${scroll} px wide at ${width} px`);
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('printing shows the maps and tables without the file pickers, tabs and buttons', async () => {
  const { page, problems } = await openViewer();
  await page.emulateMedia({ media: 'print' });
  const shown = await page.evaluate(() => {
    const visible = (/** @type {string} */ selector) => {
      const e = document.querySelector(selector);
      return e !== null && getComputedStyle(e).display !== 'none' && e.getBoundingClientRect().height > 0;
    };
    return {
      pickers: visible('.open-row'),
      tabs: visible('#tabs'),
      exports: visible('#export'),
      maps: visible('#map-measured'),
      legend: visible('#legend-pressure'),
      table: visible('#stats-table'),
      model: visible('#model-form'),
      info: visible('#trial-info'),
    };
  });
  assert.deepEqual(shown, { pickers: false, tabs: false, exports: false, maps: true, legend: true, table: true, model: true, info: true });
  const pdf = await page.pdf({ format: 'A4' });
  assert.ok(pdf.length > 10_000, `a ${pdf.length}-byte PDF`);
  assert.deepEqual(problems, []);
  await page.close();
});
