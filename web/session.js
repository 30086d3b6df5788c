// One open trial for the views: the wasm `Session` (pkg/, contract in crates/wasm) plus what
// the views derive once per trial or per model (stance range, instants, region masks, CoP in
// cells, chart series). Maps are read per frame as views over wasm memory and never kept.

import { Session, Trial } from '../pkg/stancelab_wasm.js';
import { BackgroundSimulator, Superseded } from './simulator.js';

/** What the instants stand for (seed 000), before saying how they were found. */
export const INSTANT_TITLES = /** @type {Record<string, string>} */ ({
  IC: 'initial contact (1 % of stance)',
  LR: 'loading response',
  MS: 'midstance',
  PO: 'push-off',
});

/**
 * Each instant's title with how the module found it (`instantMethods()`): seed 000's regional
 * force peaks or the total force's, the markers' lowest point, the force valley or the LR-PO
 * midpoint.
 * @param {{ peak_method?: string, midstance_method?: string } | null} methods
 * @returns {Record<string, string>}
 */
export function instantTitles(methods) {
  const regional = methods?.peak_method === 'regional_forces';
  const total = methods?.peak_method === 'total_force_peaks';
  const midstance = /** @type {Record<string, string>} */ ({
    marker_height: 'the foot markers at their lowest',
    force_valley: 'the valley of the total force between LR and PO',
    lr_po_midpoint: 'halfway between LR and PO (no markers, no force valley)',
  })[methods?.midstance_method ?? ''];
  return {
    IC: INSTANT_TITLES.IC,
    LR: regional ? 'loading response (peak of the hindfoot force)' : total ? 'loading response (total force peak, first half)' : INSTANT_TITLES.LR,
    MS: midstance === undefined ? INSTANT_TITLES.MS : `midstance (${midstance})`,
    PO: regional ? 'push-off (peak of the forefoot force)' : total ? 'push-off (total force peak, second half)' : INSTANT_TITLES.PO,
  };
}

/**
 * @typedef {object} FootAxes foot frame in the grid frame (m): origin and unit vectors
 * @property {[number, number]} origin
 * @property {[number, number]} anterior
 * @property {[number, number]} medial
 */

/**
 * @typedef {object} OpenOptions
 * @property {Record<string, unknown>} [importOptions] `.npy`: pitch_mm, rate_hz, units
 * @property {number} [stance] which stance to compare
 * @property {'force_plate' | 'pressure'} [drive] where the loads come from (default: automatic)
 * @property {'left' | 'right'} [side] which foot, overriding the trial and its footprint (default: theirs)
 * @property {{ bytes: Uint8Array, fileName: string }[]} [kinetics] force-plate and marker files
 *   (.mot, .sto, .trc, .c3d) added to the pressure file, in order
 * @property {object} [model] a ModelConfig
 */

/** Errors the module throws for a `.npy` without pitch or rate: the page asks for them. */
export function needsGridPrompt(/** @type {string} */ fileName, /** @type {unknown} */ error) {
  const message = error instanceof Error ? error.message : String(error);
  return /\.npy$/i.test(fileName) && /pitch|rate/i.test(message);
}

export class StanceSession {
  /**
   * Reads a trial from bytes and prepares, simulates and compares it. Throws the module's
   * error (naming the file and the fix); nothing is left allocated then.
   * @param {Uint8Array} bytes
   * @param {string} fileName
   * @param {OpenOptions} [options]
   * @returns {StanceSession}
   */
  static open(bytes, fileName, options = {}) {
    const trial = Trial.fromBytes(bytes, fileName, options.importOptions);
    try {
      for (const added of options.kinetics ?? []) trial.addKinetics(added.bytes, added.fileName);
      const info = trial.info();
      /** @type {Record<string, unknown>} */
      const sessionOptions = {};
      if (options.stance !== undefined) sessionOptions.stance = options.stance;
      if (options.drive !== undefined) sessionOptions.drive = options.drive;
      if (options.side !== undefined) sessionOptions.side = options.side;
      if (options.model !== undefined) sessionOptions.model = options.model;
      const session = new Session(trial, sessionOptions);
      return new StanceSession(session, fileName, info, bytes, options);
    } finally {
      trial.free(); // the session does not borrow the trial
    }
  }

