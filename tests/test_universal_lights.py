"""The layout-free light policy: phase tokens, tl-universal, and tl falling back to it."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli

from cvtsc_bench.baselines import cvtsc as cvtsc_baseline
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.policy import AgentFile
from cvtsc_bench.learn.token_policy import TokenActorCritic
from cvtsc_bench.learn.trainer import Trainer
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario
from cvtsc_bench.tokens import PHASE_FEATURES, TokenLimits

CURRENT, GREEN_TIME = PHASE_FEATURES.index("current"), PHASE_FEATURES.index("green_time")


@pytest.fixture(autouse=True)
def _cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CVTSC_BENCH_CACHE", str(tmp_path / "cache"))


def test_phase_tokens_say_which_green_is_shown_and_for_how_long() -> None:
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1500-2500", duration=80, seed=3,
                           control="signals", observation="tokens",
                           token_limits=TokenLimits())  # fmt: skip
    try:
        obs, _ = env.reset()
        agent = env.possible_agents[0]
        n_phases = env.action_space(agent).n
        inter = env.intersection(agent)
        tokens = obs[agent]["actions"]
        for k, phase in enumerate(inter.signal_phases):  # static part: the green it gives
            protected = [m for m in phase if not inter.movements[m].yields_to & phase]
            n = len(inter.movements)
            assert tokens[k, 2:5].tolist() == pytest.approx(
                [len(phase) / n, len(protected) / n, (len(phase) - len(protected)) / n]
            )
        seen = []
        for t in range(60):  # phase 0 for 20 s, then phase 1
            obs, *_ = env.step({agent: 0 if t < 20 else 1})
            tokens = obs[agent]["actions"]
            shown = int(np.argmax(tokens[:n_phases, CURRENT]))
            green = round(float(tokens[:, GREEN_TIME].max()) * 100)
            seen.append((shown, float(tokens[:, CURRENT].sum()), green))
        assert all(count == 1.0 for _, count, _ in seen)  # one phase is current
        assert seen[0] == (0, 1.0, 1) and seen[19] == (0, 1.0, 20)  # phase 0 green, counting
        assert seen[20][0] == 1  # changing to phase 1 (amber, clearance): it is the current one
        assert seen[-1] == (1, 1.0, 60 - 20 - 5)  # 5 s of amber and all-red, then green counts
    finally:
        env.close()


@pytest.fixture(scope="module")
def tiny_light_agent(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("tiny-lights")
    cfg = TrainConfig(controller="tl", observation="tokens", scenario="mixture",
                      cav_rate_range=(0.05, 0.95), episode_duration=150.0,
                      episodes_per_iteration=2, total_steps=300, eval_every=1, eval_episodes=1,
                      eval_duration=60.0, workers=1, token_width=16)  # fmt: skip
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("CVTSC_BENCH_CACHE", str(folder / "cache"))
        return Trainer(cfg, folder / "run").train(progress=False)


def test_a_light_policy_trains_on_phase_tokens_and_runs_on_any_junction(
    tiny_light_agent: Path,
) -> None:
    policy = AgentFile.load(tiny_light_agent).policy
    assert isinstance(policy, TokenActorCritic)
    assert policy.action_features == len(PHASE_FEATURES)
    done = run_cli("run", "--scenario", "random-junction:9", "--controller", "tl-universal",
                   "--controller-option", f"agent_file={tiny_light_agent}", "--duration",
                   "120", "--episodes", "1", "--no-progress", "--json")  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["vehicles"] > 0
    courtesy = run_cli("run", "--scenario", "t3", "--controller", "cvtsc-universal",
                       "--controller-option", f"agent_file={tiny_light_agent}",
                       "--duration", "30", "--no-progress")  # fmt: skip
    assert courtesy.returncode != 0 and "not a layout-free courtesy agent" in courtesy.stderr


def test_tl_acts_with_the_universal_light_policy_where_no_specialist_ships(
    tiny_light_agent: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    ships = {"tl-universal": tiny_light_agent}
    monkeypatch.setattr(cvtsc_baseline, "universal_weights", ships.get)
    junction = get_scenario("random-junction:9")
    result = run(RunConfig(junction, "tl", episodes=1, duration=120.0), progress=False)
    assert result.summary["vehicles"] > 0 and "acting with tl-universal" in result.notes[0]
    t3 = run(RunConfig(get_scenario("t3"), "tl", episodes=1, duration=30.0), progress=False)
    assert t3.notes == []  # a specialist ships for t3


def test_the_light_recipe_trains_phase_tokens_over_a_mixture() -> None:
    from cvtsc_bench import shipped
    from cvtsc_bench.learn.rollout import controls_of

    config = TrainConfig.from_toml(shipped.agents_folder() / "universal" / "tl-universal.toml")
    assert (config.observation, config.scenario, controls_of(config)) == (
        "tokens", "mixture", "signals")  # fmt: skip
    done = run_cli("run", "--scenario", "t3", "--controller", "tl-universal", "--duration", "30")
    if (shipped.agents_folder() / "universal" / "tl-universal.pt").is_file():
        assert done.returncode == 0, done.stderr
    else:
        assert done.returncode != 0 and "train --controller tl-universal" in done.stderr


def test_the_zero_shot_light_table_compares_the_agent_with_each_light_baseline(
    tiny_light_agent: Path, tmp_path: Path
) -> None:
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "experiments"))
    from lights_zero_shot import LIGHTS, main

    out = tmp_path / "lights.json"
    assert main(["--agent", str(tiny_light_agent), "--generated", "1", "--real", "game/cross",
                 "--episodes", "1", "--duration", "60", "--workers", "1",
                 "--out", str(out)]) == 0  # fmt: skip
    nets = json.loads(out.read_text())["nets"]
    assert [n["net"] for n in nets] == ["random-junction-v1:1000000", "custom:four-way-2lane-v3",
                                        "custom:pair-skewed-v3", "custom:cross-v3"]  # fmt: skip
    for row in nets:
        agent = row["tl-universal"]["travel_time_mean"]
        for name in LIGHTS:
            assert row["ratios"][name] == pytest.approx(agent / row[name]["travel_time_mean"])
        assert 0.0 <= row["changes_per_20s"] <= 20.0 / 6  # a change takes 5 s and a green 1 s
        assert ("rs" in row) != (row["net"] == "custom:cross-v3")  # cross has lights of its own
        (episode,) = row["tl-universal"]["episodes"]  # and episode by episode
        assert episode["seed"] == 710_000
        assert episode["travel_time_mean"] == pytest.approx(agent)
