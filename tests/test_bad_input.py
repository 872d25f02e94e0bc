"""Catalogue of bad inputs (issue #6): each class through the Python API and, where it can be said, the CLI.

Each case: an API call that must raise ``ParameterError`` (a ValueError) or ``ParameterTypeError`` (a
TypeError) reading ``<param>: expected ...``; and, where the command line can express the class, a
``kpverify`` run (in-process; a few as subprocesses) that exits 2 with exactly one stderr line
``kpverify <cmd>: error: ...`` naming the parameter, no traceback.  Ids ending in ``[api-only]``
involve a user callable no JSON file can describe; files holding the non-standard literals NaN and
Infinity are rejected naming the field.
"""

from __future__ import annotations

import copy
import json
import math
import subprocess
import sys
from dataclasses import dataclass
from typing import Callable

import pytest

from kpverify.cli import main
from kpverify.errors import KpverifyError, ParameterError, ParameterTypeError

NAN, INF = math.nan, math.inf

from sample_files import COUNTEREXAMPLE, SCENARIO  # noqa: E402 - pytest puts tests/ on sys.path


# --------------------------------------------------------------------------- helpers


def scenario(**changes) -> dict:
    """SCENARIO with ``changes``: keys are dotted paths ("operator.left.x"); the value ``DELETE`` removes the key."""
    d = copy.deepcopy(SCENARIO)
    for path, value in changes.items():
        *head, last = path.split(".")
        node = d
        for k in head:
            node = node[k]
        if value is DELETE:
            del node[last]
        else:
            node[last] = value
    return d


DELETE = object()


def write(tmp_path, name: str, data) -> str:
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else json.dumps(data))  # allow_nan: NaN / Infinity literals
    return str(p)


def scenario_file(**changes):
    """CLI builder: ``kpverify simulate FILE`` on SCENARIO with ``changes``."""
    return lambda tmp: ["simulate", write(tmp, "scenario.json", scenario(**changes))]


def from_dict(**changes):
    """API builder: ``Scenario.from_dict`` on SCENARIO with ``changes``."""
    from kpverify.scenario import Scenario

    return lambda tmp: Scenario.from_dict(scenario(**changes))


def play(strict: bool = False):
    from kpverify.curves import PiecewiseLinear
    from kpverify.operators import GeneralizedPlay

    return GeneralizedPlay(PiecewiseLinear([0.0, 1.0], [0.0, 1.0]), PiecewiseLinear([0.5, 1.5], [0.0, 1.0]),
                           strict=strict)


def solve_with(**kw):
    """API builder: ``solve(play, Constant(0.5), K=2, u0=0.1, w0=0, t_end=1)`` with ``kw`` changed."""
    def call(tmp):
        from kpverify.signals import Constant
        from kpverify.solvers import solve

        args = dict(op=play(), r=Constant(0.5), K=2.0, u0=0.1, w0=0.0, t_end=1.0) | kw
        return solve(args.pop("op"), args.pop("r"), **args)

    return call


def pl(x, y):
    from kpverify.curves import PiecewiseLinear

    return lambda tmp: PiecewiseLinear(x, y)


def sine(offset=0.0, amplitude=1.0, omega=1.0):
    from kpverify.signals import Sine

    return lambda tmp: Sine(offset, amplitude, omega)


def callable_signal(func, lipschitz, **kw):
    from kpverify.signals import CallableSignal

    return lambda tmp: CallableSignal(func, lipschitz, **kw)


def callable_curve(func, lipschitz, **kw):
    from kpverify.curves import CallableCurve

    return lambda tmp: CallableCurve(func, lipschitz, **kw)


def load_scenario_text(text: str):
    from kpverify.replay import load_scenario

    return lambda tmp: load_scenario(write(tmp, "scenario.json", text))


def counterexample(**changes) -> dict:
    d = copy.deepcopy(COUNTEREXAMPLE)
    d.update(changes)
    return d


def replay_file(data):
    return lambda tmp: ["replay", write(tmp, "cx.json", data)]


def replay_api(data):
    from kpverify.replay import load_counterexample

    return lambda tmp: load_counterexample(write(tmp, "cx.json", data))


def a_file(tmp):
    p = tmp / "a_file"
    p.write_text("not a folder")
    return p


BAD_CLAIMS_FILE = "import kpverify_no_such_module_for_tests\n"
OPERATOR_CASE = {"type": "operator", "operator": {"kind": "play", "a": 0.5}, "u1": [0.0, 1.0], "u2": [0.0, 0.5]}


# --------------------------------------------------------------------------- the catalogue


