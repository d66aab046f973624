#!/usr/bin/python3
"""Flight review for a hexsim run directory: report.html plus PNG plots.

Usage:
  flight_report.py RUN_DIR [--out FILE]
  flight_report.py --compare RUN_A RUN_B [--out FILE]

The plots follow the 2011 report's Figures 22-34 (estimate against truth with the
error and its +-2 sigma band from the EKF covariance) and Fig. 2 (accelerometers
against the rotor-drag model); the tables follow its Tables I-III. Everything is
read from the run directory (columns in docs/run_outputs.md). A missing or
truncated file is named in a message on stderr and marked in the report; the rest
still renders. Exit code 0 when the report was written, 2 on bad arguments.
"""

import argparse
import csv
import html
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# (metric name, estimate column, truth column, covariance column, unit, is angle)
STATES = [
    ("n", "n_m", "n_m", "P_n", "m", False),
    ("e", "e_m", "e_m", "P_e", "m", False),
    ("d", "d_m", "d_m", "P_d", "m", False),
    ("phi", "phi_rad", "phi_rad", "P_phi", "rad", True),
    ("theta", "theta_rad", "theta_rad", "P_theta", "rad", True),
    ("psi", "psi_rad", "psi_rad", "P_psi", "rad", True),
    ("u", "u_m_s", "u_m_s", "P_u", "m/s", False),
    ("v", "v_m_s", "v_m_s", "P_v", "m/s", False),
    ("w", "w_m_s", "w_m_s", "P_w", "m/s", False),
]
TRACKED = [("n", "ref_n_m", "n_m"), ("e", "ref_e_m", "e_m"), ("d", "ref_d_m", "d_m"),
           ("psi", "ref_psi_rad", "psi_rad")]


class Table:
    """A CSV file read column-wise; numeric columns as numpy arrays."""

    def __init__(self, path):
        self.path = path
        self.columns = {}
        self.text = {}
        self.problem = None
        self.rows = 0
        if not os.path.exists(path):
            self.problem = "missing"
            return
        with open(path, newline="") as f:
            content = f.read()
        if not content.strip():
            self.problem = "empty"
            return
        if not content.endswith("\n"):
            content = content[: content.rfind("\n") + 1] if "\n" in content else ""
            self.problem = "truncated (last line dropped)"
        lines = list(csv.reader(content.splitlines()))
        if not lines:
            self.problem = "empty"
            return
        header = lines[0]
        rows = [r for r in lines[1:] if len(r) == len(header)]
        if len(rows) != len(lines) - 1:
            self.problem = "%d malformed rows skipped" % (len(lines) - 1 - len(rows))
        self.rows = len(rows)
        for i, name in enumerate(header):
            cells = [r[i] for r in rows]
            self.text[name] = cells
            try:
                self.columns[name] = np.array([float(c) for c in cells])
            except ValueError:
                pass

    @property
    def usable(self):
        return self.rows > 0 and "t_s" in self.columns

    def has(self, *names):
        return all(n in self.columns for n in names)

    def __getitem__(self, name):
        return self.columns[name]


