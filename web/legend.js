// The kPa scales: one vertical ramp for pressure (0 to max, shared by the measured and the
// simulated map) and one for the difference (-limit to +limit: its own range, so that errors
// well below the peak pressure still show), each with tick labels.

import { DIFFERENCE_TABLE, PRESSURE_TABLE } from './maps.js';

/**
 * Paints a vertical ramp of a packed table, top colour at the top.
 * @param {HTMLCanvasElement} canvas
 * @param {Uint32Array} table
 */
function paintRamp(canvas, table) {
  const context = canvas.getContext('2d');
  if (context === null) throw new Error('this browser has no 2D canvas');
  const image = new ImageData(1, table.length);
  const pixels = new Uint32Array(image.data.buffer);
  for (let i = 0; i < table.length; i += 1) pixels[i] = table[table.length - 1 - i];
  const bitmap = new OffscreenCanvas(1, table.length);
  bitmap.getContext('2d')?.putImageData(image, 0, 0);
  context.imageSmoothingEnabled = false;
  context.drawImage(bitmap, 0, 0, canvas.width, canvas.height);
}

/**
 * Tick labels, top to bottom.
 * @param {HTMLElement} box
 * @param {number[]} values
 */
function ticks(box, values) {
  box.replaceChildren(
    ...values.map((v) => {
      const span = document.createElement('span');
      span.textContent = `${v > 0 && box.id.includes('difference') ? '+' : ''}${v.toFixed(0)} kPa`;
      return span;
    }),
  );
}

/**
 * A round top of scale at or above `kpa` (1, 2 or 5 times a power of ten, or a multiple of 50).
 * @param {number} kpa
 */
export function niceMaxKpa(kpa) {
  if (!(kpa > 0) || !Number.isFinite(kpa)) return 100;
  return Math.ceil(kpa / 50) * 50;
}

/**
 * A round end of the difference scale at or above `kpa`: a multiple of 10 up to 100 kPa, of
 * 50 above (differences of tens of kPa get a scale of tens of kPa).
 * @param {number} kpa
 */
export function niceLimitKpa(kpa) {
  if (!(kpa > 0) || !Number.isFinite(kpa)) return 10;
  return kpa <= 100 ? Math.max(10, Math.ceil(kpa / 10) * 10) : Math.ceil(kpa / 50) * 50;
}

/**
 * @param {{ pressure: HTMLCanvasElement, pressureTicks: HTMLElement, difference: HTMLCanvasElement,
 *   differenceTicks: HTMLElement }} elements
 * @param {number} maxKpa top of the pressure scale
 * @param {number} differenceLimitKpa the difference scale runs from -this to +this
 */
export function drawLegend(elements, maxKpa, differenceLimitKpa) {
  paintRamp(elements.pressure, PRESSURE_TABLE);
  paintRamp(elements.difference, DIFFERENCE_TABLE);
  ticks(elements.pressureTicks, [maxKpa, maxKpa / 2, 0]);
  ticks(elements.differenceTicks, [differenceLimitKpa, 0, -differenceLimitKpa]);
  elements.difference.dataset.limitKpa = String(differenceLimitKpa);
  elements.pressure.dataset.maxKpa = String(maxKpa);
}
