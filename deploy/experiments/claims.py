"""The paper's claims as deploy/report.py judges them, section by section in report order, with
the params and rule texts of the sections (the kinds of claim and how each is judged:
truavlib/claims.py).
"""
from truavlib.cases import TILT_SCHEDULES
from truavlib.claims import Claims, Cond, Gate, Section, Seeds, Threshold, group
from truavlib.stats import NOT_SUPPORTED, NOT_TESTED

# The seed rule: a difference of seed means beyond this many standard errors decides.
STANDARD_ERRORS = 2

SECTIONS = {
    "fig5": Section({"survive_bar": 0.975, "last_share": 0.1}),
    "fig6": Section(
        {"flying_survival": 0.5},
        "Rules: the first checkpoint falls (survival < {flying_survival_pct} %); the last completes "
        "the transition (survival ≥ 95 %); the last has a smaller attitude error (mean of |final "
        "roll|, |pitch|, |yaw|) than every earlier checkpoint that survives ≥ "
        "{flying_survival_pct} %, and below 5°; and uses less throttle than those checkpoints."),
    "fig9": Section(
        {"min_survival": 0.95, "min_success_of_nominal": 0.9, "claim_range": [0.9, 1.1]},
        "Rule: the policy copes at a scale when, averaged over seeds, survival ≥ "
        "{min_survival_pct} % and success ≥ {min_success_of_nominal_pct} % of its success at scale "
        "1.0. The claim is taken as SUPPORTED when it copes at every tested scale within ±10 % "
        "({claim_range[0]}-{claim_range[1]}). Note the motors give at most 4 × 0.3 = 1.2 × the "
        "nominal weight, so hover is impossible from mass × 1.2 on."),
    "fig10": Section(
        {"min_survival": 0.95, "min_success_of_nominal": 0.9, "range": [0.7, 1.3],
         "max_vx_change_m_s": 1, "max_pitch_change_deg": 3, "max_z_change_m": 0.5},
        "Rules: coping as for Fig. 9. \"Small change\": at every coping scale within "
        "{range[0]}-{range[1]} the seed-mean final vx, pitch and z differ from scale 1.0 by less "
        "than {max_vx_change_m_s} m/s, {max_pitch_change_deg}° and {max_z_change_m} m. Asymmetry: "
        "the attitude error and the jitter at scale 0.5 exceed those at 1.5 (seed rule)."),
    "fig12": Section(
        {},
        "Rule: per schedule, seed means of final vx ≥ 8 m/s (the success criterion's speed), "
        "attitude error < 5° and success ≥ 90 %."),
}

PROPOSED, STANDARD = group("methods", method="proposed"), group("methods", method="standard")
NO_JITTER, A2C = group("methods", method="no_jitter"), group("methods", method="a2c")
WITH_WITHOUT = "{label}: {a} with vs {b} without"
A2C_FALLS = Gate("a", "survival", ">=", 0.5, NOT_TESTED,
                 "A2C's policies fall (survival {gate:.3f}), so their throttle over the few flown "
                 "steps is not comparable; {evidence}")

