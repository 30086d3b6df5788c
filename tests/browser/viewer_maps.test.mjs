// The viewer's maps in headless Chromium: each cell shows the module's value on the legend's
// scales, the foot is drawn toes up with the medial side where it belongs, the hover and
// keyboard readouts name the cell; and drawPressureMap puts cells in their places.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openViewer, useBrowser } from './viewer_helpers.mjs';

useBrowser();

test('each map shows the module value of a cell in that cell, on the scales of the legend', async () => {
  const { page, problems } = await openViewer();
  // Overlays off, so that the cells' own colours are read.
  await page.selectOption('#regions', 'none');
  await page.uncheck('#show-peaks');
  await page.uncheck('#show-cop');
  const result = await page.evaluate(async () => {
    const served = '/web/maps.js'; // a URL of the served page, not a path for tsc
    /** @type {typeof import('../../web/maps.js')} */
    const { PRESSURE_TABLE, DIFFERENCE_TABLE } = await import(served);
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const session = viewer.session;
    const f = session.first + viewer.frame;
    const measured = session.session.measuredFrameView(f).slice();
    const simulated = session.session.simulatedFrameView(f).slice();
    const maxKpa = viewer.maps.maxKpa;
    /** @param {string} id @param {number} cell */
    const pixel = (id, cell) => {
      const canvas = /** @type {HTMLCanvasElement} */ (document.getElementById(id));
      const centre = viewer.maps.matrix.transformPoint({
        x: (cell % session.cols) + 0.5,
        y: Math.floor(cell / session.cols) + 0.5,
      });
      const copy = document.createElement('canvas');
      copy.width = canvas.width;
      copy.height = canvas.height;
      const context = copy.getContext('2d', { willReadFrequently: true });
      if (context === null) throw new Error('no 2D context');
      context.drawImage(canvas, 0, 0);
      return [...context.getImageData(Math.floor(centre.x), Math.floor(centre.y), 1, 1).data];
    };
    /** @param {Uint32Array} table @param {number} entry */
    const colour = (table, entry) => [...new Uint8Array(table.buffer, entry * 4, 4)];
    // The measured peak cell, a simulated loaded cell, and an unloaded cell.
    let peak = 0;
    for (let i = 1; i < measured.length; i += 1) if (measured[i] > measured[peak]) peak = i;
    const unloaded = measured.findIndex((/** @type {number} */ v, /** @type {number} */ i) => !(v > 0) && !(simulated[i] > 0));
    const top = PRESSURE_TABLE.length - 1;
    const half = (DIFFERENCE_TABLE.length - 1) / 2;
    const limit = viewer.maps.differenceLimitKpa;
    const diffEntry = Math.max(0, Math.min(2 * half, Math.floor(half + ((simulated[peak] - measured[peak]) * half) / limit + 0.5)));
    return {
      maxKpa,
      moduleMax: session.session.maxKpa(),
      differenceLimit: viewer.maps.differenceLimitKpa,
      moduleMaxDifference: session.session.maxAbsDifferenceKpa(),
      typicalDifference: (() => {
        // 99th percentile of |difference| over the stance's cells where either map is loaded.
        const all = [];
        for (let k = 0; k < session.frameCount; k += 1) {
          const d = session.session.differenceFrameView(session.first + k);
          for (const v of d) if (v !== 0) all.push(Math.abs(v));
        }
        all.sort((a, b) => a - b);
        return all[Math.floor(0.99 * (all.length - 1))];
      })(),
      measuredPeak: { shown: pixel('map-measured', peak), expected: colour(PRESSURE_TABLE, Math.min(top, Math.floor((measured[peak] * top) / maxKpa + 0.5))) },
      simulatedAtPeak: {
        shown: pixel('map-simulated', peak),
        expected: simulated[peak] > 0 ? colour(PRESSURE_TABLE, Math.min(top, Math.floor((simulated[peak] * top) / maxKpa + 0.5))) : [0, 0, 0, 0],
      },
      differenceAtPeak: { shown: pixel('map-difference', peak), expected: colour(DIFFERENCE_TABLE, diffEntry) },
      unloaded: unloaded < 0 ? null : pixel('map-measured', unloaded),
    };
  });
  // The shared scale covers every frame of both maps, rounded up to 50 kPa.
  assert.ok(result.maxKpa >= result.moduleMax && result.maxKpa < result.moduleMax + 50, JSON.stringify(result));
  // The difference scale is symmetric and ends at 99 % of the differences, rounded up to 10 kPa
  // (50 above 100 kPa): typical errors show, the few larger ones are drawn at full colour.
  const step = result.typicalDifference <= 100 ? 10 : 50;
  assert.ok(
    result.differenceLimit >= result.typicalDifference && result.differenceLimit < result.typicalDifference + step + 1e-9,
    JSON.stringify(result),
  );
  assert.ok(result.differenceLimit <= result.moduleMaxDifference + step, JSON.stringify(result));
  assert.deepEqual(result.measuredPeak.shown, result.measuredPeak.expected);
  assert.deepEqual(result.simulatedAtPeak.shown, result.simulatedAtPeak.expected);
  assert.deepEqual(result.differenceAtPeak.shown, result.differenceAtPeak.expected);
  if (result.unloaded !== null) assert.equal(result.unloaded[3], 0, 'unloaded cells are transparent');

  // Seen from above with the toes up: the foot frame's anterior axis points up on screen and
  // its medial axis to the left for a right foot (to the right for a left one).
  const axes = await page.evaluate(() => {
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const session = viewer.session;
    const frame = session.session.footFrame();
    /** @param {[number, number]} v grid-frame unit vector @returns {[number, number]} screen direction */
    const screen = (v) => {
      const m = viewer.maps.matrix;
      const a = m.transformPoint({ x: 0, y: 0 });
      const b = m.transformPoint({ x: v[0] / session.colPitchM, y: v[1] / session.rowPitchM });
      return [b.x - a.x, b.y - a.y];
    };
    return { side: session.side, anterior: screen(frame.anterior), medial: screen(frame.medial) };
  });
  // Turned by a multiple of 90 degrees to the nearest axis: within 45 degrees of up.
  assert.ok(-axes.anterior[1] > Math.abs(axes.anterior[0]), JSON.stringify(axes));
  assert.ok((axes.side === 'right' ? -1 : 1) * axes.medial[0] > Math.abs(axes.medial[1]), JSON.stringify(axes));

  // The hover readout names the cell's values and region.
  const hover = await page.evaluate(() => {
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const session = viewer.session;
    const f = session.first + viewer.frame;
    const measured = session.session.measuredFrameView(f).slice();
    let peak = 0;
    for (let i = 1; i < measured.length; i += 1) if (measured[i] > measured[peak]) peak = i;
    const centre = viewer.maps.matrix.transformPoint({ x: (peak % session.cols) + 0.5, y: Math.floor(peak / session.cols) + 0.5 });
    const canvas = /** @type {HTMLCanvasElement} */ (document.getElementById('map-measured'));
    const box = canvas.getBoundingClientRect();
    return {
      x: box.left + (centre.x * box.width) / canvas.width,
      y: box.top + (centre.y * box.height) / canvas.height,
      row: Math.floor(peak / session.cols),
      col: peak % session.cols,
      kpa: measured[peak],
    };
  });
  await page.mouse.move(hover.x, hover.y);
  const text = (await page.textContent('#hover')) ?? '';
  assert.ok(text.includes(`row ${hover.row}, column ${hover.col}`), text);
  assert.ok(text.includes(`measured ${hover.kpa.toFixed(1)} kPa`), text);
  assert.match(text, /region \w+/);

  // The keyboard reaches the same readout: focus a map, arrows move the cell (frame unchanged).
  const frame = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame);
  await page.focus('#map-simulated');
  const focused = (await page.textContent('#hover')) ?? '';
  await page.keyboard.press('ArrowUp');
  const moved = (await page.textContent('#hover')) ?? '';
  assert.match(focused, /^row \d+, column \d+: measured/);
  assert.match(moved, /^row \d+, column \d+: measured/);
  assert.notEqual(moved.split(':')[0], focused.split(':')[0], 'the arrow moved the readout cell');
  assert.equal(await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.frame), frame);
  assert.deepEqual(problems, []);
  await page.close();
});

