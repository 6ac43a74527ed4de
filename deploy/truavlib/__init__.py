"""truav's experiment pipeline as a small library (deploy/experiments.py, deploy/report.py).

tools     find the C++ programs in a build directory, read config fields with truav-config
plan      the experiment plan (deploy/experiments/plan.json): validated and expanded per mode
claims    the claims table (deploy/experiments/claims.json) and how each is judged
stats     means, spreads, seed-spread comparisons and the verdict rules
evaldata  reading truav-eval outputs and learner metrics.csv
"""
