"""The claims table (deploy/experiments/claims.json): loading, checking and judging claims.

Each claim has an "id", the report "section" that judges it, the "figure" it is about, its
"claim" text and a "rule":
  seeds       "metric" (an id of evaldata.METRICS) of evaluation groups "a" and "b" ({"group":
              ..., other loop variables of the group}; one evaluation per training seed),
              "direction" '<' or '>', optional "gate" {"side": "a"|"b", "metric", "op", "bound",
              "otherwise": "NOT SUPPORTED"|"NOT TESTED", ["evidence"]}: judged by
              stats.seed_compare with the file's "seed_rule".
  threshold   "conditions" [{"value", "op", "bound"}] on values the section computes; optional
              "requires" (same form: NOT TESTED when one fails, with "untested_evidence"),
              "params" (bounds and values the section reads) and "for" (a list parameter: the
              claim is judged once per item, {x} in its text).
  not_tested  the runs cannot decide it.
A bound is a number or the name of a claim or section param. "evidence" is formatted with the
values, the params and (for seeds claims) {a}, {b}, {label}; {name_pct} is a param x 100.
"""
import json
import math
import string

from . import stats

RULES = ("seeds", "threshold", "not_tested")
COMMON = {"id", "section", "figure", "claim", "rule", "evidence"}
RULE_KEYS = {
    "seeds": COMMON | {"metric", "a", "b", "direction", "gate"},
    "threshold": COMMON | {"conditions", "requires", "untested_evidence", "params", "for"},
    "not_tested": COMMON | {"params"},
}
GATE_KEYS = {"side", "metric", "op", "bound", "otherwise", "evidence"}
OTHERWISE = (stats.NOT_SUPPORTED, stats.NOT_TESTED)


