// Handles and views over wasm memory, as the README's invalidation rule states them: views
// alias the session's maps, go stale (detached, length 0) when memory grows, `*FrameInto`
// copies are the caller's; freed handles throw; create/free cycles do not grow memory.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { exports, synthTrial, wasm } from './support.mjs';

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
