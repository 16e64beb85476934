"""Adam and AdamW by torch's fused CPU kernels, without ``torch.optim``'s base class.

``torch.optim.Optimizer`` imports torch's compiler (``torch._dynamo``) the first time one
of its methods runs (``add_param_group`` already, when an optimizer is made): 1-2 s of
import on this project's 2-core machine, paid by every ``cvtsc-bench train`` process and
serial beside its rollout workers (``docs/speed.md``). :class:`FusedAdam` calls the very
kernels that ``torch.optim.Adam(fused=True)`` and ``AdamW(fused=True)`` call, in the same
order on the same state, so training gives the same weights to the last bit
(``tests/test_adam.py`` steps both side by side), and reads and writes torch's
``state_dict`` layout, so checkpoints made with either load into the other. The kernels are
private to torch: ``pyproject.toml`` pins torch, and the test fails when a version changes
them.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from typing import Any

import torch

HYPERPARAMETERS = ("lr", "betas", "eps", "weight_decay", "amsgrad", "maximize", "foreach",
                   "capturable", "differentiable", "fused", "decoupled_weight_decay")  # fmt: skip
"""The keys of a parameter group in torch's ``state_dict`` of a fused Adam, in its order."""


class FusedAdam:
    """Adam (``decoupled=False``) or AdamW over parameter groups, on CPU float tensors.

    The parts of ``torch.optim.Optimizer`` the trainer uses: ``param_groups`` (each group's
    ``lr`` may be changed between steps), ``state`` (per parameter: ``step``, ``exp_avg``,
    ``exp_avg_sq``), ``zero_grad``, ``step``, ``state_dict`` and ``load_state_dict``.
    Parameters without a gradient are left as they are, their moments untouched.
    """

    def __init__(
        self,
        params: Iterable[torch.Tensor] | Iterable[dict[str, Any]],
        lr: float = 1e-3,
        weight_decay: float = 0.0,
        decoupled: bool = False,
        betas: tuple[float, float] = (0.9, 0.999),
        eps: float = 1e-8,
    ) -> None:
        defaults = {"lr": lr, "betas": betas, "eps": eps, "weight_decay": weight_decay,
                    "amsgrad": False, "maximize": False, "foreach": None, "capturable": False,
                    "differentiable": False, "fused": True,
                    "decoupled_weight_decay": decoupled}  # fmt: skip
        given = list(params)
        if given and not isinstance(given[0], dict):
            given = [{"params": given}]
        self.param_groups: list[dict[str, Any]] = [
            {**defaults, **group, "params": list(group["params"])} for group in given
        ]
        self.state: defaultdict[torch.Tensor, dict[str, torch.Tensor]] = defaultdict(dict)

    def _parameters(self) -> list[torch.Tensor]:
        return [p for group in self.param_groups for p in group["params"]]

    def zero_grad(self) -> None:
        """Drop every gradient (torch's default, ``set_to_none=True``)."""
        for param in self._parameters():
            param.grad = None

    @torch.no_grad()
    def step(self) -> None:
        """One Adam step of each group's parameters that have a gradient."""
        for group in self.param_groups:
            with_grad = [p for p in group["params"] if p.grad is not None]
            if not with_grad:
                continue
            states = [self._state_of(p) for p in with_grad]
            steps = [s["step"] for s in states]
            torch._foreach_add_(steps, 1)
            kernel = torch._fused_adamw_ if group["decoupled_weight_decay"] else torch._fused_adam_
            beta1, beta2 = group["betas"]
            kernel(with_grad, [p.grad for p in with_grad], [s["exp_avg"] for s in states],
                   [s["exp_avg_sq"] for s in states], [], steps, amsgrad=False,
                   lr=group["lr"], beta1=beta1, beta2=beta2,
                   weight_decay=group["weight_decay"], eps=group["eps"], maximize=False,
                   grad_scale=None, found_inf=None)  # fmt: skip

    def _state_of(self, param: torch.Tensor) -> dict[str, torch.Tensor]:
        state = self.state[param]
        if not state:
            if param.device.type != "cpu" or not param.is_floating_point():
                raise ValueError("FusedAdam steps CPU floating-point parameters only")
            state["step"] = torch.zeros((), dtype=torch.float32)
            state["exp_avg"] = torch.zeros_like(param, memory_format=torch.preserve_format)
            state["exp_avg_sq"] = torch.zeros_like(param, memory_format=torch.preserve_format)
        return state

    def state_dict(self) -> dict[str, Any]:
        """torch's layout: the moments keyed by each parameter's index across the groups."""
        index = {id(p): i for i, p in enumerate(self._parameters())}
        groups, k = [], 0
        for group in self.param_groups:
            count = len(group["params"])
            groups.append({**{key: group[key] for key in HYPERPARAMETERS},
                           "params": list(range(k, k + count))})  # fmt: skip
            k += count
        state = {index[id(p)]: dict(s) for p, s in self.state.items() if s}
        return {"state": state, "param_groups": groups}

    def load_state_dict(self, saved: dict[str, Any]) -> None:
        """Load a state of this optimizer or of torch's Adam/AdamW over the same groups."""
        if len(saved["param_groups"]) != len(self.param_groups):
            raise ValueError("the saved optimizer state has a different number of groups")
        by_index: dict[int, torch.Tensor] = {}
        for group, old in zip(self.param_groups, saved["param_groups"], strict=True):
            if len(group["params"]) != len(old["params"]):
                raise ValueError("a saved parameter group has a different number of parameters")
            group.update({key: old[key] for key in HYPERPARAMETERS if key in old}, fused=True)
            by_index.update(zip(old["params"], group["params"], strict=True))
        self.state = defaultdict(dict)
        for i, values in saved["state"].items():
            param = by_index[int(i)]
            self.state[param] = {
                key: value.to(torch.float32 if key == "step" else param.dtype).clone()
                for key, value in values.items()
            }
