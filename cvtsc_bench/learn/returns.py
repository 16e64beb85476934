"""Variable-length steps: reward accumulation (eq. 2), adaptive discounting (eq. 3) and return
scaling (eq. 4), as pure functions that the tests check against hand computations.

A learning step starts at a state with a CAV in the zone and lasts k >= 1 simulated seconds,
until the next such state; states without CAVs are dropped (paper Sec. III-C).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def step_reward(per_second: Sequence[float], gamma: float) -> float:
    """r_t = sum_i gamma^i * R_i over the k seconds of one learning step (paper eq. 2)."""
    return float(sum(gamma**i * r for i, r in enumerate(per_second)))


def return_scale(n_vehicles: int, capacity: int, power: float = 0.2) -> float:
    """rho(s) = (N_c / n) ** power (paper eq. 4); 1 for an empty zone."""
    return float((capacity / n_vehicles) ** power) if n_vehicles > 0 else 1.0


def adaptive_gae(
    rewards: np.ndarray,
    steps: np.ndarray,
    values: np.ndarray,
    last_value: float,
    gamma: float,
    lam: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Advantages and returns for one trajectory whose step t lasted ``steps[t]`` seconds.

    The successor's value discounts by gamma^k (adaptive discounting), and so does the GAE
    trace. ``last_value`` bootstraps after the final step (episodes end by truncation).
    With lam = 1 the returns are the plain discounted returns of eq. 3 (before scaling).
    """
    n = len(rewards)
    advantages = np.zeros(n, dtype=np.float64)
    next_value = float(last_value)
    trace = 0.0
    for t in range(n - 1, -1, -1):
        discount = gamma ** float(steps[t])
        delta = rewards[t] + discount * next_value - values[t]
        trace = delta + discount * lam * trace
        advantages[t] = trace
        next_value = float(values[t])
    return advantages, advantages + values
