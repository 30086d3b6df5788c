// The seed 000 statistics of the open trial: per instant (IC, LR, MS, PO) and region, the
// peak pressures and their error (% of the maximal measured peak), the peak-location errors
// (% of foot length and width), contact area and force; per region over the whole stance the
// pressure- and force-time integrals (PTI, FTI) and the force RMSE; and the summary. Each
// number's cell keeps the module's value in data-value, the text is rounded for people.

/**
 * Short name of a comparison area as serde writes it: "foot", {"subarea": "forefoot"}, ...
 * @param {unknown} area
 * @returns {string}
 */
export function areaLabel(area) {
  if (typeof area === 'string') return area;
  if (area !== null && typeof area === 'object') {
    const values = Object.values(area);
    if (values.length === 1 && typeof values[0] === 'string') return values[0];
  }
  return JSON.stringify(area);
}

/**
 * Columns of the instants table: key in the module's entry, header, decimals.
 * @type {[string, string, number][]}
 */
export const INSTANT_COLUMNS = [
  ['measured_peak_kpa', 'measured peak (kPa)', 1],
  ['simulated_peak_kpa', 'simulated peak (kPa)', 1],
  ['peak_error_pct', 'peak error (% of max)', 1],
  ['ap_error_pct', 'peak location AP error (% length)', 1],
  ['ml_error_pct', 'peak location ML error (% width)', 1],
  ['measured_contact_area_cm2', 'measured area (cm²)', 1],
  ['simulated_contact_area_cm2', 'simulated area (cm²)', 1],
  ['measured_force_n', 'measured force (N)', 1],
  ['simulated_force_n', 'simulated force (N)', 1],
];

/** Summary entries: path in the statistics object, label, decimals. @type {[string[], string, number][]} */
export const SUMMARY_ITEMS = [
  [['vertical_force_rmse_n'], 'vertical force RMSE (N)', 1],
  [['vertical_force_rmse_pct'], 'vertical force RMSE (% of the largest measured force)', 2],
  [['cop', 'mean_mm'], 'CoP path error, mean (mm)', 1],
  [['cop', 'max_mm'], 'CoP path error, max (mm)', 1],
  [['foot_length_mm'], 'foot length (mm)', 0],
  [['foot_width_mm'], 'foot width (mm)', 0],
];

/**
 * A number for people: fixed decimals, an en dash when missing.
 * @param {unknown} value
 * @param {number} decimals
 */
export function formatNumber(value, decimals) {
  return typeof value === 'number' && Number.isFinite(value) ? value.toFixed(decimals) : '–';
}

/** Summary entries a pressure-driven trial matches by construction (its loads are the maps'). */
const MATCHED_BY_CONSTRUCTION = new Set(['vertical_force_rmse_n', 'vertical_force_rmse_pct', 'cop.mean_mm', 'cop.max_mm']);

/**
 * A table's header row of column headings.
 * @param {HTMLTableElement} table
 * @param {string[]} texts
 */
function headerRow(table, texts) {
  const head = table.createTHead().insertRow();
  for (const text of texts) {
    const th = document.createElement('th');
    th.scope = 'col';
    th.textContent = text;
    head.append(th);
  }
}

/**
 * One cell per column: the module's value in data-value, rounded for people in the text.
 * @param {HTMLTableRowElement} row
 * @param {any} entry
 * @param {[string, string, number][]} columns
 */
function valueCells(row, entry, columns) {
  for (const [key, , decimals] of columns) {
    const cell = row.insertCell();
    cell.dataset.key = key;
    cell.dataset.value = String(entry[key]);
    cell.textContent = formatNumber(entry[key], decimals);
  }
}

/**
 * @typedef {object} StatisticsContext
 * @property {number} first the stance's first recording frame (the table numbers frames as the timeline does)
 * @property {string} drive `force_plate` or `pressure`
 */

/**
 * @param {HTMLTableElement} table
 * @param {HTMLElement} summary a <dl>
 * @param {any} statistics the module's `statistics()` (seed 000 StanceComparison)
 * @param {(frame: number) => void} onSeek jump to an instant's frame (recording frame)
 * @param {StatisticsContext} [context]
 */
