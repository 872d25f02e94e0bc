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


def test_no_command_prints_usage_to_stderr_and_exits_2(capsys):
    assert main([]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.startswith("usage: kpverify") and "audit" in err and "a command is required" in err


def test_version(capsys):
    import kpverify

    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"kpverify {kpverify.__version__}\n"


def _fake_figures(monkeypatch, paths):
    """A kpverify.figures whose run_figures records its folder (the real one takes ~30 s)."""
    import contextlib

    import kpverify.figures as real

    calls = []
    fake = types.ModuleType("kpverify.figures")
    fake.FiguresProgress = getattr(real, "FiguresProgress", lambda stream: contextlib.nullcontext())
    fake.run_figures = lambda out_dir, **kw: calls.append(out_dir) or list(paths)
    monkeypatch.setitem(sys.modules, "kpverify.figures", fake)
    return calls


def test_figures_calls_run_figures(monkeypatch, tmp_path, capsys):
    calls = _fake_figures(monkeypatch, [tmp_path / "fig3.png"])
    assert main(["figures", "--out", str(tmp_path)]) == 0
    assert calls == [str(tmp_path)]
    assert "fig3.png" in capsys.readouterr().out


def test_figures_default_folder(monkeypatch, capsys):
    from kpverify.cli import DEFAULT_OUT

    calls = _fake_figures(monkeypatch, [])
    assert main(["figures"]) == 0
    assert calls == [DEFAULT_OUT["figures"]] == ["kpverify-out/figures"]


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


# --------------------------------------------------------------------------- claims, help texts, default folders


def test_claims_lists_every_claim(capsys):
    from kpverify.claims import CLAIMS

    assert main(["claims"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{len(CLAIMS)} claims (")
    for c in CLAIMS.values():
        assert f"{c.id}  [{c.variant}]" in out
    lines = out.splitlines()
    assert all(len(line) <= 120 for line in lines)  # one-line statements
    assert sum(line.startswith("    paper: ") for line in lines) == len(CLAIMS)


def test_claims_json_and_claims_file(capsys):
    root = Path(__file__).resolve().parents[1]
    assert main(["claims", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    from kpverify.claims import CLAIMS

    assert [d["key"] for d in doc] == list(CLAIMS)
    assert all(d["statement"] and d["paper_ref"] for d in doc)
    assert main(["claims", "--claims-file", str(root / "examples" / "my_claims.py"), "--json"]) == 0
    assert [d["key"] for d in json.loads(capsys.readouterr().out)] == ["my-sharper-error-bound.as-stated",
                                                                         "my-output-in-range.as-stated"]
    assert main(["claims", "--claims-file", str(root / "nope.py")]) == 2
    assert capsys.readouterr().err.startswith("kpverify claims: error: --claims-file: expected an existing Python")


def test_help_texts_without_internals(capsys):
    from kpverify.cli import COMMANDS

    texts = {}
    for cmd in ["", *COMMANDS]:
        with pytest.raises(SystemExit):
            from kpverify.cli import build_parser

            build_parser().parse_args([cmd, "--help"] if cmd else ["--help"])
        texts[cmd] = capsys.readouterr().out
    joined = "\n".join(texts.values())
    assert "PROFILES" not in joined and "engine." not in joined
    flat = " ".join(texts["audit"].split())
    assert "quick (up to 500 cases, ~1 min on 2 workers" in flat and "a few minutes" in flat and "hours" in flat
    for cmd, folder in (("audit", "reports"), ("sweep", "reports/sweep"), ("figures", "reports/figures")):
        flat = " ".join(texts[cmd].split())
        assert f"kpverify-out/{cmd}, which git ignores; --out {folder} overwrites the committed" in flat, cmd
    assert "exit status: 0 the violation reproduces" in " ".join(texts["replay"].split())
    assert "--claims-file" in texts["replay"] and "--claims-file" in texts["simulate"]
    assert "--version" in texts[""] and "claims" in texts[""]


def test_default_output_folders_are_git_ignored():
    import shutil

    from kpverify.cli import DEFAULT_OUT

    root = Path(__file__).resolve().parents[1]
    if shutil.which("git") is None or not (root / ".git").exists():
        pytest.skip("not a git checkout")
    for folder in DEFAULT_OUT.values():
        probe = f"{folder}/audit.json"
        proc = subprocess.run(["git", "check-ignore", "-q", probe], cwd=root)
        assert proc.returncode == 0, f"{probe} is not ignored by git"
        assert not folder.startswith("reports")


@pytest.mark.slow
def test_audit_without_out_leaves_a_copy_of_the_checkout_clean(tmp_path):
    """``kpverify audit`` with no --out, run in a copy of this checkout, changes nothing git tracks."""
    import shutil

    root = Path(__file__).resolve().parents[1]
    if shutil.which("git") is None or not (root / ".git").exists():
        pytest.skip("not a git checkout")
    names = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=root,
                           capture_output=True, check=True).stdout.decode().split("\0")
    copy = tmp_path / "checkout"
    for name in filter(None, names):
        if (root / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(root / name, copy / name)
    git = ["git", "-c", "user.name=test", "-c", "user.email=test@invalid", "-c", "commit.gpgsign=false"]
    for argv in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "copy"]):
        subprocess.run(git + argv, cwd=copy, check=True, capture_output=True)
    proc = _run(["audit", "--claims", "operator-lipschitz.as-stated", "--profile", "quick"], copy)
    assert proc.returncode == 0, proc.stderr
    assert (copy / "kpverify-out" / "audit" / "audit.json").is_file()
    status = subprocess.run(["git", "status", "--porcelain"], cwd=copy, capture_output=True, text=True, check=True)
    assert status.stdout == ""


def test_sweep_without_out_writes_into_kpverify_out(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", "--hz", "1", "--K", "10", "--A", "1", "--max-periods", "5", "--executor", "serial"]) == 0
    assert (tmp_path / "kpverify-out" / "sweep" / "sweep.json").is_file()
    assert "wrote kpverify-out/sweep/sweep.json" in capsys.readouterr().out
    assert not (tmp_path / "reports").exists()
