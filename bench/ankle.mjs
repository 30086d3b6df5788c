// Ankle solver benchmark (seed 002): the 65-point EDEM and DEM stances with 7600 springs and the
// 400-run sensitivity grid, natively (`stancelab ankle --bench`), with ratios to the DEM stance
// measured in the same process. Goals: EDEM stance < 50 ms, grid < 10 s.
//
// Run: cargo build --release -p stancelab-cli && node bench/ankle.mjs [path/to/stancelab]

import { execFileSync } from 'node:child_process';

const bin = process.argv[2] ?? 'target/release/stancelab';
const out = JSON.parse(execFileSync(bin, ['ankle', '--bench', '--json'], { encoding: 'utf8' }));
const dem = out.dem_stance_ms.median;
console.log(`springs ${out.springs}, points ${out.points}`);
console.log(`DEM stance   ${dem.toFixed(1)} ms (baseline, median of 20)`);
console.log(`EDEM stance  ${out.edem_stance_ms.median.toFixed(1)} ms  = ${(out.edem_over_dem).toFixed(2)} x DEM  (goal < 50 ms)`);
console.log(`grid ${out.grid_runs} EDEM runs ${(out.grid_ms / 1e3).toFixed(2)} s = ${out.grid_over_dem_stance.toFixed(0)} x DEM  (goal < 10 s)`);
console.log(`peak change: threshold 2.5-4.5 mm ${out.threshold_change_percent.toFixed(1)} %, ligaments 200-350 MPa ${out.modulus_change_percent.toFixed(1)} %`);
