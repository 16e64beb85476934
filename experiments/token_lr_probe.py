"""How far one PPO update moves the layout-free policy, per learning rate (issue 14); and
whether the policy is still uniform and its pointer saturated.

From a training run's checkpoint, two training episodes are collected with its policy; then one
update of the run's settings is applied at each learning rate to a copy of the policy, and the
mean KL divergence between the policy before and after it (over the same batch) is printed,
with each parameter group's gradient norm before clipping. PPO's usual step is a KL of about
0.01 per update. It also prints the actor's gradient norm from the PPO objective alone
against the entropy bonus alone.

    python experiments/token_lr_probe.py training/universal-s2 [--rates 3e-4,1e-3,3e-3]
"""

from __future__ import annotations

import argparse
import copy
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from cvtsc_bench.learn.inference import concatenate
from cvtsc_bench.learn.ppo import _tensors, make_optimizer, ppo_update
from cvtsc_bench.learn.rollout import TOKENS, collect_episode
from cvtsc_bench.learn.token_policy import trim
from cvtsc_bench.learn.trainer import Trainer, frozen_policies

SEED = 4242


def print_bonus_against_objective(policy, batch: dict, obs: dict, entropy_coef: float) -> None:
    """The actor's gradient norm from PPO's objective alone (ratio 1, the batch's normalised
    advantages) against that of the entropy bonus alone, over the whole batch. Advantages
    that are mostly noise cancel across decisions; the bonus pushes every decision the same
    way, so it can outweigh the objective and drive the policy towards uniform."""
    actor = policy.parameter_groups()[0]
    adv = torch.as_tensor(batch["advantages"], dtype=torch.float32)
    adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    actions = torch.as_tensor(batch["actions"], dtype=torch.int64)
    norms = []
    for part in ("objective", "bonus"):
        policy.zero_grad()
        dist, _ = policy.evaluate(obs)
        loss = -(dist.log_prob(actions) * adv).mean() if part == "objective" else (
            -entropy_coef * dist.entropy().mean())  # fmt: skip
        loss.backward()
        norms.append(torch.sqrt(sum((p.grad**2).sum() for p in actor if p.grad is not None)))
    policy.zero_grad()
    print(f"actor gradient norm: PPO objective {norms[0]:.4f}, entropy bonus "
          f"(coefficient {entropy_coef:g}) {norms[1]:.4f}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("--rates", default="3e-4,1e-3,3e-3")
    args = parser.parse_args()
    torch.set_num_threads(1)
    trainer = Trainer.resume(args.run)
    policy = trainer.policies[TOKENS]
    episodes = [collect_episode(trainer.config, frozen_policies(trainer.policies), SEED + k)
                for k in range(2)]  # fmt: skip
    parts = [e["batches"][TOKENS] for e in episodes]
    batch = {k: concatenate([p[k] for p in parts]) for k in parts[0]}
    obs = trim(_tensors(batch["obs"]))
    print(f"{args.run} at iteration {trainer.iteration}: {len(batch['actions'])} decisions")
    with torch.no_grad():
        dist, _ = policy.evaluate(obs)
        actions, summary = policy.actor(obs)
        context = summary[:, : policy.width].unsqueeze(1).expand_as(actions)
        pre = policy.pointer[:-2](torch.cat([actions, context], -1))  # before the tanh
        uniform = torch.log(obs["action_mask"].sum(-1)).mean()
    print(
        f"entropy {dist.entropy().mean():.3f} (uniform: {uniform:.3f}); pointer tanh "
        f"saturated (|x| > 3) for {100 * (pre.abs() > 3).float().mean():.1f} % of units"
    )
    print_bonus_against_objective(policy, batch, obs, trainer.config.entropy_coef)
    print("| learning rate | KL after one update | policy grad norm | value grad norm |")
    print("|---|---|---|---|")
    for rate in (float(r) for r in args.rates.split(",")):
        net = copy.deepcopy(policy)
        cfg = replace(trainer.config, learning_rate=rate)
        stats = ppo_update(net, make_optimizer(net, cfg), batch, cfg, np.random.default_rng(0))
        with torch.no_grad():
            before, _ = policy.evaluate(obs)
            after, _ = net.evaluate(obs)
            kl = torch.distributions.kl_divergence(before, after).mean().item()
        print(f"| {rate:g} | {kl:.2e} | {stats['grad_norm/0']:.3f} | {stats['grad_norm/1']:.1f} |")


if __name__ == "__main__":
    main()
