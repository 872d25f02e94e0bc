"""The command line: help, and bad inputs give one stderr line, exit status 2 and no traceback.

The bad-input cases run ``python -m kpverify`` in subprocesses, several at a
time (each pays the interpreter start-up).  The audit, replay and simulate
happy paths are in tests/test_audit.py.
"""

from __future__ import annotations

import json
import subprocess
import sys
import types
from collections import defaultdict
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from kpverify.cli import main

from sample_files import COUNTEREXAMPLE, SCENARIO  # noqa: E402 - pytest puts tests/ on sys.path


def _files(d):
    f = {}
    f["missing"] = d / "missing.json"
    f["malformed"] = d / "malformed.json"
    f["malformed"].write_text('{"schema": "kpverify.counterexample", ')
    f["cx_v99"] = d / "cx_v99.json"
    f["cx_v99"].write_text(json.dumps(dict(COUNTEREXAMPLE, schema_version=99)))
    f["cx_unknown_claim"] = d / "cx_unknown.json"
    f["cx_unknown_claim"].write_text(json.dumps(dict(COUNTEREXAMPLE, claim="no-such-claim")))
    f["cx_bad_case"] = d / "cx_bad_case.json"
    f["cx_bad_case"].write_text(json.dumps(dict(COUNTEREXAMPLE, case=dict(SCENARIO, K=-1.0))))
    f["cx_list"] = d / "cx_list.json"
    f["cx_list"].write_text("[1, 2]")
    f["scenario"] = d / "scenario.json"
    f["scenario"].write_text(json.dumps(SCENARIO))
    f["scenario_v2"] = d / "scenario_v2.json"
    f["scenario_v2"].write_text(json.dumps(dict(SCENARIO, schema_version=2)))
    f["scenario_bad_op"] = d / "scenario_bad_op.json"
    f["scenario_bad_op"].write_text(json.dumps(dict(SCENARIO, operator={"kind": "nope"})))
    f["scenario_no_K"] = d / "scenario_no_K.json"
    f["scenario_no_K"].write_text(json.dumps({k: v for k, v in SCENARIO.items() if k != "K"}))
    f["a_file"] = d / "a_file"
    f["a_file"].write_text("not a folder")
    return f


def _cases(f):
    return {
        "unknown claim": ["audit", "--claims", "no-such-claim"],
        "unknown profile": ["audit", "--profile", "nope"],
        "zero workers": ["audit", "--workers", "0"],
        "non-integer seed": ["audit", "--seed", "x"],
        "bad fail-on": ["audit", "--fail-on", "holds"],
        "unwritable out": ["audit", "--claims", "boundedness", "--out", str(f["a_file"] / "sub")],
        "out is a file": ["audit", "--claims", "boundedness", "--out", str(f["a_file"])],
        "unknown option": ["audit", "--bogus"],
        "unknown command": ["bogus"],
        "replay missing file": ["replay", str(f["missing"])],
        "replay malformed JSON": ["replay", str(f["malformed"])],
        "replay wrong schema version": ["replay", str(f["cx_v99"])],
        "replay not a counterexample": ["replay", str(f["scenario"])],
        "replay not an object": ["replay", str(f["cx_list"])],
        "replay unknown claim": ["replay", str(f["cx_unknown_claim"])],
        "replay invalid case": ["replay", str(f["cx_bad_case"])],
        "replay bad rrd name": ["replay", str(f["scenario"]), "--rrd", "out.txt"],
        "replay no file": ["replay"],
        "simulate missing file": ["simulate", str(f["missing"])],
        "simulate malformed JSON": ["simulate", str(f["malformed"])],
        "simulate wrong schema version": ["simulate", str(f["scenario_v2"])],
        "simulate unknown operator": ["simulate", str(f["scenario_bad_op"])],
        "simulate missing K": ["simulate", str(f["scenario_no_K"])],
        "simulate bad method": ["simulate", str(f["scenario"]), "--method", "rk4"],
        "simulate bad png name": ["simulate", str(f["scenario"]), "--png", "out.jpg"],
    }


def _run(argv, cwd):
    return subprocess.run([sys.executable, "-m", "kpverify", *argv], capture_output=True, text=True, cwd=cwd,
                          timeout=120)


#: run as ``python -m kpverify`` subprocesses; the other cases run in-process (same checks, no start-up cost)
SUBPROCESS = ["unknown claim", "unknown profile", "unwritable out", "unknown option", "replay missing file",
              "replay malformed JSON", "replay wrong schema version", "simulate malformed JSON",
              "simulate wrong schema version"]
IN_PROCESS = [n for n in _cases(defaultdict(lambda: Path("x"))) if n not in SUBPROCESS]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return _files(tmp_path_factory.mktemp("cli"))


@pytest.fixture(scope="module")
def bad_runs(files):
    cases = _cases(files)
    cwd = files["a_file"].parent
    with ThreadPoolExecutor(max_workers=3) as pool:
        futures = {name: pool.submit(_run, cases[name], cwd) for name in SUBPROCESS}
        return {name: fut.result() for name, fut in futures.items()}


