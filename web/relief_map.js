// The personal plantar relief (a model's `relief`: crates/core ReliefMap) as a plan-view map
// of the sole, seen from above with the heel on the left and the toes on the right (sole
// frame: x anterior from the heel, y to the left, so y runs up the canvas). Each node is a
// pitch-sized square on a symmetric diverging scale in mm, BrBG from d3-scale-chromatic
// (colour-blind safe, and unlike the residual maps' RdBu): blue-green raised (the sole lifted
// off the ground there), brown lowered. Nodes of height zero carry no information and stay
// transparent; the sole's outline is drawn over the map when it is known.

import { interpolateBrBG } from 'd3-scale-chromatic';

import { packedTable } from './pressure_map.js';

/**
 * @typedef {object} Relief a model's `relief`, SI: node (r, c) at x = origin_m[0] + c * pitch_m,
 *   y = origin_m[1] + r * pitch_m; heights row-major, m, positive raised
 * @property {[number, number]} origin_m
 * @property {number} pitch_m
 * @property {number} cols
 * @property {number} rows
 * @property {number[]} heights_m
 */

/** Low end lowered, high end raised; entry i is height (i / 255 * 2 - 1) x the limit. */
export const RELIEF_TABLE = packedTable(interpolateBrBG);

/** Canvas pixels per metre of sole: a 0.27 m foot is 324 px wide. */
const PX_PER_M = 1200;
/** Margin around the drawn extent, m. */
const MARGIN_M = 0.004;

/**
 * A round limit of the symmetric scale at or above `mm`: 1, 2 or 5 times a power of ten.
 * @param {number} mm largest absolute height, mm
 */
export function niceLimitMm(mm) {
  if (!(mm > 0) || !Number.isFinite(mm)) return 1;
  const power = 10 ** Math.floor(Math.log10(mm));
  const step = [1, 2, 5, 10].find((s) => s * power >= mm * (1 - 1e-12)) ?? 10;
  return step * power;
}

/**
 * The relief's nonzero nodes and range, mm.
 * @param {Relief} relief
 * @returns {{ nonzero: number, nodes: number, minMm: number, maxMm: number, limitMm: number }}
 */
export function reliefSummary(relief) {
  let nonzero = 0;
  let min = 0;
  let max = 0;
  for (const h of relief.heights_m) {
    if (h === 0) continue;
    nonzero += 1;
    min = Math.min(min, h);
    max = Math.max(max, h);
  }
  const minMm = min * 1e3;
  const maxMm = max * 1e3;
  return { nonzero, nodes: relief.heights_m.length, minMm, maxMm, limitMm: niceLimitMm(Math.max(-minMm, maxMm)) };
}

/**
 * True when `model` has a relief with a nonzero height (what simulates a personal sole).
 * @param {any} model a ModelConfig
 * @returns {boolean}
 */
export function hasRelief(model) {
  const heights = model?.relief?.heights_m;
  return Array.isArray(heights) && heights.some((h) => h !== 0);
}

/**
 * One pixel per node, image row 0 the raster's last row (largest y at the top, as seen from
 * above); zero-height nodes transparent, heights beyond +-limitMm clamped.
 * @param {Relief} relief
 * @param {number} limitMm
 * @param {Uint32Array} [table]
 * @returns {Uint32Array} rows x cols pixels for an ImageData of cols x rows
 * @throws {RangeError} when the heights do not fill rows x cols
 */
export function reliefPixels(relief, limitMm, table = RELIEF_TABLE) {
  const { rows, cols, heights_m: heights } = relief;
  if (heights.length !== rows * cols) {
    throw new RangeError(`relief has ${heights.length} heights, expected ${rows} x ${cols} = ${rows * cols}`);
  }
  const top = table.length - 1;
  const pixels = new Uint32Array(rows * cols);
  const limitM = limitMm * 1e-3;
  for (let r = 0; r < rows; r += 1) {
    const out = (rows - 1 - r) * cols;
    for (let c = 0; c < cols; c += 1) {
      const h = heights[r * cols + c];
      if (h === 0 || !Number.isFinite(h)) continue;
      const t = Math.min(1, Math.max(0, 0.5 + 0.5 * (h / limitM)));
      pixels[out + c] = table[Math.round(t * top)];
    }
  }
  return pixels;
}

/**
 * The plan extent to draw, m: the nonzero nodes' squares and the outline, with a margin.
 * @param {Relief | null} relief
 * @param {ArrayLike<number> | null} outlineM
 * @returns {{ x0: number, y0: number, x1: number, y1: number }}
 */
function drawnExtentM(relief, outlineM) {
  const box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
  const add = (/** @type {number} */ x, /** @type {number} */ y, /** @type {number} */ pad) => {
    box.x0 = Math.min(box.x0, x - pad);
    box.y0 = Math.min(box.y0, y - pad);
    box.x1 = Math.max(box.x1, x + pad);
    box.y1 = Math.max(box.y1, y + pad);
  };
  if (relief !== null) {
    const { origin_m: origin, pitch_m: pitch, cols } = relief;
    for (let i = 0; i < relief.heights_m.length; i += 1) {
      if (relief.heights_m[i] !== 0) add(origin[0] + (i % cols) * pitch, origin[1] + Math.floor(i / cols) * pitch, pitch / 2 + MARGIN_M);
    }
  }
  for (let i = 0; outlineM !== null && i + 1 < outlineM.length; i += 2) add(outlineM[i], outlineM[i + 1], MARGIN_M);
  return Number.isFinite(box.x0) ? box : { x0: 0, y0: -0.05, x1: 0.25, y1: 0.05 };
}

