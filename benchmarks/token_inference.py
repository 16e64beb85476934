"""Decision time of the layout-free policy (``cvtsc-universal``'s network), per decision.

Takes real token observations (t3 and a generated four-way at 1500-2500 v/h after 300 s, and
every junction of the largest real net shipped with SUMO that runs here at once) and times
a decision as the controller and rollout workers make it (the policy's logits in numpy, no
value), one observation at a time and all agents of a step in one batch, beside the numpy
forward of policy and value together and the torch forward of the same network.

    python benchmarks/token_inference.py [--repeats 300]
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np
import torch

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.learn.inference import stack
from cvtsc_bench.learn.token_policy import TokenActorCritic
from cvtsc_bench.scenario import custom_scenario
from cvtsc_bench.sumo_home import sumo_example_nets


def observations(scenario: Any, steps: int = 300) -> list[dict[str, np.ndarray]]:
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="1500-2500", duration=steps + 10,
                           seed=1, observation="tokens")  # fmt: skip
    try:
        obs, _ = env.reset()
        for _ in range(steps):
            obs, *_ = env.step(dict.fromkeys(env.agents, 0))
        return [obs[a] for a in env.possible_agents]
    finally:
        env.close()


def per_call(fn, repeats: int) -> float:  # type: ignore[no-untyped-def]
    fn()
    start = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - start) / repeats


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=300)
    args = parser.parse_args()
    torch.set_num_threads(1)
    net = TokenActorCritic()
    actor = net.frozen()
    print(f"network: {sum(p.numel() for p in net.parameters())} parameters, 1 thread")
    for scenario in ("t3", "random-junction:9"):
        (obs,) = observations(scenario)[:1]
        one = stack([obs])
        tensors = {k: torch.as_tensor(v) for k, v in one.items()}
        decide_ms = per_call(lambda one=one: actor.logits(one), args.repeats) * 1e3
        numpy_ms = per_call(lambda one=one: actor.forward(one), args.repeats) * 1e3
        with torch.no_grad():
            torch_ms = per_call(lambda t=tensors: net(t), args.repeats) * 1e3
        print(f"{scenario:20s} {int(obs['vehicle_mask'].sum()):3d} vehicles: decision "
              f"{decide_ms:.2f} ms (policy and value: numpy {numpy_ms:.2f} ms, torch "
              f"{torch_ms:.2f} ms)")  # fmt: skip
    largest = max(sumo_example_nets(), key=lambda p: p.stat().st_size)
    everyone = observations(custom_scenario(largest), steps=300)
    batch = stack(everyone)
    step_ms = per_call(lambda: actor.logits(batch), max(args.repeats // 10, 3)) * 1e3
    print(
        f"{largest.parent.name}/{largest.name}: all {len(everyone)} agents in one batch: "
        f"{step_ms:.1f} ms per step ({step_ms / len(everyone):.3f} ms per agent)"
    )


if __name__ == "__main__":
    main()
