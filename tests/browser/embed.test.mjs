// examples/embed/ in headless Chromium: a page of another tool that embeds the module. It
// reads a trial the user picks, shows the same seed 000 numbers as the module gives in Node
// for the same bytes (the same wasm on another host: identical), re-runs on a model change,
// and shows a bad file's message while keeping the open trial.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, test } from 'node:test';

import { pathToFileURL } from 'node:url';

import { collectProblems, openBrowser, OUTPUT_DIR, REPO_ROOT, SERVE_ROOT } from './support.mjs';

/** @type {Awaited<ReturnType<typeof openBrowser>>} */
let browser;
before(async () => {
  browser = await openBrowser();
});
after(async () => {
  await browser?.close();
});

/** The CLI (found and built as tests/node/support.mjs does) writes a synthetic trial. */
function synthTrial() {
  const targetDir = process.env.CARGO_TARGET_DIR ?? join(REPO_ROOT, 'target');
  const cli = join(targetDir, 'debug', 'stancelab');
  if (!existsSync(cli)) execFileSync('cargo', ['build', '--quiet', '-p', 'stancelab-cli'], { cwd: REPO_ROOT, stdio: 'inherit' });
  const dir = mkdtempSync(join(tmpdir(), 'stancelab-embed-'));
  const path = join(dir, 'embedded.stlb');
  execFileSync(cli, ['synth', '--seed', '41', '--out', path, '--truth', join(dir, 'truth.json')]);
  return path;
}

/**
 * The module in Node, loaded from the same pkg/ the page serves.
 * @param {Uint8Array} bytes
 * @param {object} model
 */
async function nodeStatistics(bytes, model) {
  const pkg = join(SERVE_ROOT, 'pkg');
  const wasm = await import(pathToFileURL(join(pkg, 'stancelab_wasm.js')).href);
  wasm.initSync({ module: readFileSync(join(pkg, 'stancelab_wasm_bg.wasm')) });
  const trial = wasm.Trial.fromBytes(bytes, 'embedded.stlb');
  const session = new wasm.Session(trial, { model });
  trial.free();
  const out = { statistics: session.statistics(), maxKpa: session.maxKpa() };
  session.free();
  return out;
}

test('the embedding page shows the module\'s numbers, re-runs, and reports a bad file', async () => {
  const path = synthTrial();
  const page = await browser.context.newPage();
  const problems = collectProblems(page);
  await page.goto(new URL('examples/embed/', browser.baseUrl).href);
  await page.waitForSelector('body[data-state="idle"]', { timeout: 60_000 });
  await page.setInputFiles('#file', path);
  await page.waitForSelector('body[data-state="ready"]', { timeout: 60_000 });
  await page.screenshot({ path: join(OUTPUT_DIR, 'embed.png'), fullPage: true });

  const linear = (/** @type {number} */ k) => ({ law: { kind: 'linear', stiffness_pa_per_m: k, dissipation_s_per_m: 0 } });
  const bytes = readFileSync(path);
  for (const k of [2e7, 5e7]) {
    if (k !== 2e7) {
      await page.fill('#stiffness', String(k));
      await page.dispatchEvent('#stiffness', 'change');
      await page.waitForFunction((kk) => /** @type {any} */ (window).embedded?.model.law.stiffness_pa_per_m === kk, k);
    }
    const shown = await page.evaluate(() => /** @type {any} */ (window).embedded);
    const node = await nodeStatistics(bytes, linear(k));
    // The same wasm on the same bytes: the same numbers, bit for bit.
    assert.deepEqual(shown.statistics, node.statistics, `k = ${k}`);
    assert.equal(shown.maxKpa, node.maxKpa);
    const rows = await page.$$eval('#stats tbody tr', (trs) => trs.map((tr) => [...tr.querySelectorAll('td')].map((td) => td.textContent)));
    const foot = node.statistics.instants.filter((/** @type {any} */ r) => r.area_name === 'foot');
    assert.deepEqual(rows.map((r) => r[0]), ['IC', 'LR', 'MS', 'PO']);
    rows.forEach((row, i) => assert.equal(row[2], foot[i].simulated_peak_kpa.toFixed(1), `simulated peak ${row[0]}`));
  }
  const canvas = await page.$eval('#map', (c) => [/** @type {HTMLCanvasElement} */ (c).width, /** @type {HTMLCanvasElement} */ (c).height]);
  assert.ok(canvas[0] > 10 && canvas[1] > 10, `map ${canvas}`);

  await page.setInputFiles('#file', { name: 'broken.stlb', mimeType: 'application/octet-stream', buffer: bytes.subarray(0, 100) });
  await page.waitForSelector('body[data-state="error"]');
  assert.match(await page.textContent('#error') ?? '', /broken\.stlb|bundle/);
  const still = await page.evaluate(() => /** @type {any} */ (window).embedded.model.law.stiffness_pa_per_m);
  assert.equal(still, 5e7, 'the open trial stays open');
  assert.deepEqual(problems, []);
  await page.close();
});