/**
 * Draws a closed outline.
 * @param {CanvasRenderingContext2D} context
 * @param {ArrayLike<number>} outlineM `[x0, y0, x1, y1, ...]`, m
 * @param {(x: number) => number} px
 * @param {(y: number) => number} py
 */
function strokeOutline(context, outlineM, px, py) {
  context.beginPath();
  context.moveTo(px(outlineM[0]), py(outlineM[1]));
  for (let i = 2; i + 1 < outlineM.length; i += 2) context.lineTo(px(outlineM[i]), py(outlineM[i + 1]));
  context.closePath();
  context.stroke();
}

/**
 * Draws the relief (and the sole outline) into `canvas`, sizing it to the drawn extent. With a
 * personal outline the generic one is drawn dashed and grey under it.
 * @param {HTMLCanvasElement} canvas
 * @param {Relief | null} relief null: the outline alone (a model without a relief)
 * @param {ArrayLike<number> | null} outlineM sole outline in the sole frame, m, `[x0, y0, x1, y1, ...]`
 * @param {ArrayLike<number> | null} [personalM] the personal outline, same frame (null or empty: none)
 * @returns {number} the scale's limit, mm (the legend's)
 */
export function drawRelief(canvas, relief, outlineM, personalM = null) {
  const personal = personalM !== null && personalM.length >= 6 ? personalM : null;
  const limitMm = relief === null ? 1 : reliefSummary(relief).limitMm;
  const extent = drawnExtentM(relief, outlineM);
  if (personal !== null) {
    const more = drawnExtentM(null, personal);
    extent.x0 = Math.min(extent.x0, more.x0);
    extent.y0 = Math.min(extent.y0, more.y0);
    extent.x1 = Math.max(extent.x1, more.x1);
    extent.y1 = Math.max(extent.y1, more.y1);
  }
  const { x0, x1, y0, y1 } = extent;
  canvas.width = Math.ceil((x1 - x0) * PX_PER_M);
  canvas.height = Math.ceil((y1 - y0) * PX_PER_M);
  const px = (/** @type {number} */ x) => (x - x0) * PX_PER_M;
  const py = (/** @type {number} */ y) => (y1 - y) * PX_PER_M;
  const context = canvas.getContext('2d');
  if (context === null) throw new Error('this browser has no 2D canvas');
  context.clearRect(0, 0, canvas.width, canvas.height);
  if (relief !== null && relief.rows > 0 && relief.cols > 0) {
    // Node (r, c) covers its pitch-sized square: the image starts half a pitch before node 0.
    const half = relief.pitch_m / 2;
    const nodes = new OffscreenCanvas(relief.cols, relief.rows);
    const image = new ImageData(relief.cols, relief.rows);
    new Uint32Array(image.data.buffer).set(reliefPixels(relief, limitMm));
    nodes.getContext('2d')?.putImageData(image, 0, 0);
    context.imageSmoothingEnabled = false;
    const lastY = relief.origin_m[1] + (relief.rows - 1) * relief.pitch_m;
    context.drawImage(
      nodes,
      px(relief.origin_m[0] - half),
      py(lastY + half),
      relief.cols * relief.pitch_m * PX_PER_M,
      relief.rows * relief.pitch_m * PX_PER_M,
    );
  }
  if (outlineM !== null && outlineM.length >= 6) {
    context.lineWidth = personal === null ? 1.5 : 1;
    context.strokeStyle = personal === null ? '#333' : '#888';
    context.setLineDash(personal === null ? [] : [4, 3]);
    strokeOutline(context, outlineM, px, py);
    context.setLineDash([]);
  }
  if (personal !== null) {
    context.lineWidth = 1.5;
    context.strokeStyle = '#333';
    strokeOutline(context, personal, px, py);
  }
  canvas.dataset.personalOutline = String(personal !== null);
  canvas.dataset.limitMm = String(limitMm);
  return limitMm;
}

/**
 * The scale as a horizontal ramp, lowered (left) to raised (right).
 * @param {HTMLCanvasElement} canvas
 */
export function drawReliefRamp(canvas) {
  const context = canvas.getContext('2d');
  if (context === null) throw new Error('this browser has no 2D canvas');
  const image = new ImageData(RELIEF_TABLE.length, 1);
  new Uint32Array(image.data.buffer).set(RELIEF_TABLE);
  const bitmap = new OffscreenCanvas(RELIEF_TABLE.length, 1);
  bitmap.getContext('2d')?.putImageData(image, 0, 0);
  context.imageSmoothingEnabled = false;
  context.drawImage(bitmap, 0, 0, canvas.width, canvas.height);
}
