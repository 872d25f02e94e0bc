"""A family of plausible MSMA-like models and the survey of the Figs. 3-5 sentences of arXiv:2603.03891 over it.

The paper's identified model ("three saturated elementary Prandtl-Ishlinskii play-type operators connected in
parallel") is unpublished, so a verdict on one hand-chosen model says little.  ``model_family`` draws,
deterministically, models of five kinds: the illustrative ``MSMAModel()``, three saturated plays in parallel,
one saturated play, and Prandtl-Ishlinskii models with and without a linear (zero-threshold) part.  ``survey``
decides one sentence on every model and says on how many it fails and where (f/K against the parameter that
matters).  Ranges and their reasons, readings and results: docs/claims/numerical_section.md.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field

import numpy as np

from ...cases import ProblemPair
from ...dynamics import steady_state
from ...dynamics.passages import T0_STEP, ascending_passage, fig3_horizon
from ...errors import ParameterError, ParameterTypeError
from ...operators import MSMAModel, ParallelPlays, PrandtlIshlinskii, SaturatedPlay
from ...scenario import Scenario
from ...signals import SaturatingBurst, Step
from ..base import Evaluation, Undecided
from .strategies import FIG3_PAPER_GAINS, FIG4_GAINS, FIG4_HORIZON, fig5_signal

# ------------------------------------------------------------------------------------------ the ranges
#: three saturated plays (element i: gamma_r,i rises from 0 at u = threshold_i, slope k_i, to height h_i;
#: gamma_l,i is gamma_r,i shifted left by 2 a_i).  Reasons: docs/claims/numerical_section.md.
THREE_PLAY_RANGES = {
    "threshold_1": (0.0, 2.0),   # dead zone before the first variant switches (twinning-stress threshold)
    "threshold_gap": (0.5, 4.0),  # staggered switching of the three elements (flats of H between ramps)
    "half_width": (0.25, 2.0),   # a large input hysteresis: loop width 2a comparable to the ramp length
    "slope": (0.2, 1.0),          # ramp length h/k in [0.8, 6]: H spans the input range of a few units
    "height": (0.8, 1.2),         # three comparable contributions; sum >= 2.4 > 2.1 = max r of Case 3
}
#: one saturated play: the same quantities, one element carrying the whole output range
SINGLE_PLAY_RANGES = {
    "threshold_1": (0.0, 2.0),
    "half_width": (0.25, 2.0),
    "slope": (0.2, 1.0),
    "height": (2.3, 3.5),         # the attained range must contain r's [0.1, 2.1] and R = 2
}
#: Prandtl-Ishlinskii: linear_slope * u + sum_i weights_i Play(a_i)(u), unsaturated, virgin state w_i = 0
PI_RANGES = {
    "half_width": (0.1, 2.0),    # the same loop widths as the plays
    "weight": (0.1, 0.5),         # initial loading slope c + sum w_i in [0.3, 2]: the plays' slopes
    "linear_slope": (0.1, 0.5),   # the zero-threshold play of "with linear part" (0 without)
}
PI_PLAYS = 3
#: the kinds, in the order of a family
KINDS = ("illustrative", "three-play", "single-play", "pi-no-linear", "pi-linear")
#: how many models of each drawn kind the default family holds (the illustrative model is one more)
DEFAULT_COUNTS = {"three-play": 12, "single-play": 6, "pi-no-linear": 6, "pi-linear": 6}
DEFAULT_SEED = 20260303

# ------------------------------------------------------------------------------------------ the grids
#: f/K of the Fig. 5 survey: the paper's f in {0.01, 0.1, 1, 10} Hz with K in {10, 50} spans [2e-4, 1]
FK_GRID = (0.0002, 0.001, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0)
#: the paper's Case 3 amplitude
PAPER_AMPLITUDE = (1.1, 1.0)
#: Poincare iterations allowed per steady state in the survey (high f/K approaches its orbit slowly)
SURVEY_MAX_PERIODS = 1500
#: "max|e| -> A as f/K grows": |M - A| <= this fraction of A at the largest f/K of the grid
APPROACH_TOL = 0.05
#: the Fig. 5 gain the frequency survey uses and the frequency the gain survey uses
SURVEY_K = 10.0
SURVEY_HZ = 1.0


@dataclass(frozen=True)
class FamilyModel:
    """One model of the family: its kind, name, parameters, operator and the paper's start H(0) = 0."""

    kind: str
    name: str
    params: dict
    op: object = field(repr=False)
    #: the state at u0 = 0 with H(0) = 0 (None: every element on its gamma_r)
    w0: tuple | None = None

    @property
    def reversal_slope(self) -> float:
        """dH/du just after an input reversal: the linear part (0 for saturated plays and PI without it)."""
        return float(self.params.get("linear_slope", 0.0))

    @property
    def loop_width(self) -> float:
        """The largest half-width a: how far u must travel after a reversal before all of H moves."""
        return float(max(self.params["half_width"]))

    def to_dict(self) -> dict:
        return {"kind": self.kind, "name": self.name, "params": _jsonable(self.params),
                "operator": self.op.to_dict()}


