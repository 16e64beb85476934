"""What an agent sees: observation encoders, one object per agent.

:class:`SlotObservation` is the paper's fixed vector (Sec. III-B): the zone's lane segments
as slots, each slot a vehicle's features and a one-hot of its movement. An encoder owns its
layout and space and turns an agent's sorted zone snapshot into one observation; the env
asks nothing else of it, so a layout-free encoder (vehicle tokens) can take its place.
"""

from __future__ import annotations

from array import array
from typing import Any, Protocol

import numpy as np
from gymnasium import spaces

from cvtsc_bench.network import Intersection
from cvtsc_bench.records import ZoneRow

TIME_SCALE = 100.0
"""s: time in zone is observed in units of 100 s."""
REFERENCE_SPEED = 13.89
"""m/s (50 km/h): speeds are observed relative to this."""
FEATURES = ("present", "distance", "speed", "time_in_zone", "is_cav")
"""Per-vehicle features of one observation slot, followed by a one-hot of its movement."""


class ObservationEncoder(Protocol):
    """What the env asks of an agent's observation encoder."""

    space: spaces.Space
    size: int
    """Values in one (flat) observation."""

    def encode(self, zone: list[ZoneRow], now: float) -> Any: ...

    def empty(self, block: np.ndarray, offset: int) -> Any:
        """The observation of an empty zone; slot encoders hand out their part of ``block``
        (one zeroed array per step for all agents), from ``offset`` on."""
        ...


class SlotObservation:
    """The paper's observation for one intersection (see the module docstring)."""

    def __init__(
        self, inter: Intersection, zone_range: float, duration: float, cav_flag: bool
    ) -> None:
        """``cav_flag``: show which vehicles are CAVs (lights apply to everyone: no flag)."""
        self.inv_range = 1.0 / zone_range
        self.cav_flag = cav_flag
        self.capacity = [seg.capacity for seg in inter.segments]
        self.slot_start: list[int] = []
        slot = 0
        for seg in inter.segments:
            self.slot_start.append(slot)
            slot += seg.capacity
        self.n_slots = slot
        self.n_features = len(FEATURES) + len(inter.movements)
        self.size = self.n_slots * self.n_features
        self._blank = array("f", bytes(4 * self.size))
        self.space = self._space(inter, zone_range, duration)

    def _space(self, inter: Intersection, zone_range: float, duration: float) -> spaces.Box:
        n_mov = len(inter.movements)
        internal = [s.offset + s.length for s in inter.segments if s.kind == "internal"]
        dist_low = -max(internal, default=0.0) / zone_range
        low = np.array([0.0, min(dist_low, 0.0), 0.0, 0.0, 0.0] + [0.0] * n_mov, np.float32)
        high = np.array([1.0, 1.0, 2.0, duration / TIME_SCALE, 1.0] + [1.0] * n_mov, np.float32)
        return spaces.Box(
            low=np.tile(low, self.n_slots), high=np.tile(high, self.n_slots), dtype=np.float32
        )

    def empty(self, block: np.ndarray, offset: int) -> np.ndarray:
        return block[offset : offset + self.size]

    def encode(self, zone: list[Any], now: float) -> np.ndarray:
        """Fill the slots from the sorted zone snapshot.

        Runs every second for every agent with vehicles near: it writes into a fresh copy of
        a zeroed float32 buffer (a memcpy) and hands that memory to numpy without a copy.
        """
        flat = self._blank[:]
        n_feat = self.n_features
        filled = [0] * len(self.capacity)
        capacity = self.capacity
        slot_start = self.slot_start
        inv_range = self.inv_range
        inv_speed = 1.0 / REFERENCE_SPEED
        inv_time = 1.0 / TIME_SCALE
        cav_flag = self.cav_flag
        first_movement = len(FEATURES)
        for row in zone:
            seg, distance, speed, movement = row.segment, row.distance, row.speed, row.movement
            k = filled[seg]
            if k >= capacity[seg]:
                continue  # more vehicles than a jam holds (short vehicles): drop the farthest
            filled[seg] = k + 1
            i = (slot_start[seg] + k) * n_feat
            flat[i] = 1.0
            flat[i + 1] = distance * inv_range
            speed_ratio = speed * inv_speed
            flat[i + 2] = speed_ratio if speed_ratio < 2.0 else 2.0
            flat[i + 3] = (now - row.entered) * inv_time
            if row.is_cav and cav_flag:
                flat[i + 4] = 1.0
            if movement >= 0:
                flat[i + first_movement + movement] = 1.0
        return np.frombuffer(flat, dtype=np.float32)


