#!/usr/bin/env bash
# truav: the paper's experiments (Section 4, Figures 5-15) and the robustness stage, reproduced end
# to end. What runs is plain Python: deploy/experiments/plan.py (trainings, evaluations, sweeps,
# plots) and deploy/experiments/claims.py (the claims the report judges); the package
# deploy/experiments (python3 -m experiments) drives the C++ programs (truav-launch, truav-eval,
# truav-config --get) through them, then deploy/report.py writes DIR/report.md, DIR/plots/*.png and
# DIR/data/.
#
# Usage: deploy/experiments.sh [--quick] [--out DIR] [--keep-steps] [--build-dir DIR]
#   --quick       the plan's quick mode (2 seeds, 120 iterations, 200 evaluation episodes, fewer
#                 scales): the whole pipeline in minutes, for checking
#   --out DIR     output directory (default runs/experiments, or runs/experiments-quick with
#                 --quick)
#   --keep-steps  also write every evaluation's full steps.csv (about 50 MB per 1000 episodes);
#                 truav-eval always writes finals.csv and steps_agg.csv, which the report reads
#   --build-dir   where the C++ programs are built (default build/)
#
# What the plan runs (trainings one at a time, each with its own DDS domain and tag):
#   training  configs/compare/{proposed,standard,a2c,no_jitter,truav}.pbtxt x the seeds, each for
#             default.pbtxt's dist.max_iterations (read with truav-config), as deploy/run.sh trains
#             (the proposed runs keep their policy every dist.keep_policy_every_iterations); and
#             configs/paper.pbtxt itself once, to the paper's 8000 iterations (quick mode: 60)
#   Fig. 5    training curves of every run; criterion: every kept policy of every proposed seed
#             (deploy/criterion.py), the training time to the success bar
#   Fig. 6    kept policies of proposed seed 1 and of the paper run
#   Fig. 7-8, 13-15  every method and seed and the PID baseline, from the same initial states
#   Fig. 9-12 mass, wheelbase and tilt-schedule sweeps of every seed's proposed policy
#   robustness configs/default.pbtxt trained per seed and configs/robust.pbtxt fine-tuned from it
#             (truav-launch --init-from), then deploy/robustness_sweep.py (robust,
#             default, paper's and PID controllers on every robustness case of
#             deploy/truavlib/cases.py, swept to where each breaks) and deploy/robustness.sh for
#             the other robust seeds
# Resumable: rerun the same command; finished trainings and evaluations are skipped, an
# interrupted training resumes from its checkpoint. Timings: docs/results.md.
set -euo pipefail
DEPLOY="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# The pipeline runs as a package of deploy/, without writing bytecode into the checkout.
PYTHONPATH="$DEPLOY${PYTHONPATH:+:$PYTHONPATH}" exec /usr/bin/python3 -B -m experiments "$@"
