"""Plots and report.md from the outputs of deploy/experiments.sh (paper Section 4).

Usage (PYTHONPATH=deploy, as experiments.sh runs it):
  python3 -m report OUT_DIR [--build-dir DIR]   (OUT_DIR: the --out of experiments.sh)

Reads OUT_DIR/experiments.json (the resolved parameters of the run, from which it builds the plan
of deploy/experiments/plan.py again), the claims table (deploy/experiments/claims.py),
OUT_DIR/train/*/metrics.csv, OUT_DIR/eval/**/{summary.json,
steps_agg.csv,finals.csv} and OUT_DIR/robustness/; reads the trained configs' fields with
truav-config (found in --build-dir, default build/). Writes OUT_DIR/plots/*.png, OUT_DIR/data/*.csv
and data/verdicts.json (the numbers behind each plot, table and verdict) and OUT_DIR/report.md.
A missing or malformed input stops it with an error naming the file.

Verdict rules: deploy/truavlib/stats.py and deploy/truavlib/claims.py (the seed rule is stated in
the report too); the claims and their thresholds: the claims table.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib
import numpy as np
from matplotlib import pyplot as plt

from experiments import claims as experiment_claims
from experiments import plan as experiment_plan
from truavlib import stats, tools
from truavlib.claims import ClaimsError, Seeds
from truavlib.evaldata import (METRICS, METRICS_NEED, DataError, Eval, read_json, read_metrics,
                               read_table)
from truavlib.plan import Params, PlanError, RobustnessCases, Sweep

matplotlib.use("Agg")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ReportError = DataError


class Context:
    """Everything a report section reads and writes: the run's parameters (P), its plan, the
    claims, the output directory and the report being built (lines, verdicts)."""

    def __init__(self, out, params, plan, claims, build_dir):
        self.out, self.P, self.plan, self.claims, self.build_dir = out, params, plan, claims, build_dir
        self.lines, self.verdicts = [], []
        self._blank_pending = False
        self._evals = {}

    # ------------------------------------------------------------ markdown
    def md(self, s=""):
        # A blank line ends a verdict list before anything else follows it.
        if self._blank_pending and not s.startswith("- **"):
            self.lines.append("")
        self._blank_pending = False
        self.lines.append(s)

    def table(self, header, rows):
        self.md("| " + " | ".join(cell(x) for x in header) + " |")
        self.md("|" + "---|" * len(header))
        for r in rows:
            self.md("| " + " | ".join(cell(x) for x in r) + " |")
        self.md()

    def quote(self, s):
        self.md("> Paper: " + s)
        self.md()

    def verdict(self, figure, claim, v, evidence):
        self.verdicts.append((figure, claim, v, evidence))
        self.md(f"- **{v}** — {claim} ({evidence})")
        self._blank_pending = True

    def rule_text(self, section):
        text = self.claims.rule_text(section)
        if text:
            self.md(text)
            self.md()

    # ------------------------------------------------------------ outputs
    def savefig(self, fig, name):
        os.makedirs(os.path.join(self.out, "plots"), exist_ok=True)
        fig.savefig(os.path.join(self.out, "plots", name), dpi=110, bbox_inches="tight")
        plt.close(fig)
        self.md(f"![{name}](plots/{name})")
        self.md()

    def write_data(self, name, rows, header):
        os.makedirs(os.path.join(self.out, "data"), exist_ok=True)
        with open(os.path.join(self.out, "data", name), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            for r in rows:
                w.writerow([f"{x:.6g}" if isinstance(x, float) else x for x in r])

    # ------------------------------------------------------------ inputs
    def ev(self, group, **given):
        """The evaluation of plan group `group` with its loop variables `given`."""
        d = self.plan.eval_dir(self.out, group, given)
        if d not in self._evals:
            self._evals[d] = Eval(d)
        return self._evals[d]

    def seed_evals(self, g):
        """One evaluation per training seed of a claim's Group."""
        return [self.ev(g.name, seed=s, **g.given) for s in self.P.seeds]

    def metrics(self, run, need=METRICS_NEED):
        return read_metrics(os.path.join(self.out, "train", run, "metrics.csv"), need)

    # ------------------------------------------------------------ claims
    def judge(self, section, values=None, per_item=None):
        """Judges the claims of `section` in the table's order: seeds claims from their groups,
        threshold claims from `values` (or per_item[x] for a claim of item x)."""
        for c in self.claims.of_section(section):
            if isinstance(c, Seeds):
                label, f = METRICS[c.metric]
                try:
                    a_ev, b_ev = self.seed_evals(c.a), self.seed_evals(c.b)
                except PlanError as e:
                    raise ReportError(f"{self.claims.name}: {c.id}: {e}") from None
                a, b = [f(e) for e in a_ev], [f(e) for e in b_ev]
                gate_values = None
                if c.gate is not None:
                    g = METRICS[c.gate.metric][1]
                    gate_values = [g(e) for e in (a_ev if c.gate.side == "a" else b_ev)]
                text, v, evidence = self.claims.judge_seeds(c, a, b, gate_values, label)
            elif getattr(c, "item", None) is not None:
                if per_item is None or c.item not in per_item:
                    raise ReportError(f"{self.claims.name}: {c.id}: section {section} computed no "
                                      f"values for {c.item!r}")
                text, v, evidence = self.claims.judge_threshold(c, dict(per_item[c.item], x=c.item))
            else:
                text, v, evidence = self.claims.judge_threshold(c, values or {})
            self.verdict(c.figure, text, v, evidence)

    # ------------------------------------------------------------ plots
    def grid_plot(self, name):
        """A grid plot of the plan's "plots": per panel a signal's mean ± std over the episodes
        still flying, one curve per evaluation."""
        p = self.plan.plot_named(name)
        evals = [(c.label, self.ev(c.group, **c.given)) for c in p.curves]
        grid(self, evals, p.signals, name, p.title, p.columns)