class SlotBlock:
    """Writes the slot observations of all agents with vehicles near into one step's block at
    once, from a :class:`cvtsc_bench.zone_tracking.ZoneTracker`'s pairs: the same values as
    :meth:`SlotObservation.encode` gives each agent (``tests/test_env_api.py``).

    Per zone entry (an agent's lane) it keeps where that lane's slots lie in the agent's
    observation: its segment's first slot. Entries of agents with another encoder
    (tokens) are skipped; those agents encode their rows themselves.
    """

    def __init__(
        self, encoders: list[ObservationEncoder], entry_agent: np.ndarray, entry_segment: np.ndarray
    ) -> None:
        n = len(entry_agent)
        self.writes = np.zeros(n, bool)
        """entry -> its agent's observation is slots"""
        self.agent = entry_agent
        self.first = np.zeros(n, np.int64)
        self.capacity = np.zeros(n, np.int64)
        self.n_features = np.ones(n, np.int64)
        self.inv_range = np.zeros(n, np.float64)
        self.cav_flag = np.zeros(n, bool)
        for e, (a, seg) in enumerate(zip(entry_agent.tolist(), entry_segment.tolist(),
                                         strict=True)):  # fmt: skip
            encoder = encoders[a]
            if not isinstance(encoder, SlotObservation):
                continue
            self.writes[e] = True
            self.n_features[e] = encoder.n_features
            self.first[e] = encoder.slot_start[seg] * encoder.n_features
            self.capacity[e] = encoder.capacity[seg]
            self.inv_range[e] = encoder.inv_range
            self.cav_flag[e] = encoder.cav_flag
        self.any = bool(self.writes.any())

    def write(self, block: np.ndarray, place: np.ndarray, zones: Any, now: float) -> None:
        """Fill ``block`` (zeroed) with this step's slot observations of ``zones``, agent
        ``a``'s from ``place[a]`` on."""
        entry = zones.entry
        if not self.any or not len(entry):
            return
        # each pair's place in its lane (pairs come sorted by agent, lane, distance)
        n = len(entry)
        index = np.arange(n, dtype=np.int64)
        new_lane = np.empty(n, bool)
        new_lane[0] = True
        np.not_equal(entry[1:], entry[:-1], out=new_lane[1:])
        rank = index - np.maximum.accumulate(np.where(new_lane, index, 0))
        # more vehicles than a jam holds (short vehicles): the farthest get no slot
        keep = self.writes[entry] & (rank < self.capacity[entry])
        entry, rank = entry[keep], rank[keep]
        at = place[self.agent[entry]] + self.first[entry] + rank * self.n_features[entry]
        block[at] = 1.0
        block[at + 1] = zones.distance[keep] * self.inv_range[entry]
        block[at + 2] = np.minimum(zones.speed[keep] * (1.0 / REFERENCE_SPEED), 2.0)
        block[at + 3] = (now - zones.entered[keep]) * (1.0 / TIME_SCALE)
        cav = zones.is_cav[keep] & self.cav_flag[entry]
        block[at[cav] + 4] = 1.0
        movement = zones.movement[keep]
        moving = movement >= 0
        block[at[moving] + len(FEATURES) + movement[moving]] = 1.0
