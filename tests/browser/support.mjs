// Headless Chromium for the browser tests: Debian's /usr/bin/chromium (scripts/setup.sh
// --browser installs it) driven by playwright-core, with a fresh profile each launch.

import { existsSync, mkdirSync } from 'node:fs';
import { mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

import { chromium } from 'playwright-core';

import { startStaticServer } from '../../scripts/static-server.mjs';

export const REPO_ROOT = fileURLToPath(new URL('../../', import.meta.url));
export const OUTPUT_DIR = join(REPO_ROOT, 'test-output');

const CHROMIUM = process.env.STANCELAB_CHROMIUM ?? '/usr/bin/chromium';

/**
 * The directory served as the site root: the repository, or STANCELAB_SERVE_ROOT (a tree with
 * web/, examples/ and another build of pkg/, e.g. while pkg/ itself is being rebuilt).
 */
export const SERVE_ROOT = process.env.STANCELAB_SERVE_ROOT ?? REPO_ROOT;

/** Flags for a quiet headless run that touches no network service (also used by bench/). */

export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--no-first-run',
  '--disable-quic',
  '--disable-sync',
];

/**
 * Serves the repository root on a free localhost port and opens a headless Chromium.
 * Call `close()` when done: it stops both and removes the profile.
 * @returns {Promise<{ baseUrl: string, context: import('playwright-core').BrowserContext,
 *   close: () => Promise<void> }>}
 */
export async function openBrowser() {
  if (!existsSync(CHROMIUM)) {
    throw new Error(`${CHROMIUM} is missing: run ./scripts/setup.sh --browser (or set STANCELAB_CHROMIUM)`);
  }
  for (const built of ['pkg/stancelab_wasm_bg.wasm', 'web/vendor/d3-scale-chromatic']) {
    if (!existsSync(join(SERVE_ROOT, built))) {
      throw new Error(`${built} is missing: build it with ./scripts/build-wasm.sh`);
    }
  }
  mkdirSync(OUTPUT_DIR, { recursive: true });
  const server = await startStaticServer({ root: SERVE_ROOT, port: 0 });
  const profile = await mkdtemp(join(tmpdir(), 'stancelab-chromium-'));
  try {
    const context = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM,
      headless: true,
      args: CHROMIUM_ARGS,
      viewport: { width: 900, height: 600 },
      timeout: 60_000,
    });
    return {
      baseUrl: server.url,
      context,
      close: async () => {
        await context.close();
        await server.close();
        await rm(profile, { recursive: true, force: true });
      },
    };
  } catch (error) {
    await server.close();
    await rm(profile, { recursive: true, force: true });
    throw error;
  }
}

/**
 * Records console errors and warnings, uncaught page errors and failed requests of a page.
 * @param {import('playwright-core').Page} page
 * @returns {string[]} filled as the page runs
 */
export function collectProblems(page) {
  /** @type {string[]} */
  const problems = [];
  page.on('console', (message) => {
    if (message.type() === 'error' || message.type() === 'warning') {
      problems.push(`console.${message.type()}: ${message.text()}`);
    }
  });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  page.on('requestfailed', (request) =>
    problems.push(`request failed: ${request.url()} (${request.failure()?.errorText})`),
  );
  page.on('response', (response) => {
    if (response.status() >= 400) problems.push(`HTTP ${response.status()}: ${response.url()}`);
  });
  return problems;
}