export function showStatistics(table, summary, statistics, onSeek, context = { first: 0, drive: 'force_plate' }) {
  summary.replaceChildren();
  for (const [path, label, decimals] of SUMMARY_ITEMS) {
    const value = path.reduce((node, key) => node?.[key], statistics);
    const key = path.join('.');
    const dt = document.createElement('dt');
    dt.textContent = label;
    const dd = document.createElement('dd');
    dd.dataset.key = key;
    dd.dataset.value = String(value);
    dd.textContent = formatNumber(value, decimals);
    summary.append(dt, dd);
    if (context.drive === 'pressure' && MATCHED_BY_CONSTRUCTION.has(key)) {
      const note = document.createElement('dd');
      note.className = 'by-construction';
      note.textContent = 'near zero by construction: the loads are these maps’ own total and centre';
      summary.append(note);
    }
  }

  table.replaceChildren();
  const caption = table.createCaption();
  caption.textContent = `Seed 000 metrics, contact threshold ${formatNumber(statistics?.contact_threshold_kpa, 0)} kPa`;
  headerRow(table, ['instant', 'region', 'stance frame', ...INSTANT_COLUMNS.map((c) => c[1])]);
  const body = table.createTBody();
  for (const entry of statistics?.instants ?? []) {
    const row = body.insertRow();
    row.dataset.instant = entry.instant;
    row.dataset.area = entry.area_name ?? areaLabel(entry.area);
    const th = document.createElement('th');
    th.scope = 'row';
    const jump = document.createElement('button');
    jump.type = 'button';
    jump.textContent = entry.instant;
    jump.title = `jump to ${entry.instant} (stance frame ${entry.frame - context.first})`;
    jump.addEventListener('click', () => onSeek(entry.frame));
    th.append(jump);
    row.append(th);
    row.insertCell().textContent = row.dataset.area ?? '';
    const frameCell = row.insertCell();
    frameCell.dataset.recordingFrame = String(entry.frame);
    frameCell.textContent = String(entry.frame - context.first);
    valueCells(row, entry, INSTANT_COLUMNS);
  }
}

/**
 * The instants table as CSV (the module's numbers, unrounded).
 * @param {any} statistics
 * @returns {string}
 */
export function statisticsCsv(statistics) {
  const lines = [['instant', 'region', 'frame', ...INSTANT_COLUMNS.map((c) => c[0])].join(',')];
  for (const entry of statistics?.instants ?? []) {
    const values = INSTANT_COLUMNS.map(([key]) => (typeof entry[key] === 'number' ? String(entry[key]) : ''));
    lines.push([entry.instant, entry.area_name ?? areaLabel(entry.area), entry.frame, ...values].join(','));
  }
  lines.push('');
  lines.push('summary,value');
  for (const [path] of SUMMARY_ITEMS) {
    const value = path.reduce((node, key) => node?.[key], statistics);
    lines.push(`${path.join('.')},${typeof value === 'number' ? value : ''}`);
  }
  return `${lines.join('\n')}\n`;
}

/**
 * Columns of the regions table: key in the module's area entry, header, decimals.
 * @type {[string, string, number][]}
 */
export const REGION_COLUMNS = [
  ['measured_pti_kpa_s', 'measured PTI (kPa·s)', 1],
  ['simulated_pti_kpa_s', 'simulated PTI (kPa·s)', 1],
  ['measured_fti_n_s', 'measured FTI (N·s)', 1],
  ['simulated_fti_n_s', 'simulated FTI (N·s)', 1],
  ['force_rmse_n', 'force RMSE (N)', 1],
];

/**
 * The whole-stance numbers of each region: pressure-time integral of its peak pressure,
 * force-time integral, and the force RMSE over the stance (the module's `areas`).
 * @param {HTMLTableElement} table
 * @param {any} statistics the module's `statistics()`
 */
export function showRegionTable(table, statistics) {
  table.replaceChildren();
  table.createCaption().textContent = 'Regions over the whole stance';
  headerRow(table, ['region', ...REGION_COLUMNS.map((c) => c[1])]);
  const body = table.createTBody();
  for (const entry of statistics?.areas ?? []) {
    const row = body.insertRow();
    row.dataset.area = entry.area_name ?? areaLabel(entry.area);
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = row.dataset.area ?? '';
    row.append(th);
    valueCells(row, entry, REGION_COLUMNS);
  }
}
