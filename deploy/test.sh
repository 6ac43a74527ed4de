#!/usr/bin/env bash
# Installs what is missing, builds (Release, build/), and runs every test through ctest.
# Usage: deploy/test.sh [extra ctest arguments, e.g. -R Config]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/deploy/setup.sh"
cd "$ROOT"
# Tests that start DDS participants use their own domain ids and run tags; two at a time is
# what a 2-core machine carries without timing out.
ctest --test-dir "$ROOT/build" --output-on-failure --timeout 600 -j 2 "$@"
