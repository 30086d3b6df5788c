// The three maps side by side: measured, simulated (rasterised to the sensor grid) and their
// difference; one kPa scale shared by measured and simulated, a symmetric one for the difference. Each map is one ImageData of cols x rows pixels filled by
// a colour lookup straight from the (wasm-memory) values; orientation (seen from above, toes
// up) is a canvas transform, so no frame is copied or flipped in JS.

import { interpolateRdBu, interpolateViridis } from 'd3-scale-chromatic';

import { fillDifferencePixels, fillPressurePixels, packedTable } from './pressure_map.js';

/** Viridis for pressure (perceptually uniform, colour-blind safe). */
export const PRESSURE_TABLE = packedTable(interpolateViridis);
/** RdBu reversed, so that blue = simulated below measured, red = above (colour-blind safe). */
export const DIFFERENCE_TABLE = packedTable((t) => interpolateRdBu(1 - t));

/**
 * @typedef {object} GridGeometry
 * @property {number} rows
 * @property {number} cols
 * @property {[number, number]} anteriorCells the foot's anterior direction in grid-local
 *   coordinates (x along columns, y along rows); drawn pointing up
 */

/**
 * @typedef {object} RegionScheme
 * @property {Uint8Array} labels rows x cols, 0 = outside every region, i = names[i - 1]
 * @property {string[]} names
 */

/**
 * @typedef {object} MapFrame
 * @property {ArrayLike<number>} measured rows x cols
 * @property {ArrayLike<number>} simulated rows x cols
 * @property {number} kpaPerUnit multiplier from the values' unit to kPa
 * @property {Float64Array | null} measuredCopCells grid-local CoP path (x0, y0, x1, ...), cells
 * @property {Float64Array | null} simulatedCopCells
 * @property {number} frame index into the CoP paths
 */

/**
 * Transform from grid-local cell coordinates to canvas pixels: the grid seen from above
 * (grid y up), turned by a multiple of 90 degrees so that `anterior` points up.
 * @param {GridGeometry} grid
 * @param {number} cellPx pixels per cell
 * @returns {{ matrix: DOMMatrix, width: number, height: number }}
 */
export function gridTransform(grid, cellPx) {
  const [ux, uy] = grid.anteriorCells;
  // Seen from above: canvas (X, Y) = (x, -y); anterior there is (ux, -uy). Turn it to (0, -1).
  const angle = Math.atan2(-uy, ux);
  const quarter = Math.round((-Math.PI / 2 - angle) / (Math.PI / 2));
  const turn = new DOMMatrix().rotate((quarter * 90) % 360);
  const base = turn.multiply(new DOMMatrix([1, 0, 0, -1, 0, 0]));
  const corners = [
    [0, 0],
    [grid.cols, 0],
    [0, grid.rows],
    [grid.cols, grid.rows],
  ].map(([x, y]) => base.transformPoint({ x, y }));
  const minX = Math.min(...corners.map((p) => p.x));
  const minY = Math.min(...corners.map((p) => p.y));
  const maxX = Math.max(...corners.map((p) => p.x));
  const maxY = Math.max(...corners.map((p) => p.y));
  const matrix = new DOMMatrix().scale(cellPx).translate(-minX, -minY).multiply(base);
  return {
    matrix,
    width: Math.round((maxX - minX) * cellPx),
    height: Math.round((maxY - minY) * cellPx),
  };
}

/**
 * The boundaries between cells of different labels (including the grid's edge around a
 * labelled cell) as one path in cell coordinates.
 * @param {RegionScheme} scheme
 * @param {number} rows
 * @param {number} cols
 * @returns {Path2D}
 */
export function outlinePath(scheme, rows, cols) {
  const { labels } = scheme;
  const path = new Path2D();
  const at = (/** @type {number} */ r, /** @type {number} */ c) =>
    r < 0 || c < 0 || r >= rows || c >= cols ? 0 : labels[r * cols + c];
  for (let r = -1; r < rows; r += 1) {
    for (let c = -1; c < cols; c += 1) {
      const here = at(r, c);
      if (here !== at(r, c + 1)) {
        path.moveTo(c + 1, r);
        path.lineTo(c + 1, r + 1);
      }
      if (here !== at(r + 1, c)) {
        path.moveTo(c, r + 1);
        path.lineTo(c + 1, r + 1);
      }
    }
  }
  return path;
}

