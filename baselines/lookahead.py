"""lookahead: planning by simulation on top of a courtesy policy (an upper reference, and a
candidate teacher for the layout-free policy).

Every ``every`` s, an agent with a CAV near and more than one allowed action tries each of
them in copies of the running episode (``cvtsc_bench/branching.py``): the action held for
``hold`` s, then the base policy (``cvtsc-universal`` by default) for the rest of a
``horizon``, while every other agent keeps what it holds now (agents choosing in the same
second go one after another, each knowing the choices before it) and then follows the base
policy; one more copy has the agent follow the base policy alone. The copy with the least
estimated travel time wins: its vehicle-seconds (vehicles driving plus those waiting to be
inserted, summed over the horizon's seconds) plus the free-flow seconds its vehicles still
need at the horizon's end (:class:`FreeFlowTime`; without them a vehicle sent on would count
only once it left the net, and the copies favoured the main road). Its action is held for
``hold`` s, or the base policy acts if that copy won. The copies run in a helper process of
their own (libsumo is one simulation per process) and all see the same random draws, so they
differ only by the action tried. It costs the copies' seconds of simulation: about
``(candidates + 1) * horizon`` simulated s per choice.

By default (``sees=all``) the copies see what no junction could: every vehicle in the net
and the episode's next ``horizon`` seconds of demand. So ``lookahead`` is then a planning
reference and a teacher whose pupil learns from observations alone
(``SpecialistOrLookahead``), not a controller to field. With ``sees=zone`` each copy holds
only what the deciding junction observes: the vehicles in its zone (those its token
observation lists) and nothing else, no vehicle beyond it and none that departs later. That
is a planner a junction with a model of its drivers could run, and a teacher whose choices
depend on nothing its pupil cannot see. Neither kind knows the drivers' random draws: each
copy's generators start afresh (``cvtsc_bench/branching.py``).

A zone's copy knows nothing of what comes next, so on a busy approach a halt looks cheaper
than it is. With ``arrivals=replay`` (``sees=zone`` only) the junction's own count stands in
for it: the vehicles that entered its zone over the last ``horizon`` seconds enter the copy
again, at the same place and in the same order, as the next ``horizon`` seconds' arrivals
(:class:`ZoneArrivals`). Nothing in it is more than a junction can count.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import shutil
import tempfile
import time
import weakref
from collections import deque
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from cvtsc_bench.baselines.cvtsc import SpecialistOrUniversal
from cvtsc_bench.branching import branch_arguments, insert_vehicle, resume_point, save_point
from cvtsc_bench.controllers import Controller, load_controller
from cvtsc_bench.errors import CvtscError

FOLLOW_BASE = -1
"""The candidate that takes no action of its own: the base policy throughout."""


def vehicle_seconds_now(api: Any) -> int:
    """Vehicles in the net plus those waiting to be inserted, after a step."""
    return int(api.vehicle.getIDCount()) + len(api.simulation.getPendingVehicles())


class FreeFlowTime:
    """Seconds each vehicle in the net still needs at its edges' speed limits to the end of
    its route: what a copy's vehicles are owed at the end of its horizon, so that a vehicle
    sent on counts at once and not only once it leaves the net."""

    def __init__(self) -> None:
        self._edges: dict[str, float] = {}
        """edge -> its free-flow seconds (length over speed limit of its first lane)"""

    def _seconds(self, api: Any, edge: str) -> float:
        found = self._edges.get(edge)
        if found is None:
            lane = f"{edge}_0"
            found = self._edges[edge] = api.lane.getLength(lane) / api.lane.getMaxSpeed(lane)
        return found

    def owed(self, api: Any) -> float:
        """The remaining free-flow seconds of the vehicles in the net and of those waiting to
        be inserted, summed."""
        total = 0.0
        for vid in api.vehicle.getIDList():
            route, at = api.vehicle.getRoute(vid), api.vehicle.getRouteIndex(vid)
            road = api.vehicle.getRoadID(vid)
            if road == route[at]:  # on an edge of its route (not inside a junction)
                seconds = self._seconds(api, road)
                length = api.lane.getLength(api.vehicle.getLaneID(vid))
                total += seconds * max(1.0 - api.vehicle.getLanePosition(vid) / length, 0.0)
            total += sum(self._seconds(api, edge) for edge in route[at + 1 :])
        for vid in api.simulation.getPendingVehicles():  # not inserted yet: the whole route
            total += sum(self._seconds(api, edge) for edge in api.vehicle.getRoute(vid))
        return total


SEES = ("all", "zone")
"""What a copy holds: every vehicle and the demand to come, or the deciding zone alone."""
ARRIVALS = ("none", "replay")
"""What enters a zone's copy later: nothing, or the zone's last ``horizon`` s once more."""


def forget_unseen(api: Any, seen: set[str]) -> None:
    """Remove from a copy every vehicle not in ``seen``: the others in the net and those
    waiting to be inserted (so no later departure enters it either, once called each step)."""
    for vid in api.vehicle.getIDList():
        if vid not in seen:
            api.vehicle.remove(vid)
    for vid in api.simulation.getPendingVehicles():
        if vid not in seen:
            api.vehicle.remove(vid)


class Arrival(NamedTuple):
    """A vehicle as it entered a zone: when, on which lane of which edge and where on it,
    the rest of its route from there, its vType and whether it is a CAV."""

    time: float
    edges: tuple[str, ...]
    lane: int
    position: float
    vtype: str
    is_cav: bool


class ZoneArrivals:
    """What each junction counted entering its zone over the last ``window`` seconds:
    every vehicle first seen on one of its approaches, as it was then (:class:`Arrival`)."""

    def __init__(self, window: float) -> None:
        self.window = window
        self._inside: dict[str, set[str]] = {}
        """agent -> the vehicles on its approaches after the last step"""
        self._recent: dict[str, deque[Arrival]] = {}

    def observe(self, env: Any, agents: list[str]) -> None:
        """After a step: note the vehicles that entered each agent's zone, forget the old."""
        api, now = env.sumo, env.time
        for agent in agents:
            zone = [v for v in env.zone_vehicles(agent) if v.on_approach]
            before = self._inside.get(agent, set())
            recent = self._recent.setdefault(agent, deque())
            for vehicle in zone:
                if vehicle.id not in before and not vehicle.lane.startswith(":"):
                    arrival = self._arrival(api, vehicle, now)
                    if arrival is not None:
                        recent.append(arrival)
            self._inside[agent] = {v.id for v in zone}
            while recent and recent[0].time <= now - self.window:
                recent.popleft()

    @staticmethod
    def _arrival(api: Any, vehicle: Any, now: float) -> Arrival | None:
        edge, lane = vehicle.lane.rsplit("_", 1)
        route, at = api.vehicle.getRoute(vehicle.id), api.vehicle.getRouteIndex(vehicle.id)
        if not 0 <= at < len(route) or route[at] != edge:
            return None
        return Arrival(now, tuple(route[at:]), int(lane), api.vehicle.getLanePosition(vehicle.id),
                       api.vehicle.getTypeID(vehicle.id), vehicle.is_cav)  # fmt: skip

    def replayed(self, agent: str, now: float) -> list[tuple[float, Arrival]]:
        """The agent's arrivals of the last ``window`` s as the next ``window`` s', each
        with the second of the copy before which it enters (the oldest first): one first
        seen ``window`` - k s ago (so k s after the window opened) is inserted before second
        k - 1 and is seen after it, k s on, as the vehicle was."""
        start = now - self.window
        return [(a.time - start - 1.0, a) for a in self._recent.get(agent, [])]


