// Embedding the stancelab module in another page: load the wasm, read a trial from bytes,
// compare it with a model, draw one map from a view over wasm memory, show seed 000's
// whole-foot peak errors at the four instants, and re-run when the stiffness changes.

import init, { Session, Trial, version } from '../../pkg/stancelab_wasm.js';

/** @param {string} id */
const byId = (id) => /** @type {HTMLElement} */ (document.getElementById(id));

/** @type {Session | null} */
let session = null;

/** Draws the measured map at midstance in grey (white = 0, black = the session's max). */
function drawMidstance() {
  if (session === null) return;
  const canvas = /** @type {HTMLCanvasElement} */ (byId('map'));
  const ms = session.instants().find((/** @type {{ name: string }} */ i) => i.name === 'MS');
  const maxKpa = session.maxKpa();
  const { rows, cols } = session;
  canvas.width = cols;
  canvas.height = rows;
  canvas.style.width = `${cols * 6}px`;
  canvas.style.height = `${rows * 6}px`;
  const image = new ImageData(cols, rows);
  // A view over wasm memory: read it at once, before any other call into the module.
  const kpa = session.measuredFrameView(ms.frame);
  for (let cell = 0; cell < kpa.length; cell += 1) {
    const grey = 255 - Math.round(255 * Math.min(1, kpa[cell] / maxKpa));
    image.data.set([grey, grey, grey, 255], cell * 4);
  }
  /** @type {CanvasRenderingContext2D} */ (canvas.getContext('2d')).putImageData(image, 0, 0);
  byId('max').textContent = maxKpa.toFixed(0);
}

/** Fills the table with the whole-foot rows of `statistics()`. */
function showStatistics() {
  if (session === null) return;
  const stats = session.statistics();
  const body = /** @type {HTMLTableSectionElement} */ (byId('stats').querySelector('tbody'));
  body.replaceChildren();
  for (const row of stats.instants.filter((/** @type {any} */ r) => r.area_name === 'foot')) {
    const tr = body.insertRow();
    tr.dataset.instant = row.instant;
    const cells = [row.instant, row.measured_peak_kpa.toFixed(1), row.simulated_peak_kpa.toFixed(1),
      row.peak_error_pct === null ? '–' : row.peak_error_pct.toFixed(1)];
    for (const text of cells) tr.insertCell().textContent = text;
  }
  /** @type {any} */ (window).embedded = { statistics: stats, maxKpa: session.maxKpa(), model: session.model() };
}

/** @param {() => void} step */
function attempt(step) {
  try {
    step();
    byId('error').textContent = '';
    document.body.dataset.state = 'ready';
  } catch (error) {
    // The module's message names the file and the fix; the open trial stays open.
    byId('error').textContent = error instanceof Error ? error.message : String(error);
    document.body.dataset.state = 'error';
  }
}

/**
 * @param {Uint8Array} bytes
 * @param {string} name
 */
function open(bytes, name) {
  attempt(() => {
    const trial = Trial.fromBytes(bytes, name);
    /** @type {Session} */
    let opened;
    try {
      opened = new Session(trial, { model: model() });
    } finally {
      trial.free(); // the session keeps what it needs
    }
    session?.free();
    session = opened;
    drawMidstance();
    showStatistics();
  });
}

function model() {
  const k = Number(/** @type {HTMLInputElement} */ (byId('stiffness')).value);
  return { law: { kind: 'linear', stiffness_pa_per_m: k, dissipation_s_per_m: 0 } };
}

await init();
byId('version').textContent = `(module ${version()})`;
document.body.dataset.state = 'idle';
byId('file').addEventListener('change', async (event) => {
  const file = /** @type {HTMLInputElement} */ (event.target).files?.[0];
  if (file) open(new Uint8Array(await file.arrayBuffer()), file.name);
});
byId('stiffness').addEventListener('change', () => {
  if (session === null) return;
  const s = session;
  attempt(() => {
    s.setModel(model());
    drawMidstance();
    showStatistics();
  });
});
