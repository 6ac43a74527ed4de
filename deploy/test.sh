#!/usr/bin/env bash
# Installs what is missing, builds (Release, build/), and runs every test through ctest.
# Usage: deploy/test.sh [--sanitize address,undefined | --sanitize thread | --coverage]
#        [extra ctest arguments, e.g. -R Config]
# --sanitize builds with those sanitizers into build-<name>/ (RelWithDebInfo) and runs the suite
# there; any report fails the test that caused it.
# --coverage builds with gcov counters into build-coverage/ (-O1), runs the suite there and
# prints line and branch coverage per source folder (lcov); the HTML report goes to
# build-coverage/coverage/index.html.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TIMEOUT=600
COVERAGE=0
if [[ "${1:-}" == "--coverage" ]]; then
  COVERAGE=1
  export TRUAV_BUILD_DIR="$ROOT/build-coverage"
  export TRUAV_CMAKE_ARGS="-DTRUAV_COVERAGE=ON -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O1"
  export TRUAV_EXTRA_PACKAGES="lcov"
  TIMEOUT=3000
  shift
  # Counters of an earlier run would add up with this one's.
  if [[ -d "$TRUAV_BUILD_DIR" ]]; then find "$TRUAV_BUILD_DIR" -name '*.gcda' -delete; fi
elif [[ "${1:-}" == "--sanitize" ]]; then
  if [[ -z "${2:-}" ]]; then
    echo "deploy/test.sh: --sanitize needs a list, e.g. address,undefined or thread" >&2
    exit 2
  fi
  case "$2" in
    address,undefined|undefined,address|address|undefined|thread) ;;
    *) echo "deploy/test.sh: --sanitize $2: use address,undefined or thread" >&2; exit 2 ;;
  esac
  export TRUAV_BUILD_DIR="$ROOT/build-${2//,/-}"
  export TRUAV_CMAKE_ARGS="-DTRUAV_SANITIZE=$2 -DCMAKE_BUILD_TYPE=RelWithDebInfo"
  # Fail on the first report, with a stack; the suite's own timeouts still apply.
  export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/deploy/tsan.supp"
  export LSAN_OPTIONS="suppressions=$ROOT/deploy/lsan.supp"
  # Instrumented code runs about 10x slower: the learning test trains for minutes. The
  # multi-host scripts multiply their own time bounds by TRUAV_TIME_SCALE.
  TIMEOUT=3000
  if [[ "$2" == thread ]]; then export TRUAV_TIME_SCALE=10; else export TRUAV_TIME_SCALE=4; fi
  shift 2
fi
source "$ROOT/deploy/setup.sh"
cd "$ROOT"
# Every test writes only below TMPDIR, in a directory of its own that it removes. The suite gets
# a fresh TMPDIR, and anything left in it, or new in the checkout, afterwards fails the run.
SUITE_TMP="$(mktemp -d "${TMPDIR:-/tmp}/truav-suite.XXXXXX")"
trap 'rm -rf "$SUITE_TMP"' EXIT
# (new files: untracked and ignored ones, outside the build folders; edits to tracked files are
# left out, so that editing while the suite runs does not fail it)
tree_state() {
  git -C "$ROOT" status --porcelain --ignored --untracked-files=all -- . ':(exclude)build' \
    ':(exclude)build-*' 2>/dev/null | grep -E '^(\?\?|!!) ' || true
}
BEFORE="$(tree_state)"
# Tests that start DDS participants use their own domain ids and run tags; two at a time is
# what a 2-core machine carries without timing out.
rc=0
TMPDIR="$SUITE_TMP" ctest --test-dir "${TRUAV_BUILD_DIR:-$ROOT/build}" --output-on-failure \
  --timeout "$TIMEOUT" -j 2 "$@" || rc=$?
if [[ -n "$(ls -A "$SUITE_TMP")" ]]; then
  echo "deploy/test.sh: the tests left files in their temporary directory $SUITE_TMP:" >&2
  (cd "$SUITE_TMP" && find . -maxdepth 2 | sort | head -50) >&2
  rc=1
fi
AFTER="$(tree_state)"
if [[ "$BEFORE" != "$AFTER" ]]; then
  echo "deploy/test.sh: the tests left files in the checkout:" >&2
  diff <(echo "$BEFORE") <(echo "$AFTER") >&2 || true
  rc=1
fi
if [[ "$COVERAGE" == 1 ]]; then
  "$ROOT/deploy/coverage_report.sh" "$TRUAV_BUILD_DIR" || rc=1
fi
exit "$rc"