def wrap_pi(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def interp_truth(truth, column, t, angle):
    tt, y = truth["t_s"], truth[column]
    if angle:
        unwrapped = np.unwrap(y)
        return wrap_pi(np.interp(t, tt, unwrapped))
    return np.interp(t, tt, y)


class Run:
    """Everything read from one run directory."""

    def __init__(self, run_dir):
        self.dir = run_dir
        self.name = os.path.basename(os.path.normpath(run_dir))
        self.truth = Table(os.path.join(run_dir, "truth.csv"))
        self.estimate = Table(os.path.join(run_dir, "estimate.csv"))
        self.control = Table(os.path.join(run_dir, "control.csv"))
        self.camera = Table(os.path.join(run_dir, "camera.csv"))
        self.clock_problem = None
        self.put_fsw_logs_on_sim_time()
        self.metrics = {}
        self.metrics_problem = None
        path = os.path.join(run_dir, "metrics.json")
        try:
            with open(path) as f:
                self.metrics = json.load(f)
        except FileNotFoundError:
            self.metrics_problem = "missing"
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            self.metrics_problem = "unreadable (%s)" % e
        self.video = os.path.join(run_dir, "video.mp4") if os.path.exists(
            os.path.join(run_dir, "video.mp4")) else None

    def put_fsw_logs_on_sim_time(self):
        """Shifts hexfsw's log times onto truth.csv's sim time by fsw_clock.json (written
        by --realtime runs, where hexfsw stamps with CLOCK_MONOTONIC); none: already on it."""
        path = os.path.join(self.dir, "fsw_clock.json")
        if not os.path.exists(path):
            return
        try:
            with open(path) as f:
                at_zero_s = float(json.load(f)["fsw_time_at_sim_zero_s"])
        except (ValueError, KeyError, TypeError, UnicodeDecodeError) as e:
            self.clock_problem = "unreadable (%s); hexfsw's times left as logged" % e
            return
        for table, names in ((self.estimate, ("t_s",)), (self.control, ("t_s",)),
                             (self.camera, ("t_s", "t_img_s"))):
            for name in names:
                if name in table.columns:
                    table.columns[name] = table.columns[name] - at_zero_s

    def problems(self):
        out = []
        for table in (self.truth, self.estimate, self.control, self.camera):
            if table.problem:
                out.append("%s: %s" % (os.path.basename(table.path), table.problem))
        if self.clock_problem:
            out.append("fsw_clock.json: %s" % self.clock_problem)
        if self.metrics_problem:
            out.append("metrics.json: %s" % self.metrics_problem)
        return out


def save(fig, out_dir, name, images):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    images.append(name)
    return name


def plot_states(run, out_dir, prefix):
    """Estimate vs truth and error with +-2 sigma, one PNG per state (Figs. 22-30)."""
    images = []
    if not (run.truth.usable and run.estimate.usable):
        return images
    t = run.estimate["t_s"]
    for name, est_col, tru_col, cov_col, unit, angle in STATES:
        if not (run.estimate.has(est_col) and run.truth.has(tru_col)):
            continue
        est = run.estimate[est_col]
        tru = interp_truth(run.truth, tru_col, t, angle)
        err = wrap_pi(est - tru) if angle else est - tru
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
        ax1.plot(run.truth["t_s"], run.truth[tru_col], "k-", lw=1, label="truth")
        ax1.plot(t, est, "b-", lw=0.8, label="estimate")
        ax1.set_ylabel("%s [%s]" % (name, unit))
        ax1.legend(loc="upper right", fontsize=8)
        ax2.plot(t, err, "r-", lw=0.8, label="error")
        if run.estimate.has(cov_col):
            sigma2 = 2.0 * np.sqrt(np.maximum(run.estimate[cov_col], 0.0))
            ax2.fill_between(t, -sigma2, sigma2, color="0.8", label="+-2 sigma")
        ax2.set_ylabel("error [%s]" % unit)
        ax2.set_xlabel("t [s]")
        ax2.legend(loc="upper right", fontsize=8)
        ax1.set_title("%s: mean %.4g, std %.4g" % (name, np.mean(err), np.std(err)))
        save(fig, out_dir, "%sstate_%s.png" % (prefix, name), images)
    return images


def plot_path(run, out_dir, prefix):
    images = []
    if not run.truth.usable:
        return images
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.5))
    ax1.plot(run.truth["e_m"], run.truth["n_m"], "k-", lw=1, label="truth")
    if run.control.usable and run.control.has("ref_n_m", "ref_e_m"):
        ax1.plot(run.control["ref_e_m"], run.control["ref_n_m"], "g--", lw=1, label="reference")
    if run.estimate.usable:
        ax1.plot(run.estimate["e_m"], run.estimate["n_m"], "b:", lw=0.8, label="estimate")
    ax1.set_xlabel("east [m]")
    ax1.set_ylabel("north [m]")
    ax1.set_title("top-down path")
    ax1.axis("equal")
    ax1.legend(fontsize=8)
    ax2.plot(run.truth["t_s"], -run.truth["d_m"], "k-", lw=1, label="truth height")
    if run.control.usable and run.control.has("ref_d_m"):
        ax2.plot(run.control["t_s"], -run.control["ref_d_m"], "g--", lw=1, label="reference")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("height -d [m]")
    ax2.legend(fontsize=8)
    save(fig, out_dir, prefix + "path.png", images)
    return images


