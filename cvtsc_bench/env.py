"""The benchmark env: a native PettingZoo ``ParallelEnv`` in which each intersection is an agent.

One step is one second of simulation. An agent's action halts CAVs on a set of priority
movements at the stop line (a *courteous virtual signal*); human drivers are never commanded
and vehicles past the stop line are never touched. Acceleration, gaps and collision avoidance
stay with SUMO's driver models. The env knows nothing about which scenario it runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from cvtsc_bench.actuators import (  # noqa: F401  (re-exported)
    ALL_RED,
    AMBER,
    STOP_DURATION,
    STOP_MARGIN,
    Actuator,
    CourtesyStops,
    SignalPhases,
    make_actuator,
)
from cvtsc_bench.agent import AgentState, check_actions
from cvtsc_bench.demand import (
    DemandEpisode,
    DemandSpec,
    read_route_file,
)
from cvtsc_bench.episode import SumoEpisode
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.network import Intersection, Network
from cvtsc_bench.observation import FEATURES, TIME_SCALE  # noqa: F401  (re-exported)
from cvtsc_bench.outputs import StepOutputs
from cvtsc_bench.records import (
    EpisodeRecord,
    ZoneVehicle,
)
from cvtsc_bench.scenario import Scenario, get_scenario
from cvtsc_bench.sim import SumoSession
from cvtsc_bench.tokens import TokenLimits
from cvtsc_bench.zones import ExitQueues, ZoneReader, make_zone_reader

CONTROLS = ("cav", "signals", "actuated", "static")
"""What the agents act on: courtesy stops for CAVs, the phases of the signalized variant, or
nothing (SUMO's actuated lights, or the lights' own fixed programs, run by themselves; one
no-op action)."""
METADATA = {
    "name": "cvtsc_v0",
    "render_modes": ["rgb_array"],
    "is_parallelizable": True,
    "render_fps": 1,
}
"""PettingZoo's ``metadata`` of the env class."""
OBSERVATIONS = ("slots", "tokens")
"""Observation encoders: the paper's slot vector, or the layout-free tokens."""


@dataclass(frozen=True)
class RewardConfig:
    """Per released vehicle the reward is ``eta_a * travel_time + eta_b`` (paper Sec. III-D)."""

    eta_a: float = 0.0027
    eta_b: float = 0.946

    def of(self, released: Sequence[tuple[str, float]]) -> float:
        """The reward for this step's released (vehicle, travel time) pairs."""
        if not released:
            return 0.0
        return float(self.eta_a * sum(tau for _, tau in released) + self.eta_b * len(released))


