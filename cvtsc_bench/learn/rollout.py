"""Rollouts in worker processes: one SUMO each, the current policies, decision-only transitions.

A decision is taken only where ``needs_action`` is true (a CAV is in the zone); in between,
action 0 applies (there is no CAV to halt) and the per-second rewards accumulate into the
pending step with gamma^i. Agents of the same junction layout share one policy.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import CvtscParallelEnv, RewardConfig
from cvtsc_bench.generator import seeds_with_features
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.inference import Actor, Observation, concatenate, stack
from cvtsc_bench.learn.returns import adaptive_gae, return_scale
from cvtsc_bench.loop import play_episode
from cvtsc_bench.metrics import passage_rows, summarize, trip_rows
from cvtsc_bench.scenario import Scenario, custom_scenario, get_scenario, with_overrides
from cvtsc_bench.tokens import TokenLimits, resting_action

TOKENS = "tokens"
"""The layout key of the token observation: one policy for every junction of every net."""
MIXTURE = "mixture"
"""``scenario = "mixture"``: each episode's seed draws its net (:func:`episode_scenario`)."""
MIXTURE_SHIPPED = ("t3-v0", "tulla-v0", "corridor-v0")
"""The shipped scenarios of a mixture, versions pinned: a run's episodes stay the same when
a scenario gets a new version."""
TRAIN_JUNCTIONS = 1000
"""A mixture draws generated nets (chains, or grids: ``grid_share``) from seeds 0-999, far from
the held-out seeds."""


def layout_key(env: CvtscParallelEnv, agent: str) -> str:
    """Agents whose observation and action sizes match share parameters."""
    space = env.observation_space(agent)
    if space.shape is None:  # a Dict: the token observation
        return TOKENS
    obs_dim = int(np.prod(space.shape))
    return f"{obs_dim}x{env.action_space(agent).n}"


def episode_scenario(config: TrainConfig, seed: int) -> Scenario:
    """The scenario an episode plays: the config's (a scenario or a net file), or for a
    mixture one drawn from the seed; with ``program_phases``, its lights on program phases,
    and with ``min_green``, their greens held that long (unless ``published_share`` draws
    it as published)."""
    if config.scenario != MIXTURE:
        if config.scenario.endswith((".xml", ".xml.gz")):
            scenario = custom_scenario(config.scenario)
        else:
            scenario = get_scenario(config.scenario)
    else:
        rng = np.random.default_rng([seed, 1])
        if rng.random() < config.shipped_share:
            weights = np.asarray(config.shipped_weights, dtype=float)
            shares = weights / weights.sum() if weights.size else None  # None: the old draw
            scenario = get_scenario(str(rng.choice(MIXTURE_SHIPPED, p=shares)))
        else:
            low, high = generated_seed_range(config)
            # a stream of its own, so that a config without generated_features draws as before
            if config.generated_features and (
                np.random.default_rng([seed, 5]).random() < config.generated_features_share
            ):
                members = matching_members(low, high, config.generated_features)
                member = members[int(rng.integers(len(members)))]
            else:
                member = int(rng.integers(low, high + 1))
            # a stream of its own, so that grid_share = 0 draws every net as before
            grid = np.random.default_rng([seed, 3]).random() < config.grid_share
            family = "random-grid" if grid else f"random-junction-v{config.junction_version}"
            scenario = get_scenario(f"{family}:{member}")
    published = np.random.default_rng([seed, 4]).random() < config.published_share
    if published:
        return scenario  # no overrides
    if config.program_phases:
        scenario = with_overrides(scenario, light_phases="program", light_clearance=True)
    if config.min_green > 0:
        scenario = with_overrides(scenario, min_green=config.min_green)
    return scenario


def generated_seed_range(config: TrainConfig) -> tuple[int, int]:
    """(low, high), both included: the seeds a mixture's generated episodes draw from."""
    low, high = config.generated_seeds or (0, TRAIN_JUNCTIONS - 1)
    return low, high


@functools.cache
def matching_members(low: int, high: int, features: tuple[str, ...]) -> tuple[int, ...]:
    """The generated seeds a mixture with ``generated_features`` draws from (cached: one
    scan of the layouts per process)."""
    return seeds_with_features(low, high, features)


