"""One agent's state in the env: its lanes, observation layout, zone snapshot, stops, phase.

The env keeps one :class:`AgentState` per intersection; the actuators read and update it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from gymnasium import spaces

from cvtsc_bench.network import Intersection
from cvtsc_bench.observation import ObservationEncoder, SlotObservation
from cvtsc_bench.records import ZoneLane, ZoneRow

if TYPE_CHECKING:
    from cvtsc_bench.tokens import TokenLimits


class ZoneRows(Protocol):
    """Where an agent's zone rows live (a zone tracker of :mod:`cvtsc_bench.zone_tracking`)."""

    def rows(self, a: int) -> list[ZoneRow]: ...


class AgentState:
    """Per-intersection bookkeeping: lane lookup, observation encoder, zone, stops, phase."""

    def __init__(
        self,
        inter: Intersection,
        zone_range: float,
        duration: float,
        control: str,
        observation: str = "slots",
        token_limits: TokenLimits | None = None,
        exit_queue: Callable[[str], float] | None = None,
        min_green: float = 0.0,
    ) -> None:
        """``exit_queue``: for the token observation, how far a standing queue on an edge
        reaches back (the env reads it from SUMO: ``zones.ExitQueues``); ``min_green``: s a
        green of the env's lights shows before it may change (no decision is asked before)."""
        self.inter = inter
        self.min_green = min_green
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
        self.lanes: dict[str, ZoneLane] = {}
        """Each zone lane's place (a stop can be set only on lanes ending at the stop line)."""
        for k, seg in enumerate(inter.segments):
            if seg.kind == "approach":
                stop_at = seg.length if seg.offset == 0.0 and not seg.lane.startswith(":") else -1.0
                entry = ZoneLane(k, seg.offset + seg.length, zone_range - seg.centre_offset,
                                 stop_at)  # fmt: skip
            else:
                entry = ZoneLane(k, -seg.offset, math.inf, -1.0)
            self.lanes[seg.lane] = entry
        n_actions = {
            "cav": len(inter.actions), "signals": len(self.phases), "actuated": 1, "static": 1
        }  # fmt: skip
        self.encoder: ObservationEncoder
        if observation == "tokens":
            from cvtsc_bench.tokens import TokenObservation

            self.encoder = TokenObservation(
                inter, zone_range, duration, not self.lights, n_actions[control],
                limits=token_limits, phases=self.phases if self.signals else None,
                phase_clock=self.phase_clock if self.signals else None, exit_queue=exit_queue,
                action_clock=None if self.lights else self.action_clock,
            )  # fmt: skip
        else:
            self.encoder = SlotObservation(inter, zone_range, duration, cav_flag=not self.lights)
        self.observation_space = self.encoder.space
        self.zones: ZoneRows | None = None
        """the env's zone tracker, which holds this agent's zone as its ``index``-th"""
        self.index = 0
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

    def phase_clock(self) -> tuple[int, float]:
        """The green phase shown, or being changed to, and its seconds of green so far."""
        return (self.target if self.amber_left else self.phase), float(self.green_for)

    def choose(self, action: int, now: float) -> None:
        """Courtesy: ``action`` is in force from ``now`` (its clock restarts only on a change)."""
        if action != self.action:
            self.action, self.action_since = action, now

    def action_clock(self) -> tuple[int, float]:
        """Courtesy: the action in force (the last one chosen) and when it was chosen."""
        return self.action, self.action_since

    def amber_state(self, target: int) -> str:
        """Amber from the current phase towards ``target``: links losing green go yellow, and
        so do the ``stopping`` ones and those losing their priority (a protected turn ``G``
        going on permissive ``g``, as a yellow arrow does: their vehicles, coming on at speed
        with the right of way, would meet the foes that the new phase lets go)."""
        now, nxt = self.green_states[self.phase], self.green_states[target]
        return "".join("y" if c in "Gg" and _stops(c, n, k in self.stopping) else c
                       for k, (c, n) in enumerate(zip(now, nxt, strict=True)))  # fmt: skip

    def clearance_state(self, target: int) -> str:
        """All-red clearance: links that went yellow are red, new greens not yet given."""
        now, nxt = self.green_states[self.phase], self.green_states[target]
        return "".join(c if c in "Gg" and not _stops(c, n, k in self.stopping) else "r"
                       for k, (c, n) in enumerate(zip(now, nxt, strict=True)))  # fmt: skip

    def info(self, released: list[tuple[str, float]], now: float) -> dict[str, Any]:
        """The agent's infos after a step (the env's idle agents get the same shape inline)."""
        return {
            "needs_action": (
                self.has_cav
                if not self.lights
                else self.signals
                and self.vehicles > 0
                and self.amber_left == 0
                and self.green_for >= self.min_green
            ),
            "released": released,
            "time": now,
            "halted": len(self.commanded),
            "vehicles": self.vehicles,
        }

    @property
    def zone(self) -> list[ZoneRow]:
        """The vehicles in the zone after the last step, sorted by (segment, distance)."""
        if self.zones is None or not self.vehicles:
            return []
        return self.zones.rows(self.index)

    def reset(self) -> None:
        self.commanded: dict[str, tuple[str, float, int]] = {}
        self.vehicles = 0
        """vehicles in the zone after the last step"""
        self.has_cav = False
        self.action = 0
        self.action_since = 0.0
        """s of the episode when ``action`` was chosen (it has been in force since)"""
        self.phase = 0
        """Signalized variant: the green phase shown (or left, during amber)."""
        self.amber_left = 0
        self.target = 0
        self.green_for = 0
        """Signalized variant: seconds the current green has been shown."""
        self.stopping: frozenset[int] = frozenset()
        """Signalized variant: links green before and after the change under way that stop
        for it all the same (``actuators.JunctionClearance.carried_foes``)."""
        self.held: frozenset[int] = frozenset()
        """Signalized variant: links of the green shown that stay red while a vehicle stuck
        inside the junction is in their way (``actuators.JunctionClearance.crossing``)."""
        self.merge_links: dict[int, int] = {}
        """Signalized variant, merge guard: links of the green shown that the guard stops ->
        s of amber they still show (0: red; ``actuators.SignalPhases._merge_guard``)."""
        self.amber_links: frozenset[int] = frozenset()
        """Signalized variant, merge guard: links of the green shown that show amber now."""


