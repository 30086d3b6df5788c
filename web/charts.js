// Time-series charts of one stance with uPlot (small, fast, columnar typed arrays in):
// vertical force, peak pressure, contact area, the CoP path (anterior and medial position) and
// its speed, and force and contact area by region (hind-, mid-, forefoot), simulated against
// measured. A vertical line tied to the scrubber marks the current frame;
// moving it is one style change per chart, never a redraw.

import uPlot from 'uplot';

/** Colour-blind-safe pair (Okabe-Ito): measured blue, simulated vermillion. */
const MEASURED_COLOUR = '#0072b2';
const SIMULATED_COLOUR = '#d55e00';

/**
 * @typedef {object} ChartSpec
 * @property {string} id
 * @property {string} title
 * @property {string} unit axis label
 * @property {{ label: string, values: ArrayLike<number>, colour: string, dash?: number[] }[]} series
 */

/**
 * @typedef {object} StanceSeries
 * @property {Float64Array} timeMs stance-relative frame times, ms
 * @property {ArrayLike<number>} measuredForceN
 * @property {ArrayLike<number>} simulatedForceN
 * @property {ArrayLike<number>} measuredPeakKpa
 * @property {ArrayLike<number>} simulatedPeakKpa
 * @property {ArrayLike<number>} measuredAreaCm2
 * @property {ArrayLike<number>} simulatedAreaCm2
 * @property {ArrayLike<number>} measuredCopApMm CoP along the foot's anterior axis, mm
 * @property {ArrayLike<number>} simulatedCopApMm
 * @property {ArrayLike<number>} measuredCopMlMm CoP along the medial axis, mm
 * @property {ArrayLike<number>} simulatedCopMlMm
 * @property {ArrayLike<number>} [measuredCopSpeedMmS] CoP speed over the plate, mm/s
 * @property {ArrayLike<number>} [simulatedCopSpeedMmS]
 * @property {RegionSeries[]} [regions] force and contact area of hind-, mid- and forefoot
 */

/**
 * @typedef {object} RegionSeries
 * @property {string} name
 * @property {ArrayLike<number>} measuredForceN
 * @property {ArrayLike<number>} simulatedForceN
 * @property {ArrayLike<number>} measuredAreaCm2
 * @property {ArrayLike<number>} simulatedAreaCm2
 */

/** A colour per region (Okabe-Ito): hindfoot green, midfoot purple, forefoot orange. */
const REGION_COLOURS = /** @type {Record<string, string>} */ ({ hindfoot: '#009e73', midfoot: '#cc79a7', forefoot: '#e69f00' });

/** @param {StanceSeries} s @returns {ChartSpec[]} */
export function chartSpecs(s) {
  const pair = (/** @type {ArrayLike<number>} */ measured, /** @type {ArrayLike<number>} */ simulated) => [
    { label: 'measured', values: measured, colour: MEASURED_COLOUR },
    { label: 'simulated', values: simulated, colour: SIMULATED_COLOUR },
  ];
  return [
    { id: 'force', title: 'Vertical force', unit: 'N', series: pair(s.measuredForceN, s.simulatedForceN) },
    { id: 'peak', title: 'Peak pressure', unit: 'kPa', series: pair(s.measuredPeakKpa, s.simulatedPeakKpa) },
    { id: 'area', title: 'Contact area', unit: 'cm²', series: pair(s.measuredAreaCm2, s.simulatedAreaCm2) },
    {
      id: 'cop',
      title: 'CoP path (anterior solid, medial dashed)',
      unit: 'mm',
      series: [
        { label: 'measured AP', values: s.measuredCopApMm, colour: MEASURED_COLOUR },
        { label: 'simulated AP', values: s.simulatedCopApMm, colour: SIMULATED_COLOUR },
        { label: 'measured ML', values: s.measuredCopMlMm, colour: MEASURED_COLOUR, dash: [4, 3] },
        { label: 'simulated ML', values: s.simulatedCopMlMm, colour: SIMULATED_COLOUR, dash: [4, 3] },
      ],
    },
    ...(s.measuredCopSpeedMmS && s.simulatedCopSpeedMmS
      ? [{ id: 'cop-speed', title: 'CoP speed', unit: 'mm/s', series: pair(s.measuredCopSpeedMmS, s.simulatedCopSpeedMmS) }]
      : []),
    ...(s.regions && s.regions.length > 0
      ? [
          { id: 'region-force', title: 'Force by region (measured solid, simulated dashed)', unit: 'N', series: regionPairs(s.regions, 'ForceN') },
          { id: 'region-area', title: 'Contact area by region (measured solid, simulated dashed)', unit: 'cm²', series: regionPairs(s.regions, 'AreaCm2') },
        ]
      : []),
  ];
}