def episode_cav_rate(config: TrainConfig, seed: int) -> float:
    """The config's CAV rate, or one drawn from ``cav_rate_range`` by the episode's seed."""
    if not config.cav_rate_range:
        return config.cav_rate
    low, high = config.cav_rate_range
    return float(np.random.default_rng([seed, 2]).uniform(low, high))


def controls_of(config: TrainConfig) -> str:
    """What the trained controller acts on, as the controller itself declares it."""
    return str(load_controller(config.controller).controls)


def resting(config: TrainConfig) -> Callable[[Observation], int]:
    """The action of an agent that takes no decision: road signs (0); a layout-free light
    keeps its phase (``tokens.resting_action``), as its controller does. The paper's slot
    TL asks for phase 0 there, as it was trained."""
    if config.observation == TOKENS and controls_of(config) == "signals":
        return lambda obs: resting_action(obs, signals=True)  # type: ignore[arg-type]
    return lambda obs: 0


def make_env(config: TrainConfig, duration: float, demand: str, seed: int) -> CvtscParallelEnv:
    return CvtscParallelEnv(
        episode_scenario(config, seed),
        cav_rate=episode_cav_rate(config, seed),
        demand=demand,
        duration=duration,
        seed=seed,
        reward=RewardConfig(eta_a=config.eta_a, eta_b=config.eta_b),
        control=controls_of(config),
        observation=config.observation,
        token_limits=TokenLimits(),  # one padding for every net: batches of a mixture stack
    )


NO_LABEL = -1
"""``taught`` of a decision no teacher watched."""


@dataclass
class _Pending:
    obs: Observation
    action: int
    logp: float
    scale: float
    taught: int = NO_LABEL
    target: np.ndarray | None = None
    reward: float = 0.0
    seconds: int = 0


@dataclass
class Trajectory:
    """Finished decisions of one agent in one episode."""

    obs: list[Observation] = field(default_factory=list)
    actions: list[int] = field(default_factory=list)
    logps: list[float] = field(default_factory=list)
    scales: list[float] = field(default_factory=list)
    taught: list[int] = field(default_factory=list)
    targets: list[np.ndarray | None] = field(default_factory=list)
    rewards: list[float] = field(default_factory=list)
    seconds: list[int] = field(default_factory=list)

    def add(self, p: _Pending) -> None:
        self.obs.append(p.obs)
        self.actions.append(p.action)
        self.logps.append(p.logp)
        self.scales.append(p.scale)
        self.taught.append(p.taught)
        self.targets.append(p.target)
        self.rewards.append(p.reward)
        self.seconds.append(p.seconds)


def allowed_label(obs: Observation, label: int) -> int:
    """A teacher's choice as a label the policy can learn: a choice its observation does not
    allow (a specialist halting CAVs for nobody, ``action_allowed``) becomes road signs."""
    if isinstance(obs, dict) and not obs["action_allowed"][label]:  # slot vectors: as chosen
        return 0
    return label


def priced_target(
    costs: dict[int, float] | None, obs: Observation, temperature: float
) -> np.ndarray | None:
    """A teacher's priced candidates as a soft label: softmax(-(cost - cheapest) / T) over
    those the observation allows, zero elsewhere; None where fewer than two are priced."""
    if not costs or not isinstance(obs, dict):
        return None
    allowed = [a for a in sorted(costs) if obs["action_allowed"][a]]
    if len(allowed) < 2:
        return None
    prices = np.asarray([costs[a] for a in allowed], dtype=np.float64)
    weights = np.exp(-(prices - prices.min()) / temperature)
    target = np.zeros(len(obs["action_mask"]), dtype=np.float32)
    target[allowed] = weights / weights.sum()
    return target


