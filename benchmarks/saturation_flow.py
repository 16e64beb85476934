"""Measure the saturation flow per incoming lane of t3 (paper Sec. IV-C: 1670 v/h).

For each movement alone, vehicles are queued faster than the lane can serve them (one per
second at the lane start, a permanent backlog) and the releases at the stop line are counted
after a warm-up, with road signs and no other traffic.

    python benchmarks/saturation_flow.py [--duration 1800] [--warmup 300]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from cvtsc_bench.demand import CAV_TYPE, HV_TYPE, VEHICLE_TYPE_ATTRS
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.scenario import custom_scenario, get_scenario


def measure(movement: str, duration: float, warmup: float, folder: Path) -> float:
    scenario = get_scenario("t3")
    (route,) = [r for r in scenario.network().routes if r.name == movement]
    path = folder / f"{movement}.rou.xml"
    lines = [
        "<routes>",
        f'  <vType id="{HV_TYPE}" {VEHICLE_TYPE_ATTRS}/>',
        f'  <vType id="{CAV_TYPE}" {VEHICLE_TYPE_ATTRS}/>',
        f'  <route id="r" edges="{" ".join(route.edges)}"/>',
        f'  <flow id="f" type="{HV_TYPE}" route="r" begin="0" end="{duration}" period="1" '
        'departSpeed="max" departLane="best"/>',
        "</routes>",
    ]
    path.write_text("\n".join(lines) + "\n")
    env = CvtscParallelEnv(custom_scenario(scenario.net_file, path), cav_rate=None,
                           duration=duration)  # fmt: skip
    released = 0
    try:
        env.reset(seed=0)
        while env.agents:
            _, _, _, _, infos = env.step({a: 0 for a in env.agents})
            if env.time > warmup:
                released += sum(len(i["released"]) for i in infos.values())
    finally:
        env.close()
    return released * 3600.0 / (duration - warmup)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=1800.0)
    parser.add_argument("--warmup", type=float, default=300.0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        print(f"{'movement':10}{'saturation flow (v/h)':>24}")
        for movement in ("W-E", "E-W", "W-S", "S-E", "S-W", "E-S"):
            flow = measure(movement, args.duration, args.warmup, Path(tmp))
            print(f"{movement:10}{flow:>24.0f}")


if __name__ == "__main__":
    main()
