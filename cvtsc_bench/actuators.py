"""What an agent's action does in SUMO: one actuator per kind of control.

* :class:`CourtesyStops` (``cav``): stop-line stops for the CAVs of the halted movements;
* :class:`SignalPhases` (``signals``): the wanted green phase, through amber and all-red.

Lights that run by themselves (``actuated``, ``static``) need none, unless the scenario asks
for the junction clearance (:class:`JunctionClearance`; :class:`ProgramClearance` applies it
to their programs).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

from cvtsc_bench.agent import AgentState
from cvtsc_bench.junction_model import merge_partners
from cvtsc_bench.records import ZoneRow

STOP_MARGIN = 0.5
"""m: a CAV must be able to stop this far before the line with its comfortable deceleration."""
ENTERING, MOVING = 10.0, 0.5
"""m, m/s: a vehicle this close to its stop line and moving counts as entering the junction
(courtesy clearance)."""
PRIORITY_HOLD_MAX = 10
"""s: the most the courtesy clearance keeps a CAV of a priority movement stopped after its
halt ended (two vehicles waiting inside the junction for each other can wait long), and a
CAV it stopped at the line on its way in (:meth:`CourtesyStops._guard_entries`)."""
GUARD_RANGE = 15.0
"""m: while an agent is halting, a CAV this close to its stop line, on a movement that itself
yields and is not halted, is stopped there while a vehicle that yields to it is inside the
junction (the entry guard, :meth:`CourtesyStops._guard_entries`)."""
STOP_DURATION = 1e6
"""s: a courtesy stop lasts until it is cancelled."""
AMBER = 3
"""s of amber whenever a signalized junction changes phase."""
ALL_RED = 2
"""s of clearance after the amber: links that lost green stay red before the new ones go
green, so a vehicle that entered on amber clears the junction (without it SUMO shows
junction collisions between amber runners and the next phase)."""
CLEARANCE_EXTENSION_MAX = 10
"""s: the most one all-red is extended while vehicles stand inside the junction."""


class CourtesyStops:
    """Courtesy control: a CAV on a halted movement gets a stop at the stop line, if it can
    still stop comfortably; the stop is cancelled once the action no longer halts it.

    With ``clearance``, a CAV's stop outlasts its halt while a vehicle that yields to it is
    inside the junction or, for a movement that itself yields, entering it (the rules and
    their bound: :meth:`_cleared`). Without it, SUMO lets a CAV
    resuming from its stop at the line drive into a yielding vehicle that went while it stood
    and is crossing now (``tests/test_safety.py``: a main-road left turner on a two-lane
    four-way; on the corridor a release from a main-road stop set off two vehicles waiting
    inside the junction into each other). The clearance also keeps out, while an agent
    halts, the CAVs its halt does not concern that would drive into a yielding vehicle inside
    the junction (:meth:`_guard_entries`)."""

    def __init__(self, api: Any, clearance: bool = False) -> None:
        self._api = api
        self.clearance = clearance
        self._decel: dict[str, float] = {}
        """vehicle -> its comfortable deceleration (asked once per vehicle)"""
        self._held: dict[str, int] = {}
        """CAV of a priority movement -> s the clearance has kept it stopped past its halt"""
        self._guarded: set[str] = set()
        """CAVs the entry guard stopped on their way in (held at most ``PRIORITY_HOLD_MAX``
        s for those inside the junction, and while one is entering)"""

    def apply(self, agent: AgentState) -> None:
        """Set or cancel stop-line stops so that exactly the halted movements' CAVs wait."""
        halted = agent.inter.actions[agent.action]
        if not halted and not agent.commanded:
            return  # road signs rule: nothing to do
        keep: set[str] = set()
        for row in agent.zone:
            if not row.is_cav or row.movement not in halted:
                continue
            stop_at = agent.lanes[row.lane].stop_at
            if stop_at < 0:
                continue  # inside the junction, or upstream of the stop-line lane
            if row.id in agent.commanded or self._stop_at_line(agent, row, stop_at):
                keep.add(row.id)
        occupancy = self._occupancy(agent) if self.clearance else None
        if occupancy is not None and halted:
            self._guard_entries(agent, halted, occupancy[0])
        released = [v for v in agent.commanded if v not in keep]
        if released and occupancy is not None:
            released = self._cleared(agent, released, *occupancy)
        for vid in released:
            del agent.commanded[vid]
            self._cancel(vid)

    def _stop_at_line(self, agent: AgentState, row: ZoneRow, stop_at: float) -> bool:
        """Give the zone vehicle ``row`` a stop ``stop_at`` m along its lane (its stop line)
        and record it as commanded; False if it is too close to stop comfortably (it ignores
        the command) or SUMO refuses (e.g. it cannot brake in time)."""
        if not self._can_stop(row.id, row.distance, row.speed):
            return False
        edge, index = row.lane.rsplit("_", 1)
        try:
            self._api.vehicle.setStop(row.id, edge, stop_at, int(index), STOP_DURATION)
        except Exception:
            return False
        agent.commanded[row.id] = (edge, stop_at, int(index))
        return True

    def _occupancy(self, agent: AgentState) -> tuple[set[int], set[int]]:
        """The movements with a vehicle inside the junction, and those with one entering it
        (moving, within ``ENTERING`` m of its stop line)."""
        segments = agent.inter.segments
        inside: set[int] = set()
        entering: set[int] = set()
        for row in agent.zone:
            if row.movement < 0:
                continue
            if segments[row.segment].kind == "internal":
                inside.add(row.movement)
            elif row.distance < ENTERING and row.speed > MOVING:
                entering.add(row.movement)
        return inside, entering

    def _guard_entries(self, agent: AgentState, halted: frozenset[int], inside: set[int]) -> None:
        """The entry guard: stop at the line the CAVs about to enter (within ``GUARD_RANGE``
        m) on movements that themselves yield and are not halted, while a vehicle of a
        movement that yields to theirs is inside the junction; :meth:`_cleared` lets them go.
        A halt sends yielding vehicles into gaps that the CAVs with priority over them did
        not expect, and SUMO lets such a CAV (a main-road left turner, most often) drive into
        one that stands inside the junction (``tests/test_safety.py``). Guarding priority
        movements too gridlocked a generated net (v1's 232). ``inside``: the movements with a
        vehicle inside the junction."""
        if not inside:
            return
        movements = agent.inter.movements
        for row in agent.zone:
            m = row.movement
            if (not row.is_cav or m < 0 or m in halted or row.id in agent.commanded
                    or not movements[m].yields_to or row.distance > GUARD_RANGE
                    or not any(m in movements[f].yields_to for f in inside)):  # fmt: skip
                continue
            stop_at = agent.lanes[row.lane].stop_at
            if stop_at >= 0 and self._stop_at_line(agent, row, stop_at):
                self._guarded.add(row.id)

    def _can_stop(self, vid: str, distance: float, speed: float) -> bool:
        """Whether ``vid`` can stop comfortably ``STOP_MARGIN`` m before a line ``distance``
        m ahead (False for one SUMO no longer knows: a copy of an episode may have removed
        a vehicle since the zones were read, ``baselines/lookahead.py``)."""
        decel = self._decel.get(vid)
        if decel is None:
            try:
                decel = self._decel[vid] = float(self._api.vehicle.getDecel(vid))
            except Exception:
                return False
        return distance >= speed**2 / (2.0 * decel) + STOP_MARGIN

    def _cleared(
        self, agent: AgentState, vehicles: list[str], inside: set[int], entering: set[int]
    ) -> list[str]:
        """Those of ``vehicles`` (stopped CAVs about to go) that may go now: all but those
        while a vehicle of a movement yielding to theirs is inside the junction (for a CAV
        on a priority movement, at most ``PRIORITY_HOLD_MAX`` s), or, for a CAV on a
        movement that itself yields (a main-road left turn), entering it too (moving, within
        ``ENTERING`` m of its stop line). A CAV the entry guard stopped waits for those
        inside at most ``PRIORITY_HOLD_MAX`` s, and for those entering until they are in
        (``inside`` and ``entering``: :meth:`_occupancy`)."""
        movements = agent.inter.movements
        if not inside and not entering:
            return vehicles
        movement_of = {row.id: row.movement for row in agent.zone}
        out = []
        for vid in vehicles:
            m = movement_of.get(vid, -1)
            # a CAV resuming from its stop does not announce itself in time: SUMO lets it run
            # into the vehicles that yield to it and went while it stood
            minor = m >= 0 and bool(movements[m].yields_to)
            foes = inside | entering if minor else inside
            if m < 0 or not any(m in movements[f].yields_to for f in foes):
                out.append(vid)
            elif not minor or vid in self._guarded:
                held = self._held[vid] = self._held.get(vid, 0) + 1
                # past the bound a vehicle stuck inside no longer holds it; one entering does,
                # for a CAV the guard stopped (it would meet it inside)
                if held > PRIORITY_HOLD_MAX and not (
                    vid in self._guarded and any(m in movements[f].yields_to for f in entering)
                ):
                    out.append(vid)
        for vid in out:
            self._held.pop(vid, None)
            self._guarded.discard(vid)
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


