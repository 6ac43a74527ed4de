"""The experiment plan of deploy/experiments.sh (the paper's Section 4, Figures 5-15, and the
robustness stage): the parameters of each mode, the stages in the order they run (trainings, the
criterion scans, evaluations, the robustness sweeps), the report's grid plots and its sections.

MODES and SHARED are the parameters; build(P) writes the plan of the resolved parameters P with
the blocks of truavlib.plan. An evaluation's group and loop variables are how the report and the
claims (experiments.claims) find it.
"""
from truavlib.cases import TILT_SCHEDULES
from truavlib.plan import (FINAL, PID, Curve, Eval, Field, Kept, Mode, Plan, PlanError, Policy, Share,
                           Train, resolve)

PROPOSED = "configs/compare/proposed.pbtxt"
PAPER = "configs/paper.pbtxt"
METHODS = ["proposed", "standard", "a2c", "no_jitter", "truav"]

MODES = {
    "full": Mode(
        seeds=[1, 2, 3],
        episodes=1000,
        iterations=Field(PROPOSED, "dist.max_iterations"),
        checkpoints=[Kept(1), Share(1, 9), Share(1, 3), FINAL],
        paper_iterations=8000,
        paper_checkpoints=[500, 1500, 2500, 8000],
        default_iterations=Field("configs/default.pbtxt", "dist.max_iterations"),
        robust_iterations=Field("configs/robust.pbtxt", "dist.max_iterations"),
        mass_scales=["0.6", "0.7", "0.8", "0.9", "1.0", "1.05", "1.1", "1.15", "1.2", "1.3", "1.4"],
        wheelbase_scales=["0.3", "0.4", "0.5", "0.7", "0.85", "1.0", "1.15", "1.3", "1.5", "2.0"]),
    "quick": Mode(
        seeds=[1, 2],
        episodes=200,
        iterations=120,
        checkpoints=[Kept(1), Kept(2), Kept(4), FINAL],
        paper_iterations=60,
        paper_checkpoints=[20, 60],
        default_iterations=120,
        robust_iterations=50,
        mass_scales=["0.6", "0.8", "1.0", "1.1", "1.2", "1.4"],
        wheelbase_scales=["0.3", "0.5", "1.0", "1.5", "2.0"]),
}

# The parameters every mode shares.
SHARED = {
    "eval_seed": 0,
    "keep_every": Field(PROPOSED, "dist.keep_policy_every_iterations"),
    "methods": METHODS,
    "schedules": TILT_SCHEDULES,
    "paper_config": PAPER,
    "update_threads_max": 2,
    "first_domain": 40,
}

# The report's sections, in order (deploy/report.py writes each).
SECTIONS = ["config", "criterion", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "fig12", "fig13",
            "robustness"]

# Grid-plot panels: (steps_agg.csv signal, panel title).
STATE = [("vx", "u = vx (m/s)"), ("y", "y (m)"), ("z", "z (m)"), ("roll", "roll φ (°)"),
         ("pitch", "pitch θ (°)"), ("yaw", "yaw ψ (°)")]
THROTTLES = [("thr1", "throttle a1 (0..1)"), ("thr2", "throttle a2 (0..1)"),
             ("thr3", "throttle a3 (0..1)"), ("thr4", "throttle a4 (0..1)")]
ATTITUDE = [("roll", "roll φ (°)"), ("pitch", "pitch θ (°)"), ("yaw", "yaw ψ (°)")]
SPEED_PITCH_Z = [("vx", "u (m/s)"), ("pitch", "pitch θ (°)"), ("z", "z (m)")]

# The scales the report draws as curves (every evaluated one is in its tables).
MASS_CURVES = ["0.6", "0.8", "1.0", "1.1", "1.2", "1.4"]
WHEELBASE_CURVES = ["0.3", "0.5", "1.0", "1.5", "2.0"]


def params(mode, config_int):
    """The resolved parameters of `mode` ("full" or "quick"); config_int(config path, field)
    reads an integer field of a resolved config (truav-config)."""
    if mode not in MODES:
        raise PlanError(f"no mode {mode!r} (modes: {', '.join(MODES)})")
    return resolve(mode, MODES[mode], SHARED, config_int)


