// The Ankle view's worker: runs the threshold x ligament-modulus sensitivity sweep of seed 002
// (crates/wasm/src/ankle.rs, AnkleSensitivity) one grid node at a time, posting progress between
// nodes, then the surface. Cancel is the page terminating this worker.

import init, { AnkleSensitivity } from '../pkg/stancelab_wasm.js';

/**
 * @typedef {object} SensitivityRequest
 * @property {string} options ankle options JSON (threshold_mm, ligament_mpa, points, curve_csv)
 * @property {number} thresholdSteps
 * @property {number} modulusSteps
 */

self.onmessage = async (/** @type {MessageEvent<SensitivityRequest>} */ event) => {
  const { options, thresholdSteps, modulusSteps } = event.data;
  try {
    await init();
    const sweep = new AnkleSensitivity(options, thresholdSteps, modulusSteps);
    while (sweep.step(1)) {
      self.postMessage({ type: 'progress', done: sweep.done(), total: sweep.total() });
    }
    self.postMessage({ type: 'progress', done: sweep.done(), total: sweep.total() });
    const json = sweep.resultJson();
    sweep.free();
    self.postMessage({ type: 'done', json });
  } catch (error) {
    self.postMessage({ type: 'error', message: error instanceof Error ? error.message : String(error) });
  }
};