def cell(x):
    return str(x).replace("|", "\\|")


def band(ax, e, sig, label):
    st = e.agg["step"]
    m = e.agg["n"] > 0
    for q in ("mean", "std"):
        if f"{sig}_{q}" not in e.agg:
            raise ReportError(f"{e.dir}/steps_agg.csv: column {sig}_{q!r} missing")
    mean, std = e.agg[f"{sig}_mean"][m], e.agg[f"{sig}_std"][m]
    line, = ax.plot(st[m], mean, label=label, lw=1.3)
    ax.fill_between(st[m], mean - std, mean + std, color=line.get_color(), alpha=0.15)


def grid(ctx, evals, signals, name, title, ncols=3):
    n = len(signals)
    rows = (n + ncols - 1) // ncols
    fig, axs = plt.subplots(rows, ncols, figsize=(4.2 * ncols, 3.0 * rows), squeeze=False)
    for ax, (sig, lab) in zip(axs.flat, signals):
        for label, e in evals:
            band(ax, e, sig, label)
        ax.set_title(lab, fontsize=9)
        ax.set_xlabel("step", fontsize=8)
        ax.grid(alpha=0.3)
    for ax in list(axs.flat)[n:]:
        ax.axis("off")
    axs.flat[0].legend(fontsize=7)
    fig.suptitle(title + "  (mean ± std over episodes still flying)", fontsize=10)
    fig.tight_layout()
    ctx.savefig(fig, name)


ms = stats.mean_spread


def mean_of(es, f):
    return stats.mean([f(e) for e in es])


# ---------------------------------------------------------------- sections
CONFIG_FIELDS = ["learn.algorithm", "sim.reward.variant", "sim.reward.c_da", "learn.learning_rate",
                 "learn.anneal_learning_rate", "learn.num_envs", "learn.epochs", "learn.gamma",
                 "learn.clip_range", "dist.train_episode_steps"]


def config_section(ctx):
    P = ctx.P
    md = ctx.md
    md("## Configuration and seeds")
    md()
    md(f"- Mode: **{P.mode}**. Training runs: {P.iterations} iterations each, learner seeds "
       f"{P.seeds} (learn.seed). Evaluations: {P.episodes} episodes from Table 2's random "
       f"initial states, truav-eval --seed {P.eval_seed} (the same initial states for every "
       f"controller).")
    md("- Methods are compared on **default.pbtxt's hyperparameters** (configs/compare/*.pbtxt), not "
       "Table 3's: its learning rate of 1e-5 needs thousands of iterations (too slow for this machine). "
       "Every method gets the same hyperparameters; only the reward (standard, no_jitter) or the "
       "update rule (a2c) differs.")
    length = ("to the paper's 8000 iterations" if P.paper_iterations >= 8000 else
              f"**capped at {P.paper_iterations} of the paper's 8000 iterations**")
    md(f"- configs/paper.pbtxt itself (Table 3 exactly) is run once, seed 1, {length} "
       "(dist.max_iterations; "
       "dist.envs_per_actor 80 so one actor fills a batch).")
    md("- Fig. 6 checkpoints and the time to the success bar: the proposed runs keep their policy "
       "every dist.keep_policy_every_iterations (train/<run>/policies/), in one uninterrupted run "
       "each, exactly as deploy/run.sh trains.")
    md()
    rows = []
    for m in P.methods + ["paper"]:
        cfg = P.method_configs.get(m, P.paper_config)
        run = "paper_s1" if m == "paper" else f"{m}_s{P.seeds[0]}"
        p = os.path.join(ctx.out, "train", run, "config.pbtxt")
        if not os.path.isfile(p):
            raise ReportError(f"{p}: missing (the launcher writes each run's merged config there)")
        try:
            g = dict(zip(CONFIG_FIELDS, tools.config_get(ctx.build_dir, p, CONFIG_FIELDS)))
        except tools.ToolError as e:
            raise ReportError(str(e)) from None
        rows.append([m, cfg, g["learn.algorithm"].replace("ALGORITHM_", ""),
                     g["sim.reward.variant"].replace("REWARD_", ""), g["sim.reward.c_da"],
                     g["learn.learning_rate"], g["learn.anneal_learning_rate"], g["learn.num_envs"],
                     g["learn.epochs"], g["learn.gamma"], g["learn.clip_range"],
                     g["dist.train_episode_steps"]])
    ctx.table(["run", "config", "algorithm", "reward", "c_da", "lr", "anneal", "envs", "epochs",
               "gamma", "clip", "train episode steps (0: 200)"], rows)
    md("Merged configs: train/<run>/config.pbtxt; generated overrides: configs/.")
    md()
    k = ctx.claims.standard_errors
    times = "twice" if k == 2 else f"{k:g} times"
    md(f"**Verdict rule.** A claim \"A < B\" over training seeds is SUPPORTED when the difference "
       f"of the seed means has the claimed sign and exceeds {times} its standard error "
       f"(sqrt(s_A²/n_A + s_B²/n_B)); CONTRADICTED when it has the opposite sign beyond {times} the "
       "standard error; INCONCLUSIVE otherwise. With one seed there is no spread and the verdict "
       "is the sign alone (\"1 seed\"). Single-policy claims use the threshold stated with them.")
    md()


