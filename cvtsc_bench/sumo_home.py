"""Locating SUMO: the PyPI ``eclipse-sumo`` package provides it, so SUMO_HOME is optional.

Nothing here fails at import; :func:`sumo_binary` raises a clear error only when a binary is
actually needed and cannot be found.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from cvtsc_bench.errors import CvtscError


def ensure_sumo_home() -> str | None:
    """Set SUMO_HOME from the installed ``sumo`` package when it is unset; return it."""
    home = os.environ.get("SUMO_HOME")
    if home:
        return home
    try:
        import sumo  # the eclipse-sumo wheel
    except ImportError:
        return None
    home = str(sumo.SUMO_HOME)
    os.environ["SUMO_HOME"] = home
    return home


def sumo_binary(name: str = "sumo") -> str:
    """Path of a SUMO executable (``sumo``, ``sumo-gui``, ``netconvert``).

    Looks in SUMO_HOME/bin, then in the eclipse-sumo wheel (SUMO_HOME may point at a data-only
    install such as the ``sumo-data`` wheel that libsumo brings), then on PATH.
    """
    homes = [ensure_sumo_home()]
    try:
        import sumo

        homes.append(str(sumo.SUMO_HOME))
    except ImportError:
        pass
    for home in homes:
        if home:
            candidate = Path(home) / "bin" / name
            if candidate.exists():
                return str(candidate)
    found = shutil.which(name)
    if found:
        return found
    raise CvtscError(
        f"cannot find the SUMO program {name!r}: install it with `pip install eclipse-sumo` "
        "or set SUMO_HOME"
    )


def check_gui_possible() -> str:
    """The ``sumo-gui`` binary, or one clear error when it cannot open a window here."""
    binary = sumo_binary("sumo-gui")
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        raise CvtscError(
            "--gui needs a display and none is set (DISPLAY is empty): run without --gui, "
            "or under a desktop session or xvfb-run"
        )
    return binary


def sumo_example_nets() -> list[Path]:
    """The road nets that ship inside the installed SUMO package (its ``tools/`` folder:
    the game's real-world nets, sumolib's RiLSA examples), found through SUMO's install
    location; rail-only nets left out. Nets nobody here wrote: the test bed for ``--net``."""
    home = ensure_sumo_home()
    if not home:
        return []
    found = []
    for path in sorted(Path(home).glob("tools/**/*.net.xml*")):
        if path.name.endswith((".net.xml", ".net.xml.gz")) and _has_road(path):
            found.append(path)
    return found


def resolve_net_path(text: str) -> Path:
    """``sumo:RELATIVE``, a file under the installed SUMO's folder
    (``sumo:tools/game/fkk_in/ingolstadt.net.xml.gz``, as studies record a package net), or
    else a path as given."""
    if text.startswith("sumo:"):
        return Path(ensure_sumo_home() or ".") / text.removeprefix("sumo:")
    return Path(text)


def _has_road(path: Path) -> bool:
    """True if some lane of the net admits passenger cars (read from the raw XML)."""
    import gzip
    import re

    opener = gzip.open if path.name.endswith(".gz") else open
    with opener(path, "rt") as fh:
        text = fh.read()
    for lane in re.finditer(r"<lane [^>]*>", text):
        tag = lane.group(0)
        if ' id=":' in tag:
            continue  # a lane inside a junction
        allow = re.search(r'(?<!dis)allow="([^"]*)"', tag)
        disallow = re.search(r'disallow="([^"]*)"', tag)
        if allow and "passenger" not in allow.group(1).split():
            continue
        if disallow and "passenger" in disallow.group(1).split():
            continue
        return True
    return False


def sumo_version() -> str:
    """The SUMO version, e.g. ``1.28.0``, taken from the installed ``eclipse-sumo`` wheel."""
    from importlib.metadata import PackageNotFoundError, version

    for dist in ("eclipse-sumo", "libsumo", "traci"):
        try:
            return version(dist)
        except PackageNotFoundError:
            continue
    return "unknown"
