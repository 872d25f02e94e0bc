"""kpverify.executors: serial, fork pool and dask give the same results; failures, bad inputs, interruption.

The dask tests share one LocalCluster on 127.0.0.1 (2 worker processes); they are skipped when
dask.distributed is not installed (the ``test`` extra installs it).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from kpverify.errors import ParameterError
from kpverify.executors import (DASK_MISSING, SCHEDULER_EXPECTED, ProcessExecutor, SerialExecutor, TaskFailure,
                                chunk_size, make_executor, modules_to_ship)

try:
    import psutil
except ImportError:  # pragma: no cover - psutil comes with distributed
    psutil = None


def _square(x):
    if x == 3:
        raise ValueError("three is not allowed\nsecond line")
    return x * x


def _add(a, b):
    return a + b


def _die(x):
    if x == 1:
        os.kill(os.getpid(), signal.SIGKILL)
    return x


def _sleep(seconds):
    time.sleep(seconds)
    return seconds


def _alive(pid) -> bool:
    if psutil is None:
        try:
            os.kill(pid, 0)
        except OSError:
            return False
        return True
    try:
        return psutil.Process(pid).status() not in (psutil.STATUS_ZOMBIE, psutil.STATUS_DEAD)
    except psutil.NoSuchProcess:
        return False


def _wait_dead(pids, timeout=10.0) -> list:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        alive = [p for p in pids if _alive(p)]
        if not alive:
            return []
        time.sleep(0.05)
    return [p for p in pids if _alive(p)]


def _plain(results):
    return {i: (("failure", v.summary) if isinstance(v, TaskFailure) else v) for i, v in results}


ITEMS = list(range(8))
EXPECTED = {i: (("failure", "ValueError: three is not allowed") if i == 3 else i * i) for i in ITEMS}


@pytest.fixture(scope="module")
def dask_executor():
    pytest.importorskip("distributed")
    ex = make_executor(2, kind="dask")
    yield ex
    ex.close()


# --------------------------------------------------------------------------- serial and fork pool (before any dask)


def test_serial_results_and_failures():
    with make_executor(1) as ex:
        assert isinstance(ex, SerialExecutor) and ex.kind == "serial" and ex.workers == 1
        got = list(ex.imap_unordered(_square, ITEMS))
        assert [i for i, _ in got] == ITEMS  # in order
        assert _plain(got) == EXPECTED
        fail = dict(got)[3]
        assert "_square" in fail.traceback and "ValueError" in fail.traceback
        assert dict(ex.imap_unordered(_add, [(1, 2), (3, 4)])) == {0: 3, 1: 7}  # tuples are argument lists


def test_process_pool_same_results_and_reuse():
    with make_executor(2, kind="processes") as ex:
        assert isinstance(ex, ProcessExecutor) and ex.workers == 2 and "2 local worker processes" in ex.description
        assert _plain(ex.imap_unordered(_square, ITEMS)) == EXPECTED
        fail = dict(ex.imap_unordered(_square, [3]))[0]
        assert isinstance(fail, TaskFailure) and "_square" in fail.traceback
        assert dict(ex.imap_unordered(_add, [(1, 2), (3, 4)])) == {0: 3, 1: 7}
        pids = [p.pid for p in ex.processes()]
        assert len(pids) == 2
    assert _wait_dead(pids) == []  # close() ends the workers


def test_process_pool_dead_worker_fails_only_its_task():
    with ProcessExecutor(2) as ex:
        got = dict(ex.imap_unordered(_die, range(6)))
        assert {i: v for i, v in got.items() if i != 1} == {0: 0, 2: 2, 3: 3, 4: 4, 5: 5}
        assert isinstance(got[1], TaskFailure) and "died" in got[1].summary and "signal 9" in got[1].summary
        assert dict(ex.imap_unordered(_square, [2])) == {0: 4}  # the pool goes on with a replacement worker


@pytest.mark.slow
def test_process_pool_closing_the_generator_stops_the_workers():
    ex = ProcessExecutor(2)
    gen = ex.imap_unordered(_sleep, [0.0, 300.0, 300.0, 300.0])
    t0 = time.monotonic()
    assert next(gen) == (0, 0.0)
    pids = [p.pid for p in ex.processes()]
    assert len(pids) == 2 and all(_alive(p) for p in pids)
    gen.close()
    assert _wait_dead(pids, 30.0) == []
    assert time.monotonic() - t0 < 120  # not a timing test: the workers' tasks would sleep 300 s
    ex.close()
    ex.close()  # idempotent


def test_process_pool_unpicklable_item_fails_its_task_only():
    with ProcessExecutor(2) as ex:
        got = dict(ex.imap_unordered(_square, [2, (lambda: 1), 4]))
        assert got[0] == 4 and got[2] == 16
        assert isinstance(got[1], TaskFailure) and "could not be sent" in got[1].summary


_SCRIPT = textwrap.dedent("""
    import os, sys, time
    sys.path.insert(0, {tests!r})
    from test_executors import _sleep
    from kpverify.executors import make_executor


    def main(kind):
        ex = make_executor(2, kind=kind)
        pids = [p if isinstance(p, int) else p.pid for p in ex.processes()]
        gen = ex.imap_unordered(_sleep, [0.0, 0.0, 60.0, 60.0, 60.0])
        try:
            for i, v in gen:
                if kind == "processes":
                    pids = [p.pid for p in ex.processes()]
                print("RESULT", i, flush=True)
                print("PIDS", *pids, flush=True)
        except KeyboardInterrupt:
            print("INTERRUPTED", flush=True)
            return 130
        return 0


    if __name__ == "__main__":  # dask's worker processes are spawned: they import this file
        import signal
        # as under a terminal: Ctrl-C raises KeyboardInterrupt (a shell running us in the background,
        # as a CI runner may, starts us with SIGINT ignored, and Python then keeps it ignored)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        sys.exit(main(sys.argv[1]))
