"""Proofs that the control error e = r - H(u) tends to 0 (or not) for convergent inputs.

Fig. 4 of arXiv:2603.03891 and Theorem 3.5: the Fig. 4 burst family by a monotonicity argument
after its proven monotone tail, inputs constant after some time from the constant-input analysis
of a computed state (docs/claims/numerical_section.md).
"""

from __future__ import annotations

import math

import numpy as np

from ..curves import approach_slope, crossing
from .inputs import burst_tail_start
from .limits import limit_from_state


def burst_e_to_zero_proof(op, r, t_max: float = 50.0) -> dict:
    """Proof that e(t) -> 0 for the Fig. 4 input (a ``SaturatingBurst``), from any initial state, or why not.

    Let t_b be the rigorous time after which r' > 0 and r < a1 (``burst_tail_start``).  (A) If e(tau) >= 0
    for some tau >= t_b, then e >= 0 on [tau, inf): at the last zero sigma before a negative value u
    decreases, every element output is non-increasing, so e(t) >= r(t) - r(sigma) > 0, a contradiction.
    Hence u is non-decreasing, w = phi(u) for the ascending branch phi >= Gamma_r through the state at tau;
    u stays below min{v : phi(v) >= a1} <= u2 (else e < 0), converges, and e -> a1 - phi(lim u) >= 0, which
    must be 0 (else u' -> K e > 0 and u would be unbounded).  (B) Otherwise e < 0 on [t_b, inf): u decreases,
    w = psi(u) for the descending branch psi <= Gamma_l; inf Gamma_l < a1 keeps u bounded below (else e > 0
    eventually), and e -> a1 - psi(lim u) <= 0 must be 0 likewise.  Needs: a1 attained by Gamma_r (so by
    every ascending branch) and inf Gamma_l < a1 (so for every descending branch).
    """
    left, right = op.boundary_curves()
    a1 = float(r.a1)
    out = {"a1": a1, "sup_Gamma_r": right.range.sup, "inf_Gamma_l": left.range.inf}
    tb = burst_tail_start(r, t_max=t_max)
    out["t_b"] = tb
    if tb is None:
        out.update(kind="undecided", reason=f"no proven monotone tail of r before t = {t_max:g}")
        return out
    ls = right.level_set(a1)
    attained_up = ls is not None and math.isfinite(ls[0])
    below_down = left.range.inf < a1
    if attained_up and below_down:
        out.update(kind="zero", reason="proof (A)/(B): e -> 0 from any state at t_b")
        return out
    # outside the hypotheses: a1 above sup Gamma_r (u drifts up, e -> a1 - sup) or below inf Gamma_l
    if not attained_up and a1 > right.range.sup:
        out.update(kind="nonzero", limit_abs_e=a1 - right.range.sup,
                   reason="a1 > sup Gamma_r: u increases without bound, e -> a1 - sup Gamma_r")
        return out
    out.update(kind="undecided", reason="a1 at an unattained bound of the curves")
    return out


def eventually_constant_e_limit(op, R: float, K: float, sol) -> dict:
    """lim |e| for an input constant (= R) after t_b <= t_end, from the computed state at t_end.

    ``limit_from_state`` proves the limit of u (an enclosure carrying the method's error): a finite point
    means w -> R, e -> 0 (exponentially on a piece of slope s > 0: rate K s; or exactly at a rest).  When
    e(t_end) is within the error of 0 the direction is unknown; then e -> 0 still follows when both the
    ascending and the descending branch through the state attain R.
    """
    err = float(sol.error_estimate)
    u_T = float(sol.u[-1])
    state = np.asarray(sol.final_state, dtype=float)
    w_T = float(op.output(state, u_T))
    out = {"R": R, "u_end": u_T, "e_end": R - w_T, "error_estimate": err}
    kind, lo, hi, why = limit_from_state(op, R, u_T, state, err)
    if kind == "point":
        d = 1 if R > w_T else -1
        phi = op.branch(state, u_T, d)
        v, _ = crossing(phi, u_T, d, R)
        s = approach_slope(phi, v, d) if isinstance(v, float) else None
        out.update(kind="zero", limit=[lo, hi], slope=s, rate=K * s if s is not None else None,
                   how="constant-input analysis of the state at t_end")
        return out
    if kind == "diverge":
        d = 1 if R > w_T else -1
        rng = op.branch(state, u_T, d).range
        lim_w = rng.sup if d > 0 else rng.inf
        out.update(kind="nonzero", limit_abs_e=abs(R - lim_w), how="proven drift: R beyond the branch")
        return out
    attained = []
    for d in (+1, -1):
        ls = op.branch(state, u_T, d).level_set(R)
        attained.append(ls is not None and math.isfinite(ls[0] if d > 0 else ls[1]))
    if all(attained):
        out.update(kind="zero", how="e(t_end) within the error of 0; both branches attain R")
        return out
    out.update(kind="undecided", reason=why)
    return out