@dataclass(frozen=True)
class Case:
    id: str
    api: Callable  # tmp_path -> raises
    param: str  # the API message starts with "<param>:"
    exc: type  # ParameterError (a ValueError) or ParameterTypeError (a TypeError)
    cli: Callable | None = None  # tmp_path -> argv (None: the CLI cannot express the class)
    cli_param: str | None = None  # named on the CLI's error line (default: param)


def _api_play_shifted(tmp):
    from kpverify.curves import PiecewiseLinear
    from kpverify.operators import GeneralizedPlay

    return GeneralizedPlay(PiecewiseLinear([0.0, 1.0], [0.0, 1.0]), PiecewiseLinear([-0.5, 0.5], [0.0, 1.0]))


def _api_lipschitz_beyond_horizon(tmp):
    from kpverify.signals import CallableSignal
    from kpverify.solvers import solve

    # Lipschitz 1 on the checked [0, 10], slope 50 after t = 10.5: caught when solving to t_end = 20
    r = CallableSignal(lambda t: 0.5 if t < 10.5 else 0.5 + 50.0 * (t - 10.5), 1.0, check_resolution=1e-2)
    return solve(play(), r, K=2.0, u0=0.1, w0=0.0, t_end=20.0)


def _api_claims_file(tmp):
    from kpverify.claims.user_file import load_claims_file

    return load_claims_file(write(tmp, "bad_claims.py", BAD_CLAIMS_FILE))


def _api_unknown_claim(tmp):
    from kpverify.claims import get_claims

    return get_claims(["no-such-claim"])


def _api_unknown_profile(tmp):
    from kpverify.audit import profile_settings

    return profile_settings("no-such-profile")


def _api_unwritable_out(tmp):
    from kpverify.audit import check_out_dir

    return check_out_dir(a_file(tmp) / "sub")


def _api_missing_counterexample(tmp):
    from kpverify.replay import replay

    return replay(tmp / "missing.json")


def _api_simulate(method="reference", dt=None, **changes):
    from kpverify.replay import simulate

    return lambda tmp: simulate(write(tmp, "scenario.json", scenario(**changes)), method=method, dt=dt)


def _api_png_name(tmp):
    from kpverify.replay import check_png_path

    return check_png_path(tmp / "out.jpg")


def _write_bytes(tmp) -> str:
    p = tmp / "binary.json"
    p.write_bytes(b"\xff\xfe\x00{}")
    return str(p)


def _api_load(path):
    from kpverify.replay import load_scenario

    return load_scenario(path)


def _api_load_bytes(tmp):
    return _api_load(_write_bytes(tmp))


def _api_writable(kind, tmp):
    from kpverify.replay import check_png_path, check_rrd_path

    return (check_png_path if kind == "png" else check_rrd_path)(a_file(tmp) / f"out.{kind}")


def _api_kp_nodes(tmp):
    from kpverify.operators import KPOperator

    return KPOperator(0.0, 1.0, 10**9, 0.5)


