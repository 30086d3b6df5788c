// Opening a trial: file picker, drag-and-drop anywhere on the page, the shipped examples,
// and a small form for the grid of a `.npy` (which does not carry its pitch or rate). A file
// that cannot be read shows the module's message; the trial already open stays open.

import { needsGridPrompt } from './session.js';

/** The shipped examples (examples/README.md says how each was made). */
export const EXAMPLES = [
  {
    url: '../examples/synthetic.stlb',
    label: 'Synthetic healthy right foot, known truth (stancelab synth --seed 1)',
  },
  {
    url: '../examples/tekscan/FrasP01R.asf',
    label: 'Measured: Tekscan F-Scan right insole, overground walking (Rashid et al. 2018, MIT)',
  },
];

/**
 * @typedef {object} LoaderElements
 * @property {HTMLInputElement} file
 * @property {HTMLSelectElement} example
 * @property {HTMLButtonElement} openExample
 * @property {HTMLElement} dropZone
 * @property {HTMLFormElement} npyForm
 * @property {HTMLElement} npyFile
 * @property {HTMLButtonElement} npyCancel
 * @property {HTMLElement} error
 */

/**
 * Opens a trial or throws the module's error.
 * @callback OpenTrial
 * @param {Uint8Array} bytes
 * @param {string} fileName
 * @param {Record<string, unknown>} importOptions
 * @returns {Promise<void>}
 */

export class Loader {
  /**
   * @param {LoaderElements} elements
   * @param {OpenTrial} open
   */
  constructor(elements, open) {
    this.elements = elements;
    this.open = open;
    /** @type {{ bytes: Uint8Array, fileName: string } | null} */
    this.pending = null;
    for (const example of EXAMPLES) elements.example.append(new Option(example.label, example.url));
    elements.file.addEventListener('change', () => {
      const file = elements.file.files?.[0];
      if (file !== undefined) void this.openFile(file);
      elements.file.value = '';
    });
    elements.openExample.addEventListener('click', () => void this.openUrl(elements.example.value));
    document.addEventListener('dragover', (event) => {
      event.preventDefault();
      document.body.classList.add('dragging');
    });
    document.addEventListener('dragleave', (event) => {
      if (event.relatedTarget === null) document.body.classList.remove('dragging');
    });
    document.addEventListener('drop', (event) => {
      event.preventDefault();
      document.body.classList.remove('dragging');
      const file = event.dataTransfer?.files?.[0];
      if (file !== undefined) void this.openFile(file);
    });
    elements.npyForm.addEventListener('submit', (event) => {
      event.preventDefault();
      void this.submitGrid();
    });
    elements.npyCancel.addEventListener('click', () => {
      this.pending = null;
      elements.npyForm.hidden = true;
    });
  }

  /** @param {File} file */
  async openFile(file) {
    await this.tryOpen(new Uint8Array(await file.arrayBuffer()), file.name, {});
  }

  /** Fetches and opens one of the page's own files. @param {string} url */
  async openUrl(url) {
    const fileName = url.replace(/^.*\//, '');
    let bytes;
    try {
      const response = await fetch(new URL(url, document.baseURI));
      if (!response.ok) throw new Error(`HTTP ${response.status} for ${url}`);
      bytes = new Uint8Array(await response.arrayBuffer());
    } catch (error) {
      this.showError(fileName, error);
      return;
    }
    await this.tryOpen(bytes, fileName, {});
  }

  /**
   * @param {Uint8Array} bytes
   * @param {string} fileName
   * @param {Record<string, unknown>} importOptions
   */
  async tryOpen(bytes, fileName, importOptions) {
    try {
      await this.open(bytes, fileName, importOptions);
      this.elements.error.hidden = true;
      this.elements.error.textContent = '';
      this.elements.npyForm.hidden = true;
      this.pending = null;
    } catch (error) {
      if (Object.keys(importOptions).length === 0 && needsGridPrompt(fileName, error)) {
        this.pending = { bytes, fileName };
        this.elements.npyFile.textContent = fileName;
        this.elements.npyForm.hidden = false;
        this.elements.npyForm.querySelector('input')?.focus();
        return;
      }
      this.showError(fileName, error);
    }
  }

  async submitGrid() {
    if (this.pending === null) return;
    const form = this.elements.npyForm;
    const number = (/** @type {string} */ id) => Number(/** @type {HTMLInputElement} */ (form.querySelector(`#${id}`)).value);
    const units = /** @type {HTMLSelectElement} */ (form.querySelector('#npy-units')).value;
    const { bytes, fileName } = this.pending;
    await this.tryOpen(bytes, fileName, {
      pitch_mm: [number('npy-row-pitch'), number('npy-col-pitch')],
      rate_hz: number('npy-rate'),
      units,
    });
  }

  /**
   * @param {string} fileName
   * @param {unknown} error
   */
  showError(fileName, error) {
    const message = error instanceof Error ? error.message : String(error);
    // The module's messages start with the file name already.
    const reason = message.startsWith(`${fileName}: `) ? message.slice(fileName.length + 2) : message;
    this.elements.error.textContent = `Could not open ${fileName}: ${reason} (the open trial stays open)`;
    this.elements.error.hidden = false;
  }
}
