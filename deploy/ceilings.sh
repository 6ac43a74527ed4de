#!/usr/bin/env bash
# Measures each robustness case's ceiling, the share of its starts that can be flown at all
# (deploy/robustness_ceilings.py says how; docs/robustness.md what it is for), and prints them.
# Usage: deploy/ceilings.sh OUT_DIR --policy FILE [--seed N] [--episodes N] [--jobs N]
#                           [--case NAME]... [--build-dir DIR]
# Resumable: rerun the same command and the finished cases are read back.
set -euo pipefail
DEPLOY="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PYTHONPATH="$DEPLOY${PYTHONPATH:+:$PYTHONPATH}" exec /usr/bin/python3 -B -m robustness_ceilings "$@"
