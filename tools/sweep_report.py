#!/usr/bin/python3
"""Summary page of a hexsim Monte Carlo sweep: one self-contained summary.html.

Usage:
  sweep_report.py SWEEP_DIR [--out FILE]

Reads SWEEP_DIR/summary.json and SWEEP_DIR/runs.csv (written by `hexsim sweep`, see
docs/sweeps.md) and writes SWEEP_DIR/summary.html (or FILE): the sweep's verdict, a
table per group (scenario x grid point) with its success rate, Wilson interval and
metric statistics, the worst runs with the command that repeats each, and plots (a
histogram per metric, each metric against each dispersed parameter, the success rate
per group). The plots are PNGs embedded as data URIs, so the page can be copied
anywhere on its own. Runs without a metric value (those that never flew) are counted
and marked; text-valued dispersions are plotted by category; constant ones are left
out. Exit code 0 when the page was written, 2 on bad arguments or a missing or
malformed summary.json or runs.csv (named in the message on stderr).
"""

import argparse
import base64
import csv
import html
import io
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

FIXED_COLUMNS = ("run", "scenario", "point", "seed")
DISPERSED_PREFIX = "dispersed."
GROUP_REQUIRED = ("scenario", "point", "runs", "passed", "success_rate", "success_rate_wilson_95",
                  "pass", "metrics", "worst")
SUMMARY_REQUIRED = ("sweep", "runs", "passed", "success_rate", "success_rate_wilson_95",
                    "acceptance", "pass", "metrics", "worst_by", "groups")
STATS = ("n", "mean", "std", "p5", "p50", "p95", "p99", "max")
# Scatter panels per metric figure (dispersed columns beyond are listed, not plotted),
# panels per figure row, categories of a text-valued dispersion plotted at most, and
# the run count above which scatter dots are drawn small.
MAX_SCATTER_PANELS = 48
SCATTER_COLUMNS = 6
MAX_CATEGORIES = 20
MANY_RUNS = 300
FAILED_COLOUR = "#d62728"
DPI = 80


class InputProblem(Exception):
    """A missing or malformed input file; the message names it."""


def read_summary(path):
    """summary.json as a dict, checked for the keys the page uses."""
    try:
        with open(path) as f:
            summary = json.load(f)
    except FileNotFoundError:
        raise InputProblem("%s: missing" % path)
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputProblem("%s: not valid JSON (%s)" % (path, e))
    if not isinstance(summary, dict):
        raise InputProblem("%s: not a JSON object" % path)
    missing = [k for k in SUMMARY_REQUIRED if k not in summary]
    if missing:
        raise InputProblem("%s: no %s" % (path, ", ".join("'%s'" % k for k in missing)))
    if not isinstance(summary["groups"], list) or not isinstance(summary["metrics"], list):
        raise InputProblem("%s: 'groups' and 'metrics' must be lists" % path)
    if not isinstance(summary["acceptance"], dict):
        raise InputProblem("%s: 'acceptance' must be an object" % path)
    check_interval(path, "", summary)
    for i, group in enumerate(summary["groups"]):
        if not isinstance(group, dict):
            raise InputProblem("%s: groups[%d] is not an object" % (path, i))
        missing = [k for k in GROUP_REQUIRED if k not in group]
        if missing:
            raise InputProblem("%s: groups[%d] has no %s" % (
                path, i, ", ".join("'%s'" % k for k in missing)))
        if not isinstance(group["metrics"], dict) or not isinstance(group["worst"], list) or \
                not all(isinstance(w, dict) for w in group["worst"]):
            raise InputProblem("%s: groups[%d]: 'metrics' must be an object, 'worst' a list of "
                               "objects" % (path, i))
        check_interval(path, "groups[%d]: " % i, group)
    return summary


def check_interval(path, where, node):
    interval = node["success_rate_wilson_95"]
    if not isinstance(interval, list) or len(interval) != 2:
        raise InputProblem("%s: %s'success_rate_wilson_95' must be [lo, hi]" % (path, where))


