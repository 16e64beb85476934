"""FusedAdam against torch.optim's fused Adam and AdamW: the same steps to the last bit, the
same state_dict layout both ways, and no import of torch's compiler."""

from __future__ import annotations

import subprocess
import sys

import pytest
import torch

from cvtsc_bench.learn.adam import FusedAdam


def _parameters(seed: int) -> list[torch.nn.Parameter]:
    generator = torch.Generator().manual_seed(seed)
    shapes = [(5, 3), (3,), (4, 4), (2,)]
    return [torch.nn.Parameter(torch.randn(s, generator=generator)) for s in shapes]


def _grads(params: list[torch.nn.Parameter], step: int) -> None:
    """Seeded gradients; the last parameter gets none on odd steps (a frozen head)."""
    generator = torch.Generator().manual_seed(1000 + step)
    for k, p in enumerate(params):
        none = k == len(params) - 1 and step % 2 == 1
        p.grad = None if none else torch.randn(p.shape, generator=generator)


def _pair(decoupled: bool) -> tuple[list, list, FusedAdam, torch.optim.Optimizer]:
    ours, theirs = _parameters(0), _parameters(0)
    kind = torch.optim.AdamW if decoupled else torch.optim.Adam
    mine = FusedAdam([{"params": ours[:2]}, {"params": ours[2:]}], lr=3e-3,
                     weight_decay=0.01, decoupled=decoupled)  # fmt: skip
    torch_optimizer = kind([{"params": theirs[:2]}, {"params": theirs[2:]}], lr=3e-3,
                           weight_decay=0.01, fused=True)  # fmt: skip
    return ours, theirs, mine, torch_optimizer


def _step_both(ours, theirs, mine, torch_optimizer, steps: range) -> None:
    for step in steps:
        for params, optimizer in ((ours, mine), (theirs, torch_optimizer)):
            optimizer.param_groups[0]["lr"] = 3e-3 if step < 3 else 1e-3
            _grads(params, step)
            optimizer.step()


@pytest.mark.parametrize("decoupled", [False, True])
def test_steps_are_torchs_fused_steps_to_the_bit(decoupled: bool) -> None:
    ours, theirs, mine, torch_optimizer = _pair(decoupled)
    _step_both(ours, theirs, mine, torch_optimizer, range(6))
    for a, b in zip(ours, theirs, strict=True):
        assert torch.equal(a, b)
        for key in ("step", "exp_avg", "exp_avg_sq"):
            assert torch.equal(mine.state[a][key], torch_optimizer.state[b][key])
    assert not torch.equal(ours[0], _parameters(0)[0])  # the steps moved something


@pytest.mark.parametrize("decoupled", [False, True])
def test_state_dicts_load_both_ways_and_the_steps_go_on_the_same(decoupled: bool) -> None:
    ours, theirs, mine, torch_optimizer = _pair(decoupled)
    _step_both(ours, theirs, mine, torch_optimizer, range(3))
    saved_mine, saved_torch = mine.state_dict(), torch_optimizer.state_dict()
    assert saved_mine["param_groups"] == saved_torch["param_groups"]
    assert saved_mine["state"].keys() == saved_torch["state"].keys()
    # swap: each optimizer continues from the other's state, on copies of its parameters
    mine.load_state_dict(saved_torch)
    torch_optimizer.load_state_dict(saved_mine)
    _step_both(ours, theirs, mine, torch_optimizer, range(3, 6))
    for a, b in zip(ours, theirs, strict=True):
        assert torch.equal(a, b)


def test_a_state_of_other_groups_is_refused() -> None:
    mine = FusedAdam(_parameters(0))
    other = FusedAdam([{"params": _parameters(0)[:1]}, {"params": _parameters(0)[1:]}])
    with pytest.raises(ValueError, match="number of groups"):
        mine.load_state_dict(other.state_dict())


def test_training_updates_without_importing_torchs_compiler() -> None:
    """A PPO update of a token policy, with its optimizer made as the trainer makes it."""
    script = """
import sys, numpy as np, torch
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.ppo import make_optimizer
from cvtsc_bench.learn.token_policy import TokenActorCritic
policy = TokenActorCritic(width=16)
optimizer = make_optimizer(policy, TrainConfig())
for p in policy.parameters():
    p.grad = torch.ones_like(p)
torch.nn.utils.clip_grad_norm_(list(policy.parameters()), 0.5)
optimizer.step(); optimizer.zero_grad(); optimizer.load_state_dict(optimizer.state_dict())
print("torch._dynamo" in sys.modules)
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"
