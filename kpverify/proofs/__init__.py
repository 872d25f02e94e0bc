"""Proof-carrying refutations: rigorous Arb-ball checks of counterexamples (arXiv:2603.03891, issue #15).

``prove_counterexample(data, precision=128) -> ProofResult``; the method is in docs/proofs.md.
``register_claim(claim, obligation)`` adds a claim outside the built-in set (a test's or a user's).
Shares no code with the float solvers: its own play update, closed forms and event isolation.
"""

from .checker import (STATUSES, ProofResult, prove_counterexample, read_counterexample, register_claim,
                      unregister_claim)

__all__ = ["STATUSES", "ProofResult", "prove_counterexample", "read_counterexample", "register_claim",
           "unregister_claim"]