class CvtscParallelEnv(ParallelEnv[str, np.ndarray, int]):
    """Courteous virtual traffic signals on any scenario; agents are intersection ids.

    Args:
        scenario: a :class:`Scenario` or a shipped scenario id/name such as ``"t3"``.
        cav_rate: share of CAVs in [0, 1]. For a user route file, None means "CAVs are the
            vehicles whose vType is in the scenario's ``cav_types``".
        demand: ``"1000-2000"`` (test levels), ``"train"``, or a counts period (``"morning"``).
        duration: episode length in s (default: the scenario's, for that demand).
        seed: seed of the first episode; ``reset()`` without a seed moves to the next one.
        reward: the reward's equity factors.
        backend: ``"libsumo"`` (default, one per process) or ``"traci"``.
        gui: run sumo-gui on the same simulation.
        control: see :data:`CONTROLS`.
        observation: ``"slots"`` (the paper's vector, a ``Box``) or ``"tokens"`` (layout-free
            vehicle, movement and action tokens, a ``Dict``: :mod:`cvtsc_bench.tokens`).
        token_limits: the token arrays' padding (default: this net's largest junction).
    """

    metadata = METADATA

    def __init__(
        self,
        scenario: Scenario | str,
        cav_rate: float | None = 0.5,
        demand: str | None = None,
        duration: float | None = None,
        seed: int | None = None,
        render_mode: str | None = None,
        reward: RewardConfig | None = None,
        backend: str = "libsumo",
        gui: bool = False,
        sumo_options: tuple[str, ...] = (),
        control: str = "cav",
        observation: str = "slots",
        token_limits: TokenLimits | None = None,
    ) -> None:
        self.scenario = get_scenario(scenario) if isinstance(scenario, str) else scenario
        _check_arguments(self.scenario, cav_rate, render_mode, control, observation)
        self.cav_rate = None if cav_rate is None else float(cav_rate)
        self.render_mode = render_mode
        self.reward_config = reward or RewardConfig()
        self.control = control
        self.network: Network = (
            self.scenario.network() if control == "cav" else self.scenario.signals_network(control)
        )
        self.demand_spec: DemandSpec = self.scenario.parse_demand(demand)
        fixed_routes = None
        if self.scenario.route_file is not None:
            fixed_routes = read_route_file(self.scenario.route_file, self.network)
            default_duration = self.scenario.test_duration
        else:
            default_duration = self.scenario.episode_duration(self.demand_spec)
            _check_routes(self.scenario, self.network)
        self.duration = float(duration if duration is not None else default_duration)
        if not self.duration > 0:
            raise CvtscError(f"episode duration must be positive, got {duration!r}")
        limits = token_limits or TokenLimits.for_network(self.network.intersections)
        self._exit_queues = ExitQueues(self.scenario.vehicle_spacing)
        settings = {
            "zone_range": self.scenario.zone_range, "duration": self.duration,
            "control": control, "observation": observation, "token_limits": limits,
            "exit_queue": self._exit_queues.share, "min_green": self.scenario.min_green,
        }  # fmt: skip
        self._agents = {
            inter.id: AgentState(inter, **settings) for inter in self.network.intersections
        }
        self.possible_agents = list(self._agents)
        self.agents: list[str] = []
        self._outputs = StepOutputs(self._agents, backend, self.reward_config.of)
        """reads the zones after each step and makes every agent's outputs"""
        self._order = {a: k for k, a in enumerate(self.possible_agents)}
        self._acting: set[str] = set()
        """courtesy agents halting CAVs or with stops to cancel (the others are at action 0)"""
        self._session = SumoSession(backend=backend, gui=gui)
        self._episode = SumoEpisode(self.scenario, self.network, self.demand_spec, self.cav_rate,
                                    self.duration, fixed_routes, tuple(sumo_options),
                                    self._session)  # fmt: skip
        self._next_seed = 0 if seed is None else int(seed)
        self.seed: int | None = None
        self._actuator: Actuator | None = None
        """what the actions do in SUMO (made at each start; None: lights running themselves)"""
        self._positions: dict[str, tuple[float, float]] = {}
        self._zone_reader: ZoneReader
        """reads the zones' vehicles after each step (made when a simulation starts)"""
        self._time = 0.0
        self._record: EpisodeRecord | None = None
        self._closed = False

    # ------------------------------------------------------------------ PettingZoo API

    def observation_space(self, agent: str) -> spaces.Box:
        return self._agent(agent).observation_space

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._agent(agent).action_space

    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        if self._closed:
            raise ValueError("this env is closed; make a new one")
        self.seed = int(seed) if seed is not None else self._next_seed
        self._next_seed = self.seed + 1
        self._record = None
        self._positions = {}
        for agent in self._agents.values():
            agent.reset()
        self._outputs.reset()
        self._outputs.positions = self._positions if self.render_mode is not None else None
        self._acting = set()
        self._start_simulation()
        self.agents = list(self.possible_agents)
        self._time = float(self._api.simulation.getTime())
        if isinstance(self._actuator, SignalPhases):
            self._actuator.start(self._agents.values())
        # No vehicle is inserted before the first step, and libsumo may still hold the last
        # episode's subscription results: every zone starts empty.
        observations = {
            a: self._agents[a].encoder.encode(self._agents[a].zone, self._time) for a in self.agents
        }
        infos = {a: self._agents[a].info([], self._time) for a in self.agents}
        return observations, infos

    def step(
        self, actions: dict[str, int]
    ) -> tuple[
        dict[str, np.ndarray],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict],
    ]:
        if not self.agents:
            raise ValueError("step() called before reset() or after the episode ended")
        self.check_actions(actions)
        self._apply(actions)
        api = self._api
        try:
            api.simulationStep()
        except Exception as exc:  # SUMO quit on an error in its inputs
            self._session.close()
            self.agents = []
            raise CvtscError(f"SUMO stopped at t={self._time:g}s: {exc}") from None
        self._time = float(api.simulation.getTime())
        self._episode.track(self._time)
        self._zone_reader.refresh()
        self._exit_queues.step()
        if self.render_mode is not None:
            self._positions.clear()
        observations, rewards, infos = self._outputs.after_step(
            self._zone_reader, self._episode.log, self._time, api
        )
        done = self._time >= self.duration - 1e-9
        terminations = dict.fromkeys(self.agents, False)
        truncations = dict.fromkeys(self.agents, done)
        if done:
            self._record = self._episode.finish(
                self._time, (a.inter for a in self._agents.values())
            )
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def _apply(self, actions: dict[str, int]) -> None:
        """Hand each agent's action to the actuator. Lights step every agent each second; a
        courtesy agent at action 0 with no stop to cancel has nothing to do (the road signs
        rule), so only those halting now or a step ago are visited, in the agents' order."""
        actuator = self._actuator
        if actuator is None:
            return
        if self.control != "cav":
            for agent_id, state in self._agents.items():
                state.action = int(actions[agent_id])
                actuator.apply(state)
            return
        acting = self._acting
        acting.update(a for a, action in actions.items() if action)
        still: set[str] = set()
        for agent_id in sorted(acting, key=self._order.__getitem__):
            state = self._agents[agent_id]
            state.choose(int(actions[agent_id]), self._time)
            if state.action or state.commanded:
                actuator.apply(state)
                if state.action or state.commanded:  # halting, or a stop still to cancel
                    still.add(agent_id)
        self._acting = still

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        from cvtsc_bench.render import Snapshot, render_zones

        return render_zones(Snapshot.of(self))

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._episode.close()
        self.agents = []

    # ------------------------------------------------------------------ extras

    @property
    def time(self) -> float:
        """Simulation time in seconds."""
        return self._time

    def intersection(self, agent: str) -> Intersection:
        """The intersection an agent controls (movements, actions, segments)."""
        return self._agent(agent).inter

    def zone_vehicles(self, agent: str) -> list[ZoneVehicle]:
        """Vehicles in an agent's zone after the last step, by segment and distance."""
        state = self._agent(agent)
        lanes, make = state.lanes, tuple.__new__
        return [
            make(ZoneVehicle, (r.id, r.segment, r.lane, r.distance, r.speed, r.entered,
                               r.is_cav, r.movement, lanes[r.lane].stop_at >= 0))
            for r in state.zone
        ]  # fmt: skip

    def green_phase(self, agent: str) -> tuple[int, float]:
        """The env's phases: the green shown (or changed to) and its seconds of green so far."""
        state = self._agent(agent)
        if not state.signals:
            raise ValueError(f"{agent} drives no phases of the env (control {self.control!r})")
        return state.phase_clock()

    def halted_vehicles(self, agent: str) -> list[str]:
        """CAVs currently holding a courtesy stop from this agent."""
        return sorted(self._agent(agent).commanded)

    def vehicle_position(self, vid: str) -> tuple[float, float] | None:
        """Last (x, y) of a vehicle seen in a zone (tracked only when rendering)."""
        return self._positions.get(vid)

    def episode_record(self) -> EpisodeRecord:
        """Per-vehicle results of the finished episode (after truncation)."""
        if self._record is None:
            raise ValueError("no finished episode: step until truncation first")
        return self._record

    @property
    def sumo(self) -> Any:
        """The live SUMO API (libsumo module or traci connection) for advanced use."""
        return self._api

    # ------------------------------------------------------------------ internals

    @property
    def _api(self) -> Any:
        if not self._session.running:
            raise ValueError("no simulation is running: call reset() first")
        return self._session.api

    def _agent(self, agent: str) -> AgentState:
        try:
            return self._agents[agent]
        except KeyError:
            raise ValueError(
                f"unknown agent {agent!r}; agents: {', '.join(self.possible_agents)}"
            ) from None

    def check_actions(self, actions: dict[str, int]) -> None:
        """Raise ValueError, saying what is wrong, unless ``actions`` is a valid step input."""
        check_actions(actions, self._agents, self.agents)

    @property
    def route_file(self) -> Path | None:
        """The current episode's route file."""
        return self._episode.route_file

    @property
    def demand_episode(self) -> DemandEpisode | None:
        """The current episode's drawn demand (None for a user route file)."""
        return self._episode.demand_episode

    def sumo_arguments(self) -> list[str]:
        """The SUMO command-line arguments of the current episode (without the binary)."""
        return self._episode.sumo_arguments()

    @property
    def sumo_options(self) -> tuple[str, ...]:
        """The SUMO options of the current episode (recorded with results)."""
        return self._episode.sumo_options

    def _start_simulation(self) -> None:
        assert self.seed is not None
        self._episode.start(self.seed)
        self._actuator = make_actuator(self.control, self._api, self.scenario, self.network.path)
        self._connect_zone_reader()
        self._exit_queues.start(self._api)

    def _connect_zone_reader(self) -> None:
        """The zone reader of the running simulation (a new one per SUMO start)."""
        self._zone_reader = make_zone_reader(self._api, self._session.backend,
                                             self._outputs.zones.lanes, list(self._agents),
                                             self.scenario.zone_range + 1.0)  # fmt: skip


