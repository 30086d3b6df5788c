// Entry point of the viewer: loads the wasm package, wires the views (one module each:
// loader, timeline, maps, legend, model panel, statistics, charts, export, tabs) to the open
// trial, and opens the first shipped example.

import init, * as wasm from '../pkg/stancelab_wasm.js';
import { Charts } from './charts.js';
import { canvasPng, download, seriesCsv, stem } from './export.js';
import { drawLegend, niceLimitKpa, niceMaxKpa } from './legend.js';
import { EXAMPLES, Loader } from './loader.js';
import { MapsView, SingleMap } from './maps.js';
import { ModelPanel } from './model_panel.js';
import { StanceSession } from './session.js';
import { Superseded } from './simulator.js';

/**
 * The positive number typed in `input`, or null (empty, not a number, zero or negative).
 * @param {HTMLInputElement} input
 */
function positive(input) {
  const v = Number(input.value);
  return input.value.trim() !== '' && Number.isFinite(v) && v > 0 ? v : null;
}

/** Resolves in a later task, so that the browser can paint and handle input in between. */
const nextTask = () => new Promise((resolve) => setTimeout(resolve, 0));
import { showRegionTable, showStatistics, statisticsCsv } from './stats_table.js';
import { setUpTabs } from './tabs.js';
import { Timeline } from './timeline.js';

/** Longest side of a map on screen, CSS pixels (three maps and the legend fit 1000 px). */
const MAP_LONG_SIDE_PX = 420;

/**
 * @template {HTMLElement} T
 * @param {string} id
 * @param {new (...args: any[]) => T} type
 * @returns {T}
 */
function element(id, type) {
  const found = document.getElementById(id);
  if (!(found instanceof type)) throw new Error(`the page has no ${type.name} #${id}`);
  return found;
}
const byId = (/** @type {string} */ id) => element(id, HTMLElement);
const canvas = (/** @type {string} */ id) => element(id, HTMLCanvasElement);

/**
 * `model` without its personal relief and outline (one foot's shape; the same object when it
 * has neither).
 * @param {object | undefined} model
 * @returns {object | undefined}
 */
function withoutPersonalShape(model) {
  if (model === undefined || !('relief' in model || 'outline' in model)) return model;
  const copy = /** @type {Record<string, unknown>} */ ({ ...model });
  delete copy.relief;
  delete copy.outline;
  return copy;
}

/**
 * Where medial and lateral are on the maps: from the foot frame's medial direction through
 * the maps' transform, else from the side (seen from above with the toes up, a right foot's
 * medial side is on the left).
 * @param {string} side
 * @param {DOMMatrix} matrix grid cells to canvas pixels
 * @param {[number, number] | null} medialCells
 */
export function orientationText(side, matrix, medialCells) {
  let medialLeft = side !== 'left';
  if (medialCells !== null) {
    const o = matrix.transformPoint({ x: 0, y: 0 });
    const m = matrix.transformPoint({ x: medialCells[0], y: medialCells[1] });
    if (Math.abs(m.x - o.x) > 1e-9) medialLeft = m.x < o.x;
  }
  const [medial, lateral] = medialLeft ? ['left', 'right'] : ['right', 'left'];
  return `Seen from above, toes up, heel down; ${side} foot: medial on the ${medial}, lateral on the ${lateral}.`;
}

