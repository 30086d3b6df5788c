// The "Diagnose" panel: runs the discrepancy workflow in a Web Worker with a
// progress bar and cancel, then shows the named effects with their parameters and evidence,
// every candidate's score, the residual maps before and after (simulated minus measured, kPa,
// RdBu: red = simulation above measurement) and the seed 000 error table before and after,
// and the sole it ran on: generic or personalised, with the held-out error on each and the
// fitted plantar relief as a plan-view map (web/relief_map.js). The final model is proposed:
// "Apply the final model" hands it to the page (`onModel`), which makes it the current model;
// until then, and after a failed or cancelled diagnosis, the page's trial and model stay as
// they are.

import { interpolateRdBu } from 'd3-scale-chromatic';

import { drawRelief, drawReliefRamp, hasRelief, reliefSummary } from './relief_map.js';

/**
 * @typedef {object} DiagnoseInput
 * @property {Uint8Array} bytes
 * @property {string} fileName
 * @property {object} [model] the current ModelConfig
 * @property {number} [stance] the footprint the page compares (0-based)
 * @property {string} [side] the side the page set (`left`, `right`), if any
 * @property {{ bytes: Uint8Array, fileName: string }[]} [kinetics] plate and marker files added to the trial
 */

/**
 * @typedef {object} DiagnosePanelOptions
 * @property {() => Promise<DiagnoseInput | null>} getTrialBytes the current trial (null: none)
 * @property {(model: object) => void} onModel receives the final model
 */

/**
 * @param {string} tag
 * @param {Record<string, string>} [attrs]
 * @param {string} [text]
 * @returns {HTMLElement}
 */
function el(tag, attrs = {}, text = '') {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text !== '') node.textContent = text;
  return node;
}

/** @param {number} v @param {number} [digits] */
function fmt(v, digits = 3) {
  return Number.isFinite(v) ? Number(v).toPrecision(digits) : '-';
}

/**
 * Draws one residual map (kPa) into a canvas, symmetric colour scale +-limitKpa.
 * @param {HTMLCanvasElement} canvas
 * @param {Float32Array} values rows x cols
 * @param {number} rows
 * @param {number} cols
 * @param {number} limitKpa
 */
export function drawResidual(canvas, values, rows, cols, limitKpa) {
  canvas.width = cols;
  canvas.height = rows;
  // Shown at the size of the page's maps, each cell a sharp square.
  const cellPx = Math.max(3, Math.floor(360 / Math.max(rows, cols, 1)));
  canvas.style.width = `${cols * cellPx}px`;
  canvas.style.height = `${rows * cellPx}px`;
  canvas.style.imageRendering = 'pixelated';
  const ctx = canvas.getContext('2d');
  if (ctx === null) return;
  const image = ctx.createImageData(cols, rows);
  for (let i = 0; i < rows * cols; i += 1) {
    const v = values[i] ?? 0;
    const o = i * 4;
    if (v === 0) {
      image.data[o + 3] = 0;
      continue;
    }
    const t = Math.min(1, Math.max(0, 0.5 + 0.5 * (v / limitKpa)));
    const rgb = interpolateRdBu(1 - t).match(/\d+/g) ?? ['0', '0', '0'];
    image.data[o] = Number(rgb[0]);
    image.data[o + 1] = Number(rgb[1]);
    image.data[o + 2] = Number(rgb[2]);
    image.data[o + 3] = 255;
  }
  ctx.putImageData(image, 0, 0);
}

/**
 * The seed 000 peak-pressure error table of a comparison: instant x area.
 * @param {any} comparison
 * @returns {Map<string, number | null>}
 */
function peakErrors(comparison) {
  /** @type {Map<string, number | null>} */
  const out = new Map();
  for (const m of comparison?.instants ?? []) {
    out.set(`${m.instant} ${areaName(m.area)}`, m.peak_error_pct ?? null);
  }
  return out;
}

/**
 * An area as people say it: "foot", "forefoot", "MTH 1" (serde writes `{"subarea": ...}`).
 * @param {unknown} area
 * @returns {string}
 */
export function areaName(area) {
  if (typeof area === 'string') return area;
  if (area !== null && typeof area === 'object') {
    const values = Object.values(area);
    if (values.length === 1 && typeof values[0] === 'string') return values[0].replaceAll('_', ' ');
  }
  return String(area);
}

