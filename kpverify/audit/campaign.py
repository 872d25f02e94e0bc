"""``run_audit``: run the claims, and keep the report on disk current while they run.

The report is rewritten (atomically) when the audit starts, after every claim that
finishes and when it ends, so that an interruption -- Ctrl-C, SIGTERM, a crash, even
SIGKILL -- leaves a valid ``audit.json``/``audit.md`` marking the claims not yet run
as ``unfinished``, with every counterexample found so far saved beside it.
``run_audit(..., resume=load_resume(DIR))`` reuses the finished claims and runs the rest;
the result is the report an uninterrupted audit would have written (timings aside).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import engine
from ..errors import KpverifyError, ParameterError
from ..executors import check_workers
from ..io import writable_folder, write_bytes_atomic, write_json_atomic, write_text_atomic
from ..jsonvalues import encode
from ..report import ReportEntry, render_report, text_table
from .artifacts import replay_command, write_counterexample
from .document import Finished, ResumeState, build_doc, claim_entry, file_sha256, unfinished_result
from .environment import describe
from .progress import Progress
from .running import claim_seed, run_claims

#: Profiles offered on the command line (``engine.PROFILES`` may hold more, e.g. in tests).
PUBLIC_PROFILES = ("quick", "default", "thorough")


def profile_settings(profile: str) -> dict:
    if profile not in engine.PROFILES:
        shown = [p for p in PUBLIC_PROFILES if p in engine.PROFILES] or sorted(engine.PROFILES)
        raise ParameterError("profile", f"one of {shown}", profile)
    return dict(engine.PROFILES[profile])


def check_out_dir(out, param: str = "out") -> Path:
    """Create ``out`` (and its counterexamples folder) and check that it takes files ('' is refused)."""
    return writable_folder(out, param, subfolders=("counterexamples",))


def check_executor(workers, scheduler, executor) -> None:
    """Everything about where the claims run that can fail, checked before the report is first written:
    the executor kind, and the scheduler (a dask.distributed install, and a scheduler answering at it)."""
    from ..executors import CONNECT_TIMEOUT_S, DASK_MISSING, KINDS, check_scheduler, distributed_available

    scheduler = check_scheduler(scheduler)
    if executor not in KINDS:
        raise ParameterError("kind", f"one of {list(KINDS)}", executor)
    if scheduler is None:
        return
    if executor not in ("auto", "dask"):
        raise ParameterError("scheduler", f"no scheduler with the {executor!r} executor (only with dask)", scheduler)
    if not distributed_available():
        raise ParameterError("scheduler", DASK_MISSING, scheduler)
    from ..executors.dask_connect import probe

    probe(scheduler, CONNECT_TIMEOUT_S)


def _complete_report(out_dir: Path) -> dict:
    """The bytes of a complete report in ``out_dir`` ({} if there is none): put back if this run never starts."""
    try:
        from ..io import load_json

        if load_json(out_dir / "audit.json").get("status") != "complete":
            return {}
        return {name: (out_dir / name).read_bytes() for name in ("audit.json", "audit.md") if (out_dir / name).is_file()}
    except Exception:  # noqa: BLE001 - no report, or not one of ours: nothing to keep
        return {}


@dataclass
class AuditOutcome:
    doc: dict
    entries: list
    out: Path
    elapsed: float
    paths: dict = field(default_factory=dict)

    @property
    def refuted(self) -> int:
        return sum(1 for c in self.doc["claims"] if c["verdict"] == "refuted")

    @property
    def inconclusive(self) -> int:
        return sum(1 for c in self.doc["claims"] if c["verdict"] == "inconclusive")

    def table(self) -> str:
        return text_table(self.entries)


class _Report:
    """The report of one audit, rewritten on disk as claims finish."""

    def __init__(self, claims, out_dir: Path, label: str, *, profile, settings, seed, claims_file, run: dict):
        from .. import __version__

        self.claims, self.out, self.label = claims, out_dir, label
        self.profile, self.settings, self.seed, self.claims_file = profile, settings, seed, claims_file
        self.version = __version__
        self.run = run
        self.finished: dict[str, Finished] = {}
        self.started_utc = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
        self.start = time.perf_counter()
        self.earlier_seconds = 0.0  # wall time of the interrupted run(s) this one resumes
        self.family: dict = {}  # claim key -> its model-family survey (after the claims have run)
        self._written: dict = {}  # page -> the text last written there (a finished claim's page is final)

    def survey_families(self, progress=None) -> None:
        """The numerical-section claims' verdicts over the model family, and the region PNGs (in one process:
        the steady states are shared between the sentences)."""
        from ..figures.model_family import draw_model_family_region

        for c in self.claims:
            if not hasattr(c, "family_survey"):
                continue
            if progress is not None:
                progress.message(f"  surveying {c.id} over the model family")
            fields = c.family_survey()
            if c.id.startswith("fig5-"):
                from ..claims.numerical_section.family import survey

                rel = f"family/{c.id}.png"
                draw_model_family_region(survey(c.id), self.out / rel)
                fields = dict(fields, figure=rel)
            self.family[c.key] = fields

    def add(self, claim, fin: Finished) -> None:
        if fin.replay_command is None and fin.run.result.counterexample and fin.files.get("json"):
            fin.replay_command = replay_command(self.label, fin.files["json"], claim)
        if fin.entry is None:
            fin.entry = claim_entry(fin.run, claim, seed=self.seed, files=fin.files, notes=fin.notes)
            if fin.files.get("json"):  # what --resume checks before it trusts the file
                fin.entry["counterexample_sha256"] = file_sha256(self.out / fin.files["json"])
        self.finished[claim.key] = fin

    def entries(self) -> list[ReportEntry]:
        out = []
        for c in self.claims:
            fin = self.finished.get(c.key)
            if fin is None:
                out.append(ReportEntry(unfinished_result(c), c.describe(), seed=claim_seed(self.seed, c.key)))
                continue
            out.append(ReportEntry(fin.run.result, c.describe(), files=fin.files, replay_command=fin.replay_command,
                                   error=fin.run.error, notes=fin.notes, seed=claim_seed(self.seed, c.key),
                                   warnings=fin.run.warnings, family=self.family.get(c.key),
                                   degeneracies=list((fin.entry or {}).get("degeneracies") or [])))
        return out

    def write(self, *, interrupted: str | None = None) -> tuple[dict, list, dict]:
        elapsed = time.perf_counter() - self.start
        runs = [f.run for f in self.finished.values()]
        cpu = sum(r.cpu_seconds for r in runs if r.cpu_seconds == r.cpu_seconds)
        timing = {"started_utc": self.started_utc, "total_seconds": round(elapsed + self.earlier_seconds, 3),
                  "claims_cpu_seconds": round(cpu, 3)}
        run = dict(self.run, interrupted=interrupted)
        doc = build_doc(self.claims, self.finished, profile=self.profile, settings=self.settings, seed=self.seed,
                        claims_file=self.claims_file, run=run, timing=timing, version=self.version,
                        family=self.family)
        entries = self.entries()
        records = {k: encode(f.run.result.counterexample) for k, f in self.finished.items()
                   if f.run.result.counterexample}
        meta = {"kpverify_version": self.version, "profile": self.profile, "profile_settings": self.settings,
                "seed": self.seed, "elapsed_seconds": elapsed + self.earlier_seconds,
                "workers": self.run.get("workers", 1), "records": records, "status": doc["status"],
                "interrupted": interrupted, "claims_file": self.claims_file, "out_label": self.label,
                "environment": describe(doc["environment"]), "readings": doc["readings"]}
        pages = render_report(entries, meta=meta)
        for rel_path, text in pages.items():
            # the pages are rewritten as claims finish; one whose text has not changed since is left alone
            if rel_path != "audit.md" and (self._written.get(rel_path) != text or not (self.out / rel_path).exists()):
                write_text_atomic(self.out / rel_path, text)
                self._written[rel_path] = text
        paths = {"md": write_text_atomic(self.out / "audit.md", pages["audit.md"]),
                 "json": write_json_atomic(self.out / "audit.json", doc)}
        return doc, entries, paths


class _BackgroundSurvey:
    """``_Report.survey_families`` in a forked process while the claims run on local workers (the parent only
    waits on them); ``join`` puts its result into the report, or runs the survey here if the child failed."""

    def __init__(self, report: _Report):
        import multiprocessing

        self.report = report
        ctx = multiprocessing.get_context("fork")
        self.recv, send = ctx.Pipe(duplex=False)
        self.proc = ctx.Process(target=self._child, args=(report, send), daemon=True)
        self.proc.start()
        send.close()

    @staticmethod
    def _child(report: _Report, send) -> None:
        try:
            report.survey_families()
            send.send(("ok", report.family))
        except BaseException as exc:  # noqa: BLE001 - the parent runs the survey again and reports the error
            send.send(("error", f"{type(exc).__name__}: {exc}"))
        finally:
            send.close()

    def join(self, progress=None) -> None:
        try:
            status, data = self.recv.recv()
        except EOFError:
            status, data = "error", "the survey process ended without a result"
        self.proc.join()
        if status == "ok":
            self.report.family = data
        else:
            if progress is not None:
                progress.message(f"  the background model-family survey failed ({data}); running it here")
            self.report.survey_families(progress)

    def stop(self) -> None:
        if self.proc.is_alive():
            self.proc.terminate()
        self.proc.join()


def _surveys_in_background(claims, workers: int, scheduler, executor: str) -> bool:
    """Overlap the family survey with the claims: local worker processes, fork available, a claim to survey."""
    import multiprocessing

    return (scheduler is None and workers > 1 and executor in ("auto", "processes")
            and "fork" in multiprocessing.get_all_start_methods() and any(hasattr(c, "family_survey") for c in claims))


def _interruption(exc: BaseException) -> str:
    if isinstance(exc, KeyboardInterrupt):
        return "interrupted (SIGINT or SIGTERM)"
    return f"stopped by an error: {type(exc).__name__}: {(str(exc).splitlines() or [''])[0][:200]}"


def run_audit(claims, *, profile: str = "default", seed: int = 0, out="kpverify-out/audit", workers: int = 1,
              progress: Progress | None = None, out_label: str | None = None, scheduler: str | None = None,
              executor: str = "auto", claims_file=None, resume: ResumeState | None = None) -> AuditOutcome:
    """Run ``claims`` with an engine profile and write the report into ``out`` (see the module docstring).

    ``workers``/``scheduler``/``executor``: where the claims run (``kpverify.executors.make_executor``).
    ``claims_file``: recorded in audit.json so that ``--resume`` can load the user's claims again.
    """
    settings = profile_settings(profile)
    check_workers(workers)
    check_executor(workers, scheduler, executor)  # all of it before the first write
    claims = list({c.key: c for c in claims}.values())
    out_dir = check_out_dir(out)
    previous = _complete_report(out_dir) if resume is None else {}
    label = out_label if out_label is not None else str(out)
    by_key = {c.key: c for c in claims}
    report = _Report(claims, out_dir, label, profile=profile, settings=settings, seed=seed, claims_file=claims_file,
                     run={"workers": workers, "scheduler": scheduler, "out": label, "resumed": resume is not None})
    if progress is not None:
        progress.total = len(claims)
    if resume is not None:
        report.earlier_seconds = float((resume.doc.get("timing") or {}).get("total_seconds") or 0.0)
        for key, fin in resume.finished.items():
            if key in by_key:
                report.add(by_key[key], fin)
    pending = [c for c in claims if c.key not in report.finished]
    resumed = set(report.finished)
    if progress is not None:
        what = f"{len(pending)} of {len(claims)} claims to run (resuming)" if resume is not None else f"{len(claims)} claims"
        progress.message(f"kpverify audit: {what}, profile {profile}, seed {seed}, "
                         f"{workers} worker{'s' if workers > 1 else ''} -> {out_dir}")
        for note in (resume.warnings if resume is not None else []):
            progress.message(f"kpverify audit: warning: {note}")
        for c in claims:
            if c.key in report.finished:
                fin = report.finished[c.key]
                progress.finished(c.key, fin.run.result, fin.run.error, resumed=True)
    report.write()

    def on_result(key, run):  # written as each claim finishes, while the workers go on
        files, notes, cmd = {}, [], None
        if run.result.counterexample:
            if progress is not None:
                progress.message(f"  writing the counterexample of {key}")
            files, notes, cmd = write_counterexample(out_dir, label, by_key[key], run.result)
        report.add(by_key[key], Finished(run, files, notes, cmd))
        report.write()

    background = _BackgroundSurvey(report) if _surveys_in_background(claims, workers, scheduler, executor) else None
    try:
        run_claims(pending, settings, seed, workers=workers, scheduler=scheduler, executor=executor,
                   progress=progress, on_result=on_result)
    except BaseException as exc:
        if background is not None:
            background.stop()
        if progress is not None:
            progress.close()
        if previous and isinstance(exc, KpverifyError) and not (set(report.finished) - resumed):
            for name, data in previous.items():  # the run never started: the complete report stays
                write_bytes_atomic(out_dir / name, data)
        else:
            report.write(interrupted=_interruption(exc))
        raise
    if background is not None:
        background.join(progress)
    else:
        report.survey_families(progress)
    if progress is not None:
        progress.close()
    doc, entries, paths = report.write()
    return AuditOutcome(doc, entries, out_dir, time.perf_counter() - report.start, paths)
