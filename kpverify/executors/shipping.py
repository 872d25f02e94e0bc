"""What a dask worker needs besides the tasks: modules imported at start (:data:`WARM_MODULES`) and the
user modules shipped by value (:func:`modules_to_ship`, e.g. a claims file the workers cannot import)."""

from __future__ import annotations

import contextlib
import inspect
import os
import sys

#: Imported on every dask worker when the executor starts (the fork pool inherits them from the parent), so the
#: first tasks do not pay the imports of the solver stack (about a second per worker).
WARM_MODULES = ("kpverify.solvers", "kpverify.figures", "scipy.optimize")


def warm_up(modules=WARM_MODULES) -> list:
    """Import ``modules`` in a dask worker; the names that failed."""
    import importlib

    failed = []
    for name in modules:
        try:
            importlib.import_module(name)
        except Exception:  # noqa: BLE001 - the tasks will report it
            failed.append(name)
    return failed


def _installed_locations() -> tuple[str, ...]:
    import sysconfig

    roots = {sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix}
    for key in ("stdlib", "platstdlib", "purelib", "platlib"):
        with contextlib.suppress(Exception):
            roots.add(sysconfig.get_paths()[key])
    return tuple(os.path.realpath(r) + os.sep for r in roots if r)


def modules_to_ship(objects) -> list:
    """Modules of ``objects`` (functions, classes, instances; one level into tuples, lists and dict values)
    that are not ``kpverify``, ``__main__`` (cloudpickle ships it by value anyway), builtins, or
    installed under this Python's prefix: the ones a remote worker may not be able to import."""
    roots = _installed_locations()
    found, seen = [], set()

    def visit(obj, depth):
        if depth < 1 and isinstance(obj, (tuple, list)):
            for o in obj:
                visit(o, depth + 1)
            return
        if depth < 1 and isinstance(obj, dict):
            for o in obj.values():
                visit(o, depth + 1)
            return
        if isinstance(obj, type) or inspect.isfunction(obj) or inspect.ismethod(obj) or inspect.isbuiltin(obj):
            name = getattr(obj, "__module__", None)
        else:
            name = type(obj).__module__
        if not name or name in seen:
            return
        seen.add(name)
        top = name.split(".")[0]
        if name == "__main__" or top in ("kpverify", "builtins") or top in sys.stdlib_module_names:
            return
        mod = sys.modules.get(name)
        path = getattr(mod, "__file__", None)
        if mod is None or not path:
            return
        if os.path.realpath(path).startswith(roots):
            return
        found.append(mod)

    for obj in objects:
        visit(obj, 0)
    return found
