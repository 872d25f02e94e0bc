"""The proof checker (kpverify.proofs, issue #15; arXiv:2603.03891): committed files, tampering, containment."""

from __future__ import annotations

import copy
import json
import math
import random
from pathlib import Path

import pytest
from flint import arb

from kpverify.cli import main
from kpverify.proofs import prove_counterexample

ROOT = Path(__file__).resolve().parents[1]
CX = ROOT / "reports" / "counterexamples"

#: status and a piece of the reason of every committed counterexample, as the checker ends today
EXPECTED = {
    "boundedness.as-stated": ("proved", ""),
    "constant-input-limit.as-stated": ("proved", ""),
    "constant-input-limit.numerical-section": ("proved", ""),
    "constant-input-stability.as-stated": ("proved", ""),
    "convergent-input-limit.as-stated": ("proved", ""),
    "convergent-input-limit.numerical-section": ("proved", ""),
    "convergent-input-proof-interval.as-stated": ("proved", ""),
    "fig5-below-amplitude.numerical-section": ("proved", ""),
    "fig5-monotone-in-frequency.numerical-section": ("proved", ""),
    "fig5-monotone-in-gain.numerical-section": ("proved", ""),
    "monotonicity-step.as-stated": ("proved", ""),
    "periodic-all-solutions.as-stated": ("proved", ""),
    "periodic-all-solutions.repaired": ("proved", ""),
    "periodic-all-solutions.numerical-section": ("proved", ""),
    "periodic-contraction.as-stated": ("proved", ""),
    "periodic-contraction.numerical-section": ("proved", ""),
    "periodic-existence.as-stated": ("proved", ""),
    "periodic-lyapunov-stability.as-stated": ("proved", ""),
    "periodic-stability.as-stated": ("proved", ""),
    "periodic-uniqueness.as-stated": ("proved", ""),
    "periodic-uniqueness.repaired": ("proved", ""),
    "poincare-nonexpansive.as-stated": ("proved", ""),
    # the readings' variants (docs/readings.md): non-degenerate, every reading at once
    **{f"{cid}.strongest": ("proved", "") for cid in (
        "boundedness", "constant-input-limit", "constant-input-stability", "convergent-input-limit",
        "convergent-input-proof-interval", "periodic-existence",
        "periodic-all-solutions", "periodic-uniqueness", "periodic-stability", "periodic-lyapunov-stability",
        "periodic-contraction", "monotonicity-step", "poincare-nonexpansive")},
    "constant-input-limit.reading-interval": ("proved", ""),
}


#: claims whose quantity is the largest increase of |u1 - u2| over times s <= t
LARGEST_INCREASE = ("periodic-contraction", "periodic-stability")


def dense_largest_increase(data) -> float:
    """max over s <= t of |u1 - u2|(t) - |u1 - u2|(s) from the reference solver on 20001 points and its events."""
    import numpy as np

    from kpverify import solve
    from kpverify.cases import case_from_dict

    case = case_from_dict(data["case"])
    op, r = case.build()
    sols = [solve(op, r, K=case.K, u0=s.u0, w0=s.w0, t_end=case.t_end) for s in (case.initial, case.second)]
    t = np.unique(np.concatenate([np.linspace(0.0, case.t_end, 20001), *(sol.t for sol in sols)]))
    d = np.abs(sols[0].at(t)[0] - sols[1].at(t)[0])
    return float(np.max(d - np.minimum.accumulate(d))) + max(sol.error_estimate for sol in sols)


def load(name):
    return json.loads((CX / f"{name}.json").read_text())


def test_every_committed_file_is_listed():
    assert sorted(p.stem for p in CX.glob("*.json")) == sorted(EXPECTED)


def _check(name):
    data = load(name)
    res = prove_counterexample(data)
    status, reason = EXPECTED[name]
    assert res.status == status, (name, res.reason)
    assert reason in res.reason
    d = res.to_dict()
    assert set(d) == {"status", "violation_enclosure", "precision_bits", "seconds", "reason"}
    if status == "proved":
        assert res.reason == ""
        lo, hi = res.violation_enclosure
        assert lo > 0
        stored = data["evaluation"]["violation"]
        stored = math.inf if stored == "inf" else float(stored)
        if math.isinf(stored):
            assert lo == math.inf
        elif data["claim"] in LARGEST_INCREASE:
            # the largest increase of |u1 - u2| is a sup over time pairs: the checker encloses its own witness
            # pair (a lower bound), the claim sampled others, so both are held to a dense float evaluation
            dense = dense_largest_increase(data)
            assert lo <= dense * (1 + 1e-6) + 1e-9 and stored <= dense * (1 + 1e-6) + 1e-9
        else:  # the stored float violation lies in (or just above, for a sup) the enclosure
            assert stored <= hi * (1 + 1e-6) + 1e-9
            assert lo <= stored * (1 + 1e-6) + 1e-9


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_committed_counterexample(name):
    _check(name)


