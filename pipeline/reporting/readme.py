"""The README's generated results block: the report writes it, the tests check it is the pipeline's own."""

from __future__ import annotations

from pathlib import Path

from pipeline.errors import JumpError

README_BEGIN = "<!-- results:begin (written by jump report; edit pipeline/reporting/tables.py, not here) -->"
README_END = "<!-- results:end -->"


def update_readme(readme: Path, results: str) -> bool:
    """Replace the README's block between :data:`README_BEGIN` and :data:`README_END` with
    ``results``; returns whether the file changed."""
    text = readme.read_text()
    if README_BEGIN not in text or README_END not in text:
        raise JumpError(f"{readme}: no results block ({README_BEGIN} ... {README_END})")
    head, rest = text.split(README_BEGIN, 1)
    _, tail = rest.split(README_END, 1)
    new = f"{head}{README_BEGIN}\n{results}{README_END}{tail}"
    if new != text:
        readme.write_text(new)
    return new != text


def readme_results(readme: Path) -> str:
    """The README's current results block (between the markers)."""
    text = readme.read_text()
    return text.split(README_BEGIN, 1)[1].split(README_END, 1)[0].removeprefix("\n")
