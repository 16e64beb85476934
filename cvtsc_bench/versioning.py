"""Versioned ids (``t3-v0``, ``paper-t3-v0``): look one up by id or by name (newest version)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, TypeVar

from cvtsc_bench.errors import CvtscError


class Versioned(Protocol):
    name: str
    version: int


T = TypeVar("T", bound=Versioned)


def pick(name: str, table: Mapping[str, T], kind: str) -> T:
    """``table[name]`` for an id, else the newest version called ``name``; a miss lists ids."""
    if name in table:
        return table[name]
    versions = [item for item in table.values() if item.name == name]
    if versions:
        return max(versions, key=lambda item: item.version)
    raise CvtscError(f"unknown {kind} {name!r}; valid: {', '.join(sorted(table))}")
