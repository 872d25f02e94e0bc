"""Solvers for the Cauchy problem (1/K) du/dt + H(u)(t) = r(t), u(0) = u0, H(u)(0) = w0 (eq. (1))."""

from .solution import ERROR_KINDS, Event, Solution
from .solve import METHODS, solve

__all__ = ["solve", "Solution", "Event", "METHODS", "ERROR_KINDS"]
