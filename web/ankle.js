// The Ankle view (seed 002): talar cartilage pressure over stance from the EDEM and DEM solvers
// (crates/wasm/src/ankle.rs). A plan view of the talar triangles coloured with viridis (anterior
// up, medial right), a scrubber over the stance points, EDEM vs DEM contact-area curves with
// uPlot (paper Fig. 5), and the peak-pressure sensitivity surface (Fig. 7) computed in
// ankle_worker.js with progress. Pressure rows cross the boundary once per scrub as one
// Float32Array; the triangles' projected corners are computed once.

import uPlot from 'uplot';
import { VIRIDIS, TABLE_SIZE } from './pressure_map.js';

const EDEM_COLOUR = '#d55e00';
const DEM_COLOUR = '#0072b2';

/**
 * @typedef {object} AnkleStanceLike
 * @property {() => number} points
 * @property {() => number} triangles
 * @property {(model: string) => string} summariesJson
 * @property {(model: string) => Float64Array} contactAreasM2
 * @property {() => Float64Array} stancePercent
 * @property {(model: string, point: number) => Float32Array} pressurePa
 * @property {() => Float64Array} talusPositionsM
 * @property {() => Uint32Array} talusTriangles
 * @property {() => void} free
 */

/**
 * @typedef {object} AnkleWasm
 * @property {new (options: string) => AnkleStanceLike} AnkleStance
 */

/**
 * Projects the talar triangles to canvas pixels: anterior (+x) up, medial (+y) right.
 * @param {Float64Array} positions @param {Uint32Array} triangles @param {number} size pixels
 * @returns {Float32Array} 6 numbers per triangle (x0, y0, x1, y1, x2, y2)
 */
export function planView(positions, triangles, size) {
  let minX = Infinity, maxX = -Infinity, minY = Infinity, maxY = -Infinity;
  for (let i = 0; i < positions.length; i += 3) {
    minX = Math.min(minX, positions[i]);
    maxX = Math.max(maxX, positions[i]);
    minY = Math.min(minY, positions[i + 1]);
    maxY = Math.max(maxY, positions[i + 1]);
  }
  const scale = (0.92 * size) / Math.max(maxX - minX, maxY - minY, 1e-9);
  const cx = (minX + maxX) / 2;
  const cy = (minY + maxY) / 2;
  const out = new Float32Array((triangles.length / 3) * 6);
  for (let t = 0; t < triangles.length; t += 1) {
    const v = triangles[t] * 3;
    out[t * 2] = size / 2 + (positions[v + 1] - cy) * scale;
    out[t * 2 + 1] = size / 2 - (positions[v] - cx) * scale;
  }
  return out;
}

/**
 * Draws one pressure row on the plan view.
 * @param {CanvasRenderingContext2D} ctx @param {Float32Array} corners from planView
 * @param {Float32Array} pressurePa @param {number} maxPa top of the colour scale
 */
export function drawTalus(ctx, corners, pressurePa, maxPa) {
  ctx.clearRect(0, 0, ctx.canvas.width, ctx.canvas.height);
  for (let t = 0; t < pressurePa.length; t += 1) {
    const p = pressurePa[t];
    const k = p > 0 ? Math.min(TABLE_SIZE - 1, Math.floor((p / maxPa) * (TABLE_SIZE - 1))) : -1;
    ctx.fillStyle = k < 0 ? '#ddd' : `rgb(${VIRIDIS[k * 3]},${VIRIDIS[k * 3 + 1]},${VIRIDIS[k * 3 + 2]})`;
    const c = t * 6;
    ctx.beginPath();
    ctx.moveTo(corners[c], corners[c + 1]);
    ctx.lineTo(corners[c + 2], corners[c + 3]);
    ctx.lineTo(corners[c + 4], corners[c + 5]);
    ctx.closePath();
    ctx.fill();
  }
}

/**
 * Draws a row-major heat map (rows: thresholds, bottom to top; columns: moduli, left to right).
 * @param {CanvasRenderingContext2D} ctx @param {number[]} values @param {number} rows @param {number} cols
 */
export function drawHeatMap(ctx, values, rows, cols) {
  const lo = Math.min(...values);
  const hi = Math.max(...values);
  const w = ctx.canvas.width / cols;
  const h = ctx.canvas.height / rows;
  for (let i = 0; i < rows; i += 1) {
    for (let j = 0; j < cols; j += 1) {
      const t = hi > lo ? (values[i * cols + j] - lo) / (hi - lo) : 0;
      const k = Math.min(TABLE_SIZE - 1, Math.floor(t * (TABLE_SIZE - 1)));
      ctx.fillStyle = `rgb(${VIRIDIS[k * 3]},${VIRIDIS[k * 3 + 1]},${VIRIDIS[k * 3 + 2]})`;
      ctx.fillRect(j * w, (rows - 1 - i) * h, w + 0.5, h + 0.5);
    }
  }
}

