"""Reading where the vehicles near each junction are, once per step: the zone readers.

Each reader answers, after a simulation step, which vehicles are on each zone lane (nearest
to the lane's end first) and their lane position and speed. Which one runs depends on the
backend and the net's size (:func:`make_zone_reader`); all give the same answers (tested).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

# traci constants (plain ints, identical for libsumo)
_CMD_GET_VEHICLE_VARIABLE = 0xA4
_VAR_LANE_ID = 0x51
_VAR_LANEPOSITION = 0x56
_VAR_SPEED = 0x40
_VAR_LAST_STEP_VEHICLE_ID_LIST = 0x12


class LaneListReader:
    """Where the zones' vehicles are, for libsumo: each zone lane's vehicle list by
    subscription, lane position and speed by getter, asked only of vehicles inside a zone.
    In-process getters cost less than building a context subscription's results
    (``python benchmarks/env_overhead.py --breakdown``)."""

    def __init__(self, api: Any, lanes: set[str]) -> None:
        self._api = api
        for lane in sorted(lanes):
            api.lane.subscribe(lane, [_VAR_LAST_STEP_VEHICLE_ID_LIST])
        # the compiled functions behind libsumo's Python wrappers, when they are there
        compiled = getattr(api, "_libsumo", None)
        self.position = getattr(compiled, "vehicle_getLanePosition", api.vehicle.getLanePosition)
        self.speed = getattr(compiled, "vehicle_getSpeed", api.vehicle.getSpeed)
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
    getter, then lane position (and speed, when asked) of those on a zone lane. Its cost
    grows with the vehicles in the net, not with the zone lanes, of which a large net has
    thousands, mostly empty (``python benchmarks/large_net.py``); getters cost less than
    subscribing every vehicle."""

    def __init__(self, api: Any, lanes: set[str]) -> None:
        self._lanes = lanes
        compiled = getattr(api, "_libsumo", None)
        self._ids = getattr(compiled, "vehicle_getIDList", api.vehicle.getIDList)
        self._lane = getattr(compiled, "vehicle_getLaneID", api.vehicle.getLaneID)
        self._position = getattr(compiled, "vehicle_getLanePosition", api.vehicle.getLanePosition)
        self.speed = getattr(compiled, "vehicle_getSpeed", api.vehicle.getSpeed)
        self._positions: dict[str, float] = {}
        self.on_lane: dict[str, Sequence[str]] = {}

    def position(self, vid: str) -> float:
        return self._positions[vid]

    def refresh(self) -> None:
        lanes, lane_of, position_of = self._lanes, self._lane, self._position
        positions: dict[str, float] = {}
        by_lane: dict[str, list[tuple[float, str]]] = {}
        for vid in self._ids():
            lane = lane_of(vid)
            if lane in lanes:
                at = positions[vid] = position_of(vid)
                by_lane.setdefault(lane, []).append((-at, vid))
        self._positions = positions
        self.on_lane = {lane: [vid for _, vid in sorted(found)] for lane, found in by_lane.items()}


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
"""Zones of more lanes than this (large nets) are read vehicle by vehicle (libsumo)."""


class ZoneReader(Protocol):
    """What the env asks of a zone reader."""

    on_lane: dict[str, Sequence[str]]
    """zone lane holding vehicles -> its vehicles, the one nearest the lane's end first"""

    def refresh(self) -> None: ...

    def position(self, vid: str) -> float: ...

    def speed(self, vid: str) -> float: ...


def make_zone_reader(
    api: Any, backend: str, lanes: set[str], junctions: list[str], radius: float
) -> ZoneReader:
    """The reader that suits the backend and the number of zone lanes."""
    if backend != "libsumo":
        return ContextReader(api, junctions, radius)
    if len(lanes) > LANE_READER_MAX_LANES:
        return VehicleReader(api, lanes)
    return LaneListReader(api, lanes)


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