def _jsonable(params: dict) -> dict:
    return {k: (list(map(float, v)) if isinstance(v, (tuple, list)) else float(v)) for k, v in params.items()}


# ------------------------------------------------------------------------------------------ constructors
def saturated_plays(thresholds, half_widths, slopes, heights) -> ParallelPlays:
    """sum_i (SaturatedPlay(a_i, L_i, L_i + h_i, k_i) - L_i) with L_i = k_i (threshold_i - a_i).

    gamma_r,i(u) - L_i rises from 0 at u = threshold_i (>= 0, so Gamma_r(0) = 0: the paper's start H(0) = 0) to
    h_i; element i contributes [0, h_i].  arXiv:2603.03891, "Numerical Cases".
    """
    arrs = [np.atleast_1d(np.asarray(v, dtype=float)) for v in (thresholds, half_widths, slopes, heights)]
    names = ("thresholds", "half_widths", "slopes", "heights")
    for nm, a in zip(names, arrs):
        if a.shape != arrs[0].shape or a.ndim != 1 or a.size == 0:
            raise ParameterError(nm, f"{arrs[0].size} finite numbers (one per element)", a.tolist())
        if not np.all(np.isfinite(a)):
            raise ParameterError(nm, "finite numbers", a.tolist())
    th, a, k, h = arrs
    if np.any(th < 0):
        raise ParameterError("thresholds", "thresholds >= 0 (so that H(0) = 0 on gamma_r)", th.tolist())
    lowers = k * (th - a)
    elements = [SaturatedPlay(float(ai), float(lo), float(lo + hi), float(ki))
                for ai, lo, hi, ki in zip(a, lowers, h, k)]
    return ParallelPlays(elements, np.ones(th.size), 0.0, -float(lowers.sum()))


def _msma_params(op: MSMAModel) -> dict:
    a, k, lo = op.widths, op.slopes, op.lowers
    return {"threshold": tuple(float(x) for x in lo / k + a), "half_width": tuple(map(float, a)),
            "slope": tuple(map(float, k)), "height": (1.0,) * a.size}


def illustrative_model() -> FamilyModel:
    """The illustrative MSMAModel() (its thresholds 1, 5, 7, gaps 4, 2 lie in THREE_PLAY_RANGES)."""
    op = MSMAModel()
    return FamilyModel("illustrative", "MSMAModel()", _msma_params(op), op)


def _u(rng, lo_hi, n=None):
    lo, hi = lo_hi
    return rng.uniform(lo, hi, n)


