"""Acting with a trained policy in numpy: what rollout workers and the shipped controllers
run every decision. No torch here, so a rollout worker never imports it (seconds per process).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

MASKED_LOGIT = -1e9
"""The logit a token policy gives an action that may not be chosen now (``action_allowed``)."""


def is_allowed_logit(logit: float) -> bool:
    """Whether a token policy's logit belongs to an action it may choose (not masked)."""
    return logit > MASKED_LOGIT / 10


class Actor(Protocol):
    """What acts in rollouts and in the shipped controllers, whatever the network."""

    def values(self, obs: Any) -> np.ndarray: ...

    def greedy(self, obs: Any) -> int: ...

    def sample_actions(
        self, obs: Any, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]: ...


Layers = tuple[tuple[np.ndarray, np.ndarray], ...]
"""(weight as inputs x outputs, bias) per linear layer, ReLU between them."""


def _tail(layers: Layers, x: np.ndarray) -> np.ndarray:
    """The layers after the first, from its (pre-activation) output."""
    for weight, bias in layers:
        np.maximum(x, 0.0, out=x)
        x = x @ weight + bias
    return x


SPARSE_SHARE = 0.25
"""A single observation with at most this share of non-zero inputs takes the sparse path."""


@dataclass(frozen=True)
class FrozenPolicy:
    """The inference half of an ``ActorCritic`` in numpy: no autograd, no torch call per
    decision (a torch forward of one observation costs several times the matrix products).

    The first layers of both networks are one matrix, and a single observation multiplies only
    the rows of its non-zero inputs: the paper's slot vector is mostly empty slots, and the
    first layer is most of the work. Picklable: the trainer sends it to its rollout workers.
    """

    first_weight: np.ndarray
    """Both networks' first layers side by side: inputs x (policy width + value width)."""
    first_bias: np.ndarray
    policy_width: int
    policy_tail: Layers
    value_tail: Layers

    @classmethod
    def from_layers(cls, policy: Layers, value: Layers) -> FrozenPolicy:
        """From the policy and the value network's layers (see ``Layers``)."""
        (pw, pb), *policy_tail = policy
        (vw, vb), *value_tail = value
        return cls(
            first_weight=np.ascontiguousarray(np.concatenate([pw, vw], axis=1)),
            first_bias=np.concatenate([pb, vb]),
            policy_width=pw.shape[1],
            policy_tail=tuple(policy_tail),
            value_tail=tuple(value_tail),
        )

    def forward(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(logits (n, actions), values (n,)) for a batch of observations."""
        obs = np.asarray(obs, dtype=np.float32)
        if len(obs) == 1:
            nonzero = np.flatnonzero(obs[0])
            if len(nonzero) <= SPARSE_SHARE * obs.shape[1]:
                first = (obs[0, nonzero] @ self.first_weight[nonzero] + self.first_bias)[None]
            else:
                first = obs @ self.first_weight + self.first_bias
        else:
            first = obs @ self.first_weight + self.first_bias
        width = self.policy_width
        logits = _tail(self.policy_tail, first[:, :width].copy())
        values = _tail(self.value_tail, first[:, width:].copy())
        return logits, values[:, 0]

    def values(self, obs: np.ndarray) -> np.ndarray:
        """Value estimates for a batch of observations, shape (n,)."""
        return self.forward(obs)[1]

    def greedy(self, obs: np.ndarray) -> int:
        """The most likely action for one observation."""
        return int(np.argmax(self.forward(obs[None])[0][0]))

    def sample_actions(
        self, obs: np.ndarray, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """(actions, log-probabilities) for a batch, actions drawn from the policy (rollouts
        compute the values later, batched)."""
        return draw(self.forward(obs)[0], rng)


Observation = np.ndarray | dict[str, np.ndarray]
"""One observation: the paper's slot vector, or the token observation's arrays."""


def stack(observations: list[Observation]) -> Observation:
    """A batch from single observations (dicts stack key by key)."""
    first = observations[0]
    if isinstance(first, dict):
        return {key: np.stack([o[key] for o in observations]) for key in first}  # type: ignore[index]
    return np.stack(observations)  # type: ignore[arg-type]


def concatenate(batches: list[Observation]) -> Observation:
    """One batch from several (dicts key by key)."""
    first = batches[0]
    if isinstance(first, dict):
        return {key: np.concatenate([b[key] for b in batches]) for key in first}  # type: ignore[index]
    return np.concatenate(batches)  # type: ignore[arg-type]


def log_softmax(logits: np.ndarray) -> np.ndarray:
    """Each row's log-probabilities; masked logits (``MASKED_LOGIT``) stay far below."""
    shifted = logits - logits.max(axis=1, keepdims=True)
    return shifted - np.log(np.exp(shifted).sum(axis=1, keepdims=True))


def draw(logits: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """(actions, log-probabilities) drawn from a batch of logits."""
    logp_all = log_softmax(logits.astype(np.float64))
    cumulative = np.cumsum(np.exp(logp_all), axis=1)
    draws = rng.random(len(logits))[:, None] * cumulative[:, -1:]
    actions = np.minimum((cumulative <= draws).sum(axis=1), logits.shape[1] - 1)
    return actions, logp_all[np.arange(len(logits)), actions]
