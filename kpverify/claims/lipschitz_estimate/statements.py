"""The texts of the operator claims: inequality (qw), its reading with initial data, the Lipschitz remark.

One class of texts per claim (the claim class inherits it); ranges are quoted from the constants
the strategies draw with.
"""

from __future__ import annotations

from .refinement import DENSE
from .strategies import (AMPLITUDE_EXP, CENTER_NUMERICAL, JUMP_WIDTH_EXP, MAX_SAMPLES, MAX_SLOPE, SQRT_MAX_SLOPE,
                         STATE_OFFSET)


def num(x: float) -> str:
    """A number as the texts write it: 12, 0.25, -6; 1e-2, 2e4 for the very small and very large."""
    if x == 0 or 1e-2 < abs(x) < 1e3:
        return f"{x:g}"
    mantissa, exponent = f"{x:.2e}".split("e")
    return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"


_CURVES = (
    "gamma_r <= gamma_l continuous non-decreasing (no Lipschitz bound): piecewise linear (flats, saturation, "
    "steep/shallow, touching, linear extension), tanh, and piecewise-linear proxies of non-Lipschitz curves "
    f"(sqrt cusp with slope up to {num(SQRT_MAX_SLOPE)}, near-jumps of width down to {num(10.0 ** JUMP_WIDTH_EXP[0])})"
)
_INPUT_KINDS = (
    "shifted by a constant, different on part of the window, drifting away from a sample on, slightly perturbed, "
    "independent or scaled"
)
_INPUTS = (
    f"continuous piecewise-linear inputs (2-{MAX_SAMPLES + 1} samples, amplitudes "
    f"{num(10.0 ** AMPLITUDE_EXP[0])}..{num(10.0 ** AMPLITUDE_EXP[1])}; u2 equal, {_INPUT_KINDS}; "
    "samples at curve knots)"
)
_T = "T = t2 (the smallest T, hence the smallest M, allowed)"
_MODELS = "MSMA-like model (default and perturbed), PI (saturated or not), KP operators"
_NUMERICAL_CENTRE = f"centred on [{CENTER_NUMERICAL[0]:g}, {CENTER_NUMERICAL[1]:g}]"


class QwTexts:
    paper_ref = "Inequality (qw), section 'Generalized play operator' (cited from Visintin, Section III.2)"
    statement = (
        "For continuous piecewise-linear u1, u2 on [0, T] and eps_k = H(u_k, w0k): for every [t1, t2] in [0, T], "
        "max_[t1,t2] |eps1 - eps2| <= max{|eps1(t1) - eps2(t1)|, m_M(max_[t1,t2] |u1 - u2|)}, "
        "m_M = max(|gamma_l|_M, |gamma_r|_M), M = max{|u_k(t)| : t in [0, T], k = 1, 2}."
    )
    hypotheses = (
        f"{_CURVES}; {_INPUTS}; admissible w0k (on gamma_r, on gamma_l, inside; sometimes equal); "
        f"t1 at a sample or inside an interval; {_T}."
    )
    reading = (
        "The max over [t1, t2] is over the continuous interval: exact for piecewise-linear curves (exact refinement "
        f"at knot crossings and held-value crossings), sampled {DENSE} points per interval for tanh curves (a lower "
        "bound of the max, so a violation is real; the monotone-envelope bound of the gap is reported in the "
        "details).  "
        "Every window end t2' of the refined grid in [t1, t2] is tested (with T = t2'); the worst is reported "
        "(among the ends where the max has grown beyond |eps1(t1) - eps2(t1)|, if any: the others are "
        "equalities).  m_M is computed exactly by Curve.modulus.  The non-Lipschitz curves are represented by "
        "very steep piecewise-linear proxies (CallableCurve needs a finite declared Lipschitz bound and bounds its "
        "modulus by L h)."
    )
    quantity = "max_[t1,t2] |eps1 - eps2|"
    bound = "max{|eps1(t1) - eps2(t1)|, m_M(max_[t1,t2] |u1 - u2|)}"


