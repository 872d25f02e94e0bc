"""The theorem audit (``kpverify audit``): run every claim, write the report and the counterexamples.

The engine (``engine.run_claim``) decides every verdict; this package runs the claims and writes:

* ``audit.md``: summary table, then one section per claim (``report.render_audit``);
* ``audit.json``: the machine-readable results (``document``; timings only under keys named
  ``timing``, run settings that do not change results under ``run``; ``strip_timing`` drops both);
* ``counterexamples/<id>.<variant>.{json,rrd,png}`` for each certified counterexample, and
  ``<id>.<variant>.candidate.*`` for a violation the certification did not confirm (``artifacts``).

Modules: ``running`` (claims, seeds), ``progress`` (stderr), ``artifacts`` (counterexample files),
``document`` (audit.json, resuming), ``campaign`` (``run_audit``), ``environment``, ``check`` (``--check``).
"""

from .campaign import PUBLIC_PROFILES, AuditOutcome, check_out_dir, check_workers, profile_settings, run_audit
from .document import AUDIT_SCHEMA, AUDIT_SCHEMA_VERSION, NON_RESULT_KEYS, ResumeState, load_resume, strip_timing
from .progress import Progress
from .running import ClaimRun, claim_seed, run_claims, run_one

__all__ = [
    "AUDIT_SCHEMA", "AUDIT_SCHEMA_VERSION", "NON_RESULT_KEYS", "PUBLIC_PROFILES", "AuditOutcome", "ClaimRun",
    "Progress", "ResumeState", "check_out_dir", "check_workers", "claim_seed", "load_resume", "profile_settings",
    "run_audit", "run_claims", "run_one", "strip_timing",
]
