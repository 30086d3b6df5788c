// Viewer benchmark in headless Chromium (the browser tests' flags): what a user waits for.
//
//   node bench/viewer.mjs [--steps N] [--repeat N]
//   (STANCELAB_SERVE_ROOT serves another tree with web/, examples/, pkg/; CARGO_TARGET_DIR as for cargo)
//
// Prints, in one run:
// - scrubbing: main-thread time to redraw the three maps and the chart cursors per frame step
//   (goal: under half a 60 Hz frame, 8 ms), median and 95th percentile over the stance, and
//   the same including the canvas rasterisation (a 1-pixel readback forces it);
// - a parameter change: re-simulate, re-compare and redraw a 150-frame stance (goal < 100 ms);
// - the solver in the browser against native: the pose-driven linear law of bench/contact.mjs
//   (closed foot segment, 150 solved walking poses), wasm in Chromium / native CLI and wasm in
//   Node / native (goal: browser within 1.5 x native);
// - the wasm file's size and gzip size.
// Nothing here asserts a time.

import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { performance } from 'node:perf_hooks';
import { gzipSync } from 'node:zlib';

import { openBrowser, SERVE_ROOT } from '../tests/browser/support.mjs';

const root = new URL('..', import.meta.url).pathname;
/** @param {string} flag @param {number} fallback */
const option = (flag, fallback) => {
  const i = process.argv.indexOf(flag);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const steps = option('--steps', 300);
const repeat = option('--repeat', 20);

/** @param {string} cmd @param {string[]} args */
function run(cmd, args) {
  return execFileSync(cmd, args, { cwd: root, encoding: 'utf8', maxBuffer: 1 << 28 });
}

/** @param {number[]} values @param {number} q */
function quantile(values, q) {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
}

process.stderr.write('building the release CLI...\n');
run('cargo', ['build', '--release', '--quiet', '-p', 'stancelab-cli']);
const bin = join(process.env.CARGO_TARGET_DIR ?? join(root, 'target'), 'release/stancelab');
// Inputs go where the page can fetch them (test-output/ is git-ignored).
const dir = join(SERVE_ROOT, 'test-output', 'bench');
mkdirSync(dir, { recursive: true });
/** @param {string} path */
const served = (path) => `/${path.slice(SERVE_ROOT.replace(/\/?$/, '/').length)}`;

// A synthetic trial whose stance has about 150 frames: the example's truth model with the
// sensor rate raised from 100 Hz.
const truth = JSON.parse(readFileSync(join(root, 'examples/synthetic_truth.json'), 'utf8'));
// Stance detection drops the first and last few unloaded frames: 161 recorded give about 150.
truth.model.sensor.rate_hz = 161 / truth.model.walking.duration_s;
writeFileSync(join(dir, 'model.json'), JSON.stringify(truth.model));
const trial = join(dir, 'bench150.stlb');
run(bin, ['synth', '--model', join(dir, 'model.json'), '--seed', '1', '--out', trial, '--truth', join(dir, 'truth.json')]);

// The solver benchmark's inputs (as bench/contact.mjs).
const mesh = join(dir, 'foot_closed.obj');
const poses = join(dir, 'walking_poses.csv');
run(bin, ['sole', '--closed', '--foot-only', '--out', mesh]);
run(bin, ['stance', '--write-poses', poses]);
const k = 4e7;
const native = JSON.parse(
  run(bin, ['bench', 'contact', '--mesh', mesh, '--poses', poses, '--stiffness', String(k), '--repeat', '50']),
);

// wasm in Node, for the browser/Node comparison.
const pkg = join(SERVE_ROOT, 'pkg');
const wasmBytes = readFileSync(join(pkg, 'stancelab_wasm_bg.wasm'));
const nodeWasm = await import(join(pkg, 'stancelab_wasm.js'));
nodeWasm.initSync({ module: wasmBytes });
const nodeContact = new nodeWasm.RigidContact(readFileSync(mesh), 'foot_closed.obj', readFileSync(poses), k, 0);
nodeContact.simulate();
const nodeTimes = [];
for (let i = 0; i < 50; i += 1) {
  const start = performance.now();
  nodeContact.simulate();
  nodeTimes.push(performance.now() - start);
}
const elementFrames = nodeContact.elements * nodeContact.frameCount;
const nodeNs = (Math.min(...nodeTimes) * 1e6) / elementFrames;
nodeContact.free();

const browser = await openBrowser();
try {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: 1300, height: 1000 });
  await page.goto(new URL('web/', browser.baseUrl).href);
  await page.waitForSelector('body[data-state="ready"]', { timeout: 120_000 });

  // Open the 150-frame trial in the page.
  const opened = await page.evaluate(async (url) => {
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const bytes = new Uint8Array(await (await fetch(url)).arrayBuffer());
    await viewer.open(bytes, 'bench150.stlb', {});
    return { frames: viewer.session.frameCount, rows: viewer.session.rows, cols: viewer.session.cols };
  }, served(trial));

  const scrub = await page.evaluate((n) => {
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const frames = viewer.session.frameCount;
    const sync = [];
    const rasterised = [];
    const probe = viewer.maps.canvases.difference.getContext('2d');
    // performance.now() is coarsened to 0.1 ms here: the mean over a run of steps resolves more.
    const runStart = performance.now();
    for (let i = 0; i < n; i += 1) viewer.timeline.seek(i % frames);
    const meanSync = (performance.now() - runStart) / n;
    for (let i = 0; i < n; i += 1) {
      const start = performance.now();
      viewer.timeline.seek(i % frames);
      sync.push(performance.now() - start);
      probe.getImageData(0, 0, 1, 1); // waits for the canvas work to finish
      rasterised.push(performance.now() - start);
    }
    return { sync, rasterised, meanSync };
  }, steps);

  const resim = await page.evaluate(async (times) => {
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const model = viewer.session.model;
    const k0 = model.law.stiffness_pa_per_m;
    const total = [];
    const simulate = [];
    const redraw = [];
    for (let i = 0; i < times; i += 1) {
      const next = structuredClone(model);
      next.law.stiffness_pa_per_m = k0 * (1 + 0.05 * ((i % 5) + 1));
      viewer.applyModel(next);
      total.push(viewer.lastApplyMs.total);
      simulate.push(viewer.lastApplyMs.simulateAndCompare);
      redraw.push(viewer.lastApplyMs.redraw);
    }
    return { total, simulate, redraw };
  }, repeat);

  const browserSolver = await page.evaluate(
    async ({ meshUrl, posesUrl, stiffness }) => {
      const wasm = /** @type {any} */ (window).stancelab.wasm;
      const bytes = async (/** @type {string} */ url) => new Uint8Array(await (await fetch(url)).arrayBuffer());
      const contact = new wasm.RigidContact(await bytes(meshUrl), 'foot_closed.obj', await bytes(posesUrl), stiffness, 0);
      contact.simulate();
      const times = [];
      for (let i = 0; i < 50; i += 1) {
        const start = performance.now();
        contact.simulate();
        times.push(performance.now() - start);
      }
      const result = { bestMs: Math.min(...times), elementFrames: contact.elements * contact.frameCount };
      contact.free();
      return result;
    },
    { meshUrl: served(mesh), posesUrl: served(poses), stiffness: k },
  );
  const browserNs = (browserSolver.bestMs * 1e6) / browserSolver.elementFrames;

  const rows = [
    ['trial', `${opened.frames} stance frames, ${opened.rows} x ${opened.cols} cells`],
    ['scrub step, main thread, mean over the run (ms)', scrub.meanSync.toFixed(3)],
    ['scrub step, main thread, median / p95 (ms)', `${quantile(scrub.sync, 0.5).toFixed(2)} / ${quantile(scrub.sync, 0.95).toFixed(2)}`],
    ['scrub step, with rasterisation, median / p95 (ms)', `${quantile(scrub.rasterised, 0.5).toFixed(2)} / ${quantile(scrub.rasterised, 0.95).toFixed(2)}`],
    ['scrub step / 8 ms budget (median, rasterised)', (quantile(scrub.rasterised, 0.5) / 8).toFixed(3)],
    ['parameter change: re-simulate + redraw, median / max (ms)', `${quantile(resim.total, 0.5).toFixed(1)} / ${Math.max(...resim.total).toFixed(1)}`],
    ['  of which simulate + compare / redraw, median (ms)', `${quantile(resim.simulate, 0.5).toFixed(1)} / ${quantile(resim.redraw, 0.5).toFixed(1)}`],
    ['parameter change / 100 ms budget (median)', (quantile(resim.total, 0.5) / 100).toFixed(3)],
    ['solver: native ns/element-frame', native.ns_per_element_frame.toFixed(3)],
    ['solver: wasm (Chromium) ns/element-frame', browserNs.toFixed(3)],
    ['solver: wasm (Node) ns/element-frame', nodeNs.toFixed(3)],
    ['wasm (Chromium) / native', (browserNs / native.ns_per_element_frame).toFixed(2)],
    ['wasm (Node) / native', (nodeNs / native.ns_per_element_frame).toFixed(2)],
    ['wasm file (bytes / gzip -9 bytes)', `${wasmBytes.length} / ${gzipSync(wasmBytes, { level: 9 }).length}`],
  ];
  for (const [name, value] of rows) console.log(`${name.padEnd(58)} ${value}`);
} finally {
  await browser.close();
}
