#!/usr/bin/env python3
"""The diagnosis of every complete stance of real repeated-stance recordings.

For each file (the two Tekscan F-Scan insoles of one subject, FrasP01L.asf and FrasP01R.asf, and the
pedar example), find the stances with `stancelab info --json`, then run `stancelab compare --stance k
--json` and `stancelab diagnose --stance k --json` on every complete stance and collect: the side read,
foot length and width, the named effects, the unexplained result, base and final held-out RMSE, the
data noise floor, the final stiffness k, the seed 000 metric and the diagnose wall time. Then, per foot,
how many stances share the most common diagnosis and the ranges of k, RMSE / floor and the seed 000
metric; across the two Tekscan feet, the ratio of their median k; and a table against the goals.

Python 3.9+, standard library only.

    python tests/peer/real_stances/run.py --cli /tmp/stancelab-base --report tests/peer/real_stances/REPORT.md
    python tests/peer/real_stances/run.py --quick        # first complete stance of each file only

Options: --cli PATH (default: target/release/stancelab of this checkout), --data DIR (default:
$STANCELAB_REAL_DATA, else $STANCELAB_SHARED/data/real, else ../shared/data/real beside the repository),
--report PATH (Markdown), --json PATH (every collected figure). Exits non-zero with a one-line message
when the CLI is missing or one of its commands fails. A figure that is not available is printed "n/a"
and the report says why.
"""

import argparse
import datetime
import hashlib
import json
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))

# The files, with what SOURCES.md of the data folder says about them.
FILES = [
    {
        "name": "FrasP01L",
        "path": "tekscan_fscan_footpress/FrasP01L.asf",
        "subject": "FrasP01",
        "expected_side": "left",
        "source": "Tekscan F-Scan, subject FrasP01, left insole (SOURCES.md)",
    },
    {
        "name": "FrasP01R",
        "path": "tekscan_fscan_footpress/FrasP01R.asf",
        "subject": "FrasP01",
        "expected_side": "right",
        "source": "Tekscan F-Scan, subject FrasP01, right insole (SOURCES.md)",
    },
    {
        "name": "pedar",
        "path": "pedar_salford_example/pressure_example.asc",
        "subject": None,
        "expected_side": None,
        "source": "Novel pedar, 99 + 99 sensors, left and right in one file, no sensor map (SOURCES.md)",
    },
]
# The two feet of one subject whose median k are compared.
FEET_PAIR = ("FrasP01L", "FrasP01R")

# The goals, worded as the project states them.
GOAL_AGREEMENT = "same diagnosis across the stances of one foot: all but at most one stance per foot"
GOAL_RMSE_FLOOR = "final held-out RMSE / noise floor <= 2x"
GOAL_SEED000 = "seed 000 metric <= 8 %"
GOAL_FEET_K = "k of the subject's two feet within 30 %"
GOAL_TIME = "diagnose time <= 10 s per stance"
LIMIT_RMSE_FLOOR = 2.0
LIMIT_SEED000_PCT = 8.0
LIMIT_FEET_K = 0.30
LIMIT_TIME_S = 10.0

COMMAND_TIMEOUT_S = 900
# diagnose's start model without --model: the linear law with k = 2e7 Pa/m.
START_K_MPA_PER_M = 20.0


class CliError(Exception):
    """A stancelab command failed or printed something that is not the expected JSON."""


# ---------------------------------------------------------------------------------------------
# Pure functions (tested in test_run.py)


def side_from_notes(notes):
    """The side a compare note says the CLI read, and that note: (`left`/`right`/None, note/None)."""
    for note in notes or []:
        m = re.search(r"\b(left|right) foot\b", note)
        if m:
            return m.group(1), note
    return None, None


def diagnosis_label(effects, unexplained):
    """The diagnosis as one label: the named effects in order, else `unexplained` or `nothing`."""
    if effects:
        return " + ".join(effects)
    return "unexplained" if unexplained else "nothing"


def agreement(labels):
    """The most common label and how many share it: {label, count, n, tied}.

    Ties go to the label seen first; `tied` lists every label with the top count. No labels:
    label None, count 0.
    """
    counts = {}
    for label in labels:
        counts[label] = counts.get(label, 0) + 1
    if not counts:
        return {"label": None, "count": 0, "n": 0, "tied": []}
    top = max(counts.values())
    tied = [label for label in counts if counts[label] == top]
    return {"label": tied[0], "count": top, "n": len(labels), "tied": tied}


def value_range(values):
    """(min, max) of the values that are not None, or None when there are none."""
    present = [v for v in values if v is not None]
    if not present:
        return None
    return (min(present), max(present))


def median_or_none(values):
    present = [v for v in values if v is not None]
    return statistics.median(present) if present else None


def seed000_metric(instants):
    """Seed 000 metric of one comparison: mean |peak_error_pct| over its area x instant cells.

    `peak_error_pct` is the simulated minus the measured peak pressure, % of the area's maximal
    measured peak over the stance; a cell whose area is never loaded has none and is left out, as
    in `stancelab study`'s Table 2. Returns (mean %, cells) or (None, 0).
    """
    errors = [abs(c["peak_error_pct"]) for c in instants if c.get("peak_error_pct") is not None]
    if not errors:
        return None, 0
    return sum(errors) / len(errors), len(errors)