def plot_tracking(run, out_dir, prefix):
    images = []
    if not (run.truth.usable and run.control.usable):
        return images
    t = run.control["t_s"]
    fig, axes = plt.subplots(4, 1, figsize=(8, 7), sharex=True)
    for ax, (name, ref_col, tru_col) in zip(axes, TRACKED):
        if not run.control.has(ref_col):
            continue
        angle = name == "psi"
        err = interp_truth(run.truth, tru_col, t, angle) - run.control[ref_col]
        if angle:
            err = wrap_pi(err)
        ax.plot(t, err, lw=0.8)
        ax.set_ylabel("%s error" % name)
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title("tracking error (truth - reference)")
    save(fig, out_dir, prefix + "tracking.png", images)
    return images


def plot_motors(run, out_dir, prefix):
    images = []
    if not (run.truth.usable and run.truth.has("omega_1")):
        return images
    fig, ax = plt.subplots(figsize=(8, 4))
    for i in range(1, 7):
        line, = ax.plot(run.truth["t_s"], run.truth["omega_%d" % i], lw=0.8, label="motor %d" % i)
        if run.truth.has("omega_des_%d" % i):
            ax.plot(run.truth["t_s"], run.truth["omega_des_%d" % i], ":", lw=0.6,
                    color=line.get_color())
    ax.set_xlabel("t [s]")
    ax.set_ylabel("motor speed (solid) / setpoint (dotted) [units]")
    ax.legend(fontsize=7, ncol=3)
    save(fig, out_dir, prefix + "motors.png", images)
    return images


