"""Shared set-up of the Python tests: paths from the build (tests/CMakeLists, python/)."""
import os
import shutil
import subprocess

SOURCE = os.environ.get("ARTICOVER_SOURCE_DIR",
                        os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("ARTICOVER_CLI", os.path.join(SOURCE, "build", "bin", "articover"))
TMP = os.environ.get("ARTICOVER_TEST_TMP", "/tmp/articover-python-tests")
CUPBOARD = os.path.join(SOURCE, "worlds", "cupboard", "cupboard.yaml")
EXAMPLES = os.path.join(SOURCE, "python", "examples")
# The planner's default IG camera and a small observation camera keep each run to seconds.
OBS = (320, 240)


def fresh_dir(name):
    d = os.path.join(TMP, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def cli(*args, check=True, timeout=600, cwd=None, env=None):
    """Runs the articover CLI; returns the CompletedProcess (text)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=timeout, cwd=cwd,
                       env=env)
    if check and p.returncode != 0:
        raise AssertionError("articover %s failed (%d):\n%s\n%s"
                             % (" ".join(args), p.returncode, p.stdout, p.stderr))
    return p


def read(path):
    with open(path, "rb") as f:
        return f.read()