def insert_arrivals(
    env: Any, due: list[tuple[float, Arrival]], second: int, seen: set[str]
) -> None:
    """Put into a copy the replayed arrivals due in its ``second``-th second (and let
    ``seen`` hold them)."""
    for k, (offset, arrival) in enumerate(due):
        if second <= offset < second + 1:
            vid = f"arrival.{k}"
            insert_vehicle(env, vid, arrival.edges, arrival.lane, arrival.position,
                           arrival.vtype, arrival.is_cav)  # fmt: skip
            seen.add(vid)


def allowed_actions(observation: dict[str, np.ndarray]) -> list[int]:
    """Road signs (0) and every halt a token observation allows now."""
    allowed = np.flatnonzero(observation["action_allowed"]).tolist()
    return sorted({0, *allowed})


def keep_holds(
    holds: dict[str, tuple[int, float]],
    actions: dict[str, int],
    observations: dict[str, Any],
    now: float,
) -> None:
    """Put each agent's held action (action, until when) into ``actions`` while it lasts
    and is allowed; forget the others."""
    for agent, (action, until) in list(holds.items()):
        if now < until and agent in observations and action in allowed_actions(observations[agent]):
            actions[agent] = action
        else:
            del holds[agent]


class BranchRunner:
    """Plays the copies of one branch point (in the helper process)."""

    def __init__(self, scenario: Any, control: str, base: str, base_options: dict) -> None:
        from cvtsc_bench.env import CvtscParallelEnv

        self.env = CvtscParallelEnv(scenario, control=control, observation="tokens")
        self.base = load_controller(base, **base_options)
        self.outputs = Path(tempfile.mkdtemp(prefix="cvtsc-branch-"))
        self.free_flow = FreeFlowTime()

    def costs(self, request: dict[str, Any]) -> list[float]:
        """The estimated travel time of each candidate of ``request``'s agent: its copy's
        vehicle-seconds over the horizon plus the free-flow seconds owed at its end."""
        args = branch_arguments(request["sumo_arguments"], Path(request["state_file"]),
                                self.outputs)  # fmt: skip
        return [self._play(request, args, k) for k in request["candidates"]]

    def _play(self, request: dict[str, Any], args: list[str], candidate: int) -> float:
        env, agent = self.env, request["agent"]
        resume_point(env, Path(request["state_file"]), request["saved"], args)
        self.base.reset(env)
        holds = {a: tuple(h) for a, h in request["holds"].items() if a != agent}
        if candidate != FOLLOW_BASE:
            holds[agent] = (candidate, env.time + request["hold"])
        actions = dict(request["actions"])
        for other, (action, _) in holds.items():
            actions[other] = action
        seen = set(request["seen"]) if request.get("seen") is not None else None
        if seen is not None:
            forget_unseen(env.sumo, seen)
        steps = int(min(request["horizon"], env.duration - env.time - 1.0))
        arrivals = [(offset, Arrival(*a)) for offset, a in request.get("arrivals", ())]
        total = 0.0
        for second in range(max(steps, 0)):
            if arrivals and seen is not None:
                insert_arrivals(env, arrivals, second, seen)
            observations, _, _, _, infos = env.step(actions)
            if seen is not None:
                forget_unseen(env.sumo, seen)
            total += vehicle_seconds_now(env.sumo)
            actions = self.base.act(observations, infos)
            keep_holds(holds, actions, observations, env.time)
        return total + self.free_flow.owed(env.sumo)

    def close(self) -> None:
        self.env.close()
        shutil.rmtree(self.outputs, ignore_errors=True)


