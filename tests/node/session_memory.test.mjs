// Handles and views over wasm memory, as the README's invalidation rule states them: views
// alias the session's maps, go stale (detached, length 0) when memory grows, `*FrameInto`
// copies are the caller's; freed handles throw; create/free cycles do not grow memory.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { execFileSync } from 'node:child_process';
import { readFileSync, rmSync } from 'node:fs';
import { join } from 'node:path';

import { cliPath, exports, scratchDir, synthTrial, wasm } from './support.mjs';

const { bytes } = synthTrial(21);
const NAME = 'synthetic_21.stlb';

/** @param {object} [options] */
function open(options) {
  const trial = wasm.Trial.fromBytes(bytes, NAME);
  try {
    return new wasm.Session(trial, options);
  } finally {
    trial.free();
  }
}

test('a frame view aliases wasm memory and equals the copied frame', () => {
  const session = open();
  const ms = session.instants()[2].frame;
  const copy = new Float32Array(session.cells);
  for (const kind of ['measured', 'simulated', 'difference']) {
    const view = /** @type {any} */ (session)[`${kind}FrameView`](ms);
    /** @type {any} */ (session)[`${kind}FrameInto`](ms, copy);
    assert.ok(view instanceof Float32Array && view.buffer === exports.memory.buffer, `${kind} is a view`);
    assert.equal(view.length, session.rows * session.cols);
    assert.deepEqual(view, copy, kind);
  }
  const m = session.measuredFrameView(ms);
  const s = session.simulatedFrameView(ms);
  const d = session.differenceFrameView(ms);
  for (let i = 0; i < m.length; i += 1) assert.equal(d[i], Math.fround(s[i] - m[i]));
  const peak = session.peakCell('measured', ms);
  assert.ok(m.every((v) => v <= m[peak]));
  assert.ok(session.maxKpa() >= m[peak] && session.maxKpa() >= Math.max(...s));
  session.free();
});

test('a view goes stale when wasm memory grows: its buffer is detached and it reads as empty', () => {
  const session = open();
  const ms = session.instants()[2].frame;
  const view = session.measuredFrameView(ms);
  const copy = new Float32Array(session.cells);
  session.measuredFrameInto(ms, copy);
  assert.ok(view.length > 0);
  exports.memory.grow(1); // what any allocating call may do
  assert.equal(view.length, 0, 'the old view is detached');
  assert.equal(view[0], undefined);
  assert.equal(copy.length, session.cells, 'the caller\'s copy is untouched');
  assert.deepEqual(session.measuredFrameView(ms), copy, 'a fresh view sees the same values');
  session.free();
});

test('setModel rewrites the maps in place: a view taken before shows the new values or is detached', () => {
  const session = open();
  const ms = session.instants()[2].frame;
  const before = session.simulatedFrameView(ms);
  const old = before.slice();
  session.setModel({ law: { kind: 'linear', stiffness_pa_per_m: 8e7, dissipation_s_per_m: 0 } });
  const now = new Float32Array(session.cells);
  session.simulatedFrameInto(ms, now);
  assert.notDeepEqual(now, old, 'a four times stiffer sole changes the map');
  if (before.length === 0) {
    assert.ok(before.buffer !== exports.memory.buffer, 'detached by memory growth');
  } else {
    assert.deepEqual(before, now, 'same buffer, new values');
  }
  session.free();
});

test('frameInto refuses a buffer of another length and frames past the end', () => {
  const session = open();
  assert.throws(() => session.measuredFrameInto(0, new Float32Array(session.cells - 1)), {
    message: `the output buffer has ${session.cells - 1} values but a frame has ${session.cells} cells (rows x cols)`,
  });
  const n = session.frameCount;
  assert.throws(() => session.simulatedFrameView(n), {
    message: `frame ${n} does not exist: the trial has ${n} frames (0 to ${n - 1})`,
  });
  assert.throws(() => session.peakCell('total', 0), /use `measured`, `simulated` or `difference`/);
  // -1 exactly for a frame without load.
  for (let f = 0; f < n; f += 1) {
    const loaded = session.simulatedFrameView(f).some((v) => v > 0);
    assert.equal(session.peakCell('simulated', f) === -1, !loaded, `frame ${f}`);
  }
  session.free();
});

