"""What the junction clearance prevents: a light controller with it off and on.

SUMO lets a permissive left turner left inside the junction after its green move off into
the cross traffic of the next green (eclipse-sumo/sumo#2975); the junction clearance
(``Scenario.light_clearance``) holds the all-red while such a vehicle is inside. The same
one-hour episodes (50 % CAVs, seeds 810000+) at 1500-2500 and 2000-3000 v/h on corridor-v0
without driver impatience (``--time-to-impatience 0``, as corridor-v1: impatience causes
collisions of its own), clearance off and on; prints throughput, mean travel time and
collisions of each.

    python experiments/junction_clearance.py                 # actuated, 25 episodes per cell
    python experiments/junction_clearance.py --controller fixed-time --episodes 4
"""

from __future__ import annotations

import argparse

from courtesy_clearance import off_and_on

from cvtsc_bench.scenario import get_scenario, with_overrides

NO_IMPATIENCE = ("--time-to-impatience", "0")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="corridor-v0")
    parser.add_argument("--controller", default="actuated")
    parser.add_argument("--episodes", type=int, default=25)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    base = get_scenario(args.scenario)
    base = with_overrides(base, sumo_options=base.sumo_options + NO_IMPATIENCE)
    off_and_on(base, "light_clearance", args.controller, ("1500-2500", "2000-3000"),
               args.episodes, label="junction clearance", workers=args.workers)  # fmt: skip


if __name__ == "__main__":
    main()