def _serve(connection: Any, scenario: Any, control: str, base: str, options: dict) -> None:
    """The helper process: answer cost requests until told to stop (None)."""
    runner = BranchRunner(scenario, control, base, options)
    try:
        while (request := connection.recv()) is not None:
            try:
                connection.send(("ok", runner.costs(request)))
            except Exception as exc:  # report it to the controller, which raises it
                connection.send(("error", f"{type(exc).__name__}: {exc}"))
    finally:
        runner.close()


class BranchHelper:
    """A helper process holding an env of one scenario, for the copies."""

    def __init__(self, scenario: Any, control: str, base: str, options: dict) -> None:
        context = multiprocessing.get_context("spawn")
        self.connection, theirs = context.Pipe()
        self.process = context.Process(target=_serve, args=(theirs, scenario, control, base,
                                                            options), daemon=True)  # fmt: skip
        self.process.start()
        self.scenario, self.control = scenario, control
        self._finalizer = weakref.finalize(self, BranchHelper._stop, self.connection,
                                           self.process)  # fmt: skip

    def costs(self, request: dict[str, Any]) -> list[float]:
        try:
            self.connection.send(request)
            status, answer = self.connection.recv()
        except (EOFError, OSError):
            code = self.process.exitcode
            raise CvtscError(f"lookahead: its helper process ended (exit code {code})") from None
        if status != "ok":
            raise CvtscError(f"lookahead: a copy of the episode failed: {answer}")
        return answer

    def close(self) -> None:
        self._finalizer()

    @staticmethod
    def _stop(connection: Any, process: Any) -> None:
        with contextlib.suppress(OSError):
            connection.send(None)
        process.join(timeout=10)
        if process.is_alive():
            process.kill()