def _three_play(rng, i) -> FamilyModel:
    R = THREE_PLAY_RANGES
    th1 = _u(rng, R["threshold_1"])
    gaps = _u(rng, R["threshold_gap"], 2)
    th = np.concatenate([[th1], th1 + np.cumsum(gaps)])
    a, k, h = _u(rng, R["half_width"], 3), _u(rng, R["slope"], 3), _u(rng, R["height"], 3)
    params = {"threshold": tuple(th), "half_width": tuple(a), "slope": tuple(k), "height": tuple(h)}
    return FamilyModel("three-play", f"three-play-{i}", params, saturated_plays(th, a, k, h))


def _single_play(rng, i) -> FamilyModel:
    R = SINGLE_PLAY_RANGES
    th, a, k, h = (_u(rng, R[n], 1) for n in ("threshold_1", "half_width", "slope", "height"))
    params = {"threshold": tuple(th), "half_width": tuple(a), "slope": tuple(k), "height": tuple(h)}
    return FamilyModel("single-play", f"single-play-{i}", params, saturated_plays(th, a, k, h))


def _pi(rng, i, linear: bool) -> FamilyModel:
    R = PI_RANGES
    a = np.sort(_u(rng, R["half_width"], PI_PLAYS))
    w = _u(rng, R["weight"], PI_PLAYS)
    c = float(_u(rng, R["linear_slope"])) if linear else 0.0
    kind = "pi-linear" if linear else "pi-no-linear"
    params = {"half_width": tuple(a), "weight": tuple(w), "linear_slope": c}
    # the virgin state w_i = 0 at u0 = 0 is admissible (gamma_r(0) = -a_i <= 0 <= a_i) and gives H(0) = 0
    return FamilyModel(kind, f"{kind}-{i}", params, PrandtlIshlinskii(a, w, linear_slope=c), (0.0,) * PI_PLAYS)


_DRAW = {"three-play": _three_play, "single-play": _single_play,
         "pi-no-linear": lambda rng, i: _pi(rng, i, False), "pi-linear": lambda rng, i: _pi(rng, i, True)}


def model_family(counts=None, seed: int = DEFAULT_SEED, include_illustrative: bool = True) -> list[FamilyModel]:
    """The family: the illustrative model, then ``counts[kind]`` draws of each kind (uniform in the ranges).

    Deterministic in ``seed`` (one numpy Generator per kind, so the counts of one kind do not move another's
    draws).  arXiv:2603.03891, "Numerical Cases".
    """
    counts = dict(DEFAULT_COUNTS if counts is None else counts)
    for kind, n in counts.items():
        if kind not in _DRAW:
            raise ParameterError("counts", f"kinds among {sorted(_DRAW)}", kind)
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise ParameterTypeError(f"counts[{kind!r}]", "an int >= 0", n)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ParameterTypeError("seed", "an int", seed)
    out = [illustrative_model()] if include_illustrative else []
    for j, kind in enumerate(_DRAW):
        rng = np.random.default_rng([seed, j])
        out += [_DRAW[kind](rng, i) for i in range(counts.get(kind, 0))]
    return out


def in_documented_ranges(m: FamilyModel) -> list[str]:
    """The documented ranges a family model's parameters leave (empty: all inside)."""
    def inside(v, lo_hi):
        return lo_hi[0] - 1e-12 <= v <= lo_hi[1] + 1e-12

    out = []
    p = m.params
    if m.kind in ("illustrative", "three-play", "single-play"):
        R = THREE_PLAY_RANGES if m.kind != "single-play" else SINGLE_PLAY_RANGES
        th = p["threshold"]
        if len(th) != (1 if m.kind == "single-play" else 3):
            out.append("number of elements")
        if not inside(th[0], R["threshold_1"]):
            out.append("threshold_1")
        if "threshold_gap" in R and not all(inside(b - a, R["threshold_gap"]) for a, b in zip(th, th[1:])):
            out.append("threshold_gap")
        for name in ("half_width", "slope", "height"):
            if not all(inside(v, R[name]) for v in p[name]):
                out.append(name)
    else:
        if len(p["half_width"]) != PI_PLAYS:
            out.append("number of plays")
        for name in ("half_width", "weight"):
            if not all(inside(v, PI_RANGES[name]) for v in p[name]):
                out.append(name)
        c = p["linear_slope"]
        if (m.kind == "pi-linear" and not inside(c, PI_RANGES["linear_slope"])) or (m.kind == "pi-no-linear" and c):
            out.append("linear_slope")
    return out


