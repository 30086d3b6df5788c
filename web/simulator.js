// Simulations off the page's thread: a worker (web/simulate_worker.js) with its own wasm
// instance and the open trial prepared as the page's session is. `simulate(model)` resolves to
// the maps for `Session.adoptSimulation`; a newer call makes an older one stale: the busy
// worker is terminated (wasm cannot be interrupted otherwise) and a fresh one prepares the
// trial again, so the newest model is always the next one simulated.

/** A simulation that a newer model, a cancel or a closed trial made stale. */
export class Superseded extends Error {
  constructor() {
    super('superseded by a newer model');
    this.name = 'Superseded';
  }
}

/**
 * @typedef {object} SimulatorSource
 * @property {Uint8Array} bytes the trial file (copied to each worker)
 * @property {string} fileName
 * @property {Record<string, unknown> | undefined} importOptions
 * @property {{ bytes: Uint8Array, fileName: string }[]} kinetics plate and marker files added to the trial
 * @property {Record<string, unknown>} options `{ stance, drive }` as the page's session
 */

export class BackgroundSimulator {
  /** @param {SimulatorSource} source */
  constructor(source) {
    this.source = source;
    /** @type {Worker | null} */
    this.worker = null;
    /** @type {{ id: number, resolve: (v: { framesPa: Float64Array, ms: number }) => void, reject: (e: Error) => void } | null} */
    this.pending = null;
    this.nextId = 1;
    /** Workers started (the first, and one per simulation cut short). */
    this.started = 0;
  }

  /** A worker with the trial sent to it (it prepares while the request waits in its queue). */
  spawn() {
    const worker = new Worker(new URL('./simulate_worker.js', import.meta.url), { type: 'module' });
    const { bytes, fileName, importOptions, kinetics, options } = this.source;
    const added = kinetics.map((k) => ({ bytes: k.bytes.slice(), fileName: k.fileName }));
    worker.postMessage({ type: 'open', bytes: bytes.slice(), fileName, importOptions, kinetics: added, options });
    worker.onmessage = (/** @type {MessageEvent<any>} */ event) => {
      const reply = event.data;
      const pending = this.pending;
      if (pending === null || reply.id !== pending.id) return;
      this.pending = null;
      if (reply.type === 'done') pending.resolve({ framesPa: reply.framesPa, ms: reply.ms });
      else pending.reject(new Error(reply.message));
    };
    worker.onerror = (event) => {
      const pending = this.pending;
      this.pending = null;
      this.worker?.terminate();
      this.worker = null;
      pending?.reject(new Error(`the simulation worker failed: ${event.message}`));
    };
    this.started += 1;
    return worker;
  }

  /**
   * The simulated maps of `model` (Pa). Rejects with {@link Superseded} when a newer call or
   * `cancel()` comes first, else with the module's error.
   * @param {object} model a ModelConfig
   * @returns {Promise<{ framesPa: Float64Array, ms: number }>}
   */
  simulate(model) {
    if (this.pending !== null) this.cancel();
    if (this.worker === null) this.worker = this.spawn();
    const id = this.nextId;
    this.nextId += 1;
    const worker = this.worker;
    return new Promise((resolve, reject) => {
      this.pending = { id, resolve, reject };
      worker.postMessage({ type: 'simulate', id, model });
    });
  }

  /** Drops the simulation in progress, if any (its worker is terminated). */
  cancel() {
    const pending = this.pending;
    if (pending === null) return;
    this.pending = null;
    this.worker?.terminate();
    this.worker = null;
    pending.reject(new Superseded());
  }

  /** Ends the worker (the trial was closed). */
  dispose() {
    this.cancel();
    this.worker?.terminate();
    this.worker = null;
  }
}