/**
 * The outline of the cells whose pressure is above `thresholdKpa` (a clinical threshold, e.g.
 * 200 kPa), in cell coordinates; `labels` is scratch space of rows x cols.
 * @param {ArrayLike<number>} values rows x cols
 * @param {number} kpaPerUnit
 * @param {number} thresholdKpa
 * @param {number} rows
 * @param {number} cols
 * @param {Uint8Array} labels
 * @returns {Path2D | null} null when no cell is above
 */
export function aboveThresholdPath(values, kpaPerUnit, thresholdKpa, rows, cols, labels) {
  let any = false;
  for (let i = 0; i < rows * cols; i += 1) {
    const above = values[i] * kpaPerUnit > thresholdKpa;
    labels[i] = above ? 1 : 0;
    any ||= above;
  }
  return any ? outlinePath({ labels, names: ['above'] }, rows, cols) : null;
}

/**
 * The centre (mean cell position, cells) of each labelled region, with its name.
 * @param {RegionScheme} scheme
 * @param {number} rows
 * @param {number} cols
 * @returns {{ name: string, x: number, y: number }[]}
 */
export function regionCentres(scheme, rows, cols) {
  const sums = scheme.names.map(() => ({ x: 0, y: 0, n: 0 }));
  for (let r = 0; r < rows; r += 1) {
    for (let c = 0; c < cols; c += 1) {
      const label = scheme.labels[r * cols + c];
      const sum = label > 0 ? sums[label - 1] : undefined;
      if (sum === undefined) continue;
      sum.x += c + 0.5;
      sum.y += r + 0.5;
      sum.n += 1;
    }
  }
  return sums.flatMap((sum, i) => (sum.n > 0 ? [{ name: regionWords(scheme.names[i]), x: sum.x / sum.n, y: sum.y / sum.n }] : []));
}

/**
 * A region's name as people write it: `mth1` -> `MTH 1`, `medial_heel` -> `medial heel`,
 * `midfoot_fine` -> `midfoot`.
 * @param {string} name
 */
export function regionWords(name) {
  const mth = /^mth(\d)$/.exec(name);
  if (mth !== null) return `MTH ${mth[1]}`;
  return name.replace(/_fine$/, '').replaceAll('_', ' ');
}

/** Screen direction of each arrow key, canvas pixels (y down). @type {Record<string, [number, number]>} */
const ARROW_STEPS = { ArrowUp: [0, -1], ArrowDown: [0, 1], ArrowLeft: [-1, 0], ArrowRight: [1, 0] };

/** One of the three panels: a cols x rows bitmap and the visible, oriented canvas. */
class MapPanel {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {number} rows
   * @param {number} cols
   */
  constructor(canvas, rows, cols) {
    this.canvas = canvas;
    const context = canvas.getContext('2d');
    this.bitmap = new OffscreenCanvas(cols, rows);
    const bitmapContext = this.bitmap.getContext('2d');
    if (context === null || bitmapContext === null) throw new Error('this browser has no 2D canvas');
    this.context = context;
    this.bitmapContext = bitmapContext;
    this.image = new ImageData(cols, rows);
    this.pixels = new Uint32Array(this.image.data.buffer);
  }

  /** Puts the filled pixels on the canvas under `matrix`. @param {DOMMatrix} matrix */
  paint(matrix) {
    const { context } = this;
    this.bitmapContext.putImageData(this.image, 0, 0);
    context.setTransform(1, 0, 0, 1, 0, 0);
    context.clearRect(0, 0, this.canvas.width, this.canvas.height);
    context.setTransform(matrix);
    context.imageSmoothingEnabled = false;
    context.drawImage(this.bitmap, 0, 0);
  }
}

/**
 * One measured map of another trial, drawn beside the three on the same pressure scale and in
 * the same orientation (toes up), with its own grid.
 */
export class SingleMap {
  /** @param {HTMLCanvasElement} canvas */
  constructor(canvas) {
    this.canvas = canvas;
    /** @type {MapPanel | null} */
    this.panel = null;
    this.matrix = new DOMMatrix();
  }

  /** @param {GridGeometry} grid @param {number} cellPx */
  setGrid(grid, cellPx) {
    const { matrix, width, height } = gridTransform(grid, cellPx);
    this.matrix = matrix;
    this.canvas.width = width;
    this.canvas.height = height;
    this.panel = new MapPanel(this.canvas, grid.rows, grid.cols);
  }

