// The model panel's worker: holds a `Simulator` (the open trial prepared with the page
// session's stance and drive, in this worker's own wasm instance) and simulates the models the
// page sends, posting each one's maps (Pa, a transferred Float64Array) for the page's session
// to adopt (`adoptSimulation`). The page terminates this worker to cancel a simulation that a
// newer model has made stale.

import init, { Simulator, Trial } from '../pkg/stancelab_wasm.js';

/**
 * @typedef {object} SimulatorOpen
 * @property {'open'} type
 * @property {Uint8Array} bytes the trial file
 * @property {string} fileName
 * @property {Record<string, unknown> | undefined} importOptions
 * @property {{ bytes: Uint8Array, fileName: string }[]} kinetics plate and marker files to add
 * @property {Record<string, unknown>} options `{ stance, drive }`
 */

/**
 * @typedef {object} SimulateRequest
 * @property {'simulate'} type
 * @property {number} id
 * @property {object} model a ModelConfig
 */

/** @type {Simulator | null} */
let simulator = null;
/** @type {Promise<void>} */
let ready = Promise.resolve();

self.onmessage = (/** @type {MessageEvent<SimulatorOpen | SimulateRequest>} */ event) => {
  const message = event.data;
  if (message.type === 'open') {
    ready = (async () => {
      await init();
      const trial = Trial.fromBytes(message.bytes, message.fileName, message.importOptions);
      try {
        for (const added of message.kinetics ?? []) trial.addKinetics(added.bytes, added.fileName);
        simulator = new Simulator(trial, message.options);
      } finally {
        trial.free();
      }
    })();
    return;
  }
  const { id, model } = message;
  ready
    .then(() => {
      if (simulator === null) throw new Error('the trial did not open in the simulation worker');
      const started = performance.now();
      const framesPa = simulator.simulate(model);
      const ms = performance.now() - started;
      self.postMessage({ type: 'done', id, framesPa, ms }, { transfer: [framesPa.buffer] });
    })
    .catch((/** @type {unknown} */ error) => {
      self.postMessage({ type: 'error', id, message: error instanceof Error ? error.message : String(error) });
    });
};
