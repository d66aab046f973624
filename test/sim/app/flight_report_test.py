#!/usr/bin/python3
"""Tests tools/flight_report.py on a synthetic run directory.

Checks: report.html is produced, references only files that exist, its tables hold
the numbers of metrics.json, every PNG is a valid non-blank image; a truncated or
missing CSV is named on stderr, marked in the report, and the rest still renders; a
--realtime run's hexfsw logs are read on sim time by its fsw_clock.json.
"""
import importlib.util
import json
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


def make_run(d, seed=3):
    rng = np.random.default_rng(seed)
    t = np.arange(0, 20, 0.005)
    with open(os.path.join(d, "truth.csv"), "w") as f:
        cols = ["t_s", "n_m", "e_m", "d_m", "phi_rad", "theta_rad", "psi_rad", "u_m_s", "v_m_s",
                "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s"] + ["omega_%d" % i for i in range(1, 7)] + \
               ["omega_des_%d" % i for i in range(1, 7)] + ["acc_x_m_s2", "acc_y_m_s2", "acc_z_m_s2"]
        f.write(",".join(cols) + "\n")
        for ti in t:
            row = [ti, 1.5 + 0.1 * np.sin(ti), -0.5, -0.5, 0.01, 0.02, 0.1, 0.1 * np.cos(ti), 0, 0,
                   0, 0, 0] + [139.0] * 12 + [-0.003, 0.0, -9.81]
            f.write(",".join("%.6f" % v for v in row) + "\n")
    te = np.arange(0.01, 20, 0.0205)
    with open(os.path.join(d, "estimate.csv"), "w") as f:
        cols = ["t_s", "n_m", "e_m", "d_m", "u_m_s", "v_m_s", "w_m_s", "phi_rad", "theta_rad",
                "psi_rad", "bx_rad_s", "by_rad_s", "bz_rad_s"] + \
               ["P_" + s for s in ["n", "e", "d", "u", "v", "w", "phi", "theta", "psi", "bx", "by", "bz"]] + \
               ["innov_acc_x", "innov_acc_y", "cam_age_s"]
        f.write(",".join(cols) + "\n")
        for ti in te:
            row = [ti, 1.5 + 0.1 * np.sin(ti) + rng.normal(0, 0.02), -0.5, -0.5, 0.1 * np.cos(ti), 0,
                   0, 0.01, 0.02, 0.1, 0, 0, 0] + [4e-4] * 12 + [0, 0, 0.05]
            f.write(",".join("%.6f" % v for v in row) + "\n")
    with open(os.path.join(d, "control.csv"), "w") as f:
        f.write("t_s,ref_n_m,ref_e_m,ref_d_m,ref_vn_m_s,ref_ve_m_s,ref_vd_m_s,ref_psi_rad,thrust_N,"
                "phi_cmd_rad,theta_cmd_rad,r_cmd_rad_s,nick,roll,yaw,gas,frame,mode\n")
        for i, ti in enumerate(te):
            f.write("%.6f,1.5,-0.5,-0.5,0,0,0,0.1,19.6,0,0,0,0,0,0,139,%d,hover\n" % (ti, i + 1))
    with open(os.path.join(d, "camera.csv"), "w") as f:
        f.write("t_s,seq,stamp_gs_s,t_img_s,delay_s,n_m,e_m,d_m,psi_rad,status\n")
        for i, ti in enumerate(np.arange(0.3, 20, 0.1)):
            f.write("%.4f,%d,%.4f,%.4f,0.29,1.5,-0.5,-0.5,0.1,%s\n" %
                    (ti, i, ti - 0.29, ti - 0.29, "gated" if i % 17 == 0 else "fused"))
    metrics = {"scenario": "synthetic", "pass": True, "failed": [],
               "estimation": {s: {"mean": 0.001 * (k + 1), "std": 0.0123 + k * 0.001, "rms": 0.02,
                                  "samples": 900}
                              for k, s in enumerate(["n", "e", "d", "phi", "theta", "psi", "u", "v", "w"])},
               "tracking": {s: {"mean": 0.05, "std": 0.0321, "rms": 0.06, "samples": 900}
                            for s in ["n", "e", "d", "psi"]},
               "counts": {"camera_fused": 180, "camera_gated": 12},
               "expect": [{"metric": "estimation.n.std", "min": 0, "max": 0.05, "value": 0.0123,
                           "pass": True}],
               "vehicle": {"mass_kg": 2.0, "lambda_1": 0.0001},
               "realtime_factor": 250.0}
    with open(os.path.join(d, "metrics.json"), "w") as f:
        json.dump(metrics, f)
    return metrics


