"""How a claim's evaluation solves: the search's reference solve, the certifying one, the independent one.

A claim's ``evaluate(case, method)`` passes ``method`` on to this layer and never inspects it.
``REFERENCE`` is the search (cheap "budget" estimate), ``CERTIFIED_REFERENCE`` the reference solver
with the sensitivity estimate that certification promises, ``INDEPENDENT`` forward Euler with its
step-halving estimate (docs/solvers.md).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ParameterError
from ..solvers import solve


@dataclass(frozen=True)
class Method:
    """A way to solve: ``name`` "reference" or "independent"; ``estimate`` of the reference solver."""

    name: str
    estimate: str = "budget"

    def __str__(self) -> str:
        return self.name if self.name == "independent" or self.estimate == "budget" else f"{self.name}+{self.estimate}"

    @property
    def key(self) -> str:
        """The method's part of a memo key."""
        return str(self)


REFERENCE = Method("reference", "budget")
CERTIFIED_REFERENCE = Method("reference", "sensitivity")
INDEPENDENT = Method("independent", "step-halving")
#: the names a claim may be given in place of a Method
NAMES = {"reference": REFERENCE, "reference+sensitivity": CERTIFIED_REFERENCE, "independent": INDEPENDENT}


def as_method(method) -> Method:
    """A ``Method`` from a Method or one of the names in ``NAMES``."""
    if isinstance(method, Method):
        return method
    if isinstance(method, str) and method in NAMES:
        return NAMES[method]
    raise ParameterError("method", f"a kpverify.dynamics.Method or one of {tuple(NAMES)}", method)


def solve_with(method, op, r, *, K: float, u0: float, w0, t_end: float, euler_steps: int | None = None):
    """THE method dispatch: the reference solver with the method's estimate, or Euler with step halving.

    ``euler_steps``: ``max_steps`` of the independent method (its default otherwise).
    """
    m = as_method(method)
    if m.name == "reference":
        return solve(op, r, K=K, u0=u0, w0=w0, t_end=t_end, method="reference", error_estimate=m.estimate)
    kw = {} if euler_steps is None else {"max_steps": int(euler_steps)}
    return solve(op, r, K=K, u0=u0, w0=w0, t_end=t_end, method="euler-halving", **kw)