/** The page's state and views; `window.stancelab` in the page, for tests and the benchmark. */
class Viewer {
  constructor() {
    /** @type {StanceSession | null} */
    this.session = null;
    this.frame = 0;
    /** Where the last model change's time went, ms (the benchmark reads it). */
    this.lastApplyMs = { simulateAndCompare: 0, redraw: 0, total: 0, workerMs: 0, adoptMs: 0 };
    this.maps = new MapsView(
      { measured: canvas('map-measured'), simulated: canvas('map-simulated'), difference: canvas('map-difference') },
      (cell) => this.showHover(cell),
    );
    this.timeline = new Timeline(
      {
        slider: element('frame', HTMLInputElement),
        play: element('play', HTMLButtonElement),
        speed: element('speed', HTMLSelectElement),
        timeMs: byId('time-ms'),
        percent: byId('time-percent'),
        frameLabel: byId('frame-label'),
        instants: byId('instants'),
      },
      (frame) => this.drawFrame(frame),
    );
    this.charts = new Charts(byId('charts'), (frame) => this.timeline.seek(frame));
    this.modelPanel = new ModelPanel(element('model-form', HTMLFormElement), byId('model-status'), {
      defaultModel: (kind) => wasm.defaultModel(kind),
      apply: async (model) => this.applyModelInBackground(model),
      cancel: () => this.session?.cancelSimulation(),
    }, { undo: element('model-undo', HTMLButtonElement), reset: element('model-default', HTMLButtonElement) });
    this.loader = new Loader(
      {
        file: element('file', HTMLInputElement),
        example: element('example', HTMLSelectElement),
        openExample: element('open-example', HTMLButtonElement),
        dropZone: byId('drop-zone'),
        npyForm: element('npy-form', HTMLFormElement),
        npyFile: byId('npy-file'),
        npyCancel: element('npy-cancel', HTMLButtonElement),
        error: byId('load-error'),
      },
      async (bytes, fileName, importOptions) => this.open(bytes, fileName, { importOptions }),
    );
    /** What the maps show: the current frame, or each cell's peak over the stance. */
    this.mapView = 'frame';
    element('map-view', HTMLSelectElement).addEventListener('change', (event) => {
      this.mapView = /** @type {HTMLSelectElement} */ (event.target).value === 'peak' ? 'peak' : 'frame';
      this.redraw();
    });
    const regions = element('regions', HTMLSelectElement);
    regions.addEventListener('change', () => this.showRegions());
    for (const [id, key] of /** @type {const} */ ([['show-peaks', 'showPeaks'], ['show-cop', 'showCop']])) {
      const box = element(id, HTMLInputElement);
      box.addEventListener('change', () => {
        this.maps[key] = box.checked;
        this.redraw();
      });
    }
    this.wireScale();
    /** @type {StanceSession | null} a second trial whose measured map is drawn beside, on the same scale */
    this.second = null;
    this.secondMap = new SingleMap(canvas('map-second'));
    const secondFile = element('second-file', HTMLInputElement);
    secondFile.addEventListener('change', () => {
      const file = secondFile.files?.[0];
      secondFile.value = '';
      if (file !== undefined) void file.arrayBuffer().then((b) => this.openSecond(new Uint8Array(b), file.name));
    });
    element('second-close', HTMLButtonElement).addEventListener('click', () => this.closeSecond());
    const addKinetics = element('add-kinetics', HTMLInputElement);
    addKinetics.addEventListener('change', () => {
      const file = addKinetics.files?.[0];
      addKinetics.value = '';
      if (file !== undefined) void this.addKinetics(file);
    });
    element('drive', HTMLSelectElement).addEventListener('change', (event) => {
      const session = this.session;
      if (session === null) return;
      const value = /** @type {HTMLSelectElement} */ (event.target).value;
      const drive = value === 'force_plate' || value === 'pressure' ? value : undefined;
      void this.open(session.bytes, session.fileName, { ...session.options, drive }).catch((error) => {
        // The trial stays as it was; so does the choice shown.
        element('drive', HTMLSelectElement).value = session.options.drive ?? '';
        this.loader.showError(session.fileName, error);
      });
    });
    element('side', HTMLSelectElement).addEventListener('change', (event) => {
      const session = this.session;
      if (session === null) return;
      const value = /** @type {HTMLSelectElement} */ (event.target).value;
      const side = value === 'left' || value === 'right' ? value : undefined;
      void this.open(session.bytes, session.fileName, { ...session.options, side }).catch((error) => {
        element('side', HTMLSelectElement).value = session.options.side ?? '';
        this.loader.showError(session.fileName, error);
      });
    });
    element('stance', HTMLSelectElement).addEventListener('change', (event) => {
      const session = this.session;
      if (session === null) return;
      const stance = Number(/** @type {HTMLSelectElement} */ (event.target).value);
      void this.open(session.bytes, session.fileName, { ...session.options, stance }).catch((error) =>
        this.loader.showError(session.fileName, error),
      );
    });
    this.wireExports();
    setUpTabs(byId('tabs'), {
      wasm,
      session: () => this.session,
      getTrialBytes: async () => {
        const session = this.session;
        // A copy: a view may transfer it to a worker, which would detach the page's own bytes.
        return session === null ? null : { bytes: session.bytes.slice(), fileName: session.fileName, model: session.model, stance: session.stanceIndex, side: session.options.side, kinetics: (session.options.kinetics ?? []).map((k) => ({ bytes: k.bytes.slice(), fileName: k.fileName })) };
      },
      onModel: (model) => {
        this.modelPanel.show(model);
        this.modelPanel.settled = this.applyModelInBackground(model).then(
          (ms) => {
            this.modelPanel.recordApplied(model);
            this.modelPanel.status.textContent = `Model from another view, simulated and compared in ${Number(ms).toFixed(0)} ms.`;
          },
          (error) => {
            if (error instanceof Error && error.name === 'Superseded') return;
            if (this.session !== null) this.modelPanel.show(this.session.model);
            this.modelPanel.status.textContent = `Not applied, the previous model stays: ${error instanceof Error ? error.message : String(error)}`;
          },
        );
      },
    });
  }