class QwNumericalTexts(QwTexts):
    statement = (
        "Vector-memory analogue for H = offset + slope u + sum_i weights_i w_i (w_i generalized plays): "
        "max_[t1,t2] |H(u1) - H(u2)| <= slope h + sum_i weights_i max{|w_1i(t1) - w_2i(t1)|, m_{M,i}(h)}, "
        "h = max_[t1,t2] |u1 - u2|, m_{M,i} the modulus of element i's curves, M as in (qw)."
    )
    hypotheses = (
        "The numerical section's models (MSMA-like model with default and perturbed parameters, PI operators with "
        f"and without saturation, KP operators); inputs and states as for the as-stated claim, {_NUMERICAL_CENTRE}; "
        "admissible element states."
    )
    reading = (
        "|H1 - H2| <= slope |u1 - u2| + sum_i weights_i |w_1i - w_2i| and (qw) for each element give the bound; "
        "tested with the exact refinement over every element's curves (all piecewise linear)."
    )
    bound = "slope h + sum_i weights_i max{|dw_i(t1)|, m_{M,i}(h)}"


class InitialDataTexts(QwTexts):
    statement = (
        "(qw) with t1 = 0 in terms of the data (u_k, w0k) of H: C(R+) x R -> C, for any w01, w02 in R "
        "(projected by (rv)): max_[0,t2] |eps1 - eps2| <= max{|w01 - w02|, m_M(max_[0,t2] |u1 - u2|)}."
    )
    hypotheses = (
        f"{_CURVES}; {_INPUTS}; w0k admissible or anywhere within {STATE_OFFSET:g} of the admissible interval; "
        f"t1 = 0; {_T}."
    )
    reading = (
        "(rv) defines H(u, w0) for every real w0 (the projection at t = 0); the paper then assumes w0 admissible.  "
        "This reading keeps w0 arbitrary and puts the data |w01 - w02| in place of |eps1(0) - eps2(0)|; it holds "
        "since the projection is 1-Lipschitz in (w0, gamma_r(u0), gamma_l(u0)) in the max norm."
    )
    bound = "max{|w01 - w02|, m_M(max_[0,t2] |u1 - u2|)}"


class LipschitzTexts:
    paper_ref = (
        "Remark after (qw): 'If gamma_l, gamma_r are Lipschitz continuous, then H is also Lipschitz continuous'"
    )
    statement = (
        "With Lipschitz gamma_l, gamma_r, H(., w0) is Lipschitz continuous: "
        "sup_[0,T] |H(u1, w0) - H(u2, w0)| <= L sup_[0,T] |u1 - u2| with L = max(Lip gamma_l, Lip gamma_r)."
    )
    hypotheses = (
        f"Lipschitz gamma_r <= gamma_l: piecewise linear (flats, saturation, steep up to slope {num(MAX_SLOPE)}, "
        "touching, linear extension) and tanh; continuous piecewise-linear inputs as for (qw) (u2 not drawn equal to "
        "u1); one initial state w0 (admissible at u1(0)) given to both inputs, projected by (rv) at u1(0) and at "
        "u2(0); every T."
    )
    reading = (
        "Lipschitz in the sup norm on [0, T] for equal initial data w0, with the constant (qw) gives: "
        "L = max(Lip gamma_l, Lip gamma_r) (at t = 0 the projections of one w0 at u1(0), u2(0) differ by at most "
        "L |u1(0) - u2(0)|).  Every T of the refined grid is tested, the worst reported; op.lipschitz is recorded."
    )
    quantity = "sup_[0,T] |H(u1, w0) - H(u2, w0)|"
    bound = "L sup_[0,T] |u1 - u2|"


class LipschitzNumericalTexts(LipschitzTexts):
    statement = (
        "The numerical section's operators H = offset + slope u + sum_i weights_i w_i are Lipschitz with the "
        "constant they report, L = slope + sum_i weights_i max(Lip gamma_l,i, Lip gamma_r,i): "
        "sup_[0,T] |H(u1, w0) - H(u2, w0)| <= L sup_[0,T] |u1 - u2|."
    )
    hypotheses = (
        f"{_MODELS}; inputs as for (qw) {_NUMERICAL_CENTRE}; one initial state vector for both inputs, projected "
        "element-wise by (rv)."
    )
    reading = (
        "L = op.lipschitz (the constant the operator reports); every T tested, the worst reported."
    )