def number(text):
    """A CSV cell as a float: NaN for an empty cell or 'nan'; None for text."""
    if text == "" or text.lower() == "nan":
        return math.nan
    try:
        return float(text)
    except ValueError:
        return None


class Runs:
    """runs.csv read column-wise: numeric columns as float arrays (NaN where empty),
    text-valued ones as lists of strings."""

    def __init__(self, path, metric_names):
        self.problems = []
        try:
            with open(path, newline="") as f:
                lines = list(csv.reader(f))
        except FileNotFoundError:
            raise InputProblem("%s: missing" % path)
        except (UnicodeDecodeError, csv.Error) as e:
            raise InputProblem("%s: unreadable (%s)" % (path, e))
        if not lines:
            raise InputProblem("%s: empty" % path)
        header = lines[0]
        missing = [c for c in FIXED_COLUMNS + ("pass",) if c not in header]
        if missing:
            raise InputProblem("%s: no column %s" % (path, ", ".join("'%s'" % c for c in missing)))
        rows = [r for r in lines[1:] if len(r) == len(header)]
        if len(rows) != len(lines) - 1:
            self.problems.append("%s: %d malformed rows skipped" % (path, len(lines) - 1 - len(rows)))
        self.count = len(rows)
        self.text = {name: [r[i] for r in rows] for i, name in enumerate(header)}
        self.numeric = {}
        for name, cells in self.text.items():
            values = [number(c) for c in cells]
            if all(v is not None for v in values):
                self.numeric[name] = np.array(values, dtype=float)
        self.group_keys = list(zip(self.text["scenario"], self.text["point"]))
        self.passed = np.array([c == "1" for c in self.text["pass"]], dtype=bool)
        self.metrics = [m for m in metric_names if m in self.numeric]
        for m in metric_names:
            if m not in header:
                self.problems.append("%s: no column '%s' (a metric of summary.json)" % (path, m))
            elif m not in self.numeric:
                self.problems.append("%s: column '%s' is not numeric" % (path, m))
        self.dispersed = [c for c in header if c.startswith(DISPERSED_PREFIX)]


def wilson_text(group):
    interval = group["success_rate_wilson_95"]
    return "%s [%s, %s]" % (percent(group.get("success_rate")), percent(interval[0]),
                            percent(interval[1]))


def percent(x):
    if not isinstance(x, (int, float)) or isinstance(x, bool) or not math.isfinite(x):
        return "-"
    return "%.1f %%" % (100.0 * x)


def fmt(x):
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        return "%.4g" % x if math.isfinite(x) else "-"
    return html.escape(str(x))


def verdict(ok):
    return "<span class=%s>%s</span>" % ("pass" if ok else "fail", "PASS" if ok else "FAIL")


def group_label(group):
    return "%s / %s" % (group["scenario"], group["point"])