class Lookahead(Controller):
    """Courtesy by trying the candidates in copies of the episode; see the module's text.
    ``base``: a token controller's name (``cvtsc-universal``); ``agent_file``: its weights;
    ``margin``: estimated seconds of travel time a candidate must save on the base policy's
    own copy to be taken (0: any saving); ``sees``: ``all`` (every vehicle and the demand
    to come) or ``zone`` (the deciding junction's zone alone); ``prior``: with K > 0 the
    base policy is the planner's prior, and only the K allowed actions it ranks highest get
    a copy beside its own (0: every allowed action), which cuts the copies per choice from
    one per allowed action plus one to K + 1; ``arrivals``: with ``replay`` (``sees=zone``
    only) a zone's copy gets the vehicles that entered the zone over the last ``horizon`` s
    once more, as its arrivals to come (``none``: none enter)."""

    name = "lookahead"
    controls = "cav"
    observation = "tokens"

    def __init__(
        self,
        base: str = "cvtsc-universal",
        agent_file: str | None = None,
        every: float = 15.0,
        hold: float = 10.0,
        horizon: float = 40.0,
        margin: float = 0.0,
        sees: str = "all",
        prior: int = 0,
        arrivals: str = "none",
    ) -> None:
        if sees not in SEES:
            raise CvtscError(f"lookahead: sees must be one of {', '.join(SEES)}, got {sees!r}")
        self.sees = sees
        if arrivals not in ARRIVALS:
            raise CvtscError(f"lookahead: arrivals must be one of {', '.join(ARRIVALS)}, "
                             f"got {arrivals!r}")  # fmt: skip
        if arrivals != "none" and sees != "zone":
            raise CvtscError(
                "lookahead: arrivals are replayed into a zone's copies; give sees=zone "
                "(with sees=all the copies hold the demand)"
            )
        self.arrivals = arrivals
        if not 0 < hold <= horizon:
            raise CvtscError(f"lookahead: hold must be in (0, horizon], got {hold} and {horizon}")
        if every <= 0:
            raise CvtscError(f"lookahead: every must be positive, got {every}")
        if margin < 0:
            raise CvtscError(f"lookahead: margin must be at least 0, got {margin}")
        if not isinstance(prior, int | float) or int(prior) != prior or prior < 0:
            raise CvtscError(f"lookahead: prior is a count of actions (0: all), got {prior}")
        self.prior = int(prior)
        self.base_name = base
        self.base_options = {} if agent_file is None else {"agent_file": agent_file}
        self.base = load_controller(base, **self.base_options)
        if getattr(self.base, "observation", "slots") != "tokens":
            raise CvtscError(f"lookahead: its base must read tokens; {base!r} does not")
        if self.prior and not hasattr(self.base, "actor"):
            raise CvtscError(f"lookahead: prior ranks by a learned base; {base!r} has no policy")
        self.every, self.hold, self.horizon = float(every), float(hold), float(horizon)
        self.counted: ZoneArrivals | None = None
        """what each zone saw enter lately (``arrivals=replay``)"""
        self.margin = float(margin)
        self.helper: BranchHelper | None = None
        self.folder = Path(tempfile.mkdtemp(prefix="cvtsc-lookahead-"))
        weakref.finalize(self, shutil.rmtree, self.folder, ignore_errors=True)
        self.priced: dict[str, dict[int, float]] = {}
        """This step's choices by copies, and the choices still held: agent -> {action: its
        copy's estimated cost}, the base policy's own action priced by the cheaper of its
        copy and the base's (a teacher's soft labels, ``TrainConfig.teacher_cost_temperature``)"""
        self.gains: list[tuple[float, float]] = []
        """per choice made by the copies (this controller's lifetime): (the base policy's
        copy's cost, what the cheapest copy saves on it)"""
        self.copies = 0
        """copies played so far (this controller's lifetime)"""
        self.planning_seconds = 0.0
        """wall seconds spent saving branch points and waiting for copies (its lifetime)"""

    @property
    def choices(self) -> int:
        """Choices made by the copies so far (this controller's lifetime)."""
        return len(self.gains)

    def fingerprint_files(self, scenario_name: str) -> list[Path]:
        files = getattr(self.base, "fingerprint_files", None)
        return files(scenario_name) if files is not None else []

    def reset(self, env: Any) -> None:
        self.env = env
        self.base.reset(env)
        helper = self.helper
        if helper is None or (helper.scenario, helper.control) != (env.scenario, env.control):
            if helper is not None:  # its env holds another scenario (an override counts)
                helper.close()
            self.helper = BranchHelper(env.scenario, env.control, self.base_name,
                                       self.base_options)  # fmt: skip
        self.next_choice: dict[str, float] = {}
        self.holding: dict[str, tuple[int, float]] = {}
        self._held_prices: dict[str, dict[int, float]] = {}
        """agent -> the prices of the choice it holds"""
        self.counted = ZoneArrivals(self.horizon) if self.arrivals == "replay" else None

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        actions = self.base.act(observations, infos)
        now = self.env.time
        if self.counted is not None:
            self.counted.observe(self.env, list(observations))
        keep_holds(self.holding, actions, observations, now)
        self.priced = {agent: self._held_prices[agent] for agent in self.holding}
        due = {}
        for agent, info in infos.items():
            if agent in self.holding or not info["needs_action"]:
                continue
            if now < self.next_choice.get(agent, 0.0):
                continue
            candidates = allowed_actions(observations[agent])
            if len(candidates) > 1:
                due[agent] = self._ranked(observations[agent], candidates)
        if due:
            self._choose(due, actions, now)
        return actions

    def _ranked(self, observation: dict[str, np.ndarray], candidates: list[int]) -> list[int]:
        """``candidates``, or with ``prior`` the ``prior`` of them the base policy ranks
        highest (in the order of its logits)."""
        if not self.prior:
            return candidates
        from cvtsc_bench.learn.inference import stack

        logits = self.base.actor.logits(stack([observation]))[0]
        ranked = sorted(candidates, key=lambda action: -float(logits[action]))
        return ranked[: self.prior]

    def _choose(self, due: dict[str, list[int]], actions: dict[str, int], now: float) -> None:
        """Try each due agent's candidates in copies; take the cheapest."""
        assert self.helper is not None
        started = time.perf_counter()
        state_file = self.folder / "branch-point.xml"
        saved = save_point(self.env, state_file)
        common = {"state_file": str(state_file), "saved": saved,
                  "sumo_arguments": self.env.sumo_arguments(), "hold": self.hold,
                  "horizon": self.horizon}  # fmt: skip
        for agent, candidates in due.items():  # each knows what those before it chose
            tried = [FOLLOW_BASE, *candidates]
            request = {**common, "agent": agent, "candidates": tried, "holds": self.holding,
                       "actions": dict(actions), "seen": self._seen(agent)}  # fmt: skip
            if self.counted is not None:
                replayed = self.counted.replayed(agent, now)
                request["arrivals"] = [(offset, tuple(a)) for offset, a in replayed]
            costs = self.helper.costs(request)
            self.copies += len(tried)
            cheapest = int(np.argmin(costs))
            gain = costs[0] - costs[cheapest]  # costs[0]: FOLLOW_BASE's copy
            best = tried[cheapest] if gain > self.margin else FOLLOW_BASE
            self.gains.append((costs[0], gain))
            priced = dict(zip(tried[1:], costs[1:], strict=True))
            own = actions[agent]  # the base policy's: following it is taking it now
            priced[own] = min(priced.get(own, costs[0]), costs[0])
            self.priced[agent] = priced
            self.next_choice[agent] = now + self.every
            if best != FOLLOW_BASE:
                actions[agent] = best
                self.holding[agent] = (best, now + self.hold)
                self._held_prices[agent] = priced
        self.planning_seconds += time.perf_counter() - started

    def _seen(self, agent: str) -> list[str] | None:
        """The vehicles a copy may hold for ``agent``'s choice (None: all of them)."""
        if self.sees == "all":
            return None
        return [v.id for v in self.env.zone_vehicles(agent)]


