"""The layout-free policy: reads the env's token observation (``cvtsc_bench.tokens``) of any
junction and scores each of its actions, however many there are.

* policy and value each have such an encoder (separate networks, as in the paper):
* vehicle tokens are embedded and pooled onto the movement they are on (mean, and their count);
* movement tokens, with their vehicles' pool, are embedded and pass through self-attention
  layers whose scores carry a learned bias for the foe relation (who yields to whom);
* the movement tokens leave the attention through a LayerNorm;
* each action token is embedded with the mean of the movements it halts and of those it frees,
  and a pointer head (LayerNorm, tanh layer, linear) gives its logit (masked where the
  junction has no such action);
* the value head reads the movements' masked mean and max.

The per-token layers run on the real tokens alone, without the padding (only the attention's
scores are padded). Everything pools over sets with masks, so the order and number of
vehicles, movements and actions do not matter (``tests/test_token_policy.py``). One network
serves every junction.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from torch import nn

from cvtsc_bench.learn.adam import FusedAdam
from cvtsc_bench.learn.inference import MASKED_LOGIT, draw, log_softmax, stack
from cvtsc_bench.tokens import (
    MOVEMENT_DESCRIPTOR,
    MOVEMENT_STATE,
    VEHICLE_FEATURES,
    action_features,
)

KEYS = (
    "vehicles", "vehicle_mask", "vehicle_movement", "movements", "movement_mask", "actions",
    "action_mask", "action_allowed", "halts", "frees", "yields",
)  # fmt: skip
"""The observation's arrays, as the env's ``Dict`` space names them."""


def trim(obs: dict) -> dict:
    """The same batch without the padding no observation in it uses (tokens come packed from
    index 0, so the batch's largest count cuts each axis): masks make the result identical,
    and the maths shrinks with the padding (numpy arrays or torch tensors alike)."""

    def used(mask: Any) -> int:
        counts = mask.sum(-1)
        return max(int(counts.max()), 1)

    v, m, a = used(obs["vehicle_mask"]), used(obs["movement_mask"]), used(obs["action_mask"])
    return {
        "vehicles": obs["vehicles"][:, :v], "vehicle_mask": obs["vehicle_mask"][:, :v],
        "vehicle_movement": obs["vehicle_movement"][:, :v],
        "movements": obs["movements"][:, :m], "movement_mask": obs["movement_mask"][:, :m],
        "actions": obs["actions"][:, :a], "action_mask": obs["action_mask"][:, :a],
        "action_allowed": obs["action_allowed"][:, :a],
        "halts": obs["halts"][:, :a, :m], "frees": obs["frees"][:, :a, :m],
        "yields": obs["yields"][:, :m, :m],
    }  # fmt: skip


def widen_movement_input(weight: torch.Tensor) -> torch.Tensor:
    """A movement embedding's first weight (or an optimizer moment of it) saved before
    ``MOVEMENT_STATE`` grew, with a zero column for each state feature added since: the
    same function of the older features, and the new ones start unused. Others unchanged."""
    if weight.dim() != 2:
        return weight
    width = weight.shape[0]
    n_desc, n_state = len(MOVEMENT_DESCRIPTOR), len(MOVEMENT_STATE)
    missing = n_desc + n_state + width + 1 - weight.shape[1]
    if not 0 < missing <= n_state:
        return weight
    return _zero_columns(weight, n_desc + n_state - missing, missing)


def widen_action_input(weight: torch.Tensor, features: int) -> torch.Tensor:
    """An action embedding's first weight (or a moment of it) saved before its token had
    ``features`` features (``tokens.ACTION_FEATURES`` grew), with zero columns for the new
    ones, which come last among the features. Others unchanged."""
    if weight.dim() != 2:
        return weight
    missing = features + 2 * weight.shape[0] - weight.shape[1]
    if not 0 < missing < features:
        return weight
    return _zero_columns(weight, features - missing, missing)


def _zero_columns(weight: torch.Tensor, at: int, count: int) -> torch.Tensor:
    zeros = weight.new_zeros(weight.shape[0], count)
    return torch.cat([weight[:, :at], zeros, weight[:, at:]], 1)


def widen_optimizer_moments(policy: nn.Module, optimizer: FusedAdam) -> None:
    """After loading an optimizer state saved before a token's features grew: the moments
    of the widened first weights get the same zero columns as the weights."""
    for name, param in policy.named_parameters():
        for key, value in optimizer.state.get(param, {}).items():
            if not torch.is_tensor(value) or value.shape == param.shape:
                continue
            if name.endswith("action.0.weight"):
                features = param.shape[1] - 2 * param.shape[0]
                optimizer.state[param][key] = widen_action_input(value, features)
            else:
                optimizer.state[param][key] = widen_movement_input(value)


def _mlp(inputs: int, width: int, outputs: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(inputs, width), nn.ReLU(), nn.Linear(width, outputs))


class _Packed:
    """Where a batch's real tokens of one kind lie in its padded (B, N) layout: the per-token
    layers run on the real ones alone (N_real rows), which a mixture's padding would
    otherwise double (``benchmarks/train_overhead.py``)."""

    def __init__(self, mask: torch.Tensor) -> None:
        self.mask = mask > 0
        self.shape = tuple(self.mask.shape)
        self.batch, self.index = self.mask.nonzero(as_tuple=True)
        self.flat = self.batch * self.shape[1] + self.index

    def take(self, padded: torch.Tensor) -> torch.Tensor:
        """(B, N, ...) -> the real tokens' rows (N_real, ...)."""
        return padded[self.batch, self.index]

    def pad(self, rows: torch.Tensor) -> torch.Tensor:
        """(N_real, F) -> (B, N, F), zeros where no token is."""
        b, n = self.shape
        padded = rows.new_zeros(b * n, rows.shape[-1]).index_copy(0, self.flat, rows)
        return padded.view(b, n, -1)


class _RelationAttention(nn.Module):
    """Self-attention over movements; the foe relation biases the scores."""

    def __init__(self, width: int, heads: int) -> None:
        super().__init__()
        self.heads, self.width = heads, width
        self.qkv = nn.Linear(width, 3 * width)
        self.out = nn.Linear(width, width)
        self.relation_bias = nn.Parameter(torch.zeros(2, heads))  # yields to / yielded by
        self.norm1, self.norm2 = nn.LayerNorm(width), nn.LayerNorm(width)
        self.feed = _mlp(width, 2 * width, width)

    def forward(self, h: torch.Tensor, tokens: _Packed, yields: torch.Tensor) -> torch.Tensor:
        """``h``: the batch's movement tokens packed (N, W); only the scores are padded."""
        b, m = tokens.shape
        qkv = tokens.pad(self.qkv(self.norm1(h))).view(b, m, 3, self.heads, -1)
        q, k, v = qkv.permute(2, 0, 3, 1, 4)
        scores = (q @ k.transpose(-1, -2)) / (q.shape[-1] ** 0.5)  # (B, H, M, M)
        to, by = (w.view(1, -1, 1, 1) for w in self.relation_bias)
        scores = scores + yields.unsqueeze(1) * to + yields.transpose(1, 2).unsqueeze(1) * by
        scores = scores.masked_fill(~tokens.mask.view(b, 1, 1, m), -1e9)
        attended = (scores.softmax(-1) @ v).transpose(1, 2).reshape(b * m, -1)[tokens.flat]
        h = h + self.out(attended)
        return h + self.feed(self.norm2(h))


class TokenEncoder(nn.Module):
    """Vehicles pooled onto movements, relation attention over movements; with
    ``actions``, each action token embedded with the movements it halts and frees."""

    def __init__(
        self, width: int, layers: int, heads: int, actions: bool = True, signals: bool = False
    ) -> None:
        """``signals``: the action tokens are phase tokens (``tokens.PHASE_FEATURES``)."""
        super().__init__()
        self.action_features = len(action_features(signals))
        self.vehicle = _mlp(len(VEHICLE_FEATURES), width, width)
        n_movement = len(MOVEMENT_DESCRIPTOR) + len(MOVEMENT_STATE)
        self.movement = _mlp(n_movement + width + 1, width, width)
        self.relations = nn.ModuleList(_RelationAttention(width, heads) for _ in range(layers))
        self.final_norm = nn.LayerNorm(width)  # the residual stream grows; heads read it normed
        self.action = _mlp(self.action_features + 2 * width, width, width) if actions else None

    def _load_from_state_dict(self, state_dict: dict, prefix: str, *args: Any) -> None:
        """Agents saved before a movement state or action feature was added load with a zero
        weight for it (:func:`widen_movement_input`, :func:`widen_action_input`)."""
        key = f"{prefix}movement.0.weight"
        if key in state_dict:
            state_dict[key] = widen_movement_input(state_dict[key])
        key = f"{prefix}action.0.weight"
        if key in state_dict:
            state_dict[key] = widen_action_input(state_dict[key], self.action_features)
        super()._load_from_state_dict(state_dict, prefix, *args)

    def forward(self, obs: dict[str, torch.Tensor]) -> tuple[torch.Tensor | None, torch.Tensor]:
        """(action embeddings (B, A, W) or None, junction summary (B, 2W)); the per-token
        layers run on the real tokens only (:class:`_Packed`)."""
        vehicles, movements = _Packed(obs["vehicle_mask"]), _Packed(obs["movement_mask"])
        embedded = self.embed_vehicles(obs, vehicles, movements)
        h = self.movement(torch.cat(self.movement_inputs(obs, movements, *embedded), -1))
        return self.read_out(h, movements, obs)

    def embed_vehicles(
        self, obs: dict[str, torch.Tensor], vehicles: _Packed, movements: _Packed
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """(the real vehicles' embeddings (N_v, W), each one's movement slot in the packed
        (B * M) movements, each slot's vehicle count (B * M, 1))."""
        b, n_mov = movements.shape
        onto = vehicles.batch * n_mov + vehicles.take(obs["vehicle_movement"]).long()
        embedded = self.vehicle(vehicles.take(obs["vehicles"]))
        counts = torch.bincount(onto, minlength=b * n_mov).to(embedded.dtype).unsqueeze(-1)
        return embedded, onto, counts

    def movement_inputs(
        self,
        obs: dict[str, torch.Tensor],
        movements: _Packed,
        embedded: torch.Tensor,
        onto: torch.Tensor,
        counts: torch.Tensor,
    ) -> list[torch.Tensor]:
        """The parts of each real movement token's input (from :meth:`embed_vehicles`): its
        features, the mean of its vehicles' embeddings and log(1 + their count)."""
        pooled = embedded.new_zeros(len(counts), embedded.shape[-1]).index_add(0, onto, embedded)
        pooled = pooled / counts.clamp(min=1.0)
        own = movements.flat
        return [movements.take(obs["movements"]), pooled[own], torch.log1p(counts[own])]

    def read_out(
        self, h: torch.Tensor, movements: _Packed, obs: dict[str, torch.Tensor]
    ) -> tuple[torch.Tensor | None, torch.Tensor]:
        """From the movement tokens (N_m, W): relation attention, the junction summary and
        the action embeddings (see :meth:`forward`)."""
        for layer in self.relations:
            h = layer(h, movements, obs["yields"])
        h = movements.pad(self.final_norm(h))
        mmask = movements.mask
        mean = h.sum(1) / mmask.sum(1, keepdim=True).clamp(min=1)
        peak = h.masked_fill(~mmask.unsqueeze(-1), -1e9).amax(1)
        summary = torch.cat([mean, peak], -1)
        if self.action is None:
            return None, summary

        def over(relation: torch.Tensor) -> torch.Tensor:
            share = relation / relation.sum(-1, keepdim=True).clamp(min=1.0)
            return share @ h

        actions = _Packed(obs["action_mask"])
        features = [obs["actions"], over(obs["halts"]), over(obs["frees"])]
        return actions.pad(self.action(actions.take(torch.cat(features, -1)))), summary


class TokenActorCritic(nn.Module):
    """Pointer policy and value over the token observation (see the module docstring).

    Policy and value have encoders of their own, as the paper's networks are separate, and
    :meth:`parameter_groups` lets the update clip each network's gradient on its own. Two
    runs without that stalled at road signs: the value loss's gradient (~500) set the global
    clipping factor, the policy's clipped gradient vanished (~1e-9), and Adam's L2 weight
    decay, normalised like a gradient, shrank every actor weight by the learning rate per
    step, to ~1e-18 within 3 000 steps (uniform logits; denormal floats slowed the update
    tenfold). Hence separate clipping and decoupled decay (``ppo.make_optimizer``).

    The third run then kept a nearly uniform policy for 864 000 simulated s (entropy 1.360
    against a uniform one's 1.386): the pointer's tanh layer was saturated on all its units
    (the attention's residual stream having grown), so the logits barely differed and almost
    no gradient passed (``experiments/token_lr_probe.py`` prints both).
    Hence a final LayerNorm on the movement tokens and one on the pointer's input."""

    def __init__(
        self, width: int = 64, layers: int = 2, heads: int = 4, signals: bool = False
    ) -> None:
        """``signals``: the light policy, whose action tokens are phase tokens
        (``tokens.PHASE_FEATURES``); else courtesy actions (``tokens.ACTION_FEATURES``)."""
        super().__init__()
        self.width, self.layers, self.heads = width, layers, heads
        self.shape = (width, layers, heads)
        self.signals = signals
        self.actor = TokenEncoder(width, layers, heads, signals=signals)
        self.action_features = self.actor.action_features
        self.critic = TokenEncoder(width, layers, heads, actions=False)
        self.pointer = nn.Sequential(
            nn.LayerNorm(2 * width), nn.Linear(2 * width, width), nn.Tanh(), nn.Linear(width, 1)
        )
        self.value_head = _mlp(2 * width, width, 1)
        nn.init.orthogonal_(self.pointer[-1].weight, gain=0.01)
        nn.init.zeros_(self.pointer[-1].bias)

    def forward(self, obs: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """(logits (B, A) with absent actions at -1e9, values (B,))."""
        return self.logits(obs), self.value_of(obs)

    def logits(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """Logits (B, A) alone, absent actions at -1e9: the actor's encoder, not the critic's."""
        actions, summary = self.actor(obs)
        assert actions is not None
        context = summary[:, : self.width].unsqueeze(1).expand_as(actions)
        logits = self.pointer(torch.cat([actions, context], -1)).squeeze(-1)
        return logits.masked_fill(obs["action_allowed"] <= 0, MASKED_LOGIT)

    def evaluate(
        self, obs: dict[str, torch.Tensor]
    ) -> tuple[torch.distributions.Categorical, torch.Tensor]:
        """(action distribution, values (B,)) from one pass of the shared encoder."""
        logits, values = self(obs)
        return torch.distributions.Categorical(logits=logits), values

    def value_of(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """Values (B,) alone: the critic's encoder, not the actor's."""
        _, critic_summary = self.critic(obs)
        return self.value_head(critic_summary).squeeze(-1)

    def parameter_groups(self) -> list[list[nn.Parameter]]:
        """Policy and value parameters, clipped separately by the update."""
        actor = [*self.actor.parameters(), *self.pointer.parameters()]
        critic = [*self.critic.parameters(), *self.value_head.parameters()]
        return [actor, critic]

    def frozen(self) -> TokenActor:
        return TokenActor(self)


def _linear(state: dict[str, np.ndarray], name: str, x: np.ndarray) -> np.ndarray:
    return x @ state[f"{name}.weight_t"] + state[f"{name}.bias"]


def _mlp_np(state: dict[str, np.ndarray], name: str, x: np.ndarray) -> np.ndarray:
    return _linear(state, f"{name}.2", np.maximum(_linear(state, f"{name}.0", x), 0.0))


def _norm(state: dict[str, np.ndarray], name: str, x: np.ndarray) -> np.ndarray:
    inverse_width = 1.0 / x.shape[-1]  # sums, not ndarray.mean: its Python layer costs more
    centred = x - x.sum(-1, keepdims=True) * inverse_width
    var = (centred * centred).sum(-1, keepdims=True) * inverse_width
    return centred / np.sqrt(var + 1e-5) * state[f"{name}.weight"] + state[f"{name}.bias"]


def _encode_np(
    state: dict[str, np.ndarray], prefix: str, heads: int, obs: dict[str, np.ndarray], actions: bool
) -> tuple[np.ndarray | None, np.ndarray]:
    """:class:`TokenEncoder` in numpy (its weights under ``prefix``)."""
    vmask = obs["vehicle_mask"][..., None]
    vehicles = _mlp_np(state, f"{prefix}.vehicle", obs["vehicles"]) * vmask
    b, n_mov = obs["movements"].shape[:2]
    onto = (obs["vehicle_movement"][..., None] == np.arange(n_mov)) * vmask.astype(np.float32)
    counts = onto.sum(1)[..., None]
    pooled = (onto.transpose(0, 2, 1) @ vehicles) / np.maximum(counts, 1.0)
    movement_in = np.concatenate([obs["movements"], pooled, np.log1p(counts)], -1)
    h = _mlp_np(state, f"{prefix}.movement", movement_in)
    mmask = obs["movement_mask"] > 0
    yields = obs["yields"]
    k = 0
    while f"{prefix}.relations.{k}.qkv.bias" in state:
        name = f"{prefix}.relations.{k}"
        qkv = _linear(state, f"{name}.qkv", _norm(state, f"{name}.norm1", h))
        q, kk, v = qkv.reshape(b, n_mov, 3, heads, -1).transpose(2, 0, 3, 1, 4)  # (B, H, M, D)
        scores = (q @ kk.transpose(0, 1, 3, 2)) / np.sqrt(q.shape[-1])
        to, by = state[f"{name}.relation_bias"]
        scores = scores + yields[:, None] * to[None, :, None, None]
        scores = scores + yields.transpose(0, 2, 1)[:, None] * by[None, :, None, None]
        scores = np.where(mmask[:, None, None, :], scores, -1e9)
        scores = np.exp(scores - scores.max(-1, keepdims=True))
        scores /= scores.sum(-1, keepdims=True)
        attended = (scores @ v).transpose(0, 2, 1, 3).reshape(b, n_mov, -1)
        h = h + _linear(state, f"{name}.out", attended)
        h = h + _mlp_np(state, f"{name}.feed", _norm(state, f"{name}.norm2", h))
        k += 1
    h = _norm(state, f"{prefix}.final_norm", h) * mmask[..., None]
    mean = h.sum(1) / np.maximum(mmask.sum(1, keepdims=True), 1)
    peak = np.where(mmask[..., None], h, -1e9).max(1)
    summary = np.concatenate([mean, peak], -1)
    if not actions:
        return None, summary

    def over(relation: np.ndarray) -> np.ndarray:
        share = relation / np.maximum(relation.sum(-1, keepdims=True), 1.0)
        return share @ h

    features = [obs["actions"], over(obs["halts"]), over(obs["frees"])]
    return _mlp_np(state, f"{prefix}.action", np.concatenate(features, -1)), summary


def numpy_logits(
    state: dict[str, np.ndarray], shape: tuple[int, int, int], obs: dict[str, np.ndarray]
) -> np.ndarray:
    """The policy half of :meth:`TokenActorCritic.forward` in numpy: logits (B, A), absent
    actions at -1e9. ``state``: the module's state dict as arrays plus each linear weight
    transposed (``NAME.weight_t``), as :class:`TokenActor` holds it."""
    width, _layers, heads = shape
    actions, summary = _encode_np(state, "actor", heads, obs, actions=True)
    assert actions is not None
    context = np.broadcast_to(summary[:, None, :width], actions.shape)
    pointer_in = _norm(state, "pointer.0", np.concatenate([actions, context], -1))
    hidden = np.tanh(_linear(state, "pointer.1", pointer_in))
    logits = _linear(state, "pointer.3", hidden)[..., 0]
    return np.where(obs["action_allowed"] > 0, logits, MASKED_LOGIT)


def numpy_values(
    state: dict[str, np.ndarray], shape: tuple[int, int, int], obs: dict[str, np.ndarray]
) -> np.ndarray:
    """The value half of :meth:`TokenActorCritic.forward` in numpy: values (B,)."""
    _, critic = _encode_np(state, "critic", shape[2], obs, actions=False)
    return _mlp_np(state, "value_head", critic)[:, 0]


def numpy_forward(
    state: dict[str, np.ndarray], shape: tuple[int, int, int], obs: dict[str, np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`TokenActorCritic.forward` in numpy (the same maths, tested equal): a rollout
    worker's decision without torch's per-call overhead."""
    return numpy_logits(state, shape, obs), numpy_values(state, shape, obs)


class TokenActor:
    """What rollout workers and the shipped controller act with: the network's weights as
    numpy arrays (picklable) and :func:`numpy_forward`, one batched forward per step."""

    def __init__(self, module: TokenActorCritic) -> None:
        self.shape = module.shape
        self.state = {k: v.detach().numpy().copy() for k, v in module.state_dict().items()}
        for key in [k for k in self.state if k.endswith(".weight") and self.state[k].ndim == 2]:
            self.state[key + "_t"] = np.ascontiguousarray(self.state[key].T)

    def forward(self, obs: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """(logits (B, A'), values (B,)) for a batch of token observations; A' is the batch's
        largest action count (the padding beyond it is cut, see :func:`trim`)."""
        return numpy_forward(self.state, self.shape, trim(obs))

    def logits(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The policy's logits alone (B, A'): acting needs no value."""
        return numpy_logits(self.state, self.shape, trim(obs))

    def values(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        return numpy_values(self.state, self.shape, trim(obs))

    def greedy(self, obs: dict[str, np.ndarray]) -> int:
        return int(np.argmax(self.logits(stack([obs]))[0]))  # type: ignore[arg-type]

    def sample_actions(
        self, obs: dict[str, np.ndarray], rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        return draw(self.logits(obs), rng)


class EnsembleActor:
    """Several token actors acting as one: its logits are the mean of the members'
    log-probabilities (so its policy is their geometric mean, renormalised); an action one
    member may not take stays masked for all."""

    def __init__(self, members: list[TokenActor]) -> None:
        if not members:
            raise ValueError("an ensemble needs at least one member")
        self.members = members

    def logits(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        total = None
        for member in self.members:
            logits = member.logits(obs)
            log_p = np.where(logits > MASKED_LOGIT / 10, log_softmax(logits), MASKED_LOGIT)
            total = log_p if total is None else total + log_p
        assert total is not None
        mean = total / len(self.members)
        return np.where(mean > MASKED_LOGIT / 10, mean, MASKED_LOGIT)
