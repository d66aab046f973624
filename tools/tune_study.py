#!/usr/bin/python3
"""The Optuna driver of `hexsim tune` (docs/tuning.md).

hexsim tune checks the tune file and writes DIR/study.json; this driver never reads the
tune file itself. Its steps, each a command:

  init DIR                 create the study (Optuna journal DIR/study.journal) with the
                           start configuration as its first trial; mark trials left
                           running by a killed earlier invocation as failed
  worker DIR [--worker I]  run this worker's share of the remaining trials; several
                           workers (processes, or Slurm array tasks) share the journal
  finish DIR               trials.csv, best.yaml, best.json (with the parameter
                           importances), and the validation sweep DIR/validation: the
                           start and the best configuration on fresh seeds
  report DIR               report.html from the above and DIR/comparison.json (the
                           statistical comparison hexsim tune makes)

Each trial flies a small Monte Carlo through the hexsim Python module (hexsim.sweep:
the real closed loop, hexsim + hexfsw) into DIR/trials/trial_NNNN.
Exit codes: 0 done, 1 no trial met the constraints (finish), 2 bad input, 3 failure.
"""

import argparse
import base64
import csv
import io
import json
import math
import os
import sys
import time
import warnings

EXIT_NO_FEASIBLE = 1
EXIT_BAD_INPUT = 2
EXIT_FAILED = 3


class DriverError(Exception):
    """Bad input to the driver: a missing or malformed study directory."""


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise DriverError(f"{path}: cannot open: {e.strerror}")
    except json.JSONDecodeError as e:
        raise DriverError(f"{path}: malformed JSON: {e}")


def import_optuna():
    import optuna
    # The journal storage is marked experimental in 3.1; it is what lets workers share a study.
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def open_study(directory, spec, worker=0, create=False):
    """The study in DIR's journal, with this worker's sampler (its seed offset by the
    worker index, so that workers do not propose the same random points)."""
    optuna = import_optuna()
    from optuna.storages import JournalFileStorage, JournalStorage
    storage = JournalStorage(JournalFileStorage(os.path.join(directory, "study.journal")))
    sampler_spec = spec["sampler"]
    seed = int(sampler_spec["seed"]) + worker
    if sampler_spec["kind"] == "cmaes":
        sampler = optuna.samplers.CmaEsSampler(seed=seed, n_startup_trials=max(1, int(sampler_spec["startup_trials"])),
                                               warn_independent_sampling=False)
    else:
        sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=int(sampler_spec["startup_trials"]),
                                             multivariate=True, warn_independent_sampling=False)
    if create:
        return optuna.create_study(study_name=spec["name"], storage=storage, sampler=sampler,
                                   direction="minimize", load_if_exists=True)
    return optuna.load_study(study_name=spec["name"], storage=storage, sampler=sampler)


# ---------------------------------------------------------------------------------
# Configurations: the start overlay, the tuned keys, and what a trial's values set.

def start_params(spec):
    """The Optuna parameters of the start configuration (scale 1, or the start value)."""
    params = {}
    for p in spec["parameters"]:
        if p["mode"] == "scale":
            params[p["key"]] = 1.0
        else:
            value = p["start"][0]
            params[p["key"]] = int(round(value)) if p["integer"] else float(value)
    return params


def suggest(trial, p):
    if p["integer"]:
        return trial.suggest_int(p["key"], int(p["lo"]), int(p["hi"]), log=bool(p["log"]))
    return trial.suggest_float(p["key"], float(p["lo"]), float(p["hi"]), log=bool(p["log"]))


def rounded(x):
    """A tuned value to 6 significant digits: what best.yaml says is what was flown."""
    return float(f"{float(x):.6g}")


