"""The building blocks of an experiment plan (deploy/experiments/plan.py writes the plan with them):
the parameters of a mode, the trainings, the stages that run in order, the report's grid plots,
and the checks and look-ups the driver and the report need.

A plan is plain Python: deploy/experiments/plan.py resolves a Mode into Params (reading config
fields with truav-config), then builds a Plan from them with for loops; a training is referred to
by its Train object, an evaluation by its group and loop variables. Every problem is a PlanError
naming the training, evaluation or plot it is about.
"""
import os
from dataclasses import asdict, dataclass, field, fields
from typing import Optional, Union

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class PlanError(Exception):
    pass


# ------------------------------------------------------------------ parameters
@dataclass(frozen=True)
class Field:
    """An integer field of a config (repository-relative path), read with truav-config --get."""
    config: str
    field: str


@dataclass(frozen=True)
class Kept:
    """The n-th kept policy of a run: iteration n x dist.keep_policy_every_iterations."""
    n: int


@dataclass(frozen=True)
class Share:
    """Iterations x p / q, rounded down to a kept policy."""
    p: int
    q: int


FINAL = "final"  # a checkpoint at the run's last iteration
Count = Union[int, Field]


@dataclass(frozen=True)
class Mode:
    """What a mode (full, quick) sets; Field values are read from the configs."""
    seeds: list
    episodes: int
    iterations: Count
    checkpoints: list  # of Kept, Share, FINAL or an iteration
    paper_iterations: int
    paper_checkpoints: list
    default_iterations: Count
    robust_iterations: Count
    mass_scales: list
    wheelbase_scales: list


@dataclass(frozen=True)
class Params:
    """A mode resolved: every count an integer, the checkpoints iterations. Written to the output
    directory's experiments.json, from which the report builds the same plan again."""
    mode: str
    seeds: list
    episodes: int
    iterations: int
    checkpoints: list
    paper_iterations: int
    paper_checkpoints: list
    default_iterations: int
    robust_iterations: int
    mass_scales: list
    wheelbase_scales: list
    keep_every: int
    eval_seed: int
    methods: list
    schedules: list
    paper_config: str
    first_domain: int
    update_threads_max: int

    @property
    def method_configs(self):
        return {m: f"configs/compare/{m}.pbtxt" for m in self.methods}

    def to_json(self):
        return asdict(self)

    @classmethod
    def from_json(cls, data, where):
        names = [f.name for f in fields(cls)]
        missing = [n for n in names if n not in data]
        if missing:
            raise PlanError(f"{where}: field(s) {', '.join(missing)} missing (written by "
                            "deploy/experiments.sh)")
        return cls(**{n: data[n] for n in names})


def check_int(v, where, minimum):
    if isinstance(v, bool) or not isinstance(v, int):
        raise PlanError(f"{where}: expected an integer, got {v!r}")
    if v < minimum:
        raise PlanError(f"{where}: must be >= {minimum} (got {v})")
    return v


def resolve(name, mode, shared, config_int):
    """Params of `mode` (called `name`). `shared`: the fields every mode has (keep_every may be a
    Field); config_int(config path, field) reads an integer field of a resolved config."""
    def count(v, where):
        if isinstance(v, Field):
            v = config_int(config_path(v.config, where), v.field)
        return v

    need = {f.name for f in fields(Params)} - {f.name for f in fields(Mode)} - {"mode"}
    if set(shared) != need:
        raise PlanError(f"the shared parameters lack {sorted(need - set(shared))} and have "
                        f"unknown {sorted(set(shared) - need)} (expected: {sorted(need)})")
    values = {f.name: count(getattr(mode, f.name), f"modes[{name!r}].{f.name}")
              for f in fields(mode) if f.name != "checkpoints"}
    values.update({k: count(v, k) for k, v in shared.items()})
    where = f"modes[{name!r}]"
    check_int(values["iterations"], f"{where}.iterations", 1)
    check_int(values["episodes"], f"{where}.episodes", 1)
    if not isinstance(values["seeds"], list) or not values["seeds"]:
        raise PlanError(f"{where}.seeds: expected a list of seeds")
    for s in values["seeds"]:
        check_int(s, f"{where}.seeds", 0)
    keep = values["keep_every"]
    if isinstance(keep, bool) or not isinstance(keep, int) or keep <= 0:
        raise PlanError(f"{where}.checkpoints: needs keep_every > 0 (the runs' "
                        f"dist.keep_policy_every_iterations; got {keep!r})")
    values["checkpoints"] = checkpoints(mode.checkpoints, values["iterations"], keep,
                                        f"{where}.checkpoints")
    return Params(mode=name, **values)


