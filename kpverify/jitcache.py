"""Where numba keeps the compiled kernels, keyed by their sources (imported only by the compiled modules).

numba's own cache checks only the source file of each compiled function, not of the functions it
calls: after an edit of ``signals/kernels.py`` a kernel of ``solvers/event_loop.py`` would be
loaded with the old closed forms inlined.  So the cache lives in a folder named by a hash of every
source the kernels compile (``KERNEL_SOURCES``): ``$NUMBA_CACHE_DIR/kpverify-<hash>`` when that
variable is set, else ``~/.cache/kpverify/numba/kpverify-<hash>`` (outside the checkout).
``njit`` is numba's, imported after the folder is set.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_ROOT = Path(__file__).resolve().parent
#: every module whose functions the compiled kernels compile (directly or as helpers)
KERNEL_SOURCES = (
    "jitcache.py", "signals/jit.py", "signals/kernels.py", "signals/doubledouble.py", "signals/intervals.py",
    "signals/program.py", "operators/program.py", "solvers/event_loop.py", "solvers/reference.py",
    "solvers/euler_kernel.py", "solvers/smooth_kernel.py", "solvers/views.py",
)


def source_hash() -> str:
    h = hashlib.sha256()
    for rel in KERNEL_SOURCES:
        path = _ROOT / rel
        h.update(rel.encode())
        h.update(path.read_bytes() if path.is_file() else b"")
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    base = os.environ.get("NUMBA_CACHE_DIR")
    root = Path(base) if base else Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "kpverify" / "numba"
    return root / f"kpverify-{source_hash()}"


def _configure():
    from numba.core import config

    config.CACHE_DIR = str(cache_dir())


_configure()
from numba import njit  # noqa: E402  (after the cache folder is set)

__all__ = ["KERNEL_SOURCES", "cache_dir", "njit", "source_hash"]
