"""The kinds of claim the report judges, and how each is judged (the table itself:
deploy/experiments/claims.py).

Every claim has an `id`, the report `section` that judges it, the `figure` it is about, its
`claim` text and its `evidence` text:
  Seeds       `metric` (an id of evaldata.METRICS) of evaluation groups `a` and `b` (Group: a
              plan group and its loop variables but the seed; one evaluation per training seed),
              `direction` '<' or '>', optional `gate` (a bound on the seed mean of a metric of
              one side, deciding first with its `otherwise` verdict when it fails): judged by
              stats.seed_compare with the table's standard errors.
  Threshold   `conditions` (Cond: a value the section computes, an operator, a bound) that must
              all hold; `requires` conditions that fail make it NOT TESTED (`untested_evidence`);
              `params` are bounds and values the section reads; `item` names the entry of the
              section's per-item values it is judged on ({x} in its texts).
  NotTested   the runs cannot decide it.
A bound is a number or the name of a claim or section param. The texts are str.format templates
of the values, the params ({name_pct} is a param x 100) and, for Seeds claims, {a} and {b} ('mean
± sd' over the seeds) and {label} (the metric's name).
"""
import math
import string
from dataclasses import dataclass, field
from typing import Optional, Union

from . import stats

OTHERWISE = (stats.NOT_SUPPORTED, stats.NOT_TESTED)


class ClaimsError(Exception):
    pass


@dataclass(frozen=True)
class Cond:
    value: str
    op: str
    bound: Union[float, str]


@dataclass(frozen=True)
class Group:
    """Evaluations of a plan group, one per training seed: its other loop variables `given`."""
    name: str
    given: dict = field(default_factory=dict)


def group(name, **given):
    return Group(name, given)


@dataclass(frozen=True)
class Gate:
    side: str
    metric: str
    op: str
    bound: float
    otherwise: str
    evidence: Optional[str] = None


@dataclass(frozen=True)
class Seeds:
    id: str
    section: str
    figure: str
    claim: str
    evidence: str
    metric: str
    a: Group
    direction: str
    b: Group
    gate: Optional[Gate] = None
    params: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Threshold:
    id: str
    section: str
    figure: str
    claim: str
    evidence: str
    conditions: list
    requires: list = field(default_factory=list)
    untested_evidence: Optional[str] = None
    params: dict = field(default_factory=dict)
    item: Optional[str] = None


@dataclass(frozen=True)
class NotTested:
    id: str
    section: str
    figure: str
    claim: str
    evidence: str
    params: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Section:
    """A report section's params (bounds its values and claims use) and its rule text."""
    params: dict = field(default_factory=dict)
    rule_text: Optional[str] = None


def _fmt(template, ns, where):
    try:
        return string.Formatter().vformat(template, (), ns)
    except KeyError as e:
        raise ClaimsError(f"{where}: {{{e.args[0]}}} in {template!r} is not a value or param "
                          f"here (known: {', '.join(sorted(ns))})") from None
    except (IndexError, ValueError, TypeError) as e:
        raise ClaimsError(f"{where}: cannot format {template!r}: {e}") from None


def _with_pct(params):
    ns = dict(params)
    for k, v in params.items():
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            ns[f"{k}_pct"] = f"{100 * v:g}"
    return ns


