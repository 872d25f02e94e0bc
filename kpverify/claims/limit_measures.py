"""What the constant- and convergent-input claims share (arXiv:2603.03891, "Theorems 3.4 and 3.5").

``measured`` turns a distance into an Evaluation, the distances treat infinities as points, and
``LimitClaim`` is the base of both packages' claims: cases from the package's strategy and the
hypotheses both theorems state (a generalized play or a numerical-section model, an admissible
initial state, K in the drawn range).
"""

from __future__ import annotations

import math

import numpy as np

from ..curves import PiecewiseLinear, TanhCurve
from ..dynamics import boundary_pair
from ..errors import ParameterError
from ..jsonvalues import encode
from ..operators import KPOperator, MSMAModel, PrandtlIshlinskii
from .base import Claim, Evaluation, Undecided

EPS = float(np.finfo(float).eps)
#: the texts a claim states (``Claim.describe``), which ``LimitClaim.texts`` may set
TEXT_FIELDS = ("paper_ref", "statement", "hypotheses", "reading", "rationale", "quantity", "bound")
#: the vector-memory models of the numerical section (``kpverify.strategies.numerical_section_operators``)
NUMERICAL_MODELS = (MSMAModel, PrandtlIshlinskii, KPOperator)


def fmt_range(lo: float, hi: float) -> str:
    """[lo, hi] as a hypotheses text writes it."""
    return f"[{lo:g}, {hi:g}]"


def measured(lhs: float, error_estimate: float, **kw) -> Evaluation:
    """Evaluation(lhs, 0) with lhs snapped to 0 when it is within the error estimate (or 1e-12).

    Equality cases (the limit *is* u1, computed along two roundings) would otherwise feed
    rounding noise to Hypothesis's target phase, which then hill-climbs on it for minutes.
    """
    err = float(error_estimate)
    if 0.0 < lhs <= max(err, 1e-12):
        lhs = 0.0
    if "details" in kw:
        kw["details"] = encode(kw["details"])
    return Evaluation(float(lhs), 0.0, error_estimate=err, **kw)


def dist_to_set(x: float, pts) -> float:
    """Distance from x to the finite set pts (inf for an empty set or an infinite x)."""
    if not pts:
        return math.inf
    if not math.isfinite(x):
        return math.inf
    return min(abs(x - p) for p in pts)


def same_limit_gap(a: float, b: float) -> float:
    """|a - b| with +-inf treated as points (equal infinities: 0)."""
    if a == b:
        return 0.0
    if not (math.isfinite(a) and math.isfinite(b)):
        return math.inf
    return abs(a - b)


def dist_to_interval(x: float, lo: float, hi: float) -> float:
    """Distance from x to [lo, hi]."""
    return max(lo - x, x - hi, 0.0)


def level_inside(op, R: float) -> bool:
    """inf gamma_l < R < sup gamma_r (summed curves for vector memory): both curves attain R."""
    left, right = boundary_pair(op)
    return left.range.inf < R < right.range.sup


def case_level_inside(case) -> bool:
    """``level_inside`` for the case's operator and the limit of its input."""
    op, r = case.build()
    return level_inside(op, float(r.limit))


def require_level_inside(case) -> None:
    """Undecided unless the case's level is inside (the repairs' added hypothesis)."""
    if not case_level_inside(case):
        raise Undecided("outside the repaired hypotheses")


def model_violations(op, numerical: bool) -> list[str]:
    """The operator hypothesis: a generalized play with piecewise-linear or tanh curves, or a numerical model."""
    if numerical:
        if isinstance(op, NUMERICAL_MODELS):
            return []
        return [f"a numerical-section model (MSMA-like, Prandtl-Ishlinskii, KP), not {type(op).__name__}"]
    if not getattr(op, "is_generalized_play", False):
        return [f"a generalized play (scalar memory), not {type(op).__name__}"]
    kinds = (PiecewiseLinear, TanhCurve)
    if not (isinstance(op.left, kinds) and isinstance(op.right, kinds)):
        return ["boundary curves piecewise linear or tanh"]
    return []


def state_violations(op, u0: float, w0, name: str = "(u0, w0)") -> list[str]:
    """Admissibility gamma_r(u0) <= w0 <= gamma_l(u0) (per element for vector memory).

    Up to rounding of the drawn state (4 ulps): the operator projects w0 onto the interval anyway (rv).
    ``w0 = None`` is the operator's default state, admissible by construction.
    """
    if w0 is None:
        return []
    bounds = op.state_bounds(u0)
    if op.scalar_memory:
        pairs = [(bounds, float(w0))]
    else:
        ws = np.asarray(w0, dtype=float).reshape(-1)
        if ws.size != len(op.elements):
            return [f"{name} admissible: one state per element ({len(op.elements)}), got {ws.size}"]
        pairs = [((float(lo), float(hi)), float(w)) for lo, hi, w in zip(*bounds, ws)]
    for (lo, hi), w in pairs:
        tol = 4.0 * EPS * max(1.0, abs(lo), abs(hi))
        if not lo - tol <= w <= hi + tol:
            return [f"{name} admissible: gamma_r(u0) <= w0 <= gamma_l(u0) (w0 = {w!r} outside [{lo!r}, {hi!r}])"]
    return []


class LimitClaim(Claim):
    """Base of the constant- and convergent-input claims.

    Subclasses set ``texts`` (a dict of the texts it states: paper_ref, statement, hypotheses,
    reading, rationale, quantity; what it leaves out is inherited), ``case_strategy`` (a strategy
    function taking ``numerical``), ``gains`` (the stated range of K) and ``input_violations``
    (what the claim requires of r and the horizon).
    """

    texts: dict = {}
    numerical = False
    bound = "0"
    case_strategy = None
    gains = (0.0, math.inf)
    #: the quick profile decides 28 to 30 of 30 cases of every claim here that holds
    min_decided = 25

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        for name, text in cls.__dict__.get("texts", {}).items():
            if name not in TEXT_FIELDS:
                raise ParameterError("texts", f"keys among {TEXT_FIELDS}", name)
            setattr(cls, name, text)

    def cases(self):
        return self.case_strategy(numerical=self.numerical)

    def violated_hypotheses(self, case) -> list[str]:
        """The stated hypotheses that ``case`` fails (empty when it satisfies all of them)."""
        op, r = case.build()
        found = model_violations(op, self.numerical) + state_violations(op, case.initial.u0, case.initial.w0)
        lo, hi = self.gains
        if not lo <= case.K <= hi:
            found.append(f"K in {fmt_range(lo, hi)} (K = {case.K!r})")
        return found + self.input_violations(case, op, r)

    def input_violations(self, case, op, r) -> list[str]:
        raise NotImplementedError


class LevelInside:
    """Mixin of the repairs adding inf gamma_l < R < sup gamma_r: cases filtered, the hypothesis checked.

    ``level_text`` is the added hypothesis as the claim's texts state it.
    """

    level_text = ""

    def cases(self):
        return super().cases().filter(case_level_inside)

    def input_violations(self, case, op, r) -> list[str]:
        found = super().input_violations(case, op, r)
        if r.limit is not None and not level_inside(op, float(r.limit)):
            found.append(self.level_text)
        return found
