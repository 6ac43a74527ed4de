#!/usr/bin/env bash
# Installs what is missing, builds (Release, build/), and runs every test through ctest.
# Usage: deploy/test.sh [--sanitize address,undefined | --sanitize thread] [extra ctest arguments,
#        e.g. -R Config]
# --sanitize builds with those sanitizers into build-<name>/ (RelWithDebInfo) and runs the suite
# there; any report fails the test that caused it.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TIMEOUT=600
if [[ "${1:-}" == "--sanitize" ]]; then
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
  # Instrumented code runs about 10x slower: the learning test trains for minutes.
  TIMEOUT=3000
  shift 2
fi
source "$ROOT/deploy/setup.sh"
cd "$ROOT"
# Tests that start DDS participants use their own domain ids and run tags; two at a time is
# what a 2-core machine carries without timing out.
ctest --test-dir "${TRUAV_BUILD_DIR:-$ROOT/build}" --output-on-failure --timeout "$TIMEOUT" -j 2 "$@"
