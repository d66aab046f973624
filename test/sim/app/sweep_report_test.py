#!/usr/bin/python3
"""Tests tools/sweep_report.py on synthetic sweep directories.

Checks: summary.html is written as one file whose only images are embedded PNGs (the
expected number, each valid and not blank), it names every group's success rate with
its Wilson interval, the verdicts and the worst runs' commands, exit and failures; a
run without metric values, a text-valued dispersion and a constant one are handled; a
sweep of one run without dispersions still renders; a malformed summary.json, a
missing runs.csv and a missing directory are exit 2 naming the file.
"""
import base64
import csv
import io
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import matplotlib.image as mpimg
import numpy as np

TOOL = sys.argv[1]
failures = []


def check(condition, text):
    if not condition:
        failures.append(text)
        print("FAIL:", text)


def wilson(passed, n):
    z = 1.959963984540054
    p = passed / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return [max(0.0, centre - half), min(1.0, centre + half)]


def stats(values):
    finite = np.array([v for v in values if v is not None and math.isfinite(v)])
    if finite.size == 0:
        return {"n": 0, **{k: None for k in ("mean", "std", "min", "p5", "p50", "p95", "p99", "max")}}
    return {"n": int(finite.size), "mean": float(finite.mean()),
            "std": float(finite.std(ddof=1)) if finite.size > 1 else 0.0,
            "min": float(finite.min()), "max": float(finite.max()),
            **{"p%d" % q: float(np.percentile(finite, q)) for q in (5, 50, 95, 99)}}


def cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return "nan" if not math.isfinite(v) else repr(v)
    return str(v)


