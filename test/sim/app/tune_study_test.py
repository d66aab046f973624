#!/usr/bin/python3
"""The tuner's end-to-end test: from a deliberately detuned LQR (position weights a
twentieth of the shipped ones), the 16-trial study of scenarios/tuning/lqr_detuned.tune.yaml
(two 10 s flights per trial, two workers, fixed seeds) must find a configuration whose
tracking error on ten fresh seeds is significantly below the start's.

Usage: tune_study_test.py HEXSIM SOURCE_DIR WORK_DIR
"""

import csv
import hashlib
import json
import os
import shutil
import subprocess
import sys
import time


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def main(hexsim, source, work):
    failures = []

    def check(condition, text):
        if not condition:
            failures.append(text)

    default_config = os.path.join(source, "fsw", "config", "default.yaml")
    before = digest(default_config)
    shutil.rmtree(work, ignore_errors=True)
    out = os.path.join(work, "study")
    # GIVEN the detuned study WHEN hexsim tune runs it with two workers
    start_s = time.monotonic()
    result = subprocess.run([hexsim, "tune", os.path.join(source, "scenarios", "tuning", "lqr_detuned.tune.yaml"),
                             "--out", out, "--jobs", "2"], capture_output=True, text=True)
    wall_s = time.monotonic() - start_s
    print(result.stdout)
    print(result.stderr, file=sys.stderr)
    check(result.returncode == 0, f"hexsim tune exit code {result.returncode}")
    if result.returncode != 0:
        for log in ("driver.log", "workers/worker_0.log", "workers/worker_1.log"):
            path = os.path.join(out, log)
            if os.path.exists(path):
                print(f"--- {log}\n" + open(path).read()[-3000:])
        print("tune_study_test: FAIL: " + "; ".join(failures))
        return 1

    # THEN the study has its 16 trials, the start among them, and a best below the start
    with open(os.path.join(out, "trials.csv")) as f:
        trials = list(csv.DictReader(f))
    check(len(trials) == 16, f"{len(trials)} trials, expected 16")
    check(all(t["state"] == "COMPLETE" for t in trials), "a trial did not complete")
    start = [t for t in trials if t["start"] == "1"]
    check(len(start) == 1 and float(start[0]["control.lqr.q_pos_per_m2 (scale)"]) == 1.0,
          "the start is not trial 0 at scale 1")
    best = json.load(open(os.path.join(out, "best.json")))
    check(best["best_objective"] < 0.8 * best["start_objective"],
          f"best objective {best['best_objective']} not 20 % below the start's {best['start_objective']}")
    check(best["start_config"]["control.lqr.q_pos_per_m2"] == [0.2, 0.2, 0.3], "the start is not the detuned q_pos")
    check(set(best["importances"]) == {"control.lqr.q_pos_per_m2", "control.lqr.q_vel_per_m2_s2",
                                       "control.lqr.r_acc_per_m2_s4"},
          f"importances {best['importances']}")

    # AND best.yaml is an overlay holding the tuned keys with the values validated
    with open(os.path.join(out, "best.yaml")) as f:
        text = f.read()
    q_pos = best["best_config"]["control.lqr.q_pos_per_m2"]
    check("control:\n  lqr:\n    q_pos_per_m2: [" in text, "best.yaml has no control.lqr.q_pos_per_m2")
    check(repr(float(q_pos[0])) in text, f"best.yaml does not hold the best q_pos {q_pos}")
    scenario = os.path.join(out, "validation", "scenarios", "line_10s.best.yaml")
    check(os.path.exists(scenario) and repr(float(q_pos[0])) in open(scenario).read(),
          "the validation did not fly best.yaml's q_pos")

    # AND on ten fresh seeds its tracking error is significantly lower (paired t test)
    comparison = json.load(open(os.path.join(out, "comparison.json")))
    rms = comparison["metrics"]["tracking.position.rms"]
    check(rms["start"]["n"] == 10 and rms["best"]["n"] == 10, f"validation n {rms['start']['n']}, {rms['best']['n']}")
    check(rms["best_lower"], "the best's validation tracking rms is not significantly below the start's")
    check(rms["paired"]["p_value"] < 0.01, f"paired p = {rms['paired']['p_value']}")
    check(rms["best"]["mean"] < 0.85 * rms["start"]["mean"],
          f"validation rms {rms['best']['mean']} not 15 % below the start's {rms['start']['mean']}")
    check(comparison["points"]["best"]["passed"] == 10, "a validation run of the best failed")
    report = open(os.path.join(out, "report.html")).read()
    check(report.count("data:image/png;base64,") >= 3, "report.html lacks its plots")
    check("best - start, paired" in report, "report.html lacks the comparison table")

    # AND the shipped configuration is untouched
    check(digest(default_config) == before, "fsw/config/default.yaml changed")

    print(f"tune_study_test: start {best['start_objective']:.4f} best {best['best_objective']:.4f}; validation "
          f"rms {rms['start']['mean']:.4f} -> {rms['best']['mean']:.4f}, paired p {rms['paired']['p_value']:.3g}; "
          f"wall {wall_s:.1f} s, {best['trials_per_minute']:.1f} trials/min with 2 workers")
    if failures:
        print("tune_study_test: FAIL: " + "; ".join(failures))
        return 1
    print("tune_study_test: PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
