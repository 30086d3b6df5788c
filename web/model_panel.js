// The model panel: contact law and its parameters, friction, regional stiffness, as a form
// built from the module's ModelConfig object (so keys added later appear without code here).
// A change re-simulates on Enter, on leaving the field or after a short pause in typing, in a
// worker (the hooks' `apply`), so the page never blocks; a newer value, or one that is not a
// number, cancels the simulation in progress, and the panel shows when it is busy. A
// personal plantar relief (`relief`) and personal outline (`outline`), both from the Diagnose
// panel, are kept whole through every change: they are shapes, not parameters to type, so each
// shows as one on/off switch.

import { reliefSummary } from './relief_map.js';

/** Pause after the last keystroke before re-simulating, ms: long enough to type a number. */
export const DEBOUNCE_MS = 250;

const LAW_KINDS = ['linear', 'neptune', 'hyperelastic'];
const FRICTION_KINDS = ['none', 'stribeck', 'neptune'];

/** Keys of a ModelConfig that are data rather than parameters: no input fields. */
const NOT_FIELDS = new Set(['relief', 'outline']);

/**
 * Flattens the numbers and booleans of a config into dotted paths, e.g. `law.c1`, leaving out
 * the top-level keys that are data (`relief`, `outline`).
 * @param {any} value
 * @param {string} prefix
 * @param {[string, number | boolean][]} out
 * @returns {[string, number | boolean][]}
 */
export function leaves(value, prefix = '', out = []) {
  if (value === null || typeof value !== 'object' || Array.isArray(value)) return out;
  for (const [key, child] of Object.entries(value)) {
    if (prefix === '' && NOT_FIELDS.has(key)) continue;
    const path = prefix === '' ? key : `${prefix}.${key}`;
    if (typeof child === 'number' || typeof child === 'boolean') out.push([path, child]);
    else leaves(child, path, out);
  }
  return out;
}

/** Unit suffixes of config keys (names carry units) and how people read them. */
const UNIT_SUFFIXES = /** @type {[string, string][]} */ ([
  ['_n_s_per_m', 'N s/m'],
  ['_pa_per_m', 'Pa/m'],
  ['_s_per_m', 's/m'],
  ['_per_pa', '1/Pa'],
  ['_m_s', 'm/s'],
  ['_m2', 'm²'],
  ['_pa', 'Pa'],
  ['_m', 'm'],
]);

/**
 * A label for a dotted config path: `law.stiffness_pa_per_m` -> `stiffness (Pa/m)`, with the
 * group in front when it is not the law (`friction: static coefficient`).
 * @param {string} path
 */
export function labelFor(path) {
  const keys = path.split('.');
  let name = keys[keys.length - 1];
  let unit = '';
  for (const [suffix, shown] of UNIT_SUFFIXES) {
    if (name.endsWith(suffix)) {
      name = name.slice(0, -suffix.length);
      unit = ` (${shown})`;
      break;
    }
  }
  const group = keys.slice(0, -1).filter((k) => k !== 'law');
  return `${group.length > 0 ? `${group.join(' ')}: ` : ''}${name.replaceAll('_', ' ')}${unit}`;
}

/**
 * Sets a dotted path of an object (in place).
 * @param {any} target
 * @param {string} path
 * @param {unknown} value
 */
function setPath(target, path, value) {
  const keys = path.split('.');
  let node = target;
  for (const key of keys.slice(0, -1)) node = node[key];
  node[keys[keys.length - 1]] = value;
}

/**
 * @typedef {object} ModelPanelHooks
 * @property {(kind: string) => any} defaultModel the module's full default config for a law
 * @property {(model: any) => Promise<number>} apply re-simulates; resolves to the time taken,
 *   ms; rejects with an error named `Superseded` when a newer change made it stale
 * @property {() => void} [cancel] drops the simulation in progress
 */

/** Models Undo can go back through. */
export const UNDO_DEPTH = 20;

/**
 * @typedef {object} ModelPanelButtons
 * @property {HTMLButtonElement} undo back to the model applied before the current one
 * @property {HTMLButtonElement} reset the default model (no effects, no personal shape)
 */

export class ModelPanel {
  /**
   * @param {HTMLFormElement} form
   * @param {HTMLElement} status
   * @param {ModelPanelHooks} hooks
   * @param {ModelPanelButtons} [buttons]
   */
  constructor(form, status, hooks, buttons) {
    this.form = form;
    this.status = status;
    this.hooks = hooks;
    this.buttons = buttons;
    /** @type {any[]} models applied before the current one, oldest first */
    this.history = [];
    /** @type {any} the model the page simulates now (null before a trial is open) */
    this.applied = null;
    buttons?.undo.addEventListener('click', () => this.undo());
    buttons?.reset.addEventListener('click', () => {
      this.show(this.hooks.defaultModel('linear'), null, null);
      this.schedule(0);
    });
    /** @type {any} */
    this.model = {};
    /** @type {any} the relief the switch puts back (the last model shown that had one) */
    this.relief = null;
    /** @type {any} the outline the switch puts back (the last model shown that had one) */
    this.outline = null;
    /** @type {ReturnType<typeof setTimeout> | undefined} */
    this.timer = undefined;
    /** Resolves when the last scheduled re-simulation has finished (tests and benchmark wait on it). */
    this.settled = Promise.resolve();
    form.addEventListener('submit', (event) => event.preventDefault());
  }