def collect_episode(
    config: TrainConfig,
    policies: dict[str, Actor],
    seed: int,
    teach: bool = False,
    watch: bool = False,
) -> dict[str, Any]:
    """One training episode; returns per-layout batches with advantages and returns.

    The agents that need a decision in a step are acted for together: one batched forward
    of the policy per layout; the values of an agent's decisions are computed at the end, in
    one batch (:func:`_finish`). ``teach``: the config's ``teacher`` controller chooses the
    actions instead and the policy is not run (the batch's actions are its choices, with no
    log-probability; values and returns are the policy's, as in PPO). With a
    ``teacher_coef`` the teacher watches the policy's episodes too and its choice at each
    decision goes into the batch (``taught``; :data:`NO_LABEL` where it does not watch), and
    so it does with ``watch`` (DAgger: ``dagger_iterations``)."""
    rng = np.random.default_rng(seed)
    env = make_env(config, config.episode_duration, config.demand, seed)
    watch = bool(config.teacher) and (teach or watch or config.teacher_coef > 0)
    teacher = load_controller(config.teacher) if watch else None
    gamma = config.gamma
    layout = {a: layout_key(env, a) for a in env.possible_agents}
    capacity = {
        a: sum(s.capacity for s in env.intersection(a).segments) for a in env.possible_agents
    }
    pending: dict[str, _Pending | None] = dict.fromkeys(env.possible_agents)
    trajectories = {a: Trajectory() for a in env.possible_agents}
    total_reward = 0.0
    rest = resting(config)

    def decide(observations: dict[str, Observation], infos: dict[str, dict]) -> dict[str, int]:
        """Sample for the agents that need a decision; the others rest (:func:`resting`)."""
        actions = {a: rest(observations[a]) for a in env.agents}
        deciding: dict[str, list[str]] = {}
        for agent in env.agents:
            if infos[agent]["needs_action"]:
                deciding.setdefault(layout[agent], []).append(agent)
        taught = teacher.act(observations, infos) if teacher is not None else None
        # a teacher may name no choice on some scenarios (SpecialistWhereShipped)
        labelled = taught is not None and getattr(teacher, "labels", True)
        temperature = config.teacher_cost_temperature
        priced = getattr(teacher, "priced", {}) if labelled and temperature > 0 else {}
        for key, agents in deciding.items():
            labels = ([allowed_label(observations[a], taught[a]) for a in agents] if labelled
                      else [NO_LABEL] * len(agents))  # fmt: skip
            if not teach:
                batch = stack([observations[a] for a in agents])
                chosen, logps = policies[key].sample_actions(batch, rng)
            else:  # the teacher's choices; imitation reads no log-probability
                chosen = np.asarray(labels)
                logps = np.full(len(agents), np.nan)
            for i, agent in enumerate(agents):
                scale = (
                    return_scale(infos[agent]["vehicles"], capacity[agent], config.scaling_power)
                    if config.return_scaling
                    else 1.0
                )
                previous = pending[agent]
                if previous is not None:
                    trajectories[agent].add(previous)
                action = int(chosen[i])
                target = priced_target(priced.get(agent), observations[agent], temperature)
                pending[agent] = _Pending(
                    observations[agent], action, float(logps[i]), scale, int(labels[i]), target
                )
                actions[agent] = action
        return actions

    def credit(rewards: dict[str, float]) -> None:
        """Each pending decision earns the rewards until the next one, discounted per s."""
        nonlocal total_reward
        for agent, reward in rewards.items():
            total_reward += reward
            p = pending[agent]
            if p is not None:
                p.reward += gamma**p.seconds * reward
                p.seconds += 1

    try:
        on_reset = (lambda: teacher.reset(env)) if teacher is not None else None
        observations, infos = play_episode(env, seed, decide, on_reset, credit)
        batches = _finish(config, policies, layout, trajectories, pending, observations, infos,
                          capacity)  # fmt: skip
    finally:
        env.close()
    decisions = sum(len(t.actions) for t in trajectories.values())
    return {
        "seed": seed,
        "batches": batches,
        "decisions": decisions,
        "reward": total_reward,
        "seconds": config.episode_duration,
    }


