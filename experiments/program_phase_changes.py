"""Which lights' phases users' nets v2 changed: every lit net inside the SUMO package, the
shipped scenarios' signalized variants on program phases, and generated junctions and grids.

v1 named one movement per light link (the last connection read) and counted a movement on
every green state that greened any of its links; v2 (``network.program_phases``) counts it
on the states that green all of them. This prints each light whose phases differ.

    python experiments/program_phase_changes.py [--generated 40] [--grids 4]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.network import Intersection
from cvtsc_bench.scenario import Scenario, custom_scenario, get_scenario, with_overrides
from cvtsc_bench.sumo_home import ensure_sumo_home, sumo_example_nets


def v1_phases(light: Intersection) -> tuple[frozenset[int], ...]:
    """The phases as users' nets v1 read them (one movement per link, any link green)."""
    links = light.tls_links

    def greened(state: str) -> frozenset[int]:
        return frozenset(
            links[k] for k, c in enumerate(state) if c in "Gg" and k < len(links) and links[k] >= 0
        )

    return tuple(greened(state) for state in light.program_states)


def changed_lights(scenario: Scenario) -> tuple[int, list[str]]:
    """(lights on program phases, the ids of those whose phases v2 changed)."""
    lights = [i for i in scenario.signals_network().intersections if i.program_states]
    return len(lights), [i.id for i in lights if i.signal_phases != v1_phases(i)]


def scenarios(generated: int, grids: int) -> list[tuple[str, Scenario]]:
    home = Path(ensure_sumo_home() or ".")
    found = []
    for net in sumo_example_nets():
        try:
            scenario = custom_scenario(net)
        except CvtscError:
            continue
        if scenario.own_lights:
            found.append((str(net.relative_to(home)), scenario))
    names = ["t3", "tulla", "corridor"]
    names += [f"random-junction:{seed}" for seed in range(generated)]
    names += [f"random-grid:{seed}" for seed in range(grids)]
    found += [(n, with_overrides(get_scenario(n), light_phases="program")) for n in names]
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generated", type=int, default=40, help="random-junction seeds 0..N-1")
    parser.add_argument("--grids", type=int, default=4, help="random-grid seeds 0..N-1")
    args = parser.parse_args(argv)
    total = changed = 0
    for name, scenario in scenarios(args.generated, args.grids):
        lights, ids = changed_lights(scenario)
        total += lights
        changed += len(ids)
        if ids:
            print(f"{name}: {len(ids)} of {lights} lights changed ({', '.join(ids)})")
    print(f"{changed} of {total} lights on program phases changed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