def embed(fig):
    """The figure as an <img> with a base64 PNG data URI; closes the figure."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    plt.close(fig)
    data = base64.b64encode(buffer.getvalue()).decode("ascii")
    return "<img src='data:image/png;base64,%s'>" % data


def group_colours(groups):
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    return {(g["scenario"], g["point"]): cycle[i % len(cycle)] for i, g in enumerate(groups)}


def histogram_range(finite):
    """The range a histogram spans: all values, unless a tail lies more than four times
    the 1st-99th percentile span beyond it; then that tail is cut at the percentile."""
    lo, hi = float(finite.min()), float(finite.max())
    p1, p99 = np.percentile(finite, [1, 99])
    core = p99 - p1
    if core > 0:
        if p1 - lo > 4 * core:
            lo = float(p1)
        if hi - p99 > 4 * core:
            hi = float(p99)
    return lo, hi


def plot_histogram(runs, groups, colours, metric):
    """Histogram of one metric, stacked per group, the failed runs hatched, far tails
    gathered into the outer bins; None when no run has a value."""
    values = runs.numeric[metric]
    finite = np.isfinite(values)
    if not finite.any():
        return None
    lo, hi = histogram_range(values[finite])
    below, above = int((values[finite] < lo).sum()), int((values[finite] > hi).sum())
    shown = np.clip(values, lo, hi)
    edges = np.histogram_bin_edges(shown[finite], bins=int(min(40, max(5, math.sqrt(finite.sum())))))
    data, colour, hatch, labels = [], [], [], []
    several = len(groups) > 1
    for g in groups:
        key = (g["scenario"], g["point"])
        in_group = np.array([k == key for k in runs.group_keys], dtype=bool) & finite
        for failed in (False, True):
            chosen = in_group & (~runs.passed if failed else runs.passed)
            data.append(shown[chosen])
            colour.append(colours[key])
            hatch.append("////" if failed else "")
            labels.append(("%s, " % group_label(g) if several else "") + ("failed" if failed else "passed"))
    fig, ax = plt.subplots(figsize=(5.5, 3.2))
    _, _, containers = ax.hist(data, bins=edges, stacked=True, color=colour, edgecolor="white",
                               linewidth=0.5)
    handles = []
    for container, h, c, label, d in zip(containers, hatch, colour, labels, data):
        for patch in container:
            patch.set_hatch(h)
            if h:
                patch.set_edgecolor(FAILED_COLOUR)
        if len(d):
            handles.append(Patch(facecolor=c, hatch=h, edgecolor=FAILED_COLOUR if h else "white",
                                 label="%s (%d)" % (label, len(d))))
    ax.legend(handles=handles, fontsize=7, loc="best")
    ax.set_xlabel(metric)
    ax.set_ylabel("runs")
    notes = ["%d runs" % int(finite.sum())]
    if (~finite).any():
        notes.append("%d without a value" % int((~finite).sum()))
    if below:
        notes.append("%d below %.3g in the first bin" % (below, lo))
    if above:
        notes.append("%d above %.3g in the last bin" % (above, hi))
    ax.set_title("%s: %s" % (metric, ", ".join(notes)), fontsize=8)
    fig.tight_layout()
    return embed(fig)


def scatter_columns(runs):
    """The dispersed columns worth a scatter: (name, x values, tick labels or None) for
    numeric and categorical ones, and the names left out with the reason."""
    chosen, left_out = [], []
    for name in runs.dispersed:
        short = name[len(DISPERSED_PREFIX):]
        if name in runs.numeric:
            x = runs.numeric[name]
            finite = x[np.isfinite(x)]
            if finite.size == 0 or finite.min() == finite.max():
                left_out.append((short, "constant"))
                continue
            chosen.append((name, x, None))
        else:
            cells = runs.text[name]
            categories = sorted(set(c for c in cells if c != ""))
            if len(categories) < 2:
                left_out.append((short, "constant"))
                continue
            if len(categories) > MAX_CATEGORIES:
                left_out.append((short, "%d text values" % len(categories)))
                continue
            index = {c: i for i, c in enumerate(categories)}
            # Spread the points of one category a little, reproducibly, to show how many.
            jitter = np.random.default_rng(0).uniform(-0.2, 0.2, len(cells))
            x = np.array([index[c] + j if c in index else math.nan for c, j in zip(cells, jitter)])
            chosen.append((name, x, categories))
    if len(chosen) > MAX_SCATTER_PANELS:
        left_out += [(c[0][len(DISPERSED_PREFIX):], "over %d panels" % MAX_SCATTER_PANELS)
                     for c in chosen[MAX_SCATTER_PANELS:]]
        chosen = chosen[:MAX_SCATTER_PANELS]
    return chosen, left_out


def plot_scatters(runs, groups, colours, metric, columns):
    """One metric against each dispersed column, a small panel each; failed runs as red
    crosses, runs without a value as triangles on the top edge; None when no run has a
    value."""
    y = runs.numeric[metric]
    finite_y = np.isfinite(y)
    if not finite_y.any():
        return None
    ncols = min(SCATTER_COLUMNS, len(columns))
    nrows = int(math.ceil(len(columns) / float(ncols)))
    width_in, height_in = 2.3 * ncols, 1.8 * nrows + 0.5
    fig, axes = plt.subplots(nrows, ncols, figsize=(width_in, height_in), squeeze=False)
    fig.subplots_adjust(left=0.5 / width_in, right=1 - 0.1 / width_in, bottom=0.4 / height_in,
                        top=1 - 0.55 / height_in, wspace=0.35, hspace=0.55)
    point_colour = np.array([colours.get(k, "0.3") for k in runs.group_keys], dtype=object)
    for ax, (name, x, categories) in zip(axes.flat, columns):
        ok = runs.passed & finite_y
        bad = ~runs.passed & finite_y
        # Passed runs as dots drawn without antialiasing (a third of the PNG's size with
        # a thousand runs), smaller past a few hundred runs.
        if ok.any():
            ax.scatter(x[ok], y[ok], s=3 if runs.count > MANY_RUNS else 7, c=list(point_colour[ok]),
                       linewidths=0, antialiased=False)
        if bad.any():
            ax.scatter(x[bad], y[bad], s=22, c=FAILED_COLOUR, marker="x", linewidths=1)
        no_value = ~finite_y
        if no_value.any():
            ax.scatter(x[no_value], np.ones(int(no_value.sum())), s=22, c=FAILED_COLOUR, marker="^",
                       transform=ax.get_xaxis_transform(), clip_on=False)
        if categories is not None:
            ax.set_xticks(range(len(categories)))
            ax.set_xticklabels([c[:10] for c in categories], fontsize=6)
        else:
            ax.xaxis.set_major_locator(MaxNLocator(4))
        ax.set_xlabel(name[len(DISPERSED_PREFIX):], fontsize=6)
        ax.tick_params(labelsize=6)
    for ax in axes.flat[len(columns):]:
        ax.set_visible(False)
    handles = []
    if (~runs.passed & finite_y).any():
        handles.append(Line2D([], [], ls="", marker="x", color=FAILED_COLOUR, label="failed"))
    if (~finite_y).any():
        handles.append(Line2D([], [], ls="", marker="^", color=FAILED_COLOUR, label="no value (top edge)"))
    if len(groups) > 1:
        handles = [Line2D([], [], ls="", marker="o", color=colours[(g["scenario"], g["point"])],
                          label=group_label(g)) for g in groups] + handles
    if handles:
        fig.legend(handles=handles, loc="upper right", fontsize=7, ncol=min(len(handles), 4))
    fig.suptitle(metric, x=0.02, ha="left", fontsize=10)
    return embed(fig)


def plot_success_rates(summary):
    """Success rate per group with its 95 % Wilson interval and the acceptance line."""
    groups = [g for g in summary["groups"] if isinstance(g.get("success_rate"), (int, float))]
    if len(groups) < 2:
        return None
    rate = np.array([g["success_rate"] for g in groups], dtype=float)
    lo = np.array([g["success_rate_wilson_95"][0] for g in groups], dtype=float)
    hi = np.array([g["success_rate_wilson_95"][1] for g in groups], dtype=float)
    fig, ax = plt.subplots(figsize=(max(4.0, 0.7 * len(groups) + 2.0), 3.4))
    x = np.arange(len(groups))
    for i, g in enumerate(groups):
        colour = "#2ca02c" if g.get("pass") else FAILED_COLOUR
        ax.errorbar([x[i]], [100 * rate[i]], yerr=[[100 * (rate[i] - lo[i])], [100 * (hi[i] - rate[i])]],
                    fmt="o", color=colour, capsize=4)
    minimum = summary["acceptance"].get("min_success_rate")
    if isinstance(minimum, (int, float)):
        ax.axhline(100 * minimum, color="0.4", ls="--", lw=1,
                   label="min_success_rate %s" % percent(minimum))
        ax.legend(fontsize=7, loc="lower right")
    ax.set_xticks(x)
    ax.set_xlim(-0.5, len(groups) - 0.5)
    ax.set_xticklabels([group_label(g) for g in groups], rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("success rate [%] (95 % Wilson)")
    lowest = np.nanmin(lo) if np.isfinite(lo).any() else 0.95
    ax.set_ylim(min(95.0, 100 * lowest) - 5.0, 101.0)
    fig.tight_layout()
    return embed(fig)


STYLE = """<style>
body{font-family:sans-serif;margin:2em;max-width:1400px}
table{border-collapse:collapse;margin:0.5em 0 1em 0}
td,th{border:1px solid #999;padding:3px 8px;text-align:right}
th{background:#eee}td.text{text-align:left}.pass{color:#070}.fail{color:#b00;font-weight:bold}
.missing{color:#b00}code{font-size:90%}
img{max-width:100%;margin:0.3em 0}.histograms img{width:49%}
</style>"""


def header_section(summary):
    acceptance = summary["acceptance"]
    rule = html.escape(str(acceptance.get("rule", "-")))
    if "min_success_rate" in acceptance:
        rule += ", min_success_rate %s" % percent(acceptance["min_success_rate"])
    return ["<h1>Sweep %s</h1>" % html.escape(str(summary["sweep"])),
            "<table><tr><th>runs</th><td>%s</td></tr><tr><th>passed</th><td>%s</td></tr>"
            "<tr><th>success rate [95 %% Wilson]</th><td>%s</td></tr>"
            "<tr><th>acceptance</th><td class=text>%s</td></tr>"
            "<tr><th>verdict</th><td>%s</td></tr></table>" % (
                fmt(summary["runs"]), fmt(summary["passed"]), wilson_text(summary), rule,
                verdict(summary["pass"]))]


def groups_section(summary):
    set_keys = []
    for g in summary["groups"]:
        for k in (g.get("set") or {}):
            if k not in set_keys:
                set_keys.append(k)
    parts = ["<h2>Groups</h2><table><tr><th>scenario</th><th>point</th>%s<th>runs</th>"
             "<th>passed</th><th>success rate [95 %% Wilson]</th><th>pass</th></tr>" %
             "".join("<th>%s</th>" % html.escape(k) for k in set_keys)]
    for g in summary["groups"]:
        values = g.get("set") or {}
        parts.append("<tr><td class=text>%s</td><td class=text>%s</td>%s<td>%s</td><td>%s</td>"
                     "<td>%s</td><td>%s</td></tr>" % (
                         html.escape(str(g["scenario"])), html.escape(str(g["point"])),
                         "".join("<td class=text>%s</td>" % fmt(values.get(k)) for k in set_keys),
                         fmt(g["runs"]), fmt(g["passed"]), wilson_text(g), verdict(g["pass"])))
    parts.append("</table>")
    return parts


def group_detail(summary, group):
    """A group's metric table and its worst runs."""
    parts = ["<h3>%s</h3>" % html.escape(group_label(group)),
             "<table><tr><th>metric</th>%s</tr>" % "".join("<th>%s</th>" % s for s in STATS)]
    for m in summary["metrics"]:
        stats = group["metrics"].get(m)
        if not isinstance(stats, dict):
            parts.append("<tr><td class=text>%s</td><td colspan=%d class=missing>not in summary.json"
                         "</td></tr>" % (html.escape(m), len(STATS)))
            continue
        parts.append("<tr><td class=text>%s</td>%s</tr>" % (
            html.escape(m), "".join("<td>%s</td>" % fmt(stats.get(s)) for s in STATS)))
    parts.append("</table>")
    worst = group["worst"]
    if worst:
        by = summary["worst_by"]
        parts.append("<p>Worst runs (failed first, then by largest %s); the commands run in %s:</p>"
                     % (html.escape(by), html.escape(str(summary.get("commands_run_in",
                                                                     "the sweep directory")))))
        parts.append("<table><tr><th>run</th><th>seed</th><th>pass</th><th>%s</th><th>exit</th>"
                     "<th>failures</th><th>command</th></tr>" % html.escape(by))
        for w in worst:
            failures = w.get("failures") or []
            parts.append("<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>"
                         "<td class=text>%s</td><td class=text><code>%s</code></td></tr>" % (
                             fmt(w.get("run")), fmt(w.get("seed")), verdict(bool(w.get("pass"))),
                             fmt(w.get(by)), fmt(w.get("exit")),
                             "<br>".join(html.escape(str(f)) for f in failures) or "-",
                             html.escape(str(w.get("command", "-")))))
        parts.append("</table>")
    return parts


def write_report(summary, runs, out_path):
    """Writes the page; returns the number of plots in it."""
    groups = summary["groups"]
    colours = group_colours(groups)
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>hexsim sweep: %s</title>%s"
             "</head><body>" % (html.escape(str(summary["sweep"])), STYLE)]
    parts += header_section(summary)
    for problem in runs.problems:
        parts.append("<p class=missing>%s</p>" % html.escape(problem))
    if runs.count != summary["runs"]:
        parts.append("<p class=missing>runs.csv holds %d runs, summary.json %s</p>" % (
            runs.count, fmt(summary["runs"])))
    parts += groups_section(summary)
    rates = plot_success_rates(summary)
    plots = 0
    if rates:
        parts += ["<h2>Success rate per group</h2>", rates]
        plots += 1
    parts.append("<h2>Per group</h2>")
    for g in groups:
        parts += group_detail(summary, g)

    # Histograms, then the scatters against the dispersed parameters.
    parts.append("<h2>Distributions</h2><p>Stacked per group; failed runs hatched.</p>"
                 "<div class=histograms>")
    for m in runs.metrics:
        image = plot_histogram(runs, groups, colours, m)
        if image:
            parts.append(image)
            plots += 1
        else:
            parts.append("<p class=missing>%s: no run has a value</p>" % html.escape(m))
    parts.append("</div>")
    columns, left_out = scatter_columns(runs)
    parts.append("<h2>Metrics against the dispersed parameters</h2>")
    if left_out:
        parts.append("<p>Not plotted: %s.</p>" % ", ".join(
            "%s (%s)" % (html.escape(n), html.escape(why)) for n, why in left_out))
    if not columns:
        parts.append("<p>No dispersed parameter varies over these runs.</p>")
    else:
        parts.append("<p>Failed runs are red crosses; runs without a value are red triangles on"
                     " a panel's top edge%s.</p>" % ("; passed runs coloured by group"
                                                     if len(groups) > 1 else ""))
        for m in runs.metrics:
            image = plot_scatters(runs, groups, colours, m, columns)
            if image:
                parts.append(image)
                plots += 1
    parts.append("</body></html>")
    temporary = out_path + ".tmp"
    with open(temporary, "w") as f:
        f.write("\n".join(parts) + "\n")
    os.replace(temporary, out_path)
    return plots


def main(argv):
    parser = argparse.ArgumentParser(description="hexsim sweep summary page")
    parser.add_argument("sweep_dir", help="sweep directory (holds summary.json and runs.csv)")
    parser.add_argument("--out", help="output HTML file (default SWEEP_DIR/summary.html)")
    args = parser.parse_args(argv)
    if not os.path.isdir(args.sweep_dir):
        print("sweep_report: sweep directory '%s' does not exist" % args.sweep_dir, file=sys.stderr)
        return 2
    try:
        summary = read_summary(os.path.join(args.sweep_dir, "summary.json"))
        runs = Runs(os.path.join(args.sweep_dir, "runs.csv"), summary["metrics"])
    except InputProblem as e:
        print("sweep_report: %s" % e, file=sys.stderr)
        return 2
    for problem in runs.problems:
        print("sweep_report: %s" % problem, file=sys.stderr)
    out = args.out or os.path.join(args.sweep_dir, "summary.html")
    plots = write_report(summary, runs, out)
    print("%s (%d plots, %d bytes)" % (out, plots, os.path.getsize(out)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
