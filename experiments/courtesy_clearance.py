"""What the courtesy clearance costs and prevents: a courtesy controller with it off and on.

The same one-hour episodes (50 % CAVs, seeds 810000+) at 1000-2000 and 2000-3000 v/h on a
shipped scenario or a net file, with ``Scenario.courtesy_clearance`` off and on; prints
throughput, mean travel time and collisions of each.

    python experiments/courtesy_clearance.py t3
    python experiments/courtesy_clearance.py experiments/nets/four-way-2lane.net.xml --episodes 2
"""

from __future__ import annotations

import argparse

from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import custom_scenario, get_scenario, with_overrides

SEED = 810_000


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", help="a shipped scenario or a .net.xml file")
    parser.add_argument("--controller", default="courteous")
    parser.add_argument("--episodes", type=int, default=4)
    args = parser.parse_args()
    is_net = args.scenario.endswith((".xml", ".xml.gz"))
    base = custom_scenario(args.scenario) if is_net else get_scenario(args.scenario)
    print("| clearance | demand | throughput % | mean travel time s | collisions |")
    print("|---|---|---|---|---|")
    for clearance in (False, True):
        scenario = with_overrides(base, courtesy_clearance=clearance)
        for demand in ("1000-2000", "2000-3000"):
            config = RunConfig(scenario, args.controller, cav_rate=0.5, demand=demand,
                               episodes=args.episodes, duration=3600.0, seed=SEED)  # fmt: skip
            s = run(config, progress=False).summary
            print(f"| {'on' if clearance else 'off'} | {demand} | {100 * s['throughput']:.1f} | "
                  f"{s['travel_time_mean']:.1f} | {s['collisions']} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
