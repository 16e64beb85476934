"""Reading where the vehicles near each junction are, once per step: the zone readers.

Each reader answers, after a simulation step, where the vehicles on the zone lanes are. Two
kinds, each paired with its zone tracker (:mod:`cvtsc_bench.zone_tracking`):

* :class:`LaneReader` (small nets; :class:`LaneListReader` for libsumo, :class:`ContextReader`
  for traci): each zone lane's vehicles, nearest to the lane's end first, with getters for
  lane position and speed, read agent by agent;
* :class:`FlatReader` (large nets, libsumo; :class:`VehicleReader`): every vehicle on a zone
  lane with its lane and position as arrays, read for all agents at once.

Which one runs depends on the backend and the net's size (:func:`make_zone_reader`); all give
the same zones (tested).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from typing import Any, Protocol

import numpy as np

# traci constants (plain ints, identical for libsumo)
_CMD_GET_VEHICLE_VARIABLE = 0xA4
_VAR_LANE_ID = 0x51
_VAR_LANEPOSITION = 0x56
_VAR_SPEED = 0x40
_VAR_LAST_STEP_VEHICLE_ID_LIST = 0x12

_NO_LANE = -1


class LaneReader(Protocol):
    """A zone reader answering lane by lane (small nets)."""

    on_lane: dict[str, Sequence[str]]
    """zone lane holding vehicles -> its vehicles, the one nearest the lane's end first"""

    def refresh(self) -> None: ...

    def position(self, vid: str) -> float: ...

    def speed(self, vid: str) -> float: ...


class FlatReader(Protocol):
    """A zone reader answering with arrays over all zone vehicles (large nets)."""

    ids: list[str]
    """the vehicles on zone lanes, in no particular order"""
    lane: np.ndarray
    """each one's lane, as its index in the reader's lane list"""
    position: np.ndarray
    """each one's position on its lane (m from the lane's start)"""

    def refresh(self) -> None: ...

    def speeds(self, ids: list[str]) -> np.ndarray: ...


ZoneReader = LaneReader | FlatReader


def _compiled(api: Any, name: str, fallback: Any) -> Any:
    """The compiled function behind a libsumo Python wrapper, when it is there."""
    return getattr(getattr(api, "_libsumo", None), name, fallback)


class LaneListReader:
    """Where the zones' vehicles are, for libsumo: each zone lane's vehicle list by
    subscription, lane position and speed by getter, asked only of vehicles inside a zone.
    In-process getters cost less than building a context subscription's results
    (``python benchmarks/env_overhead.py --breakdown``)."""

    def __init__(self, api: Any, lanes: set[str]) -> None:
        self._api = api
        for lane in sorted(lanes):
            api.lane.subscribe(lane, [_VAR_LAST_STEP_VEHICLE_ID_LIST])
        self.position = _compiled(api, "vehicle_getLanePosition", api.vehicle.getLanePosition)
        self.speed = _compiled(api, "vehicle_getSpeed", api.vehicle.getSpeed)
        self.on_lane: dict[str, Sequence[str]] = {}
        """zone lane -> its vehicles, the one nearest the lane's end first"""

    def refresh(self) -> None:
        self.on_lane = {
            lane: ids[::-1]
            for lane, found in self._api.lane.getAllSubscriptionResults().items()
            if (ids := found[_VAR_LAST_STEP_VEHICLE_ID_LIST])
        }


class VehicleReader:
    """Where the zones' vehicles are, for libsumo on a large net: every vehicle's lane by
    getter, then the lane position of those on a zone lane. Its cost grows with the vehicles
    in the net, not with the zone lanes, of which a large net has thousands, mostly empty
    (``python benchmarks/large_net.py``); getters cost less than subscribing every vehicle."""

    def __init__(self, api: Any, lanes: Sequence[str]) -> None:
        self.row = {lane: k for k, lane in enumerate(lanes)}
        self.ids: list[str] = []
        self.lane = np.zeros(0, np.int64)
        self.position = np.zeros(0, np.float64)
        self._ids = _compiled(api, "vehicle_getIDList", api.vehicle.getIDList)
        self._lane = _compiled(api, "vehicle_getLaneID", api.vehicle.getLaneID)
        self._position = _compiled(api, "vehicle_getLanePosition", api.vehicle.getLanePosition)
        self._speed = _compiled(api, "vehicle_getSpeed", api.vehicle.getSpeed)

    def refresh(self) -> None:
        every = list(self._ids())
        rows = np.fromiter(
            map(self.row.get, map(self._lane, every), itertools.repeat(_NO_LANE)),
            np.int64, len(every),
        )  # fmt: skip
        near = rows != _NO_LANE
        self.ids = ids = list(itertools.compress(every, near.tolist()))
        self.lane = rows[near]
        self.position = np.fromiter(map(self._position, ids), np.float64, len(ids))

    def speeds(self, ids: list[str]) -> np.ndarray:
        return np.fromiter(map(self._speed, ids), np.float64, len(ids))


