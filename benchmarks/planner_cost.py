"""What planning on top of ``cvtsc-universal`` costs per decision, beside the policy alone.

Plays the same episode (a generated training net by default, 50 % CAVs, 1000-2000 v/h) with
the shipped policy, with ``lookahead`` on its zone (``sees=zone``: every allowed action gets
a copy of the deciding zone), with the zone's last seconds of arrivals replayed into its
copies (``arrivals=replay``) and with the policy as the planner's prior (``prior=K``: only
the K actions it ranks highest get a copy), and prints for each the episode's wall time,
the choices the copies made, the copies played, the wall seconds per choice and per copy,
and the mean travel time.

    python benchmarks/planner_cost.py [--net random-junction-v3:5] [--duration 1200]
        [--priors 2,3]
"""

from __future__ import annotations

import argparse
import time
from typing import Any

from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.loop import play_episode
from cvtsc_bench.metrics import passage_rows, summarize, trip_rows
from cvtsc_bench.scenario import get_scenario, with_overrides


def play(scenario: Any, controller: Any, args: argparse.Namespace) -> dict[str, float]:
    """One episode under ``controller``: wall s and mean travel time (s)."""
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand=args.demand, duration=args.duration,
                           seed=args.seed, observation="tokens")  # fmt: skip
    try:
        started = time.perf_counter()
        play_episode(env, args.seed, controller.act, on_reset=lambda: controller.reset(env))
        wall = time.perf_counter() - started
        record = env.episode_record()
    finally:
        env.close()
    summary = summarize(passage_rows(record, 0), trip_rows(record, 0), [record.safety])
    return {"wall": wall, "travel_time_mean": float(summary["travel_time_mean"])}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--net",
        default="random-junction-v3:5",
        help="a scenario (default: a generated net of the training range)",
    )
    parser.add_argument("--duration", type=float, default=1200.0)
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--priors", default="2,3", help="the K of prior=K to time, commas")
    args = parser.parse_args()
    try:
        priors = [int(k) for k in args.priors.split(",") if k]
    except ValueError:
        raise SystemExit(f"--priors: whole numbers with commas, got {args.priors!r}") from None
    scenario = with_overrides(get_scenario(args.net), courtesy_clearance=True)
    runs: list[tuple[str, Any]] = [("cvtsc-universal", load_controller("cvtsc-universal"))]
    runs.append(("lookahead sees=zone", load_controller("lookahead", sees="zone")))
    runs.append(("lookahead sees=zone arrivals=replay",
                 load_controller("lookahead", sees="zone", arrivals="replay")))  # fmt: skip
    for k in priors:
        runs.append((f"lookahead sees=zone prior={k}",
                     load_controller("lookahead", sees="zone", prior=k)))  # fmt: skip
    print(f"{scenario.id}, {args.duration:g} s, {args.demand} v/h, 50 % CAVs, seed {args.seed}")
    print(f"{'controller':36} {'wall s':>8} {'choices':>8} {'copies':>7} {'s/choice':>9} "
          f"{'s/copy':>7} {'travel s':>9}")  # fmt: skip
    for label, controller in runs:
        result = play(scenario, controller, args)
        choices = getattr(controller, "choices", 0)
        copies = getattr(controller, "copies", 0)
        planning = getattr(controller, "planning_seconds", 0.0)
        per_choice = f"{planning / choices:9.2f}" if choices else f"{'-':>9}"
        per_copy = f"{planning / copies:7.3f}" if copies else f"{'-':>7}"
        print(f"{label:36} {result['wall']:8.1f} {choices:8d} {copies:7d} {per_choice} "
              f"{per_copy} {result['travel_time_mean']:9.1f}")  # fmt: skip
        close = getattr(getattr(controller, "helper", None), "close", None)
        if close is not None:
            close()


if __name__ == "__main__":
    main()
