"""Regenerate one marked block of README.md or of a page under docs/ (shared by the
experiments/ scripts that write one)."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def update_block(
    begin: str,
    end: str,
    content: str,
    check: bool,
    script: str,
    command: str = "",
    document: Path = README,
) -> int:
    """Put ``content`` (which starts with ``begin`` and ends with ``end``) in place of the
    ``document``'s block; with ``check``, only say whether it is stale (and that ``command``, by
    default ``python experiments/SCRIPT.py``, rewrites it). The exit status."""
    name = document.relative_to(ROOT)
    text = document.read_text()
    if begin not in text or end not in text:
        print(f"{script}: {name} has no {begin} ... {end} block", file=sys.stderr)
        return 2
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    new = head + content + tail
    if check:
        if new != text:
            cure = command or f"python experiments/{script}.py"
            print(f"{script}: the block in {name} is stale; run {cure}", file=sys.stderr)
            return 1
        return 0
    document.write_text(new)
    return 0
