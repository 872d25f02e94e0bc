"""Issue #13, second reliability pass: each finding through the CLI (exit 2, one stderr line naming the
field as the user wrote it, no traceback) and through the Python API (a ParameterError or
ParameterTypeError naming the API parameter).  The audit findings (a bad --scheduler, --resume
trusting what it reads) are in test_bad_input_audit.py.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

from kpverify.cli import main
from kpverify.errors import ParameterError, ParameterTypeError

from sample_files import SCENARIO  # noqa: E402 - pytest puts tests/ on sys.path
from test_bad_input import scenario  # noqa: E402 - SCENARIO with changes at dotted paths

CX_DIR = Path(__file__).resolve().parents[1] / "reports" / "counterexamples"


def one_error_line(capsys, argv, *needles) -> str:
    """Run ``kpverify argv`` in-process: exit 2, one stderr line containing every needle, no traceback."""
    capsys.readouterr()
    rc = main([str(a) for a in argv])
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert lines[0].startswith(f"kpverify {argv[0]}: error: "), err
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


def simulate_error(tmp_path, capsys, doc, *needles, text: str | None = None) -> str:
    p = tmp_path / "s.json"
    p.write_text(text if text is not None else json.dumps(doc))
    return one_error_line(capsys, ["simulate", p], *needles)


# --------------------------------------------------------------------------- wrong results accepted


@pytest.mark.parametrize("field, value, name, limit", [
    ("K", 1e308, "K:", "at most 1e+50"), ("t_end", 1e308, "t_end:", "at most 1e+50"),
    ("initial.u0", 1e300, "initial.u0:", "at most 1e+50"),
    ("operator.right.x", [0.5, 1e308], "operator.right.x:", "at most 1e+12 in an operator"),
    ("operator.left.y", [0.0, 1e13], "operator.left.y:", "at most 1e+12 in an operator"),
    ("operator", {"kind": "msma", "widths": [1.0, 1e20], "slopes": [1.0, 1.0], "lowers": [0.0, 0.5]},
     "operator.widths:", "at most 1e+12 in an operator"),
    ("signal", {"kind": "sine", "offset": 1e308, "amplitude": 1.0, "omega": 1.0}, "signal.offset:", "at most 1e+50"),
])
def test_huge_finite_numbers_are_refused_naming_the_field(tmp_path, capsys, field, value, name, limit):
    line = simulate_error(tmp_path, capsys, scenario(**{field: value}), name, limit)
    assert "nan" not in line and "inf" not in line.split("got")[-1]


def test_huge_numbers_api():
    from kpverify import Play
    from kpverify.signals import Constant, Sine
    from kpverify.solvers import solve

    with pytest.raises(ParameterError, match=r"^K: .*at most 1e\+50"):
        solve(Play(0.5), Constant(1.0), K=1e308, u0=0.0, t_end=1.0)
    with pytest.raises(ParameterError, match=r"^offset: "):
        Sine(1e308, 1.0, 1.0)


def test_a_finite_solve_at_the_bounds_stays_finite_and_quiet(tmp_path, capsys, recwarn):
    p = tmp_path / "s.json"
    p.write_text(json.dumps(scenario(K=1e50)))
    assert main(["simulate", str(p)]) == 0
    out = capsys.readouterr()
    assert "nan" not in out.out and " inf" not in out.out, out.out
    assert "Warning" not in out.err, out.err


@pytest.mark.parametrize("doc, name", [
    (dict(scenario(), secnd=None), "secnd:"),
    (scenario(**{"initial.secnd": 1}), "initial.secnd:"),
    (scenario(second={"u0": 0.2, "w0": 0.0, "u": 1}), "second.u:"),
])
def test_unknown_fields_of_a_scenario_are_refused(tmp_path, capsys, doc, name):
    simulate_error(tmp_path, capsys, doc, name, "unknown field")


def test_unknown_fields_api():
    from kpverify.cases import case_from_dict
    from kpverify.scenario import Scenario

    with pytest.raises(ParameterError, match=r"^secnd: "):
        Scenario.from_dict(dict(scenario(), secnd=None))
    with pytest.raises(ParameterError, match=r"^initial\.x: "):
        Scenario.from_dict(scenario(**{"initial.x": 0}))
    with pytest.raises(ParameterError, match=r"^case\.extra: "):
        case_from_dict({"type": "operator", "operator": SCENARIO["operator"], "t": [0, 1], "u1": [0, 1],
                        "u2": [0, 1], "extra": 1})


@pytest.mark.parametrize("field, value, name", [
    ("operator.left.x", [0.0, "1.0"], "operator.left.x: expected an array of real numbers, got \"'1.0' at index 1\""),
    ("operator.left.x", [0.0, None], "operator.left.x: expected an array of real numbers, got 'None at index 1'"),
    ("operator.left.y", [0.0, True], "operator.left.y:"),
    ("operator", {"kind": "msma", "widths": [1.0, 1.0], "slopes": [1.0, "2"], "lowers": [0.0, 0.5]},
     "operator.slopes: expected an array of real numbers, got \"'2' at index 1\""),
])
def test_numeric_strings_and_nulls_in_arrays_are_refused(tmp_path, capsys, field, value, name):
    simulate_error(tmp_path, capsys, scenario(**{field: value}), name)


def test_numeric_strings_and_complex_arrays_api():
    from kpverify import Play
    from kpverify.curves import PiecewiseLinear

    with pytest.raises(ParameterTypeError, match=r"^x: .*'0' at index 0"):
        PiecewiseLinear(["0", "1"], [0.0, 1.0])
    with pytest.raises(ParameterTypeError, match=r"^u: .*complex"):
        Play(0.5).apply(np.array([0.0, 1.0 + 1.0j]))


def test_one_element_w0_for_a_scalar_memory_play(tmp_path, capsys):
    simulate_error(tmp_path, capsys, scenario(**{"initial.w0": [0.0]}), "initial.w0:", "scalar")
    from kpverify.scenario import Scenario

    with pytest.raises(ParameterTypeError, match=r"^initial\.w0: "):
        Scenario.from_dict(scenario(**{"initial.w0": [0.0]}))


def test_empty_profile_and_empty_out_are_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    one_error_line(capsys, ["audit", "--profile", "", "--claims", "boundedness", "--out", tmp_path / "o"],
                   "--profile:", "got ''")
    one_error_line(capsys, ["audit", "--out", "", "--claims", "boundedness"], "--out:", "not empty")
    one_error_line(capsys, ["sweep", "--hz", "1", "--K", "1", "--A", "1", "--out", ""], "--out:", "not empty")
    assert list(tmp_path.iterdir()) == []  # nothing written into the current folder
    from kpverify.audit import run_audit
    from kpverify.claims import get_claims

    with pytest.raises(ParameterError, match=r"^out: "):
        run_audit(get_claims(["boundedness"]), profile="quick", out="")
    with pytest.raises(ParameterError, match=r"^profile: "):
        run_audit(get_claims(["boundedness"]), profile="", out=tmp_path / "o")


@pytest.mark.parametrize("spec", ["1,,2", "1,", ",1"])
def test_sweep_grid_with_an_empty_item(tmp_path, capsys, spec):
    one_error_line(capsys, ["sweep", "--hz", spec, "--K", "1", "--A", "1", "--out", tmp_path / "w"],
                   "--hz:", "no empty item")
    from kpverify.sweep import parse_grid_spec

    with pytest.raises(ParameterError, match=r"^hz: "):
        parse_grid_spec("hz", spec)


def test_sweep_grid_whose_horizon_would_overflow(tmp_path, capsys):
    one_error_line(capsys, ["sweep", "--hz", "1", "--K", "10", "--A", "1e308", "--out", tmp_path / "w"],
                   "--A:", "at most 1e+50")
    assert not (tmp_path / "w").exists()


# --------------------------------------------------------------------------- tracebacks


def test_huge_integer_literals(tmp_path, capsys):
    text = json.dumps(scenario()).replace('"K": 2.0', '"K": ' + "9" * 400)
    simulate_error(tmp_path, capsys, None, "K:", "401 digits", text=text)
    text = json.dumps(scenario()).replace('"K": 2.0', '"K": ' + "9" * 5000)
    simulate_error(tmp_path, capsys, None, "scenario:", "4300 digits", text=text)
    from kpverify import Play
    from kpverify.signals import Constant
    from kpverify.solvers import solve

    with pytest.raises(ParameterError, match=r"^t_end: .*digits"):
        solve(Play(0.5), Constant(1.0), K=2.0, u0=0.0, t_end=10**400)


@pytest.mark.parametrize("depth", [33, 400, 3000])
def test_deeply_nested_sums_one_limit(tmp_path, capsys, depth):
    sig = '{"kind": "sum", "terms": [' * depth + '{"kind": "constant", "value": 0.5}' + "]}" * depth
    text = json.dumps(scenario(signal="SIGNAL")).replace('"SIGNAL"', sig)  # json.dumps itself stops at ~1000
    line = simulate_error(tmp_path, capsys, None, text=text)
    # past the JSON reader's own depth the file is refused as a whole, else the sum naming its path
    assert ("signal.terms: expected sums nested at most 32 deep" in line) if depth < 900 else \
        ("scenario:" in line and "nested too deeply" in line), line


def test_nested_sums_api():
    from kpverify.signals import Constant, Sum

    s = Constant(1.0)
    for _ in range(32):
        s = Sum([s])
    with pytest.raises(ParameterError, match=r"^terms: .*32 deep"):
        Sum([s])


def _cx(name: str) -> dict:
    return json.loads((CX_DIR / name).read_text())


def _replay_error(tmp_path, capsys, rec, *needles):
    p = tmp_path / "cx.json"
    p.write_text(json.dumps(rec))
    return one_error_line(capsys, ["replay", p], *needles)


def test_replay_checks_that_the_case_fits_the_claim(tmp_path, capsys):
    ci = _cx("constant-input-limit.as-stated.json")
    wrapped = copy.deepcopy(ci)
    wrapped["case"]["signal"] = {"kind": "sum", "terms": [ci["case"]["signal"]]}
    _replay_error(tmp_path, capsys, wrapped, "counterexample.case:", "R constant")
    _replay_error(tmp_path, capsys, dict(ci, claim="lipschitz-estimate"), "counterexample.case:")
    _replay_error(tmp_path, capsys, dict(ci, claim="periodic-existence"), "counterexample.case:", "periodic")
    pe = _cx("periodic-existence.as-stated.json")
    _replay_error(tmp_path, capsys, dict(pe, claim="constant-input-limit"), "counterexample.case:")


def test_replay_fits_api():
    from kpverify.cases import case_from_dict, check_record
    from kpverify.claims import CLAIMS

    ci = _cx("constant-input-limit.as-stated.json")
    case = case_from_dict(ci["case"])
    check_record(ci, CLAIMS["constant-input-limit.as-stated"], case)  # the committed file fits
    with pytest.raises(ParameterError, match=r"^counterexample\.case: "):
        check_record(ci, CLAIMS["periodic-existence.as-stated"], case)


def test_replay_checks_the_stored_evaluation_before_solving(tmp_path, capsys, monkeypatch):
    import kpverify.claims.base as base

    def no_solve(*a, **k):
        raise AssertionError("solved before the file was checked")

    monkeypatch.setattr(base, "measure", no_solve)
    ci = _cx("constant-input-limit.as-stated.json")
    bad = copy.deepcopy(ci)
    bad["evaluation"]["lhs"] = [1.0]
    _replay_error(tmp_path, capsys, bad, "counterexample.evaluation.lhs:")
    _replay_error(tmp_path, capsys, dict(ci, extra=1), "counterexample.extra:", "unknown field")
    bad = copy.deepcopy(ci)
    bad["evaluation"]["lhz"] = 1.0
    _replay_error(tmp_path, capsys, bad, "counterexample.evaluation.lhz:")


def test_solution_at_a_string():
    from kpverify import Play
    from kpverify.signals import Constant
    from kpverify.solvers import solve

    sol = solve(Play(0.5), Constant(1.0), K=2.0, u0=0.0, t_end=1.0)
    with pytest.raises(ParameterTypeError, match=r"^times: "):
        sol.at("x")
    assert sol.at(0.5)[0].shape == (1,)


@pytest.mark.parametrize("signal, t_end", [({"kind": "sine", "offset": 0.5, "amplitude": 1.0, "omega": 1e9}, 1.0),
                                           ({"kind": "sine", "offset": 0.5, "amplitude": 1.0, "omega": 1.0}, 1e9)])
def test_too_many_extrema_is_said_with_omega_and_the_horizon(tmp_path, capsys, signal, t_end):
    simulate_error(tmp_path, capsys, scenario(signal=signal, t_end=t_end), "signal.omega:", "omega * t_end",
                   f"over [0, {t_end:g}]")


def test_euler_limits_are_said_with_what_the_user_chose(tmp_path, capsys):
    p = tmp_path / "s.json"
    p.write_text(json.dumps(SCENARIO))
    one_error_line(capsys, ["simulate", p, "--method", "euler", "--dt", "1e-8"], "--dt:", "2*t_end/dt <= 1e+08",
                   "got 1e-08")
    p.write_text(json.dumps(scenario(K=1e12)))
    one_error_line(capsys, ["simulate", p, "--method", "euler"], "K:", "K*L*t_end", "got 1000000000000.0")


def test_admitted_sizes_that_took_minutes_are_refused_up_front(tmp_path, capsys):
    x = np.linspace(0.0, 1.0, 2001).tolist()
    simulate_error(tmp_path, capsys, scenario(**{"operator.left.x": x, "operator.left.y": x}),
                   "operator.left.x:", "at most 2000 knots", "2001 knots")
    simulate_error(tmp_path, capsys, scenario(operator={"kind": "kp_operator", "s_min": 0.0, "s_max": 1.0, "n": 51,
                                                        "a": 0.5}), "operator.n:", "at most 50", "got 51")
    from kpverify.signals import CallableSignal

    with pytest.raises(ParameterTypeError, match=r"^func: .*float64.*float32"):
        CallableSignal(lambda t: np.float32(np.sin(t)), 1.0)


# --- leftovers of issue #13 (API limits equal to the file limits; replay's wording) ----------------------
def test_api_curve_knot_limit_equals_the_file_limit():
    from kpverify.curves import PiecewiseLinear
    from kpverify.curves.piecewise_linear import MAX_KNOTS
    from kpverify.curves.serialization import MAX_FILE_KNOTS

    assert MAX_KNOTS == MAX_FILE_KNOTS
    x = np.linspace(0.0, 1.0, 10**6)
    with pytest.raises(ParameterError, match=r"^x: expected at most 2000 knots .*got '1000000 knots'") as exc:
        PiecewiseLinear(x, x)
    assert exc.value.parameter == "x"
    with pytest.raises(ParameterError, match=r"^x: .*at most 2000 knots.*'2001 knots'"):
        PiecewiseLinear(x[:2001].tolist(), x[:2001].tolist())
    assert PiecewiseLinear(x[:2000], x[:2000]).x.size == 2000


def test_api_curve_magnitude_limit_equals_the_file_limit():
    from kpverify.curves import PiecewiseLinear
    from kpverify.curves.piecewise_linear import MAX_MAGNITUDE
    from kpverify.curves.serialization import MAX_CURVE_MAGNITUDE

    assert MAX_MAGNITUDE == MAX_CURVE_MAGNITUDE
    with pytest.raises(ParameterError, match=r"^x: expected entries of magnitude at most 1e\+12 .*'2e\+12 at index 1'"):
        PiecewiseLinear([0.0, 2e12], [0.0, 1.0])
    with pytest.raises(ParameterError, match=r"^y: .*at most 1e\+12.*'-5e\+12 at index 0'"):
        PiecewiseLinear([0.0, 1.0], [-5e12, 0.0])
    assert PiecewiseLinear([-1e12, 1e12], [-1e12, 1e12]).lipschitz == 1.0


def test_branches_of_admitted_curves_are_not_held_to_the_input_limits():
    """A play's branch has the knots of both curves and far knots beyond them: more than the user may give."""
    from kpverify.curves import PiecewiseLinear
    from kpverify.operators.generalized_play import GeneralizedPlay

    x = np.linspace(0.0, 1.0, 1500)
    op = GeneralizedPlay(PiecewiseLinear(x, x), PiecewiseLinear(x + 3.7e-4, x))
    assert op.branch(0.5, 0.0, 1).x.size > 2000
    big = GeneralizedPlay(PiecewiseLinear([-5e11, 5e11], [0.0, 1.0], "linear"),
                          PiecewiseLinear([-4e11, 6e11], [0.0, 1.0], "linear"))
    assert np.max(np.abs(big.branch(0.5, 0.0, 1).x)) > 1e12
    mirrored = PiecewiseLinear([-1e12, 1e12], [0.0, 1.0]).level_set(0.5)
    assert mirrored is not None and abs(mirrored[0]) < 1.0


def test_replay_prints_the_reports_words(capsys):
    """violation (lhs - bound) and certainty ratio, as in audit.md (kpverify/casewords.py), not 'margin ratio'."""
    rc = main(["replay", str(CX_DIR / "boundedness.as-stated.json")])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "margin" not in out
    assert "against bound" in out and "violation lhs - bound" in out
    assert "certainty ratio (violation / combined error estimate of both methods):" in out
    assert "reproduces: yes" in out
