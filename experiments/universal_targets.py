"""The layout-free agent's targets beyond the held-out junctions (issue 14, part 5; those are
``universal_zero_shot.py``), each on seeds no training or tuning used, one-hour episodes.

* ``board``: from the leaderboard's rows (``cvtsc-bench evaluate/submit --controller
  cvtsc-universal`` on each suite first). paper-t3: within 10 % of the specialist at its own
  rate (``cvtsc``'s row) from 1000-2000 v/h up, and at 0-1000 v/h no worse than road signs
  + 2 %; corridor-v0 and tulla-real-v0: better than ``cvtsc`` at every setting.
* ``between-rates``: t3-v0 at 20, 40, 60 and 80 % CAVs, where ``cvtsc`` picks the agent of the
  nearest rate: the universal agent against that pick at every density (seeds 720000+).
* ``real-nets``: the OpenStreetMap nets inside the installed SUMO package, with the env's own
  demand: road signs, ``courteous`` and the agent over the whole net's trips (mean trip time
  from departure to arrival; the junction passages' travel time is kept beside it), with collisions
  (seeds 730000+); printed beside them, what the agent's decisions for all agents of the net
  cost per simulated second over road signs (wall time, each worker playing its episodes).

    python experiments/universal_targets.py board
    python experiments/universal_targets.py between-rates --agent A.pt [--episodes 10]
        [--controller lookahead --agent-option sees=zone] [--baselines EARLIER.json]
    python experiments/universal_targets.py real-nets --agent A.pt [--episodes 2]

``between-rates`` plays ``--controller`` (a controller given the agent file, e.g. ``lookahead``
planning on top of it) with its ``--agent-option``s, and takes the nearest-rate pick's rows
from ``--baselines`` where an earlier run with the same episodes has them. ``between-rates``
and ``real-nets`` write ``experiments/universal-targets-MODE.json``
(``--out``); every mode prints its table with whether each target holds. ``--table FILE``
prints a stored run's table (as the README shows it) instead of running anything.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import time
from collections.abc import Iterable
from pathlib import Path

from cvtsc_bench.cli import add_controller_options
from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.runner import RunConfig, collisions_by_junction, run
from cvtsc_bench.scenario import custom_scenario, get_scenario
from cvtsc_bench.sumo_home import ensure_sumo_home

HERE = Path(__file__).resolve().parent
BOARD = HERE.parent / "leaderboard" / "leaderboard.csv"
AGENT = "cvtsc-universal"
BETWEEN_RATES = (0.2, 0.4, 0.6, 0.8)
BETWEEN_SEED = 720_000
REAL_NET_SEED = 730_000
REAL_NETS = (
    "tools/game/fokr_bs_demo/fokr_bs.net.xml.gz",
    "tools/game/fkk_in/ingolstadt.net.xml.gz",
    "tools/game/A10KW/osm.net.xml",
    "tools/game/bs3d/bs.net.xml",
    "tools/game/DRT/osm.net.xml",
)
"""The package's OpenStreetMap imports with priority junctions, smallest first."""
LEVELS = tuple(f"{low:g}-{high:g}" for low, high in DENSITY_LEVELS)


def board_rows(path: Path = BOARD) -> dict[tuple[str, float, str, str], dict[str, str]]:
    """Leaderboard rows by (suite, CAV rate, demand, name)."""
    with open(path, newline="") as fh:
        return {(r["suite"], float(r["cav_rate"]), r["demand"], r["name"]): r
                for r in csv.DictReader(fh)}  # fmt: skip


NO_TARGET = "(not a target)"
"""The target column of a setting the issue sets no target for (paper-t3 at 500-1500 v/h)."""
RIVALS = ("courteous", "rs")
"""Shown beside the agent on the board's settings."""


def board_targets(
    rows: dict,
) -> list[tuple[str, str, float | None, float | None, bool | None, list[float | None]]]:
    """(suite setting, target, the agent's score, the bound, holds, the scores of
    :data:`RIVALS`) per setting of the board; a score is None where it has no row yet."""
    out = []

    def order(setting: tuple[str, float, str]) -> tuple:
        suite, rate, demand = setting
        return suite, rate, LEVELS.index(demand) if demand in LEVELS else -1, demand

    settings = sorted({k[:3] for k in rows}, key=order)
    for suite, rate, demand in settings:
        mine = rows.get((suite, rate, demand, AGENT))
        score = float(mine["score"]) if mine else None
        if suite.startswith("paper-t3"):
            light = demand == LEVELS[0]
            other = rows.get((suite, rate, demand, "rs" if light else "cvtsc"))
            bound = float(other["score"]) * (1.02 if light else 1.10) if other else None
            what = "<= rs + 2 %" if light else "<= 1.1 x specialist"
            if demand == LEVELS[1]:
                what, bound = NO_TARGET, None
        else:
            other = rows.get((suite, rate, demand, "cvtsc"))
            bound = float(other["score"]) if other else None
            what = "< shipped cvtsc"
        holds = None if score is None or bound is None else score <= bound
        if mine and int(mine["collisions"]) > 0:
            holds = False
        rivals = [rows.get((suite, rate, demand, name)) for name in RIVALS]
        scores = [float(r["score"]) if r else None for r in rivals]
        out.append((f"{suite} {rate:g} {demand}", what, score, bound, holds, scores))
    return out


