"""One PPO update on a collected batch: the clipped objective, the value loss, the entropy
bonus, minibatch passes in a seeded order (the paper's Sec. III-C; adaptive discounting and
return scaling are already in the batch's advantages and returns)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch

from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.inference import Observation
from cvtsc_bench.learn.token_policy import trim


def _tensors(obs: Observation) -> torch.Tensor | dict[str, torch.Tensor]:
    if isinstance(obs, dict):
        return {k: torch.as_tensor(v) for k, v in obs.items()}
    return torch.as_tensor(obs, dtype=torch.float32)


def _take(obs: torch.Tensor | dict[str, torch.Tensor], idx: torch.Tensor) -> Any:
    """A minibatch; token observations lose the padding none of its rows uses."""
    if isinstance(obs, dict):
        return trim({k: v[idx] for k, v in obs.items()})
    return obs[idx]


def make_optimizer(policy: Any, cfg: TrainConfig) -> torch.optim.Optimizer:
    """Adam for the slot policies (as their shipped agents were trained); AdamW for the token
    policy, whose decay must not act like a gradient when the policy's own is small (see
    ``TokenActorCritic``)."""
    decoupled = len(policy.parameter_groups()) > 1
    kind = torch.optim.AdamW if decoupled else torch.optim.Adam
    return kind(policy.parameters(), lr=cfg.learning_rate, weight_decay=cfg.weight_decay,
                fused=True)  # fmt: skip


def ppo_update(
    policy: Any,
    optimizer: torch.optim.Optimizer,
    batch: dict[str, Any],
    cfg: TrainConfig,
    rng: np.random.Generator,
    critic_only: bool = False,
) -> dict[str, float]:
    """``cfg.epochs`` passes of minibatches over ``batch`` (obs, actions, logps, advantages,
    returns); ``critic_only`` trains the value alone (a warm start's first iterations).
    Returns the mean losses, entropy, approximate KL and each parameter group's gradient norm
    before clipping (``grad_norm/0``: all, or the policy's; ``grad_norm/1``: the value's).
    ``cfg.target_kl`` ends the passes early (see :class:`TrainConfig`)."""
    old_logp = torch.as_tensor(batch["logps"], dtype=torch.float32)
    adv = torch.as_tensor(batch["advantages"], dtype=torch.float32)
    adv = (adv - adv.mean()) / (adv.std() + 1e-8)

    def loss_of(idx: torch.Tensor, dist: Any, value: torch.Tensor, actions: torch.Tensor,
                returns: torch.Tensor) -> tuple[torch.Tensor, dict[str, float]]:  # fmt: skip
        logp = dist.log_prob(actions)
        ratio = torch.exp(logp - old_logp[idx])
        a = adv[idx]
        policy_loss = -torch.min(ratio * a, torch.clamp(ratio, 1 - cfg.clip, 1 + cfg.clip) * a)
        policy_loss = policy_loss.mean()
        value_loss = ((value - returns) ** 2).mean()
        entropy = dist.entropy().mean()
        loss = cfg.value_coef * value_loss
        if not critic_only:
            loss = loss + policy_loss - cfg.entropy_coef * entropy
        with torch.no_grad():  # KL(old || new) estimated as E[(r - 1) - log r] (never < 0)
            log_ratio = logp - old_logp[idx]
            kl = (torch.expm1(log_ratio) - log_ratio).mean()
        return loss, {"policy_loss": policy_loss.item(), "value_loss": value_loss.item(),
                      "entropy": entropy.item(), "approx_kl": kl.item()}  # fmt: skip

    def too_far(parts: dict[str, float]) -> bool:
        return cfg.target_kl > 0 and parts["approx_kl"] > 1.5 * cfg.target_kl

    return _minibatch_passes(policy, optimizer, batch, cfg, rng, loss_of, too_far)


def imitation_update(
    policy: Any,
    optimizer: torch.optim.Optimizer,
    batch: dict[str, Any],
    cfg: TrainConfig,
    rng: np.random.Generator,
) -> dict[str, float]:
    """Behaviour cloning on a teacher's episodes (``TrainConfig.teacher``): the policy learns
    the batch's actions (cross-entropy, logged as ``policy_loss``) and the value its returns,
    in the same minibatch passes and gradient clipping as PPO. ``imitation/accuracy``: the
    share of the teacher's choices the policy ranks first."""

    def loss_of(idx: torch.Tensor, dist: Any, value: torch.Tensor, actions: torch.Tensor,
                returns: torch.Tensor) -> tuple[torch.Tensor, dict[str, float]]:  # fmt: skip
        cross_entropy = -dist.log_prob(actions).mean()
        value_loss = ((value - returns) ** 2).mean()
        with torch.no_grad():
            accuracy = (dist.logits.argmax(dim=-1) == actions).float().mean()
        loss = cross_entropy + cfg.value_coef * value_loss
        return loss, {"policy_loss": cross_entropy.item(), "value_loss": value_loss.item(),
                      "entropy": dist.entropy().mean().item(),
                      "imitation/accuracy": accuracy.item()}  # fmt: skip

    return _minibatch_passes(policy, optimizer, batch, cfg, rng, loss_of)


LossOf = Callable[..., tuple[torch.Tensor, dict[str, float]]]
"""(minibatch indices, action distribution, values, actions, returns) -> (loss, its stats)."""


def _minibatch_passes(
    policy: Any,
    optimizer: torch.optim.Optimizer,
    batch: dict[str, Any],
    cfg: TrainConfig,
    rng: np.random.Generator,
    loss_of: LossOf,
    stop: Callable[[dict[str, float]], bool] | None = None,
) -> dict[str, float]:
    """``cfg.epochs`` seeded passes of minibatches, each parameter group clipped on its own;
    ``stop`` ends them before a minibatch's step when its stats say so. Returns the mean of
    each stat ``loss_of`` reports, of each group's gradient norm and the steps taken."""
    obs = _tensors(batch["obs"])
    actions = torch.as_tensor(batch["actions"], dtype=torch.int64)
    returns = torch.as_tensor(batch["returns"], dtype=torch.float32)
    n = len(actions)
    groups = policy.parameter_groups()
    totals: dict[str, float] = {f"grad_norm/{k}": 0.0 for k in range(len(groups))}
    updates, stopped = 0, False
    for _ in range(cfg.epochs):
        order = rng.permutation(n)
        for start in range(0, n, cfg.minibatch):
            idx = torch.as_tensor(order[start : start + cfg.minibatch])
            dist, value = policy.evaluate(_take(obs, idx))
            loss, parts = loss_of(idx, dist, value, actions[idx], returns[idx])
            if stop is not None and stop(parts):
                stopped = True
                break
            optimizer.zero_grad()
            loss.backward()
            for k, group in enumerate(groups):  # the norm before clipping, logged
                norm = torch.nn.utils.clip_grad_norm_(group, cfg.max_grad_norm)
                totals[f"grad_norm/{k}"] += float(norm)
            optimizer.step()
            for key, value_ in parts.items():
                totals[key] = totals.get(key, 0.0) + value_
            updates += 1
        if stopped:
            break
    ordered = sorted(totals, key=lambda k: k.startswith("grad_norm/"))  # as logged before
    stats = {k: totals[k] / max(updates, 1) for k in ordered}
    stats["batch_size"] = float(n)
    stats["steps"] = float(updates)
    return stats