def build(P):
    """The plan of the resolved parameters P."""
    plan = Plan(P)
    s0 = P.seeds[0]

    # Every method and seed for P.iterations, and configs/paper.pbtxt itself once.
    method = {}
    for m in P.methods:
        for seed in P.seeds:
            method[m, seed] = Train(f"{m}_s{seed}", f"configs/compare/{m}.pbtxt", seed,
                                    P.iterations, total_iterations=P.iterations)
    paper = Train("paper_s1", PAPER, 1, P.paper_iterations,
                  dist={"envs_per_actor": 80, "keep_policy_every_iterations": P.paper_checkpoints[0]})
    plan.train(*method.values(), paper)

    for seed in P.seeds:
        plan.criterion(f"proposed_s{seed}, every kept policy ({P.episodes} episodes each)",
                       method["proposed", seed], PROPOSED, f"criterion_s{seed}.log")

    evals = [Eval("checkpoints", {"k": k}, f"checkpoints/iter_{k}", PROPOSED,
                  Policy(method["proposed", s0], k)) for k in P.checkpoints]
    evals += [Eval("paper_checkpoints", {"k": k}, f"paper_checkpoints/iter_{k}", PAPER,
                   Policy(paper, k)) for k in P.paper_checkpoints]
    plan.evaluate(f"fig6: proposed_s{s0} at iterations {spaced(P.checkpoints)}; paper_s1 at "
                  f"{spaced(P.paper_checkpoints)}", evals)

    evals = []
    for m in P.methods:
        for seed in P.seeds:
            evals.append(Eval("methods", {"method": m, "seed": seed}, f"methods/{m}_s{seed}",
                              f"configs/compare/{m}.pbtxt", Policy(method[m, seed])))
    evals.append(Eval("pid", {}, "methods/pid", PROPOSED, PID))
    plan.evaluate(f"fig7/8/13-15: {spaced(P.methods)} x seeds {spaced(P.seeds)} and PID", evals)

    for group, scales, flag, out, label in (
            ("mass", P.mass_scales, "--mass-scale", "mass/s{seed}/m{x}", "fig9: proposed, seeds "
             f"{spaced(P.seeds)}, mass x {spaced(P.mass_scales)}"),
            ("wheelbase", P.wheelbase_scales, "--wheelbase-scale", "wheelbase/s{seed}/w{x}",
             f"fig10-11: proposed, seeds {spaced(P.seeds)}, wheelbase x "
             f"{spaced(P.wheelbase_scales)}"),
            ("tilt", P.schedules, "--tilt-schedule", "tilt/s{seed}/{x}", "fig12: proposed, seeds "
             f"{spaced(P.seeds)}, tilt schedules {spaced(P.schedules)}")):
        evals = []
        for seed in P.seeds:
            for x in scales:
                evals.append(Eval(group, {"seed": seed, "x": x}, out.format(seed=seed, x=x),
                                  PROPOSED, Policy(method["proposed", seed]), [flag, str(x)]))
        plan.evaluate(label, evals)

    # The robustness stage: the default config per seed, the robust one fine-tuned from it.
    default = {s: Train(f"default_s{s}", "configs/default.pbtxt", s, P.default_iterations)
               for s in P.seeds}
    robust = {s: Train(f"robust_s{s}", "configs/robust.pbtxt", s, P.robust_iterations,
                       init_from=default[s]) for s in P.seeds}
    plan.train(*default.values(), *robust.values())
    plan.sweep("robustness: robust, default, paper's (proposed), PID on every case and sweep",
               "robustness", "robustness.log",
               [("robust", Policy(robust[s0])), ("default", Policy(default[s0])),
                ("paper", Policy(method["proposed", s0])), ("pid", PID)])
    for seed in P.seeds[1:]:
        plan.robustness_cases(f"robustness cases: robust_s{seed} (deploy/robustness.sh, 1000 "
                              "episodes per case)", f"robustness/robust_s{seed}",
                              Policy(robust[seed]), f"robustness_s{seed}.log", seed)

    # The report's grid plots.
    for name, group, ks, title in (
            ("fig6", "checkpoints", P.checkpoints, f"Fig. 6, proposed seed {s0}"),
            ("fig6_paper", "paper_checkpoints", P.paper_checkpoints, "Fig. 6, paper.pbtxt")):
        curves = [Curve(f"iter {k}", group, {"k": k}) for k in ks]
        plan.plot(f"{name}a_states.png", f"{title}: state", STATE, curves)
        plan.plot(f"{name}b_throttle.png", f"{title}: throttle", THROTTLES, curves, columns=4)

    def of(m):
        return {"method": m, "seed": s0}

    plan.plot("fig7_throttle.png", f"Fig. 7, seed {s0}", THROTTLES,
              [Curve("with jitter cost", "methods", of("proposed")),
               Curve("without jitter cost", "methods", of("no_jitter"))], columns=4)
    plan.plot("fig8_attitude.png", f"Fig. 8, seed {s0}", ATTITUDE,
              [Curve("with f(i)", "methods", of("no_jitter")),
               Curve("without f(i)", "methods", of("standard")),
               Curve("proposed (f + jitter cost)", "methods", of("proposed"))])
    plan.plot("fig9_mass_curves.png", f"Fig. 9, seed {s0}", SPEED_PITCH_Z,
              [Curve(f"mass x{x}", "mass", {"seed": s0, "x": x})
               for x in P.mass_scales if x in MASS_CURVES])
    wheelbase = [Curve(f"wheelbase x{x}", "wheelbase", {"seed": s0, "x": x})
                 for x in P.wheelbase_scales if x in WHEELBASE_CURVES]
    plan.plot("fig10_wheelbase_curves.png", f"Fig. 10, seed {s0}", SPEED_PITCH_Z, wheelbase)
    plan.plot("fig11_wheelbase_throttle.png", f"Fig. 11, seed {s0}", THROTTLES, wheelbase,
              columns=4)
    plan.plot("fig12_tilt.png", f"Fig. 12, seed {s0}", STATE,
              [Curve(x, "tilt", {"seed": s0, "x": x}) for x in P.schedules])
    plan.plot("fig14_throttle.png", f"Fig. 14, seed {s0} (PID: baseline)", THROTTLES,
              [Curve(m, "methods", of(m)) for m in ("proposed", "standard", "a2c")]
              + [Curve("pid", "pid", {})], columns=4)
    plan.sections = list(SECTIONS)
    return plan


def spaced(items):
    """A list as its items separated by spaces (as the progress lines print them)."""
    return " ".join(str(x) for x in items)