def _summary(scenario, controller: str, options: Iterable, **settings) -> dict:
    config = RunConfig(scenario=scenario, controller=controller, controller_options=tuple(options),
                       duration=3600.0, **settings)  # fmt: skip
    started = time.perf_counter()
    result = run(config, progress=False)
    keep = ("travel_time_mean", "trip_time_mean", "throughput", "collisions", "vehicles")
    return {**{k: result.summary[k] for k in keep},
            "collisions_by_junction": collisions_by_junction(result),
            "wall_s": round(time.perf_counter() - started, 1)}  # fmt: skip


def tested(row: dict) -> str:
    """The name of the controller under test in a ``between-rates`` row."""
    return row.get("controller", AGENT)


def between_rates(
    agent: str,
    episodes: int,
    workers: int,
    controller: str = AGENT,
    options: Iterable = (),
    reused: dict | None = None,
) -> list[dict]:
    """``controller`` on the agent and ``cvtsc``'s nearest-rate pick on t3-v0 at the rates
    between agents (the pick's summaries from ``reused``: (rate, demand) -> summary, where
    given)."""
    t3, results = get_scenario("t3-v0"), []
    for rate in BETWEEN_RATES:
        for level, demand in enumerate(LEVELS):
            settings = dict(cav_rate=rate, demand=demand, episodes=episodes, workers=workers,
                            seed=BETWEEN_SEED + 1000 * level)  # fmt: skip
            picked = (reused or {}).get((rate, demand)) or _summary(t3, "cvtsc", (), **settings)
            tried = _summary(t3, controller, (("agent_file", agent), *options), **settings)
            row = {"cav_rate": rate, "demand": demand, "controller": controller,
                   "cvtsc": picked, controller: tried}  # fmt: skip
            mine, pick = tried["travel_time_mean"], picked["travel_time_mean"]
            row["holds"] = mine < pick and tried["collisions"] == 0
            results.append(row)
            verdict = "holds" if row["holds"] else "does not hold"
            print(f"t3 {rate:.0%} {demand:>9s}: nearest-rate cvtsc {pick:7.1f} s  agent "
                  f"{mine:7.1f} s  {verdict}", flush=True)  # fmt: skip
    return results


def real_nets(agent: str, episodes: int, workers: int, nets: list[str]) -> list[dict]:
    """Road signs, the rule and the agent on the package's OSM nets (the env's demand)."""
    home = Path(ensure_sumo_home() or "")
    results = []
    for where in nets:
        scenario = custom_scenario(home / where)
        settings = dict(cav_rate=0.5, episodes=episodes, workers=workers, seed=REAL_NET_SEED)
        row: dict = {"net": where}
        for name, options in (("rs", ()), ("courteous", ()), (AGENT, (("agent_file", agent),))):
            row[name] = _summary(scenario, name, options, **settings)
        mine = row[AGENT]["trip_time_mean"]  # over the whole net's trips
        rivals = min(row["rs"]["trip_time_mean"], row["courteous"]["trip_time_mean"])
        row["holds"] = mine < rivals and row[AGENT]["collisions"] == 0
        results.append(row)
        rounds = math.ceil(episodes / workers)  # episodes one worker plays one after another
        extra = (row[AGENT]["wall_s"] - row["rs"]["wall_s"]) / (3600 * rounds)
        print(f"{where}: trip time rs {row['rs']['trip_time_mean']:.1f} s  courteous "
              f"{row['courteous']['trip_time_mean']:.1f} s  agent {mine:.1f} s "
              f"({extra * 1000:.0f} ms per simulated s over rs)  "
              f"collisions {row[AGENT]['collisions']}  "
              f"{'holds' if row['holds'] else 'does not hold'}", flush=True)  # fmt: skip
    return results


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.1f}"


def between_rates_table(results: list[dict]) -> list[str]:
    """Markdown: per CAV rate and density, the agent's mean travel time / the pick's."""
    cells = {(r["cav_rate"], r["demand"]): r for r in results}
    lines = [f"| CAV rate | {' | '.join(LEVELS)} |", f"|---|{'---|' * len(LEVELS)}"]
    for rate in sorted({rate for rate, _ in cells}):
        shown = []
        for demand in LEVELS:
            row = cells.get((rate, demand))
            shown.append("-" if row is None else f"{_fmt(row[tested(row)]['travel_time_mean'])} / "
                         f"{_fmt(row['cvtsc']['travel_time_mean'])}")  # fmt: skip
        lines.append(f"| {rate:.0%} | {' | '.join(shown)} |")
    held = sum(bool(r["holds"]) for r in results)
    lines.append(f"\nThe target holds in {held} of {len(results)} cells.")
    return lines


