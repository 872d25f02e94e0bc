"""A dask scheduler address checked before a ``distributed.Client`` exists (:func:`probe`: it parses,
takes a TCP connection and answers dask's ``identity`` call), and a Client whose constructor
failed disarmed (:func:`disarm_failed_client`)."""

from __future__ import annotations

import contextlib

from ..errors import ParameterError

SCHEDULER_EXPECTED = "a reachable dask scheduler address such as tcp://host:8786"


def probe(address: str, timeout: float) -> None:
    """ParameterError naming ``scheduler`` unless ``address`` parses and (tcp/tls/ws) takes a connection.

    A ``distributed.Client`` whose constructor fails can still try to close itself at interpreter exit
    (a traceback and a 20 s wait), so the usual failures are caught here, before one exists.
    """
    import socket

    from distributed.comm import get_address_host_port, parse_address

    try:
        scheme, _ = parse_address(address)
        host, port = get_address_host_port(address)
    except Exception as exc:  # noqa: BLE001 - unknown scheme, no port, ...
        raise ParameterError("scheduler", SCHEDULER_EXPECTED, f"{address} ({str(exc).splitlines()[0]})") from None
    if scheme in ("tcp", "tls", "ws", "wss"):
        try:
            socket.create_connection((host, port), timeout=timeout).close()
        except OSError as exc:
            why = "timed out" if isinstance(exc, TimeoutError) else (exc.strerror or str(exc) or type(exc).__name__)
            raise ParameterError("scheduler", SCHEDULER_EXPECTED, f"{address} (cannot connect: {why})") from None
    if scheme == "tcp":  # something listens: is it a scheduler? (a Client would wait forever on a silent port)
        why = _identify(address, timeout)
        if why:
            raise ParameterError("scheduler", SCHEDULER_EXPECTED, f"{address} ({why})")


def _identify(address: str, timeout: float) -> str | None:
    """None if the scheduler at ``address`` answers dask's ``identity`` within ``timeout`` s, else why not."""
    import asyncio
    from concurrent.futures import ThreadPoolExecutor

    from distributed.comm import connect

    async def ask():
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    def run():
        return asyncio.run(asyncio.wait_for(ask(), timeout))

    pool = ThreadPoolExecutor(1, thread_name_prefix="kpverify-probe")  # own thread: no clash with a running loop
    try:
        answer = pool.submit(run).result(timeout + 5)
    except Exception as exc:  # noqa: BLE001 - timed out, garbage, closed
        text = str(exc).splitlines()[0] if str(exc) else ""
        if isinstance(exc, TimeoutError) or "Timeout" in type(exc).__name__:
            return f"no answer from a dask scheduler within {timeout:g} s"
        if isinstance(exc, (MemoryError, OverflowError, ValueError, EOFError)):
            # dask's framing read a length prefix out of bytes that were not a dask message
            return "not a dask scheduler: something else answers there (its reply is not a dask message)"
        return f"not a dask scheduler: {type(exc).__name__}{': ' + text if text else ''}"
    finally:
        pool.shutdown(wait=False)
    if not isinstance(answer, dict) or answer.get("type") != "Scheduler":
        return f"not a dask scheduler: it answered {str(answer)[:60]!r}"
    return None


def disarm_failed_client(exc: BaseException, client_cls) -> None:
    """A Client whose constructor raised closes itself again when collected -- on a loop that no longer
    runs: a 2 x timeout wait and a traceback at exit.  Find it in the traceback, stop its loop, mark it closed."""
    tb = exc.__traceback__
    seen = set()
    while tb is not None:
        obj = tb.tb_frame.f_locals.get("self")
        if isinstance(obj, client_cls) and id(obj) not in seen:
            seen.add(id(obj))
            with contextlib.suppress(Exception):
                obj.status = "closed"
            with contextlib.suppress(Exception):
                obj._loop_runner.stop()
        tb = tb.tb_next
