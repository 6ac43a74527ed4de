"""truav.bench: its figures come from the Python loop and from BM_BatchEnvStep of this build in
the same run, and its verdict follows them; missing programs and bad arguments are refused.
(The speed itself is measured by running it, not asserted here.)"""
import io
import json
import os
import unittest
from contextlib import redirect_stderr, redirect_stdout

from truav import bench
from support import BUILD, PAPER


class BenchTest(unittest.TestCase):
    def run_bench(self, *args):
        out = io.StringIO()
        with redirect_stdout(out):
            self.assertEqual(bench.main(list(args)), 0)
        return out.getvalue()

    def test_figures_and_verdict(self):
        r = json.loads(self.run_bench("--envs", "64", "--seconds", "0.05", "--rounds", "2",
                                      "--json", "--config", PAPER, "--cpp-bench",
                                      os.path.join(BUILD, "bin", "truav_env_bench")))
        self.assertEqual(len(r["python_steps_per_s"]), 2)
        self.assertEqual(len(r["cpp_steps_per_s"]), 2)
        self.assertEqual(r["best_python"], max(r["python_steps_per_s"]))
        self.assertEqual(r["best_cpp"], max(r["cpp_steps_per_s"]))
        self.assertAlmostEqual(r["ratio"], r["best_python"] / r["best_cpp"])
        self.assertEqual(r["meets_targets"],
                         r["best_python"] >= 1e6 and r["best_python"] >= 0.5 * r["best_cpp"])
        self.assertTrue(all(x > 1e4 for x in r["python_steps_per_s"] + r["cpp_steps_per_s"]))

    def test_refused(self):
        for args in (["--cpp-bench", "/nonexistent/truav_env_bench"], ["--config", "/nonexistent"],
                     ["--envs", "0"]):
            with redirect_stderr(io.StringIO()) as err, self.assertRaises(SystemExit) as e:
                bench.main(args + ["--seconds", "0.01"])
            self.assertEqual(e.exception.code, 2)
            self.assertTrue(any(w in err.getvalue() for w in ("--cpp-bench", "--config", "--envs")))


if __name__ == "__main__":
    unittest.main()