def plot_rotor_drag(run, out_dir, prefix):
    """Accelerometer x/y against the rotor-drag model -lambda_1 sum(omega) u / m (Fig. 2)."""
    images = []
    vehicle = run.metrics.get("vehicle", {})
    if not (run.truth.usable and run.truth.has("acc_x_m_s2", "acc_y_m_s2", "omega_1")
            and "lambda_1" in vehicle and "mass_kg" in vehicle):
        return images
    sum_omega = sum(run.truth["omega_%d" % i] for i in range(1, 7))
    k = vehicle["lambda_1"] / vehicle["mass_kg"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    t = run.truth["t_s"]
    ax1.plot(t, run.truth["acc_x_m_s2"], "k-", lw=0.6, label="acc x")
    ax1.plot(t, -k * sum_omega * run.truth["u_m_s"], "r-", lw=1, label="rotor-drag model")
    ax1.set_ylabel("acc x [m/s^2]")
    ax1.legend(fontsize=8)
    ax2.plot(t, run.truth["acc_y_m_s2"], "k-", lw=0.6, label="acc y")
    ax2.plot(t, -k * sum_omega * run.truth["v_m_s"], "r-", lw=1, label="rotor-drag model")
    ax2.set_ylabel("acc y [m/s^2]")
    ax2.set_xlabel("t [s]")
    ax2.legend(fontsize=8)
    save(fig, out_dir, prefix + "rotor_drag.png", images)
    return images


def plot_camera(run, out_dir, prefix):
    images = []
    if not (run.camera.usable and run.camera.has("delay_s")):
        return images
    fig, ax = plt.subplots(figsize=(8, 3.5))
    status = run.camera.text.get("status", ["fused"] * run.camera.rows)
    t = run.camera["t_s"]
    delay = run.camera["delay_s"]
    for label, color in (("fused", "g"), ("gated", "r"), ("stale", "m"), ("duplicate", "c")):
        mask = np.array([s == label for s in status])
        if mask.any():
            ax.plot(t[mask], delay[mask], "o", ms=3, color=color,
                    label="%s (%d)" % (label, mask.sum()))
    ax.set_xlabel("arrival t [s]")
    ax.set_ylabel("delay [s]")
    ax.set_title("camera updates: arrivals, delays, fused vs rejected")
    ax.legend(fontsize=8)
    save(fig, out_dir, prefix + "camera.png", images)
    return images


def all_plots(run, out_dir, prefix=""):
    images = []
    for plot in (plot_states, plot_path, plot_tracking, plot_motors, plot_rotor_drag,
                 plot_camera):
        images += plot(run, out_dir, prefix)
    return images


def fmt(x):
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        return "%.4g" % x
    return html.escape(str(x))


def bounds_for(run, metric):
    for b in run.metrics.get("expect", []):
        if b.get("metric") == metric:
            return b
    return None


def golden_for(run, metric):
    node = run.metrics.get("golden", {})
    for part in metric.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node if isinstance(node, (int, float)) else None


def stats_table(run, section, names, title):
    stats = run.metrics.get(section, {})
    rows = ["<h2>%s</h2>" % title,
            "<table><tr><th>state</th><th>mean</th><th>std</th><th>rms</th>"
            "<th>expect</th><th>golden</th><th>pass</th></tr>"]
    for name in names:
        s = stats.get(name)
        if s is None:
            rows.append("<tr><td>%s</td><td colspan=6 class=missing>not in metrics.json</td>"
                        "</tr>" % name)
            continue
        expects, goldens, ok = [], [], True
        for stat in ("mean", "std", "rms"):
            metric = "%s.%s.%s" % (section, name, stat)
            b = bounds_for(run, metric)
            if b:
                expects.append("%s in [%s, %s]" % (stat, fmt(b.get("min")), fmt(b.get("max"))))
                ok = ok and b.get("pass", True)
            g = golden_for(run, metric)
            if g is not None:
                goldens.append("%s %s" % (stat, fmt(g)))
        rows.append("<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>"
                    "<td class=%s>%s</td></tr>" % (
                        name, fmt(s.get("mean")), fmt(s.get("std")), fmt(s.get("rms")),
                        "; ".join(expects) or "-", "; ".join(goldens) or "-",
                        "pass" if ok else "fail", "pass" if ok else "FAIL"))
    rows.append("</table>")
    return "\n".join(rows)


STYLE = """<style>
body{font-family:sans-serif;margin:2em;max-width:1100px}
table{border-collapse:collapse;margin:1em 0}
td,th{border:1px solid #999;padding:3px 8px;text-align:right}
th{background:#eee}.pass{color:#070}.fail{color:#b00;font-weight:bold}
.missing{color:#b00}.worse{background:#fdd}.better{background:#dfd}
img{max-width:100%;display:block;margin:0.5em 0}
</style>"""


def paper_section(paper):
    """The "Compared with the report" section: this run's figures beside the report's
    tables and findings (the JSON `hexsim report` writes for a paper scenario's run)."""
    parts = ["<h2>Compared with the report</h2>",
             "<p>This run is the paper run <b>%s</b> (one seed; docs/paper_results.md has "
             "several). Ratio: this run's std over the report's; a row agrees within a "
             "factor of 2.</p>" % html.escape(str(paper.get("run", "")))]
    for table in paper.get("tables", []):
        parts.append("<h3>%s: %s</h3>" % (html.escape(str(table.get("source", ""))),
                                          html.escape(str(table.get("title", "")))))
        parts.append("<table><tr><th>state</th><th>report mean</th><th>report std</th>"
                     "<th>ours mean</th><th>ours std</th><th>ratio (std)</th><th>verdict</th></tr>")
        for row in table.get("rows", []):
            ratio = row.get("std_ratio")
            cls = "pass" if isinstance(ratio, (int, float)) and 0.5 <= ratio <= 2.0 else "fail"
            parts.append("<tr><td>%s [%s]</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>"
                         "<td>%s</td><td class=%s>%s</td></tr>" % (
                             html.escape(str(row.get("label"))), html.escape(str(row.get("unit"))),
                             fmt(row.get("report_mean")), fmt(row.get("report_std")),
                             fmt(row.get("ours_mean")), fmt(row.get("ours_std")),
                             "-" if ratio is None else "%.2f" % ratio, cls,
                             html.escape(str(row.get("verdict")))))
        parts.append("</table>")
    findings = paper.get("findings", [])
    if findings:
        parts.append("<h3>Findings</h3><table><tr><th>finding</th><th>report</th><th>ours</th>"
                     "<th>holds when</th><th>verdict</th></tr>")
        for f in findings:
            verdict = str(f.get("verdict"))
            parts.append("<tr><td style='text-align:left'><b>%s</b> (%s): %s</td><td>%s</td>"
                         "<td>%s</td><td>%s</td><td class=%s>%s</td></tr>" % (
                             html.escape(str(f.get("name"))), html.escape(str(f.get("source"))),
                             html.escape(str(f.get("claim"))), fmt(f.get("report")),
                             fmt(f.get("ours")), html.escape(str(f.get("holds_when"))),
                             "pass" if verdict == "holds" else "fail", html.escape(verdict)))
        parts.append("</table>")
    return "\n".join(parts)


def run_report(run, out_path, paper=None):
    out_dir = os.path.dirname(os.path.abspath(out_path))
    images = all_plots(run, out_dir)
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>hexsim flight report: "
             "%s</title>%s</head><body>" % (html.escape(run.name), STYLE)]
    parts.append("<h1>Flight report: %s</h1>" % html.escape(run.metrics.get("scenario", run.name)))
    passed = run.metrics.get("pass")
    if passed is not None:
        parts.append("<p>Result: <span class=%s>%s</span></p>" % (
            "pass" if passed else "fail", "PASS" if passed else "FAIL"))
    for failure in run.metrics.get("failed", []):
        parts.append("<p class=fail>failed: %s</p>" % html.escape(failure))
    for problem in run.problems():
        parts.append("<p class=missing>%s</p>" % html.escape(problem))
    parts.append(stats_table(run, "estimation", [s[0] for s in STATES],
                             "Estimation error (estimate - truth), as Tables I and III"))
    parts.append(stats_table(run, "tracking", [t[0] for t in TRACKED],
                             "Tracking error (truth - reference), as Table II"))
    if paper:
        parts.append(paper_section(paper))
    counts = run.metrics.get("counts", {})
    if counts:
        parts.append("<h2>Counts</h2><table>")
        for key in sorted(counts):
            parts.append("<tr><th>%s</th><td>%s</td></tr>" % (html.escape(key), fmt(counts[key])))
        parts.append("</table>")
    if "realtime_factor" in run.metrics:
        parts.append("<p>Real-time factor: %s</p>" % fmt(run.metrics["realtime_factor"]))
    if run.video:
        rel = os.path.relpath(run.video, out_dir)
        parts.append("<h2>Video</h2><video controls width=640 src='%s'></video>" %
                     html.escape(rel))
    parts.append("<h2>Plots</h2>")
    for image in images:
        parts.append("<img src='%s' alt='%s'>" % (html.escape(image), html.escape(image)))
    if not images:
        parts.append("<p class=missing>no plots: truth.csv or estimate.csv unusable</p>")
    parts.append("</body></html>")
    with open(out_path, "w") as f:
        f.write("\n".join(parts))
    return images