  /**
   * @param {ArrayLike<number>} values rows x cols
   * @param {number} kpaPerUnit
   * @param {number} maxKpa the shared scale's top
   * @param {number} thresholdKpa the display threshold
   */
  draw(values, kpaPerUnit, maxKpa, thresholdKpa) {
    if (this.panel === null) return;
    fillPressurePixels(this.panel.pixels, values, kpaPerUnit, maxKpa, PRESSURE_TABLE, thresholdKpa);
    this.panel.paint(this.matrix);
  }
}

/** The three maps, their overlays and the hover readout's hit test. */
export class MapsView {
  /**
   * @param {{ measured: HTMLCanvasElement, simulated: HTMLCanvasElement, difference: HTMLCanvasElement }} canvases
   * @param {(cell: { row: number, col: number } | null) => void} onHover
   */
  constructor(canvases, onHover) {
    this.canvases = canvases;
    /** @type {MapPanel[]} */
    this.panels = [];
    /** @type {GridGeometry | null} */
    this.grid = null;
    this.matrix = new DOMMatrix();
    this.inverse = new DOMMatrix();
    this.cellPx = 1;
    /** Top of the shared pressure scale (measured and simulated), kPa. */
    this.maxKpa = 400;
    /** The difference map's scale runs from -this to +this, kPa. */
    this.differenceLimitKpa = 400;
    /** Cells at or below this pressure are not drawn (a display threshold), kPa. */
    this.thresholdKpa = 0;
    /** Cells above this pressure are outlined on the pressure maps (null: none), kPa. */
    this.clinicalKpa = /** @type {number | null} */ (null);
    /** Scratch labels for the clinical outline. */
    this.aboveLabels = new Uint8Array(0);
    /** @type {Path2D | null} */
    this.outline = null;
    /** @type {{ name: string, x: number, y: number }[]} each region's name at its centre, cells */
    this.regionLabels = [];
    this.showPeaks = true;
    this.showCop = true;
    /** Cells of the last drawn peaks (measured, simulated), -1 when none. */
    this.peakCells = [-1, -1];
    /** Cell of the keyboard readout cursor. */
    this.keyCell = { row: 0, col: 0 };
    for (const canvas of Object.values(canvases)) {
      canvas.addEventListener('mousemove', (event) => onHover(this.cellAt(canvas, event)));
      canvas.addEventListener('mouseleave', () => onHover(null));
      // Keyboard: a focused map moves a readout cursor with the arrow keys (screen directions).
      canvas.tabIndex = 0;
      canvas.addEventListener('focus', () => onHover(this.keyCell));
      canvas.addEventListener('blur', () => onHover(null));
      canvas.addEventListener('keydown', (event) => {
        const step = ARROW_STEPS[event.key];
        if (step === undefined || this.grid === null) return;
        event.preventDefault();
        event.stopPropagation(); // not a frame step
        const origin = this.inverse.transformPoint({ x: 0, y: 0 });
        const moved = this.inverse.transformPoint({ x: step[0] * (this.cellPx ?? 1), y: step[1] * (this.cellPx ?? 1) });
        const row = this.keyCell.row + Math.round(moved.y - origin.y);
        const col = this.keyCell.col + Math.round(moved.x - origin.x);
        this.keyCell = {
          row: Math.max(0, Math.min(this.grid.rows - 1, row)),
          col: Math.max(0, Math.min(this.grid.cols - 1, col)),
        };
        onHover(this.keyCell);
      });
    }
  }

  /**
   * Sets up the panels for a grid.
   * @param {GridGeometry} grid
   * @param {number} cellPx pixels per cell
   */
  setGrid(grid, cellPx) {
    this.grid = grid;
    const { matrix, width, height } = gridTransform(grid, cellPx);
    this.matrix = matrix;
    this.inverse = matrix.inverse();
    this.cellPx = cellPx;
    this.keyCell = { row: Math.floor(grid.rows / 2), col: Math.floor(grid.cols / 2) };
    this.aboveLabels = new Uint8Array(grid.rows * grid.cols);
    this.panels = [this.canvases.measured, this.canvases.simulated, this.canvases.difference].map(
      (canvas) => {
        canvas.width = width;
        canvas.height = height;
        return new MapPanel(canvas, grid.rows, grid.cols);
      },
    );
  }

