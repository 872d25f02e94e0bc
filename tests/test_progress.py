"""Progress on stderr: plain lines when stderr is not a terminal; a live rich display on a terminal
(checked in a pseudo terminal), with case counts of claims running in worker processes."""

from __future__ import annotations

import io
import os
import re
import select
import subprocess
import sys
import time
from types import SimpleNamespace

import pytest

from kpverify.audit import Progress
from kpverify.audit.ticks import FileTicks, TickReader, tick_name
from kpverify.executors import ProcessExecutor
from kpverify.figures import FiguresProgress, compute_figures, figure_steps
from kpverify.sweep import SweepProgress

ESC = "\x1b["
FAST = ["boundedness.repaired", "periodic-uniqueness-single-valued.repaired"]
CLI = [sys.executable, "-m", "kpverify"]


def _result(verdict="holds", cases=3, counterexample=None):
    return SimpleNamespace(verdict=verdict, cases=cases, counterexample=counterexample, elapsed=0.25, reason="")


def _plain(text: str) -> str:
    return re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", text)


# --------------------------------------------------------------------------- the audit's Progress


def test_lines_only_when_not_a_terminal():
    out = io.StringIO()
    p = Progress(out, total=2)
    assert not p.live
    p.started("a.as-stated")
    p.cases("a.as-stated", 5)
    p.finished("a.as-stated", _result(cases=1), None)
    p.close()
    assert out.getvalue() == "[1/2] a.as-stated: holds, 1 case, 0.2 s\n"
    assert ESC not in out.getvalue()


def test_finished_line_names_violation_and_certainty():
    out = io.StringIO()
    record = {"evaluation": {"lhs": 1.5, "rhs": 0.0, "violation": 1.5}, "certificate": {"ratio": 9.9e10}}
    Progress(out, total=1).finished("b.as-stated", _result("refuted", 4, record), None)
    assert "b.as-stated: refuted, 4 cases, violation 1.5 (lhs 1.5 against bound 0), certainty ratio 9.9e+10" in out.getvalue()
    assert "margin" not in out.getvalue()


def test_live_display_shows_running_claims_with_their_case_counts():
    out = io.StringIO()
    p = Progress(out, total=3, live=True)
    p.message("kpverify audit: 3 claims")
    p.started("a.as-stated")
    p.cases("a.as-stated", 17)
    p.cases("b.repaired", 4)  # a claim seen first through its ticks
    time.sleep(0.5)  # at least one refresh of the display
    assert p.running == {"a.as-stated": 17, "b.repaired": 4}
    p.finished("a.as-stated", _result(cases=20), None)
    p.cases("a.as-stated", 21)  # a late tick of a finished claim is ignored
    assert "a.as-stated" not in p.running
    p.close()
    text = out.getvalue()
    assert ESC in text
    plain = _plain(text)
    assert re.search(r"a\.as-stated\s+17 cases", plain) and re.search(r"b\.repaired\s+4 cases", plain)
    assert "0/3 done" in plain and "[1/3] a.as-stated: holds, 20 cases, 0.2 s" in plain
    assert "kpverify audit: 3 claims" in plain


def _ticking(folder, key, n):
    ticks = FileTicks(folder, key, interval=0.0)
    for i in range(1, n + 1):
        ticks(i)
        time.sleep(0.01)
    return os.getpid()


class _Seen:
    def __init__(self):
        self.counts = {}

    def cases(self, key, n):
        self.counts[key] = max(n, self.counts.get(key, 0))


def test_ticks_reach_the_parent_from_worker_processes():
    keys = ["x.as-stated", "y.repaired", "odd key/with slash"]
    seen = _Seen()
    with TickReader(seen, keys, interval=0.02) as reader, ProcessExecutor(2) as ex:
        pids = [pid for _, pid in ex.imap_unordered(_ticking, [(reader.folder, k, 30) for k in keys])]
        reader.poll()
        folder = reader.folder
    assert os.getpid() not in pids  # the counts came from other processes
    assert seen.counts == {k: 30 for k in keys}
    assert tick_name("odd key/with slash").startswith("claim-")
    assert not os.path.exists(folder)  # the reader removes its folder


# --------------------------------------------------------------------------- sweep and figures


def test_sweep_progress_lines_and_live_bar():
    out = io.StringIO()
    p = SweepProgress(out, interval=0.0)
    p(1, 4)
    p(4, 4)
    assert out.getvalue().splitlines()[0].startswith("kpverify sweep: [1/4 points]") and ESC not in out.getvalue()
    live = io.StringIO()
    p = SweepProgress(live, live=True)
    p(2, 4)
    p(4, 4)
    p.close()
    assert ESC in live.getvalue() and "4/4" in _plain(live.getvalue())