def config_values(spec, params):
    """hexfsw key -> value of the configuration the Optuna parameters `params` stand for:
    the start overlay, then each tuned key (a scale multiplies every element of its
    start value; a range value is set on every element of a list)."""
    values = dict(spec["start"])
    for p in spec["parameters"]:
        x = params[p["key"]]
        if p["mode"] == "scale":
            scaled = [rounded(float(s) * float(x)) for s in p["start"]]
            values[p["key"]] = scaled if p["elements"] else scaled[0]
        else:
            x = x if p["integer"] else rounded(x)
            values[p["key"]] = [x] * p["elements"] if p["elements"] else x
    return values


def sweep_dict(spec, campaign, name, points):
    """The sweep (docs/sweeps.md) of one campaign with `points` (point -> hexfsw values)."""
    sweep = {
        "name": name,
        "scenarios": campaign["scenarios"],
        "seeds": campaign["seeds"],
        "metrics": spec["metrics"],
        "run_timeout_s": campaign["run_timeout_s"],
        "points": {},
    }
    if campaign["dispersions"]:
        sweep["dispersions"] = campaign["dispersions"]
    if campaign["expect"]:
        sweep["expect"] = campaign["expect"]
    for point, values in points.items():
        settings = dict(campaign["set"])
        settings.update({"fsw." + key: value for key, value in values.items()})
        sweep["points"][point] = settings
    return sweep


def statistic(values, kind):
    import numpy as np
    finite = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if finite.size == 0:
        return math.nan
    if kind == "mean":
        return float(finite.mean())
    if kind == "median":
        return float(np.median(finite))
    if kind == "p95":
        return float(np.percentile(finite, 95))
    return float(finite.max())


def judge(spec, frame):
    """The objective of one trial's runs (a runs.csv frame) and what it is made of."""
    objective = spec["objective"]
    constraints = spec["constraints"]
    metric = objective["metric"]
    runs = len(frame)
    passed = int((frame["pass"].astype(float) == 1).sum()) if runs else 0
    values = [float(v) for v in frame[metric]] if metric in frame else []
    stat = statistic(values, objective["statistic"])
    tilts = [float(v) for v in frame["attitude.max_tilt_rad"]] if "attitude.max_tilt_rad" in frame else []
    max_tilt = max([t for t in tilts if math.isfinite(t)], default=math.nan)
    success_rate = passed / runs if runs else 0.0
    penalty = float(objective["failure_penalty"]) * (runs - passed) / max(1, runs)
    violations = []
    if constraints["min_success_rate"] is not None and success_rate < float(constraints["min_success_rate"]):
        violations.append(f"success rate {success_rate:.3g} < {constraints['min_success_rate']}")
    if constraints["max_tilt_rad"] is not None and not (max_tilt <= float(constraints["max_tilt_rad"])):
        violations.append(f"max tilt {max_tilt:.3g} rad > {constraints['max_tilt_rad']}")
    # No run with a value: as bad as a study can see (every run failed, both penalties).
    base = stat if math.isfinite(stat) else 2.0 * float(objective["failure_penalty"])
    value = base + penalty + float(constraints["penalty"]) * len(violations)
    return value, {
        "statistic": stat if math.isfinite(stat) else None,
        "runs": runs,
        "passed": passed,
        "success_rate": success_rate,
        "max_tilt_rad": max_tilt if math.isfinite(max_tilt) else None,
        "feasible": not violations,
        "violations": "; ".join(violations),
    }


# ---------------------------------------------------------------------------------
# Steps.

FLIGHT_LOGS = ("truth.csv", "estimate.csv", "control.csv", "camera.csv")


def drop_flight_logs(sweep_dir):
    """Deletes the flight logs of a trial's runs (megabytes each), keeping the records,
    metrics, events and case files: every run can be flown again with its command."""
    for folder, _, files in os.walk(os.path.join(sweep_dir, "runs")):
        for name in files:
            if name in FLIGHT_LOGS:
                os.remove(os.path.join(folder, name))


