// The page's views as tabs: Compare (this page's maps, charts and statistics) and the views
// other modules provide (web/ankle.js, web/diagnose.js). A tab's module is imported the
// first time the tab opens; it exports `mount(panel, context)` or another function whose name
// starts with `mount` (e.g. `mountDiagnosePanel`), called with the same two arguments. A module
// that is not there leaves a note in its panel, and nothing is fetched until the tab is chosen.

/**
 * @typedef {object} TabContext what a mounted view may use
 * @property {typeof import('../pkg/stancelab_wasm.js')} wasm the initialised module
 * @property {() => import('./session.js').StanceSession | null} session the open trial
 * @property {() => Promise<{ bytes: Uint8Array, fileName: string, model?: object } | null>} getTrialBytes
 *   the open trial's file and current model, for a view that prepares its own (e.g. in a worker)
 * @property {(model: object) => void} onModel makes `model` the page's current model (re-simulates)
 */

/** Module of each lazily loaded tab, relative to this file. */
const TAB_MODULES = /** @type {Record<string, string>} */ ({
  ankle: './ankle.js',
  diagnose: './diagnose.js',
});

/**
 * Wires the tab buttons (click, and arrow keys between tabs).
 * @param {HTMLElement} nav element holding the role=tab buttons
 * @param {TabContext} context
 */
export function setUpTabs(nav, context) {
  const tabs = /** @type {HTMLButtonElement[]} */ ([...nav.querySelectorAll('[role="tab"]')]);
  /** @type {Set<string>} */
  const mounted = new Set();
  const select = async (/** @type {HTMLButtonElement} */ chosen) => {
    for (const tab of tabs) {
      const selected = tab === chosen;
      tab.setAttribute('aria-selected', String(selected));
      tab.tabIndex = selected ? 0 : -1;
      const panel = document.getElementById(tab.getAttribute('aria-controls') ?? '');
      if (panel !== null) panel.hidden = !selected;
    }
    const name = chosen.id.replace(/^tab-/, '');
    const panel = document.getElementById(chosen.getAttribute('aria-controls') ?? '');
    const url = TAB_MODULES[name];
    if (panel === null || url === undefined || mounted.has(name)) return;
    mounted.add(name);
    try {
      const module = await import(url);
      const mount =
        typeof module.mount === 'function'
          ? module.mount
          : Object.entries(module).find(([key, value]) => key.startsWith('mount') && typeof value === 'function')?.[1];
      if (mount === undefined) throw new Error(`${url} exports no mount(panel, context)`);
      await mount(panel, context);
    } catch (error) {
      mounted.delete(name);
      panel.textContent = `The ${name} view is not available: ${error instanceof Error ? error.message : String(error)}`;
    }
  };
  for (const tab of tabs) {
    tab.tabIndex = tab.getAttribute('aria-selected') === 'true' ? 0 : -1;
    tab.addEventListener('click', () => void select(tab));
    tab.addEventListener('keydown', (event) => {
      const step = event.key === 'ArrowRight' ? 1 : event.key === 'ArrowLeft' ? -1 : 0;
      if (step === 0) return;
      event.preventDefault();
      event.stopPropagation();
      const next = tabs[(tabs.indexOf(tab) + step + tabs.length) % tabs.length];
      next.focus();
      void select(next);
    });
  }
}
