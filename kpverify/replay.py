"""Re-solving stored cases: ``kpverify replay`` (counterexamples) and ``kpverify simulate`` (scenarios).

The module also builds the plain arrays the audit's plots and recordings show of
a case (``case_view``): the trajectories (both of them for a two-solution
claim), the boundary curves in the (u, w) plane and the claim's violated
quantity against its bound.

The violated quantity comes from an optional hook of the claim:
``claim.violation_series(case, method) -> (t, quantity, bound)`` (``bound`` an
array the length of ``t`` or a scalar).  A claim without the hook is shown as a
flat pair: its measured ``lhs`` against its ``rhs`` over the horizon, with a
marker at ``Evaluation.t_violation``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import KpverifyError, ParameterError, ParameterTypeError, renamed
from .io import load_json
from .jsonvalues import decode_float_or_nan, dumps
from .recordings import CurveArrays, TraceArrays, ViolationArrays, write_recording
from .validation import finite_float

#: Grid points added to the solver's own points when sampling a trajectory.
GRID_POINTS = 4001
#: Methods of ``kpverify simulate``.
SIMULATE_METHODS = ("reference", "euler")
COUNTEREXAMPLE_SCHEMA = "kpverify.counterexample"
COUNTEREXAMPLE_SCHEMA_VERSION = 1


# --------------------------------------------------------------------------- what plots and recordings show


@dataclass
class CaseView:
    """The arrays a plot or a recording shows of one case."""

    kind: str  # "scenario" | "operator"
    traces: list
    curves: list
    violation: ViolationArrays | None = None
    error_estimate: float = 0.0
    solutions: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    period: float | None = None  # the input's period, if it is periodic (plots then show the last periods)


def boundary_curves(op):
    """(gamma_l, gamma_r, names) of an operator, or None when it has no boundary curves in the (u, w) plane."""
    if getattr(op, "is_generalized_play", False) and hasattr(op, "left") and hasattr(op, "right"):
        return op.left, op.right, ("gamma_l", "gamma_r")
    fn = getattr(op, "boundary_curves", None)
    if callable(fn):
        try:
            left, right = fn()
        except Exception:  # noqa: BLE001 - a display aid only
            return None
        return left, right, ("Gamma_l", "Gamma_r")
    return None


def _eval_curve(curve, x: np.ndarray):
    try:
        y = np.asarray(curve(x), dtype=float).reshape(x.shape)
    except Exception:  # noqa: BLE001 - e.g. a curve that only takes scalars
        y = np.array([float(curve(float(v))) for v in x])
    return y if np.all(np.isfinite(y)) else None


def _solve(case, which: int, method: str, dt: float | None = None):
    if method == "reference":
        return case.solve(which, method="reference")
    if method in ("euler", "independent"):
        op, r = case.build()
        init = case.initial if which == 0 else case.second
        if dt is not None:
            return _euler_at(op, r, case.K, init, case.t_end, dt)
        from .solvers import solve  # the certification's independent method: Euler with step halving

        return solve(op, r, K=case.K, u0=init.u0, w0=init.w0, t_end=case.t_end, method="euler-halving")
    raise ParameterError("method", f"one of {SIMULATE_METHODS}", method)


def _euler_at(op, r, K, init, t_end, dt):
    """Forward Euler with the step ``dt`` (``simulate(dt=...)``); error estimate 2 max|u_dt - u_dt/2| (and w)."""
    from .solvers import solve
    from .solvers.euler import step_limit

    limit, why = step_limit(op)
    if 2 * t_end / dt > limit:  # said before the first run: the run at dt/2 would be refused after it
        raise ParameterError("dt", f"a step with 2*t_end/dt <= {limit:.3g}{why} (simulate also runs dt/2 for its "
                             f"error estimate; t_end = {t_end:g}, so dt >= {2 * t_end / limit:.6g})", dt)
    sol = solve(op, r, K=K, u0=init.u0, w0=init.w0, t_end=t_end, method="euler", dt=dt)
    half = solve(op, r, K=K, u0=init.u0, w0=init.w0, t_end=t_end, method="euler", dt=dt / 2)
    grid = np.linspace(0.0, t_end, 2001)
    (u1, w1), (u2, w2) = sol.at(grid), half.at(grid)
    err = 2.0 * max(float(np.max(np.abs(u1 - u2))), float(np.max(np.abs(w1 - w2))))
    return dataclasses.replace(sol, error_estimate=err)  # a Solution is frozen


def _phase_curves(bc, traces) -> list:
    if bc is None:
        return []
    left, right, names = bc
    lo = min(float(np.min(tr.u)) for tr in traces)
    hi = max(float(np.max(tr.u)) for tr in traces)
    pad = 0.15 * (hi - lo) if hi > lo else 1.0
    x = np.linspace(lo - pad, hi + pad, 801)
    out = []
    for name, curve in zip(names, (left, right)):
        y = _eval_curve(curve, x)
        if y is not None:
            out.append(CurveArrays(name, x, y))
    return out


def case_view(case, claim=None, evaluation=None, *, method: str = "reference", grid: int = GRID_POINTS,
              dt: float | None = None) -> CaseView:
    """Solve (or, for an operator-level case, evaluate) ``case`` and collect the arrays to show.

    With ``claim`` and its ``evaluation`` of the case the view also holds the
    violated quantity against its bound (the claim's ``violation_series`` hook,
    else the flat pair lhs / rhs).
    """
    from .cases import OperatorCase, ProblemPair

    if isinstance(case, OperatorCase):
        view = _operator_view(case)
    elif isinstance(case, ProblemPair):
        view = _scenario_view(case.first, method, grid, dt)
        view.notes.append("a pair of problems: the arrays show the first (the case file holds its partner)")
    else:
        view = _scenario_view(case, method, grid, dt)
    if claim is not None and evaluation is not None:
        view.violation, note = violation_view(claim, case, evaluation, view.traces, method)
        if note:
            view.notes.append(note)
    return view


def _scenario_view(case, method: str, grid: int, dt: float | None = None) -> CaseView:
    op, r = case.build()
    bc = boundary_curves(op)
    traces, sols = [], []
    inits = [0] + ([1] if case.second is not None else [])
    for which in inits:
        sol = _solve(case, which, method, dt)
        t = np.union1d(np.asarray(sol.t, float), np.linspace(float(sol.t[0]), sol.t_end, grid))
        u, w = sol.at(t)
        u, w = np.asarray(u, float), np.asarray(w, float)
        rt = np.asarray(r(t), dtype=float).reshape(t.shape)
        gl = gr = None
        if bc is not None:
            gl, gr = _eval_curve(bc[0], u), _eval_curve(bc[1], u)
        label = "u1" if len(inits) == 2 and which == 0 else ("u2" if which == 1 else "u")
        traces.append(TraceArrays(label, t, rt, u, w, gamma_l=gl, gamma_r=gr))
        sols.append(sol)
    err = max(float(s.error_estimate) for s in sols)
    period = getattr(r, "period", None)
    period = float(period) if isinstance(period, (int, float)) and np.isfinite(period) and period > 0 else None
    return CaseView("scenario", traces, _phase_curves(bc, traces), error_estimate=err, solutions=sols, period=period)


def _operator_view(case) -> CaseView:
    op = case.build()
    bc = boundary_curves(op)
    t = np.asarray(case.t, float)
    traces = []
    for label, u, w0 in (("u1", case.u1, case.w01), ("u2", case.u2, case.w02)):
        u = np.asarray(u, float)
        w = np.asarray(op.apply(u, w0), float)
        gl = gr = None
        if bc is not None:
            gl, gr = _eval_curve(bc[0], u), _eval_curve(bc[1], u)
        # an operator-level case has no input r: the recording's r is the operator input u itself
        traces.append(TraceArrays(label, t, u.copy(), u, w, gamma_l=gl, gamma_r=gr))
    notes = ["operator-level case: no ODE is solved; the series r is the operator input u (so e = u - w)"]
    return CaseView("operator", traces, _phase_curves(bc, traces), notes=notes)


def violation_view(claim, case, ev, traces, method: str = "reference"):
    """(ViolationArrays or None, note) for the claim's violated quantity on ``case``."""
    name = claim.quantity or "quantity"
    t0 = min(float(tr.t[0]) for tr in traces)
    t1 = max(float(tr.t[-1]) for tr in traces)
    tv = ev.t_violation
    note = ""
    hook = getattr(claim, "violation_series", None)
    if callable(hook):
        try:
            t, q, b = hook(case, method)
            t = np.asarray(t, float)
            q = np.asarray(q, float)
            b = float(b) if np.ndim(b) == 0 else np.asarray(b, float)
            tvh = tv if (tv is not None and t.size and t[0] <= tv <= t[-1]) else None
            return ViolationArrays(name, t, q, b, tvh), ""
        except Exception as exc:  # noqa: BLE001 - fall back to the flat pair, and say so
            note = f"violation_series hook failed ({type(exc).__name__}: {exc}); showing lhs against rhs"
    lhs, rhs = float(ev.lhs), float(ev.rhs)
    if not (math.isfinite(lhs) and math.isfinite(rhs)):
        return None, note or "lhs or rhs is not finite: no violation series"
    tvh = float(tv) if (tv is not None and math.isfinite(tv) and t0 <= tv <= t1) else None
    t = np.array([t0, t1])
    return ViolationArrays(name, t, np.array([lhs, lhs]), rhs, tvh), note


