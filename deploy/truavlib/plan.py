"""The experiment plan (deploy/experiments/plan.json): loading, checking and expanding it.

Format. "modes" maps a mode name ("full", "quick") to its parameters, "params" holds the
parameters every mode shares; together they are the namespace P. A parameter is a number, a string,
a list, or {"config": FILE, "field": DOTTED}: that field of FILE's resolved config, read with
truav-config --get. "checkpoints" entries may also be {"kept": n} (the n-th kept policy:
n x keep_every), {"share": [p, q]} (iterations x p / q, rounded down to a kept policy) or "final".

"stages" run in order; each has a "kind":
  train             "runs": trainings, each {"name", "config", "seed", "iterations",
                    ["total_iterations"], ["dist": {field: value}], ["init_from": {"run"}]},
                    trained to dist.max_iterations = iterations (learn.total_iterations too when
                    given) and kept as train/<name>/snapshots/iter_<iterations>.bin; with
                    init_from, its learner starts from that earlier training's final checkpoint
                    (truav-launch --init-from: a warm start)
  criterion         deploy/criterion.py on "run" with "config" (every kept policy), "log"
  evaluate          "evals": truav-eval runs, each {"group", "out" (under eval/), "config",
                    "policy": {"run", ["iteration"]} or "controller", ["flags"]}
  sweep             deploy/robustness_sweep.py into "out" with "controllers" ({"name", "policy"
                    or "controller"}), "log"
  robustness_cases  deploy/robustness.sh into "out" with "policy", "log"
Any entry may have "for": {var: list parameter} (nested loops in the order given; "seeds[1:]"
slices); strings are formatted with P and the loop variables ({seed}, {seeds[0]}; a list prints
as its items separated by spaces) and a value "$name" / "$name[0]" is that parameter itself.
"plots" describes the grid plots of the report, "signal_sets" their panels, "report" the claims
file and the report's sections.

Every problem is a PlanError naming the file and the entry (e.g. plan.json: stages[2].evals[0]).
"""
import copy
import itertools
import json
import os
import re
import string

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

KINDS = {
    "train": {"kind", "runs"},
    "criterion": {"kind", "label", "for", "run", "config", "log"},
    "evaluate": {"kind", "label", "evals"},
    "sweep": {"kind", "label", "out", "log", "controllers"},
    "robustness_cases": {"kind", "label", "for", "out", "policy", "log"},
}
RUN_KEYS = {"name", "for", "config", "seed", "iterations", "total_iterations", "dist", "init_from"}
EVAL_KEYS = {"group", "out", "for", "config", "policy", "controller", "flags"}
CONTROLLER_KEYS = {"name", "policy", "controller"}
TOP_KEYS = {"about", "modes", "params", "stages", "signal_sets", "plots", "report"}
PLOT_KEYS = {"curves", "signals", "title", "columns"}
NEEDED = ("seeds", "episodes", "eval_seed", "iterations", "methods", "schedules")


class PlanError(Exception):
    pass


class _ListFormatter(string.Formatter):
    """str.format, with a list shown as its items separated by spaces."""

    def format_field(self, value, spec):
        if isinstance(value, (list, tuple)) and not spec:
            return " ".join(str(v) for v in value)
        return super().format_field(value, spec)


_FORMAT = _ListFormatter()
_REF = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[(-?\d+)\]|\[(-?\d*):(-?\d*)\])?$")


def fmt(template, ns, where):
    """`template` formatted with the names of `ns`; a PlanError naming `where` otherwise."""
    if not isinstance(template, str):
        raise PlanError(f"{where}: expected a string, got {template!r}")
    try:
        return _FORMAT.vformat(template, (), ns)
    except KeyError as e:
        raise PlanError(f"{where}: {{{e.args[0]}}} in {template!r} is not a parameter or loop "
                        f"variable (known: {', '.join(sorted(ns))})") from None
    except (IndexError, ValueError, AttributeError, TypeError) as e:
        raise PlanError(f"{where}: cannot format {template!r}: {e}") from None


def ref(expr, ns, where):
    """The value of 'name', 'name[i]' or 'name[i:j]' in ns."""
    m = _REF.match(expr) if isinstance(expr, str) else None
    if not m:
        raise PlanError(f"{where}: {expr!r} is not a name, name[i] or name[i:j]")
    name = m.group(1)
    if name not in ns:
        raise PlanError(f"{where}: {name!r} is not a parameter or loop variable "
                        f"(known: {', '.join(sorted(ns))})")
    v = ns[name]
    try:
        if m.group(2) is not None:
            return v[int(m.group(2))]
        if m.group(0).endswith("]"):
            lo = int(m.group(3)) if m.group(3) else None
            hi = int(m.group(4)) if m.group(4) else None
            return v[lo:hi]
    except (IndexError, TypeError):
        raise PlanError(f"{where}: {expr!r}: {name} is {v!r}") from None
    return v