def checkpoints(spec, iterations, keep, where):
    """The iterations of the checkpoint specs (Kept, Share, FINAL or an iteration)."""
    out = []
    for i, c in enumerate(spec):
        if c == FINAL:
            k = iterations
        elif isinstance(c, Kept):
            k = check_int(c.n, f"{where}[{i}].n", 1) * keep
        elif isinstance(c, Share):
            p, q = check_int(c.p, f"{where}[{i}].p", 1), check_int(c.q, f"{where}[{i}].q", 1)
            k = iterations * p // q // keep * keep
        elif isinstance(c, int) and not isinstance(c, bool):
            k = c
        else:
            raise PlanError(f"{where}[{i}]: {c!r} is not an iteration, FINAL, Kept(n) or "
                            "Share(p, q)")
        out.append(k)
    return out


def config_path(config, where):
    """The absolute path of a repository-relative config, which must exist."""
    p = config if os.path.isabs(config) else os.path.join(ROOT, config)
    if not os.path.isfile(p):
        raise PlanError(f"{where}: config {config!r}: no such file")
    return p


# ------------------------------------------------------------------ trainings and controllers
@dataclass(eq=False)
class Train:
    """A training: `config` (repository-relative) with learn.seed `seed`, trained to
    dist.max_iterations = iterations (learn.total_iterations too when given, and the `dist`
    fields given) and kept as train/<name>/snapshots/iter_<iterations>.bin. With init_from, its
    learner starts from that earlier training's final checkpoint (truav-launch --init-from)."""
    name: str
    config: str
    seed: int
    iterations: int
    total_iterations: Optional[int] = None
    dist: dict = field(default_factory=dict)
    init_from: Optional["Train"] = None
    index: int = -1  # its place among the plan's trainings (set by Plan.train)

    def checkpoint(self, out):
        """The learner checkpoint this training ends with."""
        return os.path.join(out, "train", self.name, "checkpoint.bin")

    def policy(self, out, iteration=None):
        """The policy file of this run at `iteration` (default and at its last iteration: the
        snapshot of its final checkpoint; earlier: the policy it kept then)."""
        it = self.iterations if iteration is None else iteration
        if it == self.iterations:
            return os.path.join(out, "train", self.name, "snapshots", f"iter_{it}.bin")
        return os.path.join(out, "train", self.name, "policies", f"policy-{it:07d}.bin")


@dataclass(frozen=True, eq=False)
class Policy:
    """A trained policy as the controller: the run's final one, or the one kept at `iteration`."""
    run: Train
    iteration: Optional[int] = None

    def flags(self, out):
        return ["--policy", self.run.policy(out, self.iteration)]


@dataclass(frozen=True)
class Builtin:
    """A controller built into truav-eval (--controller NAME), e.g. pid."""
    name: str

    def flags(self, out):
        return ["--controller", self.name]


PID = Builtin("pid")


# ------------------------------------------------------------------ stages
@dataclass(eq=False)
class Eval:
    """One truav-eval run: its output eval/<out>, the config, the controller and extra flags.
    `group` and `vars` (the loop variables, as strings) are how the report and the claims find
    it."""
    group: str
    vars: dict
    out: str
    config: str
    controller: Union[Policy, Builtin]
    flags: list = field(default_factory=list)


@dataclass(eq=False)
class TrainStage:
    runs: list


@dataclass(eq=False)
class Criterion:
    """deploy/criterion.py on a training (every policy it kept), with `config`, logged to
    logs/<log>."""
    label: str
    run: Train
    config: str
    log: str


@dataclass(eq=False)
class Evaluate:
    label: str
    evals: list


@dataclass(eq=False)
class Sweep:
    """deploy/robustness_sweep.py into <out> with the named controllers."""
    label: str
    out: str
    log: str
    controllers: list  # of (name, Policy or Builtin)


@dataclass(eq=False)
class RobustnessCases:
    """deploy/robustness.sh into <out> with one controller (the robust training of `seed`)."""
    label: str
    out: str
    controller: Union[Policy, Builtin]
    log: str
    seed: int


@dataclass(frozen=True)
class Curve:
    label: str
    group: str
    given: dict


@dataclass(frozen=True)
class Plot:
    """A grid plot of the report: per panel a signal (steps_agg.csv column prefix, panel title),
    one curve per evaluation."""
    name: str
    title: str
    signals: list
    curves: list
    columns: int = 3


