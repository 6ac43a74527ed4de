"""The robustness cases and their bar, the one list: deploy/robustness.sh evaluates them,
deploy/robustness_table.py tabulates them, deploy/robustness_sweep.py marks them on its sweeps, and
the experiment plan takes the tilt schedules from here.

A case meets its bar when at least `min_success` of its episodes succeed (99 % for the nominal
task, 95 % for the others) and every mean |final angle| (roll, pitch, yaw) is below
MAX_MEAN_ABS_ANGLE_DEG.

Each case also has a ceiling, the share of its starts that can be flown at all, measured by
deploy/ceilings.sh in one of two ways (`ceiling_by`): for a case without chance (the airframe, the
schedule), the feasibility search (truav-feasibility: the starts a controller flies, plus those an
open-loop search over the throttle sequence saves); for a case with chance (turbulence, sensor
noise, a motor failing at a random time), the success of the model-predictive controller, which
plans on the nominal model and does not know the draws. Judged against its ceiling
(meets_ceiling_bar), a case whose ceiling is at least CEILING_FULL has the bar above; one whose
ceiling is lower needs a success within CEILING_MARGIN of it. The nominal task always needs its 99 %.

As a program (python3 -m truavlib.cases): prints one case a line, "name|config|flags" (config
relative to the repository, flags separated by spaces), for shell scripts.
"""
from dataclasses import dataclass
from typing import Union

NOMINAL_MIN_SUCCESS = 0.99
CASE_MIN_SUCCESS = 0.95
MAX_MEAN_ABS_ANGLE_DEG = 3.0
CEILING_FULL = 0.99
CEILING_MARGIN = 0.05
SEARCH = "search"  # the ceiling by the feasibility search
MPC = "mpc"  # the ceiling by the model-predictive controller

NOMINAL_CONFIG = "configs/cases/nominal.pbtxt"
# The rotor tilt schedules of Eq. 12 (truav-eval --tilt-schedule).
TILT_SCHEDULES = ["linear", "power", "sine", "quadratic"]


@dataclass(frozen=True)
class Case:
    """One robustness case: `name` is robustness.sh's output directory and table row, `label` the
    sweep table's row; evaluated with `config` (repository-relative) and the extra truav-eval
    `flags`. The robustness sweep `sweep` passes through it at `value`."""
    name: str
    label: str
    config: str
    flags: tuple
    sweep: str
    value: Union[float, str]
    ceiling_by: str = SEARCH
    min_success: float = CASE_MIN_SUCCESS

    def meets(self, success_rate, angles_deg):
        """The bar: success >= min_success and every mean |final angle| < the bound."""
        return success_rate >= self.min_success and max(angles_deg) < MAX_MEAN_ABS_ANGLE_DEG

    def _full_bar(self, ceiling):
        """Whether the case is held to meets() against `ceiling`: a ceiling of at least
        CEILING_FULL, and always for the nominal task."""
        return ceiling >= CEILING_FULL or self.min_success > CASE_MIN_SUCCESS

    def meets_ceiling_bar(self, success_rate, angles_deg, ceiling):
        """The bar held to the case's ceiling: the bar of meets() where _full_bar, otherwise a
        success at least the ceiling less CEILING_MARGIN."""
        if self._full_bar(ceiling):
            return self.meets(success_rate, angles_deg)
        return success_rate >= ceiling - CEILING_MARGIN - 1e-12

    def ceiling_bar_text(self, ceiling):
        """What meets_ceiling_bar asks of this case, in words."""
        if self._full_bar(ceiling):
            return f">= {100 * self.min_success:g} %, < {MAX_MEAN_ABS_ANGLE_DEG:g} deg"
        return f">= {100 * (ceiling - CEILING_MARGIN):.1f} % (ceiling - {100 * CEILING_MARGIN:g})"


def bar_values(summary):
    """What the bar judges in a truav-eval summary.json (parsed): the success rate and the three
    mean |final angle| (roll, pitch, yaw) in deg."""
    return summary["success_rate"], [summary[k]["mean_abs"] for k in
                                     ("final_roll_deg", "final_pitch_deg", "final_yaw_deg")]


def _cases():
    cases = [Case("nominal", "nominal", NOMINAL_CONFIG, (), "mass", 1.0, SEARCH,
                  NOMINAL_MIN_SUCCESS)]
    for x in (0.7, 1.1, 1.3):
        cases.append(Case(f"mass_{x}", f"mass x{x}", NOMINAL_CONFIG, ("--mass-scale", str(x)),
                          "mass", x))
    for x in (0.7, 1.5):
        cases.append(Case(f"wheelbase_{x}", f"wheelbase x{x}", NOMINAL_CONFIG,
                          ("--wheelbase-scale", str(x)), "wheelbase", x))
    for s in TILT_SCHEDULES:
        cases.append(Case(f"tilt_{s}", f"tilt {s}", NOMINAL_CONFIG, ("--tilt-schedule", s),
                          "tilt", s))
    # Dryden W20 = 7.7 and 15.4 m/s are light and moderate turbulence; the sensor levels at x1;
    # one motor at 0.7.
    cases.append(Case("turbulence_light", "light turbulence",
                      "configs/cases/turbulence_light.pbtxt", (), "turbulence", 7.7, MPC))
    cases.append(Case("turbulence_moderate", "moderate turbulence",
                      "configs/cases/turbulence_moderate.pbtxt", (), "turbulence", 15.4, MPC))
    cases.append(Case("sensor_noise", "sensor noise", "configs/cases/sensor_noise.pbtxt", (),
                      "sensors", 1, MPC))
    cases.append(Case("motor_70", "one motor at 70 %", "configs/cases/motor_70.pbtxt", (),
                      "motor", 0.7, MPC))
    return cases


CASES = _cases()


def bar_text():
    """The bar in words, as the tables state it."""
    return (f">= {100 * CASE_MIN_SUCCESS:g} % success and every mean |final angle| < "
            f"{MAX_MEAN_ABS_ANGLE_DEG:g} deg; the nominal task >= {100 * NOMINAL_MIN_SUCCESS:g} %")


def main():
    for c in CASES:
        print(f"{c.name}|{c.config}|{' '.join(c.flags)}")


if __name__ == "__main__":
    main()