  /**
   * @param {Session} session
   * @param {string} fileName
   * @param {any} info the trial's `info()`
   * @param {Uint8Array} bytes kept to reopen with another stance
   * @param {OpenOptions} options
   */
  constructor(session, fileName, info, bytes, options) {
    this.session = session;
    this.fileName = fileName;
    this.info = info;
    this.bytes = bytes;
    this.options = options;
    this.rows = session.rows;
    this.cols = session.cols;
    this.rowPitchM = session.rowPitchM;
    this.colPitchM = session.colPitchM;
    this.side = session.side;
    this.drive = session.drive;
    this.registration = session.registration;
    this.stanceIndex = session.stanceIndex;
    /** @type {{ first: number, end: number, start_s: number, end_s: number, complete: boolean }[]} */
    this.stances = session.stances();
    const stance = session.stance();
    /** First recording frame of the compared stance. */
    this.first = stance.first;
    /** Frames in the compared stance. */
    this.frameCount = Math.max(1, stance.end - stance.first);
    this.timesS = session.frameTimesS().slice(this.first, this.first + this.frameCount);
    const titles = instantTitles(typeof session.instantMethods === 'function' ? session.instantMethods() : null);
    /** @type {{ name: string, title: string, frame: number }[]} */
    this.instants = session.instants().map((/** @type {{ name: string, frame: number }} */ i) => ({
      name: i.name,
      title: titles[i.name] ?? i.name,
      frame: i.frame - this.first,
    }));
    /** @type {Record<string, { labels: Uint8Array, names: string[] }>} */
    this.regions = {};
    for (const scheme of ['subarea', 'fine']) {
      this.regions[scheme] = { labels: session.regionMask(scheme), names: session.regionNames(scheme) };
    }
    this.notes = /** @type {string[]} */ (session.notes());
    /** @type {FootAxes | null} */
    this.foot = readFootAxes(session);
    /** @type {any} seed 000 statistics (the module's StanceComparison) */
    this.statistics = null;
    /** @type {{ measured: Float32Array, simulated: Float32Array } | null} */
    this.peaks = null;
    /** Set by `free()`: a background change still on its way is dropped. */
    this.closed = false;
    /** @type {BackgroundSimulator | null} the worker that simulates model changes, once one is made */
    this.simulator = null;
    /** @type {any} the full ModelConfig in use */
    this.model = null;
    this.modelName = '';
    this.maxKpa = 0;
    this.maxAbsDifferenceKpa = 0;
    /** 99th percentile of |simulated - measured| over the stance's loaded cells, kPa: the difference scale's automatic end */
    this.typicalAbsDifferenceKpa = 0;
    this.measuredCopCells = new Float64Array(0);
    this.simulatedCopCells = new Float64Array(0);
    /** @type {import('./charts.js').StanceSeries} */
    this.series = emptySeries();
    /** @type {import('./maps.js').MapFrame} the object {@link frame} refills */
    this.current = {
      measured: new Float32Array(0),
      simulated: new Float32Array(0),
      kpaPerUnit: 1,
      measuredCopCells: null,
      simulatedCopCells: null,
      frame: 0,
    };
    this.refresh();
  }

