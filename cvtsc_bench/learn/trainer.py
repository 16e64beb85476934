"""The PPO training loop: rollouts in worker processes, updates here, periodic evaluation at the
five density levels, CSV + TensorBoard logs, checkpoints every iteration and ``--resume``.

Episode seeds depend only on the config seed and the iteration, and batches are assembled in
seed order, so a run does not depend on how many workers collected it.
"""

from __future__ import annotations

import csv
import json
import math
import time
from concurrent.futures import Executor, Future
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import numpy as np
import torch

from cvtsc_bench.controllers import load_controller
from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.generator import HELD_OUT_SEEDS, parse_instance
from cvtsc_bench.generator import VERSIONS as GENERATOR_VERSIONS
from cvtsc_bench.grids import parse_grid
from cvtsc_bench.learn.adam import FusedAdam
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.inference import Actor, concatenate
from cvtsc_bench.learn.policy import ActorCritic, AgentFile, resolve_agent_path
from cvtsc_bench.learn.ppo import (
    grouped_optimizer_state,
    imitation_update,
    make_optimizer,
    ppo_update,
)
from cvtsc_bench.learn.rollout import (
    MIXTURE,
    MIXTURE_SHIPPED,
    TOKENS,
    TRAIN_JUNCTIONS,
    collect_episode,
    controls_of,
    evaluate_episode,
    generated_seed_range,
    layout_key,
    make_env,
    matching_members,
    summarize_eval,
)
from cvtsc_bench.learn.token_policy import TokenActorCritic, widen_optimizer_moments
from cvtsc_bench.sumo_home import sumo_version
from cvtsc_bench.workers import RayExecutor, process_pool

EVAL_SEED = 900_000
"""Evaluation episodes use seeds from here on: never the leaderboard's test seeds."""


def build_policies(config: TrainConfig) -> dict[str, ActorCritic | TokenActorCritic]:
    """One fresh network per junction layout of the scenario; tokens: one for all."""
    if config.observation == TOKENS:
        signals = controls_of(config) == "signals"
        return {TOKENS: TokenActorCritic(width=config.token_width, signals=signals)}
    env = make_env(config, 10.0, "0-0", 0)
    try:
        keys = sorted({layout_key(env, a) for a in env.possible_agents})
    finally:
        env.close()
    policies: dict[str, ActorCritic | TokenActorCritic] = {}
    for key in keys:
        obs_dim, n_actions = (int(x) for x in key.split("x"))
        policies[key] = ActorCritic(obs_dim, n_actions, config.hidden)
    return policies


def frozen_policies(policies: dict[str, ActorCritic | TokenActorCritic]) -> dict[str, Actor]:
    """What the trainer sends its rollout workers: the numpy copy of each layout's policy."""
    return {key: policy.frozen() for key, policy in policies.items()}


class _InlineExecutor(Executor):
    """Runs tasks in this process (``workers=1``)."""

    def submit(self, fn, /, *args, **kwargs):  # type: ignore[no-untyped-def, override]
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:
            future.set_exception(exc)
        return future