def criterion_bar(ctx):
    """(min success, max mean |final angle| in deg): the bar deploy/criterion.py judged every
    proposed run by, as its criterion.json states it (one bar for all seeds)."""
    bars = {}
    for s in ctx.P.seeds:
        path = os.path.join(ctx.out, "train", f"proposed_s{s}", "criterion", "criterion.json")
        bar = read_json(path).get("bar")
        if not isinstance(bar, dict) or "min_success_rate" not in bar or \
                "max_mean_abs_final_angle_deg" not in bar:
            raise ReportError(f"{path}: 'bar' with min_success_rate and "
                              "max_mean_abs_final_angle_deg missing")
        bars[path] = (bar["min_success_rate"], bar["max_mean_abs_final_angle_deg"])
    if len(set(bars.values())) != 1:
        raise ReportError("the proposed runs were judged by different bars: " +
                          "; ".join(f"{p}: {b}" for p, b in bars.items()))
    return next(iter(bars.values()))


def criterion_section(ctx):
    P, md = ctx.P, ctx.md
    min_success, max_deg = criterion_bar(ctx)
    md("## The trained controller: time to the success bar")
    md()
    md(f"Bar: at least {100 * min_success:g} % of the evaluation episodes succeed under the "
       "config's criterion, and the mean absolute final roll, pitch and yaw are each below "
       f"{max_deg:g}°. Every policy each proposed "
       "run kept was evaluated over the same episodes (deploy/criterion.py); the training time is "
       "the learner's wall time up to that iteration over every learner process of the run "
       "(metrics.csv's training_time_s; learner plus one actor on this machine).")
    md()
    rows, curves = [], []
    for s in P.seeds:
        d = os.path.join(ctx.out, "train", f"proposed_s{s}", "criterion")
        a = read_json(os.path.join(d, "criterion.json"))
        c = read_table(os.path.join(d, "criterion.csv"),
                       need=("iteration", "training_time_s", "success_rate", "roll", "pitch", "yaw",
                             "speed"))
        curves.append((s, c))
        if "final" not in a or "first_meeting" not in a:
            raise ReportError(f"{os.path.join(d, 'criterion.json')}: 'final' or 'first_meeting' missing")
        f, fin = a["first_meeting"], a["final"]
        rows.append([s, f"{f['training_time_s']:.0f} s (iteration {f['iteration']})" if f else "not met",
                     f"{100 * fin['success_rate']:.1f} %",
                     f"{fin['roll']:.2f} / {fin['pitch']:.2f} / {fin['yaw']:.2f}",
                     "yes" if fin["meets"] else "no"])
    ctx.table(["seed", "bar first met", "final: success", "final: mean abs roll / pitch / yaw (°)",
               "final meets bar"], rows)
    met = [r for r in rows if r[1] != "not met"]
    md(f"{len(met)} of {len(rows)} seeds met the bar during training; "
       f"{sum(r[4] == 'yes' for r in rows)} of {len(rows)} final policies meet it.")
    md()
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 3.8))
    for s, c in curves:
        t = c["training_time_s"]
        a1.plot(t, 100 * c["success_rate"], label=f"seed {s}", lw=1.2)
        worst = np.max(np.vstack([c[k] for k in ("roll", "pitch", "yaw")]), axis=0)
        a2.plot(t, worst, label=f"seed {s}", lw=1.2)
        a3.plot(t, c["speed"], label=f"seed {s}", lw=1.2)
    a1.axhline(100 * min_success, color="k", ls="--", lw=0.8)
    a1.set_ylim(0, 100.5)
    a1.set_ylabel("success (%)")
    a2.axhline(max_deg, color="k", ls="--", lw=0.8)
    a2.set_ylim(0, 8)
    a2.set_ylabel("largest mean |final roll|, |pitch|, |yaw| (°)")
    a3.axhline(10, color="k", ls="--", lw=0.8)
    a3.set_ylabel("mean final speed (m/s; target 10)")
    for a in (a1, a2, a3):
        a.set_xlabel("training time (s, every learner process)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"Kept policies of the proposed runs, {P.episodes} episodes each (bar dashed)")
    fig.tight_layout()
    ctx.savefig(fig, "criterion.png")


def fig5(ctx):
    P, md = ctx.P, ctx.md
    par = ctx.claims.section_params("fig5")
    survive, share = par["survive_bar"], par["last_share"]
    md("## Fig. 5 — Convergence")
    md()
    ctx.quote("\"After 1500 iterations, the RL controller can keep the tilt-rotor UAV from falling "
              "during the transition process as shown in Figure 5b. Figure 5a shows that the maximum "
              "reward is reached after 5000 iterations.\"")
    fig, axs = plt.subplots(2, 2, figsize=(11, 7))
    data, rows, surv_it = [], [], {}
    for m in P.methods:
        its, rets, lens = [], [], []
        for s in P.seeds:
            t = ctx.metrics(f"{m}_s{s}")
            for i in range(len(t["iteration"])):
                data.append([m, s, int(t["iteration"][i]), t["return_mean"][i],
                             t["episode_length_mean"][i], t["survival_rate"][i]])
            its.append(t["iteration"]), rets.append(t["return_mean"]), lens.append(t["episode_length_mean"])
            surv_it.setdefault(m, []).append(stats.first_reaching(t["iteration"], t["survival_rate"], survive))
        n = min(len(x) for x in its)
        it = its[0][:n]
        R = np.array([r[:n] for r in rets])
        L = np.array([x[:n] for x in lens])
        for ax, Y in ((axs[0, 0], R), (axs[0, 1], L)):
            line, = ax.plot(it, Y.mean(0), label=m, lw=1.2)
            ax.fill_between(it, Y.min(0), Y.max(0), color=line.get_color(), alpha=0.2)
        hits = [x for x in surv_it[m] if not math.isnan(x)]
        rows.append([m, len(P.seeds), ms([stats.last_share(r, share) for r in R]),
                     ms([stats.last_share(x, share) for x in L]),
                     (ms(hits) + (f" ({len(hits)} of {len(surv_it[m])} seeds)"
                                  if len(hits) < len(surv_it[m]) else "")) if hits else "never"])
    paper = ctx.metrics("paper_s1")
    for i in range(len(paper["iteration"])):
        data.append(["paper", 1, int(paper["iteration"][i]), paper["return_mean"][i],
                     paper["episode_length_mean"][i], paper["survival_rate"][i]])
    axs[1, 0].plot(paper["iteration"], paper["return_mean"], color="k", lw=1)
    axs[1, 1].plot(paper["iteration"], paper["episode_length_mean"], color="k", lw=1)
    for ax, t in zip(axs.flat, ["(a) mean return, compare/* (band: seed min-max)",
                                "(b) mean episode length, compare/*",
                                f"(a) mean return, paper.pbtxt ({P.paper_iterations} iterations)",
                                "(b) mean episode length, paper.pbtxt"]):
        ax.set_title(t, fontsize=9)
        ax.set_xlabel("iteration")
        ax.grid(alpha=0.3)
    axs[0, 0].legend(fontsize=8)
    fig.tight_layout()
    ctx.write_data("fig5_convergence.csv", data,
                   ["run", "seed", "iteration", "return_mean", "episode_length_mean", "survival_rate"])
    ctx.savefig(fig, "fig5_convergence.png")
    surv_it["paper"] = [stats.first_reaching(paper["iteration"], paper["survival_rate"], survive)]
    rows.append(["paper.pbtxt", 1, ms([stats.last_share(paper["return_mean"], share)]),
                 ms([stats.last_share(paper["episode_length_mean"], share)]),
                 "never" if math.isnan(surv_it["paper"][0]) else ms(surv_it["paper"])])
    ctx.table(["run", "seeds", f"return (last {100 * share:g} %)",
               f"episode length (last {100 * share:g} %)",
               f"first iteration with ≥ {100 * survive:.1f} % of its episodes surviving"], rows)
    md(f"Rule: \"keeps the UAV from falling\" = at least {100 * survive:.1f} % of the training "
       f"episodes that end in an iteration survive to the training episode length (200 steps, or "
       f"dist.train_episode_steps: 300 for compare/*), over the last {100 * share:g} % of "
       "iterations, for every seed. Episode lengths are not comparable between the two: compare/* "
       "train on 300-step episodes, paper.pbtxt on 200.")
    md()
    shares = [stats.last_share(ctx.metrics(f"proposed_s{s}")["survival_rate"], share) for s in P.seeds]
    last = int(paper["iteration"][-1])
    at = ctx.claims.param("fig5_paper_1500", "iteration")
    share_at = None
    if last >= at:
        i = int(np.searchsorted(paper["iteration"], at))
        share_at = float(paper["survival_rate"][max(0, i - 10):i + 1].mean())
    at_max, held = stats.plateau(paper["iteration"], paper["return_mean"],
                                 ctx.claims.param("fig5_paper_max_reward", "window"),
                                 ctx.claims.param("fig5_paper_max_reward", "within"), share)
    ctx.judge("fig5", {
        "min_surviving_share": min(shares), "shares": str(['%.3f' % x for x in shares]),
        "first": ms(surv_it["proposed"]), "last_iteration": last, "share_at_iteration": share_at,
        "last_length": float(paper["episode_length_mean"][-1]),
        "last_share": float(paper["survival_rate"][-1]),
        "max_reward_iteration": at_max, "max_reward_held": held})


def ckpt_table(ctx, group, run_label, ckpts, title, fname):
    ctx.grid_plot(f"{fname}a_states.png")
    ctx.grid_plot(f"{fname}b_throttle.png")
    evals = [(f"iter {k}", ctx.ev(group, k=k)) for k in ckpts]
    rows, data = [], []
    for (lab, e), k in zip(evals, ckpts):
        rows.append([k, f"{e.survival:.3f}", f"{e.success:.3f}", f"{e.abs_final('roll'):.2f}",
                     f"{e.abs_final('pitch'):.2f}", f"{e.abs_final('yaw'):.2f}",
                     f"{e.final('vx_m_s'):.2f}", f"{e.energy:.3f}", f"{e.jitter:.4f}"])
        data.append([run_label, k, e.survival, e.success, e.abs_final("roll"), e.abs_final("pitch"),
                     e.abs_final("yaw"), e.final("vx_m_s"), e.energy, e.jitter])
    hdr = ["iteration", "survival (200 steps)", "success", "|roll| end (°)", "|pitch| end (°)",
           "|yaw| end (°)", "vx end (m/s)", "mean throttle", "jitter |Δthr|/step"]
    ctx.table(hdr, rows)
    return evals, data


def fig6(ctx):
    P, md = ctx.P, ctx.md
    md("## Fig. 6 — Behaviour at several training checkpoints")
    md()
    ctx.quote("\"The agent cannot complete the transition when the network is trained in 500 "
              "iterations, because it could fall at about 150 steps. After 1500 iterations, the TRUAV "
              "can complete the transition process [...] However, the attitude control ability for "
              "roll and yaw is poor. [...] After 8000 iterations, the performance of the attitude "
              "controller is improved significantly [...] The attitude angle is around the desired "
              "value, at the end of the transition process. And [...] the RL controller consumes less "
              "energy during the transition.\"")
    s = P.seeds[0]
    md(f"### proposed, seed {s} (default hyperparameters), iterations {P.checkpoints}")
    md()
    evals, data = ckpt_table(ctx, "checkpoints", f"proposed_s{s}", P.checkpoints,
                             f"Fig. 6, proposed seed {s}", "fig6")
    md(f"### paper.pbtxt (Table 3), iterations {P.paper_checkpoints}")
    md()
    pev, pdata = ckpt_table(ctx, "paper_checkpoints", "paper_s1", P.paper_checkpoints,
                            "Fig. 6, paper.pbtxt", "fig6_paper")
    ctx.write_data("fig6_checkpoints.csv", data + pdata,
                   ["run", "iteration", "survival", "success", "abs_roll_end_deg", "abs_pitch_end_deg",
                    "abs_yaw_end_deg", "vx_end_m_s", "mean_throttle", "jitter"])
    ctx.rule_text("fig6")
    flying = ctx.claims.section_params("fig6")["flying_survival"]
    first, last = evals[0][1], evals[-1][1]
    mid = [e for _, e in evals[:-1] if e.survival >= flying]
    ctx.judge("fig6", {
        "first_iteration": P.checkpoints[0], "first_survival": first.survival,
        "first_length": float(first.fin["steps"].mean()), "last_survival": last.survival,
        "last_attitude": last.att,
        "last_minus_best_earlier_attitude": last.att - min(e.att for e in mid) if mid else -math.inf,
        "attitudes": ", ".join("%.2f°" % e.att for _, e in evals), "checkpoints": str(P.checkpoints),
        "earlier_flying": len(mid),
        "last_minus_least_earlier_energy": last.energy - min(e.energy for e in mid) if mid else None,
        "energies": ", ".join("%.3f" % e.energy for _, e in evals)})
    pl = pev[-1][1]
    md(f"paper.pbtxt at iteration {P.paper_checkpoints[-1]}: survival {pl.survival:.3f}, success "
       f"{pl.success:.3f}, attitude error {pl.att:.2f}° (the paper's 500/1500 claims: see Fig. 5).")
    md()


def method_evals(ctx, m):
    return [ctx.ev("methods", method=m, seed=s) for s in ctx.P.seeds]


def fig7(ctx):
    P, md = ctx.P, ctx.md
    md("## Fig. 7 — Jitter cost on/off")
    md()
    ctx.quote("\"The improved reward function results in lower output and a narrower variance band at "
              "the end of the transition process for the front motors a1 and a2. The RL controller "
              "outputs of the rear two motors a3 and a4 have a narrower variance band and "
              "significantly less oscillation in output at 100–150 steps.\"")
    md("With jitter cost: compare/proposed. Without: compare/no_jitter (c_da = 0, f(i_t) kept).")
    md()
    ctx.grid_plot("fig7_throttle.png")
    on, off = method_evals(ctx, "proposed"), method_evals(ctx, "no_jitter")
    rows, data = [], []
    for c in ctx.claims.of_section("fig7"):  # the quantities the claims are judged on
        if not isinstance(c, Seeds):
            continue
        name, f = METRICS[c.metric]
        a, b = [f(e) for e in on], [f(e) for e in off]
        rows.append([name, ms(a), ms(b)])
        for s, x, y in zip(P.seeds, a, b):
            data.append([name, s, x, y])
    ctx.table(["quantity (throttle 0..1)", "with jitter cost", "without"], rows)
    ctx.write_data("fig7_jitter.csv", data, ["quantity", "seed", "with_jitter_cost", "without_jitter_cost"])
    ctx.judge("fig7")


def fig8(ctx):
    P, md = ctx.P, ctx.md
    md("## Fig. 8 — Tilt-angle coefficient f(i_t) on/off")
    md()
    ctx.quote("\"The TRUAV roll and yaw deviation from desired values are significantly reduced at the "
              "end of the transition process.\"")
    md("With f(i_t): compare/no_jitter. Without: compare/standard (f = 1). Both lack the jitter "
       "cost, so f(i_t) is the only difference. compare/proposed (f and jitter cost) is shown too.")
    md()
    on, off, prop = method_evals(ctx, "no_jitter"), method_evals(ctx, "standard"), method_evals(ctx, "proposed")
    ctx.grid_plot("fig8_attitude.png")
    rows, data = [], []
    for k in ("roll", "pitch", "yaw"):
        a, b, c = [e.abs_final(k) for e in on], [e.abs_final(k) for e in off], [e.abs_final(k) for e in prop]
        rows.append([f"|final {k}| (°)", ms(a), ms(b), ms(c)])
        for s, x, y, z in zip(P.seeds, a, b, c):
            data.append([k, s, x, y, z])
    ctx.table([f"quantity ({P.episodes}-episode mean)", "with f(i) (no_jitter)",
               "without f(i) (standard)", "proposed"], rows)
    ctx.write_data("fig8_tilt_coefficient.csv", data, ["angle", "seed", "abs_final_deg_with_f",
                                                       "abs_final_deg_without_f", "abs_final_deg_proposed"])
    ctx.judge("fig8")


def sweep(ctx, group, scales, name, title):
    P = ctx.P
    evs = {x: [ctx.ev(group, seed=s, x=x) for s in P.seeds] for x in scales}
    rows, data = [], []
    for x in scales:
        es = evs[x]
        rows.append([x, ms([e.success for e in es]), ms([e.survival for e in es]),
                     ms([e.att for e in es]), ms([e.final("vx_m_s") for e in es]),
                     ms([e.final("pitch_deg") for e in es]), ms([abs(e.final("z_m") - 5.0) for e in es]),
                     ms([e.jitter for e in es])])
        for s, e in zip(P.seeds, es):
            data.append([x, s, e.success, e.survival, e.att, e.final("vx_m_s"), e.final("pitch_deg"),
                         e.final("z_m"), e.energy, e.jitter])
    ctx.table(["scale", "success", "survival", "attitude error (°)", "vx end (m/s)", "pitch end (°)",
               "|z end - 5| (m)", "jitter"], rows)
    ctx.write_data(f"{name}.csv", data, ["scale", "seed", "success", "survival", "attitude_error_deg",
                                          "vx_end_m_s", "pitch_end_deg", "z_end_m", "mean_throttle", "jitter"])
    fig, ax = plt.subplots(figsize=(6, 3.5))
    xs = [float(x) for x in scales]
    for lab, f in (("success", lambda e: e.success), ("survival", lambda e: e.survival)):
        Y = np.array([[f(e) for e in evs[x]] for x in scales])
        ax.errorbar(xs, Y.mean(1), yerr=Y.std(1), marker="o", capsize=3, label=lab)
    ax.set_xlabel(f"{title} scale")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(f"{title}: one trained policy per seed, no retraining (mean ± sd over seeds)", fontsize=9)
    ctx.savefig(fig, f"{name}_rates.png")
    return evs


def coping(evs, par):
    return stats.coping({x: [e.survival for e in es] for x, es in evs.items()},
                        {x: [e.success for e in es] for x, es in evs.items()},
                        par["min_survival"], par["min_success_of_nominal"])


def fig9(ctx):
    P, md = ctx.P, ctx.md
    md("## Fig. 9 — Take-off weight (no retraining)")
    md()
    ctx.quote("\"Figure 9 shows that the controller can adapt to the take-off weight change using the "
              "trained neural network controller parameters. The RL controller completes the "
              "transition process by adjusting the speed and pitch to maintain the flight altitude.\"")
    scales = P.mass_scales
    evs = sweep(ctx, "mass", scales, "fig9_mass", "take-off mass")
    ctx.grid_plot("fig9_mass_curves.png")
    par = ctx.claims.section_params("fig9")
    ok, rng, _ = coping(evs, par)
    ctx.rule_text("fig9")
    lo, hi = par["claim_range"]
    need = [x for x in scales if lo <= float(x) <= hi]
    ctx.judge("fig9", {"not_coping_in_range": sum(not ok[x] for x in need),
                       "coping": f"copes for mass x {rng[0]}..{rng[1]}" if rng
                       else "does not cope even at scale 1.0"})


def fig10(ctx):
    P, md = ctx.P, ctx.md
    md("## Fig. 10-11 — Diagonal wheelbase (no retraining)")
    md()
    ctx.quote("\"There is a small change in the flight speed, pitch angle and altitude curves. [...] "
              "decreasing the wheelbase has a more significant impact on the attitude control of the "
              "vehicle. The wheelbase decrease, and the motor throttle volume output jitters more.\"")
    scales = P.wheelbase_scales
    evs = sweep(ctx, "wheelbase", scales, "fig10_wheelbase", "wheelbase")
    ctx.grid_plot("fig10_wheelbase_curves.png")
    ctx.grid_plot("fig11_wheelbase_throttle.png")
    par = ctx.claims.section_params("fig10")
    ok, rng, _ = coping(evs, par)
    ctx.rule_text("fig10")
    if "1.0" not in evs:
        raise ReportError("experiments.plan: wheelbase_scales must include 1.0 (the claims compare "
                          "with it)")
    base = evs["1.0"]
    lo, hi = par["range"]
    small = []
    for x in scales:
        if lo <= float(x) <= hi and ok[x]:
            small.append(abs(mean_of(evs[x], lambda e: e.final("vx_m_s")) - mean_of(base, lambda e: e.final("vx_m_s"))) < par["max_vx_change_m_s"]
                         and abs(mean_of(evs[x], lambda e: e.final("pitch_deg")) - mean_of(base, lambda e: e.final("pitch_deg"))) < par["max_pitch_change_deg"]
                         and abs(mean_of(evs[x], lambda e: e.final("z_m")) - mean_of(base, lambda e: e.final("z_m"))) < par["max_z_change_m"])
    ctx.judge("fig10", {"small_checked": len(small), "small_ok": sum(small),
                        "small_failed": len(small) - sum(small),
                        "coping": f"copes for wheelbase x {rng[0]}..{rng[1]}" if rng else "does not cope at 1.0"})


def fig12(ctx):
    P, md = ctx.P, ctx.md
    md("## Fig. 12 — Rotor tilt schedules of Eq. 12 (no retraining)")
    md()
    ctx.quote("\"At different tilt rates, the desired speed can be achieved. And less attitude "
              "deviation between attitude angles and desired values can be achieved after the "
              "transition process.\"")
    evs = {x: [ctx.ev("tilt", seed=s, x=x) for s in P.seeds] for x in P.schedules}
    ctx.grid_plot("fig12_tilt.png")
    rows, data = [], []
    for x in P.schedules:
        es = evs[x]
        rows.append([x, ms([e.success for e in es]), ms([e.survival for e in es]),
                     ms([e.final("vx_m_s") for e in es]), ms([e.att for e in es])])
        for s, e in zip(P.seeds, es):
            data.append([x, s, e.success, e.survival, e.final("vx_m_s"), e.att])
    ctx.table(["schedule", "success", "survival", "vx end (m/s)", "attitude error (°)"], rows)
    ctx.write_data("fig12_tilt.csv", data, ["schedule", "seed", "success", "survival", "vx_end_m_s",
                                            "attitude_error_deg"])
    ctx.rule_text("fig12")
    ctx.judge("fig12", per_item={x: {"vx": mean_of(es, lambda e: e.final("vx_m_s")),
                                     "attitude": mean_of(es, lambda e: e.att),
                                     "success": mean_of(es, lambda e: e.success)}
                                 for x, es in evs.items()})


def fig13(ctx):
    P, md = ctx.P, ctx.md
    md("## Fig. 13-15 — Method comparison")
    md()
    ctx.quote("\"the standard PPO algorithm and the proposed method have better performance for the "
              "TRUAV attitude control [...] the A2C algorithm does not learn the attitude control of "
              "the transition process. At the end of the transition process, the TRUAV has a large "
              "pitch angle\" (Fig. 13); \"the A2C algorithm consumes more energy [...] Our proposed "
              "algorithm reduces the deviation between attitude angles and desired values at a "
              "slightly larger energy cost compared with the standard PPO\" (Fig. 14); \"our proposed "
              "method improves the attitude control performance [...] significantly\" compared with "
              "standard PPO (Fig. 15).")
    names = ["proposed", "standard", "a2c"]
    # truav's own reward (compare/truav) is one more row, beside the paper's methods.
    extra = [m for m in ("no_jitter", "truav") if m in P.methods]
    E = {m: method_evals(ctx, m) for m in names + extra}
    pid = ctx.ev("pid")
    rows, data = [], []
    for m in names + extra + ["pid"]:
        es = E.get(m, [pid])
        rows.append([m, len(es), ms([e.success for e in es]), ms([e.survival for e in es]),
                     ms([e.abs_final("roll") for e in es]), ms([e.abs_final("pitch") for e in es]),
                     ms([e.abs_final("yaw") for e in es]), ms([e.final("pitch_deg") for e in es]),
                     ms([e.energy for e in es]), ms([e.window("thr_mean_mean", 101, 200) for e in es]),
                     ms([e.jitter for e in es])])
        for i, e in enumerate(es):
            data.append([m, P.seeds[i] if m != "pid" else 0, e.success, e.survival,
                         e.abs_final("roll"), e.abs_final("pitch"), e.abs_final("yaw"),
                         e.final("pitch_deg"), e.energy, e.window("thr_mean_mean", 101, 200), e.jitter])
    ctx.table(["method", "seeds", "success", "survival", "|roll| end (°)", "|pitch| end (°)",
               "|yaw| end (°)", "pitch end, signed (°)", "mean throttle", "throttle steps 101-200",
               "jitter"], rows)
    ctx.write_data("fig13_methods.csv", data, ["method", "seed", "success", "survival", "abs_roll_end_deg",
                                               "abs_pitch_end_deg", "abs_yaw_end_deg", "pitch_end_deg",
                                               "mean_throttle", "throttle_steps_101_200", "jitter"])
    # Fig. 13 / 15: distributions of the final Euler angles over every seed's episodes.
    for fname, ms_ in (("fig13_final_euler.png", names + ["pid"]),
                       ("fig15_proposed_vs_standard.png", ["proposed", "standard"])):
        fig, axs = plt.subplots(1, 3, figsize=(12, 3.6))
        for ax, k in zip(axs, ("roll", "pitch", "yaw")):
            vals = [np.concatenate([e.fin[f"{k}_deg"] for e in E.get(m, [pid])]) for m in ms_]
            ax.boxplot(vals, showfliers=False)
            ax.set_xticks(range(1, len(ms_) + 1), ms_, fontsize=8)
            ax.set_title(f"final {k} at step 200 or the fall (°)", fontsize=9)
            ax.axhline(0, color="k", lw=0.5)
            ax.grid(alpha=0.3)
        fig.suptitle("episodes of every seed, same initial states (boxes: quartiles, whiskers 1.5 IQR)",
                     fontsize=9)
        fig.tight_layout()
        ctx.savefig(fig, fname)
    ctx.grid_plot("fig14_throttle.png")
    md("Attitude error = mean of |final roll|, |final pitch|, |final yaw| (means over the episodes; "
       "an episode that falls contributes its last state); "
       "energy = mean throttle (a+1)/2 over the flown steps and the four motors.")
    md()
    ctx.judge("fig13")
    md(f"PID baseline (same initial states): success {pid.success:.3f}, attitude error {pid.att:.2f}°, "
       f"mean throttle {pid.energy:.3f}.")
    md()


def read_text(path):
    with open(path) as f:
        return f.read()


def robustness(ctx):
    """The robustness stage's tables (deploy/robustness_sweep.py, deploy/robustness.sh), their
    plots referred to from report.md's folder."""
    runs = ctx.plan.runs
    # The warm-started trainings' lines, read first (a missing run is named before anything is
    # written) and written under the sweep's heading (its robustness.md starts the section).
    warm = []
    for r in runs.values():
        if r.init_from is None:
            continue
        m = ctx.metrics(r.name, need=("iteration", "training_time_s"))
        base = ctx.metrics(r.init_from.name, need=("iteration", "training_time_s"))
        warm.append(f"- {r.name} ({r.config}, from {r.init_from.name}): {int(m['iteration'][-1])} "
                    f"iterations, {m['training_time_s'][-1]:.0f} s in all, of which "
                    f"{base['training_time_s'][-1]:.0f} s are {r.init_from.name}'s "
                    f"({int(base['iteration'][-1])} iterations)")
    if warm:
        warm[:0] = ["", "Warm-started trainings (truav-launch --init-from), their training time "
                    "in all (metrics.csv's training_time_s, which carries the base's):", ""]

    def warm_lines():
        for line in warm:
            ctx.md(line)
        warm.clear()

    for st in ctx.plan.stages:
        if isinstance(st, Sweep):
            out = st.out
            p = os.path.join(ctx.out, out, "robustness.md")
            if not os.path.isfile(p):
                raise ReportError(f"{p}: missing (did the sweep stage finish?)")
            ctx.md()
            rel = os.path.relpath(os.path.join(ctx.out, out), ctx.out)
            for line in read_text(p).rstrip("\n").split("\n"):
                ctx.md(line.replace("(plots/sweep_", f"({rel}/plots/sweep_"))
            warm_lines()
        elif isinstance(st, RobustnessCases):
            p = os.path.join(ctx.out, st.out, "table.md")
            if not os.path.isfile(p):
                raise ReportError(f"{p}: missing (did deploy/robustness.sh finish?)")
            ctx.md()
            ctx.md(f"Robust controller, seed {st.seed}, on the same cases (deploy/robustness.sh):")
            ctx.md()
            for line in read_text(p).rstrip("\n").split("\n"):
                ctx.md(line)
    warm_lines()


SECTIONS = {"config": config_section, "criterion": criterion_section, "fig5": fig5, "fig6": fig6,
            "fig7": fig7, "fig8": fig8, "fig9": fig9, "fig10": fig10, "fig12": fig12,
            "fig13": fig13, "robustness": robustness}


def load_context(out, build_dir, claims=experiment_claims.TABLE):
    """The plan of the run in `out` (built again from its experiments.json) and the claims."""
    path = os.path.join(out, "experiments.json")
    data = read_json(path)
    if not isinstance(data, dict):
        raise ReportError(f"{path}: expected an object of the run's parameters")
    try:
        plan = experiment_plan.build(Params.from_json(data, path))
        claims.check(plan.sections, list(METRICS))
    except (PlanError, ClaimsError, TypeError) as e:
        raise ReportError(f"{path}: {e}") from None
    for s in plan.sections:
        if s not in SECTIONS:
            raise ReportError(f"experiments.plan: report section {s!r} is unknown (known: "
                              f"{', '.join(SECTIONS)})")
    return Context(out, plan.P, plan, claims, build_dir)


def write(ctx):
    P = ctx.P
    for s in ctx.plan.sections:
        SECTIONS[s](ctx)
    counts = stats.verdict_counts([v[2] for v in ctx.verdicts])
    totals = ", ".join(f"{k} {n}" for k, n in counts.items())
    head = ["# truav: reproduction of the paper's Section 4 (generated by deploy/report.py)", "",
            f"Output directory: `{ctx.out}`; mode **{P.mode}**" +
            (" — a smoke test with shrunken runs: its verdicts say nothing about the paper."
             if P.mode == "quick" else "."), "", "## Summary of verdicts", "",
            "| figure | claim | verdict | evidence |", "|---|---|---|---|"]
    head += [f"| {a} | {cell(b)} | **{c}** | {cell(d)} |" for a, b, c, d in ctx.verdicts]
    head += ["", "Totals: " + totals, ""]
    with open(os.path.join(ctx.out, "report.md"), "w") as f:
        f.write("\n".join(head + ctx.lines) + "\n")
    os.makedirs(os.path.join(ctx.out, "data"), exist_ok=True)
    with open(os.path.join(ctx.out, "data", "verdicts.json"), "w") as f:
        json.dump([dict(figure=a, claim=b, verdict=c, evidence=d) for a, b, c, d in ctx.verdicts],
                  f, indent=1)
    print(f"report.py: wrote {os.path.join(ctx.out, 'report.md')} ({len(ctx.verdicts)} verdicts: "
          f"{totals})")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="an experiments.sh output directory")
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"),
                    help="build directory holding truav-config (default: build/)")
    a = ap.parse_args(argv[1:])
    if not os.path.isdir(a.out):
        raise ReportError(f"{a.out}: not a directory (an experiments.sh output directory)")
    write(load_context(os.path.abspath(a.out), a.build_dir))


if __name__ == "__main__":
    try:
        main(sys.argv)
    except (ReportError, PlanError, ClaimsError) as e:
        sys.stderr.write(f"report.py: {e}\n")
        sys.exit(1)
