"""The PettingZoo and Gymnasium contracts of the env, on real SUMO with short episodes."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

import cvtsc_bench
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.scenario import shipped_scenarios

SCENARIOS = sorted(shipped_scenarios())


@pytest.mark.parametrize("scenario_id", SCENARIOS)
def test_parallel_api(scenario_id: str, closing: list) -> None:
    env = cvtsc_bench.make(scenario_id, cav_rate=0.5, demand="2000-3000", duration=120, seed=1)
    closing.append(env)
    parallel_api_test(env, num_cycles=200)


@pytest.mark.parametrize("scenario_id", SCENARIOS)
def test_observations_stay_inside_their_space(scenario_id: str, closing: list) -> None:
    env = cvtsc_bench.parallel_env(
        scenario_id, cav_rate=0.5, demand="2000-3000", duration=400, seed=2
    )
    closing.append(env)
    observations, _ = env.reset()
    rng = np.random.default_rng(0)
    saw_vehicles = saw_cav_info = False
    steps = 0
    while env.agents:
        for agent, obs in observations.items():
            space = env.observation_space(agent)
            assert space.contains(obs), f"{agent} at t={env.time}"
            saw_vehicles |= bool(obs.reshape(-1, obs.size // _slots(env, agent))[:, 0].any())
        actions = {a: int(rng.integers(env.action_space(a).n)) for a in env.agents}
        observations, _, _, truncations, infos = env.step(actions)
        saw_cav_info |= any(i["needs_action"] for i in infos.values())
        steps += 1
    assert steps == 400
    assert saw_vehicles and saw_cav_info
    assert all(truncations.values())


def _slots(env, agent: str) -> int:
    return sum(s.capacity for s in env.intersection(agent).segments)


def test_spaces_are_cached_and_bounded(closing: list) -> None:
    env = cvtsc_bench.parallel_env("t3", cav_rate=0.5, duration=10)
    closing.append(env)
    space = env.observation_space("C")
    assert space is env.observation_space("C")
    assert env.action_space("C") is env.action_space("C")
    assert env.action_space("C").n == 4
    assert np.isfinite(space.low).all() and np.isfinite(space.high).all()


def test_agents_are_named_after_junctions(closing: list) -> None:
    env = cvtsc_bench.make("corridor-v0", cav_rate=0.3, duration=5)
    closing.append(env)
    assert env.possible_agents == ["J1", "J2", "J3"]


def test_reward_is_eta_a_tau_plus_eta_b_per_released_vehicle(closing: list) -> None:
    env = cvtsc_bench.parallel_env(
        "t3",
        cav_rate=0.5,
        demand="1500-2500",
        duration=300,
        seed=4,
        reward=cvtsc_bench.RewardConfig(eta_a=0.01, eta_b=2.0),
    )
    closing.append(env)
    env.reset()
    released_total = 0
    while env.agents:
        _, rewards, _, _, infos = env.step({"C": 0})
        released = infos["C"]["released"]
        assert rewards["C"] == pytest.approx(sum(0.01 * tau + 2.0 for _, tau in released))
        released_total += len(released)
    assert released_total > 50


def test_errors_are_value_errors_with_clear_messages(closing: list) -> None:
    env = cvtsc_bench.parallel_env("t3", cav_rate=0.5, duration=20)
    closing.append(env)
    with pytest.raises(ValueError, match="before reset"):
        env.step({"C": 0})
    env.reset(seed=0)
    with pytest.raises(ValueError, match="unknown agent"):
        env.step({"X": 0})
    with pytest.raises(ValueError, match=r"must be in \[0, 3\]"):
        env.step({"C": 4})
    with pytest.raises(ValueError, match="must be an int"):
        env.step({"C": 1.5})
    with pytest.raises(ValueError, match="no action"):
        env.step({})
    with pytest.raises(ValueError, match="unknown agent"):
        env.observation_space("nope")
    env.close()
    env.close()  # safe twice


def test_reset_is_deterministic(closing: list) -> None:
    env = cvtsc_bench.parallel_env("t3", cav_rate=0.5, demand="2000-3000", duration=150)
    closing.append(env)

    def rollout(seed: int) -> list[np.ndarray]:
        observations, _ = env.reset(seed=seed)
        out = [observations["C"]]
        while env.agents:
            observations, *_ = env.step({"C": int(env.time // 10) % 4})
            out.append(observations["C"])
        return out

    a, b, c = rollout(5), rollout(5), rollout(6)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=True))


def test_bad_constructor_arguments() -> None:
    with pytest.raises(CvtscError, match=r"CAV rate must be in \[0, 1\]"):
        cvtsc_bench.parallel_env("t3", cav_rate=1.5)
    with pytest.raises(CvtscError, match="unknown scenario 'nope'; valid: corridor-v0"):
        cvtsc_bench.parallel_env("nope")
    with pytest.raises(CvtscError, match="malformed demand"):
        cvtsc_bench.parallel_env("t3", demand="lots")
    with pytest.raises(CvtscError, match="render_mode"):
        cvtsc_bench.parallel_env("t3", render_mode="human")


def test_registry_refuses_overwrite_and_lists_ids() -> None:
    with pytest.raises(CvtscError, match="already registered"):
        cvtsc_bench.register("t3-v0", lambda **kw: None)
    with pytest.raises(CvtscError, match="valid: corridor-actuated-v0, corridor-actuated-v1, "):
        cvtsc_bench.make("t4-v0")
    assert {"t3-v0", "t3-signals-v0", "t3-actuated-v0", "t3-tokens-v0"} <= set(
        cvtsc_bench.registered_ids()
    )


def test_a_variant_is_a_registry_row_with_other_arguments() -> None:
    env = cvtsc_bench.make("t3-signals-v0", cav_rate=0.5, duration=5)
    try:
        assert env.control == "signals" and env.action_space("C").n == 3  # t3's green phases
    finally:
        env.close()
    env = cvtsc_bench.make("t3-tokens-v0", cav_rate=0.5, duration=5, control="signals")
    try:
        assert env.control == "signals" and "movements" in env.observation_space("C").spaces
    finally:
        env.close()


def test_gym_single_agent_view_passes_check_env() -> None:
    env = cvtsc_bench.gym_env("t3", cav_rate=0.5, demand="1000-2000", duration=60, seed=0)
    try:
        check_env(env, skip_render_check=True)
    finally:
        env.close()


def test_gym_view_refuses_multi_intersection() -> None:
    with pytest.raises(CvtscError, match="exactly one"):
        cvtsc_bench.gym_env("corridor", cav_rate=0.5)


def test_rgb_render_shows_lanes_and_vehicles(closing: list) -> None:
    env = cvtsc_bench.parallel_env(
        "t3", cav_rate=0.5, demand="2000-3000", duration=200, seed=3, render_mode="rgb_array"
    )
    closing.append(env)
    env.reset()
    blank = env.render()
    for _ in range(120):
        env.step({"C": 3})
    frame = env.render()
    assert frame.shape == (480, 480, 3) and frame.dtype == np.uint8
    from cvtsc_bench.render import CAV, HALTED, HV, ROAD

    def has(img: np.ndarray, color: tuple[int, int, int]) -> bool:
        roads = img[:-60]  # above the legend
        return bool((roads == np.array(color, np.uint8)).all(axis=-1).any())

    assert has(blank, ROAD) and not has(blank, HV)
    assert has(frame, HV) and has(frame, HALTED)
    assert has(frame, CAV) or has(frame, HALTED)


@pytest.mark.parametrize("observation", ["slots", "tokens"])
def test_every_step_answers_every_agent_in_order(observation: str, closing: list) -> None:
    """Idle agents' entries are made in bulk: still one fresh entry per agent, in order."""
    env = cvtsc_bench.make("corridor-v0", cav_rate=0.5, demand="0-1000", duration=120, seed=2,
                           observation=observation)  # fmt: skip
    closing.append(env)
    env.reset(seed=2)
    previous: dict = {}
    idle_seen = busy_seen = False
    while env.agents:
        agents = list(env.agents)
        observations, rewards, _, _, infos = env.step(dict.fromkeys(agents, 0))
        for outputs in (observations, rewards, infos):
            assert list(outputs) == agents
        assert all(obs is not None for obs in observations.values())
        for agent in agents:
            obs = observations[agent]
            first = obs if observation == "slots" else obs["vehicles"]
            if infos[agent]["vehicles"] == 0 and not env.zone_vehicles(agent):
                idle_seen = True
                assert not first.any() and first is not previous.get(agent)
            else:
                busy_seen = True
            previous[agent] = first
    assert idle_seen and busy_seen