def test_figures_progress_counts_every_case():
    seen = []
    compute_figures(quick=True, progress=lambda done, total, label: seen.append((done, total, label)))
    assert [d for d, _, _ in seen] == list(range(1, figure_steps(True) + 1))
    assert {t for _, t, _ in seen} == {figure_steps(True)}
    assert seen[0][2] == "Fig. 3, K = 10" and seen[-1][2] == "Fig. 5 slopes"
    out = io.StringIO()
    with FiguresProgress(out, quick=True) as progress:
        for step in seen:
            progress(*step)
    lines = out.getvalue().splitlines()
    assert lines[0] == f"kpverify figures [1/{figure_steps(True)}] Fig. 3, K = 10" and len(lines) == len(seen)
    assert ESC not in out.getvalue()


# --------------------------------------------------------------------------- the CLI in and out of a terminal


def _in_pty(args, timeout=240.0) -> tuple[int, str]:
    """Run ``args`` with stdin/stdout/stderr on a pseudo terminal; (exit code, everything it wrote)."""
    import pty

    pid, fd = pty.fork()
    if pid == 0:  # the child
        os.environ["COLUMNS"] = "160"
        try:
            os.execvp(args[0], args)
        finally:
            os._exit(127)
    chunks, deadline = [], time.monotonic() + timeout
    while time.monotonic() < deadline:
        ready, _, _ = select.select([fd], [], [], 1.0)
        if not ready:
            continue
        try:
            data = os.read(fd, 65536)
        except OSError:  # EIO: the child closed the terminal
            break
        if not data:
            break
        chunks.append(data)
    _, status = os.waitpid(pid, 0)
    os.close(fd)
    return os.waitstatus_to_exitcode(status), b"".join(chunks).decode("utf-8", "replace")


#: two claims that take about 2 s each whatever the machine's speed (a fixed sleep per case), so that
#: their workers' counts show on the live display before they finish
SLOW_CLAIMS = '''
import time
from hypothesis import strategies as st
from kpverify.claims.base import Claim, Evaluation


class Sleepy(Claim):
    variant = "as-stated"
    statement = "x <= 1 for x in [0, 1]"

    def cases(self):
        return st.floats(0.0, 1.0)

    def evaluate(self, case, method="reference"):
        time.sleep(0.07)
        return Evaluation(float(case), 1.0)

    def violated_hypotheses(self, case):
        return []


class SleepyA(Sleepy):
    id = "sleepy-a"


class SleepyB(Sleepy):
    id = "sleepy-b"


CLAIMS = [SleepyA(), SleepyB()]
'''


def test_audit_with_workers_in_a_terminal_shows_live_case_counts(tmp_path):
    claims_file = tmp_path / "sleepy_claims.py"
    claims_file.write_text(SLOW_CLAIMS)
    keys = ["sleepy-a.as-stated", "sleepy-b.as-stated"]
    rc, text = _in_pty(CLI + ["audit", "--profile", "quick", "--claims-file", str(claims_file), "--workers", "2",
                              "--executor", "processes", "--out", str(tmp_path / "out")])
    assert rc == 0, text
    assert ESC in text
    plain = _plain(text)
    # a running claim's count, as its worker reported it (a finished line reads "key: verdict, N cases")
    live = [k for k in keys if re.search(re.escape(k) + r"\s+[1-9]\d* cases", plain)]
    assert live, plain[-3000:]
    assert re.search(r"\d/2 done", plain)
    for k in keys:
        assert f"] {k}: holds" in plain
    assert "Traceback" not in plain


def test_audit_with_workers_off_a_terminal_prints_a_line_per_claim(tmp_path):
    proc = subprocess.run(CLI + ["audit", "--profile", "quick", "--claims", *FAST, "--workers", "2", "--executor",
                                 "processes", "--out", str(tmp_path / "out")], capture_output=True, text=True,
                          timeout=240, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stderr
    assert ESC not in proc.stderr and ESC not in proc.stdout
    done = [line for line in proc.stderr.splitlines() if re.match(r"\[\d/2\] ", line)]
    assert len(done) == 2 and all(" cases" in line for line in done)


@pytest.mark.parametrize("terminal", [True, False])
def test_sweep_progress_in_and_off_a_terminal(tmp_path, terminal):
    args = CLI + ["sweep", "--hz", "1,10", "--K", "10", "--A", "1", "--out", str(tmp_path / "sweep")]
    if terminal:
        rc, text = _in_pty(args)
        assert rc == 0, text
        assert ESC in text and "2/2" in _plain(text)
    else:
        proc = subprocess.run(args, capture_output=True, text=True, timeout=240, stdin=subprocess.DEVNULL)
        assert proc.returncode == 0, proc.stderr
        assert ESC not in proc.stderr and "kpverify sweep: [2/2 points]" in proc.stderr
