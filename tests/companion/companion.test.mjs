// The Python companion (companion/, viser) in headless Chromium: `stancelab export` writes three
// results documents of the example trial (dem with the ankle view, neptune, and dem with a
// personal plantar relief), the companion serves them on a free local port, and the page must
// show the scene nodes and the GUI the companion built, with no request leaving the machine.
// Screenshots: test-output/companion.png, test-output/companion-relief.png.
//
// Needs the companion's Python (scripts/setup.sh --companion makes the venv; or set
// STANCELAB_COMPANION_PYTHON) and the CLI binary (STANCELAB, default target/debug/stancelab).

import assert from 'node:assert/strict';
import { execFileSync, spawn } from 'node:child_process';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:net';
import { homedir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { chromium } from 'playwright-core';

const REPO_ROOT = fileURLToPath(new URL('../../', import.meta.url));
const OUTPUT_DIR = join(REPO_ROOT, 'test-output', 'companion');
const CHROMIUM = process.env.STANCELAB_CHROMIUM ?? '/usr/bin/chromium';
const PYTHON =
  process.env.STANCELAB_COMPANION_PYTHON ?? join(homedir(), '.cache/stancelab/companion-venv/bin/python');
const STANCELAB =
  process.env.STANCELAB ?? join(process.env.CARGO_TARGET_DIR ?? join(REPO_ROOT, 'target'), 'debug/stancelab');
const TRIAL = join(REPO_ROOT, 'examples/synthetic.stlb');
/** The flags of tests/browser/support.mjs: a quiet headless run that touches no network service. */
const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--no-first-run',
  '--disable-quic',
  '--disable-sync',
];
/** Scene nodes companion/stancelab_companion/scene.py adds (SCENE_NODES there). */
const SCENE_NODES = [
  '/sole/foot',
  '/sole/toes',
  '/ground/grid',
  '/ground/map',
  '/grf/simulated',
  '/grf/measured',
  '/cop/simulated_path',
  '/cop/measured_path',
  '/ankle/talus', // the dem document carries the ankle section
];

/** The relief document's extra nodes: the generic sole's wireframe (scene.py). */
const RELIEF_NODES = ['/sole/generic/foot', '/sole/generic/toes'];

/**
 * A model with a personal relief over a 0.27 x 0.12 m plan around the example's foot: the
 * midfoot raised 4 mm, the metatarsal heads lowered 1.5 mm, in bands across the sole.
 * @param {string} path where to write it
 */
function writeReliefModel(path) {
  const [cols, rows, pitch] = [56, 25, 0.005];
  const heights = [];
  for (let r = 0; r < rows; r += 1) {
    for (let c = 0; c < cols; c += 1) {
      const x = (c * pitch) / 0.26;
      heights.push(0.004 * Math.exp(-(((x - 0.45) / 0.08) ** 2)) - 0.0015 * Math.exp(-(((x - 0.72) / 0.05) ** 2)));
    }
  }
  writeFileSync(path, JSON.stringify({ relief: { origin_m: [0, -0.06], pitch_m: pitch, cols, rows, heights_m: heights } }));
}

/** @returns {Promise<number>} a port free on 127.0.0.1 right now */
function freePort() {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const address = server.address();
      const port = typeof address === 'object' && address ? address.port : 0;
      server.close(() => resolve(port));
    });
  });
}

/**
 * Runs `stancelab export` on the example trial.
 * @param {string} out
 * @param {string[]} modelArgs
 */
function exportResults(out, modelArgs) {
  const summary = JSON.parse(
    execFileSync(STANCELAB, ['export', TRIAL, '--out', out, ...modelArgs], { encoding: 'utf8' }),
  );
  assert.equal(summary.format, 'stancelab-results');
  assert.equal(summary.version, 1);
  return summary;
}

/**
 * Starts the companion; resolves with its URL once it printed it.
 * @param {string[]} files
 * @param {number} port
 */
