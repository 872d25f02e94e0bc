"""Curves and operators of highprec in mpmath, rebuilt from ``to_dict()`` descriptions.

``MPCurve`` (continuous non-decreasing piecewise-linear) and ``operator_model``: every supported
operator kind as H(u) = offset + k u + sum_i c_i w_i over generalized plays (gamma_l,i, gamma_r,i).
"""

from __future__ import annotations

import bisect
import math

from .precision import ZERO, mpf, to_mp

class MPCurve:
    """A continuous non-decreasing piecewise-linear curve from its dict (x, y, extrapolation)."""

    def __init__(self, x, y, extrapolation="constant"):
        self.x = [to_mp(v) for v in x]
        self.y = [to_mp(v) for v in y]
        n = len(self.x)
        self.s = [(self.y[i + 1] - self.y[i]) / (self.x[i + 1] - self.x[i]) for i in range(n - 1)]
        if extrapolation == "linear":
            self.sl, self.sr = self.s[0], self.s[-1]
        elif extrapolation == "constant":
            self.sl = self.sr = ZERO
        else:  # pragma: no cover
            raise ValueError(extrapolation)

    @classmethod
    def from_dict(cls, d):
        if d.get("kind") != "piecewise_linear":
            raise NotImplementedError(f"highprec: curve kind {d.get('kind')!r}")
        return cls(d["x"], d["y"], d.get("extrapolation", "constant"))

    def segment(self, u):
        """(slope, x_ref, y_ref) of the linear piece containing u (right piece at a knot)."""
        x = self.x
        if u < x[0]:
            return self.sl, x[0], self.y[0]
        if u >= x[-1]:
            return self.sr, x[-1], self.y[-1]
        i = bisect.bisect_right(x, u) - 1
        return self.s[i], x[i], self.y[i]

    def __call__(self, u):
        s, x0, y0 = self.segment(u)
        return y0 + s * (u - x0)

    def level_points(self, w):
        """Inputs where a *sloped* piece of the curve takes the value w (isolated crossings)."""
        out = []
        x, y = self.x, self.y
        if self.sl > 0 and w < y[0]:
            out.append(x[0] + (w - y[0]) / self.sl)
        for i, s in enumerate(self.s):
            if s > 0 and y[i] <= w <= y[i + 1]:
                out.append(x[i] + (w - y[i]) / s)
        if self.sr > 0 and w > y[-1]:
            out.append(x[-1] + (w - y[-1]) / self.sr)
        return out


def _pl(x, y, extrapolation="constant"):
    return MPCurve(x, y, extrapolation)


def _element_curves(d) -> tuple[MPCurve, MPCurve]:
    """(gamma_l, gamma_r) of a scalar generalized play from its dict (float construction mimicked)."""
    kind = d["kind"]
    if kind == "generalized_play":
        return MPCurve.from_dict(d["left"]), MPCurve.from_dict(d["right"])
    if kind == "play":
        a = float(d["a"])
        return _pl([0.0, 1.0], [a, 1.0 + a], "linear"), _pl([0.0, 1.0], [-a, 1.0 - a], "linear")
    if kind == "saturated_play":
        a, lo, hi, k = float(d["a"]), float(d["lower"]), float(d["upper"]), float(d.get("slope", 1.0))
        x0, x1 = lo / k, hi / k
        return _pl([x0 - a, x1 - a], [lo, hi]), _pl([x0 + a, x1 + a], [lo, hi])
    if kind == "kp_hysteron":
        s1, s2, a = float(d["s1"]), float(d["s2"]), float(d["a"])
        return _pl([s1 - a, s1], [-1.0, 1.0]), _pl([s2, s2 + a], [-1.0, 1.0])
    raise NotImplementedError(f"highprec: operator element kind {kind!r}")


def operator_model(d):
    """(elements [(gamma_l, gamma_r)], weights, linear_slope, offset) from an operator dict."""
    kind = d["kind"]
    if kind in ("generalized_play", "play", "saturated_play", "kp_hysteron"):
        return [_element_curves(d)], [mpf(1)], ZERO, ZERO
    if kind == "parallel_plays":
        els = [_element_curves(e) for e in d["elements"]]
        return els, [to_mp(c) for c in d["weights"]], to_mp(d.get("linear_slope", 0.0)), to_mp(d.get("offset", 0.0))
    if kind == "prandtl_ishlinskii":
        sats = d.get("saturations")
        if sats is None:
            els = [_element_curves({"kind": "play", "a": a}) for a in d["widths"]]
        else:
            els = [_element_curves({"kind": "saturated_play", "a": a, "lower": lo, "upper": hi})
                   for a, (lo, hi) in zip(d["widths"], sats)]
        return els, [to_mp(c) for c in d["weights"]], to_mp(d.get("linear_slope", 0.0)), ZERO
    if kind == "msma":
        ws, ks, ls = d["widths"], d["slopes"], d["lowers"]
        els = [_element_curves({"kind": "saturated_play", "a": a, "lower": lo, "upper": float(lo) + 1.0, "slope": k})
               for a, k, lo in zip(ws, ks, ls)]
        return els, [mpf(1)] * len(els), ZERO, -to_mp(math.fsum(float(v) for v in ls))
    raise NotImplementedError(f"highprec: operator kind {kind!r}")