class ClaimsError(Exception):
    pass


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
    def __init__(self, data, name, sections, metrics):
        """`sections`: the report's section names; `metrics`: the metric ids seeds claims may
        use."""
        self.name = name
        if not isinstance(data, dict):
            raise ClaimsError(f"{name}: expected an object")
        extra = set(data) - {"about", "seed_rule", "sections", "claims"}
        if extra:
            raise ClaimsError(f"{name}: unknown key(s) {', '.join(sorted(extra))}")
        rule = data.get("seed_rule", {})
        k = rule.get("standard_errors") if isinstance(rule, dict) else None
        if not isinstance(k, (int, float)) or isinstance(k, bool) or not k > 0:
            raise ClaimsError(f"{name}: seed_rule.standard_errors must be a number > 0")
        self.standard_errors = float(k)
        self.sections = data.get("sections", {})
        for s in self.sections:
            if s not in sections:
                raise ClaimsError(f"{name}: sections.{s}: not a report section "
                                  f"({', '.join(sections)})")
        self.claims = data.get("claims")
        if not isinstance(self.claims, list):
            raise ClaimsError(f"{name}: 'claims' must be a list")
        seen = set()
        for i, c in enumerate(self.claims):
            self._check(c, f"{name}: claims[{i}]", sections, metrics)
            if c["id"] in seen:
                raise ClaimsError(f"{name}: claims[{i}]: id {c['id']!r} is used twice")
            seen.add(c["id"])

    @classmethod
    def load(cls, path, sections, metrics):
        try:
            with open(path) as f:
                data = json.load(f)
        except OSError as e:
            raise ClaimsError(f"{path}: cannot read ({e.strerror})") from None
        except ValueError as e:
            raise ClaimsError(f"{path}: not valid JSON: {e}") from None
        return cls(data, path, sections, metrics)

    def _check(self, c, where, sections, metrics):
        if not isinstance(c, dict):
            raise ClaimsError(f"{where}: expected an object")
        for k in ("id", "section", "figure", "claim", "rule", "evidence"):
            if not isinstance(c.get(k), str) or not c[k]:
                raise ClaimsError(f"{where}: {k!r} missing or not a string")
        where = f"{where} ({c['id']})"
        if c["rule"] not in RULES:
            raise ClaimsError(f"{where}: rule {c['rule']!r}: must be one of {', '.join(RULES)}")
        extra = set(c) - RULE_KEYS[c["rule"]]
        if extra:
            raise ClaimsError(f"{where}: key(s) {', '.join(sorted(extra))} do not belong to a "
                              f"{c['rule']} claim")
        if c["section"] not in sections:
            raise ClaimsError(f"{where}: section {c['section']!r} is not a report section "
                              f"({', '.join(sections)})")
        if c["rule"] == "seeds":
            if c.get("metric") not in metrics:
                raise ClaimsError(f"{where}: metric {c.get('metric')!r}: must be one of "
                                  f"{', '.join(metrics)}")
            if c.get("direction") not in ("<", ">"):
                raise ClaimsError(f"{where}: direction must be '<' or '>'")
            for side in ("a", "b"):
                g = c.get(side)
                if not isinstance(g, dict) or not isinstance(g.get("group"), str):
                    raise ClaimsError(f"{where}: {side!r} must be {{\"group\": ..., ...}}")
            gate = c.get("gate")
            if gate is not None:
                if not isinstance(gate, dict) or set(gate) - GATE_KEYS:
                    raise ClaimsError(f"{where}: gate: keys are {', '.join(sorted(GATE_KEYS))}")
                if gate.get("side") not in ("a", "b") or gate.get("metric") not in metrics:
                    raise ClaimsError(f"{where}: gate: side 'a' or 'b' and a known metric")
                self._check_cond(gate, f"{where}: gate", {})
                if gate.get("otherwise") not in OTHERWISE:
                    raise ClaimsError(f"{where}: gate.otherwise must be one of {OTHERWISE}")
        elif c["rule"] == "threshold":
            params = self._params(c, where)
            conds = c.get("conditions")
            if not isinstance(conds, list) or not conds:
                raise ClaimsError(f"{where}: 'conditions' must be a non-empty list")
            for j, cond in enumerate(conds + c.get("requires", [])):
                self._check_cond(cond, f"{where}: condition {j}", params, needs_value=True)
            if c.get("requires") and not isinstance(c.get("untested_evidence"), str):
                raise ClaimsError(f"{where}: 'requires' needs an 'untested_evidence' text")
            if "for" in c and not isinstance(c["for"], str):
                raise ClaimsError(f"{where}: 'for' must name a list parameter")

    def _params(self, c, where):
        params = dict(self.section_params(c["section"]))
        own = c.get("params", {})
        if not isinstance(own, dict):
            raise ClaimsError(f"{where}: 'params' must be an object")
        params.update(own)
        return params

    def _check_cond(self, cond, where, params, needs_value=False):
        if not isinstance(cond, dict):
            raise ClaimsError(f"{where}: expected {{value, op, bound}}")
        if needs_value and not isinstance(cond.get("value"), str):
            raise ClaimsError(f"{where}: 'value' must name a value the section computes")
        if cond.get("op") not in stats.OPS:
            raise ClaimsError(f"{where}: op {cond.get('op')!r}: must be one of {', '.join(stats.OPS)}")
        self._bound(cond.get("bound"), params, where)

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
        return [c for c in self.claims if c["section"] == section]

    def section_params(self, section):
        return {k: v for k, v in self.sections.get(section, {}).items() if k != "rule_text"}

    def param(self, claim_id, name):
        for c in self.claims:
            if c["id"] == claim_id:
                params = self._params(c, f"{self.name}: {claim_id}")
                if name not in params:
                    raise ClaimsError(f"{self.name}: {claim_id}: param {name!r} missing")
                return params[name]
        raise ClaimsError(f"{self.name}: no claim {claim_id!r}")

    def rule_text(self, section):
        text = self.sections.get(section, {}).get("rule_text")
        if text is None:
            return None
        return _fmt(text, _with_pct(self.section_params(section)),
                    f"{self.name}: sections.{section}.rule_text")

    def namespace(self, claim, values):
        ns = _with_pct(self._params(claim, claim["id"]))
        for k, v in values.items():
            ns[k] = v
        return ns

    # ------------------------------------------------------------------ judging
    def judge_threshold(self, claim, values):
        """(claim text, verdict, evidence) of a threshold or not_tested claim from the values
        the section computed."""
        where = f"{self.name}: {claim['id']}"
        ns = self.namespace(claim, values)
        text = _fmt(claim["claim"], ns, f"{where}: claim")
        if claim["rule"] == "not_tested":
            return text, stats.NOT_TESTED, _fmt(claim["evidence"], ns, f"{where}: evidence")
        params = self._params(claim, where)

        def holds(cond):
            name = cond["value"]
            if name not in values or values[name] is None:
                raise ClaimsError(f"{where}: value {name!r} was not computed by section "
                                  f"{claim['section']} (computed: {', '.join(sorted(values))})")
            v = float(values[name])
            return not math.isnan(v) and stats.check(v, cond["op"], self._bound(cond["bound"], params, where))

        for cond in claim.get("requires", []):
            if not holds(cond):
                return text, stats.NOT_TESTED, _fmt(claim["untested_evidence"], ns,
                                                    f"{where}: untested_evidence")
        ok = all([holds(c) for c in claim["conditions"]])
        return text, stats.threshold(ok), _fmt(claim["evidence"], ns, f"{where}: evidence")

    def judge_seeds(self, claim, a, b, gate_values=None, label=""):
        """(claim text, verdict, evidence) of a seeds claim from per-seed metric values a and b;
        gate_values: the per-seed values of the gate's metric on its side."""
        where = f"{self.name}: {claim['id']}"
        ns = self.namespace(claim, {"a": stats.mean_spread(a), "b": stats.mean_spread(b),
                                    "label": label})
        text = _fmt(claim["claim"], ns, f"{where}: claim")
        evidence = _fmt(claim["evidence"], ns, f"{where}: evidence")
        gate = claim.get("gate")
        if gate is not None:
            g = stats.mean(gate_values)
            if not stats.check(g, gate["op"], self._bound(gate["bound"], {}, where)):
                ev = evidence
                if "evidence" in gate:
                    ev = _fmt(gate["evidence"], dict(ns, gate=g, evidence=evidence),
                              f"{where}: gate.evidence")
                return text, gate["otherwise"], ev
        return text, stats.seed_compare(a, b, claim["direction"], self.standard_errors), evidence