  /** @param {RegionScheme | null} scheme outlines to draw, or none */
  setRegions(scheme) {
    const { grid } = this;
    this.outline = scheme === null || grid === null ? null : outlinePath(scheme, grid.rows, grid.cols);
    this.regionLabels = scheme === null || grid === null ? [] : regionCentres(scheme, grid.rows, grid.cols);
  }

  /**
   * Draws one frame on all three maps.
   * @param {MapFrame} frame
   */
  draw(frame) {
    if (this.grid === null || this.panels.length !== 3) return;
    const [measured, simulated, difference] = this.panels;
    const { kpaPerUnit } = frame;
    this.peakCells[0] = fillPressurePixels(
      measured.pixels, frame.measured, kpaPerUnit, this.maxKpa, PRESSURE_TABLE, this.thresholdKpa,
    );
    this.peakCells[1] = fillPressurePixels(
      simulated.pixels, frame.simulated, kpaPerUnit, this.maxKpa, PRESSURE_TABLE, this.thresholdKpa,
    );
    fillDifferencePixels(
      difference.pixels, frame.simulated, frame.measured, kpaPerUnit, this.differenceLimitKpa, DIFFERENCE_TABLE,
      this.thresholdKpa,
    );
    for (const panel of this.panels) panel.paint(this.matrix);
    this.drawOverlays(measured.context, this.peakCells[0], frame.measuredCopCells, frame.frame);
    this.drawOverlays(simulated.context, this.peakCells[1], frame.simulatedCopCells, frame.frame);
    if (this.clinicalKpa !== null) {
      this.drawAbove(measured.context, frame.measured, kpaPerUnit);
      this.drawAbove(simulated.context, frame.simulated, kpaPerUnit);
    }
    this.drawOverlays(difference.context, -1, frame.measuredCopCells, frame.frame);
  }

  /**
   * Region outlines, the peak marker and the CoP trace up to `frame`, in cell coordinates.
   * @param {CanvasRenderingContext2D} context under the grid transform
   * @param {number} peakCell
   * @param {Float64Array | null} cop
   * @param {number} frame
   */
  drawOverlays(context, peakCell, cop, frame) {
    const px = 1 / (this.cellPx ?? 1);
    if (this.outline !== null) {
      context.lineWidth = 1.5 * px;
      context.strokeStyle = 'rgba(255, 255, 255, 0.85)';
      context.stroke(this.outline);
      context.lineWidth = 0.6 * px;
      context.strokeStyle = 'rgba(0, 0, 0, 0.9)';
      context.stroke(this.outline);
    }
    if (this.outline !== null && this.regionLabels.length > 0) this.drawRegionLabels(context);
    if (this.showCop && cop !== null && cop.length >= 2) {
      const last = Math.min(frame, cop.length / 2 - 1);
      context.beginPath();
      let started = false;
      for (let k = 0; k <= last; k += 1) {
        const x = cop[2 * k];
        const y = cop[2 * k + 1];
        if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
        if (started) context.lineTo(x, y);
        else context.moveTo(x, y);
        started = true;
      }
      context.lineWidth = 2 * px;
      context.strokeStyle = '#ff00ff';
      context.stroke();
      const x = cop[2 * last];
      const y = cop[2 * last + 1];
      if (Number.isFinite(x) && Number.isFinite(y)) {
        context.fillStyle = '#ff00ff';
        context.beginPath();
        context.arc(x, y, 4 * px, 0, 2 * Math.PI);
        context.fill();
      }
    }
    if (this.showPeaks && peakCell >= 0 && this.grid !== null) {
      const x = (peakCell % this.grid.cols) + 0.5;
      const y = Math.floor(peakCell / this.grid.cols) + 0.5;
      context.lineWidth = 2 * px;
      context.strokeStyle = '#ffffff';
      context.beginPath();
      context.arc(x, y, 1.2, 0, 2 * Math.PI);
      context.stroke();
      context.lineWidth = 1 * px;
      context.strokeStyle = '#000000';
      context.stroke();
    }
  }

