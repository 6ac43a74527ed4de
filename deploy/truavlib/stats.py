"""Statistics and verdict rules of truav's experiments, in one place.

Over training seeds: the mean and the sample standard deviation (n - 1), and the comparison of two
methods by the difference of their seed means against its standard error. Over the episodes of one
evaluation: weighted window means of the per-step aggregates. And the bars the tools judge by:
the success bar of deploy/criterion.py and the test-set criterion of deploy/verdict.py (the
robustness cases' bar is with the cases, truavlib/cases.py).

Verdict words: SUPPORTED, CONTRADICTED, INCONCLUSIVE (within seed spread), NOT SUPPORTED (a
threshold claim that fails), NOT TESTED (the run cannot decide it).
"""
import math

SUPPORTED = "SUPPORTED"
CONTRADICTED = "CONTRADICTED"
INCONCLUSIVE = "INCONCLUSIVE (within seed spread)"
NOT_SUPPORTED = "NOT SUPPORTED"
NOT_TESTED = "NOT TESTED"
ONE_SEED = " (1 seed, sign only)"

OPS = {
    "<": lambda x, b: x < b,
    "<=": lambda x, b: x <= b,
    ">": lambda x, b: x > b,
    ">=": lambda x, b: x >= b,
    "==": lambda x, b: x == b,
}


def _floats(v):
    return [float(x) for x in v]


def mean(v):
    v = _floats(v)
    if not v:
        raise ValueError("mean of no values")
    return math.fsum(v) / len(v)


def sample_var(v):
    """Variance with n - 1 in the denominator (needs two values)."""
    v = _floats(v)
    if len(v) < 2:
        raise ValueError("a sample variance needs at least two values")
    m = mean(v)
    return math.fsum((x - m) ** 2 for x in v) / (len(v) - 1)


def sample_sd(v):
    return math.sqrt(sample_var(v))


def mean_spread(v):
    """'mean ± sd' over seeds (3 and 2 significant digits); one value alone; 'n/a' for none."""
    v = _floats(v)
    if not v:
        return "n/a"
    if len(v) == 1:
        return f"{v[0]:.3g}"
    return f"{mean(v):.3g} ± {sample_sd(v):.2g}"


def se_of_difference(a, b):
    """Standard error of mean(a) - mean(b): sqrt(s_a^2 / n_a + s_b^2 / n_b)."""
    return math.sqrt(sample_var(a) / len(a) + sample_var(b) / len(b))


def seed_compare(a, b, direction, standard_errors=2.0):
    """Verdict on the claim 'A <direction> B' ('<' or '>') from per-seed values a and b.

    SUPPORTED when the difference of the seed means has the claimed sign and exceeds
    `standard_errors` times its standard error; CONTRADICTED when it has the opposite sign beyond
    that; INCONCLUSIVE otherwise. With one seed on either side there is no spread: the sign alone
    decides, marked '1 seed'."""
    if direction not in ("<", ">"):
        raise ValueError(f"direction {direction!r}: must be '<' or '>'")
    a, b = _floats(a), _floats(b)
    if not a or not b:
        raise ValueError("seed_compare needs at least one value on each side")
    d = mean(a) - mean(b)
    sign_ok = d < 0 if direction == "<" else d > 0
    if len(a) < 2 or len(b) < 2:
        return (SUPPORTED if sign_ok else CONTRADICTED) + ONE_SEED
    if d != 0 and abs(d) > standard_errors * se_of_difference(a, b):
        return SUPPORTED if sign_ok else CONTRADICTED
    return INCONCLUSIVE


def threshold(ok):
    """A claim about a single policy or a stated bar: SUPPORTED or NOT SUPPORTED."""
    return SUPPORTED if ok else NOT_SUPPORTED


def check(value, op, bound):
    if op not in OPS:
        raise ValueError(f"operator {op!r}: must be one of {', '.join(OPS)}")
    return OPS[op](value, bound)


def verdict_word(verdict):
    """The verdict without its note: 'INCONCLUSIVE (within seed spread)' -> 'INCONCLUSIVE'."""
    return verdict.split(" (")[0]


def verdict_counts(verdicts):
    counts = {}
    for v in verdicts:
        k = verdict_word(v)
        counts[k] = counts.get(k, 0) + 1
    return dict(sorted(counts.items()))


