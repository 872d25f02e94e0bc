"""The ILLUSTRATIVE MSMA-like model family the numerical-section claims are tested on.

The paper's identified model is unpublished: ``MSMAModel()`` (hand-chosen parameters,
kpverify/operators/msma.py) and perturbations of its widths, slopes and lowers (arXiv:2603.03891,
Section "Numerical Cases").
"""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from ... import strategies as S
from ...coverage import cover
from ...operators import MSMAModel

#: the default illustrative model (operators are immutable; one instance saves its construction per draw)
DEFAULT_MODEL = MSMAModel()
#: ranges of the perturbed parameters (each of the three elements drawn independently)
WIDTH_RANGE = (0.2, 2.0)
SLOPE_RANGE = (0.2, 1.0)
LOWER_RANGE = (0.0, 2.5)

# strategies built once (building them inside a composite costs more than drawing from them)
_MSMA_KINDS = st.sampled_from(["default", "default", "widths-slopes", "all"])
_WIDTHS = st.tuples(*[S.floats_in(*WIDTH_RANGE)] * 3)
_SLOPES = st.tuples(*[S.floats_in(*SLOPE_RANGE)] * 3)
_LOWERS = st.tuples(*[S.floats_in(*LOWER_RANGE)] * 3)


@st.composite
def msma_family(draw):
    """MSMAModel(): default (the paper-like illustrative model), widths/slopes perturbed, or all perturbed.

    Lower levels stay >= 0, so Gamma_r(0) = 0 and the paper's initial state H(0) = 0 is on both the
    all-low branch and the rest point of r = 0; every element contributes [0, 1], H in [0, 3].
    """
    kind = draw(_MSMA_KINDS)
    cover(f"operator:msma-{kind}")
    if kind == "default":
        return DEFAULT_MODEL
    widths = draw(_WIDTHS)
    slopes = draw(_SLOPES)
    if kind == "widths-slopes":
        return MSMAModel(widths=widths, slopes=slopes)
    return MSMAModel(widths=widths, slopes=slopes, lowers=draw(_LOWERS))


def in_msma_family(op) -> bool:
    """Is ``op`` a model ``msma_family`` draws: three elements, widths, slopes, lowers in their ranges?

    (The default model's parameters lie in the ranges too.)
    """
    if not isinstance(op, MSMAModel) or op.widths.size != 3 or op.strict:
        return False
    return all(lo <= float(v) <= hi
               for vals, (lo, hi) in ((op.widths, WIDTH_RANGE), (op.slopes, SLOPE_RANGE), (op.lowers, LOWER_RANGE))
               for v in vals)


def on_gamma_r_at_zero(op, w0) -> bool:
    """w0 is the paper's initial state at u0 = 0: None (the default) or every element on its gamma_r (H(0) = 0)."""
    return w0 is None or np.array_equal(np.atleast_1d(np.asarray(w0, dtype=float)), op.initial_state(0.0, None))


def fig5_models():
    """The default illustrative model first, then a few perturbations (discrete: steady states are costly)."""
    return (
        MSMAModel(),
        MSMAModel(widths=(0.4, 1.0, 1.5)),
        MSMAModel(slopes=(0.6, 0.5, 0.3)),
        MSMAModel(lowers=(0.5, 2.0, 1.0)),
        MSMAModel(widths=(0.5, 0.8, 2.0), slopes=(0.4, 0.6, 0.25)),
    )


def attainable_range(op) -> tuple[float, float]:
    """[lo, hi]: the levels attained by both summed boundary curves (Gamma_l, Gamma_r) = op.boundary_curves()."""
    left, right = op.boundary_curves()
    lo = max(left.range.inf, right.range.inf)
    hi = min(left.range.sup, right.range.sup)
    return float(lo), float(hi)


def model_text(op) -> str:
    """'widths 0.5, 1, 1.5; slopes ...; lowers ...' of an MSMAModel."""
    def g(vals):
        return ", ".join(f"{float(v):g}" for v in vals)

    return f"widths {g(op.widths)}; slopes {g(op.slopes)}; lowers {g(op.lowers)}"
