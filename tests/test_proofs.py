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
    "convergent-input-limit.numerical-section": ("unsupported", "signal kind 'saturating_burst'"),
    "convergent-input-proof-interval.as-stated": ("proved", ""),
    "fig5-below-amplitude.numerical-section": ("proved", ""),
    "fig5-monotone-in-frequency.numerical-section": ("not-proved", "orbit2: no periodic state proved"),
    "fig5-monotone-in-gain.numerical-section": ("not-proved", "orbit1: no periodic state proved"),
    "monotonicity-step.as-stated": ("proved", ""),
    "periodic-all-solutions.as-stated": ("proved", ""),
    "periodic-all-solutions.repaired": ("not-proved", "x_p: no periodic state proved"),
    "periodic-all-solutions.numerical-section": ("not-proved", "x_p: no periodic state proved"),
    "periodic-contraction.as-stated": ("proved", ""),
    "periodic-contraction.numerical-section": ("proved", ""),
    "periodic-existence.as-stated": ("proved", ""),
    "periodic-lyapunov-stability.as-stated": ("proved", ""),
    "periodic-stability.as-stated": ("proved", ""),
    "periodic-uniqueness.as-stated": ("proved", ""),
    "periodic-uniqueness.repaired": ("proved", ""),
    "poincare-nonexpansive.as-stated": ("proved", ""),
}
SLOW = {"fig5-monotone-in-frequency.numerical-section", "fig5-monotone-in-gain.numerical-section",
        "periodic-all-solutions.repaired"}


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
        else:  # the stored float violation lies in (or just above, for a sup) the enclosure
            assert lo <= stored * (1 + 1e-6) + 1e-9 and stored <= hi * (1 + 1e-6) + 1e-9 + 1e-3 * stored


@pytest.mark.parametrize("name", sorted(set(EXPECTED) - SLOW))
def test_committed_counterexample(name):
    _check(name)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SLOW))
def test_committed_counterexample_slow(name):
    _check(name)


# --------------------------------------------------------------------------- tampered files


SAME = "the first initial state"  # a tamper value: the second state made equal to the first (violation 0)


def tampered(name, path, value):
    d = copy.deepcopy(load(name))
    if value is SAME:
        d["case"]["second"] = copy.deepcopy(d["case"]["initial"])
        return d
    node = d["case"]
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return d


@pytest.mark.parametrize("name, path, value", [
    ("monotonicity-step.as-stated", ["second"], SAME),  # the two states coincide: violation 0
    ("poincare-nonexpansive.as-stated", ["second", "w0"], 0.0),
    ("periodic-uniqueness.as-stated", ["second", "u0"], -0.249999),  # u0 of both the same
    ("constant-input-limit.numerical-section", ["initial", "u0"], 4.0),  # rests at u2 = 4: distance 0
    ("boundedness.as-stated", ["operator", "left", "y"], [1.0, 1.0]),  # w may reach r: no drift left
    ("periodic-contraction.as-stated", ["second", "w0"], 0.0),
    ("periodic-lyapunov-stability.as-stated", ["K"], 0.1),  # small K: the deviation stays below the bound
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


def test_prove_command_exit_codes(capsys):
    assert main(["prove", str(CX / "monotonicity-step.as-stated.json")]) == 0
    out = capsys.readouterr().out
    lo, hi = (float(x) for x in out.split("violation enclosure: [")[1].split("]")[0].split(","))
    violation = load("monotonicity-step.as-stated")["evaluation"]["violation"]
    # the enclosure is tight and agrees with the float evaluation to its rounding
    assert 0 < hi - lo <= 1e-12 * abs(violation) and abs(0.5 * (lo + hi) - violation) <= 1e-12 * abs(violation)
    assert "proved" in out
    assert main(["prove", str(CX / "convergent-input-limit.numerical-section.json"), "--precision", "64"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unsupported" in err[0] and "saturating_burst" in err[0]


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