/**
 * Measured (solid) and simulated (dashed) series of each region, in the region's colour.
 * @param {RegionSeries[]} regions
 * @param {'ForceN' | 'AreaCm2'} quantity
 */
function regionPairs(regions, quantity) {
  return regions.flatMap((r) => [
    { label: `${r.name} measured`, values: r[`measured${quantity}`], colour: REGION_COLOURS[r.name] ?? '#000000' },
    { label: `${r.name} simulated`, values: r[`simulated${quantity}`], colour: REGION_COLOURS[r.name] ?? '#000000', dash: [4, 3] },
  ]);
}

/** uPlot wants null, not NaN, for gaps. @param {ArrayLike<number>} values */
function withGaps(values) {
  return Array.from(values, (v) => (Number.isFinite(v) ? v : null));
}

export class Charts {
  /**
   * @param {HTMLElement} container
   * @param {(frame: number) => void} onSeek called with the frame nearest a click
   */
  constructor(container, onSeek) {
    this.container = container;
    this.onSeek = onSeek;
    /** @type {{ plot: uPlot, cursor: HTMLDivElement }[]} */
    this.charts = [];
    /** @type {Float64Array} */
    this.timeMs = new Float64Array(0);
    this.frame = 0;
    // The charts follow the page's width (two a row, one on a narrow screen).
    new ResizeObserver(() => {
      const width = this.chartWidth();
      for (const { plot } of this.charts) {
        if (plot.width !== width) plot.setSize({ width, height: 170 });
      }
      this.setFrame(this.frame);
    }).observe(container);
  }

  /** Width of one chart, CSS px: half the container, or all of it when that is narrow. */
  chartWidth() {
    const available = this.container.clientWidth || 900;
    return available < 560 ? Math.max(200, available - 8) : Math.floor(available / 2) - 16;
  }

  /**
   * Shows new series: new data in the same charts when only the values changed (a model
   * change), else rebuilt charts (a new trial or stance).
   * @param {StanceSeries} series
   */
  setSeries(series) {
    const specs = chartSpecs(series);
    const sameFrames =
      this.charts.length === specs.length &&
      series.timeMs.length === this.timeMs.length &&
      series.timeMs.every((t, i) => t === this.timeMs[i]);
    if (sameFrames) {
      specs.forEach((spec, i) => {
        const data = [Array.from(series.timeMs), ...spec.series.map((s) => withGaps(s.values))];
        this.charts[i].plot.setData(/** @type {uPlot.AlignedData} */ (data));
      });
      this.setFrame(this.frame);
      return;
    }
    for (const { plot } of this.charts) plot.destroy();
    this.container.replaceChildren();
    this.timeMs = series.timeMs;
    const width = this.chartWidth();
    this.charts = specs.map((spec) => {
      const figure = document.createElement('figure');
      figure.className = 'chart';
      figure.dataset.chart = spec.id;
      this.container.append(figure);
      const plot = new uPlot(
        {
          title: spec.title,
          width,
          height: 170,
          scales: { x: { time: false } },
          axes: [{ label: 'stance time (ms)' }, { label: spec.unit, size: 56 }],
          cursor: { drag: { x: false, y: false } },
          legend: { live: false },
          // uPlot lays out in a microtask: place the frame line once it is ready.
          hooks: { ready: [() => this.setFrame(this.frame)] },
          series: [
            { label: 'ms' },
            ...spec.series.map((s) => ({ label: s.label, stroke: s.colour, dash: s.dash, width: 1.5 })),
          ],
        },
        /** @type {uPlot.AlignedData} */ ([Array.from(series.timeMs), ...spec.series.map((s) => withGaps(s.values))]),
        figure,
      );
      const cursor = document.createElement('div');
      cursor.className = 'chart-cursor';
      plot.over.append(cursor);
      plot.over.addEventListener('click', () => {
        const index = plot.cursor.idx;
        if (index !== null && index !== undefined) this.onSeek(index);
      });
      return { plot, cursor };
    });
  }

  /** Moves the frame line of every chart. @param {number} frame */
  setFrame(frame) {
    this.frame = frame;
    const t = this.timeMs[frame];
    if (t === undefined) return;
    for (const { plot, cursor } of this.charts) {
      const x = plot.valToPos(t, 'x');
      if (Number.isFinite(x)) cursor.style.transform = `translateX(${x}px)`;
    }
  }
}