# --------------------------------------------------------------------------- tampered files


SAME = "the first initial state"  # a tamper value: the second state made equal to the first (violation 0)
SAME_U0 = "the first initial u0"  # a tamper value: the second state's u0 made the first's


def tampered(name, path, value):
    d = copy.deepcopy(load(name))
    if value is SAME:
        d["case"]["second"] = copy.deepcopy(d["case"]["initial"])
        return d
    if value is SAME_U0:
        value = d["case"]["initial"]["u0"]
    node = d["case"]
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return d


@pytest.mark.parametrize("name, path, value", [
    ("monotonicity-step.as-stated", ["second"], SAME),  # the two states coincide: violation 0
    ("poincare-nonexpansive.as-stated", ["second", "w0"], 0.0),
    ("periodic-uniqueness.as-stated", ["second", "u0"], SAME_U0),  # u0 of both the same
    ("constant-input-limit.numerical-section", ["initial", "u0"], 4.0),  # rests at u2 = 4: distance 0
    ("boundedness.as-stated", ["operator", "left", "y"], [1.0, 1.0]),  # w may reach r: no drift left
    ("periodic-contraction.as-stated", ["second"], SAME),
    ("periodic-lyapunov-stability.as-stated", ["K"], 0.1),  # small K: the deviation stays below the bound
    # x = x_p: the exact periodic u_p next to the file's x_p drifts from x by rounding (2e-16): never proved
    ("periodic-stability.as-stated", ["second"], SAME),
    ("periodic-lyapunov-stability.as-stated", ["second"], SAME),
])
def test_tampered_file_is_not_proved(name, path, value):
    res = prove_counterexample(tampered(name, path, value))
    assert res.status == "not-proved", res.steps
    assert "violation enclosure" in res.reason or "no proven drift" in res.reason


def _nonexpansive(delta):
    d = copy.deepcopy(load("poincare-nonexpansive.as-stated"))
    d["case"]["second"]["w0"] = delta
    return d


def test_tiny_true_violation_is_proved_and_exact_zero_is_not():
    res = prove_counterexample(_nonexpansive(1e-10))  # |u1(T) - u2(T)| = K T 1e-10 ~ 6e-9, scale ~1
    assert res.status == "proved"
    lo, hi = res.violation_enclosure
    exact = 10 * 2 * math.pi * 1e-10
    assert lo <= exact <= hi and (hi - lo) < 1e-20
    zero = prove_counterexample(_nonexpansive(0.0))
    assert zero.status == "not-proved" and zero.violation_enclosure == (0.0, 0.0)


# --------------------------------------------------------------------------- the float solver inside

def _random_case(rng):
    s = rng.uniform(0.2, 3.0)
    a = rng.uniform(0.05, 1.0)
    ext = rng.choice(["linear", "constant"])
    xs = [-3.0, -1.0, 1.0, 3.0]
    left = {"kind": "piecewise_linear", "x": xs, "y": [s * (x + a) for x in xs], "extrapolation": ext}
    ys = [s * (x - a) for x in xs]
    right = {"kind": "piecewise_linear", "x": xs, "y": ys, "extrapolation": ext}
    if rng.random() < 0.5:
        sig = {"kind": "sine", "offset": rng.uniform(-0.3, 0.3), "amplitude": rng.uniform(0.5, 2.0),
               "omega": rng.uniform(1.0, 8.0), "phase": rng.uniform(0, 3)}
    else:
        A = rng.uniform(0.5, 2.0)
        sig = {"kind": "piecewise_linear", "t": [0.0, 0.5, 1.0], "values": [-A, A, -A], "period": 1.0}
    return {"schema": "kpverify.scenario", "schema_version": 1, "operator":
            {"kind": "generalized_play", "left": left, "right": right}, "signal": sig,
            "K": rng.uniform(0.5, 20.0), "initial": {"u0": rng.uniform(-1, 1), "w0": None}, "t_end": 3.0,
            "second": None}