""")


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["processes", "dask"])
def test_ctrl_c_to_the_process_group_stops_the_workers(tmp_path, kind):
    """SIGINT to the whole process group (a terminal's Ctrl-C): workers ignore it, the parent stops them."""
    if kind == "dask":
        pytest.importorskip("distributed")
    script = tmp_path / "interrupt.py"
    script.write_text(_SCRIPT.format(tests=os.path.dirname(__file__)))
    proc = subprocess.Popen([sys.executable, str(script), kind], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    pids = []
    try:
        end = time.monotonic() + 60
        while time.monotonic() < end:
            line = proc.stdout.readline()
            if line.startswith("PIDS"):
                pids = [int(p) for p in line.split()[1:]]
                break
            if not line and proc.poll() is not None:
                break
        assert len(pids) == 2, proc.stderr.read()
        time.sleep(0.5)  # the 60 s tasks are running
        os.killpg(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "INTERRUPTED" in out
    assert "KeyboardInterrupt" not in err  # the workers ignored SIGINT: no traceback of theirs
    assert _wait_dead(pids, 10.0) == []


@pytest.mark.slow
def test_parent_killed_idle_workers_exit(tmp_path):
    script = tmp_path / "orphan.py"
    script.write_text(textwrap.dedent("""
        import os, signal, sys
        from kpverify.executors import ProcessExecutor
        ex = ProcessExecutor(2)
        list(ex.imap_unordered(abs, [-1, -2]))
        print(*[p.pid for p in ex.processes()], flush=True)
        os.kill(os.getpid(), signal.SIGKILL)
    """))
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=60)
    pids = [int(p) for p in proc.stdout.split()]
    assert len(pids) == 2
    assert _wait_dead(pids, 10.0) == []  # EOF on their pipe: no orphans left waiting


# --------------------------------------------------------------------------- bad inputs


@pytest.mark.parametrize("workers", [0, -1, True, 1.5, "2", None])
def test_bad_workers(workers):
    with pytest.raises(ParameterError) as ei:
        make_executor(workers)
    assert ei.value.parameter == "workers"


def test_bad_kind_and_scheduler_strings():
    with pytest.raises(ParameterError) as ei:
        make_executor(2, kind="threads")
    assert ei.value.parameter == "kind"
    for bad in ("", "   ", 5):
        with pytest.raises(ParameterError) as ei:
            make_executor(scheduler=bad)
        assert ei.value.parameter == "scheduler"
    with pytest.raises(ParameterError) as ei:
        make_executor(2, scheduler="tcp://127.0.0.1:8786", kind="processes")
    assert ei.value.parameter == "scheduler"


def test_auto_picks_the_fork_pool_locally_and_dask_only_when_asked(monkeypatch):
    """A LocalCluster costs seconds of start-up (docs/executors.md): auto never starts one."""
    import kpverify.executors.choose as ex_mod

    started = []
    monkeypatch.setattr(ex_mod, "distributed_available", lambda: True)
    monkeypatch.setattr(ex_mod, "DaskExecutor", lambda workers, scheduler: started.append((workers, scheduler)) or "dask")
    with make_executor(2) as ex:
        assert ex.kind == "processes" and isinstance(ex, ProcessExecutor)
        assert sorted(v for _, v in ex.imap_unordered(_add, [(1, 2), (3, 4)])) == [3, 7]
    assert isinstance(make_executor(1), SerialExecutor) and not started
    assert make_executor(2, kind="dask") == "dask"
    assert make_executor(3, scheduler="tcp://127.0.0.1:8786") == "dask"
    assert started == [(2, None), (3, "tcp://127.0.0.1:8786")]


def test_without_distributed(monkeypatch):
    import kpverify.executors.choose as ex_mod

    monkeypatch.setattr(ex_mod, "distributed_available", lambda: False)
    with make_executor(2) as ex:  # auto: the fork pool, with or without dask
        assert ex.kind == "processes"
    with pytest.raises(ParameterError) as ei:
        make_executor(2, kind="dask")
    assert ei.value.parameter == "workers" and ei.value.expected == DASK_MISSING
    with pytest.raises(ParameterError) as ei:
        make_executor(scheduler="tcp://127.0.0.1:8786")
    assert ei.value.parameter == "scheduler" and "pip install '.[distributed]'" in str(ei.value)


def test_unreachable_scheduler(monkeypatch):
    pytest.importorskip("distributed")
    import socket

    import kpverify.executors.dask_cluster as ex_mod

    with socket.socket() as s:  # a free loopback port: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    monkeypatch.setattr(ex_mod, "CONNECT_TIMEOUT_S", 1.0)
    for addr in (f"tcp://127.0.0.1:{port}", "not-an-address"):
        t0 = time.monotonic()
        with pytest.raises(ParameterError) as ei:
            make_executor(scheduler=addr)
        assert ei.value.parameter == "scheduler" and ei.value.expected == SCHEDULER_EXPECTED
        assert addr in str(ei.value)
        assert time.monotonic() - t0 < 8


def test_a_port_that_is_not_a_scheduler(monkeypatch):
    """A listening socket that never answers: the Client times out; the failed Client does not linger."""
    pytest.importorskip("distributed")
    import gc
    import socket

    import kpverify.executors.dask_cluster as ex_mod

    import distributed

    def clients():
        return {id(o) for o in gc.get_objects() if isinstance(o, distributed.Client)}

    monkeypatch.setattr(ex_mod, "CONNECT_TIMEOUT_S", 1.0)
    before = clients()
    with socket.socket() as srv:
        srv.bind(("127.0.0.1", 0))
        srv.listen(5)
        addr = f"tcp://127.0.0.1:{srv.getsockname()[1]}"
        with pytest.raises(ParameterError) as ei:
            make_executor(scheduler=addr)
    assert ei.value.parameter == "scheduler" and addr in str(ei.value)
    gc.collect()
    # no half-built Client is left: its __del__ would wait 2 x timeout on a dead loop (checked by object, not
    # by a clock: the machines are shared)
    assert not clients() - before


@pytest.mark.slow
def test_a_server_that_answers_garbage_is_named_plainly():
    """Something else answering (an 8-byte length prefix of ~2**61): one plain reason, no 'Unable to allocate'."""
    pytest.importorskip("distributed")
    import socket
    import threading

    from kpverify.executors.dask_connect import probe

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(5)
    addr = f"tcp://127.0.0.1:{srv.getsockname()[1]}"

    def answer():
        for _ in range(3):
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            with conn:
                conn.sendall(b"\x3f" * 64)

    threading.Thread(target=answer, daemon=True).start()
    try:
        with pytest.raises(ParameterError) as ei:
            probe(addr, 2.0)
    finally:
        srv.close()
    why = str(ei.value)
    assert ei.value.parameter == "scheduler" and "not a dask scheduler" in why, why
    assert "allocate" not in why and "EiB" not in why, why


def test_chunk_size():
    assert chunk_size(100, 2) == 13  # 8 tasks: 4 per worker
    assert chunk_size(100, 2, cap=5) == 5
    assert chunk_size(3, 4) == 1
    assert chunk_size(0, 2) == 1


def test_modules_to_ship_skips_installed_and_kpverify(tmp_path, monkeypatch):
    import importlib

    import numpy as np

    from kpverify.signals import Sine

    (tmp_path / "my_user_claims_mod.py").write_text("class C:\n    pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    mod = importlib.import_module("my_user_claims_mod")
    try:
        found = modules_to_ship([_square, (mod.C(), {"a": 1}, 3), np.float64(1.0), Sine(0, 1, 1), (os.path.join,)])
        names = [m.__name__ for m in found]
        assert "my_user_claims_mod" in names and "test_executors" in names
        assert not any(n.startswith(("kpverify", "numpy", "os", "posixpath")) for n in names)
    finally:
        sys.modules.pop("my_user_claims_mod", None)


# --------------------------------------------------------------------------- dask (one LocalCluster on loopback)


@pytest.mark.slow
def test_dask_local_cluster_same_results(dask_executor):
    ex = dask_executor
    assert ex.kind == "dask" and ex.workers == 2 and "127.0.0.1" in ex.description
    assert ex.cluster is not None and ex.cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    assert len(ex.processes()) == 2
    with make_executor(1) as serial:
        ref = _plain(serial.imap_unordered(_square, ITEMS))
    assert _plain(ex.imap_unordered(_square, ITEMS)) == ref == EXPECTED
    assert dict(ex.imap_unordered(_add, [(1, 2), (3, 4)])) == {0: 3, 1: 7}
    fail = dict(ex.imap_unordered(_square, [3]))[0]
    assert isinstance(fail, TaskFailure) and fail.summary.startswith("ValueError: three") and "_square" in fail.traceback


@pytest.mark.slow
def test_dask_item_the_workers_cannot_unpickle_fails_its_task_not_the_run(dask_executor, tmp_path, monkeypatch):
    """A class from a module the workers cannot import, not shipped by value: the task fails (it used to
    kill the workers' connections inside dask's comm layer and hang the run)."""
    import importlib.util

    import kpverify.executors.dask_cluster as executors

    (tmp_path / "only_here.py").write_text("class Thing:\n    def __init__(self, v):\n        self.v = v\n")
    spec = importlib.util.spec_from_file_location("kpverify_test_only_here_mod", tmp_path / "only_here.py")
    mod = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, "kpverify_test_only_here_mod", mod)
    spec.loader.exec_module(mod)
    monkeypatch.setattr(executors, "modules_to_ship", lambda objects: [])
    got = dict(dask_executor.imap_unordered(repr, [(mod.Thing(1),), (2,)]))
    assert isinstance(got[0], TaskFailure) and "kpverify_test_only_here_mod" in got[0].summary
    assert got[1] == "2"
    assert _plain(dask_executor.imap_unordered(_square, ITEMS)) == EXPECTED  # the cluster is still usable


@pytest.mark.slow
def test_dask_connects_to_a_scheduler_address(dask_executor):
    """``--scheduler ADDRESS``: a second client on the running cluster's scheduler."""
    addr = dask_executor.cluster.scheduler_address
    with make_executor(scheduler=addr) as ex:
        assert ex.kind == "dask" and ex.cluster is None and ex.workers == 2 and addr in ex.description
        assert _plain(ex.imap_unordered(_square, ITEMS)) == EXPECTED
    assert dask_executor.cluster.status.name == "running"  # closing that client leaves the cluster alone


@pytest.mark.slow
def test_dask_closing_the_generator_closes_its_cluster():
    pytest.importorskip("distributed")
    ex = make_executor(2, kind="dask")
    pids = ex.processes()
    assert len(pids) == 2
    gen = ex.imap_unordered(_sleep, [0.0, 300.0, 300.0, 300.0])
    assert next(gen)[1] == 0.0
    t0 = time.monotonic()
    gen.close()
    assert time.monotonic() - t0 < 120  # not a timing test: the workers' tasks would sleep 300 s
    assert ex.client is None and ex.cluster is None
    assert _wait_dead(pids, 10.0) == []
    ex.close()