CASES = [
    # --- NaN / inf, each field separately
    Case("curve-knot-nan", pl([0.0, NAN], [0.0, 1.0]), "x", ParameterError,
         scenario_file(**{"operator.left.x": [0.0, NAN]}), "operator.left.x"),
    Case("curve-knot-inf", pl([0.0, INF], [0.0, 1.0]), "x", ParameterError,
         scenario_file(**{"operator.right.x": [-INF, 1.5]}), "operator.right.x"),
    Case("curve-value-nan", pl([0.0, 1.0], [NAN, 1.0]), "y", ParameterError,
         scenario_file(**{"operator.right.y": [NAN, 1.0]}), "operator.right.y"),
    Case("curve-value-inf", pl([0.0, 1.0], [0.0, INF]), "y", ParameterError,
         scenario_file(**{"operator.left.y": [0.0, INF]}), "operator.left.y"),
    Case("signal-parameter-nan", sine(amplitude=NAN), "amplitude", ParameterError,
         scenario_file(signal={"kind": "sine", "offset": 0.0, "amplitude": NAN, "omega": 1.0}), "signal.amplitude"),
    Case("signal-parameter-inf", sine(omega=INF), "omega", ParameterError,
         scenario_file(signal={"kind": "sine", "offset": 0.0, "amplitude": 1.0, "omega": INF}), "signal.omega"),
    Case("signal-sum-term-nan", from_dict(signal={"kind": "sum", "terms": [{"kind": "constant", "value": NAN}]}),
         "signal.terms[0].value", ParameterError,
         scenario_file(signal={"kind": "sum", "terms": [{"kind": "constant", "value": NAN}]})),
    Case("K-nan", solve_with(K=NAN), "K", ParameterError, scenario_file(K=NAN)),
    Case("K-inf", solve_with(K=INF), "K", ParameterError, scenario_file(K=INF)),
    Case("u0-nan", solve_with(u0=NAN), "u0", ParameterError, scenario_file(**{"initial.u0": NAN}), "initial.u0"),
    Case("u0-inf", solve_with(u0=-INF), "u0", ParameterError, scenario_file(**{"initial.u0": -INF}), "initial.u0"),
    Case("w0-nan", solve_with(w0=NAN), "w0", ParameterError, scenario_file(**{"initial.w0": NAN}), "initial.w0"),
    Case("w0-inf", solve_with(w0=INF), "w0", ParameterError, scenario_file(**{"initial.w0": INF}), "initial.w0"),
    Case("second-u0-nan", from_dict(second={"u0": NAN, "w0": 0.0}), "second.u0", ParameterError,
         scenario_file(second={"u0": NAN, "w0": 0.0})),
    Case("t_end-nan", solve_with(t_end=NAN), "t_end", ParameterError, scenario_file(t_end=NAN)),
    Case("t_end-inf", solve_with(t_end=INF), "t_end", ParameterError, scenario_file(t_end=INF)),
    # --- curves
    Case("curve-knots-not-increasing", pl([0.0, 2.0, 1.0], [0.0, 0.5, 1.0]), "x", ParameterError,
         scenario_file(**{"operator.left.x": [1.0, 0.0]}), "operator.left.x"),
    Case("curve-decreasing", pl([0.0, 1.0], [1.0, 0.0]), "y", ParameterError,
         scenario_file(**{"operator.left.y": [1.0, 0.0]}), "operator.left.y"),
    Case("gamma_r-above-gamma_l", _api_play_shifted, "right", ParameterError,
         scenario_file(**{"operator.right.x": [-0.5, 0.5]}), "operator.right"),
    Case("callable-curve-nan [api-only]", callable_curve(lambda x: NAN if x > 1 else 0.0, 1.0), "func",
         ParameterError),
    Case("callable-curve-breaks-lipschitz [api-only]", callable_curve(lambda x: 3.0 * x, 1.0), "lipschitz",
         ParameterError),
    Case("callable-curve-decreasing [api-only]", callable_curve(lambda x: -x, 1.0), "func", ParameterError),
    Case("callable-curve-range-nan [api-only]", callable_curve(math.tanh, 1.0, inf=NAN), "inf", ParameterError),
    # --- the problem's constants and initial state
    Case("K-nonpositive", solve_with(K=0.0), "K", ParameterError, scenario_file(K=-1.0)),
    Case("t_end-nonpositive", solve_with(t_end=0.0), "t_end", ParameterError, scenario_file(t_end=0.0)),
    Case("w0-outside-admissible-strict", solve_with(op=play(strict=True), w0=5.0), "w0", ParameterError,
         scenario_file(**{"operator.strict": True, "initial.w0": 5.0}), "initial.w0"),
    Case("w0-wrong-shape", solve_with(w0=[0.0, 0.1]), "w0", ParameterTypeError,
         scenario_file(**{"initial.w0": [0.0, 0.1]}), "initial.w0"),
    # --- Euler step
    Case("euler-dt-unstable", solve_with(method="euler", dt=1.0), "dt", ParameterError,
         lambda tmp: scenario_file()(tmp) + ["--method", "euler", "--dt", "1.0"], "--dt"),
    Case("euler-too-many-steps", solve_with(method="euler", dt=1e-12), "dt", ParameterError,
         lambda tmp: scenario_file()(tmp) + ["--method", "euler", "--dt", "1e-12"], "--dt"),
    Case("dt-without-euler", _api_simulate(dt=0.01), "dt", ParameterError,
         lambda tmp: scenario_file()(tmp) + ["--dt", "0.01"], "--dt"),
    # --- user signals
    Case("callable-signal-nan [api-only]", callable_signal(lambda t: NAN if t > 5 else 0.0, 1.0), "func",
         ParameterError),
    Case("callable-signal-breaks-lipschitz [api-only]", callable_signal(lambda t: math.sin(10.0 * t), 1.0),
         "lipschitz", ParameterError),
    Case("callable-signal-breaks-lipschitz-beyond-check-horizon [api-only]", _api_lipschitz_beyond_horizon,
         "lipschitz", ParameterError),
    Case("callable-signal-not-a-number [api-only]", callable_signal(lambda t: "x", 1.0), "func", ParameterTypeError),
    # --- scenario JSON
    Case("scenario-malformed-json", load_scenario_text('{"schema_version": 1, '), "scenario", ParameterError,
         lambda tmp: ["simulate", write(tmp, "scenario.json", '{"schema_version": 1, ')]),
    Case("scenario-missing-file", lambda tmp: _api_load(tmp / "no.json"), "scenario", ParameterError,
         lambda tmp: ["simulate", str(tmp / "no.json")]),
    Case("scenario-not-utf8", _api_load_bytes, "scenario", ParameterError,
         lambda tmp: ["simulate", _write_bytes(tmp)]),
    Case("scenario-not-an-object", load_scenario_text("[1, 2]"), "scenario", ParameterTypeError,
         lambda tmp: ["simulate", write(tmp, "scenario.json", "[1, 2]")]),
    Case("scenario-missing-field", from_dict(K=DELETE), "scenario.K", ParameterError, scenario_file(K=DELETE)),
    Case("scenario-missing-nested-field", from_dict(**{"operator.left.y": DELETE}), "operator.left.y",
         ParameterError, scenario_file(**{"operator.left.y": DELETE})),
    Case("scenario-wrong-type", from_dict(K="2"), "K", ParameterTypeError, scenario_file(K="2")),
    Case("scenario-wrong-type-nested", from_dict(**{"operator.left.x": "abc"}), "operator.left.x",
         ParameterTypeError, scenario_file(**{"operator.left.x": "abc"})),
    Case("scenario-strict-not-boolean", from_dict(**{"operator.strict": "no"}), "operator.strict",
         ParameterTypeError, scenario_file(**{"operator.strict": "no"})),
    Case("scenario-note-not-a-string", from_dict(note={"a": 1}), "note", ParameterTypeError,
         scenario_file(note={"a": 1})),
    Case("scenario-unknown-schema-version", from_dict(schema_version=99), "schema_version", ParameterError,
         scenario_file(schema_version=99)),
    Case("scenario-unknown-operator-kind", from_dict(operator={"kind": "preisach"}), "operator.kind",
         ParameterError, scenario_file(operator={"kind": "preisach"})),
    Case("scenario-unknown-signal-kind", from_dict(signal={"kind": "square_wave"}), "signal.kind", ParameterError,
         scenario_file(signal={"kind": "square_wave"})),
    Case("scenario-kp-operator-too-many-nodes", _api_kp_nodes, "n", ParameterError,
         scenario_file(operator={"kind": "kp_operator", "s_min": 0.0, "s_max": 1.0, "n": 10**9, "a": 0.5}),
         "operator.n"),
    # --- counterexample files
    Case("counterexample-missing-file", _api_missing_counterexample, "counterexample", ParameterError,
         lambda tmp: ["replay", str(tmp / "missing.json")]),
    Case("counterexample-unknown-schema-version", replay_api(counterexample(schema_version=99)),
         "counterexample.schema_version", ParameterError, replay_file(counterexample(schema_version=99))),
    Case("counterexample-unknown-claim", replay_api(counterexample(claim="no-such-claim")), "counterexample.claim",
         ParameterError, replay_file(counterexample(claim="no-such-claim"))),
    Case("counterexample-case-missing-field", replay_api(counterexample(case=OPERATOR_CASE)), "case.t",
         ParameterError, replay_file(counterexample(case=OPERATOR_CASE))),
    Case("counterexample-case-nan", replay_api(counterexample(case=dict(SCENARIO, type="scenario", K=NAN))), "K",
         ParameterError, replay_file(counterexample(case=dict(SCENARIO, type="scenario", K=NAN)))),
    # --- command-line options
    Case("unwritable-out", _api_unwritable_out, "out", ParameterError,
         lambda tmp: ["audit", "--claims", "boundedness", "--out", str(a_file(tmp) / "sub")], "--out"),
    Case("unknown-claim-id", _api_unknown_claim, "claims", ParameterError,
         lambda tmp: ["audit", "--claims", "no-such-claim", "--out", str(tmp / "out")], "--claims"),
    Case("unknown-profile", _api_unknown_profile, "profile", ParameterError,
         lambda tmp: ["audit", "--profile", "no-such-profile", "--out", str(tmp / "out")], "--profile"),
    Case("claims-file-does-not-import", _api_claims_file, "claims_file", ParameterError,
         lambda tmp: ["audit", "--claims-file", write(tmp, "bad_claims.py", BAD_CLAIMS_FILE), "--out",
                      str(tmp / "out")], "--claims-file"),
    Case("unknown-simulate-method", _api_simulate(method="rk4"), "method", ParameterError,
         lambda tmp: scenario_file()(tmp) + ["--method", "rk4"], "--method"),
    Case("bad-png-name", _api_png_name, "png", ParameterError,
         lambda tmp: scenario_file()(tmp) + ["--png", str(tmp / "out.jpg")], "--png"),
    Case("unwritable-png", lambda tmp: _api_writable("png", tmp), "png", ParameterError,
         lambda tmp: scenario_file()(tmp) + ["--png", str(a_file(tmp) / "out.png")], "--png"),
    Case("unwritable-rrd", lambda tmp: _api_writable("rrd", tmp), "rrd", ParameterError,
         lambda tmp: replay_file(COUNTEREXAMPLE)(tmp) + ["--rrd", str(a_file(tmp) / "sub" / "out.rrd")], "--rrd"),
]
IDS = [c.id for c in CASES]
CLI_CASES = [c for c in CASES if c.cli is not None]
#: also run as ``python -m kpverify.cli`` subprocesses (about a second each)
SUBPROCESS = ["K-nan", "curve-knot-inf", "euler-dt-unstable", "scenario-unknown-schema-version",
              "claims-file-does-not-import"]