def value(v, ns, where):
    """A plan value: "$ref" is the referenced value, other strings are formatted, lists and
    dicts element by element, numbers as they are."""
    if isinstance(v, str):
        return ref(v[1:], ns, where) if v.startswith("$") else fmt(v, ns, where)
    if isinstance(v, list):
        return [value(x, ns, f"{where}[{i}]") for i, x in enumerate(v)]
    if isinstance(v, dict):
        return {k: value(x, ns, f"{where}.{k}") for k, x in v.items()}
    return v


def loops(entry, ns, where):
    """Namespaces of every combination of entry["for"] (one, ns itself, without a "for")."""
    spec = entry.get("for")
    if spec is None:
        return [dict(ns)]
    if not isinstance(spec, dict) or not spec:
        raise PlanError(f"{where}.for: expected {{variable: list parameter}}, got {spec!r}")
    names, lists = [], []
    for var, expr in spec.items():
        if var in ns:
            raise PlanError(f"{where}.for: loop variable {var!r} hides the parameter of that name")
        lst = ref(expr, ns, f"{where}.for.{var}")
        if not isinstance(lst, list):
            raise PlanError(f"{where}.for.{var}: {expr!r} is {lst!r}, not a list")
        names.append(var)
        lists.append(lst)
    out = []
    for combo in itertools.product(*lists):
        d = dict(ns)
        d.update(zip(names, combo))
        out.append(d)
    return out


def _keys(obj, allowed, where, required=()):
    if not isinstance(obj, dict):
        raise PlanError(f"{where}: expected an object, got {obj!r}")
    extra = set(obj) - set(allowed)
    if extra:
        raise PlanError(f"{where}: unknown key(s) {', '.join(sorted(extra))} "
                        f"(allowed: {', '.join(sorted(allowed))})")
    for k in required:
        if k not in obj:
            raise PlanError(f"{where}: {k!r} missing")


def _int(v, where, minimum=None):
    if isinstance(v, bool) or not isinstance(v, int):
        raise PlanError(f"{where}: expected an integer, got {v!r}")
    if minimum is not None and v < minimum:
        raise PlanError(f"{where}: must be >= {minimum} (got {v})")
    return v


class Run:
    def __init__(self, name, config, seed, iterations, total_iterations, dist, index, where,
                 init_from=None):
        self.name, self.config, self.seed = name, config, seed
        self.iterations, self.total_iterations, self.dist = iterations, total_iterations, dist
        self.index, self.where = index, where
        self.init_from = init_from  # the name of an earlier training, or None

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


class EvalRun:
    def __init__(self, group, vars_, out, config, controller, flags, where):
        self.group, self.vars, self.out, self.config = group, vars_, out, config
        self.controller, self.flags, self.where = controller, flags, where


