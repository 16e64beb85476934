"""Reading every agent's zone after a step: who is in each zone, who entered, who was released.

Two trackers give the same zones, rewards and passages (``tests/test_real_nets.py`` runs a
net through both), each paired with its kind of zone reader (:mod:`cvtsc_bench.zones`):

* :class:`AgentZones` (small nets): agent by agent in Python, each zone a sorted list of
  rows; cheapest where a few agents hold a few dozen vehicles.
* :class:`ZoneTracker` (large nets): all agents at once, one step's (agent, vehicle) pairs as
  arrays; the slot observations are written from them in one go
  (:class:`cvtsc_bench.observation.SlotBlock`) and an agent's rows are made only when asked.
  numpy's cost per call makes this dearer than the Python loop on a single junction and
  cheaper with hundreds (``python benchmarks/large_net.py``).

Both call a vehicle *released* by a junction when it leaves the zone onto one of the
junction's exits, record its passage and hand (vehicle, travel time τ) to the reward.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np

from cvtsc_bench.agent import AgentState
from cvtsc_bench.network import Intersection, movements_by_edges
from cvtsc_bench.records import Passage, VehicleRecord, ZoneRow
from cvtsc_bench.vehicle_log import VehicleLog
from cvtsc_bench.zones import FlatReader, LaneReader, agents_by_lane

_VEHICLE_BITS = 32
"""A pair's key is its agent's index shifted by this, plus its vehicle's number."""


class RouteMovements:
    """The movement a vehicle takes through each junction, from its route (each vehicle's
    route scanned once for all junctions)."""

    def __init__(self, agents: Sequence[AgentState]) -> None:
        self.agents = list(agents)
        self._passing = movements_by_edges(s.inter for s in self.agents)
        """(from edge, to edge) -> each (agent, movement) it is"""
        self.reset()

    def reset(self) -> None:
        self._found: dict[str, dict[int, int]] = {}
        """vehicle -> agent -> the movement its route takes there"""

    def of(self, a: int, vid: str, lane: str, record: VehicleRecord | None, api: Any) -> int:
        """Index of the movement vehicle ``vid`` on zone lane ``lane`` takes through agent
        ``a`` (-1 if none)."""
        inter = self.agents[a].inter
        movement = inter.internal_movement.get(lane, -1)
        if movement >= 0:
            return movement
        if record is None:  # not scheduled by the env: ask SUMO each time
            for edges in itertools.pairwise(api.vehicle.getRoute(vid)):
                found = inter.movement_by_edges.get(edges)
                if found is not None:
                    return found
            return -1
        by_agent = self._found.get(vid)
        if by_agent is None:
            if not record.route:  # a trip: SUMO chose the route
                record.route = tuple(api.vehicle.getRoute(vid))
            by_agent = self._found[vid] = {}
            for edges in itertools.pairwise(record.route):
                for agent, m in self._passing.get(edges, ()):
                    by_agent.setdefault(agent, m)
        return by_agent.get(a, -1)


def _release(
    inter: Intersection, vid: str, movement: int, log: VehicleLog, now: float, api: Any
) -> float | None:
    """τ of a vehicle that left the zone of ``inter``, if it left onto one of the exits
    (recording its passage); None if it did not (or arrived, or is unknown)."""
    record = log.get(vid)
    if record is None or record.arrival is not None:
        return None
    if road_of(api, vid) not in inter.outgoing_edges:
        return None
    t_ref = record.scheduled if record.last_release is None else record.last_release
    record.passages.append(Passage(inter.id, movement, t_ref, now))
    record.last_release = now
    return now - t_ref