test('drawPressureMap paints each cell of a rows x cols map in its place', async () => {
  const { page, problems } = await openViewer();
  // A 2 x 3 map on a 300 x 200 canvas: each cell is 100 x 100 px; sample cell centres.
  const pixels = await page.evaluate(async () => {
    const served = '/web/pressure_map.js'; // a URL of the served page, not a path for tsc
    /** @type {typeof import('../../web/pressure_map.js')} */
    const { drawPressureMap, VIRIDIS } = await import(served);
    const canvas = document.createElement('canvas');
    canvas.width = 300;
    canvas.height = 200;
    drawPressureMap(canvas, [0, 100, 200, 300, 400, 500], 2, 3, 400);
    const context = canvas.getContext('2d');
    if (context === null) throw new Error('no 2D context');
    const image = context.getImageData(0, 0, canvas.width, canvas.height).data;
    const centres = [];
    for (let row = 0; row < 2; row += 1) {
      for (let col = 0; col < 3; col += 1) {
        const offset = ((row * 100 + 50) * canvas.width + col * 100 + 50) * 4;
        centres.push([...image.slice(offset, offset + 4)]);
      }
    }
    return { centres, table: [...VIRIDIS] };
  });
  const top = pixels.table.length / 3 - 1;
  const entry = (/** @type {number} */ kpa) => {
    const i = Math.round(Math.min(kpa / 400, 1) * top) * 3;
    return [...pixels.table.slice(i, i + 3), 255];
  };
  assert.deepEqual(pixels.centres, [
    [0, 0, 0, 0], // 0 kPa: unloaded, transparent
    entry(100),
    entry(200),
    entry(300), // row 1 starts here: row-major, row 0 at the top
    entry(400),
    entry(500), // clamped to the top colour
  ]);
  assert.deepEqual(problems, []);
  await page.close();
});

