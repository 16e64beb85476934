"""Zero-shot results of a layout-free light agent (``tl-universal``) on nets no training or
tuning saw (issue 15).

The nets: ``random-junction`` seeds 1 000 000 and up (training draws seeds 0-999) on their
signalized variant (with ``--grids N``, ``random-grid-v0`` seeds the same way), the
hand-made nets in ``experiments/nets/`` (signalized the same way), and
the signalized real-world nets that ship in the installed SUMO package (their own lights:
there ``fixed-time`` is the net's own program and the agent drives its phases). Each net runs
road signs (where it has priority junctions), ``fixed-time``, ``max-pressure``, ``actuated``,
``gap-out`` and the agent on the same one-hour episodes (1000-2000 v/h, seeds 710000+), every one's
lights with the junction clearance, as a user's net has them, and the phases the env's
controllers choose among derived from the road's rules (``--light-phases program``: the
greens of netconvert's program). The table gives mean travel time over all
vehicles and collisions, the agent's ratio to each light baseline (the issue's targets:
below fixed-time and max-pressure, within 1.1x of actuated) and its phase changes per 20 s
(target: at most one) over the first episode.

    python experiments/lights_zero_shot.py --agent training/tl-universal-s0/best.pt
    python experiments/lights_zero_shot.py --agent A.pt --generated 3 --real \
        game/cross,game/square,game/kuehne --episodes 2 --light-phases program
    python experiments/lights_zero_shot.py --agent B.pt ... --baselines A.json  # agent only
    python experiments/lights_zero_shot.py --agent B.pt --agent-option switch_margin=1 ...

Results go to ``experiments/lights-zero-shot.json`` (``--out``), one entry per net, with
each controller's figures pooled over the episodes and episode by episode (``episodes``: a
jam shows as one episode's low throughput).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from phase_usage import changes_per, phase_usage

from cvtsc_bench.cli import add_controller_options
from cvtsc_bench.controllers import load_controller
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.generator import HELD_OUT_SEEDS, VERSION_NAMES
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import (
    LIGHT_PHASES,
    USERS_NET_MIN_GREEN,
    Scenario,
    custom_scenario,
    get_scenario,
    with_overrides,
)
from cvtsc_bench.sumo_home import ensure_sumo_home, sumo_example_nets

HERE = Path(__file__).resolve().parent
HAND_MADE = ("four-way-2lane", "pair-skewed")
HELD_OUT_FAMILY = "random-junction-v1"
"""Pinned, as in ``universal_zero_shot.py``: earlier runs' rows stay comparable."""
SEED = 710_000
AGENT = "tl-universal"
LIGHTS = ("fixed-time", "max-pressure", "actuated", "gap-out")
RULES = ("rs", *LIGHTS)
"""The rule baselines run beside the agent (road signs where a net has priority junctions)."""
CHANGE_WINDOW = 20.0
"""s: the issue's bound is one phase change per this many seconds, on average."""


def real_nets(names: str) -> list[Path]:
    """The package's nets with lights of their own: ``all``, or those whose path (under
    SUMO's ``tools/``) contains one of the comma-separated names."""
    tools = Path(ensure_sumo_home()) / "tools"
    wanted = [n for n in names.split(",") if n] if names != "all" else []
    found = []
    for path in sumo_example_nets():
        where = str(path.relative_to(tools))
        if names == "all" or any(n in where for n in wanted):
            try:
                if custom_scenario(path).own_lights:
                    found.append(path)
            except CvtscError:
                continue  # nothing the env can drive there
    return found


def held_out_scenarios(
    generated: int,
    real: str,
    phases: str = "derived",
    min_green: float = 0.0,
    grids: int = 0,
    family: str = HELD_OUT_FAMILY,
    merge_guard: bool = False,
) -> list[Scenario]:
    """The held-out nets (the generated ones from ``family``), every one with the junction
    clearance of users' nets and the given ``light_phases`` and ``min_green`` (users' nets
    have ``USERS_NET_MIN_GREEN``), and the merge guard where asked (``Scenario.merge_guard``,
    an experiment)."""
    nets = [get_scenario(f"{family}:{HELD_OUT_SEEDS + k}") for k in range(generated)]
    nets += [get_scenario(f"random-grid:{HELD_OUT_SEEDS + k}") for k in range(grids)]
    nets += [custom_scenario(HERE / "nets" / f"{name}.net.xml") for name in HAND_MADE]
    nets += [custom_scenario(path) for path in real_nets(real)] if real else []
    return [with_overrides(net, light_clearance=True, light_phases=phases, min_green=min_green,
                           merge_guard=merge_guard)
            for net in nets]  # fmt: skip


