"""Non-learned traffic-light controllers for the signalized variant (``controls = "signals"``).

They use only the public interface: the env's intersections (phases, movements) and zone
vehicles. A phase change always passes through the env's amber and all-red clearance
(``CHANGE`` s in all), during which the old phase has lost its green and the new one has not
got it yet: the greens below are the seconds a phase really shows green.
"""

from __future__ import annotations

from typing import Any

from cvtsc_bench.controllers import Controller
from cvtsc_bench.env import ALL_RED, AMBER
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.zones import ExitQueues

CHANGE = AMBER + ALL_RED
"""s from asking for another phase to its green (amber, then all-red)."""


class FixedTime(Controller):
    """Cycles through the green phases with fixed durations (the main-road phase longest).

    On a net with traffic lights of its own, fixed time is the net's own programs: they run
    untouched (``static``) and the controller only watches; with ``own_program=0`` the env
    cycles those lights' green states with these durations instead."""

    name = "fixed-time"
    controls = "signals"
    cav_blind = True

    def controls_on(self, scenario: Any) -> str:
        return "static" if scenario.own_lights and self.own_program else self.controls

    def __init__(self, main: float = 30.0, other: float = 15.0, own_program: bool = True) -> None:
        self.main, self.other, self.own_program = main, other, bool(own_program)

    def reset(self, env: Any) -> None:
        self.env = env
        self.plans = {}
        for agent in env.possible_agents:
            n = env.action_space(agent).n
            durations = [self.main] + [self.other] * (n - 1)
            self.plans[agent] = durations

    def clock(self, agent: str) -> float:
        """s into its cycles a light is: the simulation time (every light in step)."""
        return self.env.time

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        if self.env.control == "static":
            return dict.fromkeys(observations, 0)
        actions = {}
        for agent in observations:
            durations = self.plans[agent]
            cycle = sum(durations) + CHANGE * len(durations)  # greens plus changes
            t = self.clock(agent) % cycle
            for phase, green in enumerate(durations):
                if t < green + CHANGE:
                    actions[agent] = phase
                    break
                t -= green + CHANGE
        return actions


class MaxPressure(Controller):
    """Gives green to the phase with the most vehicles waiting on its movements (queue form
    of max-pressure: outgoing lanes of an isolated junction run free), with a minimum green."""

    name = "max-pressure"
    controls = "signals"
    cav_blind = True

    def __init__(self, min_green: float = 30.0, halting_speed: float = 2.0) -> None:
        """``min_green``: seconds a phase is held before the next decision. By
        ``benchmarks/tune_max_pressure.py`` 30 s and 45 s tie (mean 129.1 / 128.9 s over its
        settings; 5 s: 340.7 s, half the time lost to amber and all-red); 30 s does better in
        light traffic."""
        self.min_green, self.halting_speed = min_green, halting_speed

    def reset(self, env: Any) -> None:
        self.env = env
        self.current = dict.fromkeys(env.possible_agents, 0)
        self.since = dict.fromkeys(env.possible_agents, 0.0)

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        actions = {}
        for agent in observations:
            phases = self.env.intersection(agent).signal_phases
            if self.env.time - self.since[agent] < self.min_green + CHANGE:
                actions[agent] = self.current[agent]
                continue
            queued = [0] * len(self.env.intersection(agent).movements)
            for z in self.env.zone_vehicles(agent):
                if z.movement >= 0 and z.distance >= 0 and z.speed < self.halting_speed:
                    queued[z.movement] += 1
            pressure = [sum(queued[m] for m in phase) for phase in phases]
            best = max(range(len(phases)), key=lambda p: (pressure[p], p == self.current[agent]))
            if best != self.current[agent]:
                self.current[agent], self.since[agent] = best, self.env.time
            actions[agent] = best
        return actions