class Claims:
    """The claims table: `claims` in report order, `sections` (name -> Section) and the seed
    rule's number of standard errors; check() refuses a table that cannot be judged."""

    def __init__(self, claims, sections, standard_errors, name="claims"):
        self.claims, self.sections = list(claims), dict(sections)
        self.standard_errors, self.name = standard_errors, name

    # ------------------------------------------------------------------ checks
    def check(self, report_sections, metrics):
        """ClaimsError naming the claim when the table refers to a section or metric that does
        not exist, a bound that is no param, or repeats an id."""
        name = self.name
        k = self.standard_errors
        if isinstance(k, bool) or not isinstance(k, (int, float)) or not k > 0:
            raise ClaimsError(f"{name}: the seed rule's standard errors must be a number > 0")
        for s in self.sections:
            if s not in report_sections:
                raise ClaimsError(f"{name}: section {s!r}: not a report section "
                                  f"({', '.join(report_sections)})")
        seen = set()
        for i, c in enumerate(self.claims):
            where = f"{name}: claims[{i}] ({getattr(c, 'id', '?')})"
            if not isinstance(c, (Seeds, Threshold, NotTested)):
                raise ClaimsError(f"{where}: {c!r} is not a Seeds, Threshold or NotTested claim")
            for k in ("id", "section", "figure", "claim", "evidence"):
                if not isinstance(getattr(c, k), str) or not getattr(c, k):
                    raise ClaimsError(f"{where}: {k!r} missing or not a string")
            if c.id in seen:
                raise ClaimsError(f"{where}: id {c.id!r} is used twice")
            seen.add(c.id)
            if c.section not in report_sections:
                raise ClaimsError(f"{where}: section {c.section!r} is not a report section "
                                  f"({', '.join(report_sections)})")
            params = self._params(c)
            if isinstance(c, Seeds):
                if c.metric not in metrics:
                    raise ClaimsError(f"{where}: metric {c.metric!r}: must be one of "
                                      f"{', '.join(metrics)}")
                if c.direction not in ("<", ">"):
                    raise ClaimsError(f"{where}: direction must be '<' or '>'")
                for side in (c.a, c.b):
                    if not isinstance(side, Group):
                        raise ClaimsError(f"{where}: {side!r} is not a Group")
                g = c.gate
                if g is not None:
                    if g.side not in ("a", "b") or g.metric not in metrics:
                        raise ClaimsError(f"{where}: gate: side 'a' or 'b' and a known metric")
                    self._check_cond(g.op, g.bound, f"{where}: gate", {})
                    if g.otherwise not in OTHERWISE:
                        raise ClaimsError(f"{where}: gate.otherwise must be one of {OTHERWISE}")
            elif isinstance(c, Threshold):
                if not c.conditions:
                    raise ClaimsError(f"{where}: 'conditions' must be a non-empty list")
                for j, cond in enumerate(list(c.conditions) + list(c.requires)):
                    if not isinstance(cond, Cond):
                        raise ClaimsError(f"{where}: condition {j}: {cond!r} is not a Cond")
                    self._check_cond(cond.op, cond.bound, f"{where}: condition {j}", params)
                if c.requires and not isinstance(c.untested_evidence, str):
                    raise ClaimsError(f"{where}: 'requires' needs an 'untested_evidence' text")

    def _params(self, c):
        params = dict(self.section_params(c.section))
        params.update(c.params)
        return params

    def _check_cond(self, op, bound, where, params):
        if op not in stats.OPS:
            raise ClaimsError(f"{where}: op {op!r}: must be one of {', '.join(stats.OPS)}")
        self._bound(bound, params, where)

    def _bound(self, b, params, where):
        if isinstance(b, str):
            if b not in params or not isinstance(params[b], (int, float)):
                raise ClaimsError(f"{where}: bound {b!r} is not a numeric param "
                                  f"(params: {', '.join(sorted(params)) or 'none'})")
            return float(params[b])
        if isinstance(b, bool) or not isinstance(b, (int, float)):
            raise ClaimsError(f"{where}: bound must be a number or a param name, got {b!r}")
        return float(b)

    # ------------------------------------------------------------------ queries
    def of_section(self, section):
        return [c for c in self.claims if c.section == section]

    def section_params(self, section):
        s = self.sections.get(section)
        return dict(s.params) if s is not None else {}

    def param(self, claim_id, name):
        for c in self.claims:
            if c.id == claim_id:
                params = self._params(c)
                if name not in params:
                    raise ClaimsError(f"{self.name}: {claim_id}: param {name!r} missing")
                return params[name]
        raise ClaimsError(f"{self.name}: no claim {claim_id!r}")

    def rule_text(self, section):
        s = self.sections.get(section)
        if s is None or s.rule_text is None:
            return None
        return _fmt(s.rule_text, _with_pct(s.params), f"{self.name}: sections[{section!r}]")

    def namespace(self, claim, values):
        ns = _with_pct(self._params(claim))
        ns.update(values)
        return ns

    # ------------------------------------------------------------------ judging
    def judge_threshold(self, claim, values):
        """(claim text, verdict, evidence) of a Threshold or NotTested claim from the values the
        section computed."""
        where = f"{self.name}: {claim.id}"
        ns = self.namespace(claim, values)
        text = _fmt(claim.claim, ns, f"{where}: claim")
        if isinstance(claim, NotTested):
            return text, stats.NOT_TESTED, _fmt(claim.evidence, ns, f"{where}: evidence")
        params = self._params(claim)

        def holds(cond):
            if cond.value not in values or values[cond.value] is None:
                raise ClaimsError(f"{where}: value {cond.value!r} was not computed by section "
                                  f"{claim.section} (computed: {', '.join(sorted(values))})")
            v = float(values[cond.value])
            return not math.isnan(v) and stats.check(v, cond.op,
                                                     self._bound(cond.bound, params, where))

        for cond in claim.requires:
            if not holds(cond):
                return text, stats.NOT_TESTED, _fmt(claim.untested_evidence, ns,
                                                    f"{where}: untested_evidence")
        ok = all([holds(c) for c in claim.conditions])
        return text, stats.threshold(ok), _fmt(claim.evidence, ns, f"{where}: evidence")

    def judge_seeds(self, claim, a, b, gate_values=None, label=""):
        """(claim text, verdict, evidence) of a Seeds claim from per-seed metric values a and b;
        gate_values: the per-seed values of the gate's metric on its side."""
        where = f"{self.name}: {claim.id}"
        ns = self.namespace(claim, {"a": stats.mean_spread(a), "b": stats.mean_spread(b),
                                    "label": label})
        text = _fmt(claim.claim, ns, f"{where}: claim")
        evidence = _fmt(claim.evidence, ns, f"{where}: evidence")
        gate = claim.gate
        if gate is not None:
            g = stats.mean(gate_values)
            if not stats.check(g, gate.op, self._bound(gate.bound, {}, where)):
                ev = evidence
                if gate.evidence is not None:
                    ev = _fmt(gate.evidence, dict(ns, gate=g, evidence=evidence),
                              f"{where}: gate.evidence")
                return text, gate.otherwise, ev
        return text, stats.seed_compare(a, b, claim.direction, self.standard_errors), evidence