def changes_per_window(
    scenario: Scenario,
    agent: str,
    demand: str,
    duration: float,
    options: tuple[tuple[str, object], ...] = (),
) -> float:
    """The agent's phase changes per :data:`CHANGE_WINDOW` s and junction, first episode."""
    controller = load_controller(AGENT, agent_file=agent, **dict(options))
    return changes_per(phase_usage(scenario, controller, demand, SEED, duration)[0], duration,
                       CHANGE_WINDOW)  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", required=True, help="a layout-free light agent file (.pt)")
    parser.add_argument("--generated", type=int, default=10, help="held-out generated nets")
    parser.add_argument("--grids", type=int, default=0, help="held-out generated grids")
    parser.add_argument("--family", default=HELD_OUT_FAMILY, choices=VERSION_NAMES,
                        help="the generated nets' version (their seeds are the same)")  # fmt: skip
    parser.add_argument(
        "--real", default="all", help="the package's lit nets: all, none, or names: cross,square"
    )
    parser.add_argument("--light-phases", choices=LIGHT_PHASES, default="derived")
    held = f"s each green holds (users' nets: {USERS_NET_MIN_GREEN:g})"
    parser.add_argument("--min-green", type=float, default=0.0, help=held)
    guard = "the env's merge guard on (an experiment: Scenario.merge_guard)"
    parser.add_argument("--merge-guard", action="store_true", help=guard)
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--duration", type=float, default=3600.0)
    parser.add_argument("--demand", default="1000-2000")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=HERE / "lights-zero-shot.json")
    parser.add_argument(
        "--baselines", type=Path,
        help="an earlier --out of the same settings: its rule rows are reused, only the agent runs",
    )  # fmt: skip
    add_controller_options(
        parser,
        "--agent-option",
        "an option of tl-universal, e.g. switch_margin=1 (the rule rows do not depend on it)",
    )
    args = parser.parse_args(argv)
    if not Path(args.agent).is_file():
        print(f"lights_zero_shot: no agent file {args.agent}", file=sys.stderr)
        return 2
    try:
        earlier = earlier_baselines(args.baselines, vars(args)) if args.baselines else []
    except CvtscError as exc:
        print(f"lights_zero_shot: {exc}", file=sys.stderr)
        return 2
    controllers = {name: () for name in RULES}
    controllers[AGENT] = (("agent_file", args.agent), *args.agent_option)
    results = []
    real = "" if args.real == "none" else args.real
    nets = held_out_scenarios(args.generated, real, args.light_phases, args.min_green,
                              args.grids, args.family, args.merge_guard)  # fmt: skip
    for position, scenario in enumerate(nets):
        row: dict = {"net": scenario.id}
        reused = earlier[position] if position < len(earlier) else {}
        if reused and reused["net"] != scenario.id:
            print(f"lights_zero_shot: baselines {args.baselines} have {reused['net']} where "
                  f"this run has {scenario.id}", file=sys.stderr)  # fmt: skip
            return 2
        for name, options in controllers.items():
            if name == "rs" and scenario.own_lights:
                continue  # no priority junction to leave to road signs
            if name in reused:
                row[name] = reused[name]
                continue
            config = RunConfig(scenario=scenario, controller=name, cav_rate=0.5,
                               demand=args.demand, episodes=args.episodes,
                               duration=args.duration, seed=SEED, workers=args.workers,
                               controller_options=options)  # fmt: skip
            result = run(config, progress=False)
            row[name] = {k: result.summary[k]
                         for k in ("travel_time_mean", "throughput", "collisions")}  # fmt: skip
            row[name]["episodes"] = [  # a jam shows as one episode's low throughput
                {"seed": e.seed, **{k: e.summary[k] for k in ("travel_time_mean", "throughput")}}
                for e in result.episodes
            ]
        agent = row[AGENT]["travel_time_mean"]
        row["ratios"] = {name: agent / row[name]["travel_time_mean"] for name in LIGHTS}
        row["changes_per_20s"] = changes_per_window(
            scenario, args.agent, args.demand, args.duration, tuple(args.agent_option)
        )
        results.append(row)
        ratios = "  ".join(f"x{v:.2f} of {k}" for k, v in row["ratios"].items())
        each = "/".join(f"{e['travel_time_mean']:.1f}" for e in row[AGENT]["episodes"])
        print(f"{scenario.id:40s} agent {agent:7.1f} s ({each})  {ratios}  "
              f"{row['changes_per_20s']:.2f} changes per 20 s  "
              f"collisions {row[AGENT]['collisions']}", flush=True)  # fmt: skip
    settings = {k: str(v) if isinstance(v, Path) else v for k, v in vars(args).items()}
    args.out.write_text(json.dumps({"settings": settings, "seed": SEED, "nets": results},
                                   indent=1) + "\n")  # fmt: skip
    print_table(results)
    return 0


SAME_SETTINGS = ("generated", "real", "light_phases", "min_green", "episodes", "duration", "demand",
                 "grids", "family", "merge_guard")  # fmt: skip
"""The settings a reused baseline must share with this run (the rule rows depend on them)."""
SETTING_DEFAULTS = {"grids": 0, "family": HELD_OUT_FAMILY, "merge_guard": False}
"""Settings that runs before them did not write down, as those runs had them."""


def earlier_baselines(path: Path, settings: dict) -> list[dict]:
    """Per net, in the run's order, its id (``net``) and each rule controller's row, from an
    earlier run's JSON with the same settings. By position, not by id: nets of the package
    may share a file name (RiLSA's examples), and so a scenario id."""
    try:
        earlier = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise CvtscError(f"cannot read baselines {path}: {exc}") from None
    ran = {**SETTING_DEFAULTS, **earlier.get("settings", {})}
    differ = [k for k in SAME_SETTINGS if ran.get(k) != settings[k]]
    if differ or earlier.get("seed") != SEED:
        raise CvtscError(f"baselines {path} ran other settings: {', '.join(differ) or 'seed'}")
    return [{"net": row["net"], **{n: row[n] for n in RULES if n in row}}
            for row in earlier["nets"]]  # fmt: skip


def print_table(results: list[dict]) -> None:
    names = (*RULES, AGENT)
    print("\n| net | " + " | ".join(names) + "".join(f" | agent / {n}" for n in LIGHTS)
          + " | changes per 20 s | agent collisions |")  # fmt: skip
    print("|---" * (len(names) + len(LIGHTS) + 3) + "|")
    for row in results:
        times = [f"{row[n]['travel_time_mean']:.1f}" if n in row else "-" for n in names]
        ratios = [f"{row['ratios'][n]:.2f}" for n in LIGHTS]
        print(f"| {row['net']} | " + " | ".join(times + ratios) +
              f" | {row['changes_per_20s']:.2f} | {row[AGENT]['collisions']} |")  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
