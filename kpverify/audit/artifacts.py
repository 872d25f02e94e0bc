"""The files of one counterexample: ``counterexamples/<key>[.candidate].{json,rrd,png}``."""

from __future__ import annotations

import shlex
from pathlib import Path
from types import SimpleNamespace

from ..errors import KpverifyError
from ..io import write_json_atomic
from ..jsonvalues import decode_float_or_nan, encode
from ..replay import case_view, write_view_recording
from ..report import counterexample_markdown


def rel(path: Path, root: Path) -> str:
    return path.relative_to(root).as_posix()


def replay_command(out_label: str, rel_json: str, claim=None) -> str:
    target = f"{out_label.rstrip('/')}/{rel_json}" if out_label not in ("", ".") else rel_json
    source = getattr(claim, "claims_file", None)  # a claim of the user's file (claims.user_file)
    return f"kpverify replay {shlex.quote(target)}" + (f" --claims-file {shlex.quote(source)}" if source else "")


def write_counterexample(out: Path, out_label: str, claim, result) -> tuple[dict, list, str]:
    """Write the JSON, recording and plot of ``result.counterexample``; (files, notes, replay command).

    A certified counterexample is ``<key>.*``; a violation certification did not confirm is
    ``<key>.candidate.*``.  The JSON is written first: a failing plot or recording only adds a note.
    """
    from ..cases import case_from_dict
    from ..plots import plot_view

    record = encode(result.counterexample)
    certified = bool((record.get("certificate") or {}).get("certified"))
    stem = result.key if certified else f"{result.key}.candidate"
    base = out / "counterexamples"
    files, notes = {}, []
    json_path = base / f"{stem}.json"
    write_json_atomic(json_path, record)
    files["json"] = rel(json_path, out)
    cmd = replay_command(out_label, files["json"], claim)
    try:
        case = case_from_dict(record["case"])
        ev = record.get("evaluation") or {}
        like = SimpleNamespace(lhs=decode_float_or_nan(ev.get("lhs")), rhs=decode_float_or_nan(ev.get("rhs")),
                              t_violation=ev.get("t_violation"))
        view = case_view(case, claim, like)
    except Exception as exc:  # noqa: BLE001 - the JSON is written; say why there is no plot
        notes.append(f"could not re-solve the case for the plot and recording: {type(exc).__name__}: {exc}")
        return files, notes, cmd
    notes += view.notes
    title = f"{result.key}: {'certified counterexample' if certified else 'violation (not certified)'}"
    try:
        png = plot_view(base / f"{stem}.png", view, title=title)
        files["png"] = rel(png, out)
    except Exception as exc:  # noqa: BLE001
        notes.append(f"could not draw the plot: {type(exc).__name__}: {exc}")
    try:
        # the recording names the file relative to the report folder, so it does not depend on where that is
        in_report = replay_command(".", files["json"], claim) + "   # from the report folder"
        md = counterexample_markdown(record, replay_command=in_report, error_estimate=view.error_estimate,
                                     notes=view.notes)
        rrd = write_view_recording(base / f"{stem}.rrd", view, md)
        files["rrd"] = rel(rrd, out)
    except KpverifyError as exc:
        notes.append(f"could not write the recording: {exc}")
    except Exception as exc:  # noqa: BLE001
        notes.append(f"could not write the recording: {type(exc).__name__}: {exc}")
    return files, notes, cmd