/**
 * Paints a vertical viridis ramp, the top colour at the top.
 * @param {HTMLCanvasElement} canvas
 */
function paintRamp(canvas) {
  const ctx = canvas.getContext('2d');
  if (ctx === null) return;
  for (let y = 0; y < canvas.height; y += 1) {
    const k = Math.min(TABLE_SIZE - 1, Math.floor(((canvas.height - 1 - y) / Math.max(1, canvas.height - 1)) * (TABLE_SIZE - 1)));
    ctx.fillStyle = `rgb(${VIRIDIS[k * 3]},${VIRIDIS[k * 3 + 1]},${VIRIDIS[k * 3 + 2]})`;
    ctx.fillRect(0, y, canvas.width, 1);
  }
}

/**
 * Tick labels of a ramp, top to bottom.
 * @param {HTMLElement} box
 * @param {string[]} labels
 */
function ticks(box, labels) {
  box.replaceChildren(
    ...labels.map((text) => {
      const span = document.createElement('span');
      span.textContent = text;
      return span;
    }),
  );
}

/**
 * Mounts the Ankle view in `container`.
 * @param {HTMLElement} container
 * @param {AnkleWasm} wasm the initialised wasm package module
 * @param {{ options?: string }} [settings] ankle options JSON (defaults: the paper's)
 * @returns {{ destroy: () => void }}
 */