/** What each catalogue effect means, for people. */
export const EFFECT_WORDS = /** @type {Record<string, string>} */ ({
  damping: 'damping: the tissue loses energy as it is loaded and unloaded',
  'nonlinear-stiffness': 'nonlinear stiffness: the tissue stiffens as it is compressed',
  'regional-stiffness': 'regional stiffness: heel, midfoot and forefoot tissue differ in stiffness',
  'thickness-stiffness': 'thickness-following stiffness: thinner tissue is stiffer',
  'geometry-offset': 'geometry offset: the foot sits shifted or turned from where the model puts it',
  'toe-flexion': 'toe flexion: the toes bend more at push-off than the model bends them',
  'sensor-blur': 'sensor blur: the sensor spreads each pressure over its neighbours',
  'sensor-saturation': 'sensor saturation: the sensor clips high pressures',
});

/**
 * A fitted parameter's name as people read it: `damping.dissipation_s_per_m` ->
 * `dissipation (s/m)`, `stiffness_pa_per_m` -> `stiffness (MPa/m)` with its value scaled.
 * @param {string} name
 * @param {{ value: number, standard_error: number | null }} estimate
 * @returns {string}
 */
export function parameterWords(name, estimate) {
  const key = name.split('.').pop() ?? name;
  const units = /** @type {[string, string, number][]} */ ([
    ['_pa_per_m', 'MPa/m', 1e-6],
    ['_s_per_m', 's/m', 1],
    ['_cells', 'cells', 1],
    ['_rad', '°', 180 / Math.PI],
    ['_pa', 'kPa', 1e-3],
    ['_m', 'mm', 1e3],
  ]);
  for (const [suffix, unit, scale] of units) {
    if (key.endsWith(suffix)) {
      const label = key.slice(0, -suffix.length).replaceAll('_', ' ');
      const se = estimate.standard_error === null || estimate.standard_error === undefined ? 'no standard error' : `± ${fmt(scale * estimate.standard_error, 2)}`;
      return `${label} ${fmt(scale * estimate.value, 4)} ${unit} (${se})`;
    }
  }
  const se = estimate.standard_error === null || estimate.standard_error === undefined ? 'no standard error' : `± ${fmt(estimate.standard_error, 2)}`;
  return `${key.replaceAll('_', ' ')} ${fmt(estimate.value, 4)} (${se})`;
}

/**
 * @typedef {object} DiagnoseMaps what the worker sends with the diagnosis
 * @property {number} rows
 * @property {number} cols
 * @property {number} frames
 * @property {Float32Array} before residuals before, frames x rows x cols, kPa
 * @property {Float32Array} after residuals after
 * @property {Float64Array} outline the sole's plan outline, sole frame, m, `[x0, y0, ...]`
 * @property {Float64Array} [personalOutline] the final model's personal outline (empty: none)
 */

/**
 * Which sole the diagnosis ended on and the held-out error on each, as one sentence.
 * @param {any} d the diagnosis JSON
 * @returns {string}
 */
function soleSentence(d) {
  const generic = fmt(d.base.rmse_held_out_kpa);
  const outline = d.outline ?? null;
  const outlineText = outline === null
    ? ''
    : outline.kept
      ? ` Personal outline (the plan fitted to the footprint) kept: held-out RMSE ${fmt(outline.calibration.rmse_held_out_kpa)} kPa.`
      : ` Personal outline tried (held-out RMSE ${fmt(outline.calibration.rmse_held_out_kpa)} kPa) and not kept: it did not lower the error.`;
  const outlineNotes = outline === null || outline.notes.length === 0 ? '' : ` ${outline.notes.join('; ')}.`;
  const kept = outline?.kept === true;
  if (d.personalised === null || d.personalised === undefined) {
    const which = kept ? 'personal outline (no relief fitted)' : 'generic (the parametric sole, no relief fitted)';
    return `Sole: ${which}. Held-out RMSE on the generic sole ${generic} kPa.${outlineText}${outlineNotes}`;
  }
  const personal = fmt(d.personalised.rmse_held_out_kpa);
  if (!hasRelief(d.final_model)) {
    const which = kept ? 'personal outline' : 'generic';
    return `Sole: ${which} (no personal relief fitted better). Held-out RMSE on the generic sole ${generic} kPa, with the personal fit ${personal} kPa.${outlineText}${outlineNotes}`;
  }
  return `Sole: personalised (a plantar relief fitted with k${kept ? ', on the personal outline' : ''}). Held-out RMSE on the generic sole ${generic} kPa, on the personal sole ${personal} kPa.${outlineText}${outlineNotes}`;
}

