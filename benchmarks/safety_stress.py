"""Every shipped baseline under stress: collisions, emergency brakes and teleports (issue 11).

Each baseline runs on every shipped scenario and on a net nobody here tuned for (default: the
hand-made ``experiments/nets/four-way-2lane``), at the heaviest density level of the suites
(2000-3000 v/h) and well above saturation (4000-5000 v/h), one-hour episodes, 50 % CAVs,
seeds from 800 000 (no suite, training or tuning uses them). A learned controller that ships
no agent for a net is left out there (``n/a``, with the reason).

    python benchmarks/safety_stress.py                       # 2 episodes per cell
    python benchmarks/safety_stress.py --episodes 1 --controllers rs,courteous

Prints a markdown table (collisions / emergency brakes / teleports per cell) and writes
``benchmarks/safety-stress.json`` (``--out``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import Scenario, custom_scenario, get_scenario
from cvtsc_bench.sumo_home import sumo_version

ROOT = Path(__file__).resolve().parents[1]
CONTROLLERS = ("rs", "courteous", "fixed-time", "max-pressure", "actuated", "cvtsc", "tl")
DEMANDS = ("2000-3000", "4000-5000")
SEED = 800_000
NET = "four-way-2lane.net.xml"


def scenarios(net: Path, only: list[str]) -> list[Scenario]:
    """The shipped scenarios and the net, or those of them named in ``only`` (``net``)."""
    picked = [get_scenario(n) for n in ("t3", "tulla", "corridor") if not only or n in only]
    return picked + ([custom_scenario(net)] if not only or "net" in only else [])


def cell(scenario: Scenario, controller: str, demand: str, episodes: int) -> dict:
    config = RunConfig(scenario, controller, cav_rate=0.5, demand=demand, episodes=episodes,
                       duration=3600.0, seed=SEED)  # fmt: skip
    try:
        s = run(config, progress=False).summary
    except CvtscError as exc:
        return {"skipped": str(exc)}
    return {k: s[k] for k in ("collisions", "emergency_brakes", "teleports", "vehicles")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--controllers", default=",".join(CONTROLLERS))
    parser.add_argument("--net", type=Path, default=ROOT / "experiments" / "nets" / NET)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "safety-stress.json")
    parser.add_argument("--scenarios", default="", help="some of t3,tulla,corridor,net (the "
                        "rest of --out's cells are kept)")  # fmt: skip
    args = parser.parse_args()
    controllers = args.controllers.split(",")
    results: dict = {"cells": {}}
    if args.out.is_file() and args.scenarios:
        results = json.loads(args.out.read_text())
    results.update(sumo_version=sumo_version(), episodes=args.episodes, seed=SEED)
    only = [s for s in args.scenarios.split(",") if s]
    for scenario in scenarios(args.net, only):
        for demand in DEMANDS:
            for controller in controllers:
                got = cell(scenario, controller, demand, args.episodes)
                results["cells"][f"{scenario.id} {demand} {controller}"] = got
                print(scenario.id, demand, controller, got, flush=True)
                args.out.write_text(json.dumps(results, indent=1) + "\n")
    print(table(results, controllers))


def table(results: dict, controllers: list[str]) -> str:
    keys = sorted({k.rsplit(" ", 1)[0] for k in results["cells"]})
    lines = ["| scenario, demand | " + " | ".join(controllers) + " |",
             "|---" * (len(controllers) + 1) + "|"]  # fmt: skip
    for key in keys:
        cells = []
        for c in controllers:
            got = results["cells"].get(f"{key} {c}", {})
            cells.append(
                "n/a"
                if "skipped" in got or not got
                else f"{got['collisions']} / {got['emergency_brakes']} / {got['teleports']}"
            )
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
