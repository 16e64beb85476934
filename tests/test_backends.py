"""libsumo by default (one simulation per process); traci where several must share one."""

from __future__ import annotations

import numpy as np
import pytest

import cvtsc_bench
from cvtsc_bench.errors import CvtscError


def _rollout(env, steps: int) -> list[np.ndarray]:
    observations, _ = env.reset(seed=9)
    out = [observations["C"]]
    for t in range(steps):
        observations, *_ = env.step({"C": (t // 7) % 4})
        out.append(observations["C"])
    return out


def test_second_libsumo_env_in_one_process_is_refused(closing: list) -> None:
    first = cvtsc_bench.parallel_env("t3", cav_rate=0.5, duration=30)
    second = cvtsc_bench.parallel_env("t3", cav_rate=0.5, duration=30)
    closing += [first, second]
    first.reset(seed=0)
    with pytest.raises(CvtscError, match="backend='traci'"):
        second.reset(seed=0)
    first.close()
    second.reset(seed=0)  # free again once the first is closed


def test_two_traci_envs_side_by_side_match_libsumo(closing: list) -> None:
    kwargs = dict(cav_rate=0.5, demand="1500-2500", duration=120)
    reference = cvtsc_bench.parallel_env("t3", **kwargs)
    closing.append(reference)
    expected = _rollout(reference, 100)
    reference.close()
    a = cvtsc_bench.parallel_env("t3", backend="traci", **kwargs)
    b = cvtsc_bench.parallel_env("t3", backend="traci", **kwargs)
    closing += [a, b]
    a.reset(seed=9)
    b.reset(seed=9)
    got_a, got_b = [], []
    for t in range(100):  # interleaved: both simulations live at once
        obs_a, *_ = a.step({"C": (t // 7) % 4})
        obs_b, *_ = b.step({"C": (t // 7) % 4})
        got_a.append(obs_a["C"])
        got_b.append(obs_b["C"])
    for x, y, z in zip(expected[1:], got_a, got_b, strict=True):
        assert np.array_equal(x, y) and np.array_equal(x, z)


def test_unknown_backend() -> None:
    with pytest.raises(CvtscError, match="unknown backend"):
        cvtsc_bench.parallel_env("t3", cav_rate=0.5, backend="magic")