class GapOut(Controller):
    """Vehicle-actuated control on the env's own phases, the way detector-actuated signals
    work: a green is held at least ``min_green`` and then extended while vehicles keep
    reaching the stop line on its movements (one expected within ``gap`` s), at most
    ``max_green``; once it gaps or maxes out, the phase with the most zone vehicles on its
    movements gets green (none waiting elsewhere: the green stays). It runs on every net
    whose lights the env drives, where SUMO's ``actuated`` program needs the net's own."""

    name = "gap-out"
    controls = "signals"
    cav_blind = True

    def __init__(
        self, min_green: float = 5.0, max_green: float = 90.0, gap: float = 5.0,
        crawl_speed: float = 3.0, moving_speed: float = 0.5, spillback: float = 0.0,
    ) -> None:  # fmt: skip
        """``gap``: s within which the next moving vehicle must reach the line to extend
        the green; a vehicle's time to the line is its distance over its speed, at least
        ``crawl_speed`` (m/s). ``moving_speed`` (m/s): only vehicles this fast extend a
        green; a standing one (a left turner waiting for a gap, a queue with a full exit)
        would hold it for nobody. By ``benchmarks/tune_gap_out.py`` (training nets only) 5 s
        and 90 s gave 84.3 s mean travel time, within 1.5 % of the grid's best (120 s:
        83.1 s) with shorter longest waits; 3 s and 50 s (SUMO's own actuated defaults are
        near them) 95.3 s, 2 s 170 s; SUMO's actuated program 91.9 s and max-pressure
        132.9 s on the same episodes. That grid ran while standing vehicles extended greens
        too; without them (5 s, 90 s) gives 81.8 s there, and on ``game/grid6``, where a
        waiting left turner held greens for nobody, 128.4 s instead of 435.3 s.
        ``spillback`` (0: off; an experiment): a movement whose exit edge's standing queue
        fills at least this share of it (``zones.ExitQueues``) counts for nothing, neither
        demand nor arrivals, so no green is given or held to feed a link that is full."""
        self.min_green, self.max_green, self.gap = min_green, max_green, gap
        self.crawl_speed, self.moving_speed = crawl_speed, moving_speed
        if not 0.0 <= spillback <= 1.0:
            raise CvtscError(f"spillback is a share of the exit edge (0: off), got {spillback}")
        self.spillback = float(spillback)

    def reset(self, env: Any) -> None:
        self.env = env
        self.exit_queues = ExitQueues(env.scenario.vehicle_spacing) if self.spillback else None

    def _blocked(self, agent: str) -> set[int]:
        """The agent's movements whose exit is filled past ``spillback``."""
        if self.exit_queues is None:
            return set()
        share = self.exit_queues.share
        return {m.index for m in self.env.intersection(agent).movements
                if share(m.to_edge) >= self.spillback}  # fmt: skip

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        actions = {}
        if self.exit_queues is not None:
            self.exit_queues.start(self.env.sumo)  # this step's readings
        for agent in observations:
            phase, green = self.env.green_phase(agent)
            actions[agent] = phase
            if green < self.min_green:
                continue  # changing, or not yet held its minimum
            phases = self.env.intersection(agent).signal_phases
            waiting = [0] * len(self.env.intersection(agent).movements)
            arriving = False
            blocked = self._blocked(agent)
            for z in self.env.zone_vehicles(agent):
                if z.movement < 0 or z.distance < 0 or z.movement in blocked:
                    continue
                waiting[z.movement] += 1
                if z.movement in phases[phase] and z.speed >= self.moving_speed:
                    arriving |= z.distance <= self.gap * max(z.speed, self.crawl_speed)
            if arriving and green < self.max_green:
                continue  # extended
            demand = [sum(waiting[m] for m in p) if k != phase else 0
                      for k, p in enumerate(phases)]  # fmt: skip
            best = max(range(len(phases)), key=lambda k: demand[k])
            if demand[best] > 0:
                actions[agent] = best
        return actions


class SumoActuated(Controller):
    """SUMO's own actuated traffic lights (netconvert's default actuated program with its
    automatic detectors) on the ``actuated`` variant; the controller only watches."""

    name = "actuated"
    controls = "actuated"
    cav_blind = True

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        return {agent: 0 for agent in observations}