test('a freed handle throws instead of reading freed memory', () => {
  const trial = wasm.Trial.fromBytes(bytes, NAME);
  const session = new wasm.Session(trial);
  trial.free();
  assert.throws(() => trial.info(), /null pointer|moved value/);
  assert.ok(session.frameCount > 0, 'the session does not borrow the trial');
  session.free();
  assert.throws(() => session.measuredFrameView(0), /null pointer|moved value/);
  assert.throws(() => session.statistics(), /null pointer|moved value/);
});

test('50 trial and session create/free cycles do not grow wasm memory', () => {
  // Two warm-up cycles let the allocator reach its working size; after that a leak of one
  // session (its maps alone are frames x cells x 12 bytes, about 3 MB here) would need new
  // 64 KiB pages within a few cycles.
  for (let i = 0; i < 2; i += 1) open().free();
  const pages = exports.memory.buffer.byteLength / 65536;
  for (let i = 0; i < 50; i += 1) {
    const session = open();
    assert.ok(session.maxKpa() > 0);
    session.free();
  }
  assert.equal(exports.memory.buffer.byteLength / 65536, pages);
});

test('a 30,000-frame recording of one stance opens: the session holds only the stance frames', () => {
  // 30,000 frames of the synthetic 32 x 92 plate are 353 MB of f32; a session that held the
  // whole recording as maps (f64 measured and simulated, three f32 views) needed more than
  // wasm32's 4 GiB.
  const dir = scratchDir();
  const path = join(dir, 'long.stlb');
  execFileSync(cliPath(), ['synth', '--frames', '40', '--recording-frames', '30000', '--out', path, '--truth', join(dir, 'truth.json')], {
    stdio: ['ignore', 'ignore', 'inherit'],
  });
  const bytes = readFileSync(path);
  rmSync(dir, { recursive: true, force: true });
  const trial = wasm.Trial.fromBytes(bytes, 'long.stlb');
  assert.equal(trial.info().frames, 30000);
  const session = new wasm.Session(trial);
  trial.free();
  const [stance] = session.stances();
  assert.ok(stance.first > 14000 && stance.end < 16000, `stance at recording frames ${stance.first}..${stance.end}`);
  const held = session.frameCount;
  assert.ok(held <= stance.end - stance.first + 6, `${held} frames held for a ${stance.end - stance.first}-frame stance`);
  assert.ok(session.statistics().instants.length > 0);
  // wasm memory: the file's bytes and the f32 recording (each about 353 MB) and a session of
  // about 70 frames; a session of all 30,000 frames would add more than 1.4 GB.
  assert.ok(exports.memory.buffer.byteLength < 2.5 * bytes.length + 256 * 2 ** 20, `${exports.memory.buffer.byteLength} bytes of wasm memory`);
  session.free();
});

test('a stance longer than a session can hold is refused before its maps are allocated', () => {
  // A 16 x 16 plate loaded from frame 1 to the one before last: one stance of 65,600 frames,
  // above the session's 2^24 values (65,536 frames of 256 cells).
  const [frames, rows, cols] = [65602, 16, 16];
  const header = `{'descr': '<f4', 'fortran_order': False, 'shape': (${frames}, ${rows}, ${cols}), }`;
  const padded = header.padEnd(117, ' ') + '\n'; // magic (6) + version (2) + length (2) + 118 = 128
  const bytes = new Uint8Array(128 + frames * rows * cols * 4);
  bytes.set([0x93, 0x4e, 0x55, 0x4d, 0x50, 0x59, 1, 0, padded.length & 0xff, padded.length >> 8]);
  bytes.set(new TextEncoder().encode(padded), 10);
  const values = new Float32Array(bytes.buffer, 128);
  for (let f = 1; f < frames - 1; f += 1) values.fill(100, (f * rows + 4) * cols + 4, (f * rows + 12) * cols + 4); // kPa
  const trial = wasm.Trial.fromBytes(bytes, 'long_stance.npy', { pitch_mm: 5, rate_hz: 100 });
  const before = exports.memory.buffer.byteLength;
  assert.throws(() => new wasm.Session(trial), {
    message: /^the stance and its margin span 65602 frames of 256 cells, more than the 16777216 values \(65536 frames of this grid\) that can be prepared here/,
  });
  assert.ok(exports.memory.buffer.byteLength - before < 64 * 2 ** 20, 'refused before allocating its maps');
  trial.free();
});