def test_catalogue_size():
    assert len(set(IDS)) == len(IDS)
    assert len(CASES) >= 24 and len(CLI_CASES) >= 20


# --------------------------------------------------------------------------- API


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_api_raises_a_package_error_naming_the_parameter(case, tmp_path):
    with pytest.raises(KpverifyError) as info:
        case.api(tmp_path)
    err = info.value
    assert isinstance(err, case.exc), (type(err), str(err))
    assert isinstance(err, ValueError if case.exc is ParameterError else TypeError)
    msg = str(err)
    assert msg.startswith(f"{case.param}: expected "), msg
    assert "\n" not in msg


# --------------------------------------------------------------------------- CLI


def _check_cli(rc: int, stderr: str, cmd: str, param: str) -> None:
    assert rc == 2, stderr
    assert "Traceback" not in stderr, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith(f"kpverify {cmd}: error:"), lines[0]
    assert param in lines[0], lines[0]


@pytest.mark.parametrize("case", CLI_CASES, ids=[c.id for c in CLI_CASES])
def test_cli_one_line_exit_2(case, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # nothing is written outside tmp_path, whatever goes wrong
    argv = case.cli(tmp_path)
    rc = main(argv)
    _check_cli(rc, capsys.readouterr().err, argv[0], case.cli_param or case.param)
    assert not (tmp_path / "reports").exists()


@pytest.mark.parametrize("name", SUBPROCESS)
def test_cli_subprocess(name, tmp_path):
    case = next(c for c in CASES if c.id == name)
    argv = case.cli(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "kpverify.cli", *argv], capture_output=True, text=True,
                          cwd=tmp_path, timeout=120)
    _check_cli(proc.returncode, proc.stderr, argv[0], case.cli_param or case.param)
    assert proc.stdout == ""