def write_view_recording(path, view: CaseView, markdown: str) -> Path:
    return write_recording(path, traces=view.traces, curves=view.curves, markdown=markdown, violation=view.violation)


# --------------------------------------------------------------------------- replay


def _given(record: dict, key: str):
    """What the file gave for ``key``, in words when the field is missing or null."""
    if key not in record:
        return "nothing (the field is missing)"
    return "null" if record[key] is None else repr(record[key])


def load_counterexample(path, claims_file=None):
    """(record, claim, case) of a counterexample file; errors name the file and field.

    ``claims_file``: the user's claims file (``claims.user_file``) defining the file's claim."""
    record = load_json(path, "counterexample")
    if not isinstance(record, dict):
        raise ParameterTypeError("counterexample", "a JSON object", type(record).__name__)
    if record.get("schema") != COUNTEREXAMPLE_SCHEMA:
        raise ParameterError("counterexample.schema", repr(COUNTEREXAMPLE_SCHEMA), _given(record, "schema"))
    if record.get("schema_version") != COUNTEREXAMPLE_SCHEMA_VERSION:
        raise ParameterError("counterexample.schema_version", str(COUNTEREXAMPLE_SCHEMA_VERSION),
                             _given(record, "schema_version"))
    for key in ("claim", "variant", "case"):
        if key not in record:
            raise ParameterError(f"counterexample.{key}", "a value (missing field)")
    from .cases import case_from_dict
    from .claims import CLAIMS, get_claims
    from .claims.user_file import load_claims_file

    known = {c.key: c for c in get_claims(extra=load_claims_file(claims_file))} if claims_file else CLAIMS
    key = f"{record['claim']}.{record['variant']}"
    if key not in known:
        where = f"a claim of {claims_file}" if claims_file else "a built-in claim"
        raise ParameterError("counterexample.claim", f"{where} ({len(known)} known)", key)
    try:
        case = case_from_dict(record["case"])
    except KpverifyError:
        raise
    except (KeyError, TypeError, ValueError) as exc:
        raise ParameterError("counterexample.case", "a case as the audit writes it", f"{type(exc).__name__}: {exc}") \
            from None
    return record, known[key], case