  /**
   * Opens a second trial beside the first: its measured map at the same percentage of stance
   * (or its peak picture), on the same pressure scale. On an error the page shows why and
   * keeps what it had.
   * @param {Uint8Array} bytes
   * @param {string} fileName
   */
  openSecond(bytes, fileName) {
    try {
      const next = StanceSession.open(bytes, fileName, {});
      this.second?.free();
      this.second = next;
      const cellPx = Math.max(2, MAP_LONG_SIDE_PX / Math.max(next.rows, next.cols));
      this.secondMap.setGrid({ rows: next.rows, cols: next.cols, anteriorCells: next.anteriorCells() }, cellPx);
      element('second-figure', HTMLElement).hidden = false;
      element('second-close', HTMLButtonElement).hidden = false;
      byId('load-error').hidden = true;
      this.showScale();
    } catch (error) {
      this.loader.showError(fileName, error);
    }
  }

  closeSecond() {
    this.second?.free();
    this.second = null;
    element('second-figure', HTMLElement).hidden = true;
    element('second-close', HTMLButtonElement).hidden = true;
    this.showScale();
  }

  /** Draws the second trial's measured map at the first's percentage of stance. */
  drawSecond() {
    const second = this.second;
    const session = this.session;
    if (second === null || session === null) return;
    const fraction = session.frameCount > 1 ? this.frame / (session.frameCount - 1) : 0;
    const k = Math.round(fraction * (second.frameCount - 1));
    const values = this.mapView === 'peak' ? second.peakFrame().measured : second.frame(k).measured;
    this.secondMap.draw(values, 1, this.maps.maxKpa, this.maps.thresholdKpa);
    const when = this.mapView === 'peak' ? 'each cell’s peak over the stance' : `stance frame ${k} (${(100 * fraction).toFixed(0)} %)`;
    byId('second-caption').textContent = `${second.fileName}, ${second.side} foot, measured: ${when}`;
  }

  /**
   * Adds a force-plate or marker file to the open trial and reopens it (same stance, drive,
   * side and model); on an error the trial stays as it was and the error is shown.
   * @param {File} file
   */
  async addKinetics(file) {
    const session = this.session;
    if (session === null) return;
    const bytes = new Uint8Array(await file.arrayBuffer());
    const kinetics = [...(session.options.kinetics ?? []), { bytes, fileName: file.name }];
    try {
      await this.open(session.bytes, session.fileName, { ...session.options, kinetics });
      byId('load-error').hidden = true;
    } catch (error) {
      this.loader.showError(file.name, error);
    }
  }

