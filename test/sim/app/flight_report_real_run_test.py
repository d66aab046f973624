#!/usr/bin/python3
"""`hexsim run --report` on a short real flight: report.html is produced, references
only files that exist, every PNG is valid and non-blank, and its tables hold the
numbers of the run's metrics.json.

Usage: flight_report_real_run_test.py HEXSIM SCENARIO
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import matplotlib.image as mpimg
import numpy as np

hexsim, scenario = sys.argv[1], sys.argv[2]
failures = []


def check(condition, text):
    if not condition:
        failures.append(text)
        print("FAIL:", text)


with tempfile.TemporaryDirectory() as d:
    run = os.path.join(d, "run")
    r = subprocess.run([hexsim, "run", scenario, "--out", run, "--quiet", "--report",
                        "--set", "duration_s=8", "--set", "expect={}"],
                       capture_output=True, text=True)
    check(r.returncode == 0, "hexsim run --report exits 0: " + r.stdout + r.stderr)
    html_path = os.path.join(run, "report.html")
    check(os.path.exists(html_path), "report.html written")
    if os.path.exists(html_path):
        text = open(html_path).read()
        metrics = json.load(open(os.path.join(run, "metrics.json")))
        refs = re.findall(r"(?:src|href)='([^']+)'", text)
        check(len(refs) >= 12, "at least 12 plots (got %d)" % len(refs))
        for ref in refs:
            path = os.path.join(run, ref)
            check(os.path.exists(path), "referenced file exists: " + ref)
            if ref.endswith(".png") and os.path.exists(path):
                img = mpimg.imread(path)
                check(float(np.std(img[..., :3])) > 0.01, ref + " is not blank")
        for state, stats in metrics["estimation"].items():
            for stat in ("mean", "std"):
                if stats.get(stat) is not None:
                    check("%.4g" % stats[stat] in text, "estimation %s %s in table" % (state, stat))

print("%d passed, %d failed" % (0 if failures else 1, len(failures)))
sys.exit(1 if failures else 0)
