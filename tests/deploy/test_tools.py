"""deploy/truavlib/tools.py: finding programs in a build directory, and truav-config --get run
for real (the build directory of this build: TRUAV_BUILD_DIR, set by ctest)."""
import os
import stat
import tempfile
import unittest

from truavlib import tools

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("TRUAV_BUILD_DIR", os.path.join(ROOT, "build"))


def executable(path, text="#!/bin/sh\n"):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
    os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)


class FindToolTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.b = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_found_in_bin_only(self):
        executable(os.path.join(self.b, "bin", "truav-eval"))
        self.assertEqual(tools.find_tool(self.b, "truav-eval"), os.path.join(self.b, "bin", "truav-eval"))
        # A program left elsewhere by another build layout is not taken.
        executable(os.path.join(self.b, "learner", "truav-config"))
        with self.assertRaisesRegex(tools.ToolError, "truav-config: not built in .*/bin"):
            tools.find_tool(self.b, "truav-config")

    def test_missing_and_not_executable(self):
        with self.assertRaisesRegex(tools.ToolError, "truav-launch: not built in .*--target truav-launch"):
            tools.find_tool(self.b, "truav-launch")
        plain = os.path.join(self.b, "bin", "truav-launch")
        os.makedirs(os.path.dirname(plain))
        open(plain, "w").close()  # not executable: not a program
        with self.assertRaisesRegex(tools.ToolError, "not built"):
            tools.find_tool(self.b, "truav-launch")
        with self.assertRaisesRegex(tools.ToolError, "no such build directory"):
            tools.find_tool(os.path.join(self.b, "nope"), "truav-eval")


class ConfigGetTest(unittest.TestCase):
    """truav-config itself (built in BUILD)."""

    def test_values_in_order_through_the_base_chain(self):
        with tempfile.TemporaryDirectory() as d:
            child = os.path.join(d, "child.pbtxt")
            with open(child, "w") as f:
                f.write(f'base: "{ROOT}/configs/compare/proposed.pbtxt"\n'
                        "learn { seed: 77 learning_rate: 0.00025 }\ndist { max_iterations: 12 }\n")
            self.assertEqual(tools.config_get(BUILD, child, ["dist.max_iterations", "learn.seed",
                                                             "learn.learning_rate"]),
                             ["12", "77", "0.00025"])
            self.assertEqual(tools.config_int(BUILD, child, "learn.seed"), 77)
            with self.assertRaisesRegex(tools.ToolError, "learn.learning_rate is '0.00025', not an integer"):
                tools.config_int(BUILD, child, "learn.learning_rate")

    def test_unknown_field_is_truav_configs_error(self):
        path = os.path.join(ROOT, "configs", "default.pbtxt")
        with self.assertRaisesRegex(tools.ToolError, "default.pbtxt: dist.max_iteration: no such field"):
            tools.config_get(BUILD, path, ["dist.max_iteration"])


if __name__ == "__main__":
    unittest.main()