  /**
   * Opens a trial; on an error throws and keeps the open one.
   * @param {Uint8Array} bytes
   * @param {string} fileName
   * @param {import('./session.js').OpenOptions} options
   */
  async open(bytes, fileName, options) {
    const previous = this.session;
    // Another stance or drive of the open file keeps its model (the options carry it). A new
    // trial starts from the default model unless "keep this model" is ticked, and then without
    // the personal relief and outline, which are one foot's shape.
    const keep = element('keep-model', HTMLInputElement).checked;
    const model = keep ? withoutPersonalShape(previous?.options.model) : undefined;
    const next = StanceSession.open(bytes, fileName, { model, ...options });
    this.modelPanel.cancel(); // a change waiting for the old trial is not for this one
    this.session?.free();
    this.session = next;
    byId('trial-file').textContent = fileName;
    byId('trial-format').textContent = String(next.info?.format ?? '–');
    const plates = next.info?.force_plates?.length ?? 0;
    const markers = next.info?.markers?.count ?? 0;
    const added = (next.options.kinetics ?? []).map((k) => k.fileName);
    byId('trial-kinetics').textContent =
      `${plates} force plate${plates === 1 ? '' : 's'}, ${markers} marker${markers === 1 ? '' : 's'}${added.length > 0 ? ` (added: ${added.join(', ')})` : ''}`;
    byId('trial-side').textContent = next.side;
    byId('trial-drive').textContent = next.drive === 'force_plate' ? 'force plate (load-driven)' : 'pressure total load and centre (load-driven)';
    byId('trial-registration').textContent = next.registration;
    const stance = element('stance', HTMLSelectElement);
    stance.replaceChildren(
      ...next.stances.map((s, i) => {
        // The trial's footprints (one per stance of each foot) say which foot; the stances when
        // the module's summary has none.
        const foot = next.info?.footprints?.[i];
        const side = foot ? `${foot.side}${foot.shared_plate ? ' (plate shared)' : ''}, ` : '';
        return new Option(`${i + 1}: ${side}${(s.start_s * 1e3).toFixed(0)}–${(s.end_s * 1e3).toFixed(0)} ms${s.complete ? '' : ' (incomplete)'}`, String(i));
      }),
    );
    stance.value = String(next.stanceIndex);
    element('drive', HTMLSelectElement).value = next.options.drive ?? '';
    element('side', HTMLSelectElement).value = next.options.side ?? '';
    byId('notes').replaceChildren(
      ...next.notes.map((note) => {
        const li = document.createElement('li');
        li.textContent = note;
        return li;
      }),
    );
    this.frame = 0; // the previous trial's frame may not exist in this one
    const cellPx = Math.max(2, MAP_LONG_SIDE_PX / Math.max(next.rows, next.cols));
    this.maps.setGrid({ rows: next.rows, cols: next.cols, anteriorCells: next.anteriorCells() }, cellPx);
    byId('orientation').textContent = orientationText(next.side, this.maps.matrix, next.medialCells());
    this.showRegions();
    this.modelPanel.show(next.model);
    this.modelPanel.recordApplied(next.model, previous?.fileName !== fileName);
    this.showResults();
    this.timeline.setStance(next.timesS, next.instants);
    const ms = next.instants.find((i) => i.name === 'MS');
    this.timeline.seek(ms?.frame ?? 0);
  }

  /**
   * Re-simulates the open trial with `model` in a worker, then compares and redraws here;
   * resolves to the time from the request to the redraw (ms). Rejects with `Superseded` when a
   * newer model or another trial came first, or with the module's error; the shown model and
   * results stay then.
   * @param {object} model
   */
  async applyModelInBackground(model) {
    const session = this.session;
    if (session === null) throw new Error('no trial is open');
    const start = performance.now();
    const { workerMs, adoptMs } = await session.setModelInBackground(model);
    const adopted = performance.now();
    // Tables and charts, then the maps, each in a task of its own: no single long task.
    await nextTask();
    if (this.session !== session) throw new Superseded();
    this.showResults(true);
    await nextTask();
    if (this.session !== session) throw new Superseded();
    this.redraw();
    const end = performance.now();
    this.lastApplyMs = { simulateAndCompare: adopted - start, redraw: end - adopted, total: end - start, workerMs, adoptMs };
    return end - start;
  }