@dataclass
class ReplayOutcome:
    record: dict
    claim: object
    case: object
    evaluation: object  # reference Evaluation
    certificate: object

    @property
    def reproduces(self) -> bool:
        return bool(self.certificate.certified)

    def lines(self) -> list[str]:
        ev, cert = self.evaluation, self.certificate
        stored = self.record.get("evaluation", {})
        out = [
            f"claim: {self.claim.key}",
            f"quantity: {self.claim.quantity or '?'}  bound: {self.claim.bound or '?'}",
            f"reference: lhs {ev.lhs:.10g} against bound {ev.rhs:.10g}  violation lhs - bound {ev.violation:.6g}  "
            f"solver error estimate {ev.error_estimate:.3g}",
            f"stored:    lhs {_stored(stored, 'lhs'):.10g} against bound {_stored(stored, 'rhs'):.10g}  "
            f"violation lhs - bound {_stored(stored, 'violation'):.6g}",
            f"certainty ratio (violation / combined error estimate of both methods): {cert.ratio:.3g}",
            f"certificate: {cert.detail}",
            "reproduces: yes (violation >= 100x the combined error estimate with both methods)"
            if self.reproduces else "reproduces: NO",
        ]
        if ev.t_violation is not None:
            out.insert(3, f"t_violation: {ev.t_violation:.10g}")
        return out


