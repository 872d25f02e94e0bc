"""The README's verdict table is the committed report's, never a hand-edited variant."""

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
AUDIT = ROOT / "reports" / "audit.json"


def readme_verdicts() -> dict:
    text = README.read_text()
    block = text.split("<!-- verdicts:start -->")[1].split("<!-- verdicts:end -->")[0]
    rows = {}
    for line in block.splitlines():
        m = re.match(r"^\|\s*([a-z0-9-]+)\s*\|\s*([a-z-]+)\s*\|\s*\*{0,2}(holds|refuted|inconclusive)\*{0,2}\s*\|\s*(\d+)\s*\|", line)
        if m:
            rows[(m.group(1), m.group(2))] = (m.group(3), int(m.group(4)))
    return rows


@pytest.mark.skipif(not AUDIT.is_file(), reason="no committed report yet")
def test_readme_verdicts_match_the_committed_report():
    audit = json.loads(AUDIT.read_text())
    report = {(c["id"], c["variant"]): (c["verdict"], int(c["cases"])) for c in audit["claims"]}
    assert readme_verdicts() == report


def test_readme_shows_the_two_commands():
    text = README.read_text()
    assert "pip install . && kpverify audit" in text
    assert "pip install '.[test]' && pytest" in text


def _python_blocks() -> list[str]:
    import textwrap

    text = README.read_text()
    return [textwrap.dedent(b) for _, b in re.findall(r"^( *)```python\n(.*?)^\1```", text, re.S | re.M)]


def test_readme_python_blocks_run(capsys):
    """Every python block of the README runs as shown (the user-claim example prints its verdict)."""
    blocks = _python_blocks()
    assert len(blocks) >= 2
    for i, block in enumerate(blocks):
        exec(compile(block, f"README.md python block {i + 1}", "exec"), {"__name__": f"readme_block_{i}"})
    printed = capsys.readouterr().out
    assert "refuted" in printed.split()  # the claim of your own: "refuted: the conjecture fails"


def test_readme_commands_that_write_name_their_folders():
    text = README.read_text()
    assert "kpverify-out/audit/" in text and "--out reports" in text
    assert "examples/my_claims.py" in text and "docs/claims.md" in text


#: docs whose python blocks are complete programs (the others show fragments of a larger context)
RUNNABLE_DOCS = ["operators.md", "signals.md", "solvers.md", "errors.md", "claims.md"]


@pytest.mark.parametrize("name", RUNNABLE_DOCS)
def test_doc_python_blocks_run(name, tmp_path, monkeypatch):
    import textwrap

    monkeypatch.chdir(tmp_path)  # a block that writes a file writes it here
    text = (ROOT / "docs" / name).read_text()
    blocks = [textwrap.dedent(b) for _, b in re.findall(r"^( *)```python\n(.*?)^\1```", text, re.S | re.M)]
    assert blocks, name
    for i, block in enumerate(blocks):
        exec(compile(block, f"docs/{name} python block {i + 1}", "exec"), {"__name__": f"doc_block_{i}"})