  /**
   * Re-simulates the open trial with `model` on this thread, redraws, and returns the time
   * taken (ms): the benchmark's measure of the whole path.
   * @param {object} model
   */
  applyModel(model) {
    const session = this.session;
    if (session === null) throw new Error('no trial is open');
    const start = performance.now();
    session.setModel(model);
    const simulated = performance.now();
    this.showResults();
    this.redraw();
    const end = performance.now();
    this.lastApplyMs = { simulateAndCompare: simulated - start, redraw: end - simulated, total: end - start, workerMs: 0, adoptMs: 0 };
    return end - start;
  }

  /**
   * The map scale controls: each scale follows the results until it is typed or locked; the
   * display threshold hides low cells; the clinical threshold outlines cells above it.
   */
  wireScale() {
    const top = element('scale-max', HTMLInputElement);
    const topLock = element('scale-lock', HTMLInputElement);
    const diff = element('difference-max', HTMLInputElement);
    const diffLock = element('difference-lock', HTMLInputElement);
    top.addEventListener('input', () => {
      if (positive(top) === null) return;
      topLock.checked = true;
      this.showScale();
    });
    diff.addEventListener('input', () => {
      if (positive(diff) === null) return;
      diffLock.checked = true;
      this.showScale();
    });
    for (const box of [topLock, diffLock]) box.addEventListener('change', () => this.showScale());
    const threshold = element('display-threshold', HTMLInputElement);
    threshold.addEventListener('input', () => {
      const v = Number(threshold.value);
      if (threshold.value.trim() === '' || !Number.isFinite(v) || v < 0) return;
      this.maps.thresholdKpa = v;
      this.redraw();
    });
    const clinical = element('clinical-threshold', HTMLInputElement);
    const showClinical = element('show-clinical', HTMLInputElement);
    const setClinical = () => {
      const v = positive(clinical);
      this.maps.clinicalKpa = showClinical.checked && v !== null ? v : null;
      this.redraw();
    };
    clinical.addEventListener('input', setClinical);
    showClinical.addEventListener('change', setClinical);
  }

  /** The two colour scales: locked ones as typed, the others from the results; then the legend. */
  showScale() {
    const session = this.session;
    if (session === null) return;
    const top = element('scale-max', HTMLInputElement);
    const diff = element('difference-max', HTMLInputElement);
    const lockedTop = element('scale-lock', HTMLInputElement).checked ? positive(top) : null;
    const lockedDiff = element('difference-lock', HTMLInputElement).checked ? positive(diff) : null;
    // With a second trial beside, the automatic scale covers both.
    this.maps.maxKpa = lockedTop ?? niceMaxKpa(Math.max(session.maxKpa, this.second?.maxKpa ?? 0));
    // The difference scale ends at 99 % of the differences (rounded up), not at the largest,
    // so that typical errors of tens of kPa show; larger ones are drawn at full colour.
    this.maps.differenceLimitKpa = lockedDiff ?? niceLimitKpa(session.typicalAbsDifferenceKpa);
    if (lockedTop === null) top.value = String(this.maps.maxKpa);
    if (lockedDiff === null) diff.value = String(this.maps.differenceLimitKpa);
    drawLegend(
      {
        pressure: canvas('legend-pressure'),
        pressureTicks: byId('legend-pressure-ticks'),
        difference: canvas('legend-difference'),
        differenceTicks: byId('legend-difference-ticks'),
      },
      this.maps.maxKpa,
      this.maps.differenceLimitKpa,
    );
    this.redraw();
  }

