"""Command line: ``kpverify audit | claims | replay | prove | simulate | figures | sweep``.

Every bad input ends in one line on stderr and exit status 2, never a traceback.  Without
``--out`` the commands write into ``kpverify-out/`` (git ignores it); ``--out reports`` rewrites
the committed report.

Exit status: 0 success (an audit that refutes a theorem ran successfully);
1 ``audit --fail-on`` matched, ``replay`` did not reproduce the violation, or ``prove`` did not prove it;
2 bad input (and a bare ``kpverify``); 130 interrupted.
"""

from __future__ import annotations

import argparse
import sys
import time

from .errors import KpverifyError, ParameterError, renamed


#: Per command, the options its errors are reported with: the library names the API parameter
#: (``workers``, ``claims_file``, ``dt``), the command line the option that set it.
OPTIONS = {
    "audit": {"claims": "--claims", "claims_file": "--claims-file", "profile": "--profile", "seed": "--seed",
              "out": "--out", "resume": "--resume", "workers": "--workers", "scheduler": "--scheduler",
              "kind": "--executor", "check": "--check"},
    "claims": {"claims_file": "--claims-file"},
    "replay": {"rrd": "--rrd", "claims_file": "--claims-file"},
    "prove": {"precision": "--precision"},
    "simulate": {"rrd": "--rrd", "png": "--png", "method": "--method", "dt": "--dt", "claims_file": "--claims-file"},
    "figures": {"out": "--out"},
    "sweep": {"hz": "--hz", "K": "--K", "A": "--A", "grid": "--hz x --K x --A", "out": "--out", "resume": "--resume",
              "max_periods": "--max-periods", "workers": "--workers",
              "scheduler": "--scheduler", "kind": "--executor"},
}


