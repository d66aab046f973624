#!/usr/bin/python3
"""Plots a run's estimate against truth: position n, e, d and yaw over time, and the
estimation error, from a run directory (hexsim run, hexsim.run) into one PNG. For a real
flight's logs (no truth.csv) it plots the estimate against the MoCap poses hexfsw
received (camera.csv).

Usage: plot_estimate.py RUN_DIR [--out estimate.png]
       (PYTHONPATH=build/release/python, docs/python.md)
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend)
import numpy as np  # noqa: E402

import hexsim  # noqa: E402

AXES = (("n_m", "n [m]"), ("e_m", "e [m]"), ("d_m", "d [m]"), ("psi_rad", "yaw [rad]"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--out", help="PNG to write (default: RUN_DIR/estimate_vs_truth.png)")
    args = parser.parse_args()
    try:
        run = hexsim.load_run(args.run_dir)
    except hexsim.InputError as e:
        print("plot_estimate: %s" % e, file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.run_dir, "estimate_vs_truth.png")
    estimate = run.estimate
    if estimate is None or len(estimate) == 0:
        print("plot_estimate: %s: no estimate rows" % args.run_dir, file=sys.stderr)
        return 2
    # Both on sim time (hexfsw's times of a --realtime run or a real flight shifted).
    t_est = estimate["t_s"] - run.fsw_time_at_sim_zero_s
    if run.truth is not None:
        reference, t_ref, label = run.truth, run.truth["t_s"], "truth"
    else:
        reference, label = run.camera, "MoCap (camera.csv)"
        t_ref = reference["t_s"] - run.fsw_time_at_sim_zero_s

    fig, axes = plt.subplots(len(AXES), 2, figsize=(12, 9), sharex=True)
    for row, (column, name) in enumerate(AXES):
        axes[row, 0].plot(t_ref, reference[column], color="black", lw=1.0, label=label)
        axes[row, 0].plot(t_est, estimate[column], color="tab:blue", lw=0.8, label="estimate")
        axes[row, 0].set_ylabel(name)
        # The error at the estimate's rows, the reference interpolated to them.
        error = estimate[column] - np.interp(t_est, t_ref, reference[column])
        if column == "psi_rad":
            error = np.angle(np.exp(1j * error))
        axes[row, 1].plot(t_est, error, color="tab:red", lw=0.8)
        axes[row, 1].set_ylabel("error " + name)
        axes[row, 1].axhline(0.0, color="grey", lw=0.5)
    axes[0, 0].legend(loc="upper right")
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 1].set_xlabel("t [s]")
    fig.suptitle("%s: estimate against %s" % (os.path.basename(os.path.normpath(args.run_dir)), label))
    fig.tight_layout()
    fig.savefig(out, dpi=80)
    print("plot_estimate: wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