  /**
   * Scale, legend, statistics and charts of the current results; with `chartsLater`, the
   * charts in a later task (the background path keeps its tasks short).
   * @param {boolean} [chartsLater]
   */
  showResults(chartsLater = false) {
    const session = this.session;
    if (session === null) return;
    this.showScale();
    showStatistics(
      element('stats-table', HTMLTableElement),
      byId('stats-summary'),
      session.statistics,
      (frame) => this.timeline.seek(frame - session.first),
      { first: session.first, drive: session.drive },
    );
    showRegionTable(element('regions-table', HTMLTableElement), session.statistics);
    const charts = () => {
      if (this.session !== session) return;
      this.charts.setSeries(session.series);
      this.charts.setFrame(this.frame);
    };
    if (chartsLater) setTimeout(charts, 0);
    else charts();
  }

  showRegions() {
    const scheme = element('regions', HTMLSelectElement).value;
    this.maps.setRegions(this.session?.regions[scheme] ?? null);
    this.redraw();
  }

  redraw() {
    this.drawFrame(this.frame);
  }

  /** The scrubbing path: three maps and the chart cursors. @param {number} frame stance frame */
  drawFrame(frame) {
    const session = this.session;
    if (session === null) return;
    this.frame = frame;
    this.maps.draw(this.mapFrame(session, frame));
    this.drawSecond();
    this.charts.setFrame(frame);
  }

  /**
   * The maps' values: stance frame `frame`, or the whole-stance peak picture.
   * @param {StanceSession} session
   * @param {number} frame
   */
  mapFrame(session, frame) {
    return this.mapView === 'peak' ? session.peakFrame() : session.frame(frame);
  }

  /** @param {{ row: number, col: number } | null} cell */
  showHover(cell) {
    const hover = byId('hover');
    const session = this.session;
    if (cell === null || session === null) {
      hover.textContent = 'Point at a map, or focus one and use the arrow keys, for a cell’s values.';
      return;
    }
    const index = cell.row * session.cols + cell.col;
    const { measured, simulated } = this.mapFrame(session, this.frame);
    const m = measured[index];
    const s = simulated[index];
    const region = (/** @type {string} */ scheme) => {
      const { labels, names } = session.regions[scheme];
      const label = labels[index];
      return label > 0 ? names[label - 1] : 'outside';
    };
    const what = this.mapView === 'peak' ? ' (peak over the stance)' : '';
    hover.textContent = `row ${cell.row}, column ${cell.col}${what}: measured ${m.toFixed(1)} kPa, simulated ${s.toFixed(1)} kPa, difference ${(s - m).toFixed(1)} kPa; region ${region('subarea')} (${region('fine')})`;
  }

  wireExports() {
    const name = () => stem(this.session?.fileName ?? 'trial');
    element('export-png', HTMLButtonElement).addEventListener('click', async () => {
      const tickTexts = (/** @type {string} */ id) => [...byId(id).children].map((t) => t.textContent ?? '');
      const legends = [
        { canvas: canvas('legend-pressure'), ticks: tickTexts('legend-pressure-ticks'), title: 'pressure' },
        { canvas: canvas('legend-difference'), ticks: tickTexts('legend-difference-ticks'), title: 'difference' },
      ];
      download(await canvasPng(this.maps.composite(this.reportLines(), legends)), `${name()}_maps_frame${this.frame}.png`);
    });
    const commented = () => this.reportLines().map((line) => `# ${line}\n`).join('');
    element('export-stats-csv', HTMLButtonElement).addEventListener('click', () => {
      if (this.session === null) return;
      download(new Blob([commented() + statisticsCsv(this.session.statistics)], { type: 'text/csv' }), `${name()}_statistics.csv`);
    });
    element('export-series-csv', HTMLButtonElement).addEventListener('click', () => {
      if (this.session === null) return;
      download(new Blob([commented() + this.seriesCsv()], { type: 'text/csv' }), `${name()}_series.csv`);
    });
    element('export-json', HTMLButtonElement).addEventListener('click', () => {
      if (this.session === null) return;
      download(new Blob([this.session.resultsJson()], { type: 'application/json' }), `${name()}_results.json`);
    });
  }

