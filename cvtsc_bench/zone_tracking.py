"""Reading every agent's zone after a step, in one pass: who is in each zone, who entered,
who was released.

:class:`ZoneTracker` keeps one step's zones of all agents as arrays with one entry per
(agent, vehicle) pair, sorted by agent, segment and distance to the stop line. The paper's
slot observations are written from these arrays for all agents at once
(:class:`cvtsc_bench.observation.SlotBlock`); an agent's rows (:class:`ZoneRow`) are made from
them only when something asks (a courtesy actuator, the token encoder, ``zone_vehicles``).
Python runs per vehicle only to read SUMO and for the pairs that entered or left a zone.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np

from cvtsc_bench.agent import AgentState
from cvtsc_bench.records import Passage, ZoneRow
from cvtsc_bench.vehicle_log import VehicleLog
from cvtsc_bench.zones import ZoneReader

_VEHICLE_BITS = 32
"""A pair's key is its agent's index shifted by this, plus its vehicle's number."""


def movement_for(agent: AgentState, vid: str, lane: str, log: VehicleLog, api: Any) -> int:
    """Index of the movement a vehicle takes through ``agent`` (-1 if none)."""
    inter = agent.inter
    movement = inter.internal_movement.get(lane, -1)
    if movement >= 0:
        return movement
    record = log.get(vid)
    if record is not None and not record.route:  # a trip: SUMO chose the route
        record.route = tuple(api.vehicle.getRoute(vid))
    route = record.route if record else tuple(api.vehicle.getRoute(vid))
    for a, b in itertools.pairwise(route):
        found = inter.movement_index(a, b)  # None unless a -> b passes this junction
        if found is not None:
            return found
    return -1


class ZoneTracker:
    """All agents' zones, refreshed once per step from the zone reader.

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
        self.lane_row = {lane: k for k, lane in enumerate(by_lane)}
        """zone lane -> its row in the lane table"""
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
        self.reset()

    def reset(self) -> None:
        """A new episode: every zone empty, no vehicle known."""
        self._number: dict[str, int] = {}
        """vehicle id -> its number in this episode"""
        self._names: list[str] = []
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

    def refresh(
        self, reader: ZoneReader, log: VehicleLog, now: float, api: Any
    ) -> dict[int, list[tuple[str, float]]]:
        """Read the zones after a step; return the agents (by index) that released
        vehicles, each with its (vehicle, travel time τ) pairs, and record the passages.

        An agent's pairs come lane by lane in segment order, and each lane's vehicles nearest
        to the stop line first (a lane holds one segment), so the snapshot is sorted by
        (segment, distance) as the observation and the actuators expect.
        """
        on_lane, lane_row = reader.on_lane, self.lane_row
        lanes = [lane for lane in on_lane if lane in lane_row]
        groups = [on_lane[lane] for lane in lanes]
        ids = list(itertools.chain.from_iterable(groups))
        n = len(ids)
        position = np.fromiter(map(reader.position, ids), np.float64, n)
        vehicle_lane = np.repeat(
            np.fromiter(map(lane_row.__getitem__, lanes), np.int64, len(lanes)),
            np.fromiter(map(len, groups), np.int64, len(groups)),
        )
        # one pair per vehicle and agent whose zone holds its lane
        per_vehicle = self._lane_entries[vehicle_lane]
        vehicle = np.repeat(np.arange(n, dtype=np.int64), per_vehicle)
        first = np.repeat(self._lane_first[vehicle_lane], per_vehicle)
        rank = np.arange(len(vehicle), dtype=np.int64) - np.repeat(
            np.cumsum(per_vehicle) - per_vehicle, per_vehicle
        )
        entry = first + rank
        distance = self._entry_base[entry] - position[vehicle]
        inside = distance <= self._entry_limit[entry]
        vehicle, entry, distance = vehicle[inside], entry[inside], distance[inside]
        order = np.argsort(self._order_key[entry], kind="stable")
        vehicle, entry, distance = vehicle[order], entry[order], distance[order]
        agent = self.entry_agent[entry]
        # speeds, asked once per vehicle in a zone
        needed = np.zeros(n, bool)
        needed[vehicle] = True
        asked = np.flatnonzero(needed)
        speeds = np.zeros(n, np.float64)
        speeds[asked] = np.fromiter(map(reader.speed, map(ids.__getitem__, asked.tolist())),
                                    np.float64, len(asked))  # fmt: skip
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
            state = self.agents[agent[z]]
            record = log.get(vid)
            entered[z] = now
            is_cav[z] = bool(record and record.is_cav)
            movement[z] = movement_for(state, vid, self.entry_lane[entry[z]], log, api)
        released = self._releases(old, sorted_keys, log, now, api)
        self.ids, self.vehicle, self.entry, self.agent = ids, vehicle, entry, agent
        self.distance, self.speed = distance, speeds[vehicle]
        self.entered, self.is_cav, self.movement = entered, is_cav, movement
        self._keys, self._key_order = sorted_keys, key_order
        self.count = np.bincount(agent, minlength=len(self.agents))
        self.start = np.cumsum(self.count) - self.count
        self._rows = {}
        return released

    def _numbers(self, ids: list[str]) -> np.ndarray:
        """Each vehicle's number in this episode (new vehicles get the next ones)."""
        number = self._number
        found = list(map(number.get, ids))
        if None in found:
            for k, vid in enumerate(ids):
                if found[k] is None:
                    found[k] = number[vid] = len(self._names)
                    self._names.append(vid)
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
            record = log.get(vid)
            if record is None or record.arrival is not None:
                continue
            inter = self.agents[a].inter
            if road_of(api, vid) in inter.outgoing_edges:
                t_ref = record.scheduled if record.last_release is None else record.last_release
                record.passages.append(Passage(inter.id, movement, t_ref, now))
                record.last_release = now
                found.append((vid, now - t_ref))
        return released

    def rows(self, a: int) -> list[ZoneRow]:
        """Agent ``a``'s zone snapshot as rows, sorted by (segment, distance)."""
        found = self._rows.get(a)
        if found is None:
            i = int(self.start[a])
            j = i + int(self.count[a])
            entry = self.entry[i:j].tolist()
            segment, lane = self.entry_segment, self.entry_lane
            row = tuple.__new__
            found = self._rows[a] = [
                row(ZoneRow, (int(segment[e]), d, self.ids[v], s, t, c, m, lane[e]))
                for e, d, v, s, t, c, m in zip(
                    entry, self.distance[i:j].tolist(), self.vehicle[i:j].tolist(),
                    self.speed[i:j].tolist(), self.entered[i:j].tolist(),
                    self.is_cav[i:j].tolist(), self.movement[i:j].tolist(), strict=True,
                )
            ]  # fmt: skip
        return found

    def has_cav(self) -> np.ndarray:
        """Per agent: a CAV is in its zone."""
        return np.bincount(self.agent, weights=self.is_cav, minlength=len(self.agents)) > 0


def road_of(api: Any, vid: str) -> str:
    try:
        return str(api.vehicle.getRoadID(vid))
    except Exception:  # vehicle gone (collision removal)
        return ""
