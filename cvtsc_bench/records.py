"""What an episode leaves behind: per-vehicle records, passages, collisions (plain data).

The env fills these in; :mod:`cvtsc_bench.metrics` turns them into the episode's figures.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple


class ZoneLane(NamedTuple):
    """Where one lane of an agent's zone lies: the distance to the stop line is ``base`` minus
    the lane position; a vehicle is in the zone iff that distance is at most ``limit``."""

    segment: int
    base: float
    limit: float
    stop_at: float
    """Where a stop-line stop can be set (the lane's end); -1 on lanes that do not end at
    this junction's stop line (upstream lanes, the junction's inside)."""


class ZoneRow(NamedTuple):
    """One vehicle of an agent's zone snapshot this step (built per vehicle per step, so a
    tuple with names rather than a dataclass)."""

    segment: int
    distance: float
    """Along the road to the stop line (m); negative once past it, inside the junction."""
    id: str
    speed: float
    entered: float
    is_cav: bool
    movement: int
    lane: str


@dataclass
class Passage:
    """One vehicle's way through one intersection."""

    junction: str
    movement: int
    t_ref: float
    """When the vehicle was due at this intersection: its scheduled spawn time, or its release
    from the previous intersection on its route."""
    release: float | None = None


@dataclass
class VehicleRecord:
    """What the env knows of one vehicle over an episode."""

    id: str
    scheduled: float
    is_cav: bool
    route: tuple[str, ...]
    passages: list[Passage] = field(default_factory=list)
    arrival: float | None = None
    last_release: float | None = None
    collided: bool = False
    """Removed from the network by a collision: it never arrives (``arrival`` stays None)."""


class ZoneVehicle(NamedTuple):
    """A vehicle inside an intersection's zone this step (a named tuple: controllers ask
    for every agent's every step, and it is built per vehicle)."""

    id: str
    segment: int
    lane: str
    distance: float
    """Along the road to the stop line (m); negative once past it, inside the junction."""
    speed: float
    entered: float
    is_cav: bool
    movement: int
    on_approach: bool
    """True on a lane that ends at this junction's stop line (where a stop can be set)."""


@dataclass(frozen=True)
class Collision:
    """One collision SUMO reported: when, where (junction and lane), between whom."""

    time: float
    junction: str
    """The junction whose inside or approach holds the lane ("" if unknown)."""
    lane: str
    kind: str
    """SUMO's collision type (``junction``, ``collision`` on a lane, ``frontal``, ...)."""
    collider: str
    victim: str


@dataclass(frozen=True)
class EpisodeRecord:
    """Everything an episode produced, for :mod:`cvtsc_bench.metrics`."""

    scenario: str
    duration: float
    seed: int
    cav_rate: float | None
    demand: str
    vehicles: tuple[VehicleRecord, ...]
    movements: dict[str, tuple[tuple[str, bool], ...]]
    """junction -> (movement name, main road) per movement index."""
    safety: dict[str, int]
    sumo_options: tuple[str, ...]
    collisions: tuple[Collision, ...] = ()
    """Each collision with its time and junction (``safety`` has their count)."""
