"""A probe for the next generated-net build: SUMO's own collisions with a wider vehicle assumed
where netconvert places the internal junctions (the points inside a junction where a turning
vehicle waits for the traffic it yields to).

On the generated nets without turn pockets, most collisions left under road signs and under
the courteous rule are a main-road left turner driving into a side-road vehicle that waits
inside the junction at such a point (``docs/cvtsc-universal-runs.md``, the entry guard).
netconvert computes those points for ``--internal-junctions.vehicle-width`` (1.8 m by
default). This plays road signs and the rule on ``random-junction-v2``'s training nets built
with that option added (a separate cache folder; the family's published nets are untouched),
one hour each at the surveys' settings (``survey_training_nets.py``: 50 % CAVs, 1000-2000
v/h, seed 760000 + net), and writes the survey's rows:

    python experiments/internal_junction_width.py --width 3.0 --seeds 0-299 \\
        --out experiments/internal-junction-width-3.0.json

Compare with ``compare_surveys.py FILE --by-seed --before ...`` (v1's surveys: the nets
without pockets are the same).
Only nets without turn pockets are played (those are the same in v1 and v2), or with
``--turn-pockets`` only those with (compare with v2's ``training-nets-survey-v2-pockets.json``).

``--real-nets`` plays the package's OpenStreetMap nets instead (``universal_targets.py
real-nets``' nets, episodes and seed), re-processed for that width; users'
nets run at ``generator.INTERNAL_JUNCTION_WIDTH`` since ``custom:NAME-v1``, at 1.8 m before
(``experiments/universal-targets-real-nets-s20.json`` has v0's road-signs and rule rows).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from survey_training_nets import print_collisions, seed_range, select_nets, survey

OPTION = "--internal-junctions.vehicle-width"


def use_width(width: float, cache: Path) -> None:
    """In this process: build 1 (v2's) with ``OPTION width``, cached under ``cache``."""
    os.environ["CVTSC_BENCH_CACHE"] = str(cache)
    from cvtsc_bench import generator

    generator.NET_BUILDS[1] = (*generator.NET_BUILDS[1], OPTION, f"{width:g}")


def real_nets(width: float, episodes: int = 2) -> list[dict]:
    """Road signs and the rule on the package's OSM nets, re-processed for ``width`` m."""
    from universal_targets import REAL_NET_SEED, REAL_NETS

    from cvtsc_bench.runner import RunConfig, collisions_by_junction, run
    from cvtsc_bench.scenario import custom_scenario
    from cvtsc_bench.sumo_home import ensure_sumo_home

    home, rows = Path(ensure_sumo_home() or ""), []
    for where in REAL_NETS:
        net = custom_scenario(home / where, internal_junction_width=width)
        row: dict = {"net": where}
        for controller in ("rs", "courteous"):
            config = RunConfig(scenario=net, controller=controller, cav_rate=0.5, duration=3600.0,
                               episodes=episodes, seed=REAL_NET_SEED)  # fmt: skip
            result = run(config, progress=False)
            row[controller] = {
                **{
                    k: result.summary[k]
                    for k in ("trip_time_mean", "travel_time_mean", "collisions")
                },
                "collisions_by_junction": collisions_by_junction(result),
            }
        rows.append(row)
        print(f"{where}: " + "  ".join(f"{c} {row[c]['trip_time_mean']:.1f} s "
                                       f"({row[c]['collisions']})" for c in ("rs", "courteous")),
              flush=True)  # fmt: skip
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--width", type=float, required=True, help="m (netconvert: 1.8)")
    parser.add_argument("--seeds", type=seed_range, default=seed_range("0-299"))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--turn-pockets",
        action="store_true",
        help="play the nets with turn pockets instead of those without",
    )
    parser.add_argument(
        "--real-nets",
        action="store_true",
        help="the package's OSM nets instead of the generated ones",
    )
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    if not 0.5 <= args.width <= 10:
        parser.error(f"--width is a vehicle width in m (0.5-10), got {args.width:g}")
    if args.real_nets:
        rows = real_nets(args.width)
        settings = {"width": args.width, "option": OPTION, "nets": "real", "out": str(args.out)}
        args.out.write_text(json.dumps({"settings": settings, "results": rows}, indent=2) + "\n")
        return 0
    cache = Path(os.environ.get("TMPDIR", "/tmp")) / f"cvtsc-bench-width-{args.width:g}"
    seeds = select_nets(args.seeds, args.turn_pockets)
    controllers = ("rs", "courteous")
    rows = survey(None, seeds, 0.5, "1000-2000", 3600.0, args.workers, "random-junction-v2",
                  controllers, initializer=use_width, initargs=(args.width, cache))  # fmt: skip
    print_collisions(rows, controllers)
    settings = {"width": args.width, "option": OPTION, "seeds": str(args.seeds),
                "nets": "with turn pockets" if args.turn_pockets else "without turn pockets",
                "out": str(args.out)}  # fmt: skip
    args.out.write_text(json.dumps({"settings": settings, "results": rows}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
