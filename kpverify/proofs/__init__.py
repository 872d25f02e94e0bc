"""Proof-carrying refutations: rigorous Arb-ball checks of counterexamples (arXiv:2603.03891, issue #15).

``prove_counterexample(data, precision=128) -> ProofResult``; the method is in docs/proofs.md.
Shares no code with the float solvers: its own play update, closed forms and event isolation.
"""

from .checker import STATUSES, ProofResult, prove_counterexample, read_counterexample

__all__ = ["STATUSES", "ProofResult", "prove_counterexample", "read_counterexample"]