class AgentZones:
    """Small nets' zones, agent by agent, from a lane reader (see the module docstring)."""

    def __init__(self, agents: Sequence[AgentState]) -> None:
        self.agents = list(agents)
        self.lanes = list(dict.fromkeys(lane for s in self.agents for lane in s.lanes))
        """the zone lanes"""
        self._lane_agents = agents_by_lane({a: s.lanes for a, s in enumerate(self.agents)})
        """zone lane -> the agents (by index) whose zone holds it (zones may overlap)"""
        self._movements = RouteMovements(self.agents)
        self.reset()

    def reset(self) -> None:
        """A new episode: every zone empty."""
        n = len(self.agents)
        self._tracked: list[dict[str, tuple[float, bool, int]]] = [{} for _ in range(n)]
        """per agent: vehicle in the zone -> (time it entered, is CAV, movement or -1)"""
        self._zones: list[list[ZoneRow]] = [[] for _ in range(n)]
        self._has_cav = [False] * n
        self.count = [0] * n
        self.active: list[int] = []
        """agents with vehicles in their zone after the last step"""
        self._movements.reset()

    def refresh(
        self, reader: LaneReader, log: VehicleLog, now: float, api: Any
    ) -> dict[int, list[tuple[str, float]]]:
        """Read the zones after a step; return the agents (by index) that vehicles left,
        each with the (vehicle, τ) pairs it released, and record the passages."""
        busy: dict[int, list[str]] = {}
        """agent -> its zone lanes that hold vehicles now"""
        lane_agents = self._lane_agents
        for lane in reader.on_lane:
            for a in lane_agents.get(lane, ()):
                busy.setdefault(a, []).append(lane)
        visit = set(busy).union(a for a in self.active if self._tracked[a])
        released: dict[int, list[tuple[str, float]]] = {}
        active = []
        for a in sorted(visit):
            gone = self._observe(a, busy.get(a, []), reader, log, now, api)
            if gone is not None:
                released[a] = gone
            if self.count[a]:
                active.append(a)
        self.active = active
        return released

    def _observe(
        self, a: int, busy_lanes: list[str], reader: LaneReader, log: VehicleLog, now: float,
        api: Any,
    ) -> list[tuple[str, float]] | None:  # fmt: skip
        """Refresh agent ``a``'s zone from its ``busy_lanes``; return the vehicles it released
        with τ, or None if no vehicle left its zone.

        Runs every second for every agent with vehicles near, so rows are made with
        ``tuple.__new__``. Lanes are read in segment order and each lane's vehicles nearest to
        the stop line first, so the rows come out sorted by (segment, distance), and reading
        a lane stops at the first vehicle beyond the zone.
        """
        agent = self.agents[a]
        on_lane, position, speed = reader.on_lane, reader.position, reader.speed
        tracked = self._tracked[a]
        zone: list[ZoneRow] = []
        row = tuple.__new__
        new: list[tuple[str, str, int]] = []
        """vehicles that entered this step: (id, lane, place in the zone)"""
        has_cav = False
        lanes = agent.lanes
        if len(busy_lanes) > 1:
            busy_lanes.sort(key=lambda lane: lanes[lane][0])
        for lane in busy_lanes:
            seg, base, limit, _stop_at = lanes[lane]
            for vid in on_lane[lane]:
                distance = base - position(vid)
                if distance > limit:
                    break  # beyond the zone, and so is everyone behind it
                static = tracked.get(vid)
                if static is None:  # entered this step: completed below
                    new.append((vid, lane, len(zone)))
                    zone.append((seg, distance, vid, speed(vid)))
                    continue
                has_cav = has_cav or static[1]
                zone.append(row(ZoneRow, (seg, distance, vid, speed(vid), *static, lane)))
        # by id: the order the vectorised tracker releases them in (rewards sum alike)
        for vid, lane, place in sorted(new):
            record = log.get(vid)
            static = tracked[vid] = (
                now, bool(record and record.is_cav), self._movements.of(a, vid, lane, record, api)
            )  # fmt: skip
            has_cav = has_cav or static[1]
            zone[place] = row(ZoneRow, (*zone[place], *static, lane))
        self._zones[a] = zone
        self._has_cav[a] = has_cav
        self.count[a] = len(zone)
        if len(tracked) == len(zone):
            return None
        inside = {z.id for z in zone}
        released: list[tuple[str, float]] = []
        for vid in [v for v in tracked if v not in inside]:  # in the order they entered
            tau = _release(agent.inter, vid, tracked.pop(vid)[2], log, now, api)
            if tau is not None:
                released.append((vid, tau))
        return released

    def rows(self, a: int) -> list[ZoneRow]:
        """Agent ``a``'s zone after the last step, sorted by (segment, distance)."""
        return self._zones[a]

    def has_cav(self) -> list[bool]:
        """Per agent: a CAV is in its zone."""
        return self._has_cav