/**
 * Installs `window.readPixels(canvas, x, y, w, h)`: RGBA bytes read back from a copy of the
 * canvas made for reading (the page's own canvases are not, and repeated reads of them warn).
 * @param {import('playwright-core').Page} page
 */
function installReadPixels(page) {
  return page.evaluate(() => {
    /** @type {any} */ (window).readPixels = (/** @type {HTMLCanvasElement} */ canvas, /** @type {number} */ x, /** @type {number} */ y, /** @type {number} */ w, /** @type {number} */ h) => {
      const copy = document.createElement('canvas');
      copy.width = canvas.width;
      copy.height = canvas.height;
      const context = copy.getContext('2d', { willReadFrequently: true });
      context?.drawImage(canvas, 0, 0);
      return context?.getImageData(x, y, w, h).data ?? new Uint8ClampedArray();
    };
  });
}

test('the scales can be typed and locked, low cells hidden, cells above a clinical threshold outlined, and the sides named', async () => {
  const { page, problems } = await openViewer();
  await installReadPixels(page);
  await page.selectOption('#regions', 'none');
  await page.uncheck('#show-peaks');
  await page.uncheck('#show-cop');
  const state = () =>
    page.evaluate(() => {
      const viewer = /** @type {any} */ (window).stancelab.viewer;
      const canvas = /** @type {HTMLCanvasElement} */ (document.getElementById('map-measured'));
      const data = /** @type {any} */ (window).readPixels(canvas, 0, 0, canvas.width, canvas.height);
      let [opaque, orange] = [0, 0];
      for (let i = 0; i < data.length; i += 4) {
        opaque += data[i + 3] === 255 ? 1 : 0;
        // The outline's colour (#e66100), allowing for anti-aliasing.
        orange += data[i] > 200 && data[i + 1] > 70 && data[i + 1] < 130 && data[i + 2] < 40 ? 1 : 0;
      }
      return {
        maxKpa: viewer.maps.maxKpa,
        differenceLimitKpa: viewer.maps.differenceLimitKpa,
        topTick: document.querySelector('#legend-pressure-ticks span')?.textContent,
        diffTick: document.querySelector('#legend-difference-ticks span')?.textContent,
        opaque,
        orange,
        peakKpa: Math.max(...viewer.session.session.measuredFrameView(viewer.session.first + viewer.frame)),
      };
    });
  const auto = await state();
  assert.equal(Number(await page.inputValue('#scale-max')), auto.maxKpa, 'the automatic top is shown');

  // Typing a top locks it, through a model change too; unlocking goes back to the results'.
  await page.fill('#scale-max', '120');
  assert.equal(await page.isChecked('#scale-lock'), true);
  await page.fill('#difference-max', '30');
  let s = await state();
  assert.equal(s.maxKpa, 120);
  assert.equal(s.topTick, '120 kPa');
  assert.equal(s.differenceLimitKpa, 30);
  assert.equal(s.diffTick, '+30 kPa');
  const k = Number(await page.inputValue('#model-law-stiffness_pa_per_m'));
  await page.fill('#model-law-stiffness_pa_per_m', String(2 * k));
  await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.modelPanel.settled);
  s = await state();
  assert.equal(s.maxKpa, 120, 'a locked scale stays through a model change');
  await page.uncheck('#scale-lock');
  s = await state();
  assert.notEqual(s.maxKpa, 120);
  assert.equal(Number(await page.inputValue('#scale-max')), s.maxKpa);

  // A display threshold hides the low cells.
  await page.fill('#display-threshold', String(Math.round(s.peakKpa / 2)));
  const hidden = await state();
  assert.ok(hidden.opaque < s.opaque && hidden.opaque > 0, `${hidden.opaque} of ${s.opaque} cells' pixels left`);
  await page.fill('#display-threshold', '0');

  // Cells above the clinical threshold are outlined (none above a threshold over the peak).
  assert.equal((await state()).orange, 0);
  await page.fill('#clinical-threshold', String(Math.round(s.peakKpa / 2)));
  await page.check('#show-clinical');
  assert.ok((await state()).orange > 0, 'outlined');
  await page.fill('#clinical-threshold', String(Math.ceil(s.peakKpa + 10)));
  assert.equal((await state()).orange, 0, 'nothing above the peak');

  // The synthetic right foot, seen from above with the toes up: medial on the left.
  assert.equal(await page.textContent('#orientation'), 'Seen from above, toes up, heel down; right foot: medial on the left, lateral on the right.');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the whole-stance peak picture, the regions table and the region and CoP-speed charts hold the module numbers', async () => {
  const { page, problems } = await openViewer();
  await page.selectOption('#map-view', 'peak');
  const peak = await page.evaluate(() => {
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const session = viewer.session;
    const picture = session.peakFrame();
    const series = session.session.series('peak_kpa', 'measured').slice(session.first, session.first + session.frameCount);
    return { pictureMax: Math.max(...picture.measured), seriesMax: Math.max(...series), simulatedMax: Math.max(...picture.simulated), simulatedSeriesMax: Math.max(...session.session.series('peak_kpa', 'simulated').slice(session.first, session.first + session.frameCount)) };
  });
  // Each cell's peak over the stance: its largest cell is the largest per-frame peak (f32 kPa).
  assert.ok(Math.abs(peak.pictureMax - peak.seriesMax) <= 1e-4 * peak.seriesMax, JSON.stringify(peak));
  assert.ok(Math.abs(peak.simulatedMax - peak.simulatedSeriesMax) <= 1e-4 * peak.simulatedSeriesMax, JSON.stringify(peak));
  await page.focus('#map-measured');
  assert.match((await page.textContent('#hover')) ?? '', /^row \d+, column \d+ \(peak over the stance\): measured/);

  // The regions table shows the module's PTI, FTI and force RMSE per area.
  const table = await page.evaluate(() => {
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const rows = [...document.querySelectorAll('#regions-table tbody tr')].map((row) => ({
      area: /** @type {HTMLElement} */ (row).dataset.area,
      cells: [.../** @type {NodeListOf<HTMLElement>} */ (row.querySelectorAll('td[data-key]'))].map((td) => [td.dataset.key ?? '', td.textContent]),
    }));
    return { rows, areas: viewer.session.session.statistics().areas };
  });
  assert.equal(table.rows.length, table.areas.length);
  assert.ok(table.rows.length >= 4);
  table.rows.forEach((row, i) => {
    for (const [key, text] of row.cells) assert.equal(text, Number(table.areas[i][key]).toFixed(1), `${row.area} ${key}`);
  });

  // Charts: CoP speed, force and contact area by region; each region's force is at most the
  // whole foot's at every frame.
  const charts = await page.$$eval('#charts figure.chart', (figures) => figures.map((f) => /** @type {HTMLElement} */ (f).dataset.chart));
  assert.deepEqual(charts, ['force', 'peak', 'area', 'cop', 'cop-speed', 'region-force', 'region-area']);
  const forces = await page.evaluate(() => {
    const s = /** @type {any} */ (window).stancelab.viewer.session.series;
    return { foot: Array.from(s.measuredForceN), regions: s.regions.map((/** @type {any} */ r) => Array.from(r.measuredForceN)), speed: Array.from(s.measuredCopSpeedMmS) };
  });
  for (let k = 0; k < forces.foot.length; k += 1) {
    const sum = forces.regions.reduce((/** @type {number} */ a, /** @type {number[]} */ r) => a + (r[k] ?? 0), 0);
    assert.ok(sum <= forces.foot[k] * (1 + 1e-9) + 1e-9, `frame ${k}: regions ${sum} N over the foot's ${forces.foot[k]} N`);
  }
  // Walking: the CoP moves along the foot at tens to hundreds of mm/s over most of the stance.
  const finite = forces.speed.filter(Number.isFinite).sort((a, b) => a - b);
  const median = finite[Math.floor(finite.length / 2)];
  assert.ok(median > 20 && median < 2000, `median CoP speed ${median} mm/s`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a second trial is drawn beside the first at the same percentage of stance and on one scale', async () => {
  const { page, problems } = await openViewer();
  await installReadPixels(page);
  await page.setInputFiles('#second-file', new URL('../../examples/tekscan/FrasP01R.asf', import.meta.url).pathname);
  await page.waitForSelector('#second-figure:not([hidden])', { timeout: 30_000 });
  assert.match((await page.textContent('#second-caption')) ?? '', /^FrasP01R\.asf, right foot, measured: stance frame \d+ \(\d+ %\)$/);
  const result = await page.evaluate(async () => {
    const served = '/web/maps.js';
    /** @type {typeof import('../../web/maps.js')} */
    const { PRESSURE_TABLE } = await import(served);
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    const first = viewer.session;
    const second = viewer.second;
    const fraction = viewer.frame / (first.frameCount - 1);
    const k = Math.round(fraction * (second.frameCount - 1));
    const values = second.frame(k).measured.slice();
    let peak = 0;
    for (let i = 1; i < values.length; i += 1) if (values[i] > values[peak]) peak = i;
    const centre = viewer.secondMap.matrix.transformPoint({ x: (peak % second.cols) + 0.5, y: Math.floor(peak / second.cols) + 0.5 });
    const canvas = /** @type {HTMLCanvasElement} */ (document.getElementById('map-second'));
    const shown = [.../** @type {any} */ (window).readPixels(canvas, Math.floor(centre.x), Math.floor(centre.y), 1, 1)];
    const top = PRESSURE_TABLE.length - 1;
    const entry = Math.min(top, Math.floor((values[peak] * top) / viewer.maps.maxKpa + 0.5));
    return {
      shown,
      expected: [...new Uint8Array(PRESSURE_TABLE.buffer, entry * 4, 4)],
      maxKpa: viewer.maps.maxKpa,
      firstMax: first.maxKpa,
      secondMax: second.maxKpa,
    };
  });
  // One scale that covers both trials, rounded up to 50 kPa.
  const both = Math.max(result.firstMax, result.secondMax);
  assert.ok(result.maxKpa >= both && result.maxKpa < both + 50, JSON.stringify(result));
  assert.deepEqual(result.shown, result.expected, 'the second map shows its peak cell on the shared scale');
  await page.selectOption('#map-view', 'peak');
  assert.match((await page.textContent('#second-caption')) ?? '', /each cell’s peak over the stance$/);
  await page.click('#second-close');
  assert.equal(await page.isHidden('#second-figure'), true);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the region outlines carry their names at the regions’ centres', async () => {
  const { page, problems } = await openViewer();
  const labels = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.maps.regionLabels.map((/** @type {any} */ l) => l.name));
  assert.deepEqual(labels, ['hindfoot', 'midfoot', 'forefoot']);
  await page.selectOption('#regions', 'fine');
  const fine = await page.evaluate(() => /** @type {any} */ (window).stancelab.viewer.maps.regionLabels.map((/** @type {any} */ l) => l.name));
  assert.deepEqual(fine, ['medial heel', 'lateral heel', 'midfoot', 'MTH 1', 'MTH 2', 'MTH 3', 'MTH 4', 'MTH 5', 'hallux', 'lesser toes']);
  // The forefoot's name sits above the hindfoot's on screen (toes up).
  const y = await page.evaluate(() => {
    const maps = /** @type {any} */ (window).stancelab.viewer.maps;
    const viewer = /** @type {any} */ (window).stancelab.viewer;
    viewer.maps.setRegions(viewer.session.regions.subarea);
    const at = (/** @type {string} */ name) => {
      const l = maps.regionLabels.find((/** @type {any} */ r) => r.name === name);
      return maps.matrix.transformPoint({ x: l.x, y: l.y }).y;
    };
    return { forefoot: at('forefoot'), hindfoot: at('hindfoot') };
  });
  assert.ok(y.forefoot < y.hindfoot, JSON.stringify(y));
  assert.deepEqual(problems, []);
  await page.close();
});
