"""What the Python tests share: the checkout and build folders, running truav-eval of this
build, and reading its CSV files."""
import csv
import os
import subprocess
import tempfile

ROOT = os.environ.get(
    "TRUAV_SOURCE_DIR",
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BUILD = os.environ.get("TRUAV_BUILD_DIR", os.path.join(ROOT, "build"))
PAPER = os.path.join(ROOT, "configs", "paper.pbtxt")
DEFAULT = os.path.join(ROOT, "configs", "default.pbtxt")
POLICY = os.path.join(ROOT, "tests", "data", "policy.bin")


def tool(name):
    path = os.path.join(BUILD, "bin", name)
    if not os.access(path, os.X_OK):
        raise AssertionError(f"{name} is not built in {BUILD}/bin: cmake --build {BUILD} --target {name}")
    return path


def truav_eval(out, *flags):
    """Runs truav-eval with `flags` into `out`; returns out."""
    subprocess.run([tool("truav-eval"), "--out", out, "--log-level", "warn", *flags], check=True,
                   cwd=ROOT)
    return out


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def temp_dir(test):
    """A temporary directory removed when `test` (a TestCase) ends."""
    d = tempfile.TemporaryDirectory(prefix="truav-python-test-")
    test.addCleanup(d.cleanup)
    return d.name