# ------------------------------------------------------------------------------------------ the sentences
#: sentence id -> (claim id, text)
SENTENCES = {
    "fig3-exponential-convergence": (
        "fig3-exponential-convergence",
        "Fig. 3: the step R = 2 at t = 0.1 s converges to u2 exponentially at the rate K s (K = 10, 50)"),
    "fig4-error-converges-to-zero": (
        "fig4-error-converges-to-zero",
        "Fig. 4: for the paper's burst r -> R_inf = 2 the control error converges to zero (K = 10, 50)"),
    "fig5-monotone-in-frequency": (
        "fig5-monotone-in-frequency",
        "Fig. 5, reading (a): the steady-state max|e| is non-decreasing in f/K"),
    "fig5-monotone-in-gain": (
        "fig5-monotone-in-gain",
        "Fig. 5, reading (b): the steady-state max|e| is non-increasing in K at fixed f"),
    "fig5-below-amplitude": (
        "fig5-below-amplitude",
        "Fig. 5, reading (c): the steady-state max|e| <= A"),
    "fig5-approaches-amplitude": (
        "fig5-below-amplitude",
        "Fig. 5, reading (d): the steady-state max|e| -> A as f/K grows (|M - A| <= 5% of A at the largest f/K)"),
}
FIG5_SENTENCES = ("fig5-monotone-in-frequency", "fig5-monotone-in-gain", "fig5-below-amplitude")


def _orbit(m: FamilyModel, A0, A, hz, K, n_max):
    """The established steady state of model ``m`` under the Fig. 5 input, or None; computed once per process
    (the sentences share them: frequency and amplitude read the same K-fixed grid)."""
    key = (m.kind, m.name, json.dumps(m.params, sort_keys=True, default=str), repr(m.w0), A0, A, hz, K, n_max)
    if key not in _ORBITS:
        o = steady_state(m.op, fig5_signal(A0, A, hz), K, 0.0, m.w0, n_max)
        _ORBITS[key] = o if o.established else None
    return _ORBITS[key]


_ORBITS: dict = {}


def _fig5_points(m, sentence, grid, amplitude, n_max):
    """[(fk, q, err, decided, M-info)]: q > CERTAINTY err is a violation at that f/K (a pair: at its upper f/K)."""
    A0, A = amplitude
    if sentence == "fig5-monotone-in-gain":  # f fixed, K = f / (f/K): the same F(f/K) reached through K
        orbits = [_orbit(m, A0, A, SURVEY_HZ, SURVEY_HZ / fk, n_max) for fk in grid]
    elif sentence == "fig5-approaches-amplitude":  # only the largest f/K is read
        orbits = [None] * (len(grid) - 1) + [_orbit(m, A0, A, SURVEY_K * grid[-1], SURVEY_K, n_max)]
    else:  # K fixed, f = K (f/K)
        orbits = [_orbit(m, A0, A, SURVEY_K * fk, SURVEY_K, n_max) for fk in grid]
    pts = []
    if sentence == "fig5-below-amplitude":
        for fk, o in zip(grid, orbits):
            pts.append((fk, None if o is None else o.M - A, None if o is None else o.err, o))
    elif sentence == "fig5-approaches-amplitude":
        fk, o = grid[-1], orbits[-1]
        pts.append((fk, None if o is None else abs(o.M - A) - APPROACH_TOL * A, 0.0 if o is None else o.err, o))
    else:  # neighbouring decided points f1 < f2: M(f1) - M(f2) > 0 is a violation (located at f2)
        decided = [(fk, o) for fk, o in zip(grid, orbits) if o is not None]
        pts += [(fk, None, None, None) for fk, o in zip(grid, orbits) if o is None]
        for (fa, oa), (fb, ob) in zip(decided, decided[1:]):
            pts.append((fb, oa.M - ob.M, oa.err + ob.err, ob))
    return pts, orbits