def test_reference_solution_inside_the_enclosure_at_every_event():
    from kpverify.proofs.obligations import Setting
    from kpverify.scenario import Scenario

    from kpverify.proofs.balls import NotProved

    rng = random.Random(20261213)
    checked = worst = gave_up = 0
    for _ in range(12):
        sc = Scenario.from_dict(_random_case(rng))
        st = Setting(sc)
        try:  # an event the checker cannot isolate is an honest "not proved", not a containment failure
            fl = st.flow(arb(sc.initial.u0), st.spec(sc.initial.w0), sc.t_end)
        except NotProved:
            gave_up += 1
            continue
        sol = sc.solve(0)
        for kind, t in fl.events:
            tm = float(t.mid())
            enc = fl.at(t)["u"]
            u_float = float(sol.at(tm)[0].ravel()[0])
            outside = max(0.0, abs(u_float - float(enc.mid())) - float(enc.rad()))
            worst = max(worst, outside / max(sol.error_estimate, 1e-300))
            assert outside <= sol.error_estimate, (kind, tm, u_float, enc, sol.error_estimate)
            checked += 1
    assert checked > 20 and gave_up <= 8  # measured: 63 events checked, 6 of 12 runs not isolated


# --------------------------------------------------------------------------- containment property


def _scenario(left, right, sig, K, u0, w0, t_end):
    from kpverify.scenario import Scenario

    return Scenario.from_dict({"schema": "kpverify.scenario", "schema_version": 1, "operator":
                               {"kind": "generalized_play", "left": left, "right": right}, "signal": sig, "K": K,
                               "initial": {"u0": u0, "w0": w0}, "t_end": t_end, "second": None})


@pytest.mark.parametrize("seed", range(3))
def test_containment_single_linear_branch(seed):
    """u on gamma_r(u) = s (u - a) with r = R above it: u = u_eq + (u0 - u_eq) e^{-K s t}, u_eq = R/s + a."""
    from kpverify.proofs.obligations import Setting

    rng = random.Random(seed)
    s, a, K, R, u0 = rng.uniform(0.5, 2), rng.uniform(0.1, 1), rng.uniform(1, 5), rng.uniform(0.5, 2), 0.0
    lin = lambda c: {"kind": "piecewise_linear", "x": [0.0, 1.0], "y": [s * c, s * (1 + c)], "extrapolation": "linear"}
    sc = _scenario(lin(a), lin(-a), {"kind": "constant", "value": R}, K, u0, None, 2.0)
    st = Setting(sc)
    fl = st.flow(arb(u0), st.spec(None), 2.0)
    ueq = arb(R) / s + a
    for _ in range(1000):
        t = arb(rng.uniform(0, 2.0))
        exact = ueq + (arb(u0) - ueq) * (-arb(K) * arb(s) * t).exp()
        assert fl.at(t)["u"].overlaps(exact)


@pytest.mark.parametrize("seed", range(3))
def test_containment_frozen_memory(seed):
    """w frozen inside a wide band: u = u0 + K (int_0^t r - w0 t) for a sine r."""
    from kpverify.proofs.obligations import Setting

    rng = random.Random(100 + seed)
    off, A, om, ph = rng.uniform(-0.2, 0.2), rng.uniform(0.2, 1), rng.uniform(1, 10), rng.uniform(0, 6)
    K, w0 = rng.uniform(0.5, 3), rng.uniform(-0.1, 0.1)
    band = lambda c: {"kind": "piecewise_linear", "x": [0.0, 1.0], "y": [c, c + 0.1], "extrapolation": "linear"}
    sc = _scenario(band(50.0), band(-50.0), {"kind": "sine", "offset": off, "amplitude": A, "omega": om,
                                            "phase": ph}, K, 0.0, w0, 3.0)
    st = Setting(sc)
    fl = st.flow(arb(0.0), st.spec(w0), 3.0)
    assert fl.activations == 0
    for _ in range(1000):
        t = arb(rng.uniform(0, 3.0))
        integral = arb(off) * t + arb(A) * ((arb(ph)).cos() - (arb(om) * t + ph).cos()) / om
        exact = arb(K) * (integral - arb(w0) * t)
        assert fl.at(t)["u"].overlaps(exact)


