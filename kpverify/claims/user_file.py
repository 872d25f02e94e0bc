"""Claims of the user's own, from a Python file (``kpverify audit --claims-file FILE.py``).

The file is imported as a module.  Its claims are the ``CLAIMS`` list (or dict) it defines,
or else one instance of every ``Claim`` subclass defined in it (instantiated without
arguments).  Anything that goes wrong is one ``ParameterError`` naming ``--claims-file``.
Each claim loaded gets a ``claims_file`` attribute: the path as given.
"""

from __future__ import annotations

import hashlib
import importlib.util
import sys
from pathlib import Path

from ..errors import ParameterError
from .base import Claim

PARAM = "claims_file"


def load_claims_file(path, *, param: str = PARAM) -> list[Claim]:
    """The claims defined in the Python file ``path`` (see the module docstring)."""
    p = Path(path)
    if not p.is_file():
        raise ParameterError(param, "an existing Python file defining Claim subclasses",
                             f"{p} ({'a folder' if p.is_dir() else 'no such file'})")
    name = "kpverify_user_claims_" + hashlib.sha1(str(p.resolve()).encode()).hexdigest()[:12]
    spec = importlib.util.spec_from_file_location(name, p)
    if spec is None or spec.loader is None:
        raise ParameterError(param, "a Python file (*.py)", str(p))
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # pickling by reference (fork workers) and by value (dask) find it
    try:
        spec.loader.exec_module(module)
    except BaseException as exc:  # noqa: BLE001 - any failure of the user's file is bad input
        sys.modules.pop(name, None)
        if isinstance(exc, KeyboardInterrupt):
            raise
        where = ""
        text = (str(exc).strip().splitlines() or [""])[0]
        if isinstance(exc, SyntaxError):
            where = f" at line {exc.lineno}" if exc.lineno else ""
            text = exc.msg or text
        raise ParameterError(param, "a Python file that imports", f"{p}: {type(exc).__name__}{where}: {text}") from None
    claims = _collect(module, p, param)
    for c in claims:  # the report's replay command names the file again (``kpverify replay --claims-file``)
        c.claims_file = str(path)
    keys = [c.key for c in claims]
    dupes = sorted({k for k in keys if keys.count(k) > 1})
    if dupes:
        raise ParameterError(param, "claims with distinct id.variant keys", f"{p}: {', '.join(dupes)} repeated")
    return claims


def _collect(module, p: Path, param: str) -> list[Claim]:
    declared = getattr(module, "CLAIMS", None)
    if declared is not None:
        items = list(declared.values()) if isinstance(declared, dict) else list(declared)
        bad = [x for x in items if not isinstance(x, Claim)]
        if bad:
            raise ParameterError(param, "CLAIMS holding kpverify Claim instances", f"{p}: {bad[0]!r}")
        if not items:
            raise ParameterError(param, "a file defining at least one claim", f"{p}: CLAIMS is empty")
        return items
    classes = [v for v in vars(module).values()
               if isinstance(v, type) and issubclass(v, Claim) and v is not Claim and v.__module__ == module.__name__]
    if not classes:
        raise ParameterError(param, "a file defining Claim subclasses or a CLAIMS list", f"{p}: none found")
    out = []
    for cls in classes:
        try:
            out.append(cls())
        except Exception as exc:  # noqa: BLE001
            raise ParameterError(param, "Claim subclasses that take no constructor arguments",
                                 f"{p}: {cls.__name__}(): {type(exc).__name__}: {exc}") from None
    return out