# ---------------------------------------------------------------- per-step and per-run measures
def window_mean(steps, n, values, first, last):
    """Mean over steps first..last of a per-step signal, each step weighted by the episodes still
    flying there (n); NaN when no episode flies in the window."""
    num = den = 0.0
    for s, k, v in zip(steps, n, values):
        if first <= s <= last and k > 0:
            num += k * float(v)
            den += k
    return num / den if den > 0 else float("nan")


def last_share(values, share=0.1):
    """Mean of the last max(1, floor(len * share)) values (e.g. the last 10 % of iterations)."""
    values = _floats(values)
    if not values:
        raise ValueError("last_share of no values")
    k = max(1, int(len(values) * share + 1e-9))
    return mean(values[-k:])


def first_reaching(iterations, values, bar):
    """The first iteration whose value is >= bar, or NaN when none is."""
    for it, v in zip(iterations, values):
        if float(v) >= bar:
            return float(it)
    return float("nan")


def plateau(iterations, values, window, within, share=0.1):
    """Where a noisy curve reaches its maximum: its running mean over `window` values, the first
    iteration at which that mean comes within `within` of its range (max - min) of its maximum,
    and how much of the range the mean of its last `share` of values keeps (1: at the maximum,
    0: back at the minimum). (NaN, NaN) when there are fewer than `window` values or the range is
    0."""
    v = _floats(values)
    if len(v) < window or window < 1:
        return float("nan"), float("nan")
    run, acc = [], sum(v[:window])
    run.append(acc / window)
    for k in range(window, len(v)):
        acc += v[k] - v[k - window]
        run.append(acc / window)
    top, bottom = max(run), min(run)
    if top == bottom:
        return float("nan"), float("nan")
    reached = first_reaching(list(iterations)[window - 1:], run, top - within * (top - bottom))
    return reached, (last_share(run, share) - bottom) / (top - bottom)


def keep_last_per_iteration(iterations):
    """Row indices that keep the last row of every iteration, in iteration order (a resumed
    learner may have repeated iterations after its last checkpoint)."""
    last = {}
    for i, it in enumerate(iterations):
        last[int(it)] = i
    return [last[k] for k in sorted(last)]


def coping(survival, success, min_survival, min_success_of_nominal, nominal_key="1.0"):
    """Where a policy copes across a sweep of scales, evaluated once per seed.

    survival, success: scale (str) -> per-seed values. It copes at a scale when the seed means
    give survival >= min_survival and success >= min_success_of_nominal times the mean success at
    the nominal scale (1 when the nominal scale was not evaluated). Returns (ok per scale, the
    contiguous coping range (lo, hi) around the nominal scale or None when it does not cope
    there, the nominal success)."""
    scales = sorted(survival, key=float)
    nominal = mean(success[nominal_key]) if nominal_key in success else 1.0
    ok = {x: mean(survival[x]) >= min_survival and mean(success[x]) >= min_success_of_nominal * nominal
          for x in scales}
    i = scales.index(nominal_key) if nominal_key in scales else 0
    lo = hi = i
    while lo - 1 >= 0 and ok[scales[lo - 1]]:
        lo -= 1
    while hi + 1 < len(scales) and ok[scales[hi + 1]]:
        hi += 1
    rng = (scales[lo], scales[hi]) if ok.get(scales[i]) else None
    return ok, rng, nominal


# ---------------------------------------------------------------- bars of the tools
# deploy/criterion.py's default bar: the share of episodes that succeed, and the bound on every
# mean |final angle| (deg).
SUCCESS_BAR_MIN_SUCCESS = 0.99
SUCCESS_BAR_MAX_DEG = 2.0


def meets_success_bar(success_rate, angles_deg, min_success=SUCCESS_BAR_MIN_SUCCESS,
                      max_deg=SUCCESS_BAR_MAX_DEG):
    """deploy/criterion.py's bar: success >= min_success and every mean |final angle| < max_deg."""
    return success_rate >= min_success and max(angles_deg) < max_deg


def test_verdict(summary):
    """deploy/verdict.py's test-set verdict: (met, the bar in words) as truav-eval judged the run's
    criterion (dist.stop_at_criterion) and wrote it into summary.json's "criterion". KeyError when
    summary.json has no verdict (its config had no dist section)."""
    c = summary["criterion"]
    bar = (f">= {100 * c['min_success_rate']:g} % success, mean |final angle| < "
           f"{c['max_mean_abs_angle_deg']:g} deg, mean speed in [{c['min_mean_speed_m_s']:g}, "
           f"{c['max_mean_speed_m_s']:g}] m/s")
    return bool(c["met"]), bar