def make_sweep(d, rows, points, metrics, dispersed, grid_key=None, min_success_rate=0.8):
    """Writes runs.csv and summary.json as `hexsim sweep` does; rows are dicts with
    point, seed, pass, exit, failures, and the dispersed and metric values."""
    header = ["run", "scenario", "point", "seed"] + ([grid_key] if grid_key else []) + \
             ["dispersed." + n for n in dispersed] + metrics + ["pass", "exit"]
    with open(os.path.join(d, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for i, r in enumerate(rows):
            w.writerow([i, "hover", r["point"], r["seed"]] + ([points[r["point"]]] if grid_key else []) +
                       [cell(r[n]) for n in dispersed] + [cell(r[m]) for m in metrics] +
                       [1 if r["pass"] else 0, r["exit"]])
    groups, total_passed = [], 0
    for name, value in points.items():
        mine = [(i, r) for i, r in enumerate(rows) if r["point"] == name]
        passed = sum(1 for _, r in mine if r["pass"])
        total_passed += passed
        lo, hi = wilson(passed, len(mine))
        ranked = sorted(mine, key=lambda ir: (ir[1]["pass"], -(ir[1][metrics[0]] if ir[1][metrics[0]] is not None
                                                                and math.isfinite(ir[1][metrics[0]]) else math.inf)))
        worst = [{"run": i, "seed": r["seed"], "pass": r["pass"], metrics[0]: r[metrics[0]],
                  "failures": r["failures"], "exit": r["exit"],
                  "run_dir": "runs/hover/%s/seed_%d" % (name, r["seed"]),
                  "command": "hexsim run scenarios/hover_%s.yaml --seed %d --out repro/hover_%s_seed_%d"
                             % (name, r["seed"], name, r["seed"])} for i, r in ranked[:2]]
        groups.append({"scenario": "hover", "point": name,
                       "set": {grid_key: value} if grid_key else {},
                       "case_file": "scenarios/hover_%s.yaml" % name, "runs": len(mine), "passed": passed,
                       "success_rate": passed / len(mine), "success_rate_wilson_95": [lo, hi],
                       "pass": lo >= min_success_rate,
                       "metrics": {m: stats([r[m] for _, r in mine]) for m in metrics}, "worst": worst})
    lo, hi = wilson(total_passed, len(rows))
    summary = {"sweep": "synthetic", "runs": len(rows), "passed": total_passed,
               "success_rate": total_passed / len(rows), "success_rate_wilson_95": [lo, hi],
               "acceptance": {"rule": "each group's 95 % Wilson lower bound >= min_success_rate",
                              "min_success_rate": min_success_rate},
               "pass": all(g["pass"] for g in groups), "metrics": metrics, "worst_by": metrics[0],
               "groups": groups, "commands_run_in": "the sweep directory"}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    return summary


def images_of(page):
    """The page's images as arrays; fails the test for any that is not an embedded PNG."""
    sources = re.findall(r"<img src='([^']*)'", page)
    arrays = []
    for s in sources:
        prefix = "data:image/png;base64,"
        check(s.startswith(prefix), "image embedded as a PNG data URI: %s" % s[:40])
        if s.startswith(prefix):
            arrays.append(mpimg.imread(io.BytesIO(base64.b64decode(s[len(prefix):])), format="png"))
    return arrays


def run_tool(d):
    return subprocess.run(["/usr/bin/python3", TOOL, d], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as root:
    # GIVEN two grid points of 8 runs, one run that never flew (no metric values, killed
    # by a signal), one that flew and failed its bounds, a text-valued dispersion, a
    # constant one and a metric no run has.
    d = os.path.join(root, "two_points")
    os.makedirs(d)
    rng = np.random.default_rng(7)
    points = {"p0": "[4.0, 4.0, 6.0]", "p1": "[2.0, 2.0, 3.0]"}
    dispersed = ["vehicle.mass_kg", "vehicle.motor_thrust_scale.0", "vehicle.motor_thrust_scale.1",
                 "fsw.estimator.kind", "initial.n_m"]
    metrics = ["tracking.n.std", "modes.failsafe", "nees.position.mean"]
    rows = []
    for point in points:
        for seed in range(1, 9):
            rows.append({"point": point, "seed": seed, "pass": True, "exit": "0", "failures": [],
                         "vehicle.mass_kg": float(rng.uniform(1.8, 2.2)),
                         "vehicle.motor_thrust_scale.0": float(rng.normal(1, 0.02)),
                         "vehicle.motor_thrust_scale.1": float(rng.normal(1, 0.02)),
                         "fsw.estimator.kind": ["ekf", "ukf, delayed"][seed % 2],
                         "initial.n_m": 1.5,
                         "tracking.n.std": float(rng.uniform(0.02, 0.05)),
                         "modes.failsafe": 0.0, "nees.position.mean": None})
    rows[3].update({"pass": False, "exit": "signal 6", "failures": ["hexsim run ended with signal 6"],
                    "tracking.n.std": None, "modes.failsafe": math.nan})
    rows[12].update({"pass": False, "exit": "0", "failures": ["tracking.n.std 0.31 > max 0.1"],
                     "tracking.n.std": 0.31, "modes.failsafe": 1.0})
    summary = make_sweep(d, rows, points, metrics, dispersed, grid_key="fsw.control.lqr.q_pos_per_m2")

    # WHEN the page is made
    r = run_tool(d)
    check(r.returncode == 0, "exit 0 for a good sweep: %d %s" % (r.returncode, r.stderr))
    check(r.stderr == "", "no messages for a good sweep: %s" % r.stderr)
    path = os.path.join(d, "summary.html")
    check(os.path.isfile(path), "summary.html written")
    page = open(path).read() if os.path.isfile(path) else ""

    # THEN: the success rate plot, a histogram per metric with values (2) and a scatter
    # grid per metric with values (2).
    arrays = images_of(page)
    check(len(arrays) == 5, "5 images, got %d" % len(arrays))
    for i, a in enumerate(arrays):
        check(a.ndim == 3 and a.shape[0] > 100 and a.shape[1] > 100, "image %d has a size" % i)
        check(float(np.std(a[..., :3])) > 0.01, "image %d is not blank" % i)
    check(not re.search(r"(src|href)='(?!data:)", page), "no reference to another file")
    check("Sweep synthetic" in page, "sweep name in the header")
    check("87.5 %" in page, "the groups' success rate 7/8 as 87.5 %")
    lo, hi = summary["success_rate_wilson_95"]
    check("<td>87.5 %% [%.1f %%, %.1f %%]</td>" % (100 * lo, 100 * hi) in page.split("<h2>")[0],
          "the sweep's success rate 14/16 with its Wilson interval in the header")
    for g in summary["groups"]:
        lo, hi = g["success_rate_wilson_95"]
        check("[%.1f %%, %.1f %%]" % (100 * lo, 100 * hi) in page, "Wilson interval of %s" % g["point"])
        for w in g["worst"]:
            check("<code>%s</code>" % w["command"] in page, "worst-run command %s" % w["command"])
    check(summary["groups"][0]["worst"][0]["seed"] == 4, "the run that never flew is the worst of p0")
    check("signal 6" in page and "hexsim run ended with signal 6" in page, "the crashed run's exit and failure")
    check("tracking.n.std 0.31 &gt; max 0.1" in page, "a failed bound, escaped")
    check("[4.0, 4.0, 6.0]" in page, "the grid point's setting in the groups table")
    check("min_success_rate 80.0 %" in page, "acceptance rule")
    check(page.count("class=fail>FAIL") >= 3, "the failing groups and the verdict marked FAIL")
    check("nees.position.mean: no run has a value" in page, "an all-empty metric is named")
    check("initial.n_m (constant)" in page, "a constant dispersion is left out and named")
    left_out = page.split("Not plotted:")[-1].split("</p>")[0]
    check("fsw.estimator.kind" not in left_out, "the text-valued dispersion is plotted by category")

    # One run, no dispersions, one group: no success-rate or scatter plot.
    d1 = os.path.join(root, "one_run")
    os.makedirs(d1)
    one = [{"point": "nominal", "seed": 1, "pass": True, "exit": "0", "failures": [],
            "tracking.n.std": 0.03, "modes.failsafe": 0.0}]
    make_sweep(d1, one, {"nominal": None}, ["tracking.n.std", "modes.failsafe"], [])
    r = run_tool(d1)
    check(r.returncode == 0, "exit 0 for one run: %s" % r.stderr)
    page1 = open(os.path.join(d1, "summary.html")).read() if r.returncode == 0 else ""
    check(len(images_of(page1)) == 2, "one run: 2 histograms")
    check("No dispersed parameter varies" in page1, "one run: no scatter, said so")
    check("hexsim run scenarios/hover_nominal.yaml --seed 1" in page1, "one run: its command")

    # Bad input: exit 2 naming the file.
    bad = os.path.join(d1, "summary.json")
    with open(bad, "w") as f:
        f.write('{"sweep": "truncated", "groups": [')
    r = run_tool(d1)
    check(r.returncode == 2 and bad in r.stderr, "malformed summary.json: exit 2 naming it: %d %s"
          % (r.returncode, r.stderr))
    with open(bad, "w") as f:
        json.dump({"sweep": "no groups"}, f)
    r = run_tool(d1)
    check(r.returncode == 2 and bad in r.stderr and "'groups'" in r.stderr,
          "summary.json without groups: exit 2 naming it and the key: %s" % r.stderr)
    broken = json.load(open(os.path.join(d, "summary.json")))
    broken["groups"][1]["worst"] = "seed 5"
    with open(bad, "w") as f:
        json.dump(broken, f)
    r = run_tool(d1)
    check(r.returncode == 2 and "groups[1]" in r.stderr and "'worst'" in r.stderr,
          "summary.json with a malformed group: exit 2 naming the group: %s" % r.stderr)
    os.remove(os.path.join(d, "runs.csv"))
    r = run_tool(d)
    check(r.returncode == 2 and os.path.join(d, "runs.csv") in r.stderr, "missing runs.csv: exit 2 naming it")
    r = run_tool(os.path.join(root, "nonexistent"))
    check(r.returncode == 2 and "nonexistent" in r.stderr, "missing directory: exit 2")

print("%d checks failed" % len(failures))
sys.exit(1 if failures else 0)