class JunctionClearance:
    """Junction clearance for lights: an all-red does not end while a vehicle whose link is
    red is still inside the junction (by at most ``CLEARANCE_EXTENSION_MAX`` s).

    A permissive left turner that found no gap in its green waits at its point inside the
    junction through amber and all-red; SUMO's junction model ignores it once the cross
    traffic has green, and both go (a known SUMO limitation, eclipse-sumo/sumo#2975):
    actuated's corridor collisions (``tests/test_safety.py``). Real controllers extend the
    all-red for such vehicles; so does this. On the env's phases a change also stops a
    green that carries on through it where such a vehicle yields to it
    (:meth:`carried_foes`), so that the all-red can clear it."""

    def __init__(self, api: Any, merge_partners: dict[str, frozenset[str]] | None = None) -> None:
        """``merge_partners``: internal lane -> the lanes it merges with unwatched (the merge
        guard, ``Scenario.merge_guard``; None: off)."""
        self._api = api
        self.merge_partners = merge_partners
        self._chains: dict[str, list[tuple[str, ...]]] = {}
        """light -> per link index, the internal lanes a vehicle crosses the junction on"""
        self._extended: dict[str, int] = {}
        self._internal_foes: dict[str, frozenset[str]] = {}
        """internal lane -> the internal lanes whose ways cross or merge with it"""

    def _chain(self, tls: str) -> list[tuple[str, ...]]:
        chains = self._chains.get(tls)
        if chains is None:
            chains = []
            for link in self._api.trafficlight.getControlledLinks(tls):
                lanes: list[str] = []
                via = link[0][2] if link else ""
                while via.startswith(":") and via not in lanes:
                    lanes.append(via)
                    # a link's via lane (n[4]) is the next internal lane a vehicle takes;
                    # its lane (n[0]) is the one after the junction
                    nexts = [n[4] for n in self._api.lane.getLinks(via) if n[4].startswith(":")]
                    via = nexts[0] if nexts else ""
                chains.append(tuple(lanes))
            self._chains[tls] = chains
        return chains

    def hold(self, tls: str, state: str) -> bool:
        """Whether the all-red ``state`` of ``tls`` lasts one s more: a vehicle on a red
        link is still inside the junction, and the extension has not reached its bound."""
        if self._extended.get(tls, 0) >= CLEARANCE_EXTENSION_MAX:
            return False
        lane_count = self._api.lane.getLastStepVehicleNumber
        chains = self._chain(tls)
        inside = any(
            lane_count(lane) > 0
            for signal, lanes in zip(state, chains, strict=True)
            if signal in "rR"
            for lane in lanes
        )
        if inside:
            self._extended[tls] = self._extended.get(tls, 0) + 1
        return inside

    def done(self, tls: str) -> None:
        """The all-red of ``tls`` ended: the next one starts unextended."""
        self._extended[tls] = 0

    def crossing(self, tls: str, state: str) -> frozenset[int]:
        """Links green in ``state`` whose way through the junction crosses an internal lane
        on which a vehicle of a red link still stands: one stuck inside past the all-red's
        bound (its exit full, say). The env's phases keep them red while it does, and the
        rest of the green goes (SUMO's foes of each internal lane, ``lane.getInternalFoes``)."""
        chains = self._chain(tls)
        count = self._api.lane.getLastStepVehicleNumber
        stuck = [lane for signal, lanes in zip(state, chains, strict=True) if signal in "rR"
                 for lane in lanes if count(lane) > 0]  # fmt: skip
        if not stuck:
            return frozenset()
        foes = set().union(*(self._foes(lane) for lane in stuck))
        return frozenset(k for k, (signal, lanes) in enumerate(zip(state, chains, strict=True))
                         if signal in "Gg" and foes.intersection(lanes))  # fmt: skip

    def merging(self, tls: str, state: str) -> frozenset[int]:
        """Links green in ``state`` whose lane after the waiting point merges unwatched with
        an internal lane that holds a vehicle now, while their own such lanes are empty:
        first come, first served, so that no second vehicle enters while the first is on its
        way to the merge (one already past the stop line still meets it)."""
        partners = self.merge_partners
        if not partners:
            return frozenset()
        count = self._api.lane.getLastStepVehicleNumber
        chains = self._chain(tls)
        paired = [
            [lane for lane in lanes if lane in partners] if signal in "Gg" else []
            for signal, lanes in zip(state, chains, strict=True)
        ]
        occupied = {lane for lanes in paired for lane in lanes if count(lane) > 0}
        if not occupied:
            return frozenset()
        return frozenset(
            k for k, lanes in enumerate(paired)
            if lanes and not occupied.intersection(lanes)
            and any(partners[lane] & occupied for lane in lanes)
        )  # fmt: skip

    def _foes(self, lane: str) -> frozenset[str]:
        found = self._internal_foes.get(lane)
        if found is None:
            found = self._internal_foes[lane] = frozenset(self._api.lane.getInternalFoes(lane))
        return found

    def carried_foes(self, agent: AgentState, target: int) -> frozenset[int]:
        """Links green before and after a change to phase ``target`` that a vehicle still
        inside the junction on a link losing its green yields to (a permissive turner
        waiting at its point inside). They stop for the change as well (amber, then the
        all-red), or the all-red could not clear that vehicle: it would wait for their
        traffic until the hold ran out, then move off into the next phase's."""
        now, nxt = agent.green_states[agent.phase], agent.green_states[target]
        links, movements = agent.inter.link_movements, agent.inter.movements
        chains = self._chain(agent.inter.tls_id)
        count = self._api.lane.getLastStepVehicleNumber
        trapped = {
            m
            for k, (c, n) in enumerate(zip(now, nxt, strict=True))
            if c in "Gg" and n not in "Gg" and k < len(links)
            and any(count(lane) > 0 for lane in chains[k])
            for m in links[k]
        }  # fmt: skip
        if not trapped:
            return frozenset()
        foes = set().union(*(movements[m].yields_to for m in trapped))
        return frozenset(
            k for k, (c, n) in enumerate(zip(now, nxt, strict=True))
            if c in "Gg" and n in "Gg" and k < len(links) and links[k] & foes
        )  # fmt: skip


