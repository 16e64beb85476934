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
from cvtsc_bench.scenario import Scenario, custom_scenario, get_scenario, with_overrides

SEED = 810_000


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", help="a shipped scenario or a .net.xml file")
    parser.add_argument("--controller", default="courteous")
    parser.add_argument("--episodes", type=int, default=4)
    args = parser.parse_args()
    is_net = args.scenario.endswith((".xml", ".xml.gz"))
    base = custom_scenario(args.scenario) if is_net else get_scenario(args.scenario)
    off_and_on(base, "courtesy_clearance", args.controller, ("1000-2000", "2000-3000"),
               args.episodes)  # fmt: skip


def off_and_on(
    base: Scenario,
    field: str,
    controller: str,
    demands: tuple[str, ...],
    episodes: int,
    label: str = "clearance",
    workers: int = 1,
) -> None:
    """Print a table of ``controller`` on ``base`` with the scenario's ``field`` off then on:
    the same one-hour episodes (50 % CAVs, seeds from ``SEED``) at each demand."""  # fmt: skip
    print(f"| {label} | demand | throughput % | mean travel time s | collisions |")
    print("|---|---|---|---|---|")
    for on in (False, True):
        scenario = with_overrides(base, **{field: on})
        for demand in demands:
            config = RunConfig(scenario, controller, cav_rate=0.5, demand=demand,
                               episodes=episodes, duration=3600.0, seed=SEED,
                               workers=workers)  # fmt: skip
            s = run(config, progress=False).summary
            print(f"| {'on' if on else 'off'} | {demand} | {100 * s['throughput']:.1f} | "
                  f"{s['travel_time_mean']:.1f} | {s['collisions']} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