# --------------------------------------------------------------------------- the command


def test_prove_command_exit_codes(capsys, tmp_path):
    assert main(["prove", str(CX / "monotonicity-step.as-stated.json")]) == 0
    out = capsys.readouterr().out
    lo, hi = (float(x) for x in out.split("violation enclosure: [")[1].split("]")[0].split(","))
    violation = load("monotonicity-step.as-stated")["evaluation"]["violation"]
    # the enclosure is tight and agrees with the float evaluation to its rounding
    assert 0 < hi - lo <= 1e-12 * abs(violation) and abs(0.5 * (lo + hi) - violation) <= 1e-12 * abs(violation)
    assert "proved" in out
    d = load("periodic-all-solutions.repaired")  # tanh curves: inside the claim's hypotheses, no exact branches
    d["case"]["operator"] = {"kind": "generalized_play",
                             "left": {"kind": "tanh", "lower": -3.0, "upper": 3.0, "center": -1.0, "width": 1.0},
                             "right": {"kind": "tanh", "lower": -3.0, "upper": 3.0, "center": 1.0, "width": 1.0}}
    (tmp_path / "cx.json").write_text(json.dumps(d))
    assert main(["prove", str(tmp_path / "cx.json"), "--precision", "64"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unsupported" in err[0] and "TanhCurve" in err[0]


def _replay_cli_cases():
    import test_bad_input as tb

    return [c for c in tb.CLI_CASES if c.id.startswith("counterexample") or "replay" in c.id]


@pytest.mark.parametrize("case", _replay_cli_cases(), ids=lambda c: c.id)
def test_prove_bad_input_one_line_exit_2(case, tmp_path, capsys):
    argv = case.cli(tmp_path)
    if argv[0] != "replay":
        pytest.skip("not a replay input")
    assert main(["prove"] + argv[1:]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("kpverify prove: error:"), err


@pytest.mark.parametrize("bits", ["8", "4096", "x"])
def test_prove_bad_precision(bits, capsys):
    assert main(["prove", str(CX / "boundedness.as-stated.json"), "--precision", bits]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


# --------------------------------------------------------------------------- periodic states (periodic.py)


@pytest.mark.parametrize("name", ["periodic-all-solutions.repaired", "periodic-all-solutions.numerical-section"])
def test_poincare_derivative_matches_finite_differences(name):
    """jacobian() (the derivative the Krawczyk test rests on) against central differences of point runs."""
    from flint import ctx

    from kpverify.proofs.checker import read_counterexample
    from kpverify.proofs.obligations import Setting
    from kpverify.proofs.periodic import charts, jacobian

    record, _, case = read_counterexample(load(name))
    det = record["evaluation"]["details"]
    u0, w0 = det["state"][0], (det["state"][1] if isinstance(det["state"][1], list) else [det["state"][1]])
    saved, ctx.prec = ctx.prec, 192
    try:
        st = Setting(case)
        T = st.period() * det["order"]
        kinds = charts(st, u0, w0)  # the coordinates of the state's own chart: u and the free memories
        free = [i for i, k in enumerate(kinds) if k == "w"]

        def spec(z):
            return [("w", arb(z[1 + free.index(i)])) if k == "w" else ("on", k) for i, k in enumerate(kinds)]

        def coords(fl):
            return [fl.u] + [fl.modes[i][1] for i in free]

        z0 = [u0] + [w0[i] for i in free]
        J = jacobian(st.flow(arb(u0), spec(z0), T), spec(z0), free, arb(u0))
        h = 1e-9
        for col in range(len(z0)):
            up = [x + (h if j == col else 0.0) for j, x in enumerate(z0)]
            down = [x - (h if j == col else 0.0) for j, x in enumerate(z0)]
            hi, lo = coords(st.flow(arb(up[0]), spec(up), T)), coords(st.flow(arb(down[0]), spec(down), T))
            for row in range(len(z0)):
                fd = (hi[row] - lo[row]) / (2 * h)
                exact = float(J[row][col].mid())
                assert abs(float(fd.mid()) - exact) <= 1e-5 * max(1.0, abs(exact)), (row, col, fd, exact)
    finally:
        ctx.prec = saved


def test_krawczyk_rejects_a_state_far_from_any_periodic_one():
    """A stored state far off the 3T-periodic orbit: Newton would settle on another periodic state (here one
    with |P(x) - x| = 1.9), which is not the file's: the checker proves a periodic state only within 1e-6."""
    d = copy.deepcopy(load("periodic-all-solutions.repaired"))
    d["evaluation"]["details"]["state"] = [2.5, 30.0]  # free (gamma_r < w < gamma_l at u = 2.5), far off
    res = prove_counterexample(d)
    assert res.status == "not-proved", res.steps


def test_frozen_orbit_is_exactly_periodic_vector_memory():
    """The MSMA orbit of fig5 (f = 5 Hz): H = mean r exactly and the run returns to its start."""
    from kpverify.proofs.checker import read_counterexample
    from kpverify.proofs.obligations import Setting
    from kpverify.proofs.periodic import frozen_orbit

    from kpverify.proofs.balls import precision

    record, _, case = read_counterexample(load("fig5-monotone-in-frequency.numerical-section"))
    o = record["evaluation"]["details"]["orbit2"]
    with precision(128):
        _frozen_orbit_checks(Setting(case.partner), o, frozen_orbit)


def _frozen_orbit_checks(st, o, frozen_orbit):
    steps = []
    u, spec = frozen_orbit(st, o["u"], o["state"], 1, steps, "orbit2")
    assert abs(float(u.mid()) - o["u"]) <= 1e-8 and steps
    H = st.op.offset + sum((c * w for c, (_, w) in zip(st.op.c, spec)), arb(0))
    assert H.overlaps(st.sig.mean()) and H.rad() < 1e-30
    fl = st.flow(u, spec, st.period() * 3)  # three periods: still no play event, u back at u0
    assert all(k == "turn" for k, _ in fl.events) and fl.u.overlaps(u) and fl.u.rad() < 1e-20
    # moved onto the activation point of element 2 (the stored orbit touches it): no frozen orbit is claimed
    # there without the shift, and the shifted one keeps a margin
    assert float(u.mid()) < o["u"]


# --------------------------------------------------------------------------- the Fig. 4 burst


def test_burst_enclosure_contains_the_reference_solution():
    """The burst's rigorous integrals (acb.integral) in the flow: the float reference inside at every event
    and at 200 random times, and the monotone tail proved from t1 on."""
    from kpverify.proofs.balls import precision
    from kpverify.proofs.checker import read_counterexample
    from kpverify.proofs.obligations import Setting

    _, _, case = read_counterexample(load("convergent-input-limit.numerical-section"))
    sol = case.solve(0)
    rng = random.Random(4)
    with precision(128):
        st = Setting(case)
        t1, R = st.sig.limit_tail()
        assert float(R.mid()) == 2.0 and 0.5 < float(t1.mid()) < 2.0
        fl = st.flow(arb(0.0), st.spec(None), t1)
        times = [t for _, t in fl.events] + [arb(rng.uniform(0, float(t1.mid()))) for _ in range(200)]
        for t in times:
            enc = fl.at(t)["u"]
            u = float(sol.at(float(t.mid()))[0].ravel()[0])
            assert abs(u - float(enc.mid())) <= float(enc.rad()) + sol.error_estimate, (t, u, enc)


def test_burst_tail_is_refused_when_not_monotone():
    """a1 < 0 (r decreasing to a1 < 0 is not the proved case) or a burst summed with a sine: no tail proof."""
    from kpverify.proofs.balls import precision
    from kpverify.proofs.signals import BallSignal
    from kpverify.signals.saturating_burst import SaturatingBurst

    with precision(128):
        assert BallSignal(SaturatingBurst(-2.0, 0.1, 4.0, 0.2, 0.1, 0.3, 100.0)).limit_tail() is None
        big = BallSignal(SaturatingBurst(2.0, 50.0, 4.0, 0.2, 0.1, 0.3, 100.0)).limit_tail()
        assert big is not None and float(big[0].mid()) > 0.7  # a bigger burst: the tail starts later


def test_the_distance_to_a_set_is_enclosed_where_the_candidates_overlap():
    """min over overlapping balls: the ball with the smaller midpoint need not contain the minimum."""
    from kpverify.proofs.obligations import dist_set

    d = dist_set(arb(0), [arb(0.5, 0.01), arb(0.6, 0.7)])
    assert d.contains(arb(0)) and not d > 0  # the true minimum may be 0: never proved positive


def test_a_ramped_step_makes_a_sum_aperiodic():
    from kpverify.proofs.signals import BallSignal
    from kpverify.signals import Sine, Step, Sum

    assert BallSignal(Sum([Step(1.0, 0.0, rise=0.5), Sine(0.0, 1.0, 2 * math.pi, 0.0)])).period() is None
    assert BallSignal(Sum([Step(1.0, 0.0), Sine(0.0, 1.0, 2 * math.pi, 0.0)])).period() is not None


def test_an_equilibrium_on_the_knot_ending_its_piece_is_proved():
    """gamma_r reaches R exactly at its knot v and stays flat there: the perturbed solution's limit u_eq of the
    piece before v overlaps v in ball arithmetic; the terminal analysis encloses both outcomes (u_eq short of v, or
    an exact rest at v) instead of giving up (a quick-profile counterexample of constant-input-stability)."""
    from types import SimpleNamespace

    from kpverify.cases import case_from_dict
    from kpverify.claims import CLAIMS
    from kpverify.curves import PiecewiseLinear
    from kpverify.engine import counterexample_record
    from kpverify.operators import GeneralizedPlay
    from kpverify.scenario import Scenario
    from kpverify.signals import Constant

    R, v = 0.5698351243740593, 0.16281332649541536
    op = GeneralizedPlay(
        PiecewiseLinear([-0.7884004599373433, 0.0, 1.9778060436550573, 3.072868377802542],
                        [0.37459934438860426, R, R, 3.8550221268165124]),
        PiecewiseLinear([-0.625587133441928, v, 2.1406193701504725, 3.2356817042979573],
                        [0.37459934438860426, R, R, 3.8550221268165124]))
    d = Scenario.make(op, Constant(R), K=10.0, u0=0.0, w0=R, t_end=2.0).to_dict()
    d["second"] = {"u0": 0.0, "w0": R - 1e-6}  # the perturbed solution: w0 just below R
    case = case_from_dict(d)
    claim = CLAIMS["constant-input-stability.as-stated"]
    ev = claim.evaluate(case)
    assert ev.decided and ev.lhs == pytest.approx(v, abs=1e-12)
    rec = counterexample_record(claim, case, ev, SimpleNamespace(to_dict=lambda: {"certified": True}))
    res = prove_counterexample(rec)
    assert res.status == "proved", res.reason
    lo, hi = res.violation_enclosure
    assert lo <= v <= hi and hi - lo < 1e-15


def test_a_ramp_to_the_flat_level_with_an_inexact_slope_is_proved():
    """r rises to R_inf = 0.05 at its knot t = 0.046875 with slope 1/15 (a ball in Arb): e must be exactly 0 there
    (r's knot value), not a ball around it, or the event search splits forever (a quick-profile counterexample of
    convergent-input-limit.strongest, shrunk less than the committed one)."""
    from types import SimpleNamespace

    from kpverify.cases import case_from_dict
    from kpverify.claims import CLAIMS
    from kpverify.curves import PiecewiseLinear
    from kpverify.engine import counterexample_record
    from kpverify.operators import GeneralizedPlay
    from kpverify.proofs.signals import BallSignal, value
    from kpverify.scenario import Scenario
    from kpverify.signals import PiecewiseLinearSignal

    r = PiecewiseLinearSignal([0.0, 0.046875], [0.046875, 0.05])
    atoms = BallSignal(r).atoms(arb(0))
    assert value(atoms, arb(0.046875)) == arb(0.05) and value(atoms, arb(0.046875)).is_exact()
    op = GeneralizedPlay(PiecewiseLinear([-0.2, 0.0, 0.2, 1.2], [0.0, 0.05, 0.05, 0.1]),
                         PiecewiseLinear([-0.15, 0.05, 0.25, 1.25], [-0.0025, 0.0475, 0.0475, 0.0975]))
    case = case_from_dict(Scenario.make(op, r, K=10.0, u0=0.01, w0=0.05, t_end=0.046875).to_dict())
    claim = CLAIMS["convergent-input-limit.strongest"]
    ev = claim.evaluate(case)
    assert ev.decided and ev.violated
    rec = counterexample_record(claim, case, ev, SimpleNamespace(to_dict=lambda: {"certified": True}))
    res = prove_counterexample(rec)
    assert res.status == "proved", res.reason
    lo, hi = res.violation_enclosure
    assert lo <= ev.lhs - ev.rhs <= hi