def real_nets_table(results: list[dict]) -> list[str]:
    """Markdown: per net, mean trip time under rs, the rule and the agent; collisions; wall."""
    names = ("rs", "courteous", AGENT)
    head = f"| net | {' | '.join(names)} | collisions rs / courteous / agent | wall s rs / agent |"
    lines = [head, "|---|---|---|---|---|---|"]
    for row in results:
        trips = " | ".join(_fmt(row[n]["trip_time_mean"]) for n in names)
        hits = " / ".join(str(row[n]["collisions"]) for n in names)
        folder = str(Path(row["net"]).parent).removeprefix("tools/")
        lines.append(f"| {folder} | {trips} | {hits} | {row['rs']['wall_s']} / "
                     f"{row[AGENT]['wall_s']} |")  # fmt: skip
    held = sum(bool(r["holds"]) for r in results)
    lines.append(f"\nThe target holds on {held} of {len(results)} nets.")
    return lines


def earlier_picks(path: Path, episodes: int) -> dict[tuple[float, str], dict]:
    """An earlier ``between-rates`` run's nearest-rate pick summaries, (rate, demand) -> summary.
    ValueError if it cannot be read or played other episodes per cell."""
    try:
        payload = json.loads(path.read_text())
        played = int(payload["settings"].get("episodes") or 10)
        picks = {(r["cav_rate"], r["demand"]): r["cvtsc"] for r in payload["results"]}
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        raise ValueError(f"cannot read {path}: {exc}") from None
    if played != episodes:
        raise ValueError(f"{path} played {played} episodes per cell, not {episodes}")
    return picks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", choices=("board", "between-rates", "real-nets"))
    parser.add_argument("--agent", help="a layout-free agent file (.pt)")
    parser.add_argument("--episodes", type=int, default=None)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--nets", nargs="+", default=list(REAL_NETS), help="real-nets: which")
    parser.add_argument("--board", type=Path, default=BOARD)
    parser.add_argument("--out", type=Path)
    parser.add_argument("--table", type=Path, help="print this stored run's table and stop")
    parser.add_argument(
        "--controller",
        default=AGENT,
        help="between-rates: the controller given --agent (default %(default)s)",
    )
    add_controller_options(parser, "--agent-option", "between-rates: an option of --controller")
    parser.add_argument("--baselines", type=Path,
                        help="between-rates: an earlier run whose nearest-rate pick rows are "
                             "reused (the same --episodes)")  # fmt: skip
    args = parser.parse_args()
    if args.table and args.mode == "board":
        parser.error("--table is for between-rates and real-nets (board reads --board)")
    if args.table:
        try:
            results = json.loads(args.table.read_text())["results"]
        except (OSError, ValueError, KeyError) as exc:
            parser.error(f"cannot read {args.table}: {exc}")
        table = between_rates_table if args.mode == "between-rates" else real_nets_table
        print("\n".join(table(results)))
        return
    if args.mode == "board":
        print(f"| setting | target | cvtsc-universal | bound | holds | {' | '.join(RIVALS)} |\n"
              f"|---|---|---|---|---|{'---|' * len(RIVALS)}")  # fmt: skip
        for setting, what, score, bound, holds, scores in board_targets(board_rows(args.board)):
            verdict = {None: "no row yet", True: "holds", False: "**does not hold**"}[holds]
            if what == NO_TARGET and score is not None:
                verdict = "-"  # a row, but no target to hold
            shown = " | ".join(_fmt(s) for s in scores)
            print(f"| {setting} | {what} | {_fmt(score)} | {_fmt(bound)} | {verdict} | {shown} |")
        return
    if not args.agent:
        parser.error(f"{args.mode} needs --agent FILE")
    if args.mode == "between-rates":
        episodes = args.episodes or 10
        try:
            reused = earlier_picks(args.baselines, episodes) if args.baselines else None
        except ValueError as exc:
            parser.error(f"--baselines: {exc}")
        results = between_rates(args.agent, episodes, args.workers, args.controller,
                                args.agent_option, reused)  # fmt: skip
    else:
        results = real_nets(args.agent, args.episodes or 2, args.workers, args.nets)
    out = args.out or HERE / f"universal-targets-{args.mode}.json"
    payload = {"settings": {k: str(v) for k, v in vars(args).items()}, "results": results}
    out.write_text(json.dumps(payload, indent=2) + "\n")


if __name__ == "__main__":
    main()