def compare_report(run_a, run_b, out_path):
    out_dir = os.path.dirname(os.path.abspath(out_path))
    images = all_plots(run_a, out_dir, "a_") + all_plots(run_b, out_dir, "b_")
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>hexsim comparison"
             "</title>%s</head><body>" % STYLE]
    parts.append("<h1>Comparison: A = %s, B = %s</h1>" % (html.escape(run_a.dir),
                                                          html.escape(run_b.dir)))
    for run, tag in ((run_a, "A"), (run_b, "B")):
        for problem in run.problems():
            parts.append("<p class=missing>%s: %s</p>" % (tag, html.escape(problem)))
    for section, names, title in (
            ("estimation", [s[0] for s in STATES], "Estimation error"),
            ("tracking", [t[0] for t in TRACKED], "Tracking error")):
        parts.append("<h2>%s (B - A; red: B worse, green: B better)</h2>" % title)
        parts.append("<table><tr><th>state</th><th>A mean</th><th>B mean</th><th>A std</th>"
                     "<th>B std</th><th>std change</th></tr>")
        for name in names:
            a = run_a.metrics.get(section, {}).get(name, {})
            b = run_b.metrics.get(section, {}).get(name, {})
            sa, sb = a.get("std"), b.get("std")
            cls, change = "", "-"
            if isinstance(sa, (int, float)) and isinstance(sb, (int, float)):
                change = "%+.1f%%" % (100.0 * (sb - sa) / sa) if sa else fmt(sb - sa)
                if sb > sa * 1.1:
                    cls = "worse"
                elif sb < sa * 0.9:
                    cls = "better"
            parts.append("<tr class='%s'><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>"
                         "<td>%s</td></tr>" % (cls, name, fmt(a.get("mean")), fmt(b.get("mean")),
                                               fmt(sa), fmt(sb), change))
        parts.append("</table>")
    parts.append("<h2>Plots (A left, B right)</h2><table>")
    a_images = [i for i in images if i.startswith("a_")]
    for a_image in a_images:
        b_image = "b_" + a_image[2:]
        parts.append("<tr><td><img src='%s'></td><td>%s</td></tr>" % (
            html.escape(a_image),
            "<img src='%s'>" % html.escape(b_image) if b_image in images else "missing in B"))
    parts.append("</table></body></html>")
    with open(out_path, "w") as f:
        f.write("\n".join(parts))
    return images


