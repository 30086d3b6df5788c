// Pressure maps on a canvas: rows x cols cells, row-major, row 0 drawn at the top.
// Colours come from d3-scale-chromatic (viridis by default: perceptually uniform and
// colour-blind safe); a 256-entry table is built once so drawing a frame is one pass over
// a typed array, with no object per cell.

import { rgb } from 'd3-color';
import { interpolateViridis } from 'd3-scale-chromatic';

/** Number of entries of a colour table. */
export const TABLE_SIZE = 256;

/**
 * RGB lookup table sampled from a d3 interpolator at `size` evenly spaced points of [0, 1].
 * @param {(t: number) => string} interpolate e.g. interpolateViridis, or interpolateRdBu for
 *   a signed difference map
 * @param {number} [size]
 * @returns {Uint8Array} `size * 3` bytes: r, g, b of each entry
 */
export function colourTable(interpolate = interpolateViridis, size = TABLE_SIZE) {
  const table = new Uint8Array(size * 3);
  for (let i = 0; i < size; i += 1) {
    const colour = rgb(interpolate(size === 1 ? 0 : i / (size - 1)));
    table.set([colour.r, colour.g, colour.b], i * 3);
  }
  return table;
}

/** Viridis, the default table. */
export const VIRIDIS = colourTable(interpolateViridis);

/**
 * @typedef {object} MapStyle
 * @property {Uint8Array} [table] colour table from {@link colourTable}; viridis by default
 * @property {number} [thresholdKpa] cells at or below this pressure (and NaN cells) are left
 *   transparent, as pedobarography shows unloaded sensors; 0 by default
 */

/**
 * RGBA pixels of a pressure map, one pixel per cell.
 * @param {ArrayLike<number>} valuesKpa rows x cols pressures, kPa, row-major
 * @param {number} rows
 * @param {number} cols
 * @param {number} maxKpa pressure shown with the top colour; higher values are clamped
 * @param {MapStyle} [style]
 * @returns {Uint8ClampedArray<ArrayBuffer>} rows x cols x 4 bytes
 * @throws {RangeError} when the shape does not match `valuesKpa` or `maxKpa` is not positive
 */
export function pressureToRgba(valuesKpa, rows, cols, maxKpa, style = {}) {
  const { table = VIRIDIS, thresholdKpa = 0 } = style;
  if (!Number.isInteger(rows) || !Number.isInteger(cols) || rows < 1 || cols < 1) {
    throw new RangeError(`map shape ${rows} x ${cols}: rows and cols must be positive integers`);
  }
  if (valuesKpa.length !== rows * cols) {
    throw new RangeError(
      `pressure map has ${valuesKpa.length} cells, expected ${rows} x ${cols} = ${rows * cols}`,
    );
  }
  if (!(maxKpa > 0) || !Number.isFinite(maxKpa)) {
    throw new RangeError(`maxKpa = ${maxKpa}: the top of the colour scale must be a positive number of kPa`);
  }
  const top = table.length / 3 - 1;
  const rgba = new Uint8ClampedArray(rows * cols * 4);
  for (let cell = 0; cell < valuesKpa.length; cell += 1) {
    const kpa = valuesKpa[cell];
    if (!(kpa > thresholdKpa)) continue; // also skips NaN
    const entry = Math.round(Math.min(kpa / maxKpa, 1) * top) * 3;
    rgba[cell * 4] = table[entry];
    rgba[cell * 4 + 1] = table[entry + 1];
    rgba[cell * 4 + 2] = table[entry + 2];
    rgba[cell * 4 + 3] = 255;
  }
  return rgba;
}

/**
 * Draws a pressure map over the whole canvas, each cell a sharp-edged rectangle (the caller
 * sizes the canvas to the sensor's aspect ratio).
 * @param {HTMLCanvasElement} canvas
 * @param {ArrayLike<number>} valuesKpa rows x cols pressures, kPa, row-major, row 0 at the top
 * @param {number} rows
 * @param {number} cols
 * @param {number} maxKpa pressure shown with the top colour
 * @param {MapStyle} [style]
 */
export function drawPressureMap(canvas, valuesKpa, rows, cols, maxKpa, style = {}) {
  const cells = new OffscreenCanvas(cols, rows);
  const cellContext = cells.getContext('2d');
  const context = canvas.getContext('2d');
  if (cellContext === null || context === null) throw new Error('this browser has no 2D canvas');
  cellContext.putImageData(
    new ImageData(pressureToRgba(valuesKpa, rows, cols, maxKpa, style), cols, rows),
    0,
    0,
  );
  context.clearRect(0, 0, canvas.width, canvas.height);
  context.imageSmoothingEnabled = false;
  context.drawImage(cells, 0, 0, canvas.width, canvas.height);
}

