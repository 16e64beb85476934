"""Adaptive discounting, step-reward accumulation and return scaling by hand."""

from __future__ import annotations

import numpy as np
import pytest

from cvtsc_bench.learn.returns import adaptive_gae, return_scale, step_reward


def test_step_reward_accumulates_discounted_seconds() -> None:
    # k = 3 seconds: releases worth 1.0, 0.0 and 2.0
    assert step_reward([1.0, 0.0, 2.0], 0.9) == pytest.approx(1.0 + 0.0 * 0.9 + 2.0 * 0.81)
    assert step_reward([0.5], 0.98) == pytest.approx(0.5)


def test_returns_discount_by_gamma_to_the_step_length() -> None:
    # three steps lasting 1, 3 and 2 s; no bootstrap; lam = 1 gives plain returns
    rewards = np.array([1.0, 2.0, 4.0])
    steps = np.array([1, 3, 2])
    values = np.zeros(3)
    g = 0.9
    _, returns = adaptive_gae(rewards, steps, values, last_value=0.0, gamma=g, lam=1.0)
    g2 = 4.0
    g1 = 2.0 + g**3 * g2
    g0 = 1.0 + g**1 * g1
    assert returns == pytest.approx([g0, g1, g2])


def test_bootstrap_and_gae_trace_use_the_step_length() -> None:
    rewards = np.array([1.0, 0.0])
    steps = np.array([2, 1])
    values = np.array([0.5, 0.25])
    g, lam = 0.8, 0.5
    adv, ret = adaptive_gae(rewards, steps, values, last_value=2.0, gamma=g, lam=lam)
    d1 = 0.0 + g**1 * 2.0 - 0.25
    d0 = 1.0 + g**2 * 0.25 - 0.5
    assert adv == pytest.approx([d0 + g**2 * lam * d1, d1])
    assert ret == pytest.approx(adv + values)


def test_return_scale_is_capacity_over_vehicles_to_the_fifth() -> None:
    assert return_scale(73, 73) == pytest.approx(1.0)
    assert return_scale(1, 32) == pytest.approx(2.0)  # 32 ** 0.2
    assert return_scale(2, 64, power=0.5) == pytest.approx(np.sqrt(32))
    assert return_scale(0, 73) == 1.0