class ZoneTracker:
    """Large nets' zones, all agents at once, from a flat reader (see the module docstring).

    Each zone lane has one *entry* per agent whose zone holds it (zones may overlap): the
    agent, the lane's segment in that agent's layout and where the zone ends on it. One
    step's pairs are stored sorted by (agent, segment, distance) in ``agent``, ``entry``,
    ``distance``, ``speed``, ``entered``, ``is_cav``, ``movement`` and ``vehicle`` (an index
    into ``ids``); ``start[a]`` and ``count[a]`` give agent ``a``'s slice.
    """

    def __init__(self, agents: Sequence[AgentState]) -> None:
        self.agents = list(agents)
        by_lane: dict[str, list[tuple[int, int, float, float]]] = {}
        for a, state in enumerate(self.agents):
            for lane, place in state.lanes.items():
                by_lane.setdefault(lane, []).append((a, place.segment, place.base, place.limit))
        self.lanes = list(by_lane)
        """the zone lanes, in the order the zone reader numbers them"""
        entries = [entry for found in by_lane.values() for entry in found]
        counts = np.array([len(found) for found in by_lane.values()], dtype=np.int64)
        self._lane_entries = counts
        self._lane_first = np.cumsum(counts) - counts
        self.entry_agent = np.array([e[0] for e in entries], dtype=np.int64)
        self.entry_segment = np.array([e[1] for e in entries], dtype=np.int64)
        self._entry_base = np.array([e[2] for e in entries], dtype=np.float64)
        self._entry_limit = np.array([e[3] for e in entries], dtype=np.float64)
        self.entry_lane = [lane for lane, found in by_lane.items() for _ in found]
        width = max((len(s.inter.segments) for s in self.agents), default=0) + 1
        self._order_key = self.entry_agent * width + self.entry_segment
        """entry -> rank of its (agent, segment): the zone's sort order before distance"""
        self._movements = RouteMovements(self.agents)
        self.reset()

    @property
    def active(self) -> list[int]:
        """Agents with vehicles in their zone after the last step."""
        return np.flatnonzero(self.count).tolist()

    def reset(self) -> None:
        """A new episode: every zone empty, no vehicle known."""
        self._number: dict[str, int] = {}
        """vehicle id -> its number in this episode (the order it was first seen in)"""
        self.ids: list[str] = []
        empty_i, empty_f = np.zeros(0, np.int64), np.zeros(0, np.float64)
        self.agent = self.entry = self.movement = self.vehicle = empty_i
        self.distance = self.speed = self.entered = empty_f
        self.is_cav = np.zeros(0, bool)
        self.start = self.count = np.zeros(len(self.agents), np.int64)
        self._keys = empty_i
        """this step's pair keys, sorted (the next step's entries and exits are found by it)"""
        self._key_order = empty_i
        """position in the zone order of each sorted key"""
        self._rows: dict[int, list[ZoneRow]] = {}
        self._columns: list[tuple] | None = None
        """every pair's row values, made when rows are first asked for in a step"""
        self._movements.reset()

    def refresh(
        self, reader: FlatReader, log: VehicleLog, now: float, api: Any
    ) -> dict[int, list[tuple[str, float]]]:
        """Read the zones after a step; return the agents (by index) that released
        vehicles, each with its (vehicle, travel time τ) pairs, and record the passages.

        An agent's pairs are sorted by segment, then by distance to the stop line (equal
        distances in the reader's order), as the observation and the actuators expect.
        """
        ids, position = reader.ids, reader.position
        n = len(ids)
        # one pair per vehicle and agent whose zone holds its lane
        per_vehicle = self._lane_entries[reader.lane]
        vehicle = np.repeat(np.arange(n, dtype=np.int64), per_vehicle)
        first = np.repeat(self._lane_first[reader.lane], per_vehicle)
        rank = np.arange(len(vehicle), dtype=np.int64) - np.repeat(
            np.cumsum(per_vehicle) - per_vehicle, per_vehicle
        )
        entry = first + rank
        distance = self._entry_base[entry] - position[vehicle]
        inside = distance <= self._entry_limit[entry]
        vehicle, entry, distance = vehicle[inside], entry[inside], distance[inside]
        order = np.lexsort((distance, self._order_key[entry]))
        vehicle, entry, distance = vehicle[order], entry[order], distance[order]
        agent = self.entry_agent[entry]
        # speeds, asked once per vehicle in a zone
        needed = np.zeros(n, bool)
        needed[vehicle] = True
        asked = np.flatnonzero(needed)
        speeds = np.zeros(n, np.float64)
        speeds[asked] = reader.speeds(list(map(ids.__getitem__, asked.tolist())))
        # which pairs were there a step ago: keys by vehicle number
        numbers = self._numbers(ids)
        keys = (agent << _VEHICLE_BITS) + numbers[vehicle]
        key_order = np.argsort(keys, kind="stable")
        sorted_keys = keys[key_order]
        old = self._keys
        at = np.searchsorted(old, sorted_keys)
        at_safe = np.minimum(at, len(old) - 1) if len(old) else at
        stayed = (old[at_safe] == sorted_keys) if len(old) else np.zeros(len(keys), bool)
        entered = np.empty(len(keys), np.float64)
        is_cav = np.empty(len(keys), bool)
        movement = np.empty(len(keys), np.int64)
        from_old = self._key_order[at_safe[stayed]]
        where = key_order[stayed]
        entered[where] = self.entered[from_old]
        is_cav[where] = self.is_cav[from_old]
        movement[where] = self.movement[from_old]
        for z in key_order[~stayed].tolist():  # entered this step
            vid = ids[vehicle[z]]
            record = log.get(vid)
            entered[z] = now
            is_cav[z] = bool(record and record.is_cav)
            movement[z] = self._movements.of(agent[z], vid, self.entry_lane[entry[z]], record, api)
        released = self._releases(old, sorted_keys, log, now, api)
        self.ids, self.vehicle, self.entry, self.agent = ids, vehicle, entry, agent
        self.distance, self.speed = distance, speeds[vehicle]
        self.entered, self.is_cav, self.movement = entered, is_cav, movement
        self._keys, self._key_order = sorted_keys, key_order
        self.count = np.bincount(agent, minlength=len(self.agents))
        self.start = np.cumsum(self.count) - self.count
        self._rows = {}
        self._columns = None
        return released

    def _numbers(self, ids: list[str]) -> np.ndarray:
        """Each vehicle's number in this episode (new vehicles get the next ones)."""
        number = self._number
        found = list(map(number.get, ids))
        if None in found:
            for k, vid in enumerate(ids):
                if found[k] is None:
                    found[k] = number[vid] = len(number)
        return np.array(found, dtype=np.int64)

    def _releases(
        self, old: np.ndarray, now_keys: np.ndarray, log: VehicleLog, now: float, api: Any
    ) -> dict[int, list[tuple[str, float]]]:
        """Pairs gone since the last step: a vehicle now on one of the junction's exits is
        released; its passage is recorded. Agents in order, each agent's vehicles in the
        order they entered (then by id), as the rewards sum them."""
        if not len(old):
            return {}
        at = np.minimum(np.searchsorted(now_keys, old), max(len(now_keys) - 1, 0))
        gone = np.flatnonzero(now_keys[at] != old) if len(now_keys) else np.arange(len(old))
        if not len(gone):
            return {}
        where = self._key_order[gone]
        left = sorted(zip(self.agent[where].tolist(), self.entered[where].tolist(),
                          [self.ids[v] for v in self.vehicle[where].tolist()],
                          self.movement[where].tolist(), strict=True))  # fmt: skip
        released: dict[int, list[tuple[str, float]]] = {}
        for a, _entered, vid, movement in left:
            found = released.setdefault(a, [])
            tau = _release(self.agents[a].inter, vid, movement, log, now, api)
            if tau is not None:
                found.append((vid, tau))
        return released

    def rows(self, a: int) -> list[ZoneRow]:
        """Agent ``a``'s zone snapshot as rows, sorted by (segment, distance). The first ask
        in a step turns the arrays into lists once for every agent."""
        if self._columns is None:
            lane, segment, ids = self.entry_lane, self.entry_segment.tolist(), self.ids
            entry = self.entry.tolist()
            self._columns = list(zip(
                [segment[e] for e in entry], self.distance.tolist(),
                [ids[v] for v in self.vehicle.tolist()], self.speed.tolist(),
                self.entered.tolist(), self.is_cav.tolist(), self.movement.tolist(),
                [lane[e] for e in entry], strict=True,
            ))  # fmt: skip
        found = self._rows.get(a)
        if found is None:
            i = int(self.start[a])
            row = tuple.__new__
            found = self._rows[a] = [
                row(ZoneRow, r) for r in self._columns[i : i + int(self.count[a])]
            ]
        return found

    def has_cav(self) -> np.ndarray:
        """Per agent: a CAV is in its zone."""
        return np.bincount(self.agent, weights=self.is_cav, minlength=len(self.agents)) > 0


def road_of(api: Any, vid: str) -> str:
    """The edge a vehicle is on ("" once it is gone)."""
    try:
        return str(api.vehicle.getRoadID(vid))
    except Exception:  # vehicle gone (collision removal)
        return ""