class Trainer:
    """Trains one agent (a policy per junction layout) as described by a :class:`TrainConfig`."""

    def __init__(self, config: TrainConfig, out: Path) -> None:
        self.config = config
        self.out = Path(out)
        torch.manual_seed(config.seed)
        torch.set_flush_denormal(True)  # a tiny weight must not make the update crawl
        _check_settings(config)  # before the policies, whose sizes come from an episode's env
        self.policies = build_policies(config)
        if config.init_policy:
            self._warm_start(config.init_policy)
        self.optimizers = {k: make_optimizer(p, config) for k, p in self.policies.items()}
        self.iteration = 0
        self.sim_seconds = 0.0
        self.decisions = 0
        self.wall = 0.0
        self.best_score = math.inf
        self.last_eval: dict[str, float] = {}
        self.reference_eval: dict[str, float] = {}
        """Road signs on the same evaluation episodes: the line the curves are read against."""
        self.rule_eval: dict[str, float] = {}
        """``rule_reference`` on the same evaluation episodes (empty: none asked for)."""
        self.rng = np.random.default_rng(config.seed)
        self._ahead: list[Future] | None = None
        """Episodes of the next iteration, submitted before this one's update (overlap)."""
        self._rollout_policies: dict[str, Actor] | None = None
        """The policies those episodes are played with (checkpointed: a resumed run plays
        them again with the same weights)."""

    def _warm_start(self, name: str) -> None:
        """Load a shipped agent's policy weights into every policy of its layout."""
        path = resolve_agent_path(name)
        agent = AgentFile.load(path).policy
        if isinstance(agent, TokenActorCritic):
            mine = self.policies.get(TOKENS)
            if not isinstance(mine, TokenActorCritic) or mine.shape != agent.shape:
                raise CvtscError(
                    f"init_policy {name} is a token policy {agent.shape}; this run needs "
                    "observation = 'tokens' and the same token_width"
                )
            mine.load_state_dict(agent.state_dict())
            return
        matched = [
            p for p in self.policies.values()
            if (p.obs_dim, p.n_actions, p.hidden) == (agent.obs_dim, agent.n_actions, agent.hidden)
        ]  # fmt: skip
        if not matched:
            have = ", ".join(f"{p.obs_dim}x{p.n_actions} {list(p.hidden)}"
                             for p in self.policies.values())  # fmt: skip
            raise CvtscError(
                f"init_policy {name}: {agent.obs_dim}x{agent.n_actions} {list(agent.hidden)} "
                f"matches no layout of {self.config.scenario} ({have})"
            )
        for policy in matched:
            policy.policy.load_state_dict(agent.policy.state_dict())

    # ------------------------------------------------------------------ persistence

    def checkpoint(self) -> None:
        state = {
            "config": asdict(self.config),
            "iteration": self.iteration,
            "sim_seconds": self.sim_seconds,
            "decisions": self.decisions,
            "wall": self.wall,
            "best_score": self.best_score,
            "last_eval": self.last_eval,
            "reference_eval": self.reference_eval,
            "rule_eval": self.rule_eval,
            "policies": {k: p.state_dict() for k, p in self.policies.items()},
            "optimizers": {k: o.state_dict() for k, o in self.optimizers.items()},
            "rng": self.rng.bit_generator.state,
            "torch_rng": torch.get_rng_state(),
            "rollout_policies": self._rollout_policies,
        }
        tmp = self.out / "checkpoint.pt.part"
        torch.save(state, tmp)
        tmp.replace(self.out / "checkpoint.pt")

    @classmethod
    def resume(cls, out: Path, **overrides: Any) -> Trainer:
        path = Path(out) / "checkpoint.pt"
        if not path.is_file():
            raise CvtscError(f"nothing to resume: {path} not found")
        state = torch.load(path, map_location="cpu", weights_only=False)
        data = dict(state["config"])
        data["hidden"] = tuple(data["hidden"])
        data["cav_rate_range"] = tuple(data.get("cav_rate_range", ()))
        data.update({k: v for k, v in overrides.items() if v is not None})
        trainer = cls(TrainConfig(**data), out)
        for k, p in trainer.policies.items():
            p.load_state_dict(state["policies"][k])
        for k, o in trainer.optimizers.items():
            o.load_state_dict(grouped_optimizer_state(trainer.policies[k], state["optimizers"][k]))
            widen_optimizer_moments(trainer.policies[k], o)
        trainer.iteration = state["iteration"]
        trainer.sim_seconds = state["sim_seconds"]
        trainer.decisions = state["decisions"]
        trainer.wall = state["wall"]
        trainer.best_score = state["best_score"]
        trainer.last_eval = state["last_eval"]
        trainer.reference_eval = state.get("reference_eval", {})
        trainer.rule_eval = state.get("rule_eval", {})
        trainer.rng.bit_generator.state = state["rng"]
        torch.set_rng_state(state["torch_rng"])
        trainer._rollout_policies = state.get("rollout_policies")
        return trainer

    def save_agent(self, name: str, extra: dict[str, Any] | None = None) -> Path:
        """Write the shipped form of the agent (policy only) with its provenance."""
        if len(self.policies) != 1:
            raise CvtscError("agents with several junction layouts are not supported yet")
        (policy,) = self.policies.values()
        meta = {
            "config": asdict(self.config),
            "iteration": self.iteration,
            "sim_seconds": self.sim_seconds,
            "decisions": self.decisions,
            "wall_seconds": round(self.wall, 1),
            "sumo_version": sumo_version(),
            "torch_version": torch.__version__,
            "eval": self.last_eval,
            "reference_eval_rs": self.reference_eval,
            **(extra or {}),
        }
        if self.rule_eval:
            meta["reference_eval_rule"] = {"controller": self.config.rule_reference,
                                           **self.rule_eval}  # fmt: skip
        path = self.out / name
        AgentFile(policy, meta).save(path)
        return path

    # ------------------------------------------------------------------ the loop

    def train(self, progress: bool = True, ray_address: str | None = None) -> Path:
        """Train to ``total_steps``; ``ray_address``: rollouts and evaluations as tasks on a
        Ray cluster (``"local"`` starts one), with the same result as the local pool."""
        cfg = self.config
        self.out.mkdir(parents=True, exist_ok=True)
        (self.out / "config.toml").write_text(cfg.to_toml())
        logger = _Logger(self.out)
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=cfg.total_steps, initial=int(self.sim_seconds), unit="sim-s",
                       desc=f"train {cfg.scenario} {cfg.controller} p={cfg.cav_rate:g}",
                       dynamic_ncols=True)  # fmt: skip
        executor: Executor
        threads = torch.get_num_threads()  # given back when the run ends
        if ray_address is not None:
            executor = RayExecutor(ray_address, cfg.workers)
        elif cfg.workers > 1:
            executor = process_pool(cfg.workers)
            if cfg.overlap_update:
                # the update shares the cores with the workers: more threads only spin
                torch.set_num_threads(1)
        else:
            executor = _InlineExecutor()
        try:
            with executor:
                if not self.reference_eval:
                    self.reference_eval = self._evaluate(executor, road_signs=True)
                    (self.out / "reference_eval.json").write_text(
                        json.dumps({"controller": "rs", **self.reference_eval}, indent=2) + "\n"
                    )
                if cfg.rule_reference and not self.rule_eval:
                    self.rule_eval = self._evaluate(executor, rule=cfg.rule_reference)
                    rule_json = {"controller": cfg.rule_reference, **self.rule_eval}
                    (self.out / "rule_eval.json").write_text(json.dumps(rule_json, indent=2) + "\n")
                while self.sim_seconds < cfg.total_steps:
                    stats = self._step(executor)
                    logger.log(stats)
                    self.checkpoint()
                    if bar is not None:
                        bar.n = min(int(self.sim_seconds), cfg.total_steps)
                        post = {"reward": f"{stats['reward_per_episode']:.1f}"}
                        if "eval/score" in stats:
                            post["eval_tt"] = f"{stats['eval/score']:.1f}s"
                        bar.set_postfix(post)
                        bar.refresh()
        finally:
            torch.set_num_threads(threads)
            logger.close()
            if bar is not None:
                bar.close()
        return self.save_agent("final.pt")

    def _step(self, executor: Executor) -> dict[str, Any]:
        """One iteration: collect, update, and every ``eval_every`` iterations evaluate."""
        cfg = self.config
        started = time.perf_counter()
        stats: dict[str, Any] = self._iterate(executor)
        self.iteration += 1
        improved = False
        if self.iteration % cfg.eval_every == 0 or self.sim_seconds >= cfg.total_steps:
            eval_started = time.perf_counter()
            self.last_eval = self._evaluate(executor)
            stats["time/evaluation"] = round(time.perf_counter() - eval_started, 3)
            stats.update({f"eval/{k}": v for k, v in self.last_eval.items()})
            score = float(
                np.mean([v for k, v in self.last_eval.items() if k.endswith("travel_time_mean")])
            )
            stats["eval/score"] = score
            improved = score < self.best_score
            self.best_score = min(score, self.best_score)
        self.wall += time.perf_counter() - started
        if improved:
            self.save_agent("best.pt", {"selected_by": "mean eval travel time over the levels"})
        if imitation_iterations(cfg) and self.iteration == imitation_iterations(cfg):
            # the cloned policy and its critic: what a variant of the run can start from
            self.save_agent("taught.pt", {"selected_by": f"the end of {cfg.teacher}'s iterations"})
        stats.update(
            iteration=self.iteration,
            sim_seconds=self.sim_seconds,
            decisions=self.decisions,
            wall_seconds=round(self.wall, 2),
        )
        return stats

    def _submit_rollouts(
        self, executor: Executor, iteration: int, policies: dict[str, Actor]
    ) -> list[Future]:
        cfg = self.config
        base = cfg.seed * 1_000_000 + iteration * cfg.episodes_per_iteration
        seeds = [base + j for j in range(cfg.episodes_per_iteration)]
        teach = iteration < cfg.teacher_iterations
        watch = iteration < imitation_iterations(cfg)
        return [executor.submit(collect_episode, cfg, policies, s, teach, watch) for s in seeds]

    def _iterate(self, executor: Executor) -> dict[str, float]:
        """Collect this iteration's episodes and update on them.

        With ``overlap_update`` the next iteration's episodes are submitted before the update,
        played by the policy as it was before it (one iteration stale): the workers play while
        the update runs. The episodes and the update do not depend on when a worker ran them,
        so the result is the same for any number of workers."""
        cfg = self.config
        started = time.perf_counter()
        if self._ahead is None:
            policies = self._rollout_policies or frozen_policies(self.policies)
            self._ahead = self._submit_rollouts(executor, self.iteration, policies)
        episodes = [f.result() for f in self._ahead]  # in seed order, whatever the workers
        self._ahead = None
        self._rollout_policies = None
        self.sim_seconds += sum(e["seconds"] for e in episodes)
        self.decisions += sum(e["decisions"] for e in episodes)
        if cfg.overlap_update and self.sim_seconds < cfg.total_steps:
            self._rollout_policies = frozen_policies(self.policies)
            self._ahead = self._submit_rollouts(
                executor, self.iteration + 1, self._rollout_policies
            )
        collected = time.perf_counter()
        stats: dict[str, float] = {
            "reward_per_episode": float(np.mean([e["reward"] for e in episodes])),
            "decisions_per_episode": float(np.mean([e["decisions"] for e in episodes])),
        }
        for key, policy in self.policies.items():
            parts = [e["batches"][key] for e in episodes if key in e["batches"]]
            if not parts:
                continue
            batch = {k: concatenate([p[k] for p in parts]) for k in parts[0]}
            stats.update(self._update(policy, self.optimizers[key], batch))
        stats["time/rollout"] = round(collected - started, 3)
        stats["time/update"] = round(time.perf_counter() - collected, 3)
        return stats

    def _update(self, policy: Any, optimizer: FusedAdam, batch: dict[str, Any]) -> dict[str, float]:
        cfg = self.config
        cloning = self.iteration < imitation_iterations(cfg)
        if cloning and self.iteration >= cfg.teacher_iterations:  # DAgger: the policy played
            batch = {**batch, "actions": batch["taught"]}
        if len(optimizer.param_groups) > 1:  # a token policy: its own rate once PPO runs
            rate = cfg.learning_rate if cloning else cfg.policy_learning_rate or cfg.learning_rate
            optimizer.param_groups[0]["lr"] = rate
        if cloning:
            return imitation_update(policy, optimizer, batch, cfg, self.rng)
        critic_only = self.iteration < cfg.value_warmup
        return ppo_update(policy, optimizer, batch, cfg, self.rng, critic_only)

    def _evaluate(
        self, executor: Executor, road_signs: bool = False, rule: str = ""
    ) -> dict[str, float]:
        """Greedy episodes at the five density levels (``road_signs``: the RS reference;
        ``rule``: that controller instead of the policy)."""
        cfg = self.config
        if road_signs:
            cfg = replace(cfg, controller="cvtsc")  # RS: the unsignalized junction, action 0
        frozen = None if road_signs or rule else frozen_policies(self.policies)
        tasks = []
        for level, (low, high) in enumerate(DENSITY_LEVELS):
            demand = f"{low:g}-{high:g}"
            for i in range(cfg.eval_episodes):
                seed = EVAL_SEED + 1000 * level + i
                tasks.append(executor.submit(evaluate_episode, cfg, frozen, demand, seed, rule))
        return summarize_eval([t.result() for t in tasks])


