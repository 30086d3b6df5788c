// The Diagnose panel's worker: loads the wasm package, runs the discrepancy workflow on a
// trial's bytes (crates/wasm/src/diagnose.rs) and posts progress, then the result. The
// residual maps go back as two transferred Float32Arrays (frames x rows x cols, kPa) and the
// sole's plan outline as a Float64Array (m), never through JSON. Cancel is the page
// terminating this worker.

import init, { Trial, diagnoseTrial } from '../pkg/stancelab_wasm.js';

/**
 * @typedef {object} DiagnoseRequest
 * @property {Uint8Array} bytes the trial file
 * @property {string} fileName names the format and the file in messages
 * @property {object | undefined} model the start ModelConfig (undefined: the default)
 * @property {number | undefined} stance the footprint to diagnose (undefined: the first complete one)
 * @property {{ bytes: Uint8Array, fileName: string }[] | undefined} kinetics plate and marker files added to the trial
 * @property {string | undefined} side `left` or `right` (undefined: as the trial says, else as its footprint reads)
 */

self.onmessage = async (/** @type {MessageEvent<DiagnoseRequest>} */ event) => {
  const { bytes, fileName, model, stance, side, kinetics } = event.data;
  try {
    await init();
    const trial = Trial.fromBytes(bytes, fileName, undefined);
    for (const added of kinetics ?? []) trial.addKinetics(added.bytes, added.fileName);
    const result = diagnoseTrial(
      trial,
      model,
      (/** @type {unknown} */ progress) => {
        self.postMessage({ type: 'progress', progress });
      },
      stance,
      side,
    );
    const cells = result.rows * result.cols;
    const frames = result.frameCount;
    const before = new Float32Array(frames * cells);
    const after = new Float32Array(frames * cells);
    for (let k = 0; k < frames; k += 1) {
      before.set(result.residualKpa(k, false), k * cells);
      after.set(result.residualKpa(k, true), k * cells);
    }
    const outline = new Float64Array(result.soleOutlineM());
    const personalOutline = new Float64Array(result.personalOutlineM());
    const message = {
      type: 'done',
      json: result.json(),
      finalModel: result.finalModelJson(),
      rows: result.rows,
      cols: result.cols,
      frames,
      before,
      after,
      outline,
      personalOutline,
    };
    result.free();
    trial.free();
    self.postMessage(message, { transfer: [before.buffer, after.buffer, outline.buffer, personalOutline.buffer] });
  } catch (error) {
    self.postMessage({ type: 'error', message: error instanceof Error ? error.message : String(error) });
  }
};
