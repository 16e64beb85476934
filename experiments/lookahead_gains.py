"""What lookahead's choices save: for each choice, the estimated travel time of the base
policy's own copy and what the cheapest copy saves on it (``Lookahead.gains``), on one
episode; the basis of ``SpecialistOrConfidentLookahead.MARGIN``.

    python experiments/lookahead_gains.py --net random-junction-v3:5 --duration 1200 --seed 0
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from cvtsc_bench.baselines.lookahead import Lookahead
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.loop import play_episode
from cvtsc_bench.scenario import get_scenario


def gains(net: str, duration: float, seed: int, cav_rate: float, demand: str) -> list:
    """(base copy's cost, saving) for every choice of one lookahead episode on ``net``."""
    env = CvtscParallelEnv(get_scenario(net), cav_rate=cav_rate, demand=demand,
                           duration=duration, seed=seed, observation="tokens")  # fmt: skip
    controller = Lookahead()
    try:
        play_episode(env, seed, controller.act, on_reset=lambda: controller.reset(env))
    finally:
        env.close()
        if controller.helper is not None:
            controller.helper.close()
    return controller.gains


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--net", default="random-junction-v3:5", help="a scenario id")
    parser.add_argument("--duration", type=float, default=1200.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cav-rate", type=float, default=0.5)
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--out", type=Path, help="write the pairs as JSON")
    args = parser.parse_args()
    try:
        found = gains(args.net, args.duration, args.seed, args.cav_rate, args.demand)
    except CvtscError as exc:
        raise SystemExit(f"lookahead_gains: {exc}") from None
    if not found:
        raise SystemExit("lookahead_gains: lookahead made no choice in this episode")
    cost, saving = np.array(found).T
    print(f"{args.net}: {len(found)} choices, {int((saving > 0).sum())} save anything; "
          f"median cost of the base policy's copy {np.median(cost):.0f} s")  # fmt: skip
    for margin in (10, 30, 50, 100):
        print(f"  save more than {margin:3d} s: {int((saving > margin).sum())}")
    if args.out is not None:
        args.out.write_text(json.dumps(found) + "\n")


if __name__ == "__main__":
    main()
