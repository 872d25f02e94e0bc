"""Fig. 3 of arXiv:2603.03891: a step r = R converges as Theorem 3.4 says, at the exponential rate K s."""

from __future__ import annotations

import math

import numpy as np

from ...coverage import cover
from ...dynamics import as_method
from ...dynamics.memo import Memo
from ...dynamics.passages import T0_STEP, ascending_passage, fig3_horizon, final_regime
from ...signals import Step
from ..base import Undecided
from . import statements as T
from .measurement import FamilyClaim, combine, pair_of, solve_problem
from .models import attainable_range, in_msma_family, on_gamma_r_at_zero
from .strategies import FIG3_GAIN_RANGE, FIG3_K2_MAX, fig3_cases

EPS = float(np.finfo(float).eps)
#: evaluations of identical Fig. 3 cases (Hypothesis redraws the paper's case often); deterministic.  Keyed by
#: (case, method): the search's REFERENCE and the certification's CERTIFIED_REFERENCE are distinct entries.
_EVALUATIONS = Memo("fig3-evaluation")


def _evaluate_or_undecided(case, method):
    try:
        return _evaluate(case, method)
    except Undecided as exc:  # memoised too: an undecided case is as costly to redo as a decided one
        return exc


def _evaluate(case, method):
    pair = pair_of(case)
    op, r = pair.build()
    R = float(r.value)
    K1, K2 = float(pair.first.K), float(pair.partner.K)
    left, right = op.boundary_curves()
    ls = right.level_set(R)
    if ls is None or not math.isfinite(ls[0]):
        raise Undecided("R is not attained by Gamma_r (outside the hypotheses)")
    u2 = float(ls[0])
    scale_u = max(1.0, abs(u2))
    regimes = []
    init = pair.first.initial
    p = ascending_passage(op, R, K1, init.u0, init.w0, r.t0)  # x_last does not depend on K
    if p is None:
        raise Undecided("R is not attained by the ascending branch")
    for problem in (pair.first, pair.partner):
        K = float(problem.K)
        sol = solve_problem(problem, method)
        reg = final_regime(op, r, K, sol, R, p.x_last)
        if reg["limit_kind"] == "undecided":
            raise Undecided(reg["undecided_reason"], K=K, regimes=regimes + [reg])
        regimes.append(reg)
    parts = []
    for reg in regimes:
        K = reg["K"]
        if reg["limit_kind"] == "diverge":
            parts.append((math.inf, 0.0, f"K={K:g}: u diverges"))
            continue
        lo, hi = reg["limit_lo"], reg["limit_hi"]
        dist = max(lo - u2, u2 - hi, 0.0)
        parts.append((dist / scale_u, (reg["error_estimate"] + 16 * EPS * scale_u) / scale_u,
                      f"K={K:g}: limit vs u2"))
        s = reg.get("slope")
        parts.append((0.0 if (s is not None and s > 0) else 1.0, 0.0, f"K={K:g}: exponential last regime"))
        fit = reg.get("fit")
        if fit is not None and s is not None and s > 0:
            rate = K * s
            parts.append((abs(fit["rate"] - rate) / rate, fit["bound"] / rate + 1e-9,
                          f"K={K:g}: fitted rate vs K s"))
    s1, s2 = regimes[0].get("slope"), regimes[1].get("slope")
    if s1 and s2 and s1 > 0 and s2 > 0:
        ratio = (K2 * s2) / (K1 * s1)
        parts.append((abs(ratio / (K2 / K1) - 1.0), 1e-10, "rate ratio vs K2/K1"))
    details = {"R": R, "u2": u2, "K1": K1, "K2": K2, "regimes": regimes}
    if s1 and s2:
        details["rates"] = [K1 * s1, K2 * s2]
    return combine(parts, details)


def _same_step_and_state(pair) -> bool:
    a, b = pair.first, pair.partner
    return a.operator == b.operator and a.signal == b.signal and a.initial.to_dict() == b.initial.to_dict()


class Fig3ExponentialConvergence(FamilyClaim):
    id = "fig3-exponential-convergence"
    variant = T.VARIANT
    paper_ref = T.FIG3_PAPER_REF
    statement = T.FIG3_STATEMENT
    hypotheses = T.FIG3_HYPOTHESES
    reading = T.FIG3_READING
    quantity = T.FIG3_QUANTITY
    bound = "0"
    #: the quick profile decides all of its 30 cases
    min_decided = 25

    def cases(self):
        return fig3_cases().filter(lambda c: c is not None)

    def evaluate(self, case, method="reference"):
        got = _EVALUATIONS.get(_evaluate_or_undecided, case, as_method(method))
        if isinstance(got, Undecided):
            raise Undecided(got.reason, **got.details)
        if got.decided and "rate ratio vs K2/K1" in got.details.get("parts", {}):
            cover("fig3:rate-ratio-decided")
        return got

    def violated_hypotheses(self, case) -> list[str]:
        try:
            pair = pair_of(case)
        except Undecided:
            return ["two problems (a ProblemPair) at gains K1 < K2"]
        out = []
        op, r = pair.build()
        if not in_msma_family(op):
            return ["the operator is in the MSMA-like model family"]
        if not (isinstance(r, Step) and r.t0 == T0_STEP and r.rise == 0.0 and r.initial == 0.0):
            out.append(f"r = Step(R, t0 = {T0_STEP:g}) from r = 0")
            return out
        lo, hi = attainable_range(op)
        R = float(r.value)
        if not (R > 0 and lo < R <= hi):
            out.append(f"R in (0, sup] attained by both summed boundary curves (R = {R!r}, range [{lo:g}, {hi:g}])")
        init = pair.first.initial
        if init.u0 != 0.0 or not on_gamma_r_at_zero(op, init.w0):
            out.append("u0 = 0 with every element on its gamma_r (H(0) = 0)")
        if not _same_step_and_state(pair):
            out.append("both problems have the same operator, step and initial state")
        K1, K2 = float(pair.first.K), float(pair.partner.K)
        lo_k, hi_k = FIG3_GAIN_RANGE
        if not (lo_k <= K1 <= hi_k and K1 < K2 and (K2 <= hi_k or K2 == min(2.0 * K1, FIG3_K2_MAX))):
            out.append(f"gains K1 < K2 in [{lo_k:g}, {hi_k:g}] (K1 = {K1!r}, K2 = {K2!r})")
        p = ascending_passage(op, R, K1) if not out else None
        if p is not None:
            want = (fig3_horizon(p, K1), fig3_horizon(p, K2, K1))
            got = (float(pair.first.t_end), float(pair.partner.t_end))
            if not all(math.isclose(g, w, rel_tol=1e-9) for g, w in zip(got, want)):
                out.append(f"horizons: entry into the last piece + N_TAU/(K s) (want {want}, got {got})")
        return out