  /** Re-reads everything that depends on the model. */
  refresh() {
    const s = this.session;
    /** @type {{ measured: Float32Array, simulated: Float32Array } | null} whole-stance peaks, made when first asked for */
    this.peaks = null;
    /** @type {(q: string, which: string) => Float64Array} */
    const stanceSeries = (q, which) => s.series(q, which).slice(this.first, this.first + this.frameCount);
    this.statistics = s.statistics();
    this.model = s.model();
    this.modelName = s.modelName;
    this.maxKpa = s.maxKpa();
    this.maxAbsDifferenceKpa = s.maxAbsDifferenceKpa();
    this.typicalAbsDifferenceKpa = typicalAbsDifference(s, this.first, this.frameCount, this.rows * this.cols);
    const cop = (/** @type {string} */ which) => {
      const x = stanceSeries('cop_x_m', which);
      const y = stanceSeries('cop_y_m', which);
      const cells = new Float64Array(2 * x.length);
      const ap = new Float64Array(x.length);
      const ml = new Float64Array(x.length);
      const foot = this.foot ?? { origin: [0, 0], anterior: [1, 0], medial: [0, 1] };
      for (let k = 0; k < x.length; k += 1) {
        cells[2 * k] = x[k] / this.colPitchM;
        cells[2 * k + 1] = y[k] / this.rowPitchM;
        const dx = x[k] - foot.origin[0];
        const dy = y[k] - foot.origin[1];
        ap[k] = (dx * foot.anterior[0] + dy * foot.anterior[1]) * 1e3;
        ml[k] = (dx * foot.medial[0] + dy * foot.medial[1]) * 1e3;
      }
      return { cells, ap, ml };
    };
    const measuredCop = cop('measured');
    const simulatedCop = cop('simulated');
    this.measuredCopCells = measuredCop.cells;
    this.simulatedCopCells = simulatedCop.cells;
    const start = this.timesS[0] ?? 0;
    const regions = ['hindfoot', 'midfoot', 'forefoot'].map((name) => ({
      name,
      measuredForceN: s.areaSeries(name, 'measured', 'force_n'),
      simulatedForceN: s.areaSeries(name, 'simulated', 'force_n'),
      measuredAreaCm2: s.areaSeries(name, 'measured', 'contact_area_cm2'),
      simulatedAreaCm2: s.areaSeries(name, 'simulated', 'contact_area_cm2'),
    }));
    this.series = {
      measuredCopSpeedMmS: copSpeedMmS(stanceSeries('cop_x_m', 'measured'), stanceSeries('cop_y_m', 'measured'), this.timesS),
      simulatedCopSpeedMmS: copSpeedMmS(stanceSeries('cop_x_m', 'simulated'), stanceSeries('cop_y_m', 'simulated'), this.timesS),
      regions,
      timeMs: this.timesS.map((/** @type {number} */ t) => (t - start) * 1e3),
      measuredForceN: stanceSeries('force_n', 'measured'),
      simulatedForceN: stanceSeries('force_n', 'simulated'),
      measuredPeakKpa: stanceSeries('peak_kpa', 'measured'),
      simulatedPeakKpa: stanceSeries('peak_kpa', 'simulated'),
      measuredAreaCm2: stanceSeries('contact_area_cm2', 'measured'),
      simulatedAreaCm2: stanceSeries('contact_area_cm2', 'simulated'),
      measuredCopApMm: measuredCop.ap,
      simulatedCopApMm: simulatedCop.ap,
      measuredCopMlMm: measuredCop.ml,
      simulatedCopMlMm: simulatedCop.ml,
    };
  }

  /** The foot's anterior direction in grid cells (for drawing toes up). @returns {[number, number]} */
  anteriorCells() {
    if (this.foot !== null) {
      return [this.foot.anterior[0] / this.colPitchM, this.foot.anterior[1] / this.rowPitchM];
    }
    return this.cols >= this.rows ? [1, 0] : [0, -1];
  }

  /** The foot's medial direction in grid cells, or null without a foot frame. @returns {[number, number] | null} */
  medialCells() {
    if (this.foot === null) return null;
    return [this.foot.medial[0] / this.colPitchM, this.foot.medial[1] / this.rowPitchM];
  }

