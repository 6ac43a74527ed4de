"""The library of truav's deploy/ tools and experiment pipeline (deploy/experiments, deploy/report.py
and the robustness scripts), run as modules of deploy/ (PYTHONPATH=deploy python3 -m ...).

tools     find the C++ programs in a build directory, read config fields with truav-config
plan      the building blocks of the experiment plan (deploy/experiments/plan.py): parameters,
          trainings, stages, plots, and the plan's checks and look-ups
claims    the kinds of claim (deploy/experiments/claims.py holds the table) and how each is judged
cases     the robustness cases and their bar, the one list
stats     means, spreads, seed-spread comparisons and the verdict rules
evaldata  reading truav-eval outputs and learner metrics.csv
"""
