"""`cmake --install` into a fresh prefix: the installed package imports from the
prefix's site folder alone and flies with the prefix's hexsim and hexfsw."""
import os
import subprocess
import sys

BUILD_DIR = os.environ["HEXSIM_BUILD_DIR"]
CMAKE = os.environ.get("HEXSIM_CMAKE", "cmake")
SITE = os.environ.get("HEXSIM_PYTHON_INSTALL_DIR", "lib/python3/dist-packages")

FLY = """
import os, sys, hexsim
assert os.path.realpath(hexsim.__file__).startswith(sys.argv[1]), hexsim.__file__
assert os.path.realpath(hexsim.default_fsw_path()) == sys.argv[1] + "/bin/hexfsw", hexsim.default_fsw_path()
run = hexsim.run(sys.argv[2], sys.argv[3])
print(run.passed, len(run.estimate))
"""


def test_installed_package_flies(tmp_path, short_hover_path):
    prefix = str(tmp_path / "prefix")
    r = subprocess.run([CMAKE, "--install", BUILD_DIR, "--prefix", prefix], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    for program in ("hexsim", "hexfsw", "hexgs"):
        assert os.access(os.path.join(prefix, "bin", program), os.X_OK), program
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = os.path.join(prefix, SITE)
    r = subprocess.run([sys.executable, "-c", FLY, os.path.realpath(prefix), short_hover_path,
                        str(tmp_path / "run")], capture_output=True, text=True, env=env, cwd=str(tmp_path))
    assert r.returncode == 0, r.stdout + r.stderr
    passed, rows = r.stdout.split()
    assert passed == "True" and int(rows) > 50