/**
 * The sole section: which sole, both errors, and (when a relief was fitted) the final model's
 * relief drawn over the sole's outline, with its legend.
 * @param {any} d the diagnosis JSON
 * @param {Float64Array} outline
 * @param {Float64Array | null} personalOutline the final model's personal outline (empty: none)
 * @returns {HTMLElement}
 */
function soleSection(d, outline, personalOutline) {
  const box = el('div', { class: 'diagnose-sole' });
  box.append(el('p', { 'data-role': 'sole' }, soleSentence(d)));
  const shaped = personalOutline !== null && personalOutline.length >= 6;
  if ((d.personalised === null || d.personalised === undefined) && !shaped) return box;
  const relief = d.final_model.relief ?? null;
  const canvas = /** @type {HTMLCanvasElement} */ (
    el('canvas', { class: 'relief-map', role: 'img', 'aria-label': 'personal plantar relief, seen from above, heel left' })
  );
  const limit = drawRelief(canvas, relief, outline, personalOutline);
  const ramp = /** @type {HTMLCanvasElement} */ (el('canvas', { class: 'relief-ramp', width: '160', height: '12' }));
  drawReliefRamp(ramp);
  const legend = el('div', { class: 'relief-legend' });
  legend.append(el('span', {}, `lowered \u2212${fmt(limit, 2)} mm`), ramp, el('span', {}, `+${fmt(limit, 2)} mm raised`));
  const view = shaped
    ? 'seen from above (heel left, toes right; the personal outline solid, the generic one dashed)'
    : 'seen from above (heel left, toes right, the sole outlined)';
  let caption = `Personal plantar relief of the final model, ${view}: none fitted, the sole stays the generic one.`;
  if (relief !== null) {
    const { nonzero, nodes, minMm, maxMm } = reliefSummary(relief);
    caption = nonzero === 0
      ? `Personal plantar relief of the final model, ${view}: no node of ${nodes} carries a height, the sole stays the generic one.`
      : `Personal plantar relief of the final model, ${view}: ${nonzero} of ${nodes} nodes ` +
        `${fmt(1e3 * relief.pitch_m, 2)} mm apart carry a height, ${fmt(minMm, 2)} to +${fmt(maxMm, 2)} mm. ` +
        'Grey: no relief there (the generic sole).';
  }
  const figure = el('figure', { class: 'relief-figure' });
  figure.append(canvas, legend, el('figcaption', {}, caption));
  box.append(figure);
  return box;
}

/**
 * A ModelConfig in a few words for people: the law's stiffness and dissipation, the effects
 * set, and the personal shape it carries.
 * @param {any} model
 * @returns {string}
 */
export function modelSummary(model) {
  const parts = [];
  const k = model?.law?.stiffness_pa_per_m;
  if (typeof k === 'number') parts.push(`k ${(k / 1e6).toPrecision(3)} MPa/m`);
  const c = model?.law?.dissipation_s_per_m;
  if (typeof c === 'number' && c !== 0) parts.push(`dissipation ${c.toPrecision(3)} s/m`);
  const effects = Object.entries(model?.effects ?? {})
    .filter(([, v]) => v !== null && v !== undefined && v !== false)
    .map(([name]) => name.replaceAll('_', ' '));
  if (effects.length > 0) parts.push(`effects: ${effects.join(', ')}`);
  if (model?.outline) parts.push('the personal outline');
  if (model?.relief) parts.push('the personal relief');
  return parts.length > 0 ? parts.join(', ') : 'the default model';
}

/**
 * Mounts the panel into `container`.
 * @param {HTMLElement} container
 * @param {DiagnosePanelOptions} options
 * @returns {{ destroy: () => void }}
 */
