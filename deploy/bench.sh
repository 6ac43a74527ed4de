#!/usr/bin/env bash
# Builds (as deploy/test.sh does) and runs every Google Benchmark program, each pinned to one
# core, printing their tables. Usage: deploy/bench.sh [extra Google Benchmark flags]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/deploy/setup.sh"
cd "$ROOT"
for bench in truav_env_bench truav_learner_bench truav_dds_bench truav_export_bench; do
  echo "== $bench"
  taskset -c 0 "$ROOT/build/bin/$bench" "$@"
done
