"""Regenerate one marked block of README.md (shared by the experiments/ scripts that write one)."""

from __future__ import annotations

import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def update_block(
    begin: str, end: str, content: str, check: bool, script: str, command: str = ""
) -> int:
    """Put ``content`` (which starts with ``begin`` and ends with ``end``) in place of the
    README's block; with ``check``, only say whether it is stale (and that ``command``, by
    default ``python experiments/SCRIPT.py``, rewrites it). The exit status."""
    text = README.read_text()
    if begin not in text or end not in text:
        print(f"{script}: README has no {begin} ... {end} block", file=sys.stderr)
        return 2
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    new = head + content + tail
    if check:
        if new != text:
            cure = command or f"python experiments/{script}.py"
            stale = f"{script}: README block is stale; run {cure}"
            print(stale, file=sys.stderr)
            return 1
        return 0
    README.write_text(new)
    return 0
