"""Quick checks of candidate universal agents where they are furthest from the specialists.

t3 and Tullastraße on seeds off the board's (750000 on), t3 for an hour, Tullastraße for its
whole afternoon of counts (2 h): the nearest-rate specialist (``cvtsc``), the shipped
``cvtsc-universal`` and each agent file given. These settings steer training choices, so
they are not held out: held-out figures come from ``universal_zero_shot.py`` and
``universal_targets.py``.

    python experiments/spot_checks.py training/universal-s21/best.pt [more.pt ...]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario

SEED = 750_000
SETTINGS = (  # scenario, CAV rate, demand, episodes
    ("t3", 0.4, "1000-2000", 4),
    ("t3", 0.4, "1500-2500", 4),
    ("t3", 0.8, "1000-2000", 4),
    ("t3", 0.8, "1500-2500", 4),
    ("t3", 0.9, "1500-2500", 4),
    ("tulla", 0.1, "afternoon", 2),
    ("tulla", 0.3, "afternoon", 2),
)
"""The first six are the checks of s19 and s20 (docs/cvtsc-universal-runs.md); t3 at 90 %
and 1500-2500 v/h, the board's widest gap for s20, joined with s21."""


def mean_travel_time(scenario: str, controller: str, agent: Path | None, rate: float,
                     demand: str, episodes: int, workers: int) -> tuple[float, int]:  # fmt: skip
    """Mean travel time (s) and collisions of one controller in one setting."""
    options = (("agent_file", str(agent)),) if agent is not None else ()
    duration = 3600.0 if scenario == "t3" else None  # None: the counts' span
    config = RunConfig(scenario=get_scenario(scenario), controller=controller, cav_rate=rate,
                       demand=demand, episodes=episodes, duration=duration, seed=SEED,
                       workers=workers, controller_options=options)  # fmt: skip
    summary = run(config, progress=False).summary
    return float(summary["travel_time_mean"]), int(summary["collisions"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("agents", nargs="*", type=Path, help="token agent files (.pt)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--no-references", action="store_true",
                        help="skip the specialist and the shipped policy")  # fmt: skip
    args = parser.parse_args()
    missing = [str(a) for a in args.agents if not a.is_file()]
    if missing:
        parser.error(f"no such agent file: {', '.join(missing)}")
    columns: list[tuple[str, str, Path | None]] = []
    if not args.no_references:
        columns += [("specialist", "cvtsc", None), ("shipped", "cvtsc-universal", None)]
    columns += [(str(a), "cvtsc-universal", a) for a in args.agents]
    if not columns:
        parser.error("nothing to run: give an agent file or drop --no-references")
    print(f"| setting | {' | '.join(name for name, _, _ in columns)} |")
    print(f"|---|{'---|' * len(columns)}")
    for scenario, rate, demand, episodes in SETTINGS:
        cells = []
        for _, controller, agent in columns:
            mean, hits = mean_travel_time(scenario, controller, agent, rate, demand, episodes,
                                          args.workers)  # fmt: skip
            cells.append(f"{mean:.1f}" + (f" ({hits} collisions)" if hits else ""))
        print(f"| {scenario}, {rate:.0%} CAVs, {demand} | {' | '.join(cells)} |", flush=True)


if __name__ == "__main__":
    main()