class Plan:
    """A loaded plan; resolve() makes the parameters of one mode."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        self.name = os.path.relpath(self.path, ROOT) if self.path.startswith(ROOT) else self.path
        try:
            with open(self.path) as f:
                self.data = json.load(f)
        except OSError as e:
            raise PlanError(f"{self.path}: cannot read ({e.strerror})") from None
        except ValueError as e:
            raise PlanError(f"{self.path}: not valid JSON: {e}") from None
        self._check_shape()

    @classmethod
    def from_data(cls, data, name):
        p = cls.__new__(cls)
        p.path = p.name = name
        p.data = copy.deepcopy(data)
        p._check_shape()
        return p

    def w(self, where):
        return f"{self.name}: {where}"

    def _check_shape(self):
        d = self.data
        _keys(d, TOP_KEYS, self.w("top level"), ("modes", "params", "stages", "plots", "report"))
        if not isinstance(d["modes"], dict) or not d["modes"]:
            raise PlanError(self.w("modes: expected an object of modes"))
        for i, st in enumerate(d["stages"]):
            where = self.w(f"stages[{i}]")
            if not isinstance(st, dict) or st.get("kind") not in KINDS:
                raise PlanError(f"{where}: 'kind' must be one of {', '.join(KINDS)}")
            _keys(st, KINDS[st["kind"]], where, KINDS[st["kind"]] - {"for", "label"})
            if st["kind"] == "train":
                for j, r in enumerate(st["runs"]):
                    _keys(r, RUN_KEYS, f"{where}.runs[{j}]", ("name", "config", "seed", "iterations"))
            if st["kind"] == "evaluate":
                for j, e in enumerate(st["evals"]):
                    _keys(e, EVAL_KEYS, f"{where}.evals[{j}]", ("group", "out", "config"))
                    if ("policy" in e) == ("controller" in e):
                        raise PlanError(f"{where}.evals[{j}]: give exactly one of 'policy' and "
                                        "'controller'")
            if st["kind"] == "sweep":
                for j, c in enumerate(st["controllers"]):
                    _keys(c, CONTROLLER_KEYS, f"{where}.controllers[{j}]", ("name",))
                    if ("policy" in c) == ("controller" in c):
                        raise PlanError(f"{where}.controllers[{j}]: give exactly one of 'policy' "
                                        "and 'controller'")
        for name, p in d["plots"].items():
            _keys(p, PLOT_KEYS, self.w(f"plots.{name}"), ("curves", "signals", "title"))
        _keys(d["report"], {"claims", "sections"}, self.w("report"), ("claims", "sections"))

    # ------------------------------------------------------------------ parameters
    def resolve(self, mode, config_int):
        """The namespace P of `mode`. config_int(config, field) reads an integer field of a
        resolved config (truav-config)."""
        if mode not in self.data["modes"]:
            raise PlanError(self.w(f"modes: no mode {mode!r} (modes: {', '.join(self.data['modes'])})"))
        raw = dict(self.data["params"])
        for k, v in self.data["modes"][mode].items():
            if k in raw:
                raise PlanError(self.w(f"modes.{mode}.{k}: also in params; give it in one place"))
            raw[k] = v
        P = {"mode": mode}
        for k, v in raw.items():
            if k == "checkpoints":
                continue
            if isinstance(v, dict):
                _keys(v, {"config", "field"}, self.w(f"{k}"), ("config", "field"))
                P[k] = config_int(self.config_path(v["config"], k), v["field"])
            else:
                P[k] = v
        for k in NEEDED:
            if k not in P:
                raise PlanError(self.w(f"modes.{mode}: parameter {k!r} missing"))
        _int(P["iterations"], self.w(f"modes.{mode}.iterations"), 1)
        _int(P["episodes"], self.w(f"modes.{mode}.episodes"), 1)
        if not isinstance(P["seeds"], list) or not P["seeds"]:
            raise PlanError(self.w(f"modes.{mode}.seeds: expected a list of seeds"))
        for s in P["seeds"]:
            _int(s, self.w(f"modes.{mode}.seeds"), 0)
        if "checkpoints" in raw:
            P["checkpoints"] = self._checkpoints(raw["checkpoints"], P, mode)
        P["method_configs"] = {m: f"configs/compare/{m}.pbtxt" for m in P["methods"]}
        return P

    def _checkpoints(self, spec, P, mode):
        where = self.w(f"modes.{mode}.checkpoints")
        keep = P.get("keep_every")
        if keep is None or _int(keep, self.w("params.keep_every")) <= 0:
            raise PlanError(f"{where}: needs keep_every > 0 (the runs' "
                            f"dist.keep_policy_every_iterations; got {keep!r})")
        its = P["iterations"]
        out = []
        for i, c in enumerate(spec):
            if c == "final":
                k = its
            elif isinstance(c, dict) and set(c) == {"kept"}:
                k = _int(c["kept"], f"{where}[{i}].kept", 1) * keep
            elif (isinstance(c, dict) and set(c) == {"share"} and isinstance(c["share"], list)
                  and len(c["share"]) == 2):
                p, q = (_int(x, f"{where}[{i}].share", 1) for x in c["share"])
                k = its * p // q // keep * keep
            elif isinstance(c, int) and not isinstance(c, bool):
                k = c
            else:
                raise PlanError(f"{where}[{i}]: {c!r} is not an iteration, \"final\", "
                                "{\"kept\": n} or {\"share\": [p, q]}")
            out.append(k)
        return out

    def config_path(self, config, where):
        p = config if os.path.isabs(config) else os.path.join(ROOT, config)
        if not os.path.isfile(p):
            raise PlanError(self.w(f"{where}: config {config!r}: no such file"))
        return p

    # ------------------------------------------------------------------ expansion
    def stages(self):
        return self.data["stages"]

    def runs(self, P):
        """Every training of the plan, in order, by name."""
        runs = {}
        for i, st in enumerate(self.data["stages"]):
            if st["kind"] != "train":
                continue
            for j, r in enumerate(st["runs"]):
                where = self.w(f"stages[{i}].runs[{j}]")
                for ns in loops(r, P, where):
                    name = fmt(r["name"], ns, f"{where}.name")
                    if name in runs:
                        raise PlanError(f"{where}: training {name!r} is planned twice")
                    config = fmt(r["config"], ns, f"{where}.config")
                    self.config_path(config, f"stages[{i}].runs[{j}].config")
                    seed = _int(value(r["seed"], ns, f"{where}.seed"), f"{where}.seed", 0)
                    its = _int(value(r["iterations"], ns, f"{where}.iterations"),
                               f"{where}.iterations", 1)
                    total = r.get("total_iterations")
                    if total is not None:
                        total = _int(value(total, ns, f"{where}.total_iterations"),
                                     f"{where}.total_iterations", 1)
                    dist = value(r.get("dist", {}), ns, f"{where}.dist")
                    if not isinstance(dist, dict):
                        raise PlanError(f"{where}.dist: expected {{field: value}}")
                    for k, v in dist.items():
                        if not re.fullmatch(r"[a-z_]+", k) or isinstance(v, (dict, list)):
                            raise PlanError(f"{where}.dist.{k}: expected a dist field and a value")
                    init_from = None
                    if "init_from" in r:
                        spec = r["init_from"]
                        if not isinstance(spec, dict) or set(spec) != {"run"}:
                            raise PlanError(f"{where}.init_from: expected {{\"run\": NAME}}")
                        init_from = fmt(spec["run"], ns, f"{where}.init_from.run")
                        if init_from not in runs:
                            raise PlanError(f"{where}.init_from.run: {init_from!r} is not a "
                                            f"training planned before {name!r}")
                    runs[name] = Run(name, config, seed, its, total, dist, len(runs), where,
                                     init_from)
                    runs[name].stage = i
        return runs

    def groups(self):
        """Evaluation group -> (out pattern, its loop variables, where)."""
        g = {}
        for i, st in enumerate(self.data["stages"]):
            if st["kind"] != "evaluate":
                continue
            for j, e in enumerate(st["evals"]):
                where = self.w(f"stages[{i}].evals[{j}]")
                if e["group"] in g:
                    raise PlanError(f"{where}: group {e['group']!r} is also {g[e['group']][2]}")
                g[e["group"]] = (e["out"], dict(e.get("for", {})), where)
        return g

    def evals(self, stage, index, P, runs, out_dir):
        """The truav-eval runs of an evaluate stage."""
        res = []
        for j, e in enumerate(stage["evals"]):
            where = self.w(f"stages[{index}].evals[{j}]")
            for ns in loops(e, P, where):
                out = os.path.join(out_dir, "eval", fmt(e["out"], ns, f"{where}.out"))
                config = fmt(e["config"], ns, f"{where}.config")
                self.config_path(config, f"stages[{index}].evals[{j}].config")
                controller = self.controller(e, ns, where, runs, out_dir)
                flags = [str(x) for x in value(e.get("flags", []), ns, f"{where}.flags")]
                vars_ = {k: ns[k] for k in e.get("for", {})}
                res.append(EvalRun(e["group"], vars_, out, config, controller, flags, where))
        return res

    def controller(self, entry, ns, where, runs, out_dir):
        """truav-eval's controller flags for an entry with "policy" or "controller"."""
        if "controller" in entry:
            c = fmt(entry["controller"], ns, f"{where}.controller")
            return ["--controller", c]
        pol = entry["policy"]
        _keys(pol, {"run", "iteration"}, f"{where}.policy", ("run",))
        name = fmt(pol["run"], ns, f"{where}.policy.run")
        if name not in runs:
            raise PlanError(f"{where}.policy.run: {name!r} is not a training of the plan "
                            f"(trainings: {', '.join(runs)})")
        it = pol.get("iteration")
        if it is not None:
            it = _int(value(it, ns, f"{where}.policy.iteration"), f"{where}.policy.iteration", 1)
        return ["--policy", runs[name].policy(out_dir, it)]

    def policy_iterations(self, P, runs):
        """(run, iteration, where) of every policy the plan evaluates before the run's end."""
        refs = []

        def visit(entry, ns, where):
            pol = entry.get("policy")
            if not isinstance(pol, dict) or "iteration" not in pol:
                return
            name = fmt(pol["run"], ns, f"{where}.policy.run")
            it = _int(value(pol["iteration"], ns, f"{where}.policy.iteration"),
                      f"{where}.policy.iteration", 1)
            refs.append((name, it, where))

        for i, st in enumerate(self.data["stages"]):
            entries = st.get("evals", []) if st["kind"] == "evaluate" else []
            for j, e in enumerate(entries):
                where = self.w(f"stages[{i}].evals[{j}]")
                for ns in loops(e, P, where):
                    visit(e, ns, where)
        return refs

    def check_policies(self, P, runs, keep_every_of):
        """Every evaluated policy must be one its training keeps: its final iteration, or a
        multiple of its dist.keep_policy_every_iterations (keep_every_of(run) gives it)."""
        for name, it, where in self.policy_iterations(P, runs):
            if name not in runs:
                raise PlanError(f"{where}.policy.run: {name!r} is not a training of the plan")
            r = runs[name]
            if it == r.iterations:
                continue
            keep = keep_every_of(r)
            if it > r.iterations or keep <= 0 or it % keep != 0:
                raise PlanError(
                    f"{where}: iteration {it} is not a kept policy of {name}, a "
                    f"{r.iterations}-iteration run keeping its policy every {keep} iterations "
                    f"(dist.keep_policy_every_iterations)")

    def group_dir(self, out_dir, group, given, P):
        """eval/ directory of evaluation `group` with its loop variables `given` (all of them)."""
        groups = self.groups()
        if group not in groups:
            raise PlanError(self.w(f"no evaluation group {group!r} (groups: {', '.join(groups)})"))
        pattern, spec, where = groups[group]
        if set(given) != set(spec):
            raise PlanError(f"group {group!r} ({where}) is indexed by {sorted(spec) or 'nothing'}, "
                            f"not {sorted(given)}")
        for var, expr in spec.items():
            items = [str(x) for x in ref(expr, P, f"{where}.for.{var}")]
            if str(given[var]) not in items:
                raise PlanError(f"group {group!r} has no {var} = {given[var]} (the plan evaluates "
                                f"{var} in {', '.join(items)})")
        ns = dict(P)
        ns.update(given)
        return os.path.join(out_dir, "eval", fmt(pattern, ns, f"group {group!r}"))

    def plot_curves(self, name, P):
        """(label, group, loop variables) of every curve of grid plot `name`."""
        where = self.w(f"plots.{name}")
        spec = self.data["plots"].get(name)
        if spec is None:
            raise PlanError(f"{where}: missing (the report draws it)")
        c = spec["curves"]
        out = []
        if isinstance(c, dict):
            _keys(c, {"for", "only", "label", "eval"}, f"{where}.curves", ("for", "label", "eval"))
            var = next(iter(c["for"]))
            for ns in loops(c, P, f"{where}.curves"):
                if "only" in c and str(ns[var]) not in [str(x) for x in c["only"]]:
                    continue
                ref_ = {k: fmt(str(v), ns, f"{where}.curves.eval") for k, v in c["eval"].items()}
                out.append((fmt(c["label"], ns, f"{where}.curves.label"), ref_))
        elif isinstance(c, list):
            for i, item in enumerate(c):
                if not (isinstance(item, list) and len(item) == 2 and isinstance(item[1], dict)):
                    raise PlanError(f"{where}.curves[{i}]: expected [label, {{\"group\": ...}}]")
                label, ref_ = item
                out.append((label, {k: fmt(str(v), P, f"{where}.curves[{i}]") for k, v in ref_.items()}))
        else:
            raise PlanError(f"{where}.curves: expected a list of [label, eval] or a loop")
        res = []
        for label, ref_ in out:
            if "group" not in ref_:
                raise PlanError(f"{where}.curves: {label!r} has no group")
            group = ref_.pop("group")
            res.append((label, group, ref_))
        return res

    def plot_signals(self, name):
        """[(signal, panel title)] of grid plot `name`."""
        where = self.w(f"plots.{name}")
        signals = self.data["plots"][name]["signals"]
        if isinstance(signals, str):
            sets = self.data.get("signal_sets", {})
            if signals not in sets:
                raise PlanError(f"{where}: signal set {signals!r} is not in signal_sets")
            signals = sets[signals]
        if not isinstance(signals, list) or not all(
                isinstance(x, list) and len(x) == 2 and all(isinstance(y, str) for y in x)
                for x in signals):
            raise PlanError(f"{where}.signals: expected [[signal, title], ...] or a signal set name")
        return [tuple(x) for x in signals]