def _stored(evaluation: dict, key: str) -> float:
    return decode_float_or_nan(evaluation.get(key), f"counterexample.evaluation.{key}")


def replay(path, claims_file=None) -> ReplayOutcome:
    """Re-solve a counterexample with both methods (``certification.certify``); ``claims_file`` as in
    ``load_counterexample``."""
    from .certification import certify
    from .claims.base import measure

    from .cases import check_record

    record, claim, case = load_counterexample(path, claims_file)
    check_record(record, claim, case)  # before any solve: a case the claim cannot take, a malformed evaluation
    ev = measure(claim, case, "reference")
    cert = certify(claim, case)
    return ReplayOutcome(record, claim, case, ev, cert)


def check_rrd_path(path) -> Path:
    p = Path(path)
    if p.suffix != ".rrd":
        raise ParameterError("rrd", "a file name ending in '.rrd'", str(p))
    _check_writable(p, "rrd")
    return p


def check_png_path(path) -> Path:
    p = Path(path)
    if p.suffix.lower() != ".png":
        raise ParameterError("png", "a file name ending in '.png'", str(p))
    _check_writable(p, "png")
    return p


def _check_writable(p: Path, what: str) -> None:
    """Fail before any work when ``p`` cannot be written: a folder, or a parent that is a file or takes no files.

    The nearest existing ancestor is test-written (a temporary file, removed at once);
    folders that do not exist yet are created only when the output is written.
    """
    import os
    import tempfile

    if p.is_dir():
        raise ParameterError(what, "a file path, not a folder", str(p))
    anc = p.parent
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if not anc.is_dir():
        raise ParameterError(what, "a path in a writable folder", f"{p} ({anc} is not a folder)")
    try:
        fd, tmp = tempfile.mkstemp(prefix=".kpverify-write-test.", dir=anc)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise ParameterError(what, "a path in a writable folder", f"{p} ({exc.strerror or exc})") from None


def _ensure_parent(p: Path, what: str) -> None:
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError(what, "a path in a writable folder", f"{p} ({exc.strerror})") from None


def _naming(what: str, fn, *args, **kw):
    """``fn(*args, **kw)`` with a writer's error about its path (``out``, ``path``) renamed to ``what``."""
    try:
        return fn(*args, **kw)
    except ParameterError as exc:
        if exc.parameter in ("out", "path"):
            raise renamed(exc, what) from None
        raise


def write_replay_recording(outcome: ReplayOutcome, path, source) -> Path:
    from .report import counterexample_markdown

    p = check_rrd_path(path)
    _ensure_parent(p, "rrd")
    view = case_view(outcome.case, outcome.claim, outcome.evaluation)
    md = counterexample_markdown(outcome.record, replay_command=f"kpverify replay {source}",
                                 error_estimate=view.error_estimate, notes=view.notes)
    return _naming("rrd", write_view_recording, p, view, md)


# --------------------------------------------------------------------------- simulate