  /**
   * Each region's name at its centre, upright whatever the maps' turn (drawn in screen pixels).
   * @param {CanvasRenderingContext2D} context under the grid transform
   */
  drawRegionLabels(context) {
    context.save();
    const matrix = context.getTransform();
    context.setTransform(1, 0, 0, 1, 0, 0);
    context.font = '11px sans-serif';
    context.textAlign = 'center';
    context.textBaseline = 'middle';
    context.lineWidth = 3;
    context.strokeStyle = 'rgba(255, 255, 255, 0.9)';
    context.fillStyle = '#000000';
    for (const label of this.regionLabels) {
      const p = matrix.transformPoint({ x: label.x, y: label.y });
      context.strokeText(label.name, p.x, p.y);
      context.fillText(label.name, p.x, p.y);
    }
    context.restore();
  }

  /**
   * Outlines the cells above the clinical threshold (orange over white).
   * @param {CanvasRenderingContext2D} context under the grid transform
   * @param {ArrayLike<number>} values
   * @param {number} kpaPerUnit
   */
  drawAbove(context, values, kpaPerUnit) {
    if (this.grid === null || this.clinicalKpa === null) return;
    const path = aboveThresholdPath(values, kpaPerUnit, this.clinicalKpa, this.grid.rows, this.grid.cols, this.aboveLabels);
    if (path === null) return;
    const px = 1 / (this.cellPx ?? 1);
    context.lineWidth = 3 * px;
    context.strokeStyle = '#ffffff';
    context.stroke(path);
    context.lineWidth = 1.5 * px;
    context.strokeStyle = '#e66100';
    context.stroke(path);
  }

  /**
   * The cell under a mouse position, or null outside the grid.
   * @param {HTMLCanvasElement} canvas
   * @param {MouseEvent} event
   * @returns {{ row: number, col: number } | null}
   */
  cellAt(canvas, event) {
    if (this.grid === null) return null;
    const box = canvas.getBoundingClientRect();
    const x = ((event.clientX - box.left) * canvas.width) / box.width;
    const y = ((event.clientY - box.top) * canvas.height) / box.height;
    const cell = this.inverse.transformPoint({ x, y });
    const col = Math.floor(cell.x);
    const row = Math.floor(cell.y);
    if (row < 0 || col < 0 || row >= this.grid.rows || col >= this.grid.cols) return null;
    return { row, col };
  }

  /**
   * The three maps side by side on one canvas, for the PNG export: a header of `lines` (trial,
   * time, model), the maps with their titles, and each legend ramp with its tick labels.
   * @param {string[]} [lines]
   * @param {{ canvas: HTMLCanvasElement, ticks: string[], title: string }[]} [legends]
   * @returns {HTMLCanvasElement}
   */
  composite(lines = [], legends = []) {
    const canvases = [this.canvases.measured, this.canvases.simulated, this.canvases.difference];
    const titles = ['Measured', 'Simulated', 'Simulated − measured'];
    const gap = 16;
    const lineHeight = 18;
    const header = lines.length * lineHeight + (lines.length > 0 ? 8 : 0) + lineHeight;
    const legendWidth = legends.length * 110;
    const mapsWidth = canvases.reduce((sum, c) => sum + c.width, 0) + gap * (canvases.length - 1);
    const mapsHeight = Math.max(...canvases.map((c) => c.height), ...legends.map(() => 256 + lineHeight));
    const out = document.createElement('canvas');
    out.width = mapsWidth + (legends.length > 0 ? gap + legendWidth : 0);
    out.height = header + mapsHeight;
    const context = out.getContext('2d');
    if (context === null) throw new Error('this browser has no 2D canvas');
    context.fillStyle = '#ffffff';
    context.fillRect(0, 0, out.width, out.height);
    context.fillStyle = '#000000';
    context.font = '13px sans-serif';
    context.textBaseline = 'top';
    lines.forEach((line, i) => context.fillText(line, 0, i * lineHeight));
    let x = 0;
    const top = header - lineHeight;
    canvases.forEach((canvas, i) => {
      context.fillText(titles[i], x, top);
      context.drawImage(canvas, x, header);
      x += canvas.width + gap;
    });
    legends.forEach((legend, i) => {
      const left = mapsWidth + gap + i * 110;
      context.fillText(legend.title, left, top);
      context.drawImage(legend.canvas, left, header, 24, 256);
      legend.ticks.forEach((tick, k) => {
        const y = header + (legend.ticks.length === 1 ? 0 : (k * 256) / (legend.ticks.length - 1));
        context.textBaseline = k === 0 ? 'top' : k === legend.ticks.length - 1 ? 'bottom' : 'middle';
        context.fillText(tick, left + 30, y);
      });
      context.textBaseline = 'top';
    });
    return out;
  }
}
