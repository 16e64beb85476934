"""One agent's state in the env: its lanes, observation layout, zone snapshot, stops, phase.

The env keeps one :class:`AgentState` per intersection; the actuators read and update it.
"""

from __future__ import annotations

import math
from array import array

import numpy as np
from gymnasium import spaces

from cvtsc_bench.network import Intersection

TIME_SCALE = 100.0
"""s: time in zone is observed in units of 100 s."""
FEATURES = ("present", "distance", "speed", "time_in_zone", "is_cav")
"""Per-vehicle features of one observation slot, followed by a one-hot of its movement."""


class AgentState:
    """Per-intersection bookkeeping: lane lookup, observation layout, zone, stops."""

    def __init__(
        self, inter: Intersection, zone_range: float, duration: float, control: str
    ) -> None:
        self.inter = inter
        self.zone_range = zone_range
        self.control = control
        self.signals = control == "signals"
        """the env drives the lights phase by phase"""
        self.lights = control != "cav"
        """traffic lights rule (the env's or SUMO's own actuated program)"""
        self.phases = inter.signal_phases if self.signals else ()
        self.green_states = list(inter.program_states) if self.signals else []
        if not self.green_states:
            self.green_states = [self._green(phase) for phase in self.phases]
        # lane -> (segment, base, limit, stop position): the distance to the stop line is
        # base - lane position; in the zone iff distance <= limit; a stop can be set at the
        # stop position (the lane's end) only on lanes that end at this junction's stop line.
        self.lanes: dict[str, tuple[int, float, float, float]] = {}
        self.slot_start: list[int] = []
        slot = 0
        for k, seg in enumerate(inter.segments):
            if seg.kind == "approach":
                stop_at = seg.length if seg.offset == 0.0 and not seg.lane.startswith(":") else -1.0
                entry = (k, seg.offset + seg.length, zone_range - seg.centre_offset, stop_at)
            else:
                entry = (k, -seg.offset, math.inf, -1.0)
            self.lanes[seg.lane] = entry
            self.slot_start.append(slot)
            slot += seg.capacity
        self.capacity = [seg.capacity for seg in inter.segments]
        self.n_slots = slot
        self.n_features = len(FEATURES) + len(inter.movements)
        self.blank = array("f", bytes(4 * self.n_slots * self.n_features))
        self.offset = self.size = 0
        """where this agent's empty observation lies in a step's block of them (set by env)"""
        self.observation_space = self._space(duration)
        n_actions = {
            "cav": len(inter.actions), "signals": len(self.phases), "actuated": 1, "static": 1
        }  # fmt: skip
        self.action_space = spaces.Discrete(n_actions[control])
        self.n_actions = n_actions[control]
        self.reset()

    def _green(self, phase: frozenset[int]) -> str:
        """Signal state of a green phase: G for priority, g where it must yield, r otherwise."""
        chars = []
        for movement in self.inter.tls_links:
            if movement < 0 or movement not in phase:
                chars.append("r")
            elif self.inter.movements[movement].yields_to & phase:
                chars.append("g")
            else:
                chars.append("G")
        return "".join(chars)

    def amber_state(self, target: int) -> str:
        """Amber from the current phase towards ``target``: links losing green go yellow."""
        now, nxt = self.green_states[self.phase], self.green_states[target]
        return "".join("y" if c in "Gg" and n == "r" else c for c, n in zip(now, nxt, strict=True))

    def clearance_state(self, target: int) -> str:
        """All-red clearance: links losing green are red, new greens not yet given."""
        now, nxt = self.green_states[self.phase], self.green_states[target]
        return "".join(c if c in "Gg" and n in "Gg" else "r" for c, n in zip(now, nxt, strict=True))

    def _space(self, duration: float) -> spaces.Box:
        n_mov = len(self.inter.movements)
        internal = [s.offset + s.length for s in self.inter.segments if s.kind == "internal"]
        dist_low = -max(internal, default=0.0) / self.zone_range
        low = np.array([0.0, min(dist_low, 0.0), 0.0, 0.0, 0.0] + [0.0] * n_mov, np.float32)
        high = np.array([1.0, 1.0, 2.0, duration / TIME_SCALE, 1.0] + [1.0] * n_mov, np.float32)
        return spaces.Box(
            low=np.tile(low, self.n_slots), high=np.tile(high, self.n_slots), dtype=np.float32
        )

    def reset(self) -> None:
        self.tracked: dict[str, tuple[float, bool, int]] = {}
        """vehicle in the zone -> (time it entered, is CAV, movement index or -1)"""
        self.commanded: dict[str, tuple[str, float, int]] = {}
        self.zone: list[tuple[int, float, str, float, float, bool, int, str]] = []
        """(segment, distance, id, speed, entered, is CAV, movement, lane), sorted"""
        self.has_cav = False
        self.action = 0
        self.phase = 0
        """Signalized variant: the green phase shown (or left, during amber)."""
        self.amber_left = 0
        self.target = 0
