#!/usr/bin/env python3
"""Hidden-effect suite on the foreign generator: generate seeded trials, import each with the
stancelab CLI, run `compare --json` and `diagnose --json`, and write a markdown table.

Needs: Python 3.9+, numpy, and a built CLI (cargo build --release -p stancelab-cli).

    python tests/peer/foreign/run_suite.py                 # 12 trials: 2 nulls, 8 single, 2 pairs
    python tests/peer/foreign/run_suite.py --quick         # 3 trials
    python tests/peer/foreign/run_suite.py --report tests/peer/foreign/REPORT.md

Options: --cli PATH (default: target/release/stancelab of this checkout, or $STANCELAB),
--work DIR (trials and JSON outputs; default a temporary folder), --seed-base N.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, HERE)

import generate  # noqa: E402

FULL = (
    [[], []]
    + [[e] for e in generate.EFFECTS]
    + [["damping", "sensor-blur"], ["regional-stiffness", "geometry-offset"]]
)
QUICK = [[], ["regional-stiffness"], ["sensor-saturation"]]

# truth key -> stancelab's parameter name
PARAM = {
    "damping": {"dissipation_s_per_m": "damping.dissipation_s_per_m"},
    "nonlinear-stiffness": {"exponent": "nonlinear-stiffness.exponent"},
    "regional-stiffness": {
        "forefoot": "regional-stiffness.forefoot_multiplier",
        "toes": "regional-stiffness.toes_multiplier",
    },
    "thickness-stiffness": {"exponent": "thickness-stiffness.thickness_exponent"},
    "geometry-offset": {
        "x_m": "geometry-offset.x_m",
        "y_m": "geometry-offset.y_m",
        "yaw_rad": "geometry-offset.yaw_rad",
    },
    "toe-flexion": {"extra_mtp_rad": "toe-flexion.extra_mtp_rad"},
    "sensor-blur": {"sigma_cells": "sensor-blur.sigma_cells"},
    "sensor-saturation": {"ceiling_pa": "sensor-saturation.ceiling_pa"},
}


def fmt_truth(effects):
    if not effects:
        return "none"
    out = []
    for e, ps in effects.items():
        vals = []
        for k, v in ps.items():
            if k == "ceiling_fraction_of_peak":
                continue
            if k == "dissipation_s_per_m":
                vals.append(f"c={v:.2f} s/m")
            elif k.endswith("_rad"):
                vals.append(f"{k[:-4]}={math.degrees(v):.1f} deg")
            elif k.endswith("_m"):
                vals.append(f"{k[:-2]}={v * 1e3:.1f} mm")
            elif k == "ceiling_pa":
                vals.append(f"ceiling={v / 1e3:.0f} kPa")
            else:
                vals.append(f"{k}={v:.2f}")
        out.append(f"{e} ({', '.join(vals)})")
    return "; ".join(out)


def run(cmd, out=None):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if out is not None:
        with open(out, "w") as fh:
            fh.write(r.stdout)
    return r


def _fmt(v):
    return "-" if v is None else f"{v:.1f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cli", default=os.environ.get("STANCELAB", os.path.join(ROOT, "target", "release", "stancelab")))
    ap.add_argument("--work")
    ap.add_argument("--seed-base", type=int, default=100)
    ap.add_argument("--report")
    ap.add_argument("--diagnose-arg", action="append", default=[],
                    help="extra argument for `stancelab diagnose` (repeat), e.g. --diagnose-arg=--naming=resampled")
    a = ap.parse_args()
    if not os.path.exists(a.cli):
        sys.exit(f"error: no stancelab CLI at {a.cli}: cargo build --release -p stancelab-cli, or --cli PATH")
    work = a.work or tempfile.mkdtemp(prefix="foreign-suite-")
    os.makedirs(work, exist_ok=True)
    plan = QUICK if a.quick else FULL
    rows = []
    t_start = time.time()
    for i, effects in enumerate(plan):
        seed = a.seed_base + i
        name = f"t{i:02d}_seed{seed}_{'+'.join(effects) or 'none'}"
        t0 = time.time()
        tr = generate.Trial(seed, effects).run()
        d, truth, frames, clean = tr.write(work, name)
        t_gen = time.time() - t0
        stlb = os.path.join(d, "trial.stlb")
        imp = run([a.cli, "import", os.path.join(d, "pressure.csv"), "--grf", os.path.join(d, "grf.mot"),
                   "--markers", os.path.join(d, "markers.trc"), "--out", stlb])
        row = dict(name=name, seed=seed, hidden=effects, truth=truth["effects"], gen_s=t_gen)
        sd = [s for s in truth["sensor"]["noise_sd_kpa"] if s > 0]
        row["noise_sd_kpa"] = math.sqrt(sum(s * s for s in sd) / len(sd))
        if imp.returncode != 0:
            row["error"] = "import: " + imp.stderr.strip()
            rows.append(row)
            print(name, row["error"], flush=True)
            continue
        t1 = time.time()
        cmp_ = run([a.cli, "compare", stlb, "--json"], os.path.join(d, "compare.json"))
        row["compare_ok"] = cmp_.returncode == 0
        if row["compare_ok"]:
            c = json.loads(cmp_.stdout)
            notes = " ".join(c.get("notes", []))
            row["side_read"] = "left" if "left foot" in notes else ("right" if "right foot" in notes else "?")
            row["length_mm"] = c["comparison"].get("foot_length_mm")
            row["width_mm"] = c["comparison"].get("foot_width_mm")
            row["registration"] = c.get("registration")
            row["drive"] = c.get("drive")
        row["side"] = truth["foot"]["side"]
        row["source"] = truth["foot"]["source"]
        row["true_length_mm"] = truth["foot"]["outline_length_along_axis_m"] * 1e3
        row["true_width_mm"] = truth["foot"]["width_m"] * 1e3
        dg = run([a.cli, "diagnose", stlb, "--json", *a.diagnose_arg], os.path.join(d, "diagnose.json"))
        row["cli_s"] = time.time() - t1
        if dg.returncode != 0:
            row["error"] = "diagnose: " + dg.stderr.strip()
            rows.append(row)
            print(name, row["error"], flush=True)
            continue
        diag = json.loads(dg.stdout)
        steps = diag.get("steps", [])
        row["named"] = [s["effect"] for s in steps]
        row["base_rmse"] = diag["base"]["rmse_held_out_kpa"]
        pers = diag.get("personalised")
        row["personalised_rmse"] = pers["rmse_held_out_kpa"] if pers else None
        outline = diag.get("outline")
        row["outline"] = None if not outline else ("kept" if outline.get("kept") else "not kept")
        row["final_rmse"] = diag["final_calibration"]["rmse_held_out_kpa"]
        row["noise_est_kpa"] = diag["base"].get("noise_sd_kpa")
        row["noise_floor_kpa"] = (diag.get("stop") or {}).get("noise_floor_kpa")
        dn = diag.get("data_noise") or {}
        row["data_sd_kpa"] = dn.get("sd_kpa")
        row["data_floor_kpa"] = dn.get("floor_kpa")
        row["unexplained"] = diag.get("unexplained")
        errs = []
        for s in steps:
            e = s["effect"]
            if e not in row["truth"]:
                continue
            for tk, sk in PARAM[e].items():
                tv = row["truth"][e][tk]
                ev = s["parameters"].get(sk, {}).get("value")
                if ev is None:
                    continue
                rel = abs(ev - tv) / abs(tv) if tv else float("nan")
                if tk.endswith("_rad"):
                    errs.append(f"{tk[:-4]} {math.degrees(ev):.1f} vs {math.degrees(tv):.1f} deg ({100 * rel:.0f} %)")
                elif tk.endswith("_m"):
                    errs.append(f"{tk[:-2]} {ev * 1e3:.1f} vs {tv * 1e3:.1f} mm ({100 * rel:.0f} %)")
                elif tk == "ceiling_pa":
                    errs.append(f"ceiling {ev / 1e3:.0f} vs {tv / 1e3:.0f} kPa ({100 * rel:.0f} %)")
                else:
                    errs.append(f"{tk} {ev:.2f} vs {tv:.2f} ({100 * rel:.0f} %)")
                row.setdefault("rel_errors", []).append(rel)
        row["param_errors"] = "; ".join(errs) if errs else "-"
        rows.append(row)
        print(f"{name}: named {row['named'] or 'nothing'}, base {row['base_rmse']:.1f} -> final {row['final_rmse']:.1f} kPa, "
              f"noise {row['noise_sd_kpa']:.1f} kPa ({t_gen:.0f} s + {row['cli_s']:.0f} s)", flush=True)
    total_s = time.time() - t_start
    report = render(rows, a, total_s, work)
    print(report)
    if a.report:
        with open(a.report, "w") as fh:
            fh.write(report)
    with open(os.path.join(work, "suite.json"), "w") as fh:
        json.dump(rows, fh, indent=1, default=str)


def render(rows, a, total_s, work):
    ok = [r for r in rows if "error" not in r]
    singles = [r for r in ok if len(r["hidden"]) == 1]
    nulls = [r for r in ok if not r["hidden"]]
    pairs = [r for r in ok if len(r["hidden"]) == 2]
    first = sum(1 for r in singles if r["named"][:1] == r["hidden"])
    anywhere = sum(1 for r in singles if r["hidden"][0] in r["named"])
    null_ok = sum(1 for r in nulls if not r["named"])
    pair_both = sum(1 for r in pairs if set(r["hidden"]) <= set(r["named"]))
    pair_one = sum(1 for r in pairs if set(r["hidden"]) & set(r["named"]))
    rel = [e for r in ok for e in r.get("rel_errors", []) if e == e]
    within = sum(1 for e in rel if e <= 0.2)
    ratios = [r["final_rmse"] / r["noise_sd_kpa"] for r in ok]
    base_ratios = [r["base_rmse"] / r["noise_sd_kpa"] for r in ok]
    counts = {}
    for r in ok:
        for e in r["named"]:
            counts[e] = counts.get(e, 0) + 1
    unexplained = [r for r in ok if r.get("unexplained")]
    cmd = "python tests/peer/foreign/run_suite.py" + (" --quick" if a.quick else "") + "".join(
        f" --diagnose-arg={x}" for x in a.diagnose_arg) + (
        f" --seed-base {a.seed_base}" if a.seed_base != 100 else "") + (f" --report {a.report}" if a.report else "")
    L = []
    L.append("# Hidden-effect suite on the foreign generator\n")
    L.append(f"Made by `{cmd}` (with numpy {__import__('numpy').__version__}, "
             f"CLI `{os.path.relpath(a.cli, ROOT) if a.cli.startswith(ROOT) else a.cli}`) in {total_s / 60:.1f} min "
             f"on 2 shared cores. Trials: `tests/peer/foreign/generate.py` (README.md in this folder), "
             f"seeds {a.seed_base}-{a.seed_base + len(rows) - 1}; each imported with `stancelab import pressure.csv "
             f"--grf grf.mot --markers markers.trc`, then `stancelab compare --json` and `stancelab diagnose --json` "
             f"({' '.join(a.diagnose_arg) or 'default options'}).\n")
    L.append("## Summary\n")
    L.append("| figure | value |\n|---|---|")
    L.append(f"| single-effect trials: hidden effect named first | {first} / {len(singles)} |")
    L.append(f"| single-effect trials: hidden effect named at any step | {anywhere} / {len(singles)} |")
    L.append(f"| no-effect trials with nothing named | {null_ok} / {len(nulls)} |")
    if pairs:
        L.append(f"| two-effect trials: both named / at least one named | {pair_both} / {len(pairs)}, {pair_one} / {len(pairs)} |")
    L.append(f"| parameters of correctly named effects within 20 % | {within} / {len(rel)} |")
    if ratios:
        L.append(f"| held-out RMSE before any effect / true noise SD | {min(base_ratios):.1f}-{max(base_ratios):.1f}x (median {sorted(base_ratios)[len(base_ratios)//2]:.1f}x) |")
        L.append(f"| final held-out RMSE / true noise SD | {min(ratios):.1f}-{max(ratios):.1f}x (median {sorted(ratios)[len(ratios)//2]:.1f}x) |")
    floor_ratios = [(r["base_rmse"] / r["data_floor_kpa"], r["final_rmse"] / r["data_floor_kpa"]) for r in ok if r.get("data_floor_kpa")]
    if floor_ratios:
        med = lambda v: sorted(v)[len(v) // 2]
        b, f = [x[0] for x in floor_ratios], [x[1] for x in floor_ratios]
        L.append(f"| held-out RMSE / data noise floor: generic sole before any effect -> final (goal <= 1.5x) | "
                 f"{min(b):.1f}-{max(b):.1f}x (median {med(b):.1f}x) -> {min(f):.1f}-{max(f):.1f}x (median {med(f):.1f}x) |")
    L.append(f"| personal outline fitted / kept (the generic sole left an unexplained misfit) | "
             f"{sum(1 for r in ok if r.get('outline'))} / {len(ok)}, {sum(1 for r in ok if r.get('outline') == 'kept')} |")
    L.append(f"| personal relief fitted (the generic sole left an unexplained misfit) | "
             f"{sum(1 for r in ok if r.get('personalised_rmse') is not None)} / {len(ok)} |")
    L.append(f"| trials reported `unexplained` (all / no-effect trials) | {len(unexplained)} / {len(ok)}, "
             f"{sum(1 for r in nulls if r.get('unexplained'))} / {len(nulls)} |")
    L.append(f"| effects named (all trials) | {', '.join(f'{k} x{v}' for k, v in sorted(counts.items(), key=lambda kv: -kv[1])) or 'none'} |")
    L.append(f"| `compare --json` ran | {sum(1 for r in ok if r.get('compare_ok'))} / {len(ok)} |")
    failed = [r for r in rows if "error" in r]
    if failed:
        L.append(f"| trials that failed | {len(failed)}: " + "; ".join(f"{r['name']}: {r['error'][:200]}" for r in failed) + " |")
    L.append("")
    L.append("## Trials\n")
    L.append("RMSE: stancelab's held-out pressure RMSE (kPa) on the generic sole (`base`), on the personal sole before any effect (`personalised`, - when `--sole generic`) and at the end (`final_calibration`); "
             "noise: the generator's true noise SD, RMS over the loaded frames (kPa); ratio = final / noise; "
             "est.: stancelab's own noise estimate (`base.noise_sd_kpa`) and noise floor (`stop.noise_floor_kpa`); "
             "data: the noise SD and floor estimated from the measured maps alone (`data_noise`), and "
             "`unexplained.ratio_to_floor` with its region and stance tenth when reported.\n")
    L.append("| trial | hidden effect(s), truth | named (in order) | parameter errors (estimate vs truth) | RMSE base -> personal sole -> final | noise | ratio | est. noise / floor | data noise / floor, unexplained |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if "error" in r:
            L.append(f"| {r['name']} | {fmt_truth(r['truth'])} | failed: {r['error'][:120]} | | | {r['noise_sd_kpa']:.1f} | | | |")
            continue
        est = r.get("noise_est_kpa")
        flo = r.get("noise_floor_kpa")
        est_s = (f"{est:.1f}" if est is not None else "-") + " / " + (f"{flo:.1f}" if flo is not None else "-")
        ds, dfl, u = r.get("data_sd_kpa"), r.get("data_floor_kpa"), r.get("unexplained")
        data_s = (f"{ds:.1f} / {dfl:.1f}" if ds is not None and dfl is not None else "-") + (
            f", {u['ratio_to_floor']:.1f}x ({u['region']}, {u['stance_percent'][0]:.0f}-{u['stance_percent'][1]:.0f} %)"
            if u else "")
        L.append(f"| {r['name']} | {fmt_truth(r['truth'])} | {', '.join(r['named']) or 'nothing'} | {r['param_errors']} | "
                 f"{r['base_rmse']:.1f} -> {r['final_rmse']:.1f} | {r['noise_sd_kpa']:.1f} | {r['final_rmse'] / r['noise_sd_kpa']:.1f}x | {est_s} | {data_s} |")
    L.append("")
    L.append("## Registration\n")
    L.append("What stancelab's `compare` read from each trial (the files do not name the foot) against the truth: side, "
             "foot length and width (stancelab's from the footprint; the generator's outline length along its axis and "
             "its forefoot width scale), registration and drive.\n")
    L.append("| trial | footprint source | side: read / true | length mm: read / true | width mm: read / true | registration, drive |")
    L.append("|---|---|---|---|---|---|")
    for r in rows:
        if "length_mm" not in r:
            continue
        L.append(f"| {r['name']} | {r['source'].split(' ')[0]} | {r['side_read']} / {r['side']} | {r['length_mm']:.0f} / "
                 f"{r['true_length_mm']:.0f} | {r['width_mm']:.0f} / {r['true_width_mm']:.0f} | {r['registration']}, {r['drive']} |")
    L.append("")
    gen = sum(r["gen_s"] for r in rows)
    cli = sum(r.get("cli_s", 0) for r in rows)
    L.append(f"Time: generation {gen:.0f} s, stancelab import + compare + diagnose {cli:.0f} s, total {total_s:.0f} s.\n")
    return "\n".join(L) + "\n"


if __name__ == "__main__":
    main()