class ContextReader:
    """Where the zones' vehicles are, for traci, where every getter is a socket round trip:
    one context subscription per junction brings the vehicles near it with their lane, lane
    position and speed."""

    def __init__(self, api: Any, junctions: list[str], radius: float) -> None:
        self._api = api
        self._junctions = junctions
        for junction in junctions:
            api.junction.subscribeContext(
                junction,
                _CMD_GET_VEHICLE_VARIABLE,
                radius,
                [_VAR_LANE_ID, _VAR_LANEPOSITION, _VAR_SPEED],
            )
        self._values: dict[str, dict[int, Any]] = {}
        self.on_lane: dict[str, Sequence[str]] = {}

    def position(self, vid: str) -> float:
        return float(self._values[vid][_VAR_LANEPOSITION])

    def speed(self, vid: str) -> float:
        return float(self._values[vid][_VAR_SPEED])

    def refresh(self) -> None:
        values: dict[str, dict[int, Any]] = {}
        for junction in self._junctions:
            values.update(self._api.junction.getContextSubscriptionResults(junction))
        by_lane: dict[str, list[tuple[float, str]]] = {}
        for vid, v in values.items():
            by_lane.setdefault(v[_VAR_LANE_ID], []).append((-v[_VAR_LANEPOSITION], vid))
        self._values = values
        self.on_lane = {lane: [vid for _, vid in sorted(found)] for lane, found in by_lane.items()}


LANE_READER_MAX_LANES = 200
"""Zones of more lanes than this (large nets) are read all at once (libsumo)."""


def agents_by_lane(lanes: dict[str, Iterable[str]]) -> dict[str, tuple[str, ...]]:
    """Zone lane -> the agents whose zone holds it, from agent -> its zone lanes."""
    found: dict[str, list[str]] = {}
    for agent, agent_lanes in lanes.items():
        for lane in agent_lanes:
            found.setdefault(lane, []).append(agent)
    return {lane: tuple(agents) for lane, agents in found.items()}


def is_large(backend: str, lanes: Sequence[str]) -> bool:
    """Whether a net's zones are read all at once (:class:`FlatReader`) rather than lane by
    lane: libsumo and more zone lanes than :data:`LANE_READER_MAX_LANES`."""
    return backend == "libsumo" and len(lanes) > LANE_READER_MAX_LANES


def make_zone_reader(
    api: Any, backend: str, lanes: Sequence[str], junctions: list[str], radius: float
) -> ZoneReader:
    """The reader that suits the backend and the number of zone lanes."""
    if backend != "libsumo":
        return ContextReader(api, junctions, radius)
    if is_large(backend, lanes):
        return VehicleReader(api, lanes)
    return LaneListReader(api, set(lanes))


class ExitQueues:
    """How far a standing queue on each movement's exit edge reaches back: on its fullest
    lane, halted vehicles times their spacing over the lane's length, at most 1 (the queue
    of the junction downstream has reached this one). Read from SUMO when a token
    observation asks for it, at most once per edge and step; lane lengths once per env."""

    def __init__(self, vehicle_spacing: float) -> None:
        self.vehicle_spacing = vehicle_spacing
        self._api: Any = None
        self._lanes: dict[str, list[tuple[str, float]]] = {}
        """edge -> (lane, vehicles it holds)"""
        self._now: dict[str, float] = {}

    def start(self, api: Any) -> None:
        """A new simulation: forget the last step's readings."""
        self._api = api
        self._now = {}

    def step(self) -> None:
        """After each simulation step."""
        self._now = {}

    def share(self, edge: str) -> float:
        value = self._now.get(edge)
        if value is None:
            api = self._api
            lanes = self._lanes.get(edge)
            if lanes is None:
                names = [f"{edge}_{i}" for i in range(api.edge.getLaneNumber(edge))]
                lanes = self._lanes[edge] = [
                    (lane, max(api.lane.getLength(lane) / self.vehicle_spacing, 1.0))
                    for lane in names
                ]
            halted = api.lane.getLastStepHaltingNumber
            value = min(max(halted(lane) / room for lane, room in lanes), 1.0)
            self._now[edge] = value
        return value