def cmd_init(directory):
    spec = load_json(os.path.join(directory, "study.json"))
    optuna = import_optuna()
    study = open_study(directory, spec, create=True)
    for t in study.get_trials(deepcopy=False):
        # A trial still running now was left by a killed earlier invocation.
        if t.state == optuna.trial.TrialState.RUNNING:
            study.tell(t.number, state=optuna.trial.TrialState.FAIL)
    if not study.get_trials(deepcopy=False):
        study.enqueue_trial(start_params(spec), user_attrs={"start": True})
    complete = sum(1 for t in study.get_trials(deepcopy=False)
                   if t.state == optuna.trial.TrialState.COMPLETE)
    remaining = max(0, int(spec["trials"]) - complete)
    with open(os.path.join(directory, "workers", "share.json"), "w") as f:
        json.dump({"remaining": remaining, "workers": int(spec["workers"])}, f)
    print(f"study {spec['name']}: {complete} trials complete, {remaining} to run")
    return 0


def cmd_worker(directory, worker):
    spec = load_json(os.path.join(directory, "study.json"))
    share = load_json(os.path.join(directory, "workers", "share.json"))
    workers = max(1, int(share["workers"]))
    remaining = int(share["remaining"])
    quota = remaining // workers + (1 if worker < remaining % workers else 0)
    import hexsim
    study = open_study(directory, spec, worker=worker)
    campaign = spec["evaluation"]

    def objective(trial):
        params = {p["key"]: suggest(trial, p) for p in spec["parameters"]}
        values = config_values(spec, params)
        out = os.path.join(directory, "trials", f"trial_{trial.number:04d}")
        start_s = time.monotonic()
        result = hexsim.sweep(sweep_dict(spec, campaign, f"{spec['name']}-trial-{trial.number}", {"trial": values}),
                              out, jobs=1)
        frame = result[0] if isinstance(result, tuple) else result
        value, attrs = judge(spec, frame)
        if not spec["keep_trial_logs"]:
            drop_flight_logs(out)
        attrs["wall_s"] = time.monotonic() - start_s
        attrs["worker"] = worker
        for key, attr in attrs.items():
            trial.set_user_attr(key, attr)
        print(f"trial {trial.number}: objective {value:.5g} ({spec['objective']['statistic']} "
              f"{spec['objective']['metric']} {attrs['statistic']}, {attrs['passed']}/{attrs['runs']} passed"
              f"{', infeasible: ' + attrs['violations'] if attrs['violations'] else ''}) "
              f"in {attrs['wall_s']:.1f} s, worker {worker}", flush=True)
        return value

    if quota > 0:
        # A failed run is a result (the sweep records it); an exception is not, and ends
        # the worker at once instead of failing every trial the same way.
        study.optimize(objective, n_trials=quota, gc_after_trial=False)
    return 0