class ProgramClearance:
    """The junction clearance on lights that run their own programs (``actuated``,
    ``static``): a phase without amber before one that gives a red link green is the
    all-red; its end waits while :meth:`JunctionClearance.hold` says so. If the hold runs
    out with a vehicle still inside, the next green shows with the links crossing it kept
    red (:meth:`JunctionClearance.crossing`): the light leaves its program for those
    seconds and goes back to it, in that green, once the vehicle is out."""

    def __init__(self, api: Any) -> None:
        self._api = api
        self.clearance = JunctionClearance(api)
        self._all_red: dict[str, dict[int, str]] = {}
        """light -> its program's all-red phases (index -> state)"""
        self._logic: dict[str, tuple[str, list[str], list[float | None]]] = {}
        """light -> (its program, each phase's state, each phase's fixed duration or None
        where the program times it itself, an actuated phase)"""
        self._masked: dict[str, tuple[int, float]] = {}
        """light -> (the program's green phase shown masked, when it began)"""

    def _program(self, tls: str) -> tuple[str, list[str], list[float | None]]:
        found = self._logic.get(tls)
        if found is None:
            tl = self._api.trafficlight
            program = tl.getProgram(tls)
            logic = next(x for x in tl.getAllProgramLogics(tls) if x.programID == program)
            fixed = [float(ph.duration) if ph.minDur == ph.maxDur else None
                     for ph in logic.phases]  # fmt: skip
            found = self._logic[tls] = (program, [ph.state for ph in logic.phases], fixed)
        return found

    def _phases(self, tls: str) -> dict[int, str]:
        found = self._all_red.get(tls)
        if found is None:
            states = self._program(tls)[1]
            found = {
                k: state
                for k, state in enumerate(states)
                if "y" not in state.lower() and _gives_green(state, states[(k + 1) % len(states)])
            }
            self._all_red[tls] = found
        return found

    def apply(self, agent: AgentState) -> None:
        tls_id = agent.inter.tls_id
        if tls_id in self._masked:
            self._unmask_when_clear(tls_id)
            return
        tl = self._api.trafficlight
        phase = tl.getPhase(tls_id)
        state = self._phases(tls_id).get(phase)
        if state is None:
            self.clearance.done(tls_id)
            return
        ends_now = tl.getNextSwitch(tls_id) - self._api.simulation.getTime() <= 1.0
        if not ends_now:
            return
        if self.clearance.hold(tls_id, state):
            tl.setPhaseDuration(tls_id, 2.0)  # the switch one s later than it was due
            return
        states = self._program(tls_id)[1]
        following = (phase + 1) % len(states)
        held = self.clearance.crossing(tls_id, states[following])
        if held:  # the hold ran out with a vehicle inside: its crossing links stay red
            tl.setRedYellowGreenState(tls_id, red_at(states[following], held))
            self._masked[tls_id] = (following, self._api.simulation.getTime())

    def _unmask_when_clear(self, tls: str) -> None:
        """Back to the program, in the green that was masked, once nothing crosses it (a
        fixed green for what is left of it; an actuated one times itself from there)."""
        program, states, fixed = self._program(tls)
        phase, began = self._masked[tls]
        held = self.clearance.crossing(tls, states[phase])
        tl = self._api.trafficlight
        if held:
            tl.setRedYellowGreenState(tls, red_at(states[phase], held))
            return
        del self._masked[tls]
        tl.setProgram(tls, program)
        tl.setPhase(tls, phase)
        duration = fixed[phase]
        if duration is not None:
            shown = self._api.simulation.getTime() - began
            tl.setPhaseDuration(tls, max(duration - shown, 1.0))


