// Opening files in the viewer (headless Chromium): a malformed file, by the picker or dropped,
// shows a readable message and the open trial stays; the measured Tekscan example opens with
// its stances; a .npy asks for its pitch and rate, then opens.

import assert from 'node:assert/strict';
import { join } from 'node:path';
import { test } from 'node:test';

import { OUTPUT_DIR, REPO_ROOT } from './support.mjs';
import { assertStatisticsMatch, openViewer, shownAndModuleStatistics, useBrowser } from './viewer_helpers.mjs';

useBrowser();

test('a malformed file shows a readable message and the open trial stays open', async () => {
  const { page, problems } = await openViewer();
  const before = await shownAndModuleStatistics(page);
  await page.setInputFiles('#file', {
    name: 'broken.asf',
    mimeType: 'application/octet-stream',
    buffer: Buffer.from('ROWS 60\nCOLS 21\nFrame 1\n1,2,3\n'.repeat(8)),
  });
  await page.waitForSelector('#load-error:not([hidden])', { timeout: 10_000 });
  const message = (await page.textContent('#load-error')) ?? '';
  assert.match(message, /^Could not open broken\.asf: \S/, message);
  assert.equal(await page.textContent('#trial-file'), 'synthetic.stlb');
  const after = await shownAndModuleStatistics(page);
  assert.deepEqual(after.rows, before.rows);
  assertStatisticsMatch(after);
  await page.screenshot({ path: join(OUTPUT_DIR, 'viewer-malformed-file.png'), fullPage: true });

  // The same by drag and drop: an empty bundle dropped on the page.
  await page.evaluate(() => {
    const transfer = new DataTransfer();
    transfer.items.add(new File([new Uint8Array(0)], 'empty.stlb'));
    document.body.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true, cancelable: true }));
  });
  await page.waitForFunction(() => document.getElementById('load-error')?.textContent?.startsWith('Could not open empty.stlb: '), undefined, {
    timeout: 10_000,
  });
  assert.equal(await page.textContent('#trial-file'), 'synthetic.stlb');
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  assert.deepEqual(problems, []);
  await page.close();
});