  /**
   * Frame `k` of the stance for the maps: views over wasm memory, valid until the next call
   * that may allocate in wasm (draw them at once). The same object is refilled on every call,
   * so scrubbing allocates nothing but the two views.
   * @param {number} k stance frame
   * @returns {import('./maps.js').MapFrame}
   */
  frame(k) {
    const f = this.first + k;
    const frame = this.current;
    frame.measured = this.session.measuredFrameView(f);
    frame.simulated = this.session.simulatedFrameView(f);
    frame.measuredCopCells = this.measuredCopCells;
    frame.simulatedCopCells = this.simulatedCopCells;
    frame.frame = k;
    return frame;
  }

  /**
   * The whole-stance peak picture for the maps: each cell's largest pressure over the stance's
   * frames, measured and simulated (kPa, copies made once per model), with the whole CoP path.
   * @returns {import('./maps.js').MapFrame}
   */
  peakFrame() {
    if (this.peaks === null) {
      const cells = this.rows * this.cols;
      const measured = new Float32Array(cells);
      const simulated = new Float32Array(cells);
      for (let k = 0; k < this.frameCount; k += 1) {
        // Views allocate nothing in wasm memory: both stay valid through the loop body.
        const m = this.session.measuredFrameView(this.first + k);
        const sim = this.session.simulatedFrameView(this.first + k);
        for (let i = 0; i < cells; i += 1) {
          if (m[i] > measured[i]) measured[i] = m[i];
          if (sim[i] > simulated[i]) simulated[i] = sim[i];
        }
      }
      this.peaks = { measured, simulated };
    }
    return {
      measured: this.peaks.measured,
      simulated: this.peaks.simulated,
      kpaPerUnit: 1,
      measuredCopCells: this.measuredCopCells,
      simulatedCopCells: this.simulatedCopCells,
      frame: this.frameCount - 1,
    };
  }

  /**
   * Re-simulates with another model; on an error the previous model and results stay.
   * @param {object} model ModelConfig
   */
  setModel(model) {
    this.session.setModel(model);
    this.options = { ...this.options, model };
    this.refresh();
  }

  /**
   * Re-simulates with another model in a worker (web/simulator.js) and then takes its maps:
   * the page's thread only compares and redraws. Resolves to the worker's simulation time
   * and the time taken here to compare and re-read the results (ms); rejects with `Superseded` when a newer model or `cancelSimulation()` comes first, or
   * with the module's error, and then the previous model and results stay.
   * @param {object} model ModelConfig
   * @returns {Promise<{ workerMs: number, adoptMs: number }>}
   */
  async setModelInBackground(model) {
    this.simulator ??= new BackgroundSimulator({
      bytes: this.bytes,
      fileName: this.fileName,
      importOptions: this.options.importOptions,
      kinetics: this.options.kinetics ?? [],
      options: {
        stance: this.stanceIndex,
        ...(this.options.drive === undefined ? {} : { drive: this.options.drive }),
        ...(this.options.side === undefined ? {} : { side: this.options.side }),
      },
    });
    const { framesPa, ms } = await this.simulator.simulate(model);
    const start = performance.now();
    this.session.adoptSimulation(model, framesPa);
    this.options = { ...this.options, model };
    let adoptMs = performance.now() - start;
    // Re-reading the results in a task of its own keeps each task short.
    await new Promise((resolve) => setTimeout(resolve, 0));
    if (this.closed) throw new Superseded();
    const reread = performance.now();
    this.refresh();
    adoptMs += performance.now() - reread;
    return { workerMs: ms, adoptMs };
  }

  /** Drops a background simulation in progress (the previous model stays). */
  cancelSimulation() {
    this.simulator?.cancel();
  }