class SpecialistOrLookahead(SpecialistOrUniversal):
    """A DAgger teacher (``teacher = "cvtsc_bench.baselines.lookahead:SpecialistOrLookahead"``):
    the specialists on t3 and Tullastraße, as :class:`SpecialistOrUniversal` has them, and
    elsewhere ``lookahead`` on the shipped ``cvtsc-universal``, so that the policy learns
    what planning on top of itself finds."""

    name = "specialist-or-lookahead"

    def make_fallback(self) -> Controller:
        return Lookahead()


class SpecialistOrConfidentLookahead(SpecialistOrLookahead):
    """:class:`SpecialistOrLookahead` whose ``lookahead`` departs from the base policy only
    where the cheapest copy saves more than :attr:`MARGIN` estimated seconds on the base
    policy's own copy, so that its labels elsewhere are the base policy's own choices. The
    copies see the next seconds of demand and the whole net; a small saving there says
    little about what an observation alone could tell."""

    name = "specialist-or-confident-lookahead"

    MARGIN = 30.0
    """Seconds: on a v3 training net 22 of 79 choices save more (``python
    experiments/lookahead_gains.py --net random-junction-v3:5 --duration 1200 --seed 0``)."""

    def make_fallback(self) -> Controller:
        return Lookahead(margin=self.MARGIN)


class SpecialistOrZoneLookahead(SpecialistOrLookahead):
    """:class:`SpecialistOrLookahead` whose ``lookahead`` copies hold the deciding zone's
    vehicles alone (``sees=zone``): no vehicle beyond the zone and no demand to come, so
    each label depends on nothing the pupil's observation lacks but the drivers' model."""

    name = "specialist-or-zone-lookahead"

    def make_fallback(self) -> Controller:
        return Lookahead(sees="zone")
