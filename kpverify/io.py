"""Reading and atomic writing of the files kpverify produces (text, and JSON as :mod:`.jsonvalues` encodes it)."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from .errors import ParameterError
from .jsonvalues import dumps


def load_json(path, what: str = "file") -> dict:
    """Read a JSON file with errors that name the file."""
    p = Path(path)
    if not p.is_file():
        raise ParameterError(what, "an existing JSON file", str(p))
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ParameterError(what, f"a UTF-8 text file (byte {exc.start} is not UTF-8)", str(p)) from None
    except OSError as exc:
        raise ParameterError(what, "a readable JSON file", f"{p} ({exc.strerror or exc})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ParameterError(what, f"valid JSON ({exc.msg} at line {exc.lineno})", str(p)) from None
    except RecursionError:
        raise ParameterError(what, "valid JSON (nested too deeply to read)", str(p)) from None
    except ValueError as exc:  # an integer literal over Python's 4300-digit conversion limit
        raise ParameterError(what, "JSON whose numbers have at most 4300 digits", f"{p} ({exc})") from None


def writable_folder(path, param: str = "out", subfolders=()) -> Path:
    """Create folder ``path`` (and ``subfolders`` in it) and check that it takes files; errors name ``param``."""
    if path is None or not str(path).strip():  # Path('') is the current folder: never a silent choice
        raise ParameterError(param, "a folder name (not empty; '.' is the current folder)", path)
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ParameterError(param, "a folder", f"{p} (not a folder)")
    try:
        p.mkdir(parents=True, exist_ok=True)
        for sub in subfolders:
            (p / sub).mkdir(exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".kpverify-write-test.", dir=p)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise ParameterError(param, "a writable folder", f"{p} ({exc.strerror or exc})") from None
    return p


def write_bytes_atomic(path, data: bytes) -> Path:
    """Write via a temporary file in the same folder and os.replace: never half a file."""
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    except OSError as exc:
        raise ParameterError("out", "a writable folder", f"{p.parent} ({exc.strerror})") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; a report is meant to be shared
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return p


def write_text_atomic(path, text: str) -> Path:
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_json_atomic(path, data) -> Path:
    """``data`` as indented JSON (non-finite floats as "inf"/"-inf"/"nan", ``allow_nan=False``)."""
    return write_text_atomic(path, dumps(data, indent=2) + "\n")
