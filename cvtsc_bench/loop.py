"""The one episode loop: the runner, training rollouts and training evaluations all step the
env here, and differ only in how they choose actions and what they keep of the rewards."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cvtsc_bench.env import CvtscParallelEnv

Observations = dict[str, Any]
Infos = dict[str, dict[str, Any]]
Decide = Callable[[Observations, Infos], dict[str, int]]
"""Chooses every live agent's action from this step's observations and infos."""


def play_episode(
    env: CvtscParallelEnv,
    seed: int,
    decide: Decide,
    on_reset: Callable[[], None] | None = None,
    on_step: Callable[[dict[str, float]], None] | None = None,
    until: float | None = None,
) -> tuple[Observations, Infos]:
    """Reset ``env`` with ``seed`` and step it until no agent is left (``until``: or until
    that time, the episode unfinished); ``on_reset`` runs once after the reset, ``on_step``
    gets each step's rewards. Returns the last observations and infos (a truncated
    episode's bootstrap needs them); a finished episode's record stays in the env
    (``env.episode_record()``)."""
    observations, infos = env.reset(seed=seed)
    if on_reset is not None:
        on_reset()
    while env.agents and (until is None or env.time < until):
        observations, rewards, _terms, _truncs, infos = env.step(decide(observations, infos))
        if on_step is not None:
            on_step(rewards)
    return observations, infos
