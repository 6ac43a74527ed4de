#!/usr/bin/python3
"""Plots and report.md from the outputs of deploy/experiments.sh (paper Section 4).

Usage: deploy/report.py OUT_DIR   (the --out of experiments.sh; default runs/experiments)

Reads OUT_DIR/experiments.json, OUT_DIR/train/*/metrics.csv and OUT_DIR/eval/**/{summary.json,
steps_agg.csv,finals.csv}; writes OUT_DIR/plots/*.png, OUT_DIR/data/*.csv|json (the numbers behind
each plot and table) and OUT_DIR/report.md. A missing or malformed input stops it with an error
naming the file.

Verdict rule (stated in the report too): a claim "A < B" over training seeds is SUPPORTED when the
difference of the seed means has the claimed sign and exceeds twice its standard error
(sqrt(s_A^2/n_A + s_B^2/n_B), sample standard deviations over seeds); CONTRADICTED when it has the
opposite sign and exceeds twice the standard error; otherwise INCONCLUSIVE (within seed spread).
With one seed per side there is no spread: the verdict is the sign alone, marked "1 seed".
Claims about a single policy (checkpoints, thresholds) use the stated threshold directly.
"""
import csv
import json
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


class ReportError(Exception):
    pass


OUT = None
LINES = []
VERDICTS = []


LINES_PENDING_BLANK = [False]


def md(s=""):
    # A blank line ends a verdict list before anything else follows it.
    if LINES_PENDING_BLANK[0] and not s.startswith("- **"):
        LINES.append("")
    LINES_PENDING_BLANK[0] = False
    LINES.append(s)


def rel(p):
    return os.path.relpath(p, OUT)


# ---------------------------------------------------------------- inputs
def read_json(p):
    if not os.path.isfile(p):
        raise ReportError(f"{p}: missing (did experiments.sh finish this run?)")
    try:
        with open(p) as f:
            return json.load(f)
    except (ValueError, OSError) as e:
        raise ReportError(f"{p}: not valid JSON: {e}")


def read_table(p, need=()):
    """CSV with a header -> dict of float arrays."""
    if not os.path.isfile(p):
        raise ReportError(f"{p}: missing (did experiments.sh finish this run?)")
    with open(p) as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ReportError(f"{p}: no data rows")
    hdr = rows[0]
    for c in need:
        if c not in hdr:
            raise ReportError(f"{p}: column {c!r} missing")
    try:
        arr = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float)
    except ValueError as e:
        raise ReportError(f"{p}: non-numeric value: {e}")
    if arr.ndim != 2 or arr.shape[1] != len(hdr):
        raise ReportError(f"{p}: rows do not match the header's {len(hdr)} columns")
    return {c: arr[:, i] for i, c in enumerate(hdr)}


def metrics(run):
    p = os.path.join(OUT, "train", run, "metrics.csv")
    t = read_table(p, ["iteration", "return_mean", "episode_length_mean", "success_rate"])
    # A resumed run may repeat iterations after its last checkpoint: keep the last row of each.
    it = t["iteration"]
    last = {int(v): i for i, v in enumerate(it)}
    idx = np.array([last[k] for k in sorted(last)])
    return {k: v[idx] for k, v in t.items()}


class Eval:
    def __init__(self, d):
        self.dir = d
        self.s = read_json(os.path.join(d, "summary.json"))
        for k in ("success_rate", "final_roll_deg", "final_pitch_deg", "final_yaw_deg"):
            if k not in self.s:
                raise ReportError(f"{os.path.join(d, 'summary.json')}: field {k!r} missing")
        self.agg = read_table(os.path.join(d, "steps_agg.csv"), ["step", "n", "thr1_mean"])
        self.fin = read_table(os.path.join(d, "finals.csv"),
                              ["survived", "roll_deg", "pitch_deg", "yaw_deg", "throttle_mean"])

    @property
    def success(self):
        return float(self.s["success_rate"])

    @property
    def survival(self):
        return float(self.fin["survived"].mean())

    def abs_final(self, k):  # mean |final angle| in deg over all episodes
        return float(self.s[f"final_{k}_deg"]["mean_abs"])

    @property
    def att(self):  # attitude error: mean of the three mean |final Euler angle|
        return float(np.mean([self.abs_final(k) for k in ("roll", "pitch", "yaw")]))

    @property
    def energy(self):  # mean throttle (a+1)/2 over episodes' flown steps and motors
        return float(self.fin["throttle_mean"].mean())

    @property
    def jitter(self):  # mean |throttle change| per step
        return float(self.fin["throttle_jitter"].mean())

    def window(self, sig, a, b):
        """Mean over steps a..b of a per-step signal (weighted by episodes flying)."""
        st, n = self.agg["step"], self.agg["n"]
        m = (st >= a) & (st <= b) & (n > 0)
        if not m.any():
            return float("nan")
        return float(np.average(self.agg[sig][m], weights=n[m]))

    def final(self, col):
        return float(self.fin[col].mean())


def ev(*parts):
    return Eval(os.path.join(OUT, "eval", *parts))


# ---------------------------------------------------------------- statistics
def ms(v):
    v = np.asarray(v, dtype=float)
    if len(v) == 0:
        return "n/a"
    if len(v) == 1:
        return f"{v[0]:.3g}"
    return f"{v.mean():.3g} ± {v.std(ddof=1):.2g}"