def load_scenario(path):
    """A Scenario from a scenario file (or the case of a counterexample file)."""
    from .scenario import Scenario

    data = load_json(path, "scenario")
    if isinstance(data, dict) and data.get("schema") == COUNTEREXAMPLE_SCHEMA:
        data = data.get("case")
        if isinstance(data, dict) and data.get("type") == "pair":  # a pair of problems: its first
            data = data.get("first")
        if not isinstance(data, dict) or data.get("type", "scenario") != "scenario":
            raise ParameterError("scenario", "a scenario (this counterexample's case is operator-level)", str(path))
    if not isinstance(data, dict):
        raise ParameterTypeError("scenario", "a JSON object", type(data).__name__)
    data = {k: v for k, v in data.items() if k != "type"}
    try:
        return Scenario.from_dict(data)
    except KpverifyError:
        raise
    except (KeyError, TypeError, ValueError) as exc:
        raise ParameterError("scenario", "a scenario as Scenario.to_dict writes it", f"{type(exc).__name__}: {exc}") \
            from None


@dataclass
class SimulationOutcome:
    scenario: object
    method: str
    view: CaseView
    dt: float | None = None

    def summary(self) -> list[dict]:
        out = []
        for tr, sol in zip(self.view.traces, self.view.solutions):
            e = tr.r - tr.w
            out.append({
                "label": tr.label,
                "t_end": float(tr.t[-1]),
                "u": float(tr.u[-1]),
                "w": float(tr.w[-1]),
                "e": float(e[-1]),
                "max_abs_e": float(np.max(np.abs(e))),
                "events": len(getattr(sol, "events", []) or []),
                "error_estimate": float(sol.error_estimate),
            })
        return out

    def lines(self) -> list[str]:
        sc = self.scenario
        out = [f"scenario: operator {sc.operator.get('kind')}, signal {sc.signal.get('kind')}, K {sc.K:g}, "
               f"t_end {sc.t_end:g}, method {self.method}" + (f", dt {self.dt:g}" if self.dt is not None else "")]
        for s in self.summary():
            out.append(
                f"{s['label']}: final u {s['u']:.10g}  w {s['w']:.10g}  e {s['e']:.10g}  max|e| {s['max_abs_e']:.10g}  "
                f"events {s['events']}  error estimate {s['error_estimate']:.3g}"
            )
        return out


def simulate(path, method: str = "reference", dt: float | None = None) -> SimulationOutcome:
    """Solve a scenario file; ``dt`` (Euler only) fixes the Euler step (checked: K*L*dt < 2)."""
    if method not in SIMULATE_METHODS:
        raise ParameterError("method", f"one of {SIMULATE_METHODS}", method)
    if dt is not None:
        if method != "euler":
            raise ParameterError("dt", "method 'euler' with it (the reference solver picks its own steps)", dt)
        dt = finite_float("dt", dt, positive=True)
    sc = load_scenario(path)
    return SimulationOutcome(sc, method, case_view(sc, method=method, dt=dt), dt)


def simulation_markdown(outcome: SimulationOutcome, source: str) -> str:
    lines = [f"# kpverify simulate `{source}`", "", f"method: **{outcome.method}**", ""]
    lines += ["| trace | final u | final w | final e | max abs e | events | error estimate |", "|---|---|---|---|---|---|---|"]
    for s in outcome.summary():
        lines.append(f"| {s['label']} | {s['u']:.6g} | {s['w']:.6g} | {s['e']:.6g} | {s['max_abs_e']:.6g} | "
                     f"{s['events']} | {s['error_estimate']:.3g} |")
    lines += ["", "## Scenario", "", "```json", dumps(outcome.scenario.to_dict(), indent=2), "```", ""]
    return "\n".join(lines)


def write_simulation_outputs(outcome: SimulationOutcome, source: str, rrd=None, png=None) -> list[Path]:
    from .plots import plot_view

    written = []
    if rrd is not None:
        p = check_rrd_path(rrd)
        _ensure_parent(p, "rrd")
        written.append(_naming("rrd", write_view_recording, p, outcome.view, simulation_markdown(outcome, source)))
    if png is not None:
        p = check_png_path(png)
        _ensure_parent(p, "png")
        title = f"simulate {Path(source).name} ({outcome.method})"
        written.append(_naming("png", plot_view, p, outcome.view, title=title))
    return written