def as_typed(exc: KpverifyError, command: str) -> KpverifyError:
    """``exc`` naming the option of ``command`` that set its parameter (``OPTIONS``), else ``exc`` itself."""
    option = OPTIONS.get(command, {}).get(getattr(exc, "parameter", None))
    return renamed(exc, option) if option else exc


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``kpverify <command>: error: ...``) and exit status 2."""

    def error(self, message):  # noqa: D401 - argparse API
        prog = self.prog if self.prog.startswith("kpverify") else "kpverify"
        self.exit(2, f"{prog}: error: {message}\n")


# --------------------------------------------------------------------------- audit


def _audit_claims(ids, claims_file):
    from .claims import get_claims

    extra = ()
    if claims_file is not None:
        from .claims.user_file import load_claims_file

        extra = load_claims_file(claims_file)
        if not ids:  # --claims-file alone: the file's claims only
            ids = [c.key for c in extra]
    claims = get_claims(ids, extra=extra)
    if not claims:
        raise ParameterError("--claims", "at least one registered claim (none are registered)")
    return claims


def _nothing_beside_resume(args, options, fixed: str) -> None:
    """``--resume DIR`` takes ``fixed`` from DIR: any of ``options`` (dest names) given beside it is an error."""
    given = [f"--{k.replace('_', '-')}" for k in options if getattr(args, k) is not None]
    if given:
        raise ParameterError("--resume", "no " + "/".join(given) + f" beside it (the run being resumed fixes {fixed})",
                             " ".join(given))


def cmd_audit(args) -> int:
    from . import __version__
    from .audit import Progress, check_out_dir, check_workers, load_resume, profile_settings, run_audit

    check_workers(args.workers)
    if args.check is not None:  # re-run the audit DIR records and compare (kpverify.audit.check)
        from .audit.check import command

        return command(args)
    resume = None
    if args.resume is not None:
        _nothing_beside_resume(args, ("profile", "seed", "claims", "claims_file", "out"),
                               "its profile, seed, claims and folder")
        resume = load_resume(args.resume, version=__version__)
        profile, seed, out, claims_file = resume.profile, resume.seed, args.resume, resume.claims_file
        claims = _audit_claims(resume.keys, claims_file)
    else:
        profile = "default" if args.profile is None else args.profile
        seed = 0 if args.seed is None else args.seed
        out = DEFAULT_OUT["audit"] if args.out is None else args.out
        claims_file = args.claims_file
        claims = _audit_claims(args.claims, claims_file)
    profile_settings(profile)  # bad inputs fail before anything runs
    check_out_dir(out, "resume" if resume is not None else "out")
    from .interrupts import catch_interrupts

    start = time.perf_counter()
    try:
        with catch_interrupts():
            outcome = run_audit(claims, profile=profile, seed=seed, out=out, workers=args.workers,
                                scheduler=args.scheduler, executor=args.executor, claims_file=claims_file,
                                resume=resume, progress=Progress(sys.stderr))
    except KeyboardInterrupt:
        print(f"kpverify audit: interrupted; the partial report is in {out}/audit.md (claims not run are marked "
              f"unfinished); continue with: kpverify audit --resume {out}", file=sys.stderr)
        return 130
    total = time.perf_counter() - start
    print(outcome.table())
    s = outcome.doc["summary"]
    n = len(outcome.entries)
    print(f"\n{n} claim{'' if n == 1 else 's'}: {s['refuted']} refuted, {s['holds']} hold, {s['inconclusive']} inconclusive; "
          f"took {total:.1f} s (claims used {outcome.doc['timing']['claims_cpu_seconds']:.1f} s CPU; profile "
          f"{profile}, seed {seed}, {args.workers} worker{'s' if args.workers > 1 else ''})")
    print(f"report: {outcome.paths['md']}  data: {outcome.paths['json']}")
    errors = [e.result.key for e in outcome.entries if e.error]
    if errors:
        print(f"kpverify audit: warning: {len(errors)} claim(s) raised an error: {', '.join(errors)}", file=sys.stderr)
    if args.fail_on == "refuted" and outcome.refuted:
        return 1
    if args.fail_on == "inconclusive" and (outcome.refuted or outcome.inconclusive):
        return 1
    return 0


def cmd_claims(args) -> int:
    import json
    import textwrap

    claims = _audit_claims(None, args.claims_file)
    if args.json:
        print(json.dumps([{"key": c.key, **c.describe()} for c in claims], indent=2))
        return 0
    print(f"{len(claims)} claims ({len({c.id for c in claims})} ids); audit some with kpverify audit --claims ID "
          "[ID.VARIANT ...]\n")
    for c in claims:
        print(f"{c.id}  [{c.variant}]")
        print("    " + textwrap.shorten(c.statement or "(no statement)", 110, placeholder=" ..."))
        print("    paper: " + textwrap.shorten(c.paper_ref or "-", 104, placeholder=" ..."))
    return 0


# --------------------------------------------------------------------------- replay / simulate


def cmd_replay(args) -> int:
    from .replay import check_rrd_path, replay, write_replay_recording

    if args.rrd is not None:
        check_rrd_path(args.rrd)
    try:
        outcome = replay(args.file, claims_file=args.claims_file)
    except ParameterError as exc:
        if exc.parameter != "counterexample.claim":
            raise
        hint = ("kpverify claims --claims-file FILE.py lists them" if args.claims_file
                else "kpverify claims lists them; a claim of your own file needs --claims-file FILE.py")
        raise ParameterError(exc.parameter, f"{exc.expected}; {hint}", exc.got) from None
    for line in outcome.lines():
        print(line)
    if args.rrd is not None:
        path = write_replay_recording(outcome, args.rrd, args.file)
        print(f"recording: {path}")
    return 0 if outcome.reproduces else 1


def cmd_prove(args) -> int:
    """``kpverify prove FILE.json``: the rigorous ball-arithmetic check of a counterexample (kpverify.proofs)."""
    from .io import load_json
    from .proofs import prove_counterexample

    result = prove_counterexample(load_json(args.file, "counterexample"), precision=args.precision)
    if result.violation_enclosure is not None:
        lo, hi = result.violation_enclosure
        print(f"violation enclosure: [{lo!r}, {hi!r}]")
    for step in result.steps:
        print(f"checked: {step}")
    print(f"{result.status} ({result.precision_bits} bits, {result.seconds:.2f} s)"
          + (f": {result.reason}" if result.reason else ""))
    if not result.proved:
        print(f"kpverify prove: {result.status}: {result.reason}", file=sys.stderr)
    return 0 if result.proved else 1


def cmd_simulate(args) -> int:
    from .replay import check_png_path, check_rrd_path, simulate, write_simulation_outputs

    if args.rrd is not None:
        check_rrd_path(args.rrd)
    if args.png is not None:
        check_png_path(args.png)
    if args.dt is not None and args.method != "euler":  # an option combination: said with the options
        raise ParameterError("--dt", "--method euler with it (the reference solver picks its own steps)", args.dt)
    if args.claims_file is not None:  # imported first: what the file defines is known to the scenario reader
        from .claims.user_file import load_claims_file

        load_claims_file(args.claims_file)
    outcome = simulate(args.scenario, method=args.method, dt=args.dt)
    for line in outcome.lines():
        print(line)
    for path in write_simulation_outputs(outcome, args.scenario, rrd=args.rrd, png=args.png):
        print(f"wrote {path}")
    return 0


# --------------------------------------------------------------------------- figures


def cmd_figures(args) -> int:
    from .figures import FiguresProgress, run_figures

    with FiguresProgress(sys.stderr) as progress:  # a live bar on a terminal, else a line per case
        paths = run_figures(args.out or DEFAULT_OUT["figures"], progress=progress)
    for path in paths:
        print(f"wrote {path}")
    return 0


# --------------------------------------------------------------------------- sweep


def cmd_sweep(args) -> int:
    from .executors import check_scheduler, check_workers, make_executor
    from .interrupts import catch_interrupts
    from .sweep import SweepGrid, SweepProgress, check_out_dir, check_settings, parse_grid_spec, run_sweep, write_sweep
    from .sweep.checkpoint import SweepCheckpoint, load_checkpoint

    check_workers(args.workers)
    check_scheduler(args.scheduler)  # bad inputs fail before a folder is made or a cluster starts
    completed = None
    if args.resume is not None:
        _nothing_beside_resume(args, ("hz", "K", "A", "out", "max_periods"),
                               "its grid, settings and folder")
        grid, settings, completed = load_checkpoint(args.resume)
        out = check_out_dir(args.resume, "resume")
    else:
        missing = [opt for opt, v in (("--hz", args.hz), ("--K", args.K), ("--A", args.A)) if v is None]
        if missing:
            raise ParameterError(missing[0], "a grid spec (start:stop:num[:log|lin] or a comma list), or --resume DIR",
                                 "nothing")
        grid = SweepGrid(parse_grid_spec("hz", args.hz), parse_grid_spec("K", args.K), parse_grid_spec("A", args.A))
        settings = check_settings(**({} if args.max_periods is None else {"max_periods": args.max_periods}))
        out = check_out_dir(DEFAULT_OUT["sweep"] if args.out is None else args.out)
    checkpoint = SweepCheckpoint(out, grid, settings, completed)
    try:
        with catch_interrupts(), make_executor(args.workers, args.scheduler, kind=args.executor) as ex:  # SIGTERM = ^C
            resumed = f", {len(completed)} of them from the checkpoint" if completed else ""
            print(f"kpverify sweep: {grid.size} point{'s' if grid.size != 1 else ''} ({grid.describe()}{resumed}) on "
                  f"{ex.description}", file=sys.stderr)
            result = run_sweep(grid, executor=ex, max_periods=settings["max_periods"],
                               progress=SweepProgress(sys.stderr), completed=completed, on_task=checkpoint.add)
    except KeyboardInterrupt:
        checkpoint.write()
        print(f"kpverify sweep: interrupted; {len(checkpoint.completed)} of {grid.size} points are saved in "
              f"{checkpoint.path}; continue with: kpverify sweep --resume {out}", file=sys.stderr)
        return 130
    paths = write_sweep(result, out)
    checkpoint.remove()
    for line in result.summary_lines():
        print(line)
    for path in paths:
        print(f"wrote {path}")
    return 0


# --------------------------------------------------------------------------- parser


#: Where a command writes without --out: a folder git ignores (.gitignore), never the committed reports/.
DEFAULT_OUT = {"audit": "kpverify-out/audit", "sweep": "kpverify-out/sweep", "figures": "kpverify-out/figures"}

COMMANDS = {
    "audit": ("run every claim of the paper and write the theorem audit report", cmd_audit),
    "claims": ("list the claims: ids, variants, one-line statements and where the paper states them", cmd_claims),
    "replay": ("re-solve a stored counterexample with both methods", cmd_replay),
    "prove": ("check a stored counterexample rigorously with ball arithmetic (independent of the solvers)", cmd_prove),
    "simulate": ("solve a scenario JSON and summarise it", cmd_simulate),
    "figures": ("reproduce the paper's numerical section (Figs. 3-5)", cmd_figures),
    "sweep": ("steady-state max|e| of the Fig. 5 kind over an (f, K, A) grid, locally or on dask", cmd_sweep),
}


def _executor_options(parser, what: str) -> None:
    """--workers / --scheduler / --executor (kpverify.executors.make_executor), shared by audit and sweep."""
    parser.add_argument("--workers", type=int, default=1, metavar="N",
                        help=f"run {what} on N local worker processes (a fork pool; a dask LocalCluster with "
                             "--executor dask; default 1: serial)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help=f"run {what} on the dask.distributed cluster at ADDRESS (e.g. tcp://host:8786)")
    parser.add_argument("--executor", choices=("auto", "processes", "dask", "serial"), default="auto",
                        help="the executor: processes (fork pool), dask (a LocalCluster of N workers, or the "
                             "--scheduler's cluster) or serial; default auto: dask with --scheduler, else serial for "
                             "one worker and the fork pool for more")


def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = _Parser(prog="kpverify", description="Property-based audit of the claims of Kopfova & Ruderman, "
                     "arXiv:2603.03891 (KP-hysteresis inversion-free feedforward control).")
    parser.add_argument("--version", action="version", version=f"kpverify {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="{" + ",".join(COMMANDS) + "}")
    p = {name: sub.add_parser(name, help=help_text, description=help_text) for name, (help_text, _) in COMMANDS.items()}

    a = p["audit"]
    a.add_argument("--profile", default=None, metavar="{quick,default,thorough}",
                   help="search size per claim: quick (up to 500 cases, ~1 min on 2 workers), default (up to 2000 "
                        "cases, a few minutes), thorough (up to 100000 cases, hours); default: default")
    a.add_argument("--claims", nargs="+", metavar="ID", default=None,
                   help="claim ids (all variants) or id.variant keys; default: every claim")
    a.add_argument("--claims-file", default=None, metavar="FILE.py",
                   help="audit the claims defined in this Python file (its CLAIMS list, or its Claim subclasses); "
                        "alone, only those; with --claims, the ids listed (of the file or built in) (docs/claims.md)")
    a.add_argument("--seed", type=int, default=None, help="audit seed; claim k is searched with seed + crc32(k) (default 0)")
    a.add_argument("--out", default=None, metavar="DIR",
                   help=f"output folder (default: {DEFAULT_OUT['audit']}, which git ignores; --out reports "
                        "overwrites the committed report)")
    a.add_argument("--resume", default=None, metavar="DIR",
                   help="continue the interrupted audit in DIR (same profile, seed and claims; finished claims are kept)")
    a.add_argument("--check", default=None, metavar="DIR",
                   help="re-run the audit DIR/audit.json records into a temporary folder and compare: exit 0 when "
                        "verdicts, case counts and counterexample files are identical, 1 listing the differences")
    _executor_options(a, "claims")
    a.add_argument("--fail-on", choices=("refuted", "inconclusive"), default=None,
                   help="exit 1 if a claim is refuted (refuted), or refuted or inconclusive (inconclusive)")

    c = p["claims"]
    c.add_argument("--claims-file", default=None, metavar="FILE.py",
                   help="list the claims of this Python file instead of the built-in ones")
    c.add_argument("--json", action="store_true", help="print the full texts as JSON (Claim.describe() and key)")

    r = p["replay"]
    r.add_argument("file", metavar="FILE.json", help="a counterexample written by kpverify audit")
    r.add_argument("--rrd", metavar="OUT", default=None, help="also write a Rerun recording of the replay")
    r.add_argument("--claims-file", default=None, metavar="FILE.py",
                   help="the Python file defining the counterexample's claim, if it is not a built-in one")
    r.epilog = ("exit status: 0 the violation reproduces (certified again with both methods); 1 it does not; "
                "2 bad input")

    pr = p["prove"]
    pr.add_argument("file", metavar="FILE.json", help="a counterexample written by kpverify audit")
    pr.add_argument("--precision", type=int, default=128, metavar="BITS",
                    help="starting Arb precision in bits (doubled up to 1024 while a step needs more; default 128)")
    pr.epilog = "exit status: 0 proved; 1 not proved or unsupported (the line says which step and why); 2 bad input"

    s = p["simulate"]
    s.add_argument("scenario", metavar="SCENARIO.json", help="a scenario file (format: docs/scenarios.md; examples/*.json) or a counterexample file")
    s.add_argument("--rrd", metavar="OUT", default=None, help="write a Rerun recording")
    s.add_argument("--claims-file", default=None, metavar="FILE.py",
                   help="import this claims file first (for a counterexample of a claim defined there)")
    s.add_argument("--png", metavar="OUT", default=None, help="write a plot")
    s.add_argument("--method", choices=("reference", "euler"), default="reference",
                   help="reference: event-driven solver; euler: forward Euler with step halving (default reference)")
    s.add_argument("--dt", type=float, default=None, metavar="STEP",
                   help="with --method euler: this fixed step (rejected unless K*L*dt < 2; error estimate from dt/2); "
                        "default: a stable step chosen from t_end")

    f = p["figures"]
    f.add_argument("--out", default=None, metavar="DIR",
                   help=f"output folder (default: {DEFAULT_OUT['figures']}, which git ignores; --out reports/figures "
                        "overwrites the committed figures)")

    w = p["sweep"]
    for opt, what in (("--hz", "frequencies f [Hz] (omega = 2 pi f)"), ("--K", "gains K"),
                      ("--A", "sine amplitudes A (r = 1.1 + A sin(2 pi f t - pi/2))")):
        w.add_argument(opt, default=None, metavar="SPEC",
                       help=f"{what}: start:stop:num[:log|lin] (e.g. 0.1:10:20:log) or a comma list (e.g. 0.5,1,2)")
    w.add_argument("--out", default=None, metavar="DIR",
                   help=f"output folder (default: {DEFAULT_OUT['sweep']}, which git ignores; --out reports/sweep "
                        "overwrites the committed sweep)")
    w.add_argument("--resume", default=None, metavar="DIR",
                   help="continue the interrupted sweep in DIR from its sweep.partial.json (same grid and settings)")
    _executor_options(w, "sweep points")
    w.add_argument("--max-periods", type=int, default=None, metavar="N",
                   help="period budget of a point's Poincare iteration (default 100)")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a one-line usage error (2)
        return 0 if exc.code in (0, None) else 2
    if args.command is None:
        parser.print_usage(sys.stderr)
        print("kpverify: error: a command is required (kpverify --help describes them)", file=sys.stderr)
        return 2
    try:
        return COMMANDS[args.command][1](args)
    except KpverifyError as exc:
        print(f"kpverify {args.command}: error: {as_typed(exc, args.command)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"kpverify {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (``kpverify claims | head``): not an error of ours
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error at exit
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
