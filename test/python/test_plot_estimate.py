"""tools/examples/plot_estimate.py on a short flight and on a real flight's log folder:
a PNG whose plots are not blank."""
import os
import shutil
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "examples",
                      "plot_estimate.py")


def plot(run_dir, out):
    r = subprocess.run([sys.executable, SCRIPT, str(run_dir), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    image = mpimg.imread(str(out))
    assert image.shape[0] > 500 and image.shape[1] > 800
    # Curves drawn: many distinct colours, not an empty figure.
    assert len(np.unique(image.reshape(-1, image.shape[2]), axis=0)) > 50
    return r.stdout


def test_plot_of_a_run(short_run, tmp_path):
    assert "wrote" in plot(short_run.dir, tmp_path / "run.png")


def test_plot_of_a_flight_log_folder(short_run, tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    for name in ("estimate.csv", "control.csv", "camera.csv", "events.log"):
        shutil.copy(os.path.join(short_run.dir, name), logs / name)
    plot(logs, tmp_path / "flight.png")


def test_a_folder_that_is_no_run_exits_2(tmp_path):
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 2
    assert "not a run directory" in r.stderr
