"""deploy/configure.sh, which deploy/setup.sh runs: the cache arguments of TRUAV_CMAKE_ARGS apply to
a build folder configured before, and go back to their defaults when a later call drops them.
Run on a tiny CMake project of its own (no compiler needed)."""
import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIGURE = os.path.join(ROOT, "deploy", "configure.sh")


class ConfigureTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.src = os.path.join(self.tmp.name, "src")
        self.build = os.path.join(self.tmp.name, "build")
        os.makedirs(self.src)
        with open(os.path.join(self.src, "CMakeLists.txt"), "w") as f:
            f.write("cmake_minimum_required(VERSION 3.22)\nproject(t NONE)\n"
                    'option(TRUAV_WERROR "warnings as errors" OFF)\n'
                    'set(TRUAV_SANITIZE "" CACHE STRING "sanitizers")\n')

    def tearDown(self):
        self.tmp.cleanup()

    def configure(self, *args):
        r = subprocess.run([CONFIGURE, self.src, self.build, *args], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)

    def cache(self, name):
        with open(os.path.join(self.build, "CMakeCache.txt")) as f:
            for line in f:
                if line.startswith(name + ":"):
                    return line.strip().split("=", 1)[1]
        return None

    def test_arguments_apply_to_a_folder_configured_before_and_go_when_dropped(self):
        self.configure()
        self.assertEqual(self.cache("TRUAV_WERROR"), "OFF")
        self.assertEqual(self.cache("CMAKE_BUILD_TYPE"), "Release")
        self.configure("-DTRUAV_WERROR=ON", "-DCMAKE_BUILD_TYPE=Debug")
        self.assertEqual(self.cache("TRUAV_WERROR"), "ON")
        self.assertEqual(self.cache("CMAKE_BUILD_TYPE"), "Debug")
        self.configure("-DTRUAV_SANITIZE:STRING=address")
        self.assertEqual(self.cache("TRUAV_WERROR"), "OFF")
        self.assertEqual(self.cache("CMAKE_BUILD_TYPE"), "Release")
        self.assertEqual(self.cache("TRUAV_SANITIZE"), "address")
        self.configure()
        self.assertEqual(self.cache("TRUAV_SANITIZE"), "")

    def test_same_arguments_leave_the_cache_alone(self):
        self.configure("-DTRUAV_WERROR=ON")
        cache = os.path.join(self.build, "CMakeCache.txt")
        before = os.stat(cache).st_mtime_ns
        self.configure("-DTRUAV_WERROR=ON")
        self.assertEqual(os.stat(cache).st_mtime_ns, before)

    def test_usage(self):
        r = subprocess.run([CONFIGURE, self.src], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("usage: deploy/configure.sh SRC BUILD", r.stderr)


if __name__ == "__main__":
    unittest.main()