/**
 * Draws the colour scale from 0 (left) to maxKpa (right) as a one-row map.
 * @param {HTMLCanvasElement} canvas
 * @param {number} maxKpa
 * @param {MapStyle} [style]
 */
export function drawColourScale(canvas, maxKpa, style = {}) {
  const steps = (style.table ?? VIRIDIS).length / 3;
  const ramp = Float64Array.from({ length: steps }, (_, i) => (i / (steps - 1)) * maxKpa);
  drawPressureMap(canvas, ramp, 1, steps, maxKpa, { ...style, thresholdKpa: -Infinity });
}

/**
 * A colour table packed as one RGBA pixel per entry, for writing straight into the
 * `Uint32Array` view of an `ImageData` (the bytes are laid out as the image's, so this works
 * whatever the platform's byte order).
 * @param {(t: number) => string} interpolate a d3 interpolator
 * @param {number} [size]
 * @returns {Uint32Array} `size` pixels, opaque
 */
export function packedTable(interpolate = interpolateViridis, size = TABLE_SIZE) {
  const rgb3 = colourTable(interpolate, size);
  const rgba = new Uint8Array(size * 4);
  for (let i = 0; i < size; i += 1) {
    rgba[i * 4] = rgb3[i * 3];
    rgba[i * 4 + 1] = rgb3[i * 3 + 1];
    rgba[i * 4 + 2] = rgb3[i * 3 + 2];
    rgba[i * 4 + 3] = 255;
  }
  return new Uint32Array(rgba.buffer);
}

/**
 * Writes one pixel per cell of a pressure map into `pixels` (the `Uint32Array` view of an
 * `ImageData` of cols x rows) and returns the index of the highest cell (-1 when none is
 * above the threshold). One pass over the values, nothing allocated: the scrubbing path.
 * @param {Uint32Array} pixels rows x cols pixels, written in full
 * @param {ArrayLike<number>} values rows x cols pressures in any unit
 * @param {number} kpaPerUnit multiplier from the values' unit to kPa (1e-3 for Pa)
 * @param {number} maxKpa pressure drawn with the top colour; higher is clamped
 * @param {Uint32Array} table from {@link packedTable}
 * @param {number} [thresholdKpa] cells at or below it, and NaN, are transparent
 * @returns {number}
 */
export function fillPressurePixels(pixels, values, kpaPerUnit, maxKpa, table, thresholdKpa = 0) {
  const top = table.length - 1;
  const toEntry = (kpaPerUnit * top) / maxKpa;
  const threshold = thresholdKpa / kpaPerUnit;
  let peakCell = -1;
  let peak = threshold;
  const n = Math.min(pixels.length, values.length);
  for (let cell = 0; cell < n; cell += 1) {
    const value = values[cell];
    if (!(value > threshold)) {
      pixels[cell] = 0;
      continue;
    }
    if (value > peak) {
      peak = value;
      peakCell = cell;
    }
    const entry = value * toEntry + 0.5;
    pixels[cell] = table[entry < top ? entry | 0 : top];
  }
  return peakCell;
}

/**
 * Writes the difference `simulated - measured` of two maps into `pixels` with a diverging
 * table centred on zero (entry `top / 2`); cells unloaded in both maps are transparent.
 * @param {Uint32Array} pixels rows x cols pixels, written in full
 * @param {ArrayLike<number>} simulated rows x cols pressures
 * @param {ArrayLike<number>} measured rows x cols pressures, the same unit
 * @param {number} kpaPerUnit multiplier from the values' unit to kPa
 * @param {number} limitKpa difference drawn with either end colour; larger is clamped
 * @param {Uint32Array} table diverging table from {@link packedTable}, low end = negative
 * @param {number} [thresholdKpa] a cell is drawn when either map is above it
 */
export function fillDifferencePixels(pixels, simulated, measured, kpaPerUnit, limitKpa, table, thresholdKpa = 0) {
  const top = table.length - 1;
  const half = top / 2;
  const toEntry = (kpaPerUnit * half) / limitKpa;
  const threshold = thresholdKpa / kpaPerUnit;
  const n = Math.min(pixels.length, simulated.length, measured.length);
  for (let cell = 0; cell < n; cell += 1) {
    const s = simulated[cell];
    const m = measured[cell];
    const sOk = s > threshold;
    const mOk = m > threshold;
    if (!sOk && !mOk) {
      pixels[cell] = 0;
      continue;
    }
    let entry = half + ((sOk ? s : 0) - (mOk ? m : 0)) * toEntry + 0.5;
    entry = entry < 0 ? 0 : entry > top ? top : entry;
    pixels[cell] = table[entry | 0];
  }
}
