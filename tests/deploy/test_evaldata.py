"""deploy/truavlib/evaldata.py on small hand-written truav-eval outputs: the measures the report
judges claims on, computed from finals.csv, steps_agg.csv and summary.json, and the errors for
damaged files."""
import json
import os
import tempfile
import unittest

from truavlib.evaldata import METRICS, DataError, Eval, read_metrics

FINALS = """episode,steps,survived,success,failure,roll_deg,pitch_deg,yaw_deg,vx_m_s,y_m,z_m,throttle_mean,throttle_jitter
0,200,1,1,none,1,-2,0.5,10,0.1,5.2,0.6,0.01
1,200,1,0,attitude+speed,4,3,-1,7,0,4.8,0.7,0.03
2,80,0,0,crash,40,50,10,2,1,0.1,0.8,0.05
3,200,1,1,none,-1,1,0.5,11,0,5,0.5,0.03
"""


def agg_csv():
    sig = ["thr1", "thr2", "thr3", "thr4", "dthr3", "dthr4", "thr_mean"]
    header = ["step", "n"] + [f"{s}_{q}" for s in sig for q in ("mean", "std", "min", "max")]
    rows = []
    for step in range(1, 201):
        n = 4 if step <= 80 else 3
        vals = [step, n]
        for s in sig:
            m = 0.5 + (0.1 if s.startswith("thr") and step >= 150 else 0.0)
            if s in ("thr3", "thr4") and 100 <= step <= 150:
                m = 0.2
            vals += [m, 0.01 * step, 0, 1]
        rows.append(",".join(str(v) for v in vals))
    return ",".join(header) + "\n" + "\n".join(rows) + "\n"


class EvalTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name
        with open(os.path.join(self.d, "finals.csv"), "w") as f:
            f.write(FINALS)
        with open(os.path.join(self.d, "steps_agg.csv"), "w") as f:
            f.write(agg_csv())
        with open(os.path.join(self.d, "summary.json"), "w") as f:
            json.dump({"success_rate": 0.5, "final_roll_deg": {"mean_abs": 11.5},
                       "final_pitch_deg": {"mean_abs": 14.0}, "final_yaw_deg": {"mean_abs": 3.0}}, f)

    def tearDown(self):
        self.tmp.cleanup()

    def test_measures(self):
        e = Eval(self.d)
        self.assertEqual(e.success, 0.5)
        self.assertAlmostEqual(e.survival, 0.75)
        self.assertAlmostEqual(e.att, (11.5 + 14.0 + 3.0) / 3)
        self.assertAlmostEqual(e.energy, 0.65)
        self.assertAlmostEqual(e.jitter, 0.03)
        self.assertAlmostEqual(e.final("vx_m_s"), 7.5)
        self.assertEqual(list(e.fin["failure"]), ["none", "attitude+speed", "crash", "none"])
        # Steps 150-200 have thr1 = thr2 = 0.6, equally weighted (3 episodes at each).
        self.assertAlmostEqual(METRICS["front_level_150_200"][1](e), 0.6)
        self.assertAlmostEqual(METRICS["rear_spread_100_150"][1](e),
                               sum(0.01 * s for s in range(100, 151)) / 51)
        # thr_mean over 101..200: 49 steps at 0.5, 51 at 0.6, each weighted by 3 episodes.
        self.assertAlmostEqual(e.window("thr_mean_mean", 101, 200), (49 * 0.5 + 51 * 0.6) / 100)
        with self.assertRaisesRegex(DataError, "steps_agg.csv: column 'vx_mean' missing"):
            e.window("vx_mean", 1, 10)

    def test_damaged_files_are_named(self):
        with open(os.path.join(self.d, "finals.csv"), "w") as f:
            f.write(FINALS.replace("0,200,1,1,none,1,", "0,200,1,1,none,x,"))
        with self.assertRaisesRegex(DataError, "finals.csv: column 'roll_deg': non-numeric"):
            Eval(self.d)
        with open(os.path.join(self.d, "finals.csv"), "w") as f:
            f.write(FINALS.replace(",0.6,0.01\n", "\n"))
        with self.assertRaisesRegex(DataError, "finals.csv:2: 11 cells, the header has 13"):
            Eval(self.d)
        os.remove(os.path.join(self.d, "summary.json"))
        with self.assertRaisesRegex(DataError, "summary.json: missing"):
            Eval(self.d)

    def test_metrics_keep_the_last_row_of_a_redone_iteration(self):
        p = os.path.join(self.d, "metrics.csv")
        with open(p, "w") as f:
            f.write("iteration,return_mean,episode_length_mean,success_rate,training_time_s\n"
                    "1,1,10,0.1,5\n2,2,20,0.2,10\n3,3,30,0.3,15\n2,2.5,25,0.25,30\n3,3.5,35,0.35,35\n")
        m = read_metrics(p)
        self.assertEqual(list(m["iteration"]), [1, 2, 3])
        self.assertEqual(list(m["return_mean"]), [1, 2.5, 3.5])
        self.assertEqual(list(m["training_time_s"]), [5, 30, 35])
        with self.assertRaisesRegex(DataError, "metrics.csv: column 'nope' missing"):
            read_metrics(p, ["iteration", "nope"])
        self.assertEqual(list(m["survival_rate"]), [0.1, 0.25, 0.35])  # its old name

    def test_metrics_survival_rate(self):
        p = os.path.join(self.d, "metrics.csv")
        with open(p, "w") as f:
            f.write("iteration,return_mean,episode_length_mean,survival_rate\n1,1,10,0.5\n")
        self.assertEqual(list(read_metrics(p)["survival_rate"]), [0.5])
        with open(p, "w") as f:
            f.write("iteration,return_mean,episode_length_mean\n1,1,10\n")
        with self.assertRaisesRegex(DataError, "metrics.csv: column 'survival_rate' missing"):
            read_metrics(p)


if __name__ == "__main__":
    unittest.main()
