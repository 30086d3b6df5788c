// Memory and time of `stancelab compare` and `stancelab diagnose` on one synthetic stance
// recorded alone and inside a long recording of unloaded frames, in one run.
//
//   node bench/memory.mjs [--frames 10000] [--no-diagnose]     (CARGO_TARGET_DIR overrides target/)
//
// Needs a release CLI (built here with cargo) and GNU time at /usr/bin/time for each child's
// peak resident set. Prints, per command, peak RSS and wall time of both runs, the long/alone
// ratios (budget: <= 2; the CLI reads a long bundle by footprint, so the recording's own f32
// size, printed beside, is no floor), and memory per stance frame. Nothing here asserts.

import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const root = new URL('..', import.meta.url).pathname;
const arg = (/** @type {string} */ name, /** @type {string} */ fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const frames = Number(arg('--frames', '10000'));
const withDiagnose = !process.argv.includes('--no-diagnose');
const TIME = '/usr/bin/time';
if (!existsSync(TIME)) throw new Error(`${TIME} is missing: install GNU time (apt-get install time)`);

/** @param {string} cmd @param {string[]} args */
function run(cmd, args) {
  return execFileSync(cmd, args, { cwd: root, encoding: 'utf8', maxBuffer: 1 << 28 });
}

process.stderr.write('building the release CLI...\n');
run('cargo', ['build', '--release', '--quiet', '-p', 'stancelab-cli']);
const bin = join(process.env.CARGO_TARGET_DIR ?? join(root, 'target'), 'release/stancelab');

const dir = mkdtempSync(join(tmpdir(), 'stancelab-bench-memory-'));
const alone = join(dir, 'stance.stlb');
const long = join(dir, `long_${frames}.stlb`);
const truth = join(dir, 'truth.json');
run(bin, ['synth', '--out', alone, '--truth', truth]);
run(bin, ['synth', '--out', long, '--truth', truth, '--recording-frames', String(frames)]);
const info = JSON.parse(run(bin, ['info', alone, '--json']));
const p = info.pressure[0];
const rawMb = (frames * p.rows * p.cols * 4) / 2 ** 20;

/**
 * Peak RSS (MiB) and wall time (s) of one CLI run, and its JSON.
 * @param {string[]} args
 */
function measure(args) {
  const started = process.hrtime.bigint();
  const out = spawnSync(TIME, ['-f', '%M', bin, ...args], { encoding: 'utf8', maxBuffer: 1 << 28 });
  const seconds = Number(process.hrtime.bigint() - started) / 1e9;
  if (out.status !== 0) throw new Error(`stancelab ${args.join(' ')}: ${out.stderr}`);
  const lines = out.stderr.trim().split('\n');
  return { rssMb: Number(lines[lines.length - 1]) / 1024, seconds, json: JSON.parse(out.stdout) };
}

const commands = [['compare'], ...(withDiagnose ? [['diagnose']] : [])];
console.log(`stance alone: ${info.frames} frames; long: ${frames} frames (raw f32 ${rawMb.toFixed(0)} MiB), grid ${p.rows} x ${p.cols}`);
for (const [command] of commands) {
  const a = measure([command, alone, '--json']);
  const b = measure([command, long, '--json']);
  const doc = command === 'compare' ? b.json : null;
  const stanceFrames = doc ? doc.comparison.time_s.length : info.frames; // diagnose: the whole short trial
  const ratio = b.rssMb / a.rssMb;
  console.log(
    `${command}: alone ${a.rssMb.toFixed(1)} MiB ${a.seconds.toFixed(2)} s; long ${b.rssMb.toFixed(1)} MiB ${b.seconds.toFixed(2)} s; ` +
      `long/alone memory ${ratio.toFixed(2)} (goal <= 2), time ${(b.seconds / a.seconds).toFixed(2)}; ` +
      `${((a.rssMb * 1024) / stanceFrames).toFixed(0)} KiB per stance frame alone`,
  );
}
rmSync(dir, { recursive: true, force: true });
