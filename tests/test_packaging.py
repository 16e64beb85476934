"""The wheel holds every file of the package's source folders, and nothing else."""

from __future__ import annotations

import zipfile
from pathlib import Path

from wheel_support import build_wheel, expected_wheel_files, source_files


def test_wheel_holds_exactly_the_source_files(tmp_path: Path) -> None:
    wheel = build_wheel(tmp_path)
    names = {
        n
        for n in zipfile.ZipFile(wheel).namelist()
        if ".dist-info/" not in n and not n.endswith("/")
    }
    expected = expected_wheel_files(source_files())
    assert "cvtsc_bench/learn/policy.py" in expected  # the subpackage that once went missing
    assert sorted(expected - names) == [], "missing from the wheel"
    assert sorted(names - expected) == [], "in the wheel but not in the source folders"
