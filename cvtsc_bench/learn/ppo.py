"""One PPO update on a collected batch: the clipped objective, the value loss, the entropy
bonus, minibatch passes in a seeded order (the paper's Sec. III-C; adaptive discounting and
return scaling are already in the batch's advantages and returns)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch

from cvtsc_bench.learn.adam import FusedAdam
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


def make_optimizer(policy: Any, cfg: TrainConfig) -> FusedAdam:
    """Adam for the slot policies (as their shipped agents were trained); AdamW for the token
    policy, whose decay must not act like a gradient when the policy's own is small (see
    ``TokenActorCritic``), with the policy's and the value's parameters as two groups, so that
    each can have its own learning rate (``TrainConfig.policy_learning_rate``). Both are
    torch's fused kernels without ``torch.optim``'s import of its compiler (:mod:`.adam`)."""
    groups = policy.parameter_groups()
    if len(groups) == 1:
        return FusedAdam(groups[0], lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    return FusedAdam([{"params": g} for g in groups], lr=cfg.learning_rate,
                     weight_decay=cfg.weight_decay, decoupled=True)  # fmt: skip


def grouped_optimizer_state(policy: Any, state: dict[str, Any]) -> dict[str, Any]:
    """A token policy's optimizer state saved with one parameter group (checkpoints before
    the groups were split) in the grouped layout of :func:`make_optimizer`; else unchanged."""
    groups = policy.parameter_groups()
    if len(groups) == 1 or len(state["param_groups"]) == len(groups):
        return state
    (saved,) = state["param_groups"]
    old_index = {id(p): i for i, p in zip(saved["params"], policy.parameters(), strict=True)}
    new_groups, moments, k = [], {}, 0
    for group in groups:
        indices = []
        for param in group:
            if old_index[id(param)] in state["state"]:
                moments[k] = state["state"][old_index[id(param)]]
            indices.append(k)
            k += 1
        new_groups.append({**saved, "params": indices})
    return {"state": moments, "param_groups": new_groups}


def ppo_update(
    policy: Any,
    optimizer: FusedAdam,
    batch: dict[str, Any],
    cfg: TrainConfig,
    rng: np.random.Generator,
    critic_only: bool = False,
) -> dict[str, float]:
    """``cfg.epochs`` passes of minibatches over ``batch`` (obs, actions, logps, advantages,
    returns); ``critic_only`` trains the value alone (a warm start's first iterations).
    Returns the mean losses, entropy, approximate KL and each parameter group's gradient norm
    before clipping (``grad_norm/0``: all, or the policy's; ``grad_norm/1``: the value's).
    ``cfg.target_kl`` ends the passes early (see :class:`TrainConfig`). With a
    ``cfg.teacher_coef`` the cross-entropy towards the batch's ``taught`` labels joins the
    policy's loss (``teacher/cross_entropy``; ``teacher/agreement``: the share of them the
    policy ranks first)."""
    old_logp = torch.as_tensor(batch["logps"], dtype=torch.float32)
    adv = torch.as_tensor(batch["advantages"], dtype=torch.float32)
    adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    taught = torch.as_tensor(batch.get("taught", np.full(len(adv), -1)), dtype=torch.int64)
    kickstart = cfg.teacher_coef > 0 and bool((taught >= 0).any())

    def loss_of(idx: torch.Tensor, dist: Any, value: torch.Tensor, actions: torch.Tensor,
                returns: torch.Tensor) -> Terms:  # fmt: skip
        logp = dist.log_prob(actions)
        ratio = torch.exp(logp - old_logp[idx])
        a = adv[idx]
        policy_loss = -torch.min(ratio * a, torch.clamp(ratio, 1 - cfg.clip, 1 + cfg.clip) * a)
        policy_loss = policy_loss.mean()
        value_loss = _value_loss(value, returns)
        entropy = dist.entropy().mean()
        with torch.no_grad():  # KL(old || new) estimated as E[(r - 1) - log r] (never < 0)
            log_ratio = logp - old_logp[idx]
            kl = (torch.expm1(log_ratio) - log_ratio).mean()
        policy_term = policy_loss - cfg.entropy_coef * entropy
        stats = {"policy_loss": policy_loss.item(), "value_loss": value_loss.item(),
                 "entropy": entropy.item(), "approx_kl": kl.item()}  # fmt: skip
        if kickstart:
            labels = taught[idx]
            watched = labels >= 0
            if bool(watched.any()):
                cross_entropy, agree = _imitation(dist, labels.clamp(min=0), watched)
                policy_term = policy_term + cfg.teacher_coef * cross_entropy
                stats.update({"teacher/cross_entropy": cross_entropy.item(),
                              "teacher/agreement": agree})  # fmt: skip
        return policy_term, cfg.value_coef * value_loss, stats

    def too_far(parts: dict[str, float]) -> bool:
        return cfg.target_kl > 0 and parts["approx_kl"] > 1.5 * cfg.target_kl

    return _minibatch_passes(policy, optimizer, batch, cfg, rng, loss_of, too_far, critic_only)


def imitation_update(
    policy: Any,
    optimizer: FusedAdam,
    batch: dict[str, Any],
    cfg: TrainConfig,
    rng: np.random.Generator,
) -> dict[str, float]:
    """Behaviour cloning on a teacher's episodes (``TrainConfig.teacher``): the policy learns
    the batch's actions (cross-entropy, logged as ``policy_loss``) and the value its returns,
    in the same minibatch passes and gradient clipping as PPO. ``imitation/accuracy``: the
    share of the teacher's choices the policy ranks first. Rows with a soft label (the
    batch's ``targets``, from a teacher's priced candidates; zero rows: none) learn that
    distribution instead (``imitation/priced_share``: the share of such rows)."""
    targets = batch.get("targets")
    soft = torch.as_tensor(targets) if targets is not None else None

    def loss_of(idx: torch.Tensor, dist: Any, value: torch.Tensor, actions: torch.Tensor,
                returns: torch.Tensor) -> Terms:  # fmt: skip
        cross_entropy, accuracy = _imitation(dist, actions, slice(None))
        extra: dict[str, float] = {}
        if soft is not None:
            cross_entropy, share = _soft_imitation(dist, actions, soft[idx])
            extra["imitation/priced_share"] = share
        value_loss = _value_loss(value, returns)
        return (cross_entropy, cfg.value_coef * value_loss,
                {"policy_loss": cross_entropy.item(), "value_loss": value_loss.item(),
                 "entropy": dist.entropy().mean().item(),
                 "imitation/accuracy": accuracy, **extra})  # fmt: skip

    return _minibatch_passes(policy, optimizer, batch, cfg, rng, loss_of)


def _value_loss(value: torch.Tensor, returns: torch.Tensor) -> torch.Tensor:
    return ((value - returns) ** 2).mean()


def _imitation(dist: Any, labels: torch.Tensor, rows: Any) -> tuple[torch.Tensor, float]:
    """(cross-entropy towards ``labels``, the share of them ranked first) over ``rows``."""
    cross_entropy = -dist.log_prob(labels)[rows].mean()
    with torch.no_grad():
        agreement = (dist.logits.argmax(dim=-1) == labels)[rows].float().mean()
    return cross_entropy, agreement.item()


def _soft_imitation(
    dist: Any, labels: torch.Tensor, targets: torch.Tensor
) -> tuple[torch.Tensor, float]:
    """(the mean cross-entropy, each row towards its soft target where it has one and its
    label elsewhere; the share of rows with a soft target)."""
    log_probs = dist.logits  # a Categorical's logits are its normalised log-probabilities
    targets = targets[:, : log_probs.shape[-1]]  # the minibatch's actions, padding trimmed
    has_target = targets.sum(-1) > 0
    soft = -torch.where(targets > 0, targets * log_probs, torch.zeros_like(log_probs)).sum(-1)
    rows = torch.where(has_target, soft, -dist.log_prob(labels))
    return rows.mean(), has_target.float().mean().item()


Terms = tuple[torch.Tensor, torch.Tensor, dict[str, float]]
"""A minibatch's (policy term, value term, stats) of the loss."""
LossOf = Callable[..., Terms]
"""(minibatch indices, action distribution, values, actions, returns) -> its terms."""