  /**
   * What a saved figure or table is of, a line each: the trial, stance and side, the time
   * shown, the model, the scales; the CSVs carry them as `#` comment lines.
   * @returns {string[]}
   */
  reportLines() {
    const session = this.session;
    if (session === null) return [];
    const stance = session.stances[session.stanceIndex];
    const t = session.timesS[this.frame] ?? 0;
    const start = session.timesS[0] ?? 0;
    const law = session.model?.law ?? {};
    const k = typeof law.stiffness_pa_per_m === 'number' ? `, k ${(law.stiffness_pa_per_m / 1e6).toPrecision(4)} MPa/m` : '';
    const c = typeof law.dissipation_s_per_m === 'number' ? `, c ${law.dissipation_s_per_m.toPrecision(3)} s/m` : '';
    const shape = [session.model?.relief ? 'personal relief' : '', session.model?.outline ? 'personal outline' : ''].filter(Boolean).join(', ');
    const shown = this.mapView === 'peak' ? 'maps: each cell’s peak over the stance' : `frame ${this.frame} of ${session.frameCount} (${((t - start) * 1e3).toFixed(0)} ms, ${session.frameCount > 1 ? ((100 * this.frame) / (session.frameCount - 1)).toFixed(1) : '0.0'} % of stance)`;
    return [
      `stancelab ${wasm.version()}: trial ${session.fileName}, stance ${session.stanceIndex + 1}${stance ? ` (${(stance.start_s * 1e3).toFixed(0)}-${(stance.end_s * 1e3).toFixed(0)} ms)` : ''}, ${session.side} foot, loads from ${session.drive === 'force_plate' ? 'the force plate' : 'the pressure maps'}`,
      `${shown}; model ${session.modelName}${k}${c}${shape ? `, ${shape}` : ''}`,
      `pressure scale 0-${this.maps.maxKpa} kPa, difference ±${this.maps.differenceLimitKpa} kPa (simulated − measured); exported ${new Date().toISOString()}`,
    ];
  }

  /** The chart series as CSV, snake_case headers with units. */
  seriesCsv() {
    const s = this.session?.series;
    if (s === undefined) return '';
    return seriesCsv({
      time_ms: s.timeMs,
      measured_force_n: s.measuredForceN,
      simulated_force_n: s.simulatedForceN,
      measured_peak_kpa: s.measuredPeakKpa,
      simulated_peak_kpa: s.simulatedPeakKpa,
      measured_contact_area_cm2: s.measuredAreaCm2,
      simulated_contact_area_cm2: s.simulatedAreaCm2,
      measured_cop_ap_mm: s.measuredCopApMm,
      simulated_cop_ap_mm: s.simulatedCopApMm,
      measured_cop_ml_mm: s.measuredCopMlMm,
      simulated_cop_ml_mm: s.simulatedCopMlMm,
      ...(s.measuredCopSpeedMmS && s.simulatedCopSpeedMmS
        ? { measured_cop_speed_mm_s: s.measuredCopSpeedMmS, simulated_cop_speed_mm_s: s.simulatedCopSpeedMmS }
        : {}),
      ...Object.fromEntries(
        (s.regions ?? []).flatMap((r) => [
          [`measured_${r.name}_force_n`, r.measuredForceN],
          [`simulated_${r.name}_force_n`, r.simulatedForceN],
          [`measured_${r.name}_contact_area_cm2`, r.measuredAreaCm2],
          [`simulated_${r.name}_contact_area_cm2`, r.simulatedAreaCm2],
        ]),
      ),
    });
  }
}

async function main() {
  await init(); // fetches ../pkg/stancelab_wasm_bg.wasm next to the JS module
  byId('version').textContent = wasm.version();
  const viewer = new Viewer();
  /** @type {any} */ (window).stancelab = { viewer, wasm };
  await viewer.loader.openUrl(EXAMPLES[0].url);
  if (viewer.session === null) throw new Error(byId('load-error').textContent ?? 'the example did not open');
  byId('status').textContent = 'Ready.';
  document.body.dataset.state = 'ready';
}

main().catch((/** @type {unknown} */ error) => {
  document.body.dataset.state = 'error';
  byId('status').textContent = `Could not start: ${error instanceof Error ? error.message : String(error)}`;
  console.error(error);
});