def yaml_scalar(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(float(value)) if isinstance(value, float) else str(value)
    if isinstance(value, list):
        return "[" + ", ".join(yaml_scalar(v) for v in value) + "]"
    return json.dumps(value)


def overlay_yaml(values, header):
    """hexfsw key -> value as a nested YAML overlay of fsw/config/default.yaml."""
    tree = {}
    for key, value in sorted(values.items()):
        node = tree
        parts = key.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
    lines = [f"# {line}" if line else "#" for line in header]

    def emit(node, indent):
        for key, value in node.items():
            if isinstance(value, dict):
                lines.append(" " * indent + f"{key}:")
                emit(value, indent + 2)
            else:
                lines.append(" " * indent + f"{key}: {yaml_scalar(value)}")
    emit(tree, 0)
    return "\n".join(lines) + "\n"


def trial_rows(spec, study):
    rows = []
    for t in study.get_trials(deepcopy=False):
        row = {"trial": t.number, "state": t.state.name,
               "objective": t.value if t.value is not None else "",
               "start": 1 if t.user_attrs.get("start") else 0}
        for p in spec["parameters"]:
            row[p["key"] + (" (scale)" if p["mode"] == "scale" else "")] = t.params.get(p["key"], "")
        for key in ("statistic", "runs", "passed", "success_rate", "max_tilt_rad", "feasible", "violations",
                    "wall_s", "worker"):
            value = t.user_attrs.get(key, "")
            row[key] = "" if value is None else (int(value) if isinstance(value, bool) else value)
        row["duration_s"] = t.duration.total_seconds() if t.duration is not None else ""
        rows.append(row)
    return rows


def cmd_finish(directory, study_seconds):
    spec = load_json(os.path.join(directory, "study.json"))
    optuna = import_optuna()
    study = open_study(directory, spec)
    trials = study.get_trials(deepcopy=False)
    complete = [t for t in trials if t.state == optuna.trial.TrialState.COMPLETE]

    rows = trial_rows(spec, study)
    with open(os.path.join(directory, "trials.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["trial"])
        writer.writeheader()
        writer.writerows(rows)

    start = next((t for t in complete if t.user_attrs.get("start")), None)
    feasible = [t for t in complete if t.user_attrs.get("feasible")]
    if not feasible:
        print(f"no feasible trial among {len(complete)} complete ones", file=sys.stderr)
        return EXIT_NO_FEASIBLE
    best = min(feasible, key=lambda t: (t.value, t.number))
    start_values = config_values(spec, start_params(spec))
    best_values = config_values(spec, best.params)

    importances = {}
    if len(complete) >= 2:
        try:
            importances = {k: float(v) for k, v in
                           optuna.importance.get_param_importances(
                               study, evaluator=optuna.importance.FanovaImportanceEvaluator(seed=0)).items()}
        except Exception as e:  # too few distinct trials, or one parameter alone
            importances = {"error": str(e)}

    header = [f"hexsim tune study {spec['name']}: trial {best.number} of {len(trials)}, objective "
              f"{best.value:.6g} ({spec['objective']['statistic']} {spec['objective']['metric']}"
              f"{', start ' + format(start.value, '.6g') if start else ''}).",
              "An overlay of hexfsw's configuration: fly it with a scenario's fsw: section or merge it",
              "into the configuration by hand; validation in report.html beside this file."]
    with open(os.path.join(directory, "best.yaml"), "w") as f:
        f.write(overlay_yaml(best_values, header))

    # Trials per minute from the journal's times: the first start to the last end of the
    # complete trials (a resumed study counts its earlier trials at their own times).
    span_s = ((max(t.datetime_complete for t in complete) - min(t.datetime_start for t in complete)).total_seconds()
              if complete else 0.0)
    minutes = span_s / 60.0
    summary = {
        "study": spec["name"],
        "trials": len(trials),
        "complete": len(complete),
        "feasible": len(feasible),
        "workers": int(spec["workers"]),
        "study_seconds": study_seconds,
        "trials_seconds": span_s,
        "trials_per_minute": len(complete) / minutes if minutes > 0 else None,
        "start_trial": start.number if start else -1,
        "start_objective": start.value if start else None,
        "best_trial": best.number,
        "best_objective": best.value,
        "best_params": best.params,
        "start_config": start_values,
        "best_config": best_values,
        "importances": importances,
    }
    with open(os.path.join(directory, "best.json"), "w") as f:
        json.dump(summary, f, indent=2)

    # The fresh Monte Carlo: the start and the best side by side on the validation seeds.
    import hexsim
    hexsim.sweep(sweep_dict(spec, spec["validation"], f"{spec['name']}-validation",
                            {"start": start_values, "best": best_values}),
                 os.path.join(directory, "validation"), jobs=int(spec["validation_jobs"]))
    print(f"best trial {best.number}: objective {best.value:.5g}; validation in {directory}/validation")
    return 0


# ---------------------------------------------------------------------------------
# The report page.

def png_tag(fig):
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90, bbox_inches="tight")
    return '<img src="data:image/png;base64,' + base64.b64encode(buffer.getvalue()).decode() + '">'


def html_escape(text):
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def number(value, digits=4):
    return f"{value:.{digits}g}" if isinstance(value, (int, float)) and value == value else "--"


def cmd_report(directory):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    spec = load_json(os.path.join(directory, "study.json"))
    best = load_json(os.path.join(directory, "best.json"))
    comparison = load_json(os.path.join(directory, "comparison.json"))
    trials = pd.read_csv(os.path.join(directory, "trials.csv"))
    runs = pd.read_csv(os.path.join(directory, "validation", "runs.csv"))
    metric = spec["objective"]["metric"]
    parts = [f"<h1>Tuning study {html_escape(spec['name'])}</h1>",
             f"<p>{html_escape(spec.get('description', ''))}</p>",
             f"<p>{best['complete']} complete trials of {best['trials']} with {best['workers']} workers in "
             f"{number(best['trials_seconds'] / 60, 3)} min ({number(best['trials_per_minute'], 3)} trials/min); "
             f"each trial {len(spec['evaluation']['scenarios'])} scenario(s) x seeds "
             f"{spec['evaluation']['seeds'][0]}..{spec['evaluation']['seeds'][1]}. Objective: "
             f"{spec['objective']['statistic']} of {html_escape(metric)} over the runs + "
             f"{spec['objective']['failure_penalty']} x the failed fraction"
             f" (+ {spec['constraints']['penalty']} per violated constraint).</p>",
             f"<p>Start (trial {best['start_trial']}): objective {number(best['start_objective'], 5)}. "
             f"Best (trial {best['best_trial']}): objective {number(best['best_objective'], 5)}.</p>"]

    # Objective per trial, with the best so far.
    done = trials[trials["state"] == "COMPLETE"].sort_values("trial")
    fig, ax = plt.subplots(figsize=(7, 3.5))
    feasible = done["feasible"].astype(float) == 1
    ax.plot(done["trial"][feasible], done["objective"][feasible], "o", label="trial")
    if (~feasible).any():
        ax.plot(done["trial"][~feasible], done["objective"][~feasible], "rx", label="infeasible")
    ax.step(done["trial"], done["objective"].where(feasible).cummin(), where="post", label="best so far")
    start_rows = done[done["start"] == 1]
    if len(start_rows):
        ax.plot(start_rows["trial"], start_rows["objective"], "s", color="k", label="start")
    ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel("objective")
    ax.legend()
    parts.append("<h2>Objective per trial</h2>" + png_tag(fig))
    plt.close(fig)

    # Parameter importances (fANOVA).
    importances = best.get("importances", {})
    parts.append("<h2>Parameter importances (optuna.importance, fANOVA)</h2>")
    if importances and "error" not in importances:
        fig, ax = plt.subplots(figsize=(7, 0.5 + 0.4 * len(importances)))
        keys = list(importances.keys())[::-1]
        ax.barh(keys, [importances[k] for k in keys])
        ax.set_xlabel("importance")
        parts.append(png_tag(fig))
        plt.close(fig)
    else:
        parts.append(f"<p>not available: {html_escape(importances.get('error', 'too few trials'))}</p>")

    # The configurations.
    parts.append("<h2>Start and best configuration</h2><table border=1 cellpadding=4><tr><th>hexfsw key</th>"
                 "<th>start</th><th>best</th></tr>")
    for key in sorted(set(best["start_config"]) | set(best["best_config"])):
        parts.append(f"<tr><td>{html_escape(key)}</td><td>{html_escape(best['start_config'].get(key))}</td>"
                     f"<td>{html_escape(best['best_config'].get(key))}</td></tr>")
    parts.append("</table>")

    # The validation: per-metric table and the paired per-seed values.
    v = spec["validation"]
    parts.append(f"<h2>Validation: {len(v['scenarios'])} scenario(s) x fresh seeds {v['seeds'][0]}..{v['seeds'][1]}"
                 "</h2><table border=1 cellpadding=4><tr><th>metric</th><th>start mean (std)</th>"
                 "<th>best mean (std)</th><th>best - start, paired, 95 % interval</th><th>paired p</th>"
                 "<th>Welch p</th><th>verdict</th></tr>")
    for m, e in comparison["metrics"].items():
        lower, higher = ("best better", "best worse") if m == metric else ("best lower", "best higher")
        verdict = lower if e["best_lower"] else higher if e["best_higher"] else "no significant difference"
        parts.append(f"<tr><td>{html_escape(m)}</td><td>{number(e['start']['mean'])} ({number(e['start']['std'], 3)})</td>"
                     f"<td>{number(e['best']['mean'])} ({number(e['best']['std'], 3)})</td>"
                     f"<td>[{number(e['paired']['diff_lo'])}, {number(e['paired']['diff_hi'])}]</td>"
                     f"<td>{number(e['paired']['p_value'], 3)}</td><td>{number(e['welch']['p_value'], 3)}</td>"
                     f"<td>{verdict}</td></tr>")
    parts.append("</table>")
    points = comparison["points"]
    parts.append(f"<p>Success: start {points['start']['passed']}/{points['start']['runs']} "
                 f"[{number(points['start']['success_rate_wilson_95'][0], 3)}, "
                 f"{number(points['start']['success_rate_wilson_95'][1], 3)}], best {points['best']['passed']}/"
                 f"{points['best']['runs']} [{number(points['best']['success_rate_wilson_95'][0], 3)}, "
                 f"{number(points['best']['success_rate_wilson_95'][1], 3)}] (95 % Wilson); tests at "
                 f"alpha = {comparison['alpha']}.</p>")
    if metric in runs:
        fig, ax = plt.subplots(figsize=(7, 3.5))
        wide = runs.pivot_table(index=["scenario", "seed"], columns="point", values=metric)
        for _, row in wide.iterrows():
            ax.plot([0, 1], [row.get("start"), row.get("best")], "-", color="0.7", lw=0.8)
        ax.boxplot([wide["start"].dropna(), wide["best"].dropna()], positions=[0, 1], widths=0.3)
        ax.set_xticks([0, 1])
        ax.set_xticklabels(["start", "best"])
        ax.set_ylabel(metric)
        ax.set_title("validation runs, each seed's pair joined")
        parts.append(png_tag(fig))
        plt.close(fig)
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>hexsim tune " + html_escape(spec["name"]) +
            "</title><style>body{font-family:sans-serif;max-width:60em;margin:1em auto}</style></head><body>" +
            "\n".join(parts) + "</body></html>\n")
    with open(os.path.join(directory, "report.html"), "w") as f:
        f.write(page)
    return 0


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="step", required=True)
    sub.add_parser("init").add_argument("dir")
    worker = sub.add_parser("worker")
    worker.add_argument("dir")
    worker.add_argument("--worker", type=int, default=None,
                        help="worker index (default: SLURM_ARRAY_TASK_ID, else 0)")
    finish = sub.add_parser("finish")
    finish.add_argument("dir")
    finish.add_argument("--study-seconds", type=float, default=0.0)
    sub.add_parser("report").add_argument("dir")
    args = parser.parse_args(argv)
    try:
        if args.step == "init":
            return cmd_init(args.dir)
        if args.step == "worker":
            index = args.worker if args.worker is not None else int(os.environ.get("SLURM_ARRAY_TASK_ID", "0"))
            return cmd_worker(args.dir, index)
        if args.step == "finish":
            return cmd_finish(args.dir, args.study_seconds)
        return cmd_report(args.dir)
    except DriverError as e:
        print(f"tune_study: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception:  # the traceback in the log; exit code 1 means "no feasible trial"
        import traceback
        traceback.print_exc()
        return EXIT_FAILED


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