test('the measured Tekscan example opens with its stances', async () => {
  const { page, problems } = await openViewer();
  await page.selectOption('#example', { index: 1 });
  await page.click('#open-example');
  await page.waitForFunction(() => document.getElementById('trial-file')?.textContent === 'FrasP01R.asf', undefined, {
    timeout: 30_000,
  });
  assert.equal(await page.getAttribute('#load-error', 'hidden'), '');
  // SOURCES.md: the right insole holds 5 stances (complete or not).
  const stances = await page.locator('#stance option').count();
  assert.ok(stances >= 3, `${stances} stances`);
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  // Another stance: the trial is prepared again for it and the table follows.
  const first = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.session.stanceIndex);
  const other = first === 0 ? 1 : 0;
  await page.selectOption('#stance', String(other));
  await page.waitForFunction((k) => /** @type {any} */ (window).stancelab.viewer.session.stanceIndex === k, other, {
    timeout: 30_000,
  });
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  await page.screenshot({ path: join(OUTPUT_DIR, 'viewer-tekscan.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

/**
 * A `.npy` (format 1.0) of little-endian float32 frames x rows x cols.
 * @param {number[]} values
 * @param {[number, number, number]} shape
 */
function npyBytes(values, shape) {
  let header = `{'descr': '<f4', 'fortran_order': False, 'shape': (${shape.join(', ')}), }`;
  // Magic (6) + version (2) + length (2) + header, padded with spaces to 64 bytes, ending in \n.
  header += ' '.repeat(63 - ((10 + header.length) % 64)) + '\n';
  const prefix = Buffer.alloc(10);
  Buffer.from([0x93]).copy(prefix, 0);
  prefix.write('NUMPY', 1, 'latin1');
  prefix[6] = 1;
  prefix[7] = 0;
  prefix.writeUInt16LE(header.length, 8);
  return Buffer.concat([prefix, Buffer.from(header, 'latin1'), Buffer.from(new Float32Array(values).buffer)]);
}

test('a .npy asks for its pitch and rate in a form, then opens', async () => {
  const { page, problems } = await openViewer();
  // The synthetic example's measured frames (kPa) as a bare array: no pitch, rate or units.
  const measured = await page.evaluate(() => {
    const session = /** @type {any} */ (window).stancelab.viewer.session.session;
    const out = new Float32Array(session.cells);
    const values = [];
    for (let f = 0; f < session.frameCount; f += 1) {
      session.measuredFrameInto(f, out);
      values.push(...out);
    }
    return { values, shape: [session.frameCount, session.rows, session.cols], rateHz: session.rateHz, pitchMm: session.rowPitchM * 1e3 };
  });
  await page.setInputFiles('#file', {
    name: 'synthetic.npy',
    mimeType: 'application/octet-stream',
    buffer: npyBytes(measured.values, /** @type {[number, number, number]} */ (measured.shape)),
  });
  await page.waitForSelector('#npy-form:not([hidden])', { timeout: 10_000 });
  assert.equal(await page.textContent('#trial-file'), 'synthetic.stlb', 'the open trial stays while asking');
  await page.fill('#npy-row-pitch', String(measured.pitchMm));
  await page.fill('#npy-col-pitch', String(measured.pitchMm));
  await page.fill('#npy-rate', String(measured.rateHz));
  await page.selectOption('#npy-units', 'kPa');
  await page.click('#npy-form button[type="submit"]');
  await page.waitForFunction(() => document.getElementById('trial-file')?.textContent === 'synthetic.npy', undefined, {
    timeout: 30_000,
  });
  assert.equal(await page.getAttribute('#npy-form', 'hidden'), '');
  assert.equal(await page.getAttribute('#load-error', 'hidden'), '');
  assertStatisticsMatch(await shownAndModuleStatistics(page));
  assert.deepEqual(problems, []);
  await page.close();
});

test('a force plate and markers are added to an open pressure trial; a file that cannot be added keeps the trial', async () => {
  const { page, problems } = await openViewer();
  await page.selectOption('#example', { index: 1 });
  await page.click('#open-example');
  await page.waitForFunction(() => document.getElementById('trial-file')?.textContent === 'FrasP01R.asf', undefined, { timeout: 30_000 });
  assert.equal(await page.textContent('#trial-kinetics'), '0 force plates, 0 markers');
  const real = (/** @type {string} */ name) => join(REPO_ROOT, '..', 'shared', 'data', 'real', 'opensim_gait', 'gait2354_subject01', name);
  await page.setInputFiles('#add-kinetics', real('subject01_walk1_grf.mot'));
  await page.waitForFunction(() => /added: subject01_walk1_grf\.mot/.test(document.getElementById('trial-kinetics')?.textContent ?? ''), undefined, { timeout: 30_000 });
  const kinetics = (await page.textContent('#trial-kinetics')) ?? '';
  assert.match(kinetics, /^[1-9]\d* force plates?, 0 markers \(added: subject01_walk1_grf\.mot\)$/);
  await page.setInputFiles('#add-kinetics', real('subject01_walk1.trc'));
  await page.waitForFunction(() => /subject01_walk1\.trc/.test(document.getElementById('trial-kinetics')?.textContent ?? ''), undefined, { timeout: 30_000 });
  assert.match((await page.textContent('#trial-kinetics')) ?? '', /force plates?, [1-9]\d* markers \(added: subject01_walk1_grf\.mot, subject01_walk1\.trc\)$/);
  assert.equal(await page.textContent('#trial-file'), 'FrasP01R.asf', 'still the pressure trial');

  // A file that is not a plate or marker file: refused with the module's message, trial kept.
  const before = await page.textContent('#trial-kinetics');
  await page.setInputFiles('#add-kinetics', { name: 'broken.mot', mimeType: 'text/plain', buffer: Buffer.from('not a motion file\n') });
  await page.waitForSelector('#load-error:not([hidden])', { timeout: 30_000 });
  assert.match((await page.textContent('#load-error')) ?? '', /broken\.mot/);
  assert.equal(await page.textContent('#trial-kinetics'), before);
  assert.deepEqual(problems, []);
  await page.close();
});