def _minibatch_passes(
    policy: Any,
    optimizer: FusedAdam,
    batch: dict[str, Any],
    cfg: TrainConfig,
    rng: np.random.Generator,
    loss_of: LossOf,
    stop: Callable[[dict[str, float]], bool] | None = None,
    critic_only: bool = False,
) -> dict[str, float]:
    """``cfg.epochs`` seeded passes of minibatches, each parameter group clipped on its own.
    Once ``stop`` says so of a minibatch's stats (before its step), the policy takes no more
    steps and the value trains on alone (the value's loss never reaches the policy: with no
    gradient the optimizer leaves its parameters as they are); ``critic_only``: so from the
    start. Returns the mean of each stat (the policy's over the minibatches before the stop,
    ``value_loss`` over all), each group's mean gradient norm over the steps that moved it,
    and ``steps``: the policy's steps."""
    obs = _tensors(batch["obs"])
    groups = policy.parameter_groups()
    narrowed_to = getattr(policy, "narrowed_to", None)
    if callable(narrowed_to):  # a slot policy: its first layers read the used inputs only
        policy, obs = narrowed_to(obs)
    actions = torch.as_tensor(batch["actions"], dtype=torch.int64)
    returns = torch.as_tensor(batch["returns"], dtype=torch.float32)
    n = len(actions)
    totals: dict[str, float] = {}
    counts: dict[str, int] = {}

    def add(key: str, value: float) -> None:
        totals[key] = totals.get(key, 0.0) + value
        counts[key] = counts.get(key, 0) + 1

    stopped = False
    for _ in range(cfg.epochs):
        order = rng.permutation(n)
        for start in range(0, n, cfg.minibatch):
            idx = torch.as_tensor(order[start : start + cfg.minibatch])
            if stopped:  # the policy takes no more steps: the critic alone runs
                value_loss = _value_loss(policy.value_of(_take(obs, idx)), returns[idx])
                policy_term, value_term = None, cfg.value_coef * value_loss
                parts = {"value_loss": value_loss.item()}
            else:
                dist, value = policy.evaluate(_take(obs, idx))
                policy_term, value_term, parts = loss_of(
                    idx, dist, value, actions[idx], returns[idx]
                )
                stopped = stop is not None and stop(parts)
            frozen = stopped or critic_only
            optimizer.zero_grad()
            (value_term if frozen else policy_term + value_term).backward()
            for k, group in enumerate(groups):  # the norm before clipping, logged
                norm = float(torch.nn.utils.clip_grad_norm_(group, cfg.max_grad_norm))
                if norm > 0.0:
                    add(f"grad_norm/{k}", norm)
            optimizer.step()
            for key, value_ in parts.items():
                if key == "value_loss" or not stopped:
                    add(key, value_)
            if not frozen:
                add("steps", 1.0)
    ordered = sorted(totals, key=lambda k: k.startswith("grad_norm/"))  # as logged before
    stats = {k: totals[k] / counts[k] for k in ordered if k != "steps"}
    stats["batch_size"] = float(n)
    stats["steps"] = totals.get("steps", 0.0)
    return stats