def main(argv):
    parser = argparse.ArgumentParser(description="hexsim flight review")
    parser.add_argument("run_dir", nargs="?", help="run directory")
    parser.add_argument("--compare", nargs=2, metavar=("RUN_A", "RUN_B"))
    parser.add_argument("--out", help="output HTML file (default RUN_DIR/report.html)")
    parser.add_argument("--paper", help="JSON of this run beside the report's tables "
                        "(written by hexsim report for a paper scenario's run)")
    args = parser.parse_args(argv)
    if args.compare:
        for d in args.compare:
            if not os.path.isdir(d):
                print("report: run directory '%s' does not exist" % d, file=sys.stderr)
                return 2
        out = args.out or os.path.join(args.compare[1], "compare.html")
        run_a, run_b = Run(args.compare[0]), Run(args.compare[1])
        for run in (run_a, run_b):
            for problem in run.problems():
                print("report: %s: %s" % (run.dir, problem), file=sys.stderr)
        compare_report(run_a, run_b, out)
    else:
        if not args.run_dir or not os.path.isdir(args.run_dir):
            print("report: run directory '%s' does not exist" % args.run_dir, file=sys.stderr)
            return 2
        out = args.out or os.path.join(args.run_dir, "report.html")
        run = Run(args.run_dir)
        for problem in run.problems():
            print("report: %s: %s" % (os.path.join(run.dir, problem.split(":")[0]), problem),
                  file=sys.stderr)
        paper = None
        if args.paper:
            try:
                with open(args.paper) as f:
                    paper = json.load(f)
            except (OSError, ValueError) as e:
                print("report: %s: %s" % (args.paper, e), file=sys.stderr)
                return 2
        run_report(run, out, paper)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