def test_scenario_json_with_nan_literals_names_the_field(tmp_path):
    """A scenario file with NaN / Infinity literals (non-standard JSON) names the field that holds one."""
    from kpverify.replay import load_scenario

    text = json.dumps(scenario(K=NAN))
    assert "NaN" in text
    with pytest.raises(ParameterError, match=r"^K: expected a finite number"):
        load_scenario(write(tmp_path, "nan.json", text))
    text = json.dumps(scenario(**{"operator.left.x": [0.0, INF]}))
    assert "Infinity" in text
    with pytest.raises(ParameterError, match=r"^operator\.left\.x: expected finite entries"):
        load_scenario(write(tmp_path, "inf.json", text))


def test_simulate_dt_runs_euler_with_that_step(tmp_path, capsys):
    """``--dt`` (new for the Euler stability check) solves with that step when it is stable."""
    path = write(tmp_path, "scenario.json", SCENARIO)
    assert main(["simulate", path, "--method", "euler", "--dt", "0.01"]) == 0
    out = capsys.readouterr().out
    assert "method euler, dt 0.01" in out and "error estimate" in out


def test_callable_signal_checked_only_up_to_the_horizon_it_is_solved_on():
    """The extended Lipschitz check costs nothing on a horizon inside check_horizon, and passes a good signal."""
    from kpverify.signals import CallableSignal
    from kpverify.solvers import solve

    r = CallableSignal(lambda t: 0.5 + 0.1 * math.sin(t), 0.1, check_horizon=2.0, check_resolution=1e-2)
    sol = solve(play(), r, K=2.0, u0=0.1, w0=0.0, t_end=5.0)
    assert math.isfinite(sol.u[-1])
