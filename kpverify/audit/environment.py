"""The software an audit ran on: audit.json's ``environment``, and how two of them differ.

``RESULT_PACKAGES`` can change a draw or a number (Python's float formatting and hashing,
Hypothesis's generation and shrinking, numpy's and scipy's arithmetic, kpverify itself):
``kpverify audit --resume`` refuses a folder whose audit ran on other versions of them.
``FILE_PACKAGES`` only change how the counterexample files are written (plot pixels,
recording bytes): a difference there is a warning.  ``platform`` is recorded, never compared.
``constraints_text`` pins kpverify's dependencies (and theirs) as installed: the repository's
constraints.txt.
"""

from __future__ import annotations

import platform
import sys
from importlib import metadata
from pathlib import Path

#: name in audit.json -> distribution name (None: the interpreter)
RESULT_PACKAGES = {"python": None, "kpverify": "kpverify", "hypothesis": "hypothesis", "numpy": "numpy",
                   "scipy": "scipy"}
FILE_PACKAGES = {"matplotlib": "matplotlib", "rerun-sdk": "rerun-sdk"}


def _version(dist: str | None) -> str | None:
    if dist is None:
        return platform.python_version()
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def environment() -> dict:
    """``{"python": "3.11.7", "kpverify": ..., "hypothesis": ..., ..., "platform": "Linux x86_64"}``."""
    env = {name: _version(dist) for name, dist in {**RESULT_PACKAGES, **FILE_PACKAGES}.items()}
    env["platform"] = f"{platform.system()} {platform.machine()}" + ("" if sys.maxsize > 2**32 else " (32-bit)")
    return env


def differences(recorded, current: dict, names=None) -> list[str]:
    """``["hypothesis 6.150.0 -> 6.173.3", ...]`` for the packages (``names``; default all) that differ."""
    recorded = recorded if isinstance(recorded, dict) else {}
    names = list(current) if names is None else list(names)
    return [f"{n} {recorded.get(n) or 'unrecorded'} -> {current.get(n) or 'not installed'}"
            for n in names if recorded.get(n) != current.get(n)]


def resume_problems(recorded) -> tuple[list[str], list[str]]:
    """(refusals, warnings) for resuming an audit whose audit.json recorded ``recorded``."""
    if not isinstance(recorded, dict):
        return [], ["the audit records no environment (written before kpverify recorded one): the versions it "
                    "ran on are unknown"]
    now = environment()
    warn = differences(recorded, now, FILE_PACKAGES)
    return differences(recorded, now, RESULT_PACKAGES), (
        [f"the counterexample files are written by other versions than those of the audit: {', '.join(warn)}"]
        if warn else [])


def describe(env) -> str:
    """One line for the report: ``python 3.11.7, kpverify 0.1.0, ..., on Linux x86_64``."""
    if not isinstance(env, dict):
        return "not recorded"
    names = [n for n in env if n != "platform"]
    text = ", ".join(f"{n} {env[n] or 'not installed'}" for n in names)
    return text + (f", on {env['platform']}" if env.get("platform") else "")


def _requirements(pyproject) -> list[str]:
    """kpverify's own requirements with every extra: from ``pyproject`` (a checkout) or installed metadata."""
    if pyproject is None:
        return [r.split(";")[0] for r in metadata.requires("kpverify") or []]
    import tomllib

    project = tomllib.loads(Path(pyproject).read_text(encoding="utf-8"))["project"]
    return [*project.get("dependencies", []), *(r for rs in project.get("optional-dependencies", {}).values()
                                                 for r in rs)]


def pinned_dependencies(pyproject=None) -> dict:
    """``{name: installed version}`` of every distribution kpverify (with all extras) needs, directly or not."""
    from packaging.requirements import Requirement
    from packaging.utils import canonicalize_name

    pins, todo = {}, [(text, ()) for text in _requirements(pyproject)]
    while todo:
        text, extras = todo.pop()
        req = Requirement(text)
        if req.marker is not None and not any(req.marker.evaluate({"extra": e}) for e in (*extras, "")):
            continue
        key = canonicalize_name(req.name)
        if key in pins:
            continue
        try:
            pins[key] = metadata.version(req.name)
        except metadata.PackageNotFoundError:
            continue  # an optional dependency of a dependency, not installed
        todo += [(t, tuple(req.extras)) for t in metadata.requires(req.name) or []]
    return dict(sorted(pins.items()))


def constraints_text(pyproject="pyproject.toml") -> str:
    """The repository's constraints.txt: the pins of ``pinned_dependencies``, with how it was made."""
    head = ["# Pins of every package kpverify[test,distributed] needs (directly or not), as installed where the",
            "# committed report (reports/) was made. Made in the repository's root with",
            "#   python -c 'from kpverify.audit.environment import constraints_text as c; print(c(), end=\"\")' "
            "> constraints.txt",
            "# Reproduce the committed report: pip install -c constraints.txt '.[test]'   (docs/audit.md)",
            f"# python {platform.python_version()} on {environment()['platform']}"]
    return "\n".join([*head, *(f"{n}=={v}" for n, v in pinned_dependencies(pyproject).items())]) + "\n"