def _stops(now: str, nxt: str, stopping: bool) -> bool:
    """Whether a link green now (``G`` or ``g``) stops for a change to a phase where it shows
    ``nxt``: it loses green, loses its priority (``G`` to ``g``), or is ``stopping``."""
    return nxt == "r" or (now == "G" and nxt == "g") or stopping


def check_actions(actions: dict[str, int], states: dict[str, AgentState], live: list[str]) -> None:
    """Raise ValueError, saying what is wrong, unless ``actions`` (one per ``live`` agent)
    is a valid step input."""
    if type(actions) is dict and len(actions) == len(live):  # the common case, fast
        values = actions.values()
        if not any(values) and set(map(type, values)) == {int} and actions.keys() == set(live):
            return  # every agent at action 0 (road signs, or phase 0): checked in C
        for agent, action in actions.items():
            state = states.get(agent)
            if state is None or type(action) is not int or not 0 <= action < state.n_actions:
                break
        else:
            return
    if not isinstance(actions, dict):
        raise ValueError(f"expected a dict agent -> int, got {type(actions).__name__}")
    unknown = [a for a in actions if a not in states]
    if unknown:
        raise ValueError(
            f"unknown agent(s) {', '.join(map(str, unknown))}; agents: {', '.join(states)}"
        )
    missing = [a for a in live if a not in actions]
    if missing:
        raise ValueError(f"no action for agent(s) {', '.join(missing)}")
    for agent, action in actions.items():
        n = states[agent].action_space.n
        if isinstance(action, bool) or not isinstance(action, int | np.integer):
            raise ValueError(f"action for {agent} must be an int in [0, {n - 1}], got {action!r}")
        if not 0 <= int(action) < n:
            raise ValueError(f"action for {agent} must be in [0, {n - 1}], got {action}")