def at_start_value(k_mpa_per_m, start=START_K_MPA_PER_M, rel=1e-9):
    """True when a calibrated k equals the start value (the fit did not move it)."""
    return k_mpa_per_m is not None and abs(k_mpa_per_m - start) <= rel * start


def ratio(a, b):
    if a is None or b is None or b == 0:
        return None
    return a / b


def check_agreement(agree, none_reason="no complete stance diagnosed"):
    """The agreement goal for one foot: met when all but at most one stance share the diagnosis."""
    n, count = agree["n"], agree["count"]
    if n == 0:
        return {"status": "n/a", "measured": f"n/a: {none_reason}"}
    measured = f"{count} of {n} stances: {agree['label']}"
    if len(agree["tied"]) > 1:
        measured += f" (tied with {', '.join(agree['tied'][1:])})"
    return {"status": "met" if count >= n - 1 else "NOT met", "measured": measured}


def check_at_most(values, limit, digits=2, unit="", none_reason="no complete stance diagnosed"):
    """A per-stance goal `value <= limit`: met when every stance has a value and all are within.

    A missing value makes the goal n/a unless another stance already misses it.
    """
    n = len(values)
    present = [v for v in values if v is not None]
    if n == 0:
        return {"status": "n/a", "measured": f"n/a: {none_reason}"}
    if not present:
        return {"status": "n/a", "measured": f"n/a for all {n} stances"}
    within = sum(1 for v in present if v <= limit)
    measured = f"max {fmt(max(present), digits)}{unit}; {within} of {n} stances within"
    if len(present) < n:
        measured += f" ({n - len(present)} n/a)"
    if within < len(present):
        status = "NOT met"
    elif len(present) < n:
        status = "n/a"
    else:
        status = "met"
    return {"status": status, "measured": measured}


def check_feet_k(median_a, median_b, tolerance=LIMIT_FEET_K):
    """The two feet's median k within `tolerance`: larger / smaller - 1 <= tolerance."""
    if median_a is None or median_b is None or median_a <= 0 or median_b <= 0:
        return {"status": "n/a", "measured": "n/a (a median k is missing)", "ratio": None, "spread": None}
    r = median_a / median_b
    spread = max(r, 1.0 / r) - 1.0
    return {
        # 1e-12: a ratio of exactly 1 + tolerance counts as within despite rounding.
        "status": "met" if spread <= tolerance + 1e-12 else "NOT met",
        "measured": f"ratio {fmt(r, 3)} (larger / smaller - 1 = {fmt(100.0 * spread, 1)} %)",
        "ratio": r,
        "spread": spread,
    }


def fmt(x, digits=2):
    """A number with `digits` decimals, `n/a` for None."""
    if x is None:
        return "n/a"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}f}"


def unexplained_cell(u):
    """`no`, or the unexplained result's region, stance tenth (% of stance) and ratio to the floor."""
    if u is None:
        return "no"
    tenth = u.get("stance_percent")
    when = "n/a" if not tenth else f"{fmt(tenth[0], 0)}-{fmt(tenth[1], 0)} %"
    return f"{u.get('region') or 'n/a'}, {when}, {fmt(u.get('ratio_to_floor'), 1)}x floor"


def outline_cell(outline):
    """The personal outline the diagnosis tried: kept or not, its largest width change and
    stretch, or "none" when none was tried."""
    if not outline:
        return "none"
    warp = outline.get("warp") or {}
    widths = max((abs(k - 1.0) for k in warp.get("scale") or []), default=0.0)
    moved = max((abs(b - a) for a, b in zip(warp.get("along_from_m") or [], warp.get("along_to_m") or [])), default=0.0)
    state = "kept" if outline.get("kept") else "not kept"
    return f"{state}, widths {100 * widths:.0f} %, stretch {1e3 * moved:.1f} mm"


def relief_cell(relief):
    """The final model's personal relief: its raster and largest height, or "none"."""
    if not relief or not relief.get("heights_m"):
        return "none"
    top = max(abs(h) for h in relief["heights_m"])
    return f"{relief['cols']} x {relief['rows']} nodes, max {top * 1e3:.1f} mm"


def fmt_range(r, digits=2):
    return "n/a" if r is None else f"{fmt(r[0], digits)} - {fmt(r[1], digits)}"


def markdown_table(headers, rows):
    """A Markdown table; cells are str()-ed and `|` in them escaped."""

    def cell(x):
        return str(x).replace("|", "\\|").replace("\n", " ")

    lines = ["| " + " | ".join(cell(h) for h in headers) + " |"]
    lines.append("|" + "|".join("---" for _ in headers) + "|")
    for row in rows:
        if len(row) != len(headers):
            raise ValueError(f"row has {len(row)} cells, table has {len(headers)} columns")
        lines.append("| " + " | ".join(cell(c) for c in row) + " |")
    return "\n".join(lines)


