"""One memo for the solution mathematics: ``WorkCache`` (hits charge their work) with one key recipe.

Hypothesis replays draws while shrinking and strategies share computations with evaluations, so
Poincare iterations, passages and steady states are memoised; the key is the canonical JSON of the
arguments (operators, signals and cases by ``to_dict``, methods by ``key``, arrays as lists).
"""

from __future__ import annotations

import json

import numpy as np

from ..work import WorkCache


def canonical(obj):
    """A JSON-able canonical form of a memo argument."""
    if obj is None or isinstance(obj, (bool, str, int)):
        return obj
    if isinstance(obj, float):
        return repr(obj)  # exact, and distinguishes nan/inf
    if isinstance(obj, (np.floating, np.integer)):
        return canonical(obj.item())
    if isinstance(obj, np.ndarray):
        return ["array", [canonical(v) for v in obj.ravel().tolist()], list(obj.shape)]
    if isinstance(obj, (list, tuple)):
        return [canonical(v) for v in obj]
    if isinstance(obj, dict):
        return {str(k): canonical(v) for k, v in obj.items()}
    key = getattr(obj, "key", None)
    if isinstance(key, str):
        return ["key", key]
    to_dict = getattr(obj, "to_dict", None)
    if callable(to_dict):
        return [type(obj).__name__, canonical(to_dict())]
    raise TypeError(f"no memo key for {type(obj).__name__}")


def memo_key(name: str, *args) -> str:
    """The key of computation ``name`` on ``args``."""
    return json.dumps([name, canonical(list(args))], sort_keys=True)


class Memo:
    """``Memo(name).get(compute, *args)``: ``compute(*args)`` once per distinct args, replayed with its charge."""

    #: every memo made, by name (``clear_all`` empties them: a cold start, e.g. before a timed run)
    _ALL: dict = {}

    def __init__(self, name: str, max_size: int = 4096):
        self.name = name
        self._cache = WorkCache(max_size=max_size)
        Memo._ALL[name] = self

    @classmethod
    def clear_all(cls) -> None:
        """Empty every memo of the process."""
        for memo in cls._ALL.values():
            memo.clear()

    def get(self, compute, *args):
        return self._cache.get(memo_key(self.name, *args), lambda: compute(*args))

    def clear(self) -> None:
        self._cache.clear()

    def __len__(self) -> int:
        return len(self._cache)
