"""The policy and value networks (two MLPs, ReLU), and the small agent files we ship."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import torch
from torch import nn
from torch.nn import functional

from cvtsc_bench import shipped
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.learn.inference import FrozenPolicy, Layers

FORMAT = "cvtsc-bench-agent-v1"
TOKEN_FORMAT = "cvtsc-bench-token-agent-v1"
"""A layout-free agent: the whole token network (its value head is part of it)."""


def mlp(inputs: int, hidden: tuple[int, ...], outputs: int) -> nn.Sequential:
    layers: list[nn.Module] = []
    size = inputs
    for width in hidden:
        layers += [nn.Linear(size, width), nn.ReLU()]
        size = width
    layers.append(nn.Linear(size, outputs))
    return nn.Sequential(*layers)


class ActorCritic(nn.Module):
    """Separate policy (logits over actions) and value networks, as in the paper."""

    def __init__(self, obs_dim: int, n_actions: int, hidden: tuple[int, ...]) -> None:
        super().__init__()
        self.obs_dim, self.n_actions, self.hidden = obs_dim, n_actions, tuple(hidden)
        self.policy = mlp(obs_dim, self.hidden, n_actions)
        self.value = mlp(obs_dim, self.hidden, 1)
        # small last layers: start close to uniform and to zero value
        for head, gain in ((self.policy[-1], 0.01), (self.value[-1], 1.0)):
            nn.init.orthogonal_(head.weight, gain=gain)
            nn.init.zeros_(head.bias)

    def distribution(self, obs: torch.Tensor) -> torch.distributions.Categorical:
        return torch.distributions.Categorical(logits=self.policy(obs))

    def evaluate(self, obs: torch.Tensor) -> tuple[torch.distributions.Categorical, torch.Tensor]:
        """(action distribution, values (B,)): the two networks on one batch."""
        return self.distribution(obs), self.value(obs).squeeze(-1)

    def value_of(self, obs: torch.Tensor) -> torch.Tensor:
        """Values (B,) alone."""
        return self.value(obs).squeeze(-1)

    def parameter_groups(self) -> list[list[nn.Parameter]]:
        """One group: the update clips the global norm, as the shipped agents were trained."""
        return [list(self.parameters())]

    def narrowed_to(self, obs: torch.Tensor) -> tuple[NarrowedActorCritic, torch.Tensor]:
        """(this network reading only the input columns that are non-zero somewhere in
        ``obs``, those columns of ``obs``) for an update on that batch.

        A slot vector's empty slots and impossible movements are zeros: in a t3 training
        batch about half of the 803 columns never hold anything else. A zero column adds
        nothing to the first layers' products and its weights get a zero gradient, so the
        narrower first layers give the same losses and gradients, at about half their cost
        (to float rounding: the products are summed in another order).
        """
        columns = torch.nonzero((obs != 0).any(dim=0)).squeeze(1)
        return NarrowedActorCritic(self, columns), obs[:, columns].contiguous()

    def frozen(self) -> FrozenPolicy:
        """A numpy copy for acting (rollouts, evaluation, the shipped controller)."""
        return FrozenPolicy.from_layers(_layers(self.policy), _layers(self.value))


class _NarrowLinear(torch.autograd.Function):
    """A linear layer on the ``columns`` of its inputs alone. Its weight's gradient is
    written into those columns of a zeroed full-size one (autograd's own gather would
    scatter-add it, which costs more than the narrower products save)."""

    @staticmethod
    def forward(  # type: ignore[override]
        ctx: Any, obs: torch.Tensor, weight: torch.Tensor, bias: torch.Tensor,
        columns: torch.Tensor,
    ) -> torch.Tensor:  # fmt: skip
        ctx.save_for_backward(obs, columns)
        ctx.weight_shape = weight.shape
        return functional.linear(obs, weight.index_select(1, columns), bias)

    @staticmethod
    def backward(ctx: Any, grad_out: torch.Tensor) -> tuple[None, torch.Tensor, torch.Tensor, None]:  # type: ignore[override]
        obs, columns = ctx.saved_tensors
        grad_weight = grad_out.new_zeros(ctx.weight_shape)
        grad_weight.index_copy_(1, columns, grad_out.t() @ obs)
        return None, grad_weight, grad_out.sum(0), None


class NarrowedActorCritic:
    """An :class:`ActorCritic` on inputs narrowed to ``columns`` (see
    :meth:`ActorCritic.narrowed_to`): the same parameters, whose first layers' weights are
    read at those columns on every call (gradients reach the full weights)."""

    def __init__(self, net: ActorCritic, columns: torch.Tensor) -> None:
        self.net, self.columns = net, columns
        self._rest = {"policy": net.policy[1:], "value": net.value[1:]}

    def _run(self, name: str, obs: torch.Tensor) -> torch.Tensor:
        first = getattr(self.net, name)[0]
        hidden = _NarrowLinear.apply(obs, first.weight, first.bias, self.columns)
        return self._rest[name](hidden)

    def evaluate(self, obs: torch.Tensor) -> tuple[torch.distributions.Categorical, torch.Tensor]:
        """As :meth:`ActorCritic.evaluate`, on narrowed inputs."""
        dist = torch.distributions.Categorical(logits=self._run("policy", obs))
        return dist, self._run("value", obs).squeeze(-1)

    def value_of(self, obs: torch.Tensor) -> torch.Tensor:
        """As :meth:`ActorCritic.value_of`, on narrowed inputs."""
        return self._run("value", obs).squeeze(-1)


def _layers(net: nn.Sequential) -> Layers:
    """(weight as inputs x outputs, bias) of each linear layer, as numpy copies."""
    return tuple(
        (m.weight.detach().numpy().T.copy(), m.bias.detach().numpy().copy())
        for m in net
        if isinstance(m, nn.Linear)
    )


def resolve_agent_path(text: str) -> Path:
    """An agent file named by a path, or by its place in the shipped ``baselines/`` folder."""
    path = Path(text)
    if path.is_file():
        return path
    baselines = shipped.package_folder("cvtsc_bench.baselines")
    inside = baselines / Path(text.removeprefix("baselines/"))
    if inside.is_file():
        return inside
    raise CvtscError(f"agent file {text} not found (nor under {baselines})")


@dataclass
class AgentFile:
    """A trained agent as shipped: policy weights plus how it was made."""

    policy: Any
    """An :class:`ActorCritic` (slot observation) or a ``TokenActorCritic``."""
    meta: dict[str, Any] = field(default_factory=dict)

    def save(self, path: Path) -> None:
        """Write weights (float16 to keep files small) and metadata atomically."""
        from cvtsc_bench.learn.token_policy import TokenActorCritic

        meta = json.dumps(self.meta, sort_keys=True, default=str)
        if isinstance(self.policy, TokenActorCritic):
            width, layers, heads = self.policy.shape
            payload: dict[str, Any] = {
                "format": TOKEN_FORMAT, "width": width, "layers": layers, "heads": heads,
                "action_features": self.policy.action_features, "signals": self.policy.signals,
                "state": _half(self.policy.state_dict()), "meta": meta,
            }  # fmt: skip
        else:
            payload = {
                "format": FORMAT,
                "obs_dim": self.policy.obs_dim,
                "n_actions": self.policy.n_actions,
                "hidden": list(self.policy.hidden),
                "policy": _half(self.policy.policy.state_dict()),
                "meta": meta,
            }
        tmp = path.with_name(path.name + ".part")
        torch.save(payload, tmp)
        tmp.replace(path)

    @classmethod
    def load(cls, path: Path) -> AgentFile:
        try:
            payload = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as exc:
            raise CvtscError(f"cannot load agent file {path}: {exc}") from None
        kind = payload.get("format") if isinstance(payload, dict) else None
        if kind == TOKEN_FORMAT:
            from cvtsc_bench.learn.token_policy import TokenActorCritic
            from cvtsc_bench.tokens import PHASE_FEATURES

            # files from before "signals" was saved: light agents had phase tokens' width
            signals = payload.get("signals", payload.get("action_features") == len(PHASE_FEATURES))
            net = TokenActorCritic(payload["width"], payload["layers"], payload["heads"], signals)
            net.load_state_dict({k: v.float() for k, v in payload["state"].items()})
            return cls(policy=net.eval(), meta=json.loads(payload["meta"]))
        if kind != FORMAT:
            raise CvtscError(f"{path} is not a cvtsc-bench agent file")
        policy = ActorCritic(payload["obs_dim"], payload["n_actions"], tuple(payload["hidden"]))
        policy.policy.load_state_dict({k: v.float() for k, v in payload["policy"].items()})
        policy.eval()
        return cls(policy=policy, meta=json.loads(payload["meta"]))


def _half(state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    return {k: v.to(torch.float16) for k, v in state.items()}
