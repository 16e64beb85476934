"""Which nets inside the installed SUMO package carry a right-of-way that today's netconvert
would not derive: for each net with lights of its own, the junction ``<request>`` rows that
change when the net is re-processed (``netconvert -s NET -o COPY``, what the env runs; see
``cvtsc_bench.scenario.reprocessed_net``).

    python experiments/right_of_way_drift.py [--all]
    python experiments/right_of_way_drift.py --run --nets game/DRT,game/bs3d --duration 1800

``--all`` also lists the nets whose rows all stay as they are. ``--run`` plays one episode
(50 % CAVs, ``--demand``, seed ``--seed``) of each changed net as published and re-processed:
``rs`` where it has priority junctions, else ``fixed-time`` (its own program), and prints
mean travel time, throughput and collisions side by side.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from lights_zero_shot import real_nets

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.network import read_text
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import custom_scenario, reprocessed_net, with_overrides
from cvtsc_bench.sumo_home import ensure_sumo_home

REQUEST = re.compile(r'<request index="(\d+)"\s+response="([01]+)"\s+foes="([01]+)"')
JUNCTION = re.compile(r'<junction id="([^"]+)"')


def requests(net: Path) -> dict[tuple[str, int], tuple[str, str]]:
    """(junction, link index) -> (response, foes) of every ``<request>`` row in a net file."""
    found, junction = {}, ""
    for line in read_text(net).splitlines():
        if (head := JUNCTION.search(line)) is not None:
            junction = head.group(1)
        elif (row := REQUEST.search(line)) is not None:
            found[(junction, int(row.group(1)))] = (row.group(2), row.group(3))
    return found


def both_ways(net: Path, demand: str, duration: float, seed: int) -> str:
    """One episode of ``net`` as published and re-processed, as a line of figures."""
    scenario = custom_scenario(net)
    try:
        scenario.network()  # has it priority junctions?
        controller = "rs"
    except CvtscError:
        controller = "fixed-time"
    cells = []
    for reprocess in (False, True):
        config = RunConfig(scenario=with_overrides(scenario, reprocess=reprocess),
                           controller=controller, cav_rate=0.5, demand=demand, episodes=1,
                           duration=duration, seed=seed)  # fmt: skip
        got = run(config, progress=False).summary
        cells.append(f"{got['travel_time_mean']:.1f} s, {100 * got['throughput']:.1f} %, "
                     f"{got['collisions']} collisions")  # fmt: skip
    return f"{controller}: as published {cells[0]}; re-processed {cells[1]}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--all", action="store_true", help="list unchanged nets too")
    parser.add_argument("--nets", default="all", help="comma-separated parts of net paths")
    parser.add_argument("--run", action="store_true", help="an episode each way per net")
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--duration", type=float, default=1800.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    tools = Path(ensure_sumo_home()) / "tools"
    for net in real_nets(args.nets):
        before = requests(net)
        after = requests(reprocessed_net(net))
        changed = sum(after.get(key) != rows for key, rows in before.items())
        if changed or args.all:
            line = f"{net.relative_to(tools)}: {changed} of {len(before)} rows change"
            if changed and args.run:
                line += "; " + both_ways(net, args.demand, args.duration, args.seed)
            print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