export function mountDiagnosePanel(container, { getTrialBytes, onModel }) {
  const root = el('section', { class: 'diagnose-panel' });
  const run = el('button', { type: 'button' }, 'Diagnose');
  const cancel = /** @type {HTMLButtonElement} */ (el('button', { type: 'button', disabled: '' }, 'Cancel'));
  const bar = /** @type {HTMLProgressElement} */ (el('progress', { max: '1', value: '0' }));
  const status = el('p', { class: 'diagnose-status' });
  const results = el('div', { class: 'diagnose-results' });
  root.append(run, cancel, bar, status, results);
  container.append(root);
  /** @type {Worker | null} */
  let worker = null;

  const stop = () => {
    worker?.terminate();
    worker = null;
    cancel.disabled = true;
    run.removeAttribute('disabled');
  };

  cancel.addEventListener('click', () => {
    stop();
    status.textContent = 'Cancelled.';
    bar.value = 0;
  });

  run.addEventListener('click', async () => {
    const input = await getTrialBytes();
    if (input === null) {
      status.textContent = 'Load a trial first.';
      return;
    }
    stop();
    run.setAttribute('disabled', '');
    cancel.disabled = false;
    results.replaceChildren();
    status.textContent = 'Starting...';
    const w = new Worker(new URL('./diagnose_worker.js', import.meta.url), { type: 'module' });
    worker = w;
    w.onmessage = (event) => {
      const msg = event.data;
      if (msg.type === 'progress') {
        const p = msg.progress;
        bar.value = Math.min(1, (p.step + p.fraction_of_step) / 3);
        status.textContent = `Step ${p.step + 1}: ${p.stage}`;
      } else if (msg.type === 'error') {
        stop();
        status.textContent = `Error: ${msg.message}`;
      } else if (msg.type === 'done') {
        stop();
        bar.value = 1;
        show(JSON.parse(msg.json), msg);
        propose(JSON.parse(msg.finalModel));
      }
    };
    w.onerror = (event) => {
      stop();
      status.textContent = `Error: ${event.message}`;
    };
    w.postMessage({ bytes: input.bytes, fileName: input.fileName, model: input.model, stance: input.stance, side: input.side, kinetics: input.kinetics }, [input.bytes.buffer]);
  });

  /**
   * The final model, offered: the page's model changes only when the user applies it.
   * @param {any} finalModel a ModelConfig
   */
  function propose(finalModel) {
    const box = el('div', { class: 'diagnose-apply', 'data-role': 'apply' });
    const apply = /** @type {HTMLButtonElement} */ (el('button', { type: 'button' }, 'Apply the final model'));
    const what = el('p', {}, `Final model: ${modelSummary(finalModel)}. The page keeps its current model until you apply this one.`);
    apply.addEventListener('click', () => {
      apply.disabled = true;
      apply.textContent = 'Applied to the page';
      onModel(finalModel);
    });
    box.append(what, apply);
    results.prepend(box);
  }

  /**
   * @param {any} d the diagnosis JSON
   * @param {DiagnoseMaps} maps
   */
  function show(d, maps) {
    const named = d.steps.map((/** @type {any} */ s) => s.effect);
    status.textContent = d.no_missing_effect
      ? `No missing effect: held-out RMSE ${fmt(d.base.rmse_held_out_kpa)} kPa is explained by noise.`
      : named.length > 0
        ? `Named: ${named.join(', ')}. Held-out RMSE ${fmt(d.base.rmse_held_out_kpa)} -> ${fmt(d.final_calibration.rmse_held_out_kpa)} kPa.`
        : `Nothing named. Held-out RMSE ${fmt(d.base.rmse_held_out_kpa)} kPa.`;
    const withdrawn = (d.withdrawn ?? []).map((/** @type {any} */ w) => EFFECT_WORDS[w.effect] ?? w.effect);
    if (withdrawn.length > 0) {
      status.textContent += ` Named on the generic sole, not again on the foot's own shape (withdrawn): ${withdrawn.join(', ')}.`;
    }
    if (d.unexplained) status.textContent += ` Unexplained: ${d.unexplained.summary}.`;
    results.append(soleSection(d, maps.outline, maps.personalOutline ?? null));
    d.steps.forEach((/** @type {any} */ step, /** @type {number} */ i) => {
      const box = el('div', { class: 'diagnose-step' });
      box.append(el('h4', {}, `Step ${i + 1}: ${EFFECT_WORDS[step.effect] ?? step.effect}`));
      box.append(el('p', {}, `Adding it lowers the error on the frames held out of the fit from ${fmt(step.error_before)} to ${fmt(step.error_after)} kPa.`));
      const params = el('ul');
      for (const [name, e] of Object.entries(step.parameters)) {
        params.append(el('li', {}, parameterWords(name, /** @type {any} */ (e))));
      }
      box.append(params);
      const table = el('table', { class: 'diagnose-candidates' });
      table.append(el('caption', {}, 'Every effect tried at this step (lower held-out error is better)'));
      const head = el('tr');
      for (const h of ['effect', 'held-out error (kPa)', 'improvement', 'evidence for it (\u0394BIC, negative favours it)']) head.append(el('th', { scope: 'col' }, h));
      table.append(head);
      for (const c of step.evidence.candidates) {
        const row = el('tr');
        row.append(el('td', {}, c.effect.replaceAll('-', ' ')), el('td', {}, fmt(c.rmse_held_out_kpa)),
          el('td', {}, `${(100 * c.relative_gain).toFixed(1)} %`), el('td', {}, Number.isFinite(c.delta_bic) ? c.delta_bic.toFixed(0) : '-'));
        table.append(row);
      }
      box.append(table);
      if (step.evidence.refits && step.evidence.refits.length > 0) {
        const refits = step.evidence.refits
          .map((/** @type {{ effect: string, rmse_held_out_kpa: number }} */ r) => `${r.effect} ${fmt(r.rmse_held_out_kpa)} kPa`)
          .join(', ');
        box.append(el('p', {}, `Refitted in full (lowest named): ${refits}`));
      }
      const sig = step.evidence.signatures;
      const details = el('details');
      details.append(el('summary', {}, 'Technical evidence'));
      box.append(details);
      details.append(el('p', {}, `Evidence: ${step.evidence.clusters.significant.length} significant clusters ` +
        `(noise ${fmt(step.evidence.clusters.sigma_kpa)} kPa); rate r = ${fmt(sig.rate_correlation, 2)}, ` +
        `gradient r = ${fmt(sig.anterior_gradient_correlation, 2)}/${fmt(sig.medial_gradient_correlation, 2)}, ` +
        `laplacian r = ${fmt(sig.laplacian_correlation, 2)}, plateau ${fmt(100 * sig.plateau_fraction, 2)} %, ` +
        `${sig.ceiling_readings} readings at the maximum`));
      results.append(box);
    });
    // Residual maps before / after with a frame slider.
    const cells = maps.rows * maps.cols;
    // The colour scale's end at the 99th percentile of the residuals before, so that a few
    // extreme cells do not wash out the rest (larger ones are drawn at full colour).
    const magnitudes = Float32Array.from(maps.before.filter((v) => v !== 0), Math.abs).sort();
    const limit = Math.max(1, magnitudes[Math.floor(0.99 * (magnitudes.length - 1))] ?? 1);
    const before = /** @type {HTMLCanvasElement} */ (el('canvas', { class: 'diagnose-map', title: 'residual before' }));
    const after = /** @type {HTMLCanvasElement} */ (el('canvas', { class: 'diagnose-map', title: 'residual after' }));
    const slider = /** @type {HTMLInputElement} */ (el('input', { type: 'range', min: '0', max: String(Math.max(0, maps.frames - 1)), value: String(Math.floor(maps.frames / 2)) }));
    const draw = () => {
      const k = Number(slider.value);
      drawResidual(before, maps.before.subarray(k * cells, (k + 1) * cells), maps.rows, maps.cols, limit);
      drawResidual(after, maps.after.subarray(k * cells, (k + 1) * cells), maps.rows, maps.cols, limit);
    };
    slider.addEventListener('input', draw);
    const figure = el('figure');
    figure.append(before, after, slider, el('figcaption', {}, `Where the model misses, before the first step (left) and with the final model (right): simulated minus measured pressure on the sensor grid, red where the simulation is higher, blue where it is lower, on \u00b1${fmt(limit)} kPa (99 % of the residuals before; larger ones at full colour); the slider picks the frame.`));
    results.append(figure);
    draw();
    // Seed 000 peak-pressure errors before / after.
    const b = peakErrors(d.comparison_before);
    const a = peakErrors(d.comparison_after);
    const table = el('table', { class: 'diagnose-errors' });
    const head = el('tr');
    for (const h of ['instant and area', 'peak error before (% of the largest measured peak)', 'after']) head.append(el('th', { scope: 'col' }, h));
    table.append(head);
    for (const [key, v] of b) {
      const row = el('tr');
      row.append(el('td', {}, key), el('td', {}, v === null ? '-' : fmt(v)), el('td', {}, fmt(a.get(key) ?? NaN)));
      table.append(row);
    }
    results.append(table);
  }

  return {
    destroy() {
      stop();
      root.remove();
    },
  };
}
