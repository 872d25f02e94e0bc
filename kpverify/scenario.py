"""Scenarios: a fully specified Cauchy problem (1/K) u' + H(u) = r, u(0) = u0, H(u)(0) = w0.

A scenario is what a counterexample file stores so that any independent solver
can reproduce it: the operator and its curves, the input signal, K, the initial
state(s) and the horizon.  Two-solution claims carry a second initial state.
JSON schema: ``kpverify/schemas/scenario.schema.json`` (``SCHEMA_VERSION``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import KpverifyError, ParameterError, ParameterTypeError, prefixed, renamed
from .validation import finite_array, finite_float, known_fields

SCHEMA_VERSION = 1
#: The fields of a scenario file and of its initial states (anything else is an error, not ignored).
SCENARIO_FIELDS = ("schema", "schema_version", "operator", "signal", "K", "initial", "t_end", "second", "note")
STATE_FIELDS = ("u0", "w0")
SCHEMA_DIR = Path(__file__).parent / "schemas"


def _state_to_json(w0):
    if w0 is None:
        return None
    arr = np.asarray(w0, dtype=float)
    return float(arr) if arr.ndim == 0 else arr.tolist()


def _state_from_json(name: str, value):
    if value is None:
        return None
    if isinstance(value, (list, tuple)):
        return finite_array(name, value)
    return finite_float(name, value)


def _as_field(exc, name: str):
    """An operator's error about its initial state, naming the scenario field (``initial.w0``)."""
    param = getattr(exc, "parameter", "") or ""
    if param == "u0":
        return renamed(exc, f"{name}.u0")
    if param in ("w0", "s0", "state0"):
        return renamed(exc, f"{name}.w0")
    if param.startswith("state0["):
        return renamed(exc, f"{name}.w0{param[len('state0'):]}")
    return exc


@dataclass
class InitialState:
    """u(0) and H's initial state (a scalar w0 for a generalized play, a vector for vector memory)."""

    u0: float
    w0: object = None

    def to_dict(self) -> dict:
        return {"u0": float(self.u0), "w0": _state_to_json(self.w0)}

    @classmethod
    def from_dict(cls, data: dict, name: str = "initial") -> "InitialState":
        if not isinstance(data, dict):
            raise ParameterTypeError(name, "an object with u0 and w0", data)
        known_fields(f"{name}.", data, STATE_FIELDS)
        if "u0" not in data:
            raise ParameterError(f"{name}.u0", "a number (missing)")
        return cls(finite_float(f"{name}.u0", data["u0"]), _state_from_json(f"{name}.w0", data.get("w0")))


@dataclass
class Scenario:
    """One Cauchy problem, or two sharing operator, input and K (``second`` is then set)."""

    operator: dict
    signal: dict
    K: float
    initial: InitialState
    t_end: float
    second: InitialState | None = None
    note: str = ""
    _built: tuple | None = field(default=None, repr=False, compare=False)

    def build(self):
        """(operator, signal) objects (cached)."""
        if self._built is None:
            from .operators import operator_from_dict
            from .signals import signal_from_dict

            op = operator_from_dict(self.operator)
            try:
                r = signal_from_dict(self.signal)
            except KpverifyError as exc:
                raise prefixed(exc, "signal") from None
            self._built = (op, r)
        return self._built

    def solve(self, which: int = 0, method: str = "reference", **kw):
        """Solve for the first (which=0) or second (which=1) initial state."""
        from .solvers import solve

        op, r = self.build()
        init = self.initial if which == 0 else self.second
        if init is None:
            raise ParameterError("which", "0 (this scenario has a single initial state)", which)
        try:
            return solve(op, r, K=self.K, u0=init.u0, w0=init.w0, t_end=self.t_end, method=method, **kw)
        except KpverifyError as exc:
            if getattr(exc, "parameter", None) == "omega":  # the signal's limit, met over the horizon
                raise prefixed(exc, "signal") from None
            raise

    def to_dict(self) -> dict:
        out = {
            "schema": "kpverify.scenario",
            "schema_version": SCHEMA_VERSION,
            "operator": self.operator,
            "signal": self.signal,
            "K": float(self.K),
            "initial": self.initial.to_dict(),
            "t_end": float(self.t_end),
            "second": self.second.to_dict() if self.second is not None else None,
        }
        if self.note:
            out["note"] = self.note
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "Scenario":
        if not isinstance(data, dict):
            raise ParameterTypeError("scenario", "a JSON object", data)
        known_fields("", data, SCENARIO_FIELDS)
        if "schema" in data and data["schema"] != "kpverify.scenario":
            raise ParameterError("schema", "'kpverify.scenario'", data["schema"])
        if "schema_version" not in data:
            raise ParameterError("schema_version", f"{SCHEMA_VERSION} (missing field)")
        version = data["schema_version"]
        if isinstance(version, bool) or version != SCHEMA_VERSION:
            raise ParameterError("schema_version", f"{SCHEMA_VERSION}", version)
        for key in ("operator", "signal", "K", "initial", "t_end"):
            if key not in data:
                raise ParameterError(f"scenario.{key}", "a value (missing field)")
        for key in ("operator", "signal"):
            if not isinstance(data[key], dict):
                raise ParameterTypeError(f"scenario.{key}", "an object", data[key])
        sc = cls(
            operator=data["operator"],
            signal=data["signal"],
            K=finite_float("K", data["K"], positive=True),
            initial=InitialState.from_dict(data["initial"], "initial"),
            t_end=finite_float("t_end", data["t_end"], positive=True),
            second=InitialState.from_dict(data["second"], "second") if data.get("second") is not None else None,
            note=data.get("note") or "",
        )
        if not isinstance(sc.note, str):
            raise ParameterTypeError("note", "a string", sc.note)
        op, _ = sc.build()  # validates operator and signal now
        for name, init in (("initial", sc.initial), ("second", sc.second)):
            if init is None:
                continue
            try:  # w0 against the operator (its shape; its admissible interval for a strict operator)
                state = op.initial_state(init.u0, init.w0)
            except KpverifyError as exc:
                raise _as_field(exc, name) from None
            if isinstance(init.w0, np.ndarray) and np.ndim(state) == 0:
                raise ParameterTypeError(f"{name}.w0", "a number (this operator's memory is a scalar)",
                                         f"a list of {init.w0.size}")
        return sc

    @classmethod
    def make(cls, op, r, *, K, u0, w0=None, t_end, second=None, note="") -> "Scenario":
        def canonical(u, w):  # a one-element array for a scalar memory is written as the number it is
            if w is not None and np.ndim(w) and np.ndim(op.initial_state(u, None)) == 0 and np.size(w) == 1:
                return float(np.asarray(w, dtype=float).reshape(()))
            return w

        w0 = canonical(u0, w0)
        if second is not None:
            second = (second[0], canonical(second[0], second[1]))
        sc = cls(op.to_dict(), r.to_dict(), float(K), InitialState(float(u0), w0), float(t_end),
                 InitialState(*second) if second is not None else None, note)
        sc._built = (op, r)
        return sc