def _fig3_eval(m: FamilyModel):
    from .fig3 import Fig3ExponentialConvergence

    R = 2.0
    r = Step(R, t0=T0_STEP)
    K1, K2 = FIG3_PAPER_GAINS
    p = ascending_passage(m.op, R, K1, 0.0, m.w0, T0_STEP)
    if p is None:
        raise Undecided("R = 2 is not attained by the ascending branch")
    mk = lambda K, t: Scenario.make(m.op, r, K=K, u0=0.0, w0=None if m.w0 is None else list(m.w0), t_end=t)
    pair = ProblemPair(mk(K1, fig3_horizon(p, K1)), mk(K2, fig3_horizon(p, K2, K1)))
    return Fig3ExponentialConvergence().evaluate(pair)


def _fig4_eval(m: FamilyModel, K: float):
    from .fig4 import Fig4ErrorConvergesToZero

    r = SaturatingBurst.paper_fig4()
    sc = Scenario.make(m.op, r, K=K, u0=0.0, w0=None if m.w0 is None else list(m.w0), t_end=FIG4_HORIZON)
    return Fig4ErrorConvergesToZero().evaluate(sc)


def verdict_words(N: int, k: int, region: str | None = None) -> str:
    """The family verdict of a sentence that fails on k of the N models tested (``region``: where, if given)."""
    if N == 0:
        return "undecided on every model"
    if k == 0:
        return "holds on every model tested"
    if k == N:
        return "fails on every model tested"
    return f"model-dependent: fails on {k} of {N} models" + (f" ({region})" if region else "")


def _region_text(viol_fk, by_kind) -> str:
    if not viol_fk:
        return "nowhere"
    kinds = ", ".join(f"{kd} {n}" for kd, n in by_kind.items() if n)
    return f"f/K in [{min(viol_fk):g}, {max(viol_fk):g}]; {kinds}"


def survey(sentence: str, models=None, *, grid=FK_GRID, amplitude=PAPER_AMPLITUDE,
           n_max: int = SURVEY_MAX_PERIODS) -> dict:
    """Decide one Figs. 3-5 sentence (a key of ``SENTENCES``) on every model of the family; deterministic.

    Fig. 5: the steady state (``dynamics.steady_state``, reference solver) at every f/K of ``grid``; a model
    violates when some point (a pair of neighbours for the monotonicity readings) exceeds its bound by more
    than Evaluation.CERTAINTY times the measurement's error.  Figs. 3/4: the claims' own ``evaluate`` on the
    paper's step and burst.  A model whose every point is undecided is not tested.  arXiv:2603.03891.
    """
    if not isinstance(sentence, str) or sentence not in SENTENCES:
        raise ParameterError("sentence", f"one of {list(SENTENCES)}", sentence)
    try:
        grid = tuple(float(g) for g in grid)
        A0, A = (float(v) for v in amplitude)
    except (TypeError, ValueError):
        raise ParameterTypeError("grid", "a sequence of f/K values and amplitude = (A0, A)", (grid, amplitude)) \
            from None
    if len(grid) < 2 or any(not (g > 0 and math.isfinite(g)) for g in grid) or list(grid) != sorted(set(grid)):
        raise ParameterError("grid", "at least two increasing f/K values > 0", grid)
    if not (A > 0 and A0 - A >= 0 and math.isfinite(A0 + A)):
        raise ParameterError("amplitude", "(A0, A) with A > 0 and A0 >= A (r >= 0)", amplitude)
    amplitude = (A0, A)
    if isinstance(n_max, bool) or not isinstance(n_max, int) or n_max < 1:
        raise ParameterTypeError("n_max", "an int >= 1", n_max)
    if models is not None:
        models = list(models)
        for i, m in enumerate(models):
            if not isinstance(m, FamilyModel):
                raise ParameterTypeError(f"models[{i}]", "a FamilyModel (claims.numerical_section.family)", m)
    default = models is None and tuple(grid) == FK_GRID and tuple(amplitude) == PAPER_AMPLITUDE \
        and n_max == SURVEY_MAX_PERIODS
    if default:  # the default family's survey is computed once per process (the audit, the PNG and the report)
        if sentence not in _DEFAULT_SURVEYS:
            _DEFAULT_SURVEYS[sentence] = _survey(sentence, model_family(), grid, amplitude, n_max)
        return copy.deepcopy(_DEFAULT_SURVEYS[sentence])
    return _survey(sentence, models, grid, amplitude, n_max)


