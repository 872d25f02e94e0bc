"""An MSMA-like hysteresis model for the paper's numerical section (ILLUSTRATIVE parameters).

The paper ("Numerical Cases") uses "three saturated elementary Prandtl-Ishlinskii
play-type operators connected in parallel", identified from an MSMA actuator, with
r and H(u) used without the 1e-4 scaling.  The identified parameters are not
published; the defaults below are chosen by hand to have the qualitative features
the text describes, and are *not* identified from data.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..validation import operator_array
from .generalized_play import SaturatedPlay
from .parallel import ParallelPlays

#: Illustrative (not identified) parameters: half-widths a_i, slopes k_i, lower levels L_i.
DEFAULT_WIDTHS = (0.5, 1.0, 1.5)
DEFAULT_SLOPES = (0.5, 0.5, 0.25)
DEFAULT_LOWERS = (0.25, 2.0, 1.375)


class MSMAModel(ParallelPlays):
    """H(u) = sum_i (SaturatedPlay(a_i, L_i, L_i + 1, k_i)(u) - L_i), for unipolar u >= 0.

    Element i is the generalized play with gamma_l,i(u) = sat(k_i (u + a_i)),
    gamma_r,i(u) = sat(k_i (u - a_i)), sat = clip to [L_i, L_i + 1]; the offset
    -sum L_i shifts each element's contribution to [0, 1], so H takes values in
    [0, 3].  With the default (illustrative, NOT identified) parameters
    a = (0.5, 1, 1.5), k = (0.5, 0.5, 0.25), L = (0.25, 2, 1.375) the ramps are

    ========  =====================  =====================
    element   ascending (gamma_r)    descending (gamma_l)
    ========  =====================  =====================
    1         u in [1, 3]            u in [0, 2]
    2         u in [5, 7]            u in [3, 5]
    3         u in [7, 11]           u in [4, 8]
    ========  =====================  =====================

    so Gamma_r = sum gamma_r,i - sum L_i is 0 up to u = 1, flat at 1 on [3, 5],
    2 at u = 7 and 3 from u = 11; Gamma_l is 0 at u = 0, flat at 1 on [2, 3],
    2 at u = 14/3 and 3 from u = 8.  Hence: non-strictly monotone branches with
    flat regions, a large loop (Gamma_r = 2 at u2 = 7 versus Gamma_l = 2 at
    u1 = 14/3), and every level R in [0, 3] is attained by both Gamma_l and Gamma_r
    at some u >= 0 -- in particular R in [0.1, 2.1] (Case 3) and R = 2 (Cases 1, 2).
    Lipschitz constant sum k_i = 1.25.  Default state at u0: every element at its
    gamma_r, i.e. H(u0) = Gamma_r(u0) (H = 0 at u0 = 0).
    """

    def __init__(self, widths=DEFAULT_WIDTHS, slopes=DEFAULT_SLOPES, lowers=DEFAULT_LOWERS, *, strict: bool = False):
        widths = operator_array("widths", widths, min_len=1)
        slopes = operator_array("slopes", slopes, min_len=1)
        lowers = operator_array("lowers", lowers, min_len=1)
        if np.any(widths <= 0):
            i = int(np.flatnonzero(widths <= 0)[0])
            raise ParameterError("widths", "widths > 0", f"widths[{i}]={float(widths[i])!r}")
        if np.any(slopes <= 0):
            i = int(np.flatnonzero(slopes <= 0)[0])
            raise ParameterError("slopes", "slopes > 0", f"slopes[{i}]={float(slopes[i])!r}")
        if not (widths.shape == slopes.shape == lowers.shape):
            raise ParameterError(
                "slopes", f"as many slopes and lowers as widths ({widths.size})", f"{slopes.size} slopes, {lowers.size} lowers"
            )
        self.widths, self.slopes, self.lowers = widths, slopes, lowers
        elements = [SaturatedPlay(a, lo, lo + 1.0, k, strict=strict) for a, k, lo in zip(widths, slopes, lowers)]
        super().__init__(elements, np.ones(widths.size), 0.0, -float(lowers.sum()), strict=strict)

    def to_dict(self) -> dict:
        return self._with_strict(
            {
                "kind": "msma",
                "widths": self.widths.tolist(),
                "slopes": self.slopes.tolist(),
                "lowers": self.lowers.tolist(),
            }
        )