def _check_arguments(
    scenario: Scenario, cav_rate: Any, render_mode: Any, control: str, observation: str
) -> None:
    """One clear error for a bad constructor argument."""
    if cav_rate is None and scenario.route_file is None:
        raise CvtscError("cav_rate is required unless the scenario has its own route file")
    if cav_rate is not None and not (
        isinstance(cav_rate, int | float) and 0.0 <= float(cav_rate) <= 1.0
    ):
        raise CvtscError(f"CAV rate must be in [0, 1], got {cav_rate!r}")
    modes = CvtscParallelEnv.metadata["render_modes"]
    if render_mode not in (None, *modes):
        raise CvtscError(f"render_mode must be None or one of {modes}, got {render_mode!r}")
    if control not in CONTROLS:
        raise CvtscError(f"unknown control {control!r}; valid: {', '.join(CONTROLS)}")
    if observation not in OBSERVATIONS:
        raise CvtscError(f"unknown observation {observation!r}; valid: {', '.join(OBSERVATIONS)}")


def parallel_env(scenario: Scenario | str, **kwargs: Any) -> CvtscParallelEnv:
    """A PettingZoo ``ParallelEnv`` for ``scenario`` (see :class:`CvtscParallelEnv`)."""
    return CvtscParallelEnv(scenario, **kwargs)


def _check_routes(scenario: Scenario, network: Network) -> None:
    """Raise a one-line error naming the cure if generated demand has no route to use."""
    if not network.routes:
        raise CvtscError(
            f"no vehicle can be generated on {scenario.net_file.name}: no fringe edge leads to "
            "another one on roads passenger cars may use; pass your own --routes FILE"
        )