_DEFAULT_SURVEYS: dict = {}


def _survey(sentence, models, grid, amplitude, n_max) -> dict:
    claim_id, text = SENTENCES[sentence]
    rows = []
    for m in models:
        row = {"model": m.name, "kind": m.kind, "reversal_slope": m.reversal_slope, "loop_width": m.loop_width,
               "violating_fk": [], "decided_points": 0, "undecided_points": 0, "worst": None}
        if sentence.startswith("fig5"):
            pts, orbits = _fig5_points(m, sentence, grid, amplitude, n_max)
            row["max_abs_e"] = [None if o is None else float(o.M) for o in orbits]
            worst = None
            for fk, q, err, _ in pts:
                if q is None:
                    row["undecided_points"] += 1
                    continue
                row["decided_points"] += 1
                if q > 0 and q > Evaluation.CERTAINTY * err:
                    row["violating_fk"].append(fk)
                if worst is None or q > worst["excess"]:
                    worst = {"fk": fk, "excess": float(q), "error": float(err)}
            row["worst"] = worst
        else:
            evs = []
            try:
                evs = [_fig3_eval(m)] if sentence.startswith("fig3") else [_fig4_eval(m, K) for K in FIG4_GAINS]
            except Undecided as exc:
                row["undecided_reason"] = exc.reason
            for ev in evs:
                if not ev.decided:
                    row["undecided_points"] += 1
                    continue
                row["decided_points"] += 1
                if ev.violated:
                    row["violated_case"] = True
                q = float(ev.violation)
                if row["worst"] is None or q > row["worst"]["excess"]:
                    row["worst"] = {"fk": None, "excess": q, "error": float(ev.error_estimate)}
            if not evs:
                row["undecided_points"] += 1
        row["tested"] = row["decided_points"] > 0
        row["violating"] = bool(row["violating_fk"]) or bool(row.pop("violated_case", False))
        rows.append(row)
    tested = [r for r in rows if r["tested"]]
    violating = [r for r in tested if r["violating"]]
    by_kind = {kd: sum(1 for r in violating if r["kind"] == kd) for kd in KINDS}
    viol_fk = sorted({fk for r in violating for fk in r["violating_fk"]})  # empty for Figs. 3/4 (no f/K)
    holding = [r for r in tested if not r["violating"]]
    c_viol = max((r["reversal_slope"] for r in violating), default=None)
    c_hold = min((r["reversal_slope"] for r in holding), default=None)
    if sentence.startswith("fig5"):
        region_text = _region_text(viol_fk, by_kind)
        if violating:
            region_text += f"; reversal slope c <= {c_viol:.3g}" + (
                f" (holds from c >= {c_hold:.3g})" if c_hold is not None and c_hold > c_viol else "")
    else:
        kinds = ", ".join(f"{kd} {n}" for kd, n in by_kind.items() if n)
        region_text = kinds or "nowhere"
    region = {
        "fk_min": min(viol_fk) if viol_fk else None,
        "fk_max": max(viol_fk) if viol_fk else None,
        "by_kind": by_kind,
        "tested_by_kind": {kd: sum(1 for r in tested if r["kind"] == kd) for kd in KINDS},
        "parameter": "reversal_slope",
        "parameter_violating_max": c_viol,
        "parameter_holding_min": c_hold,
        "points": [{"model": r["model"], "kind": r["kind"], "reversal_slope": r["reversal_slope"],
                    "loop_width": r["loop_width"], "fk": fk} for r in violating for fk in r["violating_fk"]],
        "text": region_text,
    }
    return {
        "sentence": sentence, "claim": claim_id, "text": text,
        "grid_fk": list(grid) if sentence.startswith("fig5") else None,
        "amplitude": list(amplitude) if sentence.startswith("fig5") else None,
        "models_tested": len(tested), "models_violating": len(violating),
        "models_undecided": len(rows) - len(tested),
        "region": region,
        "verdict": verdict_words(len(tested), len(violating), region_text),
        "models": rows,
    }