# ------------------------------------------------------------------ the plan
class Plan:
    """The stages in the order they run, the report's plots and sections; built by
    deploy/experiments/plan.py."""

    def __init__(self, params):
        self.P = params
        self.stages, self.plots, self.sections = [], [], []
        self._runs = {}
        self._evals = {}  # (group, vars as sorted (name, str) pairs) -> Eval

    # -------------------------------------------------------------- building
    def train(self, *runs):
        """A stage of trainings; returns them (a single one alone)."""
        for r in runs:
            where = f"training {r.name!r}"
            if r.name in self._runs:
                raise PlanError(f"{where} is planned twice")
            config_path(r.config, where)
            check_int(r.seed, f"{where}: seed", 0)
            check_int(r.iterations, f"{where}: iterations", 1)
            if r.total_iterations is not None:
                check_int(r.total_iterations, f"{where}: total_iterations", 1)
            if r.init_from is not None and self._runs.get(r.init_from.name) is not r.init_from:
                raise PlanError(f"{where}: init_from {r.init_from.name!r} is not a training "
                                "planned before it")
            r.index = len(self._runs)
            self._runs[r.name] = r
        self.stages.append(TrainStage(list(runs)))
        return runs[0] if len(runs) == 1 else list(runs)

    def _controller(self, c, where):
        if isinstance(c, Policy):
            if self._runs.get(c.run.name) is not c.run:
                raise PlanError(f"{where}: policy of {c.run.name!r}, which is not a training of "
                                f"the plan (trainings: {', '.join(self._runs)})")
            if c.iteration is not None:
                check_int(c.iteration, f"{where}: policy iteration", 1)
        elif not isinstance(c, Builtin):
            raise PlanError(f"{where}: controller {c!r} is not a Policy or a Builtin")

    def criterion(self, label, run, config, log):
        if self._runs.get(run.name) is not run:
            raise PlanError(f"criterion {label!r}: {run.name!r} is not a training of the plan")
        config_path(config, f"criterion {label!r}")
        self.stages.append(Criterion(label, run, config, log))

    def evaluate(self, label, evals):
        for e in evals:
            where = f"evaluation {e.out!r}"
            config_path(e.config, where)
            self._controller(e.controller, where)
            e.vars = {k: str(v) for k, v in e.vars.items()}
            key = (e.group, tuple(sorted(e.vars.items())))
            if key in self._evals:
                raise PlanError(f"{where}: group {e.group!r} with {e.vars} is also "
                                f"{self._evals[key].out!r}")
            same = [o for (g, _), o in self._evals.items() if g == e.group]
            if same and set(same[0].vars) != set(e.vars):
                raise PlanError(f"{where}: group {e.group!r} is indexed by "
                                f"{sorted(same[0].vars)}, not {sorted(e.vars)}")
            self._evals[key] = e
        self.stages.append(Evaluate(label, list(evals)))

    def sweep(self, label, out, log, controllers):
        for name, c in controllers:
            self._controller(c, f"sweep controller {name!r}")
        self.stages.append(Sweep(label, out, log, list(controllers)))

    def robustness_cases(self, label, out, controller, log, seed):
        self._controller(controller, f"robustness cases {out!r}")
        self.stages.append(RobustnessCases(label, out, controller, log, seed))

    def plot(self, name, title, signals, curves, columns=3):
        if any(p.name == name for p in self.plots):
            raise PlanError(f"plot {name!r} is planned twice")
        self.plots.append(Plot(name, title, list(signals), list(curves), columns))

    # -------------------------------------------------------------- queries
    @property
    def runs(self):
        """Every training of the plan, in order, by name."""
        return dict(self._runs)

    def evals(self):
        return list(self._evals.values())

    def plot_named(self, name):
        for p in self.plots:
            if p.name == name:
                return p
        raise PlanError(f"plot {name!r} is not in the plan (the report draws it)")

    def find_eval(self, group, given):
        """The evaluation of `group` with loop variables `given` (all of them)."""
        given = {k: str(v) for k, v in given.items()}
        evals = [e for (g, _), e in self._evals.items() if g == group]
        if not evals:
            groups = sorted({g for g, _ in self._evals})
            raise PlanError(f"no evaluation group {group!r} (groups: {', '.join(groups)})")
        keys = sorted(evals[0].vars)
        if sorted(given) != keys:
            raise PlanError(f"group {group!r} is indexed by {keys or 'nothing'}, not "
                            f"{sorted(given)}")
        e = self._evals.get((group, tuple(sorted(given.items()))))
        if e is None:
            for var in keys:
                items = list(dict.fromkeys(x.vars[var] for x in evals))
                if given[var] not in items:
                    raise PlanError(f"group {group!r} has no {var} = {given[var]} (the plan "
                                    f"evaluates {var} in {', '.join(items)})")
            raise PlanError(f"group {group!r} has no evaluation with {given}")
        return e

    def eval_dir(self, out, group, given):
        return os.path.join(out, "eval", self.find_eval(group, given).out)

    def check_policies(self, keep_every_of):
        """Every evaluated policy must be one its training keeps: its final iteration, or a
        multiple of its dist.keep_policy_every_iterations (keep_every_of(run) gives it)."""
        for e in self.evals():
            c = e.controller
            if not isinstance(c, Policy) or c.iteration is None or c.iteration == c.run.iterations:
                continue
            r, it = c.run, c.iteration
            keep = keep_every_of(r)
            if it > r.iterations or keep <= 0 or it % keep != 0:
                raise PlanError(
                    f"evaluation {e.out!r}: iteration {it} is not a kept policy of {r.name}, a "
                    f"{r.iterations}-iteration run keeping its policy every {keep} iterations "
                    "(dist.keep_policy_every_iterations)")

    def check_plots(self):
        """Every curve of every plot is an evaluation of the plan."""
        for p in self.plots:
            for c in p.curves:
                try:
                    self.find_eval(c.group, c.given)
                except PlanError as e:
                    raise PlanError(f"plot {p.name}: curve {c.label!r}: {e}") from None