def red_at(state: str, links: frozenset[int]) -> str:
    """A light state with ``links`` shown red (those :meth:`JunctionClearance.crossing` holds)."""
    return "".join("r" if k in links else c for k, c in enumerate(state))


def _gives_green(state: str, following: str) -> bool:
    return any(c in "rR" and n in "Gg" for c, n in zip(state, following, strict=True))


class SignalPhases:
    """The signalized variant: the env drives each light phase by phase (with a
    :class:`JunctionClearance` where the scenario asks for it)."""

    def __init__(self, api: Any, clearance: JunctionClearance | None = None) -> None:
        self._api = api
        self.clearance = clearance

    def start(self, agents: Iterable[AgentState]) -> None:
        """At an episode's start every light shows its first green phase."""
        for agent in agents:
            self._api.trafficlight.setRedYellowGreenState(agent.inter.tls_id, agent.green_states[0])

    def apply(self, agent: AgentState) -> None:
        """Signalized variant: the action is the wanted green phase; a change passes through
        AMBER s of amber and ALL_RED s of clearance, during which actions are ignored, as
        they are before the green has shown the scenario's ``min_green`` s."""
        tls = self._api.trafficlight
        if agent.amber_left > 0:
            if agent.amber_left == 1 and self.clearance is not None:
                if self.clearance.hold(agent.inter.tls_id, agent.clearance_state(agent.target)):
                    return  # the all-red shows one s more
                self.clearance.done(agent.inter.tls_id)
            agent.amber_left -= 1
            if agent.amber_left == ALL_RED:
                tls.setRedYellowGreenState(agent.inter.tls_id, agent.clearance_state(agent.target))
            elif agent.amber_left == 0:
                agent.phase, agent.green_for, agent.stopping = agent.target, 0, frozenset()
                self._show_green(agent)
        elif agent.action != agent.phase and agent.green_for >= agent.min_green:
            agent.target = agent.action
            agent.amber_left = AMBER + ALL_RED
            if self.clearance is not None:
                agent.stopping = self.clearance.carried_foes(agent, agent.target)
            amber = agent.amber_state(agent.target)
            if agent.held:  # those links were red: they stay red
                amber = red_at(amber, agent.held)
                agent.held = frozenset()
            agent.merge_links, agent.amber_links = {}, frozenset()
            tls.setRedYellowGreenState(agent.inter.tls_id, amber)
        elif agent.held or (self.clearance is not None and self.clearance.merge_partners):
            self._show_green(agent)  # is the stuck vehicle out yet? (or a merge taken?)
        if agent.amber_left == 0:
            agent.green_for += 1  # the green shows for the coming second

    def _show_green(self, agent: AgentState) -> None:
        """Show the agent's green phase, but for the links that cross a vehicle stuck inside
        the junction (:meth:`JunctionClearance.crossing`), which stay red while it is there,
        and those the merge guard stops (:meth:`_merge_guard`)."""
        green = agent.green_states[agent.phase]
        clearance = self.clearance
        held = frozenset() if clearance is None else clearance.crossing(agent.inter.tls_id, green)
        amber: frozenset[int] = frozenset()
        if clearance is not None and clearance.merge_partners:
            red, amber = self._merge_guard(agent, clearance.merging(agent.inter.tls_id, green))
            held |= red
            amber -= held
        if (held, amber) == (agent.held, agent.amber_links) and agent.green_for > 0:
            return  # shown already
        agent.held, agent.amber_links = held, amber
        state = "".join("y" if k in amber else c for k, c in enumerate(red_at(green, held)))
        self._api.trafficlight.setRedYellowGreenState(agent.inter.tls_id, state)

    @staticmethod
    def _merge_guard(
        agent: AgentState, wanted: frozenset[int]
    ) -> tuple[frozenset[int], frozenset[int]]:
        """(links red, links amber) by the merge guard this second. A link it stops shows
        AMBER s of amber first (none at the green's start: it was red), then red while the
        guard wants it; a red one that is no longer wanted goes green again."""
        links = agent.merge_links
        for k in list(links):
            if links[k] > 0:
                links[k] -= 1  # amber counts down; 0: red from now
            elif k not in wanted:
                del links[k]
        for k in wanted:
            if k not in links:
                links[k] = 0 if agent.green_for == 0 else AMBER
        red = frozenset(k for k, left in links.items() if left == 0)
        return red, frozenset(links) - red


Actuator = CourtesyStops | SignalPhases | ProgramClearance


def make_actuator(control: str, api: Any, scenario: Any, net_file: Path) -> Actuator | None:
    """The actuator of a control kind, as ``scenario`` (a :class:`cvtsc_bench.scenario.Scenario`)
    asks: its ``courtesy_clearance``, its ``light_clearance`` (the junction clearance) and its
    ``merge_guard`` (from the unwatched merges of ``net_file``, the net SUMO runs); None where
    lights run their own programs untouched."""
    if control == "cav":
        return CourtesyStops(api, scenario.courtesy_clearance)
    if control == "signals":
        if not scenario.light_clearance:
            return SignalPhases(api, None)
        partners = merge_partners(net_file) if scenario.merge_guard else None
        return SignalPhases(api, JunctionClearance(api, partners))
    return ProgramClearance(api) if scenario.light_clearance else None