def family_description() -> dict:
    """The family's definition as the audit records it (kinds, counts, seed, ranges, grid)."""
    return {"kinds": list(KINDS), "counts": dict(DEFAULT_COUNTS, illustrative=1), "seed": DEFAULT_SEED,
            "ranges": {"three-play": {k: list(v) for k, v in THREE_PLAY_RANGES.items()},
                       "single-play": {k: list(v) for k, v in SINGLE_PLAY_RANGES.items()},
                       "prandtl-ishlinskii": dict({k: list(v) for k, v in PI_RANGES.items()}, plays=PI_PLAYS)},
            "grid_fk": list(FK_GRID), "amplitude": list(PAPER_AMPLITUDE), "max_periods": SURVEY_MAX_PERIODS,
            "paper_model": "unpublished (arXiv:2603.03891 does not give the identified parameters)"}


def audit_fields(result: dict) -> dict:
    """The compact record of one ``survey`` result for audit.json (the per-model rows left out)."""
    reg = result["region"]
    return {
        "sentence": result["sentence"], "text": result["text"], "verdict": result["verdict"],
        "models_tested": result["models_tested"], "models_violating": result["models_violating"],
        "models_undecided": result["models_undecided"],
        "region": {k: reg[k] for k in ("text", "fk_min", "fk_max", "parameter", "parameter_violating_max",
                                       "parameter_holding_min", "by_kind", "tested_by_kind")},
        "violating_models": [r["model"] for r in result["models"] if r["tested"] and r["violating"]],
    }


def markdown_line(result: dict) -> str:
    """One audit.md line: '- <sentence> over the model family (N models): <verdict>'."""
    return (f"- {result['text']} -- over the MSMA-like model family ({result['models_tested']} models tested, "
            f"{result['models_undecided']} undecided): **{result['verdict']}**")


#: claim id -> the sentences its family survey decides (reading (d) of Fig. 5 rides with the amplitude claim)
CLAIM_SENTENCES = {
    "fig3-exponential-convergence": ("fig3-exponential-convergence",),
    "fig4-error-converges-to-zero": ("fig4-error-converges-to-zero",),
    "fig5-monotone-in-frequency": ("fig5-monotone-in-frequency",),
    "fig5-monotone-in-gain": ("fig5-monotone-in-gain",),
    "fig5-below-amplitude": ("fig5-below-amplitude", "fig5-approaches-amplitude"),
}


def claim_family_survey(claim_id: str, models=None) -> dict:
    """What a numerical-section claim's ``family_survey()`` returns: its main sentence's ``audit_fields`` at top
    level, and ``readings``: the audit fields of every sentence it decides (its own first)."""
    if claim_id not in CLAIM_SENTENCES:
        raise ParameterError("claim_id", f"one of {list(CLAIM_SENTENCES)}", claim_id)
    fields = [audit_fields(survey(s, models)) for s in CLAIM_SENTENCES[claim_id]]  # None: the cached default
    out = dict(fields[0])
    out["readings"] = fields
    return out