  /**
   * Shows a config.
   * @param {any} model
   * @param {any} [relief] the relief the switch offers (default: the model's own)
   * @param {any} [outline] the outline the switch offers (default: the model's own)
   */
  show(model, relief = model?.relief ?? null, outline = model?.outline ?? null) {
    this.model = structuredClone(model);
    this.relief = relief === null ? null : structuredClone(relief);
    this.outline = outline === null ? null : structuredClone(outline);
    const form = this.form;
    form.replaceChildren();
    const lawKind = this.model?.law?.kind ?? 'linear';
    form.append(this.kindSelect('law-kind', 'Contact law', LAW_KINDS, lawKind, (kind) => {
      const fresh = this.hooks.defaultModel(kind);
      this.model.law = fresh.law;
      if (kind !== 'linear') this.model.regional_stiffness = false;
      this.show(this.model, this.relief, this.outline);
      this.schedule(0);
    }));
    if (this.model.friction !== undefined) {
      const frictionKind = this.model.friction?.kind ?? 'none';
      form.append(this.kindSelect('friction-kind', 'Friction', FRICTION_KINDS, frictionKind, (kind) => {
        this.model.friction = frictionDefaults(kind);
        this.show(this.model, this.relief, this.outline);
        this.schedule(0);
      }));
    }
    for (const [path, value] of leaves(this.model)) form.append(this.field(path, value));
    if (this.outline !== null) form.append(this.outlineSwitch());
    if (this.relief !== null) form.append(this.reliefSwitch());
  }

  /** The on/off switch of the personal outline, with its largest change in its label. */
  outlineSwitch() {
    const wrap = document.createElement('div');
    wrap.className = 'field';
    const input = document.createElement('input');
    input.type = 'checkbox';
    input.id = 'model-outline';
    input.checked = this.model.outline !== undefined && this.model.outline !== null;
    const label = document.createElement('label');
    label.htmlFor = input.id;
    const w = this.outline;
    const scales = /** @type {number[]} */ (w.scale ?? []);
    const moved = /** @type {number[]} */ (w.along_to_m ?? []).map((to, i) => Math.abs(to - (w.along_from_m?.[i] ?? to)));
    const widthPct = Math.max(0, ...scales.map((k) => Math.abs(k - 1) * 100));
    const alongMm = Math.max(0, ...moved) * 1e3;
    label.textContent = `personal outline (widths up to ${widthPct.toFixed(0)} % changed, landmarks moved up to ${alongMm.toFixed(1)} mm along)`;
    input.addEventListener('change', () => {
      if (input.checked) this.model.outline = structuredClone(this.outline);
      else delete this.model.outline;
      this.schedule(0);
    });
    wrap.append(input, label);
    return wrap;
  }

  /** The on/off switch of the personal relief, with its size in its label. */
  reliefSwitch() {
    const wrap = document.createElement('div');
    wrap.className = 'field';
    const input = document.createElement('input');
    input.type = 'checkbox';
    input.id = 'model-relief';
    input.checked = this.model.relief !== undefined && this.model.relief !== null;
    const label = document.createElement('label');
    label.htmlFor = input.id;
    const { nonzero, minMm, maxMm } = reliefSummary(this.relief);
    label.textContent = nonzero === 0
      ? 'personal plantar relief (all zero: the generic sole)'
      : `personal plantar relief (${nonzero} nodes, ${minMm.toFixed(1)} to +${maxMm.toFixed(1)} mm)`;
    input.addEventListener('change', () => {
      if (input.checked) this.model.relief = structuredClone(this.relief);
      else delete this.model.relief;
      this.schedule(0);
    });
    wrap.append(input, label);
    return wrap;
  }

  /**
   * @param {string} id
   * @param {string} label
   * @param {string[]} kinds
   * @param {string} current
   * @param {(kind: string) => void} onChange
   */
  kindSelect(id, label, kinds, current, onChange) {
    const wrap = document.createElement('div');
    wrap.className = 'field';
    const labelElement = document.createElement('label');
    labelElement.htmlFor = `model-${id}`;
    labelElement.textContent = label;
    const select = document.createElement('select');
    select.id = `model-${id}`;
    for (const kind of kinds) select.append(new Option(kind === 'linear' ? 'linear (dem, seed 000 eq. 1)' : kind, kind));
    select.value = current;
    select.addEventListener('change', () => onChange(select.value));
    wrap.append(labelElement, select);
    return wrap;
  }

