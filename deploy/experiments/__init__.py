"""The paper's experiments (Section 4, Figures 5-15) and the robustness stage, as plain Python:
plan (each mode's parameters; the trainings, evaluations and sweeps in order; the report's plots)
and claims (the claims the report judges). python3 -m experiments (deploy/experiments.sh) runs
them; the building blocks are in truavlib.
"""