def _one_error_line(rc, stderr):
    assert rc == 2, stderr
    assert "Traceback" not in stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("kpverify") and "error" in lines[0]


@pytest.mark.parametrize("name", SUBPROCESS)
def test_bad_input_one_line_exit_2(bad_runs, name):
    proc = bad_runs[name]
    _one_error_line(proc.returncode, proc.stderr)


@pytest.mark.parametrize("name", IN_PROCESS)
def test_bad_input_one_line_exit_2_in_process(files, name, capsys):
    rc = main(_cases(files)[name])
    _one_error_line(rc, capsys.readouterr().err)


def test_error_lines_name_the_problem(bad_runs, files, capsys):
    assert "--claims" in bad_runs["unknown claim"].stderr and "no-such-claim" in bad_runs["unknown claim"].stderr
    assert "--profile" in bad_runs["unknown profile"].stderr and "quick" in bad_runs["unknown profile"].stderr
    assert "--out" in bad_runs["unwritable out"].stderr
    assert "schema_version" in bad_runs["replay wrong schema version"].stderr
    assert "schema_version" in bad_runs["simulate wrong schema version"].stderr
    assert "valid JSON" in bad_runs["replay malformed JSON"].stderr
    assert "existing JSON file" in bad_runs["replay missing file"].stderr
    main(_cases(files)["replay invalid case"])
    assert "K" in capsys.readouterr().err


def test_help_lists_the_commands(tmp_path):
    proc = _run(["--help"], tmp_path)
    assert proc.returncode == 0
    for cmd in ("audit", "replay", "simulate", "figures"):
        assert cmd in proc.stdout
    proc = _run(["audit", "--help"], tmp_path)
    assert proc.returncode == 0
    for opt in ("--profile", "--claims", "--seed", "--out", "--workers", "--fail-on"):
        assert opt in proc.stdout


def test_no_command_prints_help_and_exits_2(capsys):
    assert main([]) == 2
    assert "audit" in capsys.readouterr().out


def test_figures_calls_run_figures(monkeypatch, tmp_path, capsys):
    calls = []
    fake = types.ModuleType("kpverify.figures")
    fake.run_figures = lambda out_dir: calls.append(out_dir) or [tmp_path / "fig3.png"]
    monkeypatch.setitem(sys.modules, "kpverify.figures", fake)
    assert main(["figures", "--out", str(tmp_path)]) == 0
    assert calls == [str(tmp_path)]
    assert "fig3.png" in capsys.readouterr().out


def test_figures_without_the_module_says_not_implemented(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "kpverify.figures", None)  # import fails as if the module did not exist
    assert main(["figures", "--out", str(tmp_path)]) == 3
    assert "not implemented" in capsys.readouterr().err


# --------------------------------------------------------------------------- API parameter names -> options


def test_errors_name_the_api_parameter_and_the_cli_the_option(tmp_path, capsys):
    """The library names ``workers``, ``out``, ``dt``; each command reports the option that set it."""
    from kpverify.cli import OPTIONS, as_typed
    from kpverify.errors import ParameterError, ParameterTypeError
    from kpverify.executors import check_workers

    with pytest.raises(ParameterError) as info:
        check_workers(0)
    assert str(info.value) == "workers: expected an integer >= 1, got 0"
    for cmd in ("audit", "sweep"):
        assert str(as_typed(info.value, cmd)) == "--workers: expected an integer >= 1, got 0"
        assert main([cmd, "--workers", "0"]) == 2
        assert capsys.readouterr().err == f"kpverify {cmd}: error: --workers: expected an integer >= 1, got 0\n"
    typed = as_typed(ParameterTypeError("dt", "a real number", "x"), "simulate")
    assert isinstance(typed, ParameterTypeError) and typed.parameter == "--dt" and typed.expected == "a real number"
    unchanged = ParameterError("K", "a number > 0", -1.0)
    assert as_typed(unchanged, "simulate") is unchanged and as_typed(unchanged, "sweep").parameter == "--K"
    for options in OPTIONS.values():
        assert all(name.isidentifier() and option.startswith("--") for name, option in options.items())


def test_no_option_names_below_the_cli():
    """Library code names API parameters; only kpverify/cli.py spells options (``"--..."`` strings)."""
    import re

    import kpverify

    root = Path(kpverify.__file__).parent
    found = []
    for path in sorted(root.rglob("*.py")):
        if path.name == "cli.py" and path.parent == root:
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if re.search(r"""["']--[a-z]""", line):
                found.append(f"{path.relative_to(root)}:{n}: {line.strip()}")
    assert found == []


def test_dt_without_euler_on_the_command_line(tmp_path, capsys):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(SCENARIO))
    assert main(["simulate", str(path), "--dt", "0.01"]) == 2
    assert capsys.readouterr().err == ("kpverify simulate: error: --dt: expected --method euler with it (the reference "
                                       "solver picks its own steps), got 0.01\n")
