"""What an agent's action does in SUMO: one actuator per kind of control.

* :class:`CourtesyStops` (``cav``): stop-line stops for the CAVs of the halted movements;
* :class:`SignalPhases` (``signals``): the wanted green phase, through amber and all-red.

Lights that run by themselves (``actuated``, ``static``) need none.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from cvtsc_bench.agent import AgentState

STOP_MARGIN = 0.5
"""m: a CAV must be able to stop this far before the line with its comfortable deceleration."""
ENTERING, MOVING = 10.0, 0.5
"""m, m/s: a vehicle this close to its stop line and moving counts as entering the junction
(courtesy clearance)."""
STOP_DURATION = 1e6
"""s: a courtesy stop lasts until it is cancelled."""
AMBER = 3
"""s of amber whenever a signalized junction changes phase."""
ALL_RED = 2
"""s of clearance after the amber: links that lost green stay red before the new ones go
green, so a vehicle that entered on amber clears the junction (without it SUMO shows
junction collisions between amber runners and the next phase)."""


class CourtesyStops:
    """Courtesy control: a CAV on a halted movement gets a stop at the stop line, if it can
    still stop comfortably; the stop is cancelled once the action no longer halts it.

    With ``clearance``, the stop of a CAV on a movement that itself yields (a main-road left
    turn) is cancelled only once no vehicle that yields to it is inside the junction or
    entering it. Without it, SUMO lets such a CAV, resuming from its stop at the line, drive
    into a yielding vehicle that went while it stood and is crossing now: a collision
    (``tests/test_safety.py`` shows one on a two-lane four-way). Priority movements resume at
    once (SUMO handles them: no collision in the suites)."""

    def __init__(self, api: Any, clearance: bool = False) -> None:
        self._api = api
        self.clearance = clearance
        self._decel: dict[str, float] = {}
        """vehicle -> its comfortable deceleration (asked once per vehicle)"""

    def apply(self, agent: AgentState) -> None:
        """Set or cancel stop-line stops so that exactly the halted movements' CAVs wait."""
        halted = agent.inter.actions[agent.action]
        if not halted and not agent.commanded:
            return  # road signs rule: nothing to do
        api = self._api
        keep: set[str] = set()
        for row in agent.zone:
            if not row.is_cav or row.movement not in halted:
                continue
            vid, lane, distance, speed = row.id, row.lane, row.distance, row.speed
            stop_at = agent.lanes[lane].stop_at
            if stop_at < 0:
                continue  # inside the junction, or upstream of the stop-line lane
            if vid in agent.commanded:
                keep.add(vid)
                continue
            decel = self._decel.get(vid)
            if decel is None:
                decel = self._decel[vid] = float(api.vehicle.getDecel(vid))
            if distance < speed**2 / (2.0 * decel) + STOP_MARGIN:
                continue  # too close to stop comfortably: it ignores the command
            edge, index = lane.rsplit("_", 1)
            try:
                api.vehicle.setStop(vid, edge, stop_at, int(index), STOP_DURATION)
            except Exception:
                continue  # SUMO refused (e.g. cannot brake in time): treat as ignored
            agent.commanded[vid] = (edge, stop_at, int(index))
            keep.add(vid)
        released = [v for v in agent.commanded if v not in keep]
        if released and self.clearance:
            released = self._cleared(agent, released)
        for vid in released:
            del agent.commanded[vid]
            self._cancel(vid)

    @staticmethod
    def _cleared(agent: AgentState, vehicles: list[str]) -> list[str]:
        """Those of ``vehicles`` (stopped CAVs about to go) that may go now: all but those on
        a movement that itself yields while a vehicle of a movement yielding to it is inside
        the junction or entering it (moving, within ``ENTERING`` m of its stop line)."""
        movements = agent.inter.movements
        segments = agent.inter.segments
        inside = {
            row.movement for row in agent.zone
            if row.movement >= 0 and (segments[row.segment].kind == "internal"
                                      or (row.distance < ENTERING and row.speed > MOVING))
        }  # fmt: skip
        if not inside:
            return vehicles
        movement_of = {row.id: row.movement for row in agent.zone}
        out = []
        for vid in vehicles:
            m = movement_of.get(vid, -1)
            # a minor movement (one that yields, e.g. a main-road left turn) resuming: SUMO
            # lets it run into the vehicles that yield to it and went while it stood
            if (
                m < 0
                or not movements[m].yields_to
                or not any(m in movements[f].yields_to for f in inside)
            ):
                out.append(vid)
        return out

    def _cancel(self, vid: str) -> None:
        api = self._api
        try:
            if api.vehicle.isStopped(vid):
                api.vehicle.resume(vid)
            else:
                api.vehicle.replaceStop(vid, 0, "")
        except Exception:
            pass  # the vehicle left the simulation or already passed


class SignalPhases:
    """The signalized variant: the env drives each light phase by phase."""

    def __init__(self, api: Any) -> None:
        self._api = api

    def start(self, agents: Iterable[AgentState]) -> None:
        """At an episode's start every light shows its first green phase."""
        for agent in agents:
            self._api.trafficlight.setRedYellowGreenState(agent.inter.tls_id, agent.green_states[0])

    def apply(self, agent: AgentState) -> None:
        """Signalized variant: the action is the wanted green phase; a change passes through
        AMBER s of amber and ALL_RED s of clearance, during which actions are ignored."""
        tls = self._api.trafficlight
        if agent.amber_left > 0:
            agent.amber_left -= 1
            if agent.amber_left == ALL_RED:
                tls.setRedYellowGreenState(agent.inter.tls_id, agent.clearance_state(agent.target))
            elif agent.amber_left == 0:
                agent.phase, agent.green_for = agent.target, 0
                tls.setRedYellowGreenState(agent.inter.tls_id, agent.green_states[agent.phase])
        elif agent.action != agent.phase:
            agent.target = agent.action
            agent.amber_left = AMBER + ALL_RED
            tls.setRedYellowGreenState(agent.inter.tls_id, agent.amber_state(agent.target))
        if agent.amber_left == 0:
            agent.green_for += 1  # the green shows for the coming second


def make_actuator(
    control: str, api: Any, clearance: bool = False
) -> CourtesyStops | SignalPhases | None:
    """The actuator of a control kind; None where the lights run their own programs."""
    if control == "cav":
        return CourtesyStops(api, clearance)
    if control == "signals":
        return SignalPhases(api)
    return None