  /**
   * A number or checkbox input for one leaf of the config.
   * @param {string} path
   * @param {number | boolean} value
   */
  field(path, value) {
    const wrap = document.createElement('div');
    wrap.className = 'field';
    const input = document.createElement('input');
    input.id = `model-${path.replaceAll('.', '-')}`;
    input.name = path;
    const label = document.createElement('label');
    label.htmlFor = input.id;
    label.textContent = labelFor(path);
    if (typeof value === 'boolean') {
      input.type = 'checkbox';
      input.checked = value;
      input.addEventListener('change', () => {
        setPath(this.model, path, input.checked);
        this.schedule(0);
      });
      wrap.append(input, label);
    } else {
      input.type = 'number';
      input.step = 'any';
      input.value = String(value);
      input.addEventListener('input', () => {
        const number = Number(input.value);
        if (input.value.trim() === '' || !Number.isFinite(number)) {
          this.cancel();
          this.status.textContent = `${path}: type a number`;
          return;
        }
        setPath(this.model, path, number);
        this.schedule(DEBOUNCE_MS);
      });
      // Enter or leaving the field: no need to wait for the pause.
      input.addEventListener('change', () => {
        if (this.timer !== undefined && Number.isFinite(Number(input.value)) && input.value.trim() !== '') this.schedule(0);
      });
      wrap.append(label, input);
    }
    return wrap;
  }

  /**
   * The page now simulates `model` (a change applied, a trial opened, a diagnosis applied):
   * the one before it goes on the Undo list, unless `fresh` (a new trial: the list restarts).
   * @param {any} model
   * @param {boolean} [fresh]
   */
  recordApplied(model, fresh = false) {
    if (fresh) this.history = [];
    else if (this.applied !== null && JSON.stringify(this.applied) !== JSON.stringify(model)) {
      this.history.push(this.applied);
      if (this.history.length > UNDO_DEPTH) this.history.shift();
    }
    this.applied = structuredClone(model);
    if (this.buttons) this.buttons.undo.disabled = this.history.length === 0;
  }

  /** Goes back to the model applied before the current one (its relief and outline too). */
  undo() {
    const previous = this.history.pop();
    if (previous === undefined) return;
    // Applying it must not put the current model back on the list.
    this.applied = null;
    this.show(previous);
    this.schedule(0);
    if (this.buttons) this.buttons.undo.disabled = this.history.length === 0;
  }

  /** Drops a waiting or running re-simulation; the model shown last stays applied. */
  cancel() {
    clearTimeout(this.timer);
    this.timer = undefined;
    this.hooks.cancel?.();
    this.setBusy(false);
    this.settled = Promise.resolve();
  }

  /** @param {boolean} busy */
  setBusy(busy) {
    this.form.setAttribute('aria-busy', String(busy));
    this.status.classList.toggle('busy', busy);
  }

  /** Re-simulates after `delayMs` unless another change comes first. @param {number} delayMs */
  schedule(delayMs) {
    clearTimeout(this.timer);
    this.status.textContent = 'Waiting for more changes…';
    this.setBusy(true);
    this.settled = new Promise((resolve) => {
      this.timer = setTimeout(async () => {
        this.timer = undefined;
        this.status.textContent = 'Simulating…';
        try {
          const model = structuredClone(this.model);
          const ms = await this.hooks.apply(model);
          this.recordApplied(model);
          this.status.textContent = `Simulated and compared in ${ms.toFixed(0)} ms.`;
          this.setBusy(false);
        } catch (error) {
          // A stale simulation says nothing: the newer change has its own status.
          if (!(error instanceof Error && error.name === 'Superseded')) {
            this.status.textContent = `Not applied, the previous model stays: ${error instanceof Error ? error.message : String(error)}`;
            this.setBusy(false);
          }
        }
        resolve(undefined);
      }, delayMs);
    });
  }
}

/**
 * Friction defaults for switching kind: the CLI's Stribeck defaults (`--static-friction 0.8
 * --dynamic-friction 0.6 --viscous-friction 0 --transition-velocity 0.01`) and seed 004 Table II
 * (c6 = 3000 N s/m, c7 = 0.7; crates/core `Friction::neptune_table_ii`).
 * @param {string} kind
 */
function frictionDefaults(kind) {
  if (kind === 'stribeck') {
    return {
      kind,
      static_coefficient: 0.8,
      dynamic_coefficient: 0.6,
      viscous_s_per_m: 0,
      transition_velocity_m_s: 0.01,
    };
  }
  if (kind === 'neptune') return { kind, c6_n_s_per_m: 3000, c7: 0.7 };
  return { kind: 'none' };
}