def imitation_iterations(config: TrainConfig) -> int:
    """Iterations in which the policy learns the teacher's choices (cloning, then DAgger)."""
    return config.teacher_iterations + config.dagger_iterations


COUNT_FIELDS = ("total_steps", "episodes_per_iteration", "epochs", "minibatch", "eval_every",
                "eval_episodes", "workers")  # fmt: skip
"""The config's fields that count something and cannot be 0 (``eval_every = 0`` divided by
zero at the first iteration's end)."""


def _check_settings(config: TrainConfig) -> None:
    """The ``teacher`` and ``rule_reference`` load and act on what this run trains, and the
    fields that go with them are consistent (one line naming the mismatch otherwise)."""
    for count in COUNT_FIELDS:
        if getattr(config, count) < 1:
            raise CvtscError(f"{count} is a count, at least 1 (not {getattr(config, count)})")
    controls = controls_of(config)
    for field_name in ("teacher", "rule_reference"):
        name = getattr(config, field_name)
        if not name:
            continue
        loaded = load_controller(name)
        other = str(loaded.controls)
        if other != controls:
            raise CvtscError(
                f"{field_name} {name} acts on {other}; this run trains a controller of {controls}"
            )
        plays = field_name == "rule_reference" or bool(
            config.teacher_iterations or config.dagger_iterations
        )
        if plays and getattr(loaded, "kickstart_only", False):
            raise CvtscError(
                f"{name} only watches (teacher_coef); it cannot play or label every episode "
                f"({field_name}, teacher or DAgger iterations)"
            )
    if (config.teacher_iterations or config.dagger_iterations or config.teacher_coef) and not (
        config.teacher
    ):
        raise CvtscError(
            "teacher_iterations, dagger_iterations or teacher_coef is set but no teacher is named"
        )
    if config.policy_learning_rate and config.observation != TOKENS:
        raise CvtscError("policy_learning_rate is for token policies (observation = 'tokens')")
    if config.teacher_cost_temperature < 0:
        raise CvtscError("teacher_cost_temperature is in s and at least 0 (0: the choice alone)")
    if config.teacher_cost_temperature and not (config.teacher and config.observation == TOKENS):
        raise CvtscError("teacher_cost_temperature needs a teacher and token observations")
    if not 0.0 <= config.published_share <= 1.0:
        raise CvtscError("published_share is a share of episodes, from 0 to 1")
    if not 0.0 <= config.shipped_share <= 1.0:
        raise CvtscError("shipped_share is a share of a mixture's episodes, from 0 to 1")
    weights = config.shipped_weights
    if weights and (
        config.scenario != MIXTURE
        or len(weights) != len(MIXTURE_SHIPPED)
        or min(weights) < 0
        or sum(weights) <= 0
    ):
        raise CvtscError(
            f"shipped_weights are a mixture's {len(MIXTURE_SHIPPED)} weights of "
            f"{', '.join(MIXTURE_SHIPPED)}: none negative, not all 0"
        )
    seeds = config.generated_seeds
    if seeds and (
        config.scenario != MIXTURE
        or len(seeds) != 2
        or not 0 <= seeds[0] <= seeds[1] < TRAIN_JUNCTIONS
    ):
        raise CvtscError(
            f"generated_seeds are a mixture's (low, high) of its nets' seeds, "
            f"0 <= low <= high <= {TRAIN_JUNCTIONS - 1}"
        )
    if not 0.0 <= config.generated_features_share <= 1.0:
        raise CvtscError("generated_features_share is a share (0 to 1) of the generated episodes")
    if config.generated_features:
        if config.scenario != MIXTURE:
            raise CvtscError("generated_features is for a mixture's generated episodes")
        low, high = generated_seed_range(config)
        if not matching_members(low, high, config.generated_features):
            raise CvtscError(f"no generated net among seeds {low}-{high} has any of "
                             f"{', '.join(config.generated_features)}")  # fmt: skip
    if config.junction_version not in GENERATOR_VERSIONS:
        raise CvtscError(
            f"junction_version is the random-junction version a mixture's generated episodes "
            f"play: one of {', '.join(map(str, GENERATOR_VERSIONS))}"
        )
    if not 0.0 <= config.grid_share <= 1.0 or (config.grid_share and config.scenario != MIXTURE):
        raise CvtscError("grid_share is a share (0 to 1) of a mixture's generated episodes")
    member = parse_instance(config.scenario)
    seed = parse_grid(config.scenario) if member is None else member[1]
    if seed is not None and seed >= HELD_OUT_SEEDS:
        raise CvtscError(f"{config.scenario} is held out for zero-shot results (seeds from "
                         f"{HELD_OUT_SEEDS} on); train on a seed below it")  # fmt: skip


class _Logger:
    """progress.csv (one row per iteration, columns grow as needed) and TensorBoard events."""

    def __init__(self, out: Path) -> None:
        self.path = out / "progress.csv"
        self.rows: list[dict[str, Any]] = []
        if self.path.exists():
            with open(self.path, newline="") as fh:
                self.rows = list(csv.DictReader(fh))
        self.writer = None
        try:
            from tensorboardX import SummaryWriter

            self.writer = SummaryWriter(str(out / "tensorboard"))
        except ImportError:  # pragma: no cover - tensorboardX is a dependency
            self.writer = None

    def log(self, stats: dict[str, Any]) -> None:
        self.rows.append(stats)
        fields: list[str] = []
        for row in self.rows:
            fields += [k for k in row if k not in fields]
        tmp = self.path.with_name(self.path.name + ".part")
        with open(tmp, "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=fields)
            writer.writeheader()
            writer.writerows(self.rows)
        tmp.replace(self.path)
        if self.writer is not None:
            step = int(stats["sim_seconds"])
            for key, value in stats.items():
                if isinstance(value, int | float) and key not in ("sim_seconds", "iteration"):
                    self.writer.add_scalar(key, float(value), step)
            self.writer.flush()

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()