export function mountAnkleView(container, wasm, settings = {}) {
  const options = settings.options ?? '{}';
  const stance = new wasm.AnkleStance(options);
  const points = stance.points();
  const percent = stance.stancePercent();
  const size = 360;
  container.innerHTML = `
    <section class="ankle-view">
      <h2>Ankle cartilage pressure (seed 002: EDEM vs DEM)</h2>
      <div class="ankle-controls">
        <label>Model <select data-role="model"><option value="edem">EDEM</option><option value="dem">DEM</option></select></label>
        <label>Stance point <input data-role="scrub" type="range" min="0" max="${points - 1}" value="${Math.round(0.78 * (points - 1))}"></label>
        <output data-role="readout"></output>
      </div>
      <figure class="ankle-plan">
        <div class="ankle-plan-row">
          <div class="ankle-axes">
            <span class="axis-label">anterior ↑</span>
            <canvas data-role="talus" width="${size}" height="${size}" aria-label="talar pressure, anterior up, medial right"></canvas>
            <span class="axis-label">medial →</span>
          </div>
          <div class="ankle-scale">
            <canvas data-role="talus-ramp" width="16" height="200" aria-label="talar pressure colour scale"></canvas>
            <div class="ticks" data-role="talus-ticks"></div>
          </div>
        </div>
        <figcaption>Talar dome seen from above, anterior up, medial to the right; grey: not in contact. One colour scale for every stance point and both models.</figcaption>
      </figure>
      <div data-role="areas"></div>
      <div class="ankle-sensitivity">
        <button data-role="run">Sensitivity 20 x 20</button> <progress data-role="progress" value="0" max="1"></progress>
        <output data-role="sens"></output>
        <figure>
          <div class="ankle-plan-row">
            <div class="ankle-axes">
              <span class="axis-label" data-role="heat-y">cartilage threshold (mm) ↑</span>
              <canvas data-role="heat" width="300" height="300" aria-label="peak pressure over threshold (up) and ligament modulus (right)"></canvas>
              <span class="axis-label" data-role="heat-x">ligament modulus (MPa) →</span>
            </div>
            <div class="ankle-scale">
              <canvas data-role="heat-ramp" width="16" height="200" aria-label="peak pressure colour scale"></canvas>
              <div class="ticks" data-role="heat-ticks"></div>
            </div>
          </div>
          <figcaption data-role="heat-caption">Peak pressure over the grid of cartilage thresholds and ligament moduli (paper Fig. 7): run it to see.</figcaption>
        </figure>
      </div>
    </section>`;
  const $ = (/** @type {string} */ role) => /** @type {HTMLElement} */ (container.querySelector(`[data-role="${role}"]`));
  const modelSelect = /** @type {HTMLSelectElement} */ ($('model'));
  const scrub = /** @type {HTMLInputElement} */ ($('scrub'));
  const readout = /** @type {HTMLOutputElement} */ ($('readout'));
  const talusCanvas = /** @type {HTMLCanvasElement} */ ($('talus'));
  const ctx = /** @type {CanvasRenderingContext2D} */ (talusCanvas.getContext('2d'));
  const corners = planView(stance.talusPositionsM(), stance.talusTriangles(), size);
  /** @type {Record<string, { peak_pressure_pa: number, contact_area_m2: number, talus_displacement_m: number[] }[]>} */
  const summaries = { edem: JSON.parse(stance.summariesJson('edem')), dem: JSON.parse(stance.summariesJson('dem')) };
  const maxPa = Math.max(...summaries.edem.map((p) => p.peak_pressure_pa), ...summaries.dem.map((p) => p.peak_pressure_pa));

  paintRamp(/** @type {HTMLCanvasElement} */ ($('talus-ramp')));
  ticks($('talus-ticks'), [`${(maxPa / 1e6).toFixed(2)} MPa`, `${(maxPa / 2e6).toFixed(2)} MPa`, '0 MPa']);

  const redraw = () => {
    const model = modelSelect.value;
    const point = Number(scrub.value);
    drawTalus(ctx, corners, stance.pressurePa(model, point), maxPa);
    const s = summaries[model][point];
    readout.textContent = `${percent[point].toFixed(1)} % stance: area ${(s.contact_area_m2 * 1e4).toFixed(2)} cm2, peak ${(s.peak_pressure_pa / 1e6).toFixed(2)} MPa, talus rise ${(s.talus_displacement_m[2] * 1e3).toFixed(2)} mm`;
    chart.setCursor({ left: chart.valToPos(percent[point], 'x'), top: 0 });
  };

  const toCm2 = (/** @type {Float64Array} */ a) => Array.from(a, (v) => v * 1e4);
  const chart = new uPlot(
    {
      width: 420,
      height: 220,
      title: 'Active contact area (paper Fig. 5)',
      scales: { x: { time: false } },
      axes: [{ label: 'stance %' }, { label: 'cm2' }],
      series: [{}, { label: 'EDEM', stroke: EDEM_COLOUR }, { label: 'DEM', stroke: DEM_COLOUR, dash: [6, 4] }],
    },
    [Array.from(percent), toCm2(stance.contactAreasM2('edem')), toCm2(stance.contactAreasM2('dem'))],
    $('areas'),
  );

  /** @type {Worker | null} */
  let worker = null;
  const runButton = /** @type {HTMLButtonElement} */ ($('run'));
  const progress = /** @type {HTMLProgressElement} */ ($('progress'));
  const sensOut = /** @type {HTMLOutputElement} */ ($('sens'));
  const heat = /** @type {CanvasRenderingContext2D} */ (/** @type {HTMLCanvasElement} */ ($('heat')).getContext('2d'));
  const runSensitivity = () => {
    worker?.terminate();
    const w = new Worker(new URL('./ankle_worker.js', import.meta.url), { type: 'module' });
    worker = w;
    runButton.disabled = true;
    w.onmessage = (/** @type {MessageEvent<any>} */ event) => {
      const m = event.data;
      if (m.type === 'progress') {
        progress.max = m.total;
        progress.value = m.done;
      } else if (m.type === 'done') {
        const s = JSON.parse(m.json);
        drawHeatMap(heat, s.peak_pressure_pa, s.thresholds_m.length, s.moduli_pa.length);
        const lo = Math.min(...s.peak_pressure_pa) / 1e6;
        const hi = Math.max(...s.peak_pressure_pa) / 1e6;
        paintRamp(/** @type {HTMLCanvasElement} */ ($('heat-ramp')));
        ticks($('heat-ticks'), [`${hi.toFixed(2)} MPa`, `${lo.toFixed(2)} MPa`]);
        const mm = (/** @type {number} */ m) => (m * 1e3).toFixed(1);
        const mpa = (/** @type {number} */ pa) => (pa / 1e6).toFixed(0);
        $('heat-y').textContent = `cartilage threshold ${mm(Math.min(...s.thresholds_m))}-${mm(Math.max(...s.thresholds_m))} mm ↑`;
        $('heat-x').textContent = `ligament modulus ${mpa(Math.min(...s.moduli_pa))}-${mpa(Math.max(...s.moduli_pa))} MPa →`;
        $('heat-caption').textContent = `Peak pressure over the grid of cartilage thresholds (up) and ligament moduli (right), paper Fig. 7: ${lo.toFixed(2)} to ${hi.toFixed(2)} MPa.`;
        sensOut.textContent = `peak change: ${s.threshold_change_percent.toFixed(1)} % over threshold 2.5-4.5 mm, ${s.modulus_change_percent.toFixed(1)} % over ligaments 200-350 MPa (paper: 30 %, -3 %)`;
        runButton.disabled = false;
        w.terminate();
      } else {
        sensOut.textContent = `sensitivity failed: ${m.message}`;
        runButton.disabled = false;
        w.terminate();
      }
    };
    w.postMessage({ options, thresholdSteps: 20, modulusSteps: 20 });
  };

  modelSelect.addEventListener('change', redraw);
  scrub.addEventListener('input', redraw);
  runButton.addEventListener('click', runSensitivity);
  redraw();
  return {
    destroy() {
      worker?.terminate();
      chart.destroy();
      stance.free();
      container.innerHTML = '';
    },
  };
}

/**
 * The page's tab entry point (web/tabs.js): mounts the Ankle view with the page's module.
 * @param {HTMLElement} panel
 * @param {{ wasm: AnkleWasm }} context
 * @returns {{ destroy: () => void }}
 */
export function mount(panel, context) {
  return mountAnkleView(panel, context.wasm);
}
