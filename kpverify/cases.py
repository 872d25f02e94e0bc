"""Cases a claim is tested on: ODE ``Scenario``s, ``ProblemPair``s of two and operator-level ``OperatorCase``s.

``case_from_dict`` reads any of them from a counterexample file (field ``type``); ``check_record``
checks a counterexample file's other fields and that its case fits its claim.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import KpverifyError, ParameterError, ParameterTypeError, prefixed, renamed
from .scenario import Scenario
from .jsonvalues import decode_float_or_nan
from .validation import finite_array, known_fields


@dataclass
class OperatorCase:
    """Two piecewise-linear inputs u1, u2 on a common time grid and the initial states of H.

    Used by the claims about the operator itself (inequality (qw), Lipschitz
    continuity), which involve no ODE.  ``window`` = (i1, i2): the sub-interval
    [t_{i1}, t_{i2}] of (qw).
    """

    operator: dict
    t: np.ndarray
    u1: np.ndarray
    u2: np.ndarray
    w01: object
    w02: object
    window: tuple[int, int] = (0, -1)
    _built: object = field(default=None, repr=False, compare=False)

    def build(self):
        if self._built is None:
            from .operators import operator_from_dict

            self._built = operator_from_dict(self.operator)
        return self._built

    def to_dict(self) -> dict:
        def st(w):
            return None if w is None else (np.asarray(w, float).tolist())

        return {
            "type": "operator",
            "operator": self.operator,
            "t": np.asarray(self.t).tolist(),
            "u1": np.asarray(self.u1).tolist(),
            "u2": np.asarray(self.u2).tolist(),
            "w01": st(self.w01),
            "w02": st(self.w02),
            "window": [int(self.window[0]), int(self.window[1])],
        }

    @classmethod
    def from_dict(cls, d: dict) -> "OperatorCase":
        for key in ("operator", "t", "u1", "u2"):
            if key not in d:
                raise ParameterError(f"case.{key}", "a value (missing field)")
        if not isinstance(d["operator"], dict):
            raise ParameterTypeError("case.operator", "an object", d["operator"])
        t = finite_array("case.t", d["t"], min_len=2)
        u1 = finite_array("case.u1", d["u1"], min_len=2)
        u2 = finite_array("case.u2", d["u2"], min_len=2)
        if not (t.shape == u1.shape == u2.shape):
            raise ParameterError("case.u2", "t, u1 and u2 of one length", f"{t.size}, {u1.size}, {u2.size}")
        def st(name, w):
            if w is None:
                return None
            a = finite_array(name, w, ndim=None)
            return float(a) if a.ndim == 0 else a

        window = d.get("window", (0, -1))
        if (not isinstance(window, (list, tuple)) or len(window) != 2
                or not all(isinstance(i, int) and not isinstance(i, bool) for i in window)):
            raise ParameterTypeError("case.window", "a pair of integer indices [i1, i2]", window)
        c = cls(d["operator"], t, u1, u2, st("case.w01", d.get("w01")), st("case.w02", d.get("w02")), tuple(window))
        op = c.build()
        for name, w0, u in (("case.w01", c.w01, u1), ("case.w02", c.w02, u2)):
            if isinstance(w0, np.ndarray) and np.ndim(op.initial_state(float(u[0]), None)) == 0:
                raise ParameterTypeError(name, "a number (this operator's memory is a scalar)", f"a list of {w0.size}")
            try:
                op.initial_state(float(u[0]), w0)
            except KpverifyError as exc:
                param = getattr(exc, "parameter", "") or ""
                if param in ("w0", "s0", "state0") or param.startswith("state0["):
                    raise renamed(exc, name + param[len("state0"):] if param.startswith("state0[") else name) \
                        from None
                raise
        return c


@dataclass
class ProblemPair:
    """Two Cauchy problems a claim compares (two gains, two frequencies): ``first`` and its ``partner``.

    ``build()`` is the first problem's (operator, signal), so that code viewing a case shows the first.
    """

    first: Scenario
    partner: Scenario

    def build(self):
        return self.first.build()

    def to_dict(self) -> dict:
        return {"type": "pair", "first": self.first.to_dict(), "partner": self.partner.to_dict()}

    @classmethod
    def from_dict(cls, d: dict) -> "ProblemPair":
        return cls(_pair_member(d, "first"), _pair_member(d, "partner"))


def _pair_member(d: dict, key: str) -> Scenario:
    """``d[key]`` as a Scenario; errors name ``case.<key>.<field>``."""
    name = f"case.{key}"
    if key not in d:
        raise ParameterError(name, "a scenario (missing field)")
    if not isinstance(d[key], dict):
        raise ParameterTypeError(name, "a scenario (a JSON object)", d[key])
    try:
        return Scenario.from_dict(d[key])
    except KpverifyError as exc:
        param = getattr(exc, "parameter", None)
        if param is not None and param.startswith("scenario."):
            exc = renamed(exc, param[len("scenario."):])
        raise prefixed(exc, name) from None


#: The fields of each kind of case (a scenario's are checked by Scenario.from_dict, plus ``type``).
CASE_FIELDS = {"operator": ("type", "operator", "t", "u1", "u2", "w01", "w02", "window"),
               "pair": ("type", "first", "partner")}


def case_to_dict(case) -> dict:
    if isinstance(case, Scenario):
        return {"type": "scenario", **case.to_dict()}
    return case.to_dict()


def case_from_dict(d: dict):
    if not isinstance(d, dict):
        raise ParameterTypeError("case", "a JSON object", d)
    kind = d.get("type", "scenario")
    if kind in CASE_FIELDS:
        known_fields("case.", d, CASE_FIELDS[kind])
    if kind == "scenario":
        return Scenario.from_dict({k: v for k, v in d.items() if k != "type"})
    if kind == "operator":
        return OperatorCase.from_dict(d)
    if kind == "pair":
        return ProblemPair.from_dict(d)
    raise ParameterError("case.type", "'scenario', 'operator' or 'pair'", kind)


#: The fields of a counterexample file and of its stored evaluation (anything else is an error, not ignored).
RECORD_FIELDS = ("schema", "schema_version", "kpverify_version", "claim", "variant", "statement", "hypotheses",
                 "quantity", "bound", "case", "evaluation", "certificate")
EVALUATION_FIELDS = ("lhs", "rhs", "violation", "margin_ratio", "error_estimate", "t_violation", "details")


def check_record(record: dict, claim, case) -> None:
    """ParameterError naming the field unless ``record`` has only known fields, a readable stored evaluation,
    and a case that fits ``claim`` (its kind and signal: ``claim.violated_hypotheses`` says which it takes)."""
    known_fields("counterexample.", record, RECORD_FIELDS)
    ev = record.get("evaluation")
    if ev is not None:
        if not isinstance(ev, dict):
            raise ParameterTypeError("counterexample.evaluation", "an object", ev)
        known_fields("counterexample.evaluation.", ev, EVALUATION_FIELDS)
        for k in ("lhs", "rhs", "violation", "margin_ratio", "error_estimate", "t_violation"):
            if ev.get(k) is not None:
                decode_float_or_nan(ev[k], f"counterexample.evaluation.{k}")
    try:
        failed = claim.violated_hypotheses(case)
    except KpverifyError:
        raise
    except NotImplementedError:  # a user's claim that does not check its hypotheses
        return
    except Exception as exc:  # noqa: BLE001 - the case is of a kind the claim does not take
        raise ParameterError("counterexample.case", f"a case of the kind claim {claim.key} takes",
                             f"{type(case).__name__} ({type(exc).__name__}: {exc})") from None
    if failed:
        raise ParameterError("counterexample.case", f"a case satisfying the hypotheses of {claim.key}",
                             "one that fails: " + "; ".join(failed))