def compare(a, b, claim, what):
    """claim '<' (A < B) or '>' (A > B) over seed values a, b. Returns the verdict string."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = a.mean() - b.mean()
    sign_ok = d < 0 if claim == "<" else d > 0
    if len(a) < 2 or len(b) < 2:
        v = ("SUPPORTED" if sign_ok else "CONTRADICTED") + " (1 seed, sign only)"
    else:
        se = math.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b))
        if abs(d) > 2 * se and d != 0:
            v = "SUPPORTED" if sign_ok else "CONTRADICTED"
        else:
            v = "INCONCLUSIVE (within seed spread)"
    return v


def verdict(section, claim, v, evidence):
    VERDICTS.append((section, claim, v, evidence))
    md(f"- **{v}** — {claim} ({evidence})")
    LINES_PENDING_BLANK[0] = True


def threshold(ok):
    return "SUPPORTED" if ok else "NOT SUPPORTED"


# ---------------------------------------------------------------- plotting helpers
def savefig(fig, name):
    os.makedirs(os.path.join(OUT, "plots"), exist_ok=True)
    p = os.path.join(OUT, "plots", name)
    fig.savefig(p, dpi=110, bbox_inches="tight")
    plt.close(fig)
    md(f"![{name}](plots/{name})")
    md()


def band(ax, e, sig, label, color=None, ls="-"):
    st = e.agg["step"]
    m = e.agg["n"] > 0
    mean, std = e.agg[f"{sig}_mean"][m], e.agg[f"{sig}_std"][m]
    line, = ax.plot(st[m], mean, label=label, color=color, ls=ls, lw=1.3)
    ax.fill_between(st[m], mean - std, mean + std, color=line.get_color(), alpha=0.15)


STATE = [("vx", "u = vx (m/s)"), ("y", "y (m)"), ("z", "z (m)"), ("roll", "roll φ (°)"),
         ("pitch", "pitch θ (°)"), ("yaw", "yaw ψ (°)")]
THR = [(f"thr{i}", f"throttle a{i} (0..1)") for i in range(1, 5)]


def grid(evals, signals, name, title, ncols=3):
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
    savefig(fig, name)


def write_data(name, rows, header):
    os.makedirs(os.path.join(OUT, "data"), exist_ok=True)
    with open(os.path.join(OUT, "data", name), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([f"{x:.6g}" if isinstance(x, float) else x for x in r])


def table(header, rows):
    md("| " + " | ".join(cell(x) for x in header) + " |")
    md("|" + "---|" * len(header))
    for r in rows:
        md("| " + " | ".join(cell(x) for x in r) + " |")
    md()


def cell(x):
    return str(x).replace("|", "\\|")


def quote(s):
    md("> Paper: " + s)
    md()


# ---------------------------------------------------------------- sections
def config_section(P):
    md("## Configuration and seeds")
    md()
    md(f"- Mode: **{P['mode']}**. Training runs: {P['iterations']} iterations each, learner seeds "
       f"{P['seeds']} (learn.seed). Evaluations: {P['episodes']} episodes from Table 2's random "
       f"initial states, truav-eval --seed {P['eval_seed']} (the same initial states for every "
       f"controller).")
    md("- Methods are compared on **default.pbtxt's hyperparameters** (configs/compare/*.pbtxt), not "
       "Table 3's: its learning rate of 1e-5 needs thousands of iterations (too slow for this machine). "
       "Every method gets the same hyperparameters; only the reward (standard, no_jitter) or the "
       "update rule (a2c) differs.")
    md(f"- configs/paper.pbtxt itself (Table 3 exactly) is run once, seed 1, **capped at "
       f"{P['paper_iterations']} of the paper's 8000 iterations** (dist.max_iterations override; "
       "dist.envs_per_actor 80 so one actor fills a batch).")
    md("- Fig. 6 checkpoints and the time to the success bar: the proposed runs keep their policy "
       "every dist.keep_policy_every_iterations (train/<run>/policies/), in one uninterrupted run "
       "each, exactly as deploy/run.sh trains.")
    rows = []
    for m in P["methods"] + ["paper"]:
        cfg = P["method_configs"].get(m, P["paper_config"])
        p = os.path.join(OUT, "train", f"{m}_s1", "config.pbtxt")
        txt = open(p).read() if os.path.isfile(p) else ""
        g = {}
        for k in ("algorithm", "variant", "c_da", "learning_rate", "anneal_learning_rate",
                  "num_envs", "epochs", "gamma", "clip_range", "total_iterations",
                  "train_episode_steps"):
            import re
            mm = re.search(rf"\b{k}:\s*(\S+)", txt)
            g[k] = mm.group(1) if mm else "?"
        rows.append([m, cfg, g["algorithm"].replace("ALGORITHM_", ""),
                     g["variant"].replace("REWARD_", ""), g["c_da"], g["learning_rate"],
                     g["anneal_learning_rate"], g["num_envs"], g["epochs"], g["gamma"],
                     g["clip_range"], g["train_episode_steps"]])
    table(["run", "config", "algorithm", "reward", "c_da", "lr", "anneal", "envs", "epochs",
           "gamma", "clip", "train episode steps (0: 200)"], rows)
    md("Merged configs: train/<run>/config.pbtxt; generated overrides: configs/.")
    md()
    md("**Verdict rule.** A claim \"A < B\" over training seeds is SUPPORTED when the difference "
       "of the seed means has the claimed sign and exceeds twice its standard error "
       "(sqrt(s_A²/n_A + s_B²/n_B)); CONTRADICTED when it has the opposite sign beyond twice the "
       "standard error; INCONCLUSIVE otherwise. With one seed there is no spread and the verdict "
       "is the sign alone (\"1 seed\"). Single-policy claims use the threshold stated with them.")
    md()


def criterion_section(P):
    md("## The trained controller: time to the success bar")
    md()
    md("Bar: at least 99 % of the evaluation episodes succeed under the config's criterion, and "
       "the mean absolute final roll, pitch and yaw are each below 2°. Every policy each proposed "
       "run kept was evaluated over the same episodes (deploy/criterion.py); the training time is "
       "the learner's wall time at that iteration (learner plus one actor on this machine).")
    md()
    rows, curves = [], []
    for s in P["seeds"]:
        d = os.path.join(OUT, "train", f"proposed_s{s}", "criterion")
        a = read_json(os.path.join(d, "criterion.json"))
        c = read_table(os.path.join(d, "criterion.csv"),
                       need=("iteration", "wall_time_s", "success_rate", "roll", "pitch", "yaw"))
        curves.append((s, c))
        f, fin = a.get("first_meeting"), a["final"]
        rows.append([s, f"{f['wall_time_s']:.0f} s (iteration {f['iteration']})" if f else "not met",
                     f"{100 * fin['success_rate']:.1f} %",
                     f"{fin['roll']:.2f} / {fin['pitch']:.2f} / {fin['yaw']:.2f}",
                     "yes" if fin["meets"] else "no"])
    table(["seed", "bar first met", "final: success", "final: mean abs roll / pitch / yaw (°)",
           "final meets bar"], rows)
    met = [r for r in rows if r[1] != "not met"]
    md(f"{len(met)} of {len(rows)} seeds met the bar during training; "
       f"{sum(r[4] == 'yes' for r in rows)} of {len(rows)} final policies meet it.")
    md()
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 3.8))
    for s, c in curves:
        t = np.asarray(c["wall_time_s"], float)
        a1.plot(t, 100 * np.asarray(c["success_rate"], float), label=f"seed {s}", lw=1.2)
        worst = np.max(np.vstack([np.asarray(c[k], float) for k in ("roll", "pitch", "yaw")]), axis=0)
        a2.plot(t, worst, label=f"seed {s}", lw=1.2)
        a3.plot(t, np.asarray(c["speed"], float), label=f"seed {s}", lw=1.2)
    a1.axhline(99, color="k", ls="--", lw=0.8)
    a1.set_ylim(0, 100.5)
    a1.set_ylabel("success (%)")
    a2.axhline(2, color="k", ls="--", lw=0.8)
    a2.set_ylim(0, 8)
    a2.set_ylabel("largest mean |final roll|, |pitch|, |yaw| (°)")
    a3.axhline(10, color="k", ls="--", lw=0.8)
    a3.set_ylabel("mean final speed (m/s; target 10)")
    for a in (a1, a2, a3):
        a.set_xlabel("training wall time (s)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"Kept policies of the proposed runs, {P['episodes']} episodes each (bar dashed)")
    fig.tight_layout()
    savefig(fig, "criterion.png")


SURVIVE = 0.975  # share of a training iteration's ended episodes that survived: "no falls"


def fig5(P):
    md("## Fig. 5 — Convergence")
    md()
    quote("\"After 1500 iterations, the RL controller can keep the tilt-rotor UAV from falling "
          "during the transition process as shown in Figure 5b. Figure 5a shows that the maximum "
          "reward is reached after 5000 iterations.\"")
    fig, axs = plt.subplots(2, 2, figsize=(11, 7))
    data, rows, surv_it = [], [], {}
    for m in P["methods"]:
        its, rets, lens = [], [], []
        for s in P["seeds"]:
            t = metrics(f"{m}_s{s}")
            for i in range(len(t["iteration"])):
                data.append([m, s, int(t["iteration"][i]), t["return_mean"][i],
                             t["episode_length_mean"][i], t["success_rate"][i]])
            its.append(t["iteration"]), rets.append(t["return_mean"]), lens.append(t["episode_length_mean"])
            hit = np.flatnonzero(t["success_rate"] >= SURVIVE)
            surv_it.setdefault(m, []).append(float(t["iteration"][hit[0]]) if len(hit) else float("nan"))
        n = min(len(x) for x in its)
        it = its[0][:n]
        R = np.array([r[:n] for r in rets])
        L = np.array([x[:n] for x in lens])
        for ax, Y in ((axs[0, 0], R), (axs[0, 1], L)):
            line, = ax.plot(it, Y.mean(0), label=m, lw=1.2)
            ax.fill_between(it, Y.min(0), Y.max(0), color=line.get_color(), alpha=0.2)
        k = max(1, n // 10)
        hits = [x for x in surv_it[m] if not math.isnan(x)]
        rows.append([m, len(P["seeds"]), ms(R[:, -k:].mean(1)), ms(L[:, -k:].mean(1)),
                     (ms(hits) + (f" ({len(hits)} of {len(surv_it[m])} seeds)"
                                  if len(hits) < len(surv_it[m]) else "")) if hits else "never"])
    paper = metrics("paper_s1")
    for i in range(len(paper["iteration"])):
        data.append(["paper", 1, int(paper["iteration"][i]), paper["return_mean"][i],
                     paper["episode_length_mean"][i], paper["success_rate"][i]])
    axs[1, 0].plot(paper["iteration"], paper["return_mean"], color="k", lw=1)
    axs[1, 1].plot(paper["iteration"], paper["episode_length_mean"], color="k", lw=1)
    for ax, t in zip(axs.flat, ["(a) mean return, compare/* (band: seed min-max)",
                                "(b) mean episode length, compare/*",
                                f"(a) mean return, paper.pbtxt (capped {P['paper_iterations']})",
                                "(b) mean episode length, paper.pbtxt"]):
        ax.set_title(t, fontsize=9)
        ax.set_xlabel("iteration")
        ax.grid(alpha=0.3)
    axs[0, 0].legend(fontsize=8)
    fig.tight_layout()
    write_data("fig5_convergence.csv", data,
               ["run", "seed", "iteration", "return_mean", "episode_length_mean", "success_rate"])
    savefig(fig, "fig5_convergence.png")
    k = max(1, len(paper["iteration"]) // 10)
    hit = np.flatnonzero(paper["success_rate"] >= SURVIVE)
    surv_it["paper"] = [float(paper["iteration"][hit[0]]) if len(hit) else float("nan")]
    rows.append(["paper.pbtxt", 1, ms([paper["return_mean"][-k:].mean()]),
                 ms([paper["episode_length_mean"][-k:].mean()]),
                 "never" if math.isnan(surv_it["paper"][0]) else ms(surv_it["paper"])])
    table(["run", "seeds", "return (last 10 %)", "episode length (last 10 %)",
           f"first iteration with ≥ {100 * SURVIVE:.1f} % of its episodes surviving"], rows)
    md(f"Rule: \"keeps the UAV from falling\" = at least {100 * SURVIVE:.1f} % of the training "
       "episodes that end in an iteration survive to the training episode length (200 steps, or "
       "dist.train_episode_steps: 300 for compare/*), over the last 10 % of iterations, for every "
       "seed. Episode lengths are not comparable between the two: compare/* train on 300-step "
       "episodes, paper.pbtxt on 200.")
    md()
    L = [float(x) for x in np.array([metrics(f"proposed_s{s}")["success_rate"][-max(1, P['iterations'] // 10):].mean() for s in P["seeds"]])]
    verdict("Fig. 5", "proposed method learns to keep the UAV from falling (default hyperparameters)",
            threshold(min(L) >= SURVIVE), f"surviving share of the last 10 % of iterations per seed "
            f"{['%.3f' % x for x in L]}, first reached ≥ {SURVIVE} at iteration {ms(surv_it['proposed'])}")
    last = int(paper["iteration"][-1])
    if last >= 1500:
        i1500 = np.searchsorted(paper["iteration"], 1500)
        l1500 = float(paper["success_rate"][max(0, i1500 - 10):i1500 + 1].mean())
        verdict("Fig. 5", "paper.pbtxt: no falls after 1500 iterations", threshold(l1500 >= SURVIVE),
                f"surviving share around iteration 1500: {l1500:.3f}")
    else:
        verdict("Fig. 5", "paper.pbtxt: no falls after 1500 iterations", "NOT TESTED",
                f"the capped run stops at iteration {last}; mean episode length there "
                f"{paper['episode_length_mean'][-1]:.1f} of 200, surviving share "
                f"{paper['success_rate'][-1]:.3f}")
    verdict("Fig. 5", "maximum reward reached after 5000 iterations (paper.pbtxt)", "NOT TESTED",
            f"paper.pbtxt capped at {last} iterations")


def ckpt_section(P, key, run_label, ckpts, title, fname):
    evals = [(f"iter {k}", ev(key, f"iter_{k}")) for k in ckpts]
    grid(evals, STATE, f"{fname}a_states.png", f"{title}: state")
    grid(evals, THR, f"{fname}b_throttle.png", f"{title}: throttle", ncols=4)
    rows, data = [], []
    for (lab, e), k in zip(evals, ckpts):
        rows.append([k, f"{e.survival:.3f}", f"{e.success:.3f}", f"{e.abs_final('roll'):.2f}",
                     f"{e.abs_final('pitch'):.2f}", f"{e.abs_final('yaw'):.2f}",
                     f"{e.final('vx_m_s'):.2f}", f"{e.energy:.3f}", f"{e.jitter:.4f}"])
        data.append([run_label, k, e.survival, e.success, e.abs_final("roll"), e.abs_final("pitch"),
                     e.abs_final("yaw"), e.final("vx_m_s"), e.energy, e.jitter])
    hdr = ["iteration", "survival (200 steps)", "success", "|roll| end (°)", "|pitch| end (°)",
           "|yaw| end (°)", "vx end (m/s)", "mean throttle", "jitter |Δthr|/step"]
    table(hdr, rows)
    return evals, data


def fig6(P):
    md("## Fig. 6 — Behaviour at several training checkpoints")
    md()
    quote("\"The agent cannot complete the transition when the network is trained in 500 "
          "iterations, because it could fall at about 150 steps. After 1500 iterations, the TRUAV "
          "can complete the transition process [...] However, the attitude control ability for "
          "roll and yaw is poor. [...] After 8000 iterations, the performance of the attitude "
          "controller is improved significantly [...] The attitude angle is around the desired "
          "value, at the end of the transition process. And [...] the RL controller consumes less "
          "energy during the transition.\"")
    s = P["seeds"][0]
    md(f"### proposed, seed {s} (default hyperparameters), iterations {P['checkpoints']}")
    md()
    evals, data = ckpt_section(P, "checkpoints", f"proposed_s{s}", P["checkpoints"],
                               f"Fig. 6, proposed seed {s}", "fig6")
    md(f"### paper.pbtxt (Table 3), iterations {P['paper_checkpoints']}")
    md()
    pev, pdata = ckpt_section(P, "paper_checkpoints", "paper_s1", P["paper_checkpoints"],
                              "Fig. 6, paper.pbtxt", "fig6_paper")
    write_data("fig6_checkpoints.csv", data + pdata,
               ["run", "iteration", "survival", "success", "abs_roll_end_deg", "abs_pitch_end_deg",
                "abs_yaw_end_deg", "vx_end_m_s", "mean_throttle", "jitter"])
    md("Rules: the first checkpoint falls (survival < 50 %); the last completes the transition "
       "(survival ≥ 95 %); the last has a smaller attitude error (mean of |final roll|, |pitch|, "
       "|yaw|) than every earlier checkpoint that survives ≥ 50 %, and below 5°; and uses less "
       "throttle than those checkpoints.")
    md()
    first, last = evals[0][1], evals[-1][1]
    mid = [e for _, e in evals[:-1] if e.survival >= 0.5]
    verdict("Fig. 6", f"early checkpoint (iteration {P['checkpoints'][0]}) cannot complete the transition",
            threshold(first.survival < 0.5), f"survival {first.survival:.3f}, mean length "
            f"{first.fin['steps'].mean():.0f} steps")
    verdict("Fig. 6", "the final policy completes the transition", threshold(last.survival >= 0.95),
            f"survival {last.survival:.3f}")
    verdict("Fig. 6", "attitude at the end improves with training and ends near the desired value",
            threshold(last.att < 5 and all(last.att < e.att for e in mid)),
            f"attitude error {', '.join('%.2f°' % e.att for _, e in evals)} at iterations {P['checkpoints']}")
    verdict("Fig. 6", "the final policy uses less energy than earlier (flying) checkpoints",
            threshold(bool(mid) and all(last.energy < e.energy for e in mid)) if mid else "NOT TESTED",
            f"mean throttle {', '.join('%.3f' % e.energy for _, e in evals)}")
    pl = pev[-1][1]
    md(f"paper.pbtxt at iteration {P['paper_checkpoints'][-1]}: survival {pl.survival:.3f}, success "
       f"{pl.success:.3f}, attitude error {pl.att:.2f}° (the paper's 500/1500 claims: see Fig. 5).")
    md()


def method_evals(P, m):
    return [ev("methods", f"{m}_s{s}") for s in P["seeds"]]


def fig7(P):
    md("## Fig. 7 — Jitter cost on/off")
    md()
    quote("\"The improved reward function results in lower output and a narrower variance band at "
          "the end of the transition process for the front motors a1 and a2. The RL controller "
          "outputs of the rear two motors a3 and a4 have a narrower variance band and "
          "significantly less oscillation in output at 100–150 steps.\"")
    md("With jitter cost: compare/proposed. Without: compare/no_jitter (c_da = 0, f(i_t) kept).")
    md()
    on, off = method_evals(P, "proposed"), method_evals(P, "no_jitter")
    grid([("with jitter cost", on[0]), ("without jitter cost", off[0])], THR, "fig7_throttle.png",
         f"Fig. 7, seed {P['seeds'][0]}", ncols=4)
    def m(es, f):
        return [f(e) for e in es]
    q = {
        "front level, steps 150-200": lambda e: (e.window("thr1_mean", 150, 200) + e.window("thr2_mean", 150, 200)) / 2,
        "front spread (std), steps 150-200": lambda e: (e.window("thr1_std", 150, 200) + e.window("thr2_std", 150, 200)) / 2,
        "rear spread (std), steps 100-150": lambda e: (e.window("thr3_std", 100, 150) + e.window("thr4_std", 100, 150)) / 2,
        "rear oscillation |Δthr|, steps 100-150": lambda e: (e.window("dthr3_mean", 100, 150) + e.window("dthr4_mean", 100, 150)) / 2,
        "all motors |Δthr| per step (whole episode)": lambda e: e.jitter,
    }
    rows, data = [], []
    for name, f in q.items():
        a, b = m(on, f), m(off, f)
        rows.append([name, ms(a), ms(b)])
        for s, x, y in zip(P["seeds"], a, b):
            data.append([name, s, x, y])
    table(["quantity (throttle 0..1)", "with jitter cost", "without"], rows)
    write_data("fig7_jitter.csv", data, ["quantity", "seed", "with_jitter_cost", "without_jitter_cost"])
    for name, claim in [("front level, steps 150-200", "lower front-motor output at the end"),
                        ("front spread (std), steps 150-200", "narrower front-motor band at the end"),
                        ("rear spread (std), steps 100-150", "narrower rear-motor band at 100-150 steps"),
                        ("rear oscillation |Δthr|, steps 100-150", "less rear-motor oscillation at 100-150 steps"),
                        ("all motors |Δthr| per step (whole episode)", "the jitter cost reduces output jitter")]:
        a, b = m(on, q[name]), m(off, q[name])
        verdict("Fig. 7", claim, compare(a, b, "<", name), f"{name}: {ms(a)} with vs {ms(b)} without")


def fig8(P):
    md("## Fig. 8 — Tilt-angle coefficient f(i_t) on/off")
    md()
    quote("\"The TRUAV roll and yaw deviation from desired values are significantly reduced at the "
          "end of the transition process.\"")
    md("With f(i_t): compare/no_jitter. Without: compare/standard (f = 1). Both lack the jitter "
       "cost, so f(i_t) is the only difference. compare/proposed (f and jitter cost) is shown too.")
    md()
    on, off, prop = method_evals(P, "no_jitter"), method_evals(P, "standard"), method_evals(P, "proposed")
    grid([("with f(i)", on[0]), ("without f(i)", off[0]), ("proposed (f + jitter cost)", prop[0])],
         [("roll", "roll φ (°)"), ("pitch", "pitch θ (°)"), ("yaw", "yaw ψ (°)")], "fig8_attitude.png",
         f"Fig. 8, seed {P['seeds'][0]}")
    rows, data = [], []
    for k in ("roll", "pitch", "yaw"):
        a, b, c = [e.abs_final(k) for e in on], [e.abs_final(k) for e in off], [e.abs_final(k) for e in prop]
        rows.append([f"|final {k}| (°)", ms(a), ms(b), ms(c)])
        for s, x, y, z in zip(P["seeds"], a, b, c):
            data.append([k, s, x, y, z])
    table([f"quantity ({P['episodes']}-episode mean)", "with f(i) (no_jitter)", "without f(i) (standard)", "proposed"], rows)
    write_data("fig8_tilt_coefficient.csv", data, ["angle", "seed", "abs_final_deg_with_f",
                                                   "abs_final_deg_without_f", "abs_final_deg_proposed"])
    for k in ("roll", "yaw"):
        a, b = [e.abs_final(k) for e in on], [e.abs_final(k) for e in off]
        verdict("Fig. 8", f"f(i_t) reduces the final {k} deviation", compare(a, b, "<", k),
                f"|final {k}| {ms(a)}° with vs {ms(b)}° without")


def sweep(P, kind, scales, prefix, name, title, paper_claims):
    evs = {x: [ev(kind, f"s{s}", f"{prefix}{x}") for s in P["seeds"]] for x in scales}
    rows, data = [], []
    for x in scales:
        es = evs[x]
        rows.append([x, ms([e.success for e in es]), ms([e.survival for e in es]),
                     ms([e.att for e in es]), ms([e.final("vx_m_s") for e in es]),
                     ms([e.final("pitch_deg") for e in es]), ms([abs(e.final("z_m") - 5.0) for e in es]),
                     ms([e.jitter for e in es])])
        for s, e in zip(P["seeds"], es):
            data.append([x, s, e.success, e.survival, e.att, e.final("vx_m_s"), e.final("pitch_deg"),
                         e.final("z_m"), e.energy, e.jitter])
    table(["scale", "success", "survival", "attitude error (°)", "vx end (m/s)", "pitch end (°)",
           "|z end - 5| (m)", "jitter"], rows)
    write_data(f"{name}.csv", data, ["scale", "seed", "success", "survival", "attitude_error_deg",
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
    savefig(fig, f"{name}_rates.png")
    return evs


def coping(evs, scales):
    nominal = np.mean([e.success for e in evs["1.0"]]) if "1.0" in evs else 1.0
    ok = {x: np.mean([e.survival for e in evs[x]]) >= 0.95 and
          np.mean([e.success for e in evs[x]]) >= 0.9 * nominal for x in scales}
    xs = sorted(scales, key=float)
    i = xs.index("1.0") if "1.0" in xs else 0
    lo = hi = i
    while lo - 1 >= 0 and ok[xs[lo - 1]]:
        lo -= 1
    while hi + 1 < len(xs) and ok[xs[hi + 1]]:
        hi += 1
    return ok, (xs[lo], xs[hi]) if ok.get(xs[i]) else None, nominal


def fig9(P):
    md("## Fig. 9 — Take-off weight (no retraining)")
    md()
    quote("\"Figure 9 shows that the controller can adapt to the take-off weight change using the "
          "trained neural network controller parameters. The RL controller completes the "
          "transition process by adjusting the speed and pitch to maintain the flight altitude.\"")
    scales = P["mass_scales"]
    evs = sweep(P, "mass", scales, "m", "fig9_mass", "take-off mass", None)
    sel = [x for x in scales if x in ("0.6", "0.8", "1.0", "1.1", "1.2", "1.4")]
    grid([(f"mass x{x}", evs[x][0]) for x in sel], [("vx", "u (m/s)"), ("pitch", "pitch θ (°)"), ("z", "z (m)")],
         "fig9_mass_curves.png", f"Fig. 9, seed {P['seeds'][0]}")
    ok, rng, nom = coping(evs, scales)
    md("Rule: the policy copes at a scale when, averaged over seeds, survival ≥ 95 % and success ≥ "
       "90 % of its success at scale 1.0. The claim is taken as SUPPORTED when it copes at every "
       "tested scale within ±10 % (0.9-1.1). Note the motors give at most 4 × 0.3 = 1.2 × the "
       "nominal weight, so hover is impossible from mass × 1.2 on.")
    md()
    need = [x for x in scales if 0.9 <= float(x) <= 1.1]
    verdict("Fig. 9", "adapts to take-off weight changes without retraining",
            threshold(all(ok[x] for x in need)),
            f"copes for mass x {rng[0]}..{rng[1]}" if rng else "does not cope even at scale 1.0")


def fig10(P):
    md("## Fig. 10-11 — Diagonal wheelbase (no retraining)")
    md()
    quote("\"There is a small change in the flight speed, pitch angle and altitude curves. [...] "
          "decreasing the wheelbase has a more significant impact on the attitude control of the "
          "vehicle. The wheelbase decrease, and the motor throttle volume output jitters more.\"")
    scales = P["wheelbase_scales"]
    evs = sweep(P, "wheelbase", scales, "w", "fig10_wheelbase", "wheelbase", None)
    sel = [x for x in scales if x in ("0.3", "0.5", "1.0", "1.5", "2.0")]
    grid([(f"wheelbase x{x}", evs[x][0]) for x in sel], [("vx", "u (m/s)"), ("pitch", "pitch θ (°)"), ("z", "z (m)")],
         "fig10_wheelbase_curves.png", f"Fig. 10, seed {P['seeds'][0]}")
    grid([(f"wheelbase x{x}", evs[x][0]) for x in sel], THR, "fig11_wheelbase_throttle.png",
         f"Fig. 11, seed {P['seeds'][0]}", ncols=4)
    ok, rng, nom = coping(evs, scales)
    md("Rules: coping as for Fig. 9. \"Small change\": at every coping scale within 0.7-1.3 the "
       "seed-mean final vx, pitch and z differ from scale 1.0 by less than 1 m/s, 3° and 0.5 m. "
       "Asymmetry: the attitude error and the jitter at scale 0.5 exceed those at 1.5 (seed rule).")
    md()
    base = evs["1.0"]
    def mean(es, f):
        return float(np.mean([f(e) for e in es]))
    small = []
    for x in scales:
        if 0.7 <= float(x) <= 1.3 and ok[x]:
            small.append(abs(mean(evs[x], lambda e: e.final("vx_m_s")) - mean(base, lambda e: e.final("vx_m_s"))) < 1
                         and abs(mean(evs[x], lambda e: e.final("pitch_deg")) - mean(base, lambda e: e.final("pitch_deg"))) < 3
                         and abs(mean(evs[x], lambda e: e.final("z_m")) - mean(base, lambda e: e.final("z_m"))) < 0.5)
    verdict("Fig. 10", "small change of speed, pitch and altitude with the wheelbase",
            threshold(bool(small) and all(small)),
            (f"copes for wheelbase x {rng[0]}..{rng[1]}" if rng else "does not cope at 1.0") +
            f"; {sum(small)}/{len(small)} coping scales in 0.7-1.3 within the tolerances")
    if "0.5" in evs and "1.5" in evs:
        a, b = [e.att for e in evs["0.5"]], [e.att for e in evs["1.5"]]
        verdict("Fig. 11", "a smaller wheelbase hurts attitude control more than a larger one",
                compare(a, b, ">", "att"), f"attitude error {ms(a)}° at x0.5 vs {ms(b)}° at x1.5")
        a, b = [e.jitter for e in evs["0.5"]], [e.jitter for e in evs["1.5"]]
        verdict("Fig. 11", "a smaller wheelbase makes the throttle jitter more",
                compare(a, b, ">", "jit"), f"|Δthr| per step {ms(a)} at x0.5 vs {ms(b)} at x1.5")


def fig12(P):
    md("## Fig. 12 — Rotor tilt schedules of Eq. 12 (no retraining)")
    md()
    quote("\"At different tilt rates, the desired speed can be achieved. And less attitude "
          "deviation between attitude angles and desired values can be achieved after the "
          "transition process.\"")
    evs = {x: [ev("tilt", f"s{s}", x) for s in P["seeds"]] for x in P["schedules"]}
    grid([(x, evs[x][0]) for x in P["schedules"]], STATE, "fig12_tilt.png", f"Fig. 12, seed {P['seeds'][0]}")
    rows, data = [], []
    for x in P["schedules"]:
        es = evs[x]
        rows.append([x, ms([e.success for e in es]), ms([e.survival for e in es]),
                     ms([e.final("vx_m_s") for e in es]), ms([e.att for e in es])])
        for s, e in zip(P["seeds"], es):
            data.append([x, s, e.success, e.survival, e.final("vx_m_s"), e.att])
    table(["schedule", "success", "survival", "vx end (m/s)", "attitude error (°)"], rows)
    write_data("fig12_tilt.csv", data, ["schedule", "seed", "success", "survival", "vx_end_m_s", "attitude_error_deg"])
    md("Rule: per schedule, seed means of final vx ≥ 8 m/s (the success criterion's speed), "
       "attitude error < 5° and success ≥ 90 %.")
    md()
    for x in P["schedules"]:
        es = evs[x]
        vx, att, suc = (float(np.mean([f(e) for e in es])) for f in
                        (lambda e: e.final("vx_m_s"), lambda e: e.att, lambda e: e.success))
        verdict("Fig. 12", f"{x} schedule: desired speed and small attitude deviation",
                threshold(vx >= 8 and att < 5 and suc >= 0.9),
                f"vx {vx:.2f} m/s, attitude error {att:.2f}°, success {suc:.3f}")


def fig13(P):
    md("## Fig. 13-15 — Method comparison")
    md()
    quote("\"the standard PPO algorithm and the proposed method have better performance for the "
          "TRUAV attitude control [...] the A2C algorithm does not learn the attitude control of "
          "the transition process. At the end of the transition process, the TRUAV has a large "
          "pitch angle\" (Fig. 13); \"the A2C algorithm consumes more energy [...] Our proposed "
          "algorithm reduces the deviation between attitude angles and desired values at a "
          "slightly larger energy cost compared with the standard PPO\" (Fig. 14); \"our proposed "
          "method improves the attitude control performance [...] significantly\" compared with "
          "standard PPO (Fig. 15).")
    names = ["proposed", "standard", "a2c"]
    # truav's own reward (compare/truav) is one more row, beside the paper's methods.
    extra = [m for m in ("no_jitter", "truav") if m in P["methods"]]
    E = {m: method_evals(P, m) for m in names + extra}
    pid = ev("methods", "pid")
    rows, data = [], []
    for m in names + extra + ["pid"]:
        es = E.get(m, [pid])
        rows.append([m, len(es), ms([e.success for e in es]), ms([e.survival for e in es]),
                     ms([e.abs_final("roll") for e in es]), ms([e.abs_final("pitch") for e in es]),
                     ms([e.abs_final("yaw") for e in es]), ms([e.final("pitch_deg") for e in es]),
                     ms([e.energy for e in es]), ms([e.window("thr_mean_mean", 101, 200) for e in es]),
                     ms([e.jitter for e in es])])
        for i, e in enumerate(es):
            data.append([m, P["seeds"][i] if m != "pid" else 0, e.success, e.survival,
                         e.abs_final("roll"), e.abs_final("pitch"), e.abs_final("yaw"),
                         e.final("pitch_deg"), e.energy, e.window("thr_mean_mean", 101, 200), e.jitter])
    table(["method", "seeds", "success", "survival", "|roll| end (°)", "|pitch| end (°)", "|yaw| end (°)",
           "pitch end, signed (°)", "mean throttle", "throttle steps 101-200", "jitter"], rows)
    write_data("fig13_methods.csv", data, ["method", "seed", "success", "survival", "abs_roll_end_deg",
                                           "abs_pitch_end_deg", "abs_yaw_end_deg", "pitch_end_deg",
                                           "mean_throttle", "throttle_steps_101_200", "jitter"])
    # Fig. 13 / 15: distributions of the final Euler angles over every seed's episodes.
    for fname, ms_ in (("fig13_final_euler.png", names + ["pid"]), ("fig15_proposed_vs_standard.png", ["proposed", "standard"])):
        fig, axs = plt.subplots(1, 3, figsize=(12, 3.6))
        for ax, k in zip(axs, ("roll", "pitch", "yaw")):
            vals = []
            for m in ms_:
                es = E.get(m, [pid])
                vals.append(np.concatenate([e.fin[f"{k}_deg"] for e in es]))
            ax.boxplot(vals, showfliers=False)
            ax.set_xticks(range(1, len(ms_) + 1), ms_, fontsize=8)
            ax.set_title(f"final {k} at step 200 or the fall (°)", fontsize=9)
            ax.axhline(0, color="k", lw=0.5)
            ax.grid(alpha=0.3)
        fig.suptitle("episodes of every seed, same initial states (boxes: quartiles, whiskers 1.5 IQR)", fontsize=9)
        fig.tight_layout()
        savefig(fig, fname)
    grid([(m, E[m][0]) for m in names] + [("pid", pid)], THR, "fig14_throttle.png",
         f"Fig. 14, seed {P['seeds'][0]} (PID: baseline)", ncols=4)
    md("Attitude error = mean of |final roll|, |final pitch|, |final yaw| (means over the episodes; "
       "an episode that falls contributes its last state); "
       "energy = mean throttle (a+1)/2 over the flown steps and the four motors.")
    md()
    att = {m: [e.att for e in E[m]] for m in names}
    en = {m: [e.energy for e in E[m]] for m in names}
    pit = {m: [e.abs_final("pitch") for e in E[m]] for m in names}
    verdict("Fig. 13", "proposed PPO controls attitude better than A2C", compare(att["proposed"], att["a2c"], "<", ""),
            f"attitude error {ms(att['proposed'])}° vs {ms(att['a2c'])}°")
    verdict("Fig. 13", "standard PPO controls attitude better than A2C", compare(att["standard"], att["a2c"], "<", ""),
            f"attitude error {ms(att['standard'])}° vs {ms(att['a2c'])}°")
    verdict("Fig. 13", "A2C ends with a large pitch angle (|pitch| > proposed's and > 5°)",
            compare(pit["a2c"], pit["proposed"], ">", "") if np.mean(pit["a2c"]) > 5 else "NOT SUPPORTED",
            f"|final pitch| A2C {ms(pit['a2c'])}° vs proposed {ms(pit['proposed'])}°")
    # Energy over the flown steps says nothing when the policy falls early (it flies the
    # high-thrust part of the transition only briefly, or not at all).
    a2c_surv = float(np.mean([e.survival for e in E["a2c"]]))
    for other in ("proposed", "standard"):
        claim = f"A2C uses more energy than {other} PPO"
        evidence = f"mean throttle {ms(en['a2c'])} vs {ms(en[other])}"
        if a2c_surv < 0.5:
            verdict("Fig. 14", claim, "NOT TESTED",
                    f"A2C's policies fall (survival {a2c_surv:.3f}), so their throttle over the few "
                    f"flown steps is not comparable; {evidence}")
        else:
            verdict("Fig. 14", claim, compare(en["a2c"], en[other], ">", ""), evidence)
    verdict("Fig. 14", "proposed PPO uses slightly more energy than standard PPO",
            compare(en["proposed"], en["standard"], ">", ""), f"mean throttle {ms(en['proposed'])} vs {ms(en['standard'])}")
    verdict("Fig. 15", "proposed PPO has a smaller final attitude deviation than standard PPO",
            compare(att["proposed"], att["standard"], "<", ""), f"attitude error {ms(att['proposed'])}° vs {ms(att['standard'])}°")
    md(f"PID baseline (same initial states): success {pid.success:.3f}, attitude error {pid.att:.2f}°, "
       f"mean throttle {pid.energy:.3f}.")
    md()


def main(argv):
    global OUT
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        raise ReportError("usage: report.py OUT_DIR (an existing experiments.sh output directory)")
    OUT = os.path.abspath(argv[1])
    P = read_json(os.path.join(OUT, "experiments.json"))
    for k in ("mode", "iterations", "seeds", "episodes", "checkpoints", "paper_checkpoints",
              "mass_scales", "wheelbase_scales", "schedules", "methods"):
        if k not in P:
            raise ReportError(f"{os.path.join(OUT, 'experiments.json')}: field {k!r} missing")
    body = LINES
    config_section(P)
    for f in (criterion_section, fig5, fig6, fig7, fig8, fig9, fig10, fig12, fig13):
        f(P)
    head = ["# truav: reproduction of the paper's Section 4 (generated by deploy/report.py)", "",
            f"Output directory: `{OUT}`; mode **{P['mode']}**" +
            (" — a smoke test with shrunken runs: its verdicts say nothing about the paper."
             if P["mode"] == "quick" else "."), "", "## Summary of verdicts", "",
            "| figure | claim | verdict | evidence |", "|---|---|---|---|"]
    head += [f"| {a} | {cell(b)} | **{c}** | {cell(d)} |" for a, b, c, d in VERDICTS]
    counts = {}
    for v in VERDICTS:
        k = v[2].split(" (")[0]
        counts[k] = counts.get(k, 0) + 1
    head += ["", "Totals: " + ", ".join(f"{k} {n}" for k, n in sorted(counts.items())), ""]
    with open(os.path.join(OUT, "report.md"), "w") as f:
        f.write("\n".join(head + body) + "\n")
    with open(os.path.join(OUT, "data", "verdicts.json"), "w") as f:
        json.dump([dict(figure=a, claim=b, verdict=c, evidence=d) for a, b, c, d in VERDICTS], f, indent=1)
    print(f"report.py: wrote {os.path.join(OUT, 'report.md')} ({len(VERDICTS)} verdicts: "
          + ", ".join(f"{k} {n}" for k, n in sorted(counts.items())) + ")")


if __name__ == "__main__":
    try:
        main(sys.argv)
    except ReportError as e:
        sys.stderr.write(f"report.py: {e}\n")
        sys.exit(1)
