"""A slot policy's update reads only the input columns its batch uses
(``ActorCritic.narrowed_to``): the same losses, gradients and steps as on the full inputs."""

from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np
import pytest
import torch

from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.policy import ActorCritic
from cvtsc_bench.learn.ppo import make_optimizer, ppo_update


def _sparse_batch(n: int = 600, dim: int = 40, n_actions: int = 3) -> dict[str, np.ndarray]:
    """Slot-like observations: a third of the columns never hold anything."""
    rng = np.random.default_rng(3)
    obs = rng.random((n, dim)).astype(np.float32) * (rng.random((n, dim)) < 0.4)
    obs[:, rng.permutation(dim)[: dim // 3]] = 0.0
    return {
        "obs": obs,
        "actions": rng.integers(0, n_actions, n),
        "logps": np.full(n, -np.log(n_actions), np.float32),
        "advantages": rng.normal(size=n).astype(np.float32),
        "returns": rng.normal(size=n).astype(np.float32),
    }


def test_the_narrowed_network_gives_the_same_outputs_and_gradients() -> None:
    torch.manual_seed(0)
    net = ActorCritic(40, 3, (32, 32))
    obs = torch.as_tensor(_sparse_batch()["obs"])
    narrowed, narrow_obs = net.narrowed_to(obs)
    assert narrow_obs.shape[1] < obs.shape[1]
    outputs = []
    for run in ((net, obs), (narrowed, narrow_obs)):
        net.zero_grad()
        dist, value = run[0].evaluate(run[1])
        (dist.logits.square().sum() + value.square().sum()).backward()
        outputs.append((dist.logits.detach(), value.detach(),
                        [p.grad.clone() for p in net.parameters()]))  # fmt: skip
    (full_logits, full_value, full_grads), (logits, value, grads) = outputs
    torch.testing.assert_close(logits, full_logits)
    torch.testing.assert_close(value, full_value)
    for full, narrow in zip(full_grads, grads, strict=True):
        torch.testing.assert_close(narrow, full)
    unused = (obs == 0).all(dim=0)
    assert bool((grads[0][:, unused] == 0).all())  # an unused column's weights: no gradient


@pytest.mark.parametrize("target_kl", [0.0, 1e-4])  # all passes; stopped early (critic only)
def test_an_update_on_narrowed_inputs_matches_one_on_the_full_inputs(target_kl: float) -> None:
    cfg = replace(TrainConfig(), minibatch=128, epochs=2, target_kl=target_kl)
    batch = _sparse_batch()
    torch.manual_seed(0)
    start = ActorCritic(40, 3, (32, 32))
    results = []
    for narrow in (False, True):
        net = copy.deepcopy(start)
        if not narrow:  # the plain update: the network takes the full inputs
            net.narrowed_to = None  # type: ignore[assignment,method-assign]
        stats = ppo_update(net, make_optimizer(net, cfg), batch, cfg, np.random.default_rng(0))
        results.append((stats, list(net.parameters())))
    (full_stats, full_params), (stats, params) = results
    assert stats["steps"] == full_stats["steps"]
    assert stats.keys() == full_stats.keys()
    for key, value in stats.items():
        assert value == pytest.approx(full_stats[key], rel=1e-4, abs=1e-6), key
    for full, narrow in zip(full_params, params, strict=True):
        torch.testing.assert_close(narrow, full, rtol=1e-4, atol=1e-6)
