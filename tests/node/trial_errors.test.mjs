// What a page can send that is wrong: damaged and truncated files, missing or bad options,
// bad models. Each is a JS Error carrying the Rust message, never a wasm trap (a Rust panic
// reaches JS as `RuntimeError: unreachable`), and the module keeps working after it.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { sharedFile, synthTrial, wasm } from './support.mjs';

/**
 * Runs `f`; if it throws, the error must be a plain Error with a message, not a trap.
 * @param {() => void} f
 * @param {string} what
 */
function errorOrValue(f, what) {
  try {
    f();
  } catch (error) {
    assert.ok(!(error instanceof WebAssembly.RuntimeError), `${what}: wasm trap ${error}`);
    assert.ok(error instanceof Error && error.message.length > 10, `${what}: ${error}`);
  }
}

/** Cut points: the first bytes one by one, then sixteenths, then the last bytes. @param {number} n */
function cuts(n) {
  const points = new Set();
  for (let i = 0; i < 24; i += 1) points.add(i);
  for (let k = 1; k < 16; k += 1) points.add(Math.floor((n * k) / 16));
  for (let k = 1; k < 8; k += 1) points.add(n - k);
  return [...points].filter((c) => c >= 0 && c < n);
}

const synthetic = synthTrial(31);
const FILES = [
  { name: 'synthetic_31.stlb', bytes: synthetic.bytes },
  sharedFile('tekscan_fscan_footpress/FrasP01R.asf'),
  sharedFile('c3d_org_samples/Eb015pi.c3d'),
  sharedFile('opensim_gait/gait2354_subject01/subject01_walk1_grf.mot'),
  sharedFile('opensim_gait/gait2354_subject01/subject01_walk1.trc'),
  sharedFile('mun104_emed_template/MUN104R.csv'),
];

for (const file of FILES) {
  test(`${file.name} truncated or damaged: an Error or a trial, never a trap`, () => {
    for (const cut of cuts(file.bytes.length)) {
      errorOrValue(() => {
        const trial = wasm.Trial.fromBytes(file.bytes.subarray(0, cut), file.name);
        try {
          trial.info();
          // A cut pressure recording may still read; the session then works or says why not.
          if (cut > file.bytes.length / 2 && trial.info().pressure.length > 0) {
            errorOrValue(() => new wasm.Session(trial).free(), `${file.name} cut at ${cut}: session`);
          }
        } finally {
          trial.free();
        }
      }, `${file.name} cut at ${cut}`);
    }
    for (const at of [8, Math.floor(file.bytes.length / 3), file.bytes.length - 2]) {
      const damaged = new Uint8Array(file.bytes); // a copy (Buffer#slice would alias)
      damaged[at] ^= 0x5a;
      errorOrValue(() => wasm.Trial.fromBytes(damaged, file.name).free(), `${file.name} byte ${at} flipped`);
    }
    // Still working: a good file reads.
    wasm.Trial.fromBytes(synthetic.bytes, 'synthetic_31.stlb').free();
  });
}

test('a truncated bundle names the file and what is missing', () => {
  const cut = synthetic.bytes.subarray(0, 40);
  assert.throws(() => wasm.Trial.fromBytes(cut, 'half.stlb'), (/** @type {any} */ e) => {
    assert.ok(!(e instanceof WebAssembly.RuntimeError));
    assert.match(e.message, /half\.stlb|bundle/);
    return true;
  });
});

test('options: .npy without pitch and rate, unknown keys, bad values', () => {
  const npy = new Uint8Array(128);
  npy.set([0x93, 0x4e, 0x55, 0x4d, 0x50, 0x59, 1, 0]);
  assert.throws(() => wasm.Trial.fromBytes(npy, 'maps.npy'), /pitch_mm and rate_hz/);
  assert.throws(() => wasm.Trial.fromBytes(npy, 'maps.npy', { pitch: 5 }), { message: /^trial options: unknown field `pitch`, expected one of `pitch_mm`/ });
  assert.throws(() => wasm.Trial.fromBytes(npy, 'maps.npy', { pitch_mm: 5 }), /needs both pitch_mm and rate_hz/);
  assert.throws(
    () => wasm.Trial.fromBytes(npy, 'maps.npy', { pitch_mm: [5, 5], rate_hz: 100, units: 'furlongs' }),
    /units `furlongs`/,
  );
  assert.throws(() => wasm.Trial.fromBytes(new TextEncoder().encode('hello'), 'notes.txt'), /notes\.txt: unknown format; supported:/);
});

test('a kinetics file alone is a trial but not a session, and says why', () => {
  const mot = sharedFile('opensim_gait/gait2354_subject01/subject01_walk1_grf.mot');
  const trial = wasm.Trial.fromBytes(mot.bytes, mot.name);
  const info = trial.info();
  assert.equal(info.format, 'opensim_mot');
  assert.equal(info.pressure.length, 0);
  assert.equal(info.force_plates.length, 2);
  assert.throws(() => new wasm.Session(trial), /no pressure recording/);
  trial.free();
});

test('a bad model throws and the session keeps its model and results', () => {
  const trial = wasm.Trial.fromBytes(synthetic.bytes, 'synthetic_31.stlb');
  const session = new wasm.Session(trial);
  trial.free();
  const stats = session.statistics();
  const model = session.model();
  assert.throws(() => session.setModel({ law: { kind: 'linear', stiffness_pa_per_m: -1, dissipation_s_per_m: 0 } }), /stiffness/);
  assert.throws(() => session.setModel({ law: { kind: 'cubic' } }), { message: /^model: unknown variant `cubic`, expected one of `linear`, `neptune`, `hyperelastic`/ });
  assert.throws(() => session.setModel({ stiffness: 3e7 }), { message: /^model: unknown field `stiffness`/ });
  assert.throws(() => session.setModel({ law: wasm.defaultModel('neptune').law, regional_stiffness: true }), /regional stiffness/);
  assert.throws(() => new wasm.Session(trial), /null pointer|moved value/, 'the freed trial');
  assert.throws(() => wasm.defaultModel('cubic'), /`cubic` is not a contact law/);
  assert.deepEqual(session.statistics(), stats);
  assert.deepEqual(session.model(), model);
  session.free();
});
