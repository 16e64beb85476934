"""The trainer end to end on tiny runs: checkpoints, resume, agent files that load and act."""

from __future__ import annotations

import csv
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import torch
from conftest import run_cli

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.policy import AgentFile
from cvtsc_bench.learn.trainer import Trainer

TINY = dict(
    episode_duration=150.0,
    episodes_per_iteration=2,
    total_steps=300,
    hidden=(32,),
    eval_every=1,
    eval_episodes=1,
    eval_duration=60.0,
    workers=1,
    epochs=2,
)


def test_tiny_training_run_writes_a_checkpoint_that_loads_and_acts(tmp_path: Path) -> None:
    out = tmp_path / "run"
    agent_path = Trainer(TrainConfig(scenario="t3", cav_rate=0.5, **TINY), out).train(
        progress=False
    )
    assert {"checkpoint.pt", "config.toml", "progress.csv", "final.pt", "best.pt"} <= {
        p.name for p in out.iterdir()
    }
    assert (out / "reference_eval.json").exists()
    assert any((out / "tensorboard").iterdir())
    with open(out / "progress.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 1 and float(rows[0]["sim_seconds"]) == 300
    assert rows[0]["eval/1000-2000/throughput"]
    agent = AgentFile.load(agent_path)
    assert agent.meta["config"]["cav_rate"] == 0.5 and agent.meta["sim_seconds"] == 300
    env = CvtscParallelEnv("t3", cav_rate=0.5, duration=60, seed=3)
    try:
        observations, _ = env.reset()
        while env.agents:
            action = agent.policy.frozen().greedy(observations["C"])
            assert env.action_space("C").contains(action)
            observations, *_ = env.step({"C": action})
    finally:
        env.close()


def test_resume_continues_where_it_stopped(tmp_path: Path) -> None:
    out = tmp_path / "run"
    Trainer(TrainConfig(**TINY), out).train(progress=False)
    resumed = Trainer.resume(out, total_steps=600)
    assert resumed.iteration == 1 and resumed.sim_seconds == 300
    resumed.train(progress=False)
    with open(out / "progress.csv") as fh:
        assert [r["iteration"] for r in csv.DictReader(fh)] == ["1", "2"]


def test_traffic_light_agent_trains_on_the_signalized_variant(tmp_path: Path) -> None:
    cfg = TrainConfig(controller="tl", **TINY)
    agent = AgentFile.load(Trainer(cfg, tmp_path / "tl").train(progress=False))
    assert agent.policy.n_actions == 3  # the three green phases of t3


def test_no_return_scaling_changes_the_returns(tmp_path: Path) -> None:
    from cvtsc_bench.learn.rollout import collect_episode
    from cvtsc_bench.learn.trainer import build_policies, frozen_policies

    cfg = TrainConfig(**TINY)
    states = frozen_policies(build_policies(cfg))
    scaled = collect_episode(cfg, states, seed=4)["batches"]
    cfg.return_scaling = False
    plain = collect_episode(cfg, states, seed=4)["batches"]
    (key,) = scaled
    assert np.array_equal(scaled[key]["actions"], plain[key]["actions"])
    assert not np.allclose(scaled[key]["returns"], plain[key]["returns"])
    # rho = (N_c / n) ** 0.2 >= 1: scaled returns are larger for these positive rewards
    assert scaled[key]["returns"].mean() > plain[key]["returns"].mean()


def test_train_cli_smoke(tmp_path: Path) -> None:
    config = tmp_path / "tiny.toml"
    config.write_text(TrainConfig(**TINY).to_toml())
    out = tmp_path / "cli-run"
    done = run_cli("train", "--config", str(config), "--out", str(out), "--no-progress")
    assert done.returncode == 0, done.stderr
    assert (out / "final.pt").exists()
    again = run_cli("train", "--config", str(config), "--out", str(out), "--no-progress")
    assert again.returncode != 0 and "already holds a run" in again.stderr


def test_bad_training_config(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("learning_rat = 1\n")
    with pytest.raises(CvtscError, match="unknown field"):
        TrainConfig.from_toml(bad)


def test_warm_start_loads_the_policy_and_warmup_trains_only_the_critic(tmp_path: Path) -> None:
    first = AgentFile.load(Trainer(TrainConfig(**TINY), tmp_path / "a").train(progress=False))
    cfg = TrainConfig(**{**TINY, "total_steps": 600}, init_policy=str(tmp_path / "a" / "final.pt"),
                      value_warmup=1)  # fmt: skip
    trainer = Trainer(cfg, tmp_path / "b")
    (policy,) = trainer.policies.values()
    loaded = {k: v.clone() for k, v in policy.policy.state_dict().items()}
    for k, v in first.policy.policy.state_dict().items():
        assert torch.equal(loaded[k], v)
    value_before = [p.clone() for p in policy.value.parameters()]
    trainer.config = replace(cfg, total_steps=300)
    trainer.train(progress=False)  # iteration 0 < value_warmup: critic only
    for k, v in policy.policy.state_dict().items():
        assert torch.equal(v, loaded[k])
    value_after = list(policy.value.parameters())
    assert any(not torch.equal(a, b) for a, b in zip(value_before, value_after, strict=True))
    trainer.config = cfg
    trainer.train(progress=False)  # now the policy learns too
    assert any(not torch.equal(v, loaded[k]) for k, v in policy.policy.state_dict().items())


def test_warm_start_from_another_layout_is_refused(tmp_path: Path) -> None:
    Trainer(TrainConfig(**TINY), tmp_path / "a").train(progress=False)
    cfg = TrainConfig(**TINY, scenario="tulla", init_policy=str(tmp_path / "a" / "final.pt"))
    with pytest.raises(CvtscError, match="matches no layout of tulla"):
        Trainer(cfg, tmp_path / "b")
    with pytest.raises(CvtscError, match="not found"):
        Trainer(TrainConfig(**TINY, init_policy="agents/t3/nope.pt"), tmp_path / "c")


def test_shipped_agents_resolve_by_their_place_in_baselines() -> None:
    from cvtsc_bench.learn.policy import resolve_agent_path

    assert resolve_agent_path("baselines/agents/t3/a5.pt").is_file()
    assert resolve_agent_path("agents/t3/a5.pt").is_file()


def _final_weights(path: Path) -> dict[str, torch.Tensor]:
    """The policy network an agent file holds (it ships no value network)."""
    return AgentFile.load(path).policy.policy.state_dict()


def _same(a: dict[str, torch.Tensor], b: dict[str, torch.Tensor]) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.parametrize("overlap", [False, True])
def test_one_and_two_workers_train_the_same_policy(tmp_path: Path, overlap: bool) -> None:
    cfg = TrainConfig(**{**TINY, "total_steps": 900}, overlap_update=overlap)
    one = Trainer(cfg, tmp_path / "one").train(progress=False)
    threads = torch.get_num_threads()
    two = Trainer(replace(cfg, workers=2), tmp_path / "two").train(progress=False)
    assert _same(_final_weights(one), _final_weights(two))
    assert torch.get_num_threads() == threads  # an overlapping run's one thread given back
    if overlap:  # the next rollouts were played by the policy before the update: one stale
        serial = replace(cfg, overlap_update=False)
        plain = Trainer(serial, tmp_path / "serial").train(progress=False)
        assert not _same(_final_weights(one), _final_weights(plain))


def test_a_resumed_overlapping_run_matches_an_uninterrupted_one(tmp_path: Path) -> None:
    from cvtsc_bench.learn.trainer import _InlineExecutor

    cfg = TrainConfig(**{**TINY, "total_steps": 900}, overlap_update=True)
    whole = Trainer(cfg, tmp_path / "whole").train(progress=False)
    part = Trainer(cfg, tmp_path / "part")
    (tmp_path / "part").mkdir()
    executor = _InlineExecutor()
    part.reference_eval = part._evaluate(executor, road_signs=True)
    part._step(executor)  # one iteration, the next one's episodes already played ...
    part.checkpoint()  # ... and dropped here: resume plays them again with the same weights
    resumed = Trainer.resume(tmp_path / "part")
    assert resumed.iteration == 1 and resumed._rollout_policies is not None
    assert _same(_final_weights(whole), _final_weights(resumed.train(progress=False)))


def test_training_on_local_ray_matches_the_local_pool(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    cfg = TrainConfig(**{**TINY, "total_steps": 600, "workers": 2})
    pool = Trainer(cfg, tmp_path / "pool").train(progress=False)
    ray = Trainer(cfg, tmp_path / "ray").train(progress=False, ray_address="local")
    assert _same(_final_weights(pool), _final_weights(ray))


def test_every_config_field_is_a_documented_train_flag(tmp_path: Path) -> None:
    from dataclasses import fields

    from cvtsc_bench.cli import HAND_WRITTEN_FLAGS

    shown = run_cli("train", "--help").stdout
    for f in fields(TrainConfig):
        if f.name not in HAND_WRITTEN_FLAGS:
            assert "--" + f.name.replace("_", "-") in shown, f.name
    config = tmp_path / "tiny.toml"
    config.write_text(TrainConfig(**TINY).to_toml())
    out = tmp_path / "run"
    done = run_cli("train", "--config", str(config), "--out", str(out), "--no-progress",
                   "--learning-rate", "0.001", "--hidden", "16", "16",
                   "--no-overlap-update")  # fmt: skip
    assert done.returncode == 0, done.stderr
    written = TrainConfig.from_toml(out / "config.toml")
    assert written.learning_rate == 0.001 and written.hidden == (16, 16)


def test_train_resume_takes_the_settings_given_beside_it(tmp_path: Path, capsys) -> None:
    """``train --resume RUN --steps N --epochs K``: the resumed run takes them (they were
    once silently dropped); what fixes the run (its scenario, networks) is refused in one
    line, and so is a --config."""
    from cvtsc_bench.cli import main

    out = tmp_path / "run"
    Trainer(TrainConfig(**TINY), out).train(progress=False)
    args = ["train", "--resume", str(out), "--no-progress"]
    assert main([*args, "--steps", "600", "--epochs", "1"]) == 0
    state = torch.load(out / "checkpoint.pt", map_location="cpu", weights_only=False)
    assert state["config"]["epochs"] == 1 and state["sim_seconds"] == 600
    capsys.readouterr()
    refused = [
        (["--scenario", "tulla"], "keeps its --net or --scenario"),
        (["--token-width", "16"], "keeps its --token-width"),
        (["--config", str(tmp_path / "x.toml")], "--config starts a run"),
    ]
    for extra, needle in refused:
        assert main([*args, *extra]) != 0
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and needle in err, err


@pytest.mark.parametrize("controller", ["cvtsc", "tl", "cvtsc-universal"])
def test_rollout_workers_never_import_torch(controller: str) -> None:
    """A rollout worker plays with numpy actors: making its env (which asks the controller
    what it drives) and playing an episode load no torch, which costs seconds per worker."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from cvtsc_bench.learn.config import TrainConfig\n"
        "from cvtsc_bench.learn.rollout import make_env\n"
        f"env = make_env(TrainConfig(controller={controller!r}), 30, '0-1000', 1)\n"
        "env.reset(seed=1)\n"
        "while env.agents:\n"
        "    env.step(dict.fromkeys(env.agents, 0))\n"
        "env.close()\n"
        "print('torch' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip() == "False"