CLAIMS = [
    Threshold("fig5_no_falls", "fig5", "Fig. 5",
              "proposed method learns to keep the UAV from falling (default hyperparameters)",
              "surviving share of the last 10 % of iterations per seed {shares}, first reached ≥ "
              "{survive_bar} at iteration {first}",
              conditions=[Cond("min_surviving_share", ">=", "survive_bar")]),
    Threshold("fig5_paper_1500", "fig5", "Fig. 5", "paper.pbtxt: no falls after 1500 iterations",
              "surviving share around iteration {iteration}: {share_at_iteration:.3f}",
              conditions=[Cond("share_at_iteration", ">=", "survive_bar")],
              requires=[Cond("last_iteration", ">=", "iteration")],
              untested_evidence="the run stops at iteration {last_iteration}; mean episode "
                                "length there {last_length:.1f} of 200, surviving share "
                                "{last_share:.3f}",
              params={"iteration": 1500}),
    Threshold("fig5_paper_max_reward", "fig5", "Fig. 5",
              "paper.pbtxt: the maximum reward is reached after 5000 iterations",
              "the return's {window}-iteration running mean comes within {within_pct} % of its "
              "range of its maximum at iteration {max_reward_iteration:.0f} and keeps "
              "{max_reward_held:.2f} of its range over the last 10 % of iterations",
              conditions=[Cond("max_reward_iteration", ">=", "earliest"),
                          Cond("max_reward_iteration", "<=", "latest"),
                          Cond("max_reward_held", ">=", "held")],
              requires=[Cond("last_iteration", ">=", "length")],
              untested_evidence="the run stops at iteration {last_iteration} of the paper's "
                                "{length}",
              # "after 5000 iterations": 5000 +- 20 %, within a run of the paper's length.
              params={"window": 100, "within": 0.02, "earliest": 4000, "latest": 6000,
                      "held": 0.9, "length": 8000}),

    Threshold("fig6_early_falls", "fig6", "Fig. 6",
              "early checkpoint (iteration {first_iteration}) cannot complete the transition",
              "survival {first_survival:.3f}, mean length {first_length:.0f} steps",
              conditions=[Cond("first_survival", "<", "flying_survival")]),
    Threshold("fig6_final_completes", "fig6", "Fig. 6", "the final policy completes the transition",
              "survival {last_survival:.3f}", conditions=[Cond("last_survival", ">=", 0.95)]),
    Threshold("fig6_attitude_improves", "fig6", "Fig. 6",
              "attitude at the end improves with training and ends near the desired value",
              "attitude error {attitudes} at iterations {checkpoints}",
              conditions=[Cond("last_attitude", "<", 5),
                          Cond("last_minus_best_earlier_attitude", "<", 0)]),
    Threshold("fig6_less_energy", "fig6", "Fig. 6",
              "the final policy uses less energy than earlier (flying) checkpoints",
              "mean throttle {energies}",
              conditions=[Cond("last_minus_least_earlier_energy", "<", 0)],
              requires=[Cond("earlier_flying", ">=", 1)],
              untested_evidence="mean throttle {energies}"),

    Seeds("fig7_front_level", "fig7", "Fig. 7", "lower front-motor output at the end", WITH_WITHOUT,
          "front_level_150_200", PROPOSED, "<", NO_JITTER),
    Seeds("fig7_front_spread", "fig7", "Fig. 7", "narrower front-motor band at the end",
          WITH_WITHOUT, "front_spread_150_200", PROPOSED, "<", NO_JITTER),
    Seeds("fig7_rear_spread", "fig7", "Fig. 7", "narrower rear-motor band at 100-150 steps",
          WITH_WITHOUT, "rear_spread_100_150", PROPOSED, "<", NO_JITTER),
    Seeds("fig7_rear_oscillation", "fig7", "Fig. 7", "less rear-motor oscillation at 100-150 steps",
          WITH_WITHOUT, "rear_oscillation_100_150", PROPOSED, "<", NO_JITTER),
    Seeds("fig7_jitter", "fig7", "Fig. 7", "the jitter cost reduces output jitter", WITH_WITHOUT,
          "jitter", PROPOSED, "<", NO_JITTER),

    Seeds("fig8_roll", "fig8", "Fig. 8", "f(i_t) reduces the final roll deviation",
          "|final roll| {a}° with vs {b}° without", "abs_final_roll", NO_JITTER, "<", STANDARD),
    Seeds("fig8_yaw", "fig8", "Fig. 8", "f(i_t) reduces the final yaw deviation",
          "|final yaw| {a}° with vs {b}° without", "abs_final_yaw", NO_JITTER, "<", STANDARD),

    Threshold("fig9_mass", "fig9", "Fig. 9", "adapts to take-off weight changes without retraining",
              "{coping}", conditions=[Cond("not_coping_in_range", "==", 0)]),

    Threshold("fig10_small_change", "fig10", "Fig. 10",
              "small change of speed, pitch and altitude with the wheelbase",
              "{coping}; {small_ok}/{small_checked} coping scales in {range[0]}-{range[1]} within "
              "the tolerances",
              conditions=[Cond("small_checked", ">=", 1), Cond("small_failed", "==", 0)]),
    Seeds("fig11_attitude", "fig10", "Fig. 11",
          "a smaller wheelbase hurts attitude control more than a larger one",
          "attitude error {a}° at x0.5 vs {b}° at x1.5", "attitude_error",
          group("wheelbase", x="0.5"), ">", group("wheelbase", x="1.5")),
    Seeds("fig11_jitter", "fig10", "Fig. 11", "a smaller wheelbase makes the throttle jitter more",
          "|Δthr| per step {a} at x0.5 vs {b} at x1.5", "jitter",
          group("wheelbase", x="0.5"), ">", group("wheelbase", x="1.5")),
]

for x in TILT_SCHEDULES:
    CLAIMS.append(Threshold(
        f"fig12_schedule_{x}", "fig12", "Fig. 12",
        f"{x} schedule: desired speed and small attitude deviation",
        "vx {vx:.2f} m/s, attitude error {attitude:.2f}°, success {success:.3f}",
        conditions=[Cond("vx", ">=", 8), Cond("attitude", "<", 5), Cond("success", ">=", 0.9)],
        item=x))

CLAIMS += [
    Seeds("fig13_proposed_vs_a2c", "fig13", "Fig. 13",
          "proposed PPO controls attitude better than A2C", "attitude error {a}° vs {b}°",
          "attitude_error", PROPOSED, "<", A2C),
    Seeds("fig13_standard_vs_a2c", "fig13", "Fig. 13",
          "standard PPO controls attitude better than A2C", "attitude error {a}° vs {b}°",
          "attitude_error", STANDARD, "<", A2C),
    Seeds("fig13_a2c_pitch", "fig13", "Fig. 13",
          "A2C ends with a large pitch angle (|pitch| > proposed's and > 5°)",
          "|final pitch| A2C {a}° vs proposed {b}°", "abs_final_pitch", A2C, ">", PROPOSED,
          gate=Gate("a", "abs_final_pitch", ">", 5, NOT_SUPPORTED)),
    Seeds("fig14_a2c_vs_proposed", "fig13", "Fig. 14", "A2C uses more energy than proposed PPO",
          "mean throttle {a} vs {b}", "energy", A2C, ">", PROPOSED, gate=A2C_FALLS),
    Seeds("fig14_a2c_vs_standard", "fig13", "Fig. 14", "A2C uses more energy than standard PPO",
          "mean throttle {a} vs {b}", "energy", A2C, ">", STANDARD, gate=A2C_FALLS),
    Seeds("fig14_proposed_vs_standard", "fig13", "Fig. 14",
          "proposed PPO uses slightly more energy than standard PPO", "mean throttle {a} vs {b}",
          "energy", PROPOSED, ">", STANDARD),
    Seeds("fig15_proposed_vs_standard", "fig13", "Fig. 15",
          "proposed PPO has a smaller final attitude deviation than standard PPO",
          "attitude error {a}° vs {b}°", "attitude_error", PROPOSED, "<", STANDARD),
]

TABLE = Claims(CLAIMS, SECTIONS, STANDARD_ERRORS, name="experiments.claims")