def _finish(
    config: TrainConfig,
    policies: dict[str, Actor],
    layout: dict[str, str],
    trajectories: dict[str, Trajectory],
    pending: dict[str, _Pending | None],
    last_obs: dict[str, Observation],
    last_infos: dict[str, dict],
    capacity: dict[str, int],
) -> dict[str, dict[str, np.ndarray]]:
    """Close each trajectory (bootstrapping past the truncation) and compute GAE, with the
    values of all its decisions and of the last observation from one batched forward."""
    out: dict[str, dict[str, list]] = {}
    for agent, traj in trajectories.items():
        p = pending[agent]
        if p is not None:
            traj.add(p)
        if not traj.actions:
            continue
        policy = policies[layout[agent]]
        obs_last = last_obs.get(agent)
        observed = traj.obs + ([obs_last] if obs_last is not None else [])
        values = np.asarray(policy.values(stack(observed)), dtype=np.float64)
        last_value = 0.0
        if obs_last is not None:
            n_last = last_infos.get(agent, {}).get("vehicles", 0)
            last_scale = (
                return_scale(n_last, capacity[agent], config.scaling_power)
                if config.return_scaling
                else 1.0
            )
            last_value = values[-1] / last_scale
        scales = np.asarray(traj.scales)
        values_unscaled = values[: len(traj.actions)] / scales
        adv, ret = adaptive_gae(
            np.asarray(traj.rewards),
            np.asarray(traj.seconds),
            values_unscaled,
            last_value,
            config.gamma,
            config.gae_lambda,
        )
        batch = out.setdefault(
            layout[agent],
            {"obs": [], "actions": [], "logps": [], "taught": [], "advantages": [], "returns": []},
        )
        batch["obs"].append(stack(traj.obs))
        batch["actions"].append(np.asarray(traj.actions))
        batch["logps"].append(np.asarray(traj.logps))
        batch["taught"].append(np.asarray(traj.taught, dtype=np.int64))
        if config.teacher_cost_temperature > 0:  # zero rows: the teacher's choice alone
            width = len(traj.obs[0]["action_mask"])
            none = np.zeros(width, dtype=np.float32)
            batch.setdefault("targets", []).append(
                np.stack([none if t is None else t for t in traj.targets])
            )
        batch["advantages"].append(adv * scales)
        batch["returns"].append(ret * scales)
    return {key: {k: concatenate(v) for k, v in b.items()} for key, b in out.items()}


def evaluate_episode(
    config: TrainConfig,
    policies: dict[str, Actor] | None,
    demand: str,
    seed: int,
    rule: str = "",
) -> dict[str, Any]:
    """One greedy evaluation episode (``policies=None``: road signs, or the controller named
    ``rule`` where one is given); the paper's figures."""
    env = make_env(config, config.eval_duration, demand, seed)
    layout = {a: layout_key(env, a) for a in env.possible_agents}
    rest = resting(config)
    controller = load_controller(rule) if rule else None

    def decide(observations: dict[str, Observation], infos: dict[str, dict]) -> dict[str, int]:
        if controller is not None:
            return controller.act(observations, infos)
        return {
            a: policies[layout[a]].greedy(observations[a])
            if policies is not None and infos[a]["needs_action"]
            else rest(observations[a])
            for a in env.agents
        }

    try:
        play_episode(env, seed, decide, (lambda: controller.reset(env)) if controller else None)
        record = env.episode_record()
    finally:
        env.close()
    return {
        "demand": demand,
        "seed": seed,
        "passages": passage_rows(record, seed),
        "trips": trip_rows(record, seed),
        "safety": record.safety,
    }


def summarize_eval(episodes: list[dict[str, Any]]) -> dict[str, float]:
    """Throughput and travel time mean/std per density level, pooled over its episodes."""
    out: dict[str, float] = {}
    for demand in sorted({e["demand"] for e in episodes}, key=lambda d: float(d.split("-")[0])):
        group = [e for e in episodes if e["demand"] == demand]
        s = summarize(
            [r for e in group for r in e["passages"]],
            [r for e in group for r in e["trips"]],
            [e["safety"] for e in group],
        )
        out[f"{demand}/throughput"] = s["throughput"]
        out[f"{demand}/travel_time_mean"] = s["travel_time_mean"]
        out[f"{demand}/travel_time_std"] = s["travel_time_std"]
    return out
