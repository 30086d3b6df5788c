// Shared by the Node tests: the wasm package loaded exactly as an embedding page or script
// loads it (the ES module `wasm-pack build --target web` wrote, then initSync() with the .wasm
// bytes), and the native CLI for parity checks.
//
// STANCELAB_PKG=DIR tests another build of the package than pkg/ (e.g. while pkg/ is rebuilt).

import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

export const ROOT = new URL('../../', import.meta.url);

/** The package directory, as a URL ending in `/`. */
export const PKG_DIR = process.env.STANCELAB_PKG
  ? pathToFileURL(process.env.STANCELAB_PKG.replace(/\/?$/, '/'))
  : new URL('pkg/', ROOT);

const wasmUrl = new URL('stancelab_wasm_bg.wasm', PKG_DIR);
if (!existsSync(wasmUrl)) {
  throw new Error(`${wasmUrl.pathname} is missing: build the package with ./scripts/build-wasm.sh`);
}

/** The package's ES module. @type {typeof import('../../pkg/stancelab_wasm.js')} */
export const wasm = await import(new URL('stancelab_wasm.js', PKG_DIR).href);

/** The instance's exports (`memory` among them), as initSync returns them. */
export const exports = wasm.initSync({ module: readFileSync(wasmUrl) });

/** The native CLI (debug build in cargo's target dir: CARGO_TARGET_DIR when set), built if missing. */
export function cliPath() {
  const targetDir = process.env.CARGO_TARGET_DIR ?? new URL('target', ROOT).pathname;
  const cli = join(targetDir, 'debug', 'stancelab');
  if (!existsSync(cli)) {
    execFileSync('cargo', ['build', '--quiet', '-p', 'stancelab-cli'], { cwd: ROOT.pathname, stdio: 'inherit' });
  }
  return cli;
}

/**
 * Runs the CLI and parses its JSON.
 * @param {string[]} args
 * @returns {any}
 */
export function cliJson(args) {
  return JSON.parse(execFileSync(cliPath(), args, { encoding: 'utf8', maxBuffer: 1 << 28 }));
}

/** A fresh temporary directory. */
export function scratchDir() {
  return mkdtempSync(join(tmpdir(), 'stancelab-node-'));
}

/**
 * A synthetic trial bundle (synth's healthy default subject, `seed`) written by the CLI.
 * @param {number} seed
 * @returns {{ path: string, bytes: Uint8Array }}
 */
export function synthTrial(seed) {
  const dir = scratchDir();
  const path = join(dir, `synthetic_${seed}.stlb`);
  execFileSync(cliPath(), ['synth', '--seed', String(seed), '--out', path, '--truth', join(dir, 'truth.json')], {
    stdio: ['ignore', 'ignore', 'inherit'],
  });
  return { path, bytes: readFileSync(path) };
}

/** A real data file under shared/data/real/ (next to the repository). @param {string} path */
export function sharedFile(path) {
  const url = new URL(`../shared/data/real/${path}`, ROOT);
  return { path: url.pathname, name: path.split('/').pop() ?? path, bytes: readFileSync(url) };
}

/**
 * Deep equality with numbers equal to a relative tolerance (`rel` of the larger magnitude,
 * at least `rel` absolute): returns the first differing path, or null.
 * @param {unknown} a
 * @param {unknown} b
 * @param {number} rel
 * @param {string} [path]
 * @returns {string | null}
 */
export function firstDifference(a, b, rel, path = '$') {
  if (typeof a === 'number' && typeof b === 'number') {
    if (Number.isNaN(a) && Number.isNaN(b)) return null;
    const scale = Math.max(1, Math.abs(a), Math.abs(b));
    return Math.abs(a - b) <= rel * scale ? null : `${path}: ${a} vs ${b}`;
  }
  if (Array.isArray(a) || Array.isArray(b)) {
    if (!Array.isArray(a) || !Array.isArray(b) || a.length !== b.length) {
      return `${path}: ${JSON.stringify(a)?.slice(0, 80)} vs ${JSON.stringify(b)?.slice(0, 80)}`;
    }
    for (let i = 0; i < a.length; i += 1) {
      const d = firstDifference(a[i], b[i], rel, `${path}[${i}]`);
      if (d !== null) return d;
    }
    return null;
  }
  if (a !== null && b !== null && typeof a === 'object' && typeof b === 'object') {
    const ka = Object.keys(a).sort();
    const kb = Object.keys(b).sort();
    if (ka.join() !== kb.join()) return `${path}: keys ${ka.join()} vs ${kb.join()}`;
    for (const k of ka) {
      const d = firstDifference(/** @type {any} */ (a)[k], /** @type {any} */ (b)[k], rel, `${path}.${k}`);
      if (d !== null) return d;
    }
    return null;
  }
  return a === b ? null : `${path}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
}