function startCompanion(files, port) {
  const child = spawn(PYTHON, ['-m', 'stancelab_companion', ...files, '--port', String(port)], {
    cwd: join(REPO_ROOT, 'companion'),
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let stdout = '';
  let stderr = '';
  child.stderr.on('data', (chunk) => (stderr += chunk));
  /** @type {Promise<string>} */
  const url = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no URL after 60 s; stderr: ${stderr}`)), 60_000);
    child.stdout.on('data', (chunk) => {
      stdout += chunk;
      const match = stdout.match(/^(http:\/\/127\.0\.0\.1:\d+)$/m);
      if (match) {
        clearTimeout(timer);
        resolve(match[1]);
      }
    });
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`the companion exited (${code}) before printing its URL: ${stderr}`));
    });
  });
  return { child, url, stderr: () => stderr };
}

test('the companion shows the sole, the maps, the forces and its GUI in headless Chromium', async (t) => {
  for (const [what, path] of [
    ['Chromium (scripts/setup.sh --browser)', CHROMIUM],
    ['the companion venv (scripts/setup.sh --companion)', PYTHON],
    ['the stancelab CLI (cargo build -p stancelab-cli)', STANCELAB],
  ]) {
    assert.ok(existsSync(path), `${path} is missing: install ${what}`);
  }
  mkdirSync(OUTPUT_DIR, { recursive: true });
  const dem = join(OUTPUT_DIR, 'example.dem.results.json');
  const neptune = join(OUTPUT_DIR, 'example.neptune.results.json');
  const summary = exportResults(dem, ['--law', 'dem', '--ankle']);
  assert.equal(summary.ankle, true);
  exportResults(neptune, ['--law', 'neptune']);
  const reliefModel = join(OUTPUT_DIR, 'relief.model.json');
  writeReliefModel(reliefModel);
  const personal = join(OUTPUT_DIR, 'example.relief.results.json');
  assert.equal(exportResults(personal, ['--model', reliefModel]).relief, true);

  const port = await freePort();
  const started = performance.now();
  const companion = startCompanion([dem, neptune, personal], port);
  t.after(() => {
    if (companion.child.exitCode === null) companion.child.kill('SIGKILL');
  });
  const url = await companion.url;
  const startupMs = performance.now() - started;
  t.diagnostic(`companion start-up (3 documents, the first ${summary.bytes} bytes): ${startupMs.toFixed(0)} ms`);
  assert.match(url, new RegExp(`^http://127\\.0\\.0\\.1:\\d+$`));

  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  t.after(() => browser.close());
  const page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
  /** @type {string[]} */
  const problems = [];
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console.error: ${m.text()}`);
  });
  page.on('request', (request) => {
    const u = new URL(request.url());
    const local = u.hostname === '127.0.0.1' || u.hostname === 'localhost';
    if (!local && !['data:', 'blob:'].includes(u.protocol)) problems.push(`offsite request: ${request.url()}`);
  });
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));

  const loadStarted = performance.now();
  await page.goto(url);
  // The client's own scene tree (viser exposes it for end-to-end tests): every node the
  // companion added arrived over the websocket.
  await page.waitForFunction(
    (names) => {
      const tree = /** @type {any} */ (window).__viserSceneTree?.getState();
      return tree !== undefined && names.every((name) => name in tree);
    },
    SCENE_NODES,
    { timeout: 60_000 },
  );
  t.diagnostic(`page load to full scene: ${(performance.now() - loadStarted).toFixed(0)} ms`);

  // The GUI: results selector (two documents), stance-time slider, play button, map toggle.
  for (const label of ['Results (law / model)', 'Stance time (s)', 'Map']) {
    await page.getByText(label, { exact: true }).first().waitFor({ timeout: 30_000 });
  }
  for (const name of ['Play', 'simulated', 'measured', 'difference']) {
    await page.getByRole('button', { name, exact: true }).waitFor({ timeout: 30_000 });
  }
  // The instants mark the slider.
  for (const instant of ['IC', 'MS', 'PO']) {
    await page.getByText(instant, { exact: true }).first().waitFor({ timeout: 10_000 });
  }

  // The renderer drew at least the sole's triangles (2711 in the example, drawn from both sides).
  const drawn = await page.waitForFunction(
    (min) => {
      const info = /** @type {any} */ (window).__viserTestpoints?.rendererInfo;
      return info && info.render.triangles >= min ? info.render.triangles : false;
    },
    summary.triangles,
    { timeout: 30_000 },
  );
  t.diagnostic(`triangles drawn in one frame: ${await drawn.jsonValue()}`);

  // Playing moves the stance time shown in the info panel.
  const info = page.locator('p', { hasText: /t = [0-9.]+ s ·/ }).first();
  const stanceTime = async () => Number((/t = ([0-9.]+) s/.exec((await info.textContent()) ?? '') ?? [])[1]);
  const before = await stanceTime();
  assert.ok(Number.isFinite(before), 'the info panel shows the stance time');
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  const deadline = Date.now() + 15_000;
  while ((await stanceTime()) === before && Date.now() < deadline) await page.waitForTimeout(200);
  assert.notEqual(await stanceTime(), before, 'Play advances the stance time');
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  // The selector switches to the neptune document (no ankle section: the talus goes).
  await page.getByRole('combobox').first().click();
  await page.getByRole('option', { name: /^neptune · / }).click();
  await page.locator('p', { hasText: /^neptune · / }).first().waitFor({ timeout: 30_000 });
  await page.waitForFunction(() => !('/ankle/talus' in /** @type {any} */ (window).__viserSceneTree.getState()), null, {
    timeout: 30_000,
  });
  await page.getByRole('combobox').first().click();
  await page.getByRole('option', { name: /^dem · / }).click();
  await page.locator('p', { hasText: /^dem · / }).first().waitFor({ timeout: 30_000 });
  await page.getByRole('button', { name: 'difference', exact: true }).click();
  await page.getByRole('button', { name: 'measured', exact: true }).click();
  await page.waitForTimeout(1000);
  await page.screenshot({ path: join(REPO_ROOT, 'test-output', 'companion.png') });
  /** @param {string[]} names @param {boolean} present */
  const nodes = (names, present) =>
    page.waitForFunction(
      ({ names, present }) => {
        const tree = /** @type {any} */ (window).__viserSceneTree.getState();
        return names.every((name) => name in tree === present);
      },
      { names, present },
      { timeout: 30_000 },
    );
  await nodes(RELIEF_NODES, false);

  // The relief document: the personalised sole, its relief as vertex colours on demand, and
  // the generic sole's wireframe; another document removes them again.
  await page.getByRole('combobox').first().click();
  await page.getByRole('option', { name: /^dem \+ relief · / }).click();
  const reliefInfo = page.locator('p', { hasText: /^dem · [^\n]*\nsole: personalised, relief -1\.5 to \+4\.0 mm over \d+ nodes/ }).first();
  await reliefInfo.waitFor({ timeout: 30_000 });
  await nodes(RELIEF_NODES, true);
  await page.getByRole('button', { name: 'relief', exact: true }).click();
  await page.locator('p', { hasText: /sole colour: relief, -5 \(lowered, brown\) to \+5 mm \(raised, blue-green\)/ }).first().waitFor({ timeout: 30_000 });
  await page.getByText('Show generic sole', { exact: true }).click();
  await page.waitForTimeout(1000);
  await page.screenshot({ path: join(REPO_ROOT, 'test-output', 'companion-relief.png') });
  await page.getByRole('combobox').first().click();
  await page.getByRole('option', { name: /^neptune · / }).click();
  await page.locator('p', { hasText: /^neptune · [^\n]*\nsole: generic \(parametric\)/ }).first().waitFor({ timeout: 30_000 });
  await nodes(RELIEF_NODES, false);

  assert.deepEqual(problems, [], problems.join('\n'));
  const exited = new Promise((resolve) => companion.child.once('exit', (code) => resolve(code)));
  companion.child.kill('SIGINT');
  assert.equal(await exited, 0, `the companion stops cleanly on SIGINT: ${companion.stderr()}`);
});