def final_model_flags(model):
    """`compare` flags that give the diagnosis's final model, or None when compare cannot express it.

    compare takes a law and its k and c but no named effects and no personal relief (it has no
    --model).
    """
    if model.get("relief"):
        return None
    law = model.get("law", {})
    effects = model.get("effects", {})
    if law.get("kind") != "linear" or model.get("regional_stiffness"):
        return None
    if any(v is not None for v in effects.values()):
        return None
    if model.get("friction", {}).get("kind", "none") != "none":
        return None
    return [
        "--stiffness",
        repr(float(law["stiffness_pa_per_m"])),
        "--dissipation",
        repr(float(law.get("dissipation_s_per_m", 0.0))),
    ]


# ---------------------------------------------------------------------------------------------
# Running the CLI


def run_cli(cli, args):
    """Runs `cli args`; returns (stdout, wall seconds). Raises CliError on failure."""
    cmd = [cli] + args
    shown = "stancelab " + shlex.join(args)
    t0 = time.perf_counter()
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise CliError(f"`{shown}` did not finish in {COMMAND_TIMEOUT_S} s") from None
    except OSError as e:
        raise CliError(f"`{shown}` could not start: {e}") from None
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        lines = [ln for ln in r.stderr.strip().splitlines() if ln.strip()]
        last = lines[-1] if lines else "(no message)"
        raise CliError(f"`{shown}` failed (exit {r.returncode}): {last}")
    return r.stdout, wall


def run_json(cli, args):
    out, wall = run_cli(cli, args)
    try:
        return json.loads(out), wall
    except json.JSONDecodeError as e:
        raise CliError(f"`stancelab {shlex.join(args)}` printed no JSON ({e})") from None


def default_data_dir():
    if os.environ.get("STANCELAB_REAL_DATA"):
        return os.environ["STANCELAB_REAL_DATA"]
    shared = os.environ.get("STANCELAB_SHARED", os.path.join(ROOT, "..", "shared"))
    return os.path.join(shared, "data", "real")


