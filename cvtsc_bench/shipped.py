"""Where the package's shipped data lives: the one way to find it, installed or not.

The repository keeps scenario data and the reference controllers at its top level
(``scenarios/``, ``baselines/``); they install as the sub-packages ``cvtsc_bench.scenarios`` and
``cvtsc_bench.baselines`` (a source checkout maps them the same way, see ``__init__.py``), so
``importlib.resources`` finds them wherever the package was imported from.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def package_folder(package: str) -> Path:
    """The folder of a data sub-package, e.g. ``package_folder("cvtsc_bench.scenarios")``."""
    return Path(str(resources.files(package)))


def scenarios_folder() -> Path:
    """The shipped scenarios: one folder per scenario."""
    return package_folder("cvtsc_bench.scenarios")


def agents_folder() -> Path:
    """The shipped trained agents: ``agents/SCENARIO/NAME.pt`` with their records."""
    return package_folder("cvtsc_bench.baselines") / "agents"


def source_checkout() -> Path | None:
    """The repository root when the package is imported from a clone, else None."""
    root = Path(__file__).resolve().parents[1]
    if (root / "pyproject.toml").is_file() and (root / "scenarios" / "__init__.py").is_file():
        return root
    return None