  /** The whole results document (the CLI's `compare --json`) when the module gives it. */
  resultsJson() {
    const s = /** @type {any} */ (this.session);
    if (typeof s.resultsJson === 'function') return String(s.resultsJson());
    return JSON.stringify(
      {
        trial: this.fileName,
        info: this.info,
        model: this.model,
        model_name: this.modelName,
        drive: this.drive,
        registration: this.registration,
        stance_index: this.stanceIndex,
        instants: this.instants,
        comparison: this.statistics,
        series: Object.fromEntries(
          Object.entries(this.series).map(([key, values]) => [key, Array.isArray(values) ? values : Array.from(/** @type {ArrayLike<number>} */ (values))]),
        ),
      },
      null,
      1,
    );
  }

  free() {
    this.closed = true;
    this.simulator?.dispose();
    this.simulator = null;
    this.session.free();
  }
}

/**
 * The 99th percentile of |simulated - measured| over the cells of the stance's frames where
 * either map is loaded, kPa: the end of the difference scale that a few extreme cells do not
 * set (they are drawn at full colour).
 * @param {Session} session
 * @param {number} first
 * @param {number} frames
 * @param {number} cells
 */
export function typicalAbsDifference(session, first, frames, cells) {
  // A typed array and its numeric sort: a few ms for a stance of 60 frames x 3000 cells.
  const magnitudes = new Float32Array(frames * cells);
  let n = 0;
  for (let k = 0; k < frames; k += 1) {
    const d = session.differenceFrameView(first + k);
    for (let i = 0; i < cells; i += 1) {
      if (d[i] !== 0) {
        magnitudes[n] = Math.abs(d[i]);
        n += 1;
      }
    }
  }
  if (n === 0) return 0;
  const loaded = magnitudes.subarray(0, n).sort();
  return loaded[Math.floor(0.99 * (n - 1))];
}

/**
 * The CoP's speed over the plate, mm/s, by central differences (one-sided at the ends and
 * next to a frame without a CoP); NaN where it cannot be taken.
 * @param {ArrayLike<number>} x m
 * @param {ArrayLike<number>} y m
 * @param {ArrayLike<number>} t s
 * @returns {Float64Array}
 */
export function copSpeedMmS(x, y, t) {
  const n = x.length;
  const out = new Float64Array(n).fill(Number.NaN);
  const ok = (/** @type {number} */ k) => k >= 0 && k < n && Number.isFinite(x[k]) && Number.isFinite(y[k]) && Number.isFinite(t[k]);
  for (let k = 0; k < n; k += 1) {
    if (!ok(k)) continue;
    const a = ok(k - 1) ? k - 1 : k;
    const b = ok(k + 1) ? k + 1 : k;
    const dt = t[b] - t[a];
    if (a === b || !(dt > 0)) continue;
    out[k] = (Math.hypot(x[b] - x[a], y[b] - y[a]) / dt) * 1e3;
  }
  return out;
}

/** @returns {import('./charts.js').StanceSeries} */
function emptySeries() {
  const none = new Float64Array(0);
  return {
    timeMs: none,
    measuredForceN: none,
    simulatedForceN: none,
    measuredPeakKpa: none,
    simulatedPeakKpa: none,
    measuredAreaCm2: none,
    simulatedAreaCm2: none,
    measuredCopApMm: none,
    simulatedCopApMm: none,
    measuredCopMlMm: none,
    simulatedCopMlMm: none,
  };
}

/**
 * The foot frame in the grid frame when the module exposes it (`footFrame()`), else null.
 * @param {Session} session
 * @returns {FootAxes | null}
 */
function readFootAxes(session) {
  const s = /** @type {any} */ (session);
  if (typeof s.footFrame !== 'function') return null;
  const frame = s.footFrame();
  const pick = (/** @type {unknown} */ v) =>
    Array.isArray(v) && v.length >= 2 && v.every(Number.isFinite) ? /** @type {[number, number]} */ ([v[0], v[1]]) : null;
  const origin = pick(frame?.origin_m);
  const anterior = pick(frame?.anterior);
  const medial = pick(frame?.medial);
  return origin && anterior && medial ? { origin, anterior, medial } : null;
}
