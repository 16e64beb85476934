"""A Gymnasium single-agent view of a one-intersection scenario (for Stable-Baselines3 & co).

Every step is one second. ``info["needs_action"]`` says whether any CAV is in the zone (the
paper drops states without one from training); the episode ends by truncation.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.scenario import Scenario, get_scenario


class CvtscGymEnv(gymnasium.Env[np.ndarray, np.int64]):
    """The only agent of a one-intersection :class:`CvtscParallelEnv`, as a ``gymnasium.Env``."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 1}  # noqa: RUF012

    def __init__(self, scenario: Scenario | str, **kwargs: Any) -> None:
        resolved = get_scenario(scenario) if isinstance(scenario, str) else scenario
        n = len(resolved.network().intersections)
        if n != 1:
            raise CvtscError(
                f"{resolved.id} has {n} intersections; the Gymnasium view needs exactly one "
                "(use parallel_env)"
            )
        self.parallel = CvtscParallelEnv(resolved, **kwargs)
        self.agent = self.parallel.possible_agents[0]
        self.observation_space = self.parallel.observation_space(self.agent)
        self.action_space = self.parallel.action_space(self.agent)
        self.render_mode = self.parallel.render_mode

    def reset(
        self, *, seed: int | None = None, options: dict | None = None
    ) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        observations, infos = self.parallel.reset(seed=seed, options=options)
        return observations[self.agent], infos[self.agent]

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        observations, rewards, terminations, truncations, infos = self.parallel.step(
            {self.agent: int(action)}
        )
        a = self.agent
        return observations[a], rewards[a], terminations[a], truncations[a], infos[a]

    def render(self) -> np.ndarray | None:  # type: ignore[override]
        return self.parallel.render()

    def close(self) -> None:
        self.parallel.close()