def referenced_files(html_text):
    return re.findall(r"(?:src|href)='([^']+)'", html_text)


def check_png(path):
    with open(path, "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "%s is a PNG" % path)
    img = mpimg.imread(path)
    check(img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100, "%s has size" % path)
    check(float(np.std(img[..., :3])) > 0.01, "%s is not blank" % path)


with tempfile.TemporaryDirectory() as d:
    metrics = make_run(d)
    r = subprocess.run(["/usr/bin/python3", TOOL, d], capture_output=True, text=True)
    check(r.returncode == 0, "report exits 0: " + r.stderr)
    html_path = os.path.join(d, "report.html")
    check(os.path.exists(html_path), "report.html written")
    text = open(html_path).read()
    refs = referenced_files(text)
    check(len(refs) >= 12, "report has at least 12 images (got %d)" % len(refs))
    for ref in refs:
        p = os.path.join(d, ref)
        check(os.path.exists(p), "referenced file exists: " + ref)
        if ref.endswith(".png") and os.path.exists(p):
            check_png(p)
    for s, v in metrics["estimation"].items():
        check("%.4g" % v["std"] in text, "estimation std of %s in table" % s)
        check("%.4g" % v["mean"] in text, "estimation mean of %s in table" % s)
    check("%.4g" % 0.0321 in text, "tracking std in table")
    check("camera_fused" in text and "180" in text, "counts table")

    # A paper run: the "Compared with the report" section with the given figures.
    paper = {"run": "table1_as_flown", "tables": [{
        "name": "table1", "title": "Estimation error", "source": "Section IV, Table I",
        "section": "estimation", "gap": "", "rows": [
            {"state": "n", "label": "n", "unit": "m", "report_mean": 0.0048, "report_std": 0.0371,
             "ours_mean": -0.0097, "ours_std": 0.0186, "std_ratio": 0.5013,
             "verdict": "agrees (within 2x)"},
            {"state": "d", "label": "d", "unit": "m", "report_mean": -0.053, "report_std": 0.12,
             "ours_mean": None, "ours_std": None, "std_ratio": None, "verdict": "not measured"}]}],
        "findings": [{"name": "table1_v_worse_than_u", "source": "Table I", "claim": "v <worse> than u",
                      "unit": "", "report": 1.5627, "ours": 1.31, "holds_when": ">= 1",
                      "verdict": "holds"}]}
    paper_path = os.path.join(d, "paper_comparison.json")
    with open(paper_path, "w") as f:
        json.dump(paper, f)
    r = subprocess.run(["/usr/bin/python3", TOOL, d, "--paper", paper_path], capture_output=True, text=True)
    check(r.returncode == 0, "report of a paper run exits 0: " + r.stderr)
    text = open(html_path).read()
    check("<h2>Compared with the report</h2>" in text, "paper section present")
    check("0.0371" in text and "0.0186" in text and "0.50" in text, "paper row: report, ours, ratio")
    check("not measured" in text, "a row without our figure is marked")
    check("v &lt;worse&gt; than u" in text and "1.563" in text, "finding escaped, with the report's value")
    with open(paper_path, "w") as f:
        f.write("{broken")
    r = subprocess.run(["/usr/bin/python3", TOOL, d, "--paper", paper_path], capture_output=True, text=True)
    check(r.returncode == 2 and "paper_comparison.json" in r.stderr, "unreadable paper JSON is exit 2")
    os.remove(paper_path)
    r = subprocess.run(["/usr/bin/python3", TOOL, d], capture_output=True, text=True)
    check("Compared with the report" not in open(html_path).read(), "no paper section without --paper")

    # A truncated estimate.csv and a missing camera.csv: named, marked, rest renders.
    with open(os.path.join(d, "estimate.csv"), "a") as f:
        f.write("19.99,1.5,")
    os.remove(os.path.join(d, "camera.csv"))
    r = subprocess.run(["/usr/bin/python3", TOOL, d], capture_output=True, text=True)
    check(r.returncode == 0, "report with damaged inputs exits 0")
    check("estimate.csv" in r.stderr and "truncated" in r.stderr, "truncated file named: " + r.stderr)
    check("camera.csv" in r.stderr and "missing" in r.stderr, "missing file named: " + r.stderr)
    text = open(html_path).read()
    check("camera.csv: missing" in text, "missing file marked in report")
    check("state_n.png" in text, "state plots still rendered")

    # Comparison of two runs.
    d2 = os.path.join(d, "b")
    os.makedirs(d2)
    make_run(d2, seed=4)
    r = subprocess.run(["/usr/bin/python3", TOOL, "--compare", d, d2, "--out",
                        os.path.join(d2, "cmp.html")], capture_output=True, text=True)
    check(r.returncode == 0, "compare exits 0: " + r.stderr)
    check(os.path.exists(os.path.join(d2, "cmp.html")), "comparison written")

    # A --realtime run: hexfsw's logs on its monotonic clock, placed on sim time by
    # fsw_clock.json. The tool reads them as the same run on sim time.
    spec = importlib.util.spec_from_file_location("flight_report", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    d3 = os.path.join(d, "realtime")
    os.makedirs(d3)
    make_run(d3)
    at_zero_s = 19630.4567
    for name, columns in (("estimate.csv", ("t_s",)), ("control.csv", ("t_s",)),
                          ("camera.csv", ("t_s", "t_img_s"))):
        path = os.path.join(d3, name)
        with open(path) as f:
            lines = f.read().splitlines()
        header = lines[0].split(",")
        shifted = [lines[0]]
        for line in lines[1:]:
            cells = line.split(",")
            for column in columns:
                i = header.index(column)
                cells[i] = "%.6f" % (float(cells[i]) + at_zero_s)
            shifted.append(",".join(cells))
        with open(path, "w") as f:
            f.write("\n".join(shifted) + "\n")
    with open(os.path.join(d3, "fsw_clock.json"), "w") as f:
        json.dump({"fsw_clock": "monotonic", "fsw_time_at_sim_zero_s": at_zero_s}, f)
    d4 = os.path.join(d, "sim_clock")
    os.makedirs(d4)
    make_run(d4)
    sim_clock, monotonic = tool.Run(d4), tool.Run(d3)
    for table in ("estimate", "control", "camera"):
        a, b = getattr(sim_clock, table), getattr(monotonic, table)
        check(np.allclose(a["t_s"], b["t_s"], atol=2e-6, rtol=0), "%s t_s on sim time" % table)
    check(np.allclose(sim_clock.camera["t_img_s"], monotonic.camera["t_img_s"], atol=2e-6, rtol=0),
          "camera t_img_s on sim time")
    check(monotonic.problems() == [], "no problem with fsw_clock.json: %s" % monotonic.problems())
    r = subprocess.run(["/usr/bin/python3", TOOL, d3], capture_output=True, text=True)
    check(r.returncode == 0 and r.stderr == "", "report of a realtime run: " + r.stderr)
    with open(os.path.join(d3, "fsw_clock.json"), "w") as f:
        f.write("{not json")
    damaged = tool.Run(d3)
    check(any(p.startswith("fsw_clock.json: unreadable") for p in damaged.problems()),
          "unreadable fsw_clock.json named: %s" % damaged.problems())
    check(np.allclose(damaged.estimate["t_s"][0], sim_clock.estimate["t_s"][0] + at_zero_s),
          "times left as logged when fsw_clock.json is unreadable")

    r = subprocess.run(["/usr/bin/python3", TOOL, "/nonexistent/run"], capture_output=True, text=True)
    check(r.returncode == 2 and "/nonexistent/run" in r.stderr, "missing run dir is exit 2")

print("%d passed, %d failed" % (0 if failures else 1, len(failures)))
sys.exit(1 if failures else 0)