def git_head():
    try:
        r = subprocess.run(
            ["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True
        )
    except OSError:
        return None
    return r.stdout.strip() if r.returncode == 0 else None


def sha256_of(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def loadavg():
    try:
        return os.getloadavg()[0]
    except OSError:
        return None


# ---------------------------------------------------------------------------------------------
# Collecting


def find_stances(cli, path):
    """The file's stances: from `info --json`; when info lists none, from a `compare --json` probe.

    Returns (stances, how, probes) where probes records the commands that refused the file.
    """
    info, _ = run_json(cli, ["info", path, "--json"])
    recordings = [
        {"foot": p.get("foot"), "layout": p.get("layout"), "stances": len(p.get("stances") or [])}
        for p in info.get("pressure") or []
    ]
    stances = info.get("stances") or []
    if stances:
        return stances, "info", {"recordings": recordings}
    probes = {"recordings": recordings}
    try:
        doc, _ = run_json(cli, ["compare", path, "--json"])
        if doc.get("stances"):
            return doc["stances"], "compare (info lists none)", probes
    except CliError as e:
        probes["compare"] = str(e)
    try:
        run_json(cli, ["diagnose", path, "--json"])
    except CliError as e:
        probes["diagnose"] = str(e)
    return [], "info", probes


def collect_stance(cli, path, k, stance, missing):
    rec = {
        "stance": k,
        "frames": [stance.get("first"), stance.get("end")],
        "time_s": [stance.get("start_s"), stance.get("end_s")],
    }

    cmp_doc, cmp_wall = run_json(cli, ["compare", path, "--stance", str(k), "--json"])
    if cmp_doc.get("stance_index") != k:
        raise CliError(f"compare --stance {k} reports stance_index {cmp_doc.get('stance_index')}")
    comparison = cmp_doc.get("comparison") or {}
    side, note = side_from_notes(cmp_doc.get("notes"))
    rec.update(
        {
            "compare_wall_s": cmp_wall,
            "notes": cmp_doc.get("notes") or [],
            "side": side,
            "side_note": note,
            "drive": cmp_doc.get("drive"),
            "registration": cmp_doc.get("registration"),
            "instants": cmp_doc.get("instants"),
            "foot_length_mm": comparison.get("foot_length_mm"),
            "foot_width_mm": comparison.get("foot_width_mm"),
        }
    )
    if side is None:
        missing.append(f"stance {k}: compare's notes name no side")
    metric, cells = seed000_metric(comparison.get("instants") or [])
    rec["seed000_default_pct"], rec["seed000_default_cells"] = metric, cells
    if metric is None:
        missing.append(f"stance {k}: compare's JSON has no peak_error_pct cell (default model)")

    dg, dg_wall = run_json(cli, ["diagnose", path, "--stance", str(k), "--json"])
    before = dg.get("comparison_before") or {}
    if before.get("time_s") and stance.get("start_s") is not None:
        if abs(before["time_s"][0] - stance["start_s"]) > 1e-9:
            raise CliError(
                f"diagnose --stance {k} starts at {before['time_s'][0]} s, the stance at {stance['start_s']} s"
            )
    effects = [s.get("effect") for s in dg.get("steps") or []]
    unexplained = dg.get("unexplained")
    noise = dg.get("data_noise") or {}
    base = dg.get("base") or {}
    final = dg.get("final_calibration") or {}
    k_param = (final.get("parameters") or {}).get("stiffness_pa_per_m")
    floor = noise.get("floor_kpa")
    final_rmse = final.get("rmse_held_out_kpa")
    candidates = (dg.get("stop") or {}).get("candidates") or []
    best = max(candidates, key=lambda c: c.get("relative_gain", float("-inf"))) if candidates else None
    rec.update(
        {
            "diagnose_wall_s": dg_wall,
            "diagnose_reported_s": dg.get("seconds"),
            "naming_rule": dg.get("naming_rule"),
            "effects": effects,
            "step_gains": [
                (s.get("error_before"), s.get("error_after")) for s in dg.get("steps") or []
            ],
            "label": diagnosis_label(effects, unexplained is not None),
            "no_missing_effect": dg.get("no_missing_effect"),
            "unexplained": None
            if unexplained is None
            else {
                "region": unexplained.get("region"),
                "stance_percent": unexplained.get("stance_percent"),
                "frames": unexplained.get("frames"),
                "ratio_to_floor": unexplained.get("ratio_to_floor"),
                "summary": unexplained.get("summary"),
            },
            "min_candidate_p": min((c["p_value"] for c in candidates if c.get("p_value") is not None), default=None),
            "frames_fit": final.get("frames_fit"),
            "frames_held_out": final.get("frames_held_out"),
            "iterations": final.get("iterations"),
            "best_candidate": None
            if best is None
            else {
                "effect": best.get("effect"),
                "relative_gain": best.get("relative_gain"),
                "p_value": best.get("p_value"),
            },
            "base_rmse_kpa": base.get("rmse_held_out_kpa"),
            "final_rmse_kpa": final_rmse,
            "floor_kpa": floor,
            "sd_kpa": noise.get("sd_kpa"),
            "rmse_over_floor": ratio(final_rmse, floor),
            "k_mpa_per_m": None if k_param is None else k_param["value"] / 1e6,
            "k_se_mpa_per_m": None if k_param is None else k_param.get("standard_error", 0.0) / 1e6,
            "base_k_mpa_per_m": None
            if (base.get("parameters") or {}).get("stiffness_pa_per_m") is None
            else base["parameters"]["stiffness_pa_per_m"]["value"] / 1e6,
            "final_model": dg.get("final_model"),
            "outline": outline_cell(dg.get("outline")),
        }
    )
    for key, what in [
        ("base_rmse_kpa", "base.rmse_held_out_kpa"),
        ("final_rmse_kpa", "final_calibration.rmse_held_out_kpa"),
        ("floor_kpa", "data_noise.floor_kpa"),
        ("sd_kpa", "data_noise.sd_kpa"),
        ("k_mpa_per_m", "final_calibration.parameters.stiffness_pa_per_m"),
    ]:
        if rec[key] is None:
            missing.append(f"stance {k}: diagnose's JSON has no {what}")

    m_base, _ = seed000_metric(before.get("instants") or [])
    m_final, c_final = seed000_metric((dg.get("comparison_after") or {}).get("instants") or [])
    rec["seed000_base_pct"] = m_base
    rec["seed000_final_pct"], rec["seed000_final_cells"] = m_final, c_final
    if m_final is None:
        missing.append(f"stance {k}: diagnose's comparison_after has no peak_error_pct cell")

    # compare has no --model; when the final model is a plain linear law, compare with its k and c
    # must give diagnose's comparison_after.
    flags = final_model_flags(dg.get("final_model") or {})
    if flags is None:
        rec["final_compare_check"] = None
    else:
        doc, _ = run_json(cli, ["compare", path, "--stance", str(k)] + flags + ["--json"])
        m_cmp, _ = seed000_metric((doc.get("comparison") or {}).get("instants") or [])
        rec["final_compare_check"] = {
            "flags": flags,
            "seed000_pct": m_cmp,
            "difference_pct": None if (m_cmp is None or m_final is None) else m_cmp - m_final,
        }
    return rec


def study_check(cli, path, first_stance_metric):
    """`stancelab study` Table 2 average on the imported trial (first complete stance, default model)."""
    with tempfile.TemporaryDirectory(prefix="real_stances_") as tmp:
        bundle = os.path.join(tmp, "trial.stlb")
        run_cli(cli, ["import", path, "--out", bundle])
        doc, _ = run_json(cli, ["study", tmp, "--json"])
    average = ((doc.get("table2") or {}).get("average") or [{}])[0]
    mean = average.get("mean_pct")
    return {
        "study_table2_average_pct": mean,
        "cells": average.get("count"),
        "script_pct": first_stance_metric,
        "difference_pct": None if (mean is None or first_stance_metric is None) else first_stance_metric - mean,
    }


def summarise_file(f):
    stances = f["diagnosed"]
    labels = [s["label"] for s in stances]
    f["agreement"] = agreement(labels)
    f["k_range_mpa_per_m"] = value_range([s["k_mpa_per_m"] for s in stances])
    f["k_median_mpa_per_m"] = median_or_none([s["k_mpa_per_m"] for s in stances])
    f["rmse_over_floor_range"] = value_range([s["rmse_over_floor"] for s in stances])
    f["seed000_final_range_pct"] = value_range([s["seed000_final_pct"] for s in stances])
    f["seed000_default_range_pct"] = value_range([s["seed000_default_pct"] for s in stances])
    f["diagnose_wall_range_s"] = value_range([s["diagnose_wall_s"] for s in stances])
    f["foot_length_range_mm"] = value_range([s["foot_length_mm"] for s in stances])
    f["foot_width_range_mm"] = value_range([s["foot_width_mm"] for s in stances])
    f["sides_read"] = sorted({s["side"] or "n/a" for s in stances})
    f["foot_length_median_mm"] = median_or_none([s["foot_length_mm"] for s in stances])
    f["unexplained_region_agreement"] = agreement([s["unexplained"]["region"] for s in stances if s["unexplained"]])
    f["k_at_start"] = [s["stance"] for s in stances if at_start_value(s["k_mpa_per_m"])]


def goal_rows(files, feet, quick=False):
    """The goal table: (goal, scope, measured, status) rows, one per goal and file."""
    rows = []

    def per_stance(goal, key, limit, digits, unit, scope=""):
        for f in files:
            c = check_at_most(
                [s[key] for s in f["diagnosed"]], limit, digits, unit, f.get("none_reason", "no complete stance diagnosed")
            )
            rows.append((goal, f["name"] + scope, c["measured"], c["status"]))

    for f in files:
        c = check_agreement(f["agreement"], f.get("none_reason", "no complete stance diagnosed"))
        measured = c["measured"] + (" (quick run: one stance per file)" if quick and f["agreement"]["n"] else "")
        rows.append((GOAL_AGREEMENT, f["name"], measured, c["status"]))
    per_stance(GOAL_RMSE_FLOOR, "rmse_over_floor", LIMIT_RMSE_FLOOR, 2, "x")
    per_stance(GOAL_SEED000, "seed000_final_pct", LIMIT_SEED000_PCT, 2, " %", ", diagnosis's final model")
    per_stance(
        GOAL_SEED000, "seed000_default_pct", LIMIT_SEED000_PCT, 2, " %", ", compare's default model (k = 20 MPa/m)"
    )
    rows.append((GOAL_FEET_K, " vs ".join(FEET_PAIR) + " (median final k)", feet["measured"], feet["status"]))
    per_stance(GOAL_TIME, "diagnose_wall_s", LIMIT_TIME_S, 1, " s")
    return rows


# ---------------------------------------------------------------------------------------------
# Report


def render_report(run):
    out = []
    w = out.append
    w("# Diagnosis of every complete stance of real repeated-stance recordings")
    w("")
    w("Generated by `tests/peer/real_stances/run.py`; do not edit by hand.")
    w("")
    w(f"- Command: `{run['command']}`")
    if run.get("python_command") and run["python_command"] != run["command"]:
        w(f"  (which ran `{run['python_command']}`)")
    w(f"- Working directory: `{run['cwd']}`")
    w(f"- CLI: `{run['cli']}`, `{run['cli_version']}`, sha256 `{run['cli_sha256'][:16]}…`")
    w(
        f"- Checkout commit (`git rev-parse --short HEAD`): `{run['git_head'] or 'n/a'}` "
        "(the commit of this checkout at run time; the CLI itself prints only its version)"
    )
    w(f"- Data: `{run['data_dir']}`")
    w(f"- Mode: {'quick (first complete stance of each file)' if run['quick'] else 'full (every complete stance)'}")
    w(
        f"- Run: started {run['started_utc']} UTC, took {run['total_s']:.1f} s; 1-min load average "
        f"{fmt(run['load_start'], 2)} at the start, {fmt(run['load_end'], 2)} at the end "
        f"({run['cpu_count']} CPUs; diagnose times are wall times on a shared machine)"
    )
    w("")
    w("## Goals")
    w("")
    w(markdown_table(["goal", "scope", "measured", "status"], run["goals"]))
    w("")
    feet = run["feet"]
    w(
        f"Median k: {FEET_PAIR[0]} {fmt(feet['median_a'], 2)} MPa/m, {FEET_PAIR[1]} "
        f"{fmt(feet['median_b'], 2)} MPa/m; ratio {FEET_PAIR[0]} / {FEET_PAIR[1]} = {fmt(feet['ratio'], 3)}."
    )
    w("")
    fa, fb = (next(f for f in run["files"] if f["name"] == n) for n in FEET_PAIR)
    la, lb = fa["foot_length_median_mm"], fb["foot_length_median_mm"]
    w(
        f"Median foot length read: {FEET_PAIR[0]} {fmt(la, 1)} mm, {FEET_PAIR[1]} {fmt(lb, 1)} mm "
        f"(ratio {fmt(ratio(la, lb), 3)}); the two files are one subject's feet."
    )
    ps = [s["min_candidate_p"] for f in run["files"] for s in f["diagnosed"] if s["min_candidate_p"] is not None]
    if ps:
        w("")
        w(
            f"Smallest sign-flip p of any candidate effect over all diagnosed stances: {fmt(min(ps), 3)} "
            "(diagnose's resampled naming rule names an effect only when p < gain_alpha, 0.05 by default in "
            "crates/diagnose; the p is exact over the held-out blocks, so a stance with few blocks cannot reach it)."
        )
    w("")
    w("## Per foot")
    w("")
    rows = []
    for f in run["files"]:
        a = f["agreement"]
        rows.append(
            (
                f["name"],
                f"{len(f['stances'])} ({f['complete']} complete)",
                len(f["diagnosed"]),
                "n/a" if a["n"] == 0 else f"{a['label']} ({a['count']} of {a['n']})",
                fmt_range(f["k_range_mpa_per_m"], 2),
                fmt(f["k_median_mpa_per_m"], 2),
                fmt_range(f["rmse_over_floor_range"], 1),
                fmt_range(f["seed000_final_range_pct"], 1),
                fmt_range(f["seed000_default_range_pct"], 1),
                fmt_range(f["diagnose_wall_range_s"], 1),
                f"{fmt_range(f['foot_length_range_mm'], 1)} x {fmt_range(f['foot_width_range_mm'], 1)}",
            )
        )
    w(
        markdown_table(
            [
                "file",
                "stances detected",
                "diagnosed",
                "most common diagnosis",
                "k range, MPa/m",
                "median k",
                "final RMSE / floor",
                "seed 000 final, %",
                "seed 000 default, %",
                "diagnose s",
                "foot L x W read, mm",
            ],
            rows,
        )
    )
    w("")
    for f in run["files"]:
        w(f"### {f['name']}: `{f['path']}`")
        w("")
        w(f"{f['source']}. Stances from `{f['stances_from']}`:")
        w("")
        st_rows = [
            (i, s.get("first"), s.get("end"), f"{fmt(s.get('start_s'), 3)} - {fmt(s.get('end_s'), 3)}", fmt(s.get("complete")))
            for i, s in enumerate(f["stances"])
        ]
        if st_rows:
            w(markdown_table(["stance", "first frame", "end frame (exclusive)", "time, s", "complete"], st_rows))
        else:
            w("No stance detected.")
            rec = f["probes"].get("recordings") or []
            if rec:
                w("")
                w(
                    "info's pressure recordings: "
                    + "; ".join(f"foot {r['foot']}, layout {r['layout']}, {r['stances']} stances" for r in rec)
                    + "."
                )
            for tool in ("compare", "diagnose"):
                if tool in f["probes"]:
                    w("")
                    w(f"- {tool} without `--stance`: {f['probes'][tool]}")
        w("")
        if f["diagnosed"]:
            rows = []
            for s in f["diagnosed"]:
                u = s["unexplained"]
                rows.append(
                    (
                        s["stance"],
                        s["side"] or "n/a",
                        f"{fmt(s['foot_length_mm'], 1)} x {fmt(s['foot_width_mm'], 1)}",
                        ", ".join(s["effects"]) or "none",
                        unexplained_cell(u),
                        s.get("outline") or "none",
                        relief_cell((s.get("final_model") or {}).get("relief")),
                        fmt(s["base_rmse_kpa"], 1),
                        fmt(s["final_rmse_kpa"], 1),
                        f"{fmt(s['floor_kpa'], 2)} / {fmt(s['sd_kpa'], 2)}",
                        fmt(s["rmse_over_floor"], 1),
                        f"{fmt(s['k_mpa_per_m'], 2)} ± {fmt(s['k_se_mpa_per_m'], 2)}",
                        fmt(s["seed000_final_pct"], 1),
                        fmt(s["seed000_default_pct"], 1),
                        f"{fmt(s['diagnose_wall_s'], 1)} / {fmt(s['diagnose_reported_s'], 1)}",
                    )
                )
            w(
                markdown_table(
                    [
                        "stance",
                        "side read",
                        "foot L x W, mm",
                        "effects named",
                        "unexplained (region, tenth, ratio)",
                        "personal outline",
                        "personal relief",
                        "base RMSE, kPa",
                        "final RMSE, kPa",
                        "floor / sd, kPa",
                        "final / floor",
                        "final k, MPa/m",
                        "seed 000 final, %",
                        "seed 000 default, %",
                        "diagnose s (wall / own)",
                    ],
                    rows,
                )
            )
            w("")
            cand = []
            for s in f["diagnosed"]:
                b = s["best_candidate"]
                cand.append(
                    (
                        s["stance"],
                        s["label"],
                        "n/a" if b is None else b["effect"],
                        "n/a" if b is None else fmt(b["relative_gain"], 3),
                        "n/a" if b is None else fmt(b["p_value"], 3),
                        f"IC {s['instants'].get('initial_contact')}, LR {s['instants'].get('loading_response')}, "
                        f"MS {s['instants'].get('midstance')}, PO {s['instants'].get('push_off')}"
                        if s.get("instants")
                        else "n/a",
                        fmt(s["base_k_mpa_per_m"], 2),
                        fmt(s["min_candidate_p"], 3),
                        f"{fmt(s['frames_fit'])} / {fmt(s['frames_held_out'])}",
                        fmt(s["iterations"]),
                    )
                )
            w(
                markdown_table(
                    [
                        "stance",
                        "diagnosis",
                        "stop: best candidate",
                        "its relative gain",
                        "its p",
                        "instants (frames)",
                        "base k, MPa/m",
                        "smallest candidate p",
                        "frames fit / held out",
                        "final fit iterations",
                    ],
                    cand,
                )
            )
            w("")
            notes = sorted({s["side_note"] for s in f["diagnosed"] if s["side_note"]})
            for n in notes:
                w(f"- Side note from compare: \"{n}\"")
            if f["expected_side"]:
                wrong = [s["stance"] for s in f["diagnosed"] if s["side"] != f["expected_side"]]
                if wrong:
                    w(f"- **Side read differs from the file's side ({f['expected_side']}) on stances {wrong}.**")
                else:
                    w(f"- Side read on every stance: {f['expected_side']}, as the file's name and SOURCES.md say.")
            ra = f["unexplained_region_agreement"]
            if ra["n"]:
                w(
                    f"- Unexplained region: {ra['label']} on {ra['count']} of {ra['n']} stances reporting one "
                    f"(regions: {', '.join(s['unexplained']['region'] for s in f['diagnosed'] if s['unexplained'])})."
                )
            if f["k_at_start"]:
                w(
                    f"- **Final k equals diagnose's start value {fmt(START_K_MPA_PER_M, 0)} MPa/m on stances "
                    f"{f['k_at_start']}: the calibration did not move k from its start there.**"
                )
            for u in [s for s in f["diagnosed"] if s["unexplained"]][:1]:
                w(f"- Unexplained summary, stance {u['stance']}: \"{u['unexplained']['summary']}\"")
            w("")
        if f["missing"]:
            w("Not available:")
            w("")
            for m in f["missing"]:
                w(f"- {m}")
            w("")

    w("## How the figures are read")
    w("")
    w(
        "- Stances: `stancelab info FILE --json`, its `stances` (0-based, `complete` flag); every complete "
        "stance k is run as `stancelab compare FILE --stance k --json` and `stancelab diagnose FILE --stance k --json` "
        "(default naming rule: " + ", ".join(sorted({s["naming_rule"] for f in run["files"] for s in f["diagnosed"] if s.get("naming_rule")}) or ["n/a"]) + ")."
    )
    w(
        "- Side read: the note of `compare` that names the foot (the Tekscan files do not say which foot; "
        "info's `pressure[].foot` is null). Foot length and width: compare's `comparison.foot_length_mm` / `foot_width_mm`."
    )
    w(
        "- Diagnosis: diagnose's `steps[].effect` in order; with none named, `unexplained` when diagnose "
        "reports `unexplained`, else `nothing`. Agreement counts stances with the same label."
    )
    w(
        "- RMSE: `base.rmse_held_out_kpa`, `final_calibration.rmse_held_out_kpa`; floor: `data_noise.floor_kpa` "
        "(sd: `data_noise.sd_kpa`); k: `final_calibration.parameters.stiffness_pa_per_m` (± its standard error)."
    )
    w(
        "- Seed 000 metric: the CLI prints no single number for it. compare's JSON lists the Table 2 cells "
        "(`comparison.instants`: foot, forefoot, midfoot, hindfoot x IC, LR, MS, PO) with `peak_error_pct` "
        "(simulated - measured peak, % of the area's maximal measured peak); the metric is the mean of "
        "|peak_error_pct| over the cells that have one, the Table 2 average of `stancelab study` for one trial."
    )
    sc = run.get("study_check")
    if sc:
        w(
            f"  Check: `stancelab study` on `{sc['file']}` imported to .stlb gives a Table 2 average of "
            f"{fmt(sc['study_table2_average_pct'], 4)} % over {sc['cells']} cells; this script gives "
            f"{fmt(sc['script_pct'], 4)} % for that stance (difference {fmt(sc['difference_pct'], 6)})."
        )
    w(
        "- \"seed 000 default\": compare with its default model (linear law, k = 20 MPa/m, c = 0). "
        "\"seed 000 final\": the diagnosis's final model. compare has no `--model` option, so this is read "
        "from diagnose's `comparison_after` (the same comparison document at the final model)."
    )
    checks = [
        (f["name"], s["stance"], s["final_compare_check"])
        for f in run["files"]
        for s in f["diagnosed"]
    ]
    done = [(n, k, c) for n, k, c in checks if c is not None]
    if done:
        worst = max(abs(c["difference_pct"]) for _, _, c in done if c["difference_pct"] is not None) if any(
            c["difference_pct"] is not None for _, _, c in done
        ) else None
        w(
            f"  Check: where the final model is a plain linear law ({len(done)} of {len(checks)} stances), compare run with "
            f"`--stiffness k --dissipation c` of that model gives the same metric (largest difference {fmt(worst, 6)} %)."
        )
    undone = [(n, k) for n, k, c in checks if c is None]
    if undone:
        w(
            "  Not checked with compare (the final model has a named effect compare cannot express): "
            + ", ".join(f"{n} stance {k}" for n, k in undone)
            + "."
        )
    w(
        "- Diagnose time: the wall time of the `diagnose` process measured by this script (diagnose's own "
        "`seconds` is in the JSON output)."
    )
    w(
        f"- Feet k goal: median final k of each foot; within 30 % means larger / smaller - 1 <= {LIMIT_FEET_K}."
    )
    w("")
    return "\n".join(out) + "\n"


def print_summary(run):
    print(markdown_table(["goal", "scope", "measured", "status"], run["goals"]))
    for f in run["files"]:
        for s in f["diagnosed"]:
            print(
                f"{f['name']} stance {s['stance']}: {s['label']}; k {fmt(s['k_mpa_per_m'], 2)} MPa/m; "
                f"final/floor {fmt(s['rmse_over_floor'], 1)}; seed000 final {fmt(s['seed000_final_pct'], 1)} %; "
                f"diagnose {fmt(s['diagnose_wall_s'], 1)} s"
            )
    print(f"total {run['total_s']:.1f} s")


# ---------------------------------------------------------------------------------------------


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="only the first complete stance of each file")
    p.add_argument(
        "--cli",
        default=os.path.join(ROOT, "target", "release", "stancelab"),
        help="the stancelab binary (default: target/release/stancelab of this checkout)",
    )
    p.add_argument("--data", default=None, help="the real data folder (default: see the module docstring)")
    p.add_argument("--report", help="write the Markdown report here")
    p.add_argument("--json", dest="json_out", help="write every collected figure here as JSON")
    return p.parse_args(argv)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    a = parse_args(argv)
    cli = os.path.abspath(a.cli)
    if not (os.path.isfile(cli) and os.access(cli, os.X_OK)):
        sys.exit(
            f"run.py: error: no stancelab CLI at {cli} (cargo build --release -p stancelab-cli, or --cli PATH)"
        )
    data = os.path.abspath(a.data or default_data_dir())
    for f in FILES:
        if not os.path.isfile(os.path.join(data, f["path"])):
            sys.exit(f"run.py: error: missing data file {os.path.join(data, f['path'])} (set --data DIR)")

    started = datetime.datetime.now(datetime.timezone.utc)
    t0 = time.perf_counter()
    python_command = shlex.join([os.path.basename(sys.executable), os.path.relpath(__file__)] + argv)
    run = {
        "command": os.environ.get("REAL_STANCES_COMMAND") or python_command,
        "python_command": python_command,
        "cwd": os.getcwd(),
        "cli": cli,
        "cli_sha256": sha256_of(cli),
        "git_head": git_head(),
        "data_dir": data,
        "quick": a.quick,
        "started_utc": started.strftime("%Y-%m-%d %H:%M:%S"),
        "load_start": loadavg(),
        "cpu_count": os.cpu_count(),
        "files": [],
    }
    try:
        out, _ = run_cli(cli, ["--version"])
        run["cli_version"] = out.strip()
        for spec in FILES:
            path = os.path.join(data, spec["path"])
            stances, how, probes = find_stances(cli, path)
            complete = [i for i, s in enumerate(stances) if s.get("complete")]
            chosen = complete[:1] if a.quick else complete
            f = dict(spec)
            f.update(
                {
                    "stances": stances,
                    "stances_from": how,
                    "probes": probes,
                    "complete": len(complete),
                    "diagnosed": [],
                    "missing": [],
                }
            )
            if not stances:
                refused = [t for t in ("compare", "diagnose") if t in probes]
                f["none_reason"] = "no stance detected" + (
                    f" ({' and '.join(refused)} refuse the file, see its section)" if refused else ""
                )
                f["missing"].append(f"every per-stance figure: {f['none_reason']}")
            elif not complete:
                f["none_reason"] = "no complete stance"
                f["missing"].append("every per-stance figure: no complete stance")
            for k in chosen:
                print(f"{spec['name']}: stance {k} ...", file=sys.stderr, flush=True)
                f["diagnosed"].append(collect_stance(cli, path, k, stances[k], f["missing"]))
            summarise_file(f)
            run["files"].append(f)
        first = next((f for f in run["files"] if f["diagnosed"]), None)
        if first is not None:
            sc = study_check(cli, os.path.join(data, first["path"]), first["diagnosed"][0]["seed000_default_pct"])
            sc["file"] = first["name"]
            sc["stance"] = first["diagnosed"][0]["stance"]
            run["study_check"] = sc
    except CliError as e:
        sys.exit(f"run.py: error: {e}")

    by_name = {f["name"]: f for f in run["files"]}
    ma = by_name[FEET_PAIR[0]]["k_median_mpa_per_m"]
    mb = by_name[FEET_PAIR[1]]["k_median_mpa_per_m"]
    feet = check_feet_k(ma, mb)
    feet.update({"median_a": ma, "median_b": mb})
    run["feet"] = feet
    run["goals"] = goal_rows(run["files"], feet, a.quick)
    run["total_s"] = time.perf_counter() - t0
    run["load_end"] = loadavg()

    if a.report:
        with open(a.report, "w", encoding="utf-8") as fh:
            fh.write(render_report(run))
    if a.json_out:
        with open(a.json_out, "w", encoding="utf-8") as fh:
            json.dump(run, fh, indent=1)
            fh.write("\n")
    print_summary(run)
    return 0


if __name__ == "__main__":
    sys.exit(main())
