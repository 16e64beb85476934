"""What every agent gets after a step: its zone read, then its observation, reward and infos.

:class:`StepOutputs` picks the zone tracker that suits the net (:mod:`cvtsc_bench.zone_tracking`),
reads the zones once per step and makes the agents' outputs: the agents with vehicles near or
a release get their own; the others (most of a large net's) an idle entry, made in bulk.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from cvtsc_bench.agent import AgentState
from cvtsc_bench.observation import SlotBlock
from cvtsc_bench.vehicle_log import VehicleLog
from cvtsc_bench.zone_tracking import AgentZones, ZoneTracker
from cvtsc_bench.zones import ZoneReader, is_large


class StepOutputs:
    """Every agent's observation, reward and infos after each step."""

    def __init__(
        self,
        agents: dict[str, AgentState],
        backend: str,
        reward: Callable[[Sequence[tuple[str, float]]], float],
    ) -> None:
        """``reward``: (vehicle, τ) pairs released -> the reward (``RewardConfig.of``)."""
        self.agents = agents
        self.names = list(agents)
        self.reward = reward
        states = list(agents.values())
        lanes = list(dict.fromkeys(lane for s in states for lane in s.lanes))
        self.zones: AgentZones | ZoneTracker = (
            ZoneTracker(states) if is_large(backend, lanes) else AgentZones(states)
        )
        """every agent's zone, read once per step"""
        for k, state in enumerate(states):
            state.zones, state.index = self.zones, k
        self.slots: SlotBlock | None = None
        """writes the slot observations of a large net's agents all at once"""
        if isinstance(self.zones, ZoneTracker):
            self.slots = SlotBlock([s.encoder for s in states], self.zones.entry_agent,
                                   self.zones.entry_segment)  # fmt: skip
        self.idle = IdleOutputs(agents)
        self.positions: dict[str, tuple[float, float]] | None = None
        """vehicle -> (x, y), filled when rendering"""
        self._active: list[int] = []
        """agents (by index) with vehicles in their zone after the last step"""

    def reset(self) -> None:
        """A new episode: every zone empty."""
        self.zones.reset()
        self._active = []

    def after_step(
        self, reader: ZoneReader, log: VehicleLog, now: float, api: Any
    ) -> tuple[dict[str, Any], dict[str, float], dict[str, dict]]:
        """Read the zones (``reader`` refreshed) and make (observations, rewards, infos)."""
        zones, names, agents = self.zones, self.names, self.agents
        released = zones.refresh(reader, log, now, api)  # type: ignore[arg-type]
        counts = zones.count
        active = zones.active
        if released:
            active = sorted(set(active).union(released))
        slots = self.slots
        observations, rewards, infos = self.idle.outputs(now, {names[a] for a in active})
        if slots is not None:
            slots.write(self.idle.block, self.idle.place, zones, now)
        has_cav = zones.has_cav()
        for a in self._active:  # emptied since the last step
            if not counts[a]:
                agents[names[a]].vehicles = 0
                agents[names[a]].has_cav = False
        reward, positions = self.reward, self.positions
        for a in active:
            agent_id = names[a]
            state = agents[agent_id]
            state.vehicles = int(counts[a])
            state.has_cav = bool(has_cav[a])
            if positions is not None:
                for row in state.zone:
                    positions[row.id] = api.vehicle.getPosition(row.id)
            if slots is None or not state.encoder.size:  # encoded from the agent's rows
                observations[agent_id] = state.encoder.encode(state.zone, now)
            gone = tuple(released.get(a, ()))
            rewards[agent_id] = reward(gone)
            infos[agent_id] = state.info(gone, now)
        self._active = active
        return observations, rewards, infos


class IdleOutputs:
    """One step's outputs for agents with nothing in their zone and no release (an empty
    zone, no CAV, no stop), made in bulk; the active agents overwrite their entries, so the
    keys keep the agents' order. Slot observations are slices of one zeroed block per step
    (new data every step, as Gymnasium's checker asks), which :class:`SlotBlock` fills on a
    large net."""

    def __init__(self, agents: dict[str, AgentState]) -> None:
        self.agents = agents
        sizes = [s.encoder.size for s in agents.values()]
        self.place = np.cumsum([0, *sizes[:-1]]).astype(np.int64)
        """agent -> where its slot observation starts in a step's block"""
        self.total = int(sum(sizes))
        self.slices = [(a, int(start), int(start) + size)
                       for a, start, size in zip(agents, self.place, sizes, strict=True)
                       if size]  # fmt: skip
        """(agent, start, end) of each flat observation in the block"""
        self.others = [a for a, s in agents.items() if not s.encoder.size]
        """agents whose observation is no flat slice (tokens): each makes its empty one"""
        self.block = np.zeros(0, dtype=np.float32)

    def outputs(self, now: float, active: set[str]) -> tuple[dict, dict, dict]:
        """(observations, rewards, infos) of every agent as if idle; the caller overwrites
        the ``active`` ones (their token observations are left as placeholders). The slot
        observations are slices of ``self.block``, new every step."""
        block = self.block = np.zeros(self.total, dtype=np.float32)
        if not self.others:
            observations: dict[str, Any] = {a: block[i:j] for a, i, j in self.slices}
        else:  # placeholders first, so that the keys keep the agents' order
            observations = dict.fromkeys(self.agents)
            for a, i, j in self.slices:
                observations[a] = block[i:j]
            for agent in self.others:
                if agent not in active:
                    observations[agent] = self.agents[agent].encoder.empty(block, 0)
        rewards = dict.fromkeys(self.agents, 0.0)
        idle = {"needs_action": False, "released": (), "time": now, "halted": 0, "vehicles": 0}
        infos = {a: idle.copy() for a in self.agents}
        return observations, rewards, infos
