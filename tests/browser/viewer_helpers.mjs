// Shared by the viewer's browser tests: one headless Chromium per test file, the page opened
// with its default example, and the check that the statistics shown are the module's.

import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, before } from 'node:test';

import { collectProblems, openBrowser, OUTPUT_DIR } from './support.mjs';

/** @type {Awaited<ReturnType<typeof openBrowser>>} */
let browser;

/** Registers the file's before/after hooks that start and stop the browser. */
export function useBrowser() {
  before(async () => {
    browser = await openBrowser();
  });
  after(async () => {
    await browser?.close();
  });
}

/**
 * A page with the viewer ready (the default example open).
 * @returns {Promise<{ page: import('playwright-core').Page, problems: string[] }>}
 */
export async function openViewer() {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: 1300, height: 1000 });
  const problems = collectProblems(page);
  /** @type {string | undefined} */
  let wasmContentType;
  page.on('response', (response) => {
    if (response.url().endsWith('.wasm')) wasmContentType = response.headers()['content-type'];
  });
  await page.goto(new URL('web/', browser.baseUrl).href);
  try {
    await page.waitForSelector('body[data-state="ready"], body[data-state="error"]', { timeout: 60_000 });
  } finally {
    await page.screenshot({ path: join(OUTPUT_DIR, 'viewer.png'), fullPage: true });
  }
  assert.equal(
    await page.getAttribute('body', 'data-state'),
    'ready',
    `${await page.textContent('#status')}; ${await page.textContent('#load-error')}; ${problems.join('; ')}`,
  );
  assert.equal(wasmContentType, 'application/wasm', 'streaming compilation needs application/wasm');
  return { page, problems };
}

/**
 * The table as shown and the module's statistics, read in the page.
 * @param {import('playwright-core').Page} page
 */
export function shownAndModuleStatistics(page) {
  return page.evaluate(() => {
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const rows = [...document.querySelectorAll('#stats-table tbody tr')].map((row) => ({
      instant: /** @type {HTMLElement} */ (row).dataset.instant,
      area: /** @type {HTMLElement} */ (row).dataset.area,
      stanceFrame: /** @type {HTMLTableRowElement} */ (row).cells[2]?.textContent,
      cells: [.../** @type {NodeListOf<HTMLElement>} */ (row.querySelectorAll('td[data-key]'))].map((td) => ({
        key: td.dataset.key ?? '',
        text: td.textContent,
      })),
    }));
    const summary = [.../** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll('#stats-summary dd'))].map(
      (dd) => ({ key: dd.dataset.key ?? '', text: dd.textContent }),
    );
    return { rows, summary, module: viewer.session.session.statistics(), first: viewer.session.first };
  });
}

/**
 * Every shown number equals the module's, rounded as shown; every module entry is shown.
 * @param {Awaited<ReturnType<typeof shownAndModuleStatistics>>} stats
 */
export function assertStatisticsMatch(stats) {
  const { rows, summary, module, first } = stats;
  assert.equal(rows.length, module.instants.length, 'one table row per instant and area');
  assert.ok(rows.length >= 4, 'at least the four instants');
  const decimals = (/** @type {string} */ text) => (text.includes('.') ? text.split('.')[1].length : 0);
  rows.forEach((row, i) => {
    const entry = module.instants[i];
    assert.equal(row.instant, entry.instant);
    assert.equal(row.stanceFrame, String(entry.frame - first), 'frames numbered as the timeline numbers them');
    for (const { key, text } of row.cells) {
      const value = entry[key];
      if (typeof value === 'number' && Number.isFinite(value)) {
        assert.equal(text, value.toFixed(decimals(text ?? '')), `${entry.instant} ${row.area} ${key}`);
      } else {
        assert.equal(text, '–', `${entry.instant} ${row.area} ${key}: no value`);
      }
    }
  });
  for (const { key, text } of summary) {
    const value = key.split('.').reduce((/** @type {any} */ node, k) => node?.[k], module);
    if (typeof value === 'number') assert.equal(text, value.toFixed(decimals(text ?? '')), key);
  }
  assert.ok(summary.length >= 4);
}
