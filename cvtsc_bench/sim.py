"""One SUMO session: libsumo by default (one per process), traci where several share a process.

Both backends expose the same domain API (``api.vehicle``, ``api.simulation`` ...), so the env
does not care which one runs. SUMO errors at start become one clear :class:`CvtscError`.
"""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.records import Collision
from cvtsc_bench.sumo_home import check_gui_possible, ensure_sumo_home, sumo_binary

BACKENDS = ("libsumo", "traci")
_libsumo_owner: object | None = None
_labels = itertools.count()


class SumoSession:
    """A running simulation. ``api`` is the libsumo module or a traci connection."""

    def __init__(self, backend: str = "libsumo", gui: bool = False) -> None:
        if backend not in BACKENDS:
            raise CvtscError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")
        if gui:
            check_gui_possible()  # fail now, not after traci's minute of connection retries
        if gui and backend == "libsumo":
            backend = "traci"  # sumo-gui is driven over a socket
        self.backend = backend
        self.gui = gui
        self.api: Any = None
        self._label = ""

    @property
    def running(self) -> bool:
        return self.api is not None

    def start(self, args: list[str]) -> None:
        """Start SUMO with ``args`` (without the binary)."""
        global _libsumo_owner
        ensure_sumo_home()
        self.close()
        binary = sumo_binary("sumo-gui" if self.gui else "sumo")
        cmd = [binary, *args]
        if self.gui:  # run at once and close at the end, as the headless binary does
            cmd += ["--start", "true", "--quit-on-end", "true"]
        try:
            if self.backend == "libsumo":
                if _libsumo_owner is not None and _libsumo_owner is not self:
                    raise CvtscError(
                        "libsumo runs one simulation per process and another env holds it: "
                        "close that env first, or pass backend='traci'"
                    )
                import libsumo

                libsumo.start(cmd)
                _libsumo_owner = self
                self.api = libsumo
            else:
                import traci

                self._label = f"cvtsc-{next(_labels)}"
                traci.start(cmd, label=self._label)
                self.api = traci.getConnection(self._label)
        except CvtscError:
            raise
        except Exception as exc:
            self.api = None
            if self.backend == "libsumo":
                _libsumo_owner = None
            raise CvtscError(f"SUMO could not start: {_first_line(exc)}") from None

    def close(self) -> None:
        """End the simulation (flushing its output files); safe to call repeatedly."""
        global _libsumo_owner
        if self.api is None:
            return
        api, self.api = self.api, None
        try:
            api.close()
        except Exception:
            pass
        finally:
            if self.backend == "libsumo" and _libsumo_owner is self:
                _libsumo_owner = None


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip() or type(exc).__name__
    return text.splitlines()[0]


def read_collisions(path: Path, junction_of_lane: Callable[[str], str]) -> tuple[Collision, ...]:
    """The collisions in SUMO's ``--collision-output`` file, each placed at a junction by
    its lane; empty if the file is missing."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError):
        return ()
    return tuple(
        Collision(
            time=float(row.get("time", "nan")),
            junction=junction_of_lane(row.get("lane", "")),
            lane=row.get("lane", ""),
            kind=row.get("type", ""),
            collider=row.get("collider", ""),
            victim=row.get("victim", ""),
        )
        for row in root.iter("collision")
    )


def sumo_option_pairs(options: tuple[str, ...]) -> dict[str, str]:
    """SUMO's options (name-value pairs, as scenarios and ``--sumo-option`` give them) by
    name; where a name repeats, its first value."""
    pairs: dict[str, str] = {}
    for name, value in zip(options[::2], options[1::2], strict=False):
        pairs.setdefault(name, value)
    return pairs


def collision_action(options: tuple[str, ...]) -> str:
    """What SUMO does with colliding vehicles under these options (its default: teleport)."""
    return sumo_option_pairs(options).get("--collision.action", "teleport")


def read_statistics(path: Path) -> dict[str, int]:
    """Safety counts from SUMO's ``--statistic-output`` file (zero if it is missing)."""
    counts = {"collisions": 0, "teleports": 0, "emergency_brakes": 0, "emergency_stops": 0}
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError):
        return counts
    safety = root.find("safety")
    if safety is not None:
        counts["collisions"] = int(safety.get("collisions", 0))
        counts["emergency_stops"] = int(safety.get("emergencyStops", 0))
        counts["emergency_brakes"] = int(safety.get("emergencyBraking", 0))
    teleports = root.find("teleports")
    if teleports is not None:
        counts["teleports"] = int(teleports.get("total", 0))
    return counts
