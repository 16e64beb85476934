"""The PPO update of a slot policy on narrowed inputs against the full ones, in one run.

Collects one iteration of the default training (``TrainConfig()``: t3, 50 % CAVs, 8 episodes
of 1200 s, seeds 0-7, the untrained policy playing), then times the same update on that
batch, interleaved: once with the networks' first layers reading only the input columns
the batch uses (``ActorCritic.narrowed_to``, what training does) and once on all of them.
Prints the share of columns used, the median seconds of each and their ratio.

    python benchmarks/update_narrowing.py [--repeats 5] [--threads 2]
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time
from dataclasses import replace

import numpy as np
import torch

from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.ppo import make_optimizer, ppo_update
from cvtsc_bench.learn.rollout import collect_episode
from cvtsc_bench.learn.trainer import build_policies, frozen_policies


def iteration_batch(cfg: TrainConfig, policies: dict) -> dict[str, np.ndarray]:
    """The first iteration's batch, as the trainer joins it."""
    frozen = frozen_policies(policies)
    parts = []
    for seed in range(cfg.episodes_per_iteration):
        (part,) = collect_episode(cfg, frozen, seed, False, False)["batches"].values()
        parts.append(part)
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def timed_update(policy: torch.nn.Module, batch: dict, cfg: TrainConfig, narrow: bool) -> float:
    """Seconds for one whole update (every minibatch pass) of a copy of ``policy``."""
    net = copy.deepcopy(policy)
    if not narrow:
        net.narrowed_to = None  # the plain update: the networks take every input column
    optimizer = make_optimizer(net, cfg)
    start = time.perf_counter()
    ppo_update(net, optimizer, batch, cfg, np.random.default_rng(0))
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=torch.get_num_threads())
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.set_flush_denormal(True)  # as the trainer runs
    torch.manual_seed(0)
    # every pass runs (no early stop), so both sides do the same number of steps
    cfg = replace(TrainConfig(), target_kl=0.0)
    policies = build_policies(cfg)
    (policy,) = policies.values()
    batch = iteration_batch(cfg, policies)
    used = float((batch["obs"] != 0).any(axis=0).mean())
    times: dict[bool, list[float]] = {True: [], False: []}
    timed_update(policy, batch, cfg, True)  # warm-up: torch's first kernels
    for _ in range(args.repeats):
        for narrow in (False, True):
            times[narrow].append(timed_update(policy, batch, cfg, narrow))
    full, narrowed = statistics.median(times[False]), statistics.median(times[True])
    rows, columns = batch["obs"].shape
    print(f"t3, default TrainConfig, one iteration's batch: {rows} decisions x {columns} "
          f"inputs, {used:.0%} of the columns used; {args.threads} thread(s), "
          f"{args.repeats} interleaved repeats")  # fmt: skip
    print(f"update on all inputs:      median {full:.3f} s")
    print(f"update on narrowed inputs: median {narrowed:.3f} s  ({narrowed / full:.2f}x)")


if __name__ == "__main__":
    main()
