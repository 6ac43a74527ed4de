"""Stepping speed of truav.VectorEnv from Python, in one run beside the C++ benchmark of the same
batch (BM_BatchEnvStep/<envs>/0/0 of truav_env_bench: configs/paper.pbtxt, no disturbances).

    PYTHONPATH=build/python python3 -m truav.bench [--envs 256] [--seconds 2] [--rounds 3]

Python steps `envs` environments with one fixed action array (episodes crash and reset as in
training); the rounds alternate between Python and C++ so that both see the same machine, and
the best round of each is reported. Figures are env steps per second of CPU time of the stepping
process (Google Benchmark's items_per_second is per CPU second), which a busy machine disturbs
less than wall time; the wall-time figures are printed beside them. The last line says whether
Python reaches 1M env steps/s and half the C++ figure. --json prints the figures as JSON.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

import truav

HERE = os.path.dirname(os.path.abspath(__file__))
# <build>/python/truav -> <build>; <prefix>/lib/python3.X/dist-packages/truav -> <prefix>.
PREFIXES = [os.path.normpath(os.path.join(HERE, "..", "..")),
            os.path.normpath(os.path.join(HERE, "..", "..", "..", ".."))]


def find(relative):
    for prefix in PREFIXES:
        path = os.path.join(prefix, relative)
        if os.path.exists(path):
            return path
    return None


def python_rate(config, envs, seconds):
    """(env steps per CPU second, per wall second) of stepping from Python."""
    env = truav.VectorEnv(config, envs, seed=1)
    env.reset()
    actions = np.full((envs, truav.ACT_DIM), 0.6)  # a little below hover: they sink and reset
    for _ in range(50):
        env.step(actions)
    steps = 0
    c0, t0 = time.process_time(), time.perf_counter()
    while True:
        for _ in range(100):
            env.step(actions)
        steps += 100
        cpu = time.process_time() - c0
        if cpu >= seconds:
            return steps * envs / cpu, steps * envs / (time.perf_counter() - t0)


def cpp_rate(binary, share, envs, seconds):
    cmd = [binary, f"--benchmark_filter=^BM_BatchEnvStep/{envs}/0/0$",
           f"--benchmark_min_time={seconds}", "--benchmark_format=json"]
    # The benchmark reads configs/paper.pbtxt from its working directory: <build>/share/truav.
    out = subprocess.run(cmd, cwd=share, check=True, capture_output=True, text=True).stdout
    runs = json.loads(out)["benchmarks"]
    if not runs:
        raise SystemExit(f"truav.bench: {binary} has no benchmark BM_BatchEnvStep/{envs}/0/0")
    r = runs[0]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[r["time_unit"]]
    return r["items_per_second"], envs / (r["real_time"] * scale)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--envs", type=int, default=256, help="environments stepped at once")
    ap.add_argument("--seconds", type=float, default=2.0, help="time per measurement")
    ap.add_argument("--rounds", type=int, default=3, help="alternating Python / C++ rounds")
    ap.add_argument("--config", default=find("share/truav/configs/paper.pbtxt"),
                    help="config of the Python run (default: the build's configs/paper.pbtxt)")
    ap.add_argument("--cpp-bench", default=find("bin/truav_env_bench"),
                    help="truav_env_bench (default: the build's bin/truav_env_bench)")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    a = ap.parse_args(argv)
    if a.envs < 1 or a.seconds <= 0 or a.rounds < 1:
        ap.error("--envs, --seconds and --rounds must be > 0")
    if not a.config or not os.path.isfile(a.config):
        ap.error(f"--config: no such file {a.config!r}")
    if not a.cpp_bench or not os.access(a.cpp_bench, os.X_OK):
        ap.error(f"--cpp-bench: not an executable {a.cpp_bench!r} (build it: cmake --build build "
                 "--target truav_env_bench)")
    share = os.path.dirname(os.path.dirname(a.config))
    py, cpp, py_wall, cpp_wall = [], [], [], []
    for _ in range(a.rounds):
        p, pw = python_rate(a.config, a.envs, a.seconds)
        c, cw = cpp_rate(a.cpp_bench, share, a.envs, a.seconds)
        py.append(p), py_wall.append(pw), cpp.append(c), cpp_wall.append(cw)
    best_py, best_cpp = max(py), max(cpp)
    ok = best_py >= 1e6 and best_py >= 0.5 * best_cpp
    result = {"envs": a.envs, "python_steps_per_s": py, "cpp_steps_per_s": cpp,
              "python_steps_per_wall_s": py_wall, "cpp_steps_per_wall_s": cpp_wall,
              "best_python": best_py, "best_cpp": best_cpp, "ratio": best_py / best_cpp,
              "meets_targets": ok}
    if a.json:
        print(json.dumps(result, indent=2))
    else:
        for k in range(a.rounds):
            print(f"round {k + 1}: python {py[k] / 1e6:.3f} M env steps per CPU s "
                  f"({py_wall[k] / 1e6:.3f} M per wall s), C++ {cpp[k] / 1e6:.3f} M "
                  f"({cpp_wall[k] / 1e6:.3f} M)")
        print(f"best: python {best_py / 1e6:.3f} M env steps/s, C++ BM_BatchEnvStep/{a.envs} "
              f"{best_cpp / 1e6:.3f} M, ratio {best_py / best_cpp:.2f}: targets (>= 1 M, >= 0.5) "
              f"{'met' if ok else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
