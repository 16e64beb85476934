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
* ``suite``: ``--controller`` on the agent at settings of a board suite (``--settings``,
  default all), on the suite's own episodes, judged against the board's bound there (as
  ``board`` judges the ``cvtsc-universal`` row), so a controller with options the board does
  not take (e.g. ``lookahead`` with ``sees=zone``) can be judged too. It writes ``--out``
  after each setting and, run again with the same arguments, goes on where it stopped.

    python experiments/universal_targets.py board
    python experiments/universal_targets.py between-rates --agent A.pt [--episodes 10]
        [--controller lookahead --agent-option sees=zone] [--baselines EARLIER.json]
        [--cells 0.2:1000-2000,...]
    python experiments/universal_targets.py real-nets --agent A.pt [--episodes 2]
    python experiments/universal_targets.py suite --suite tulla-real --agent A.pt
        [--controller lookahead --agent-option sees=zone] [--settings 0.3:morning] --out F

``between-rates`` plays ``--controller`` (a controller given the agent file, e.g. ``lookahead``
planning on top of it) with its ``--agent-option``s, on every cell or those of ``--cells``,
and takes the nearest-rate pick's rows from ``--baselines`` where an earlier run with the
same episodes has them. ``between-rates`` and ``real-nets`` write
``experiments/universal-targets-MODE.json`` (``--out``); ``between-rates`` and ``suite``
write it after each cell and, run again with the same arguments, go on where they stopped.
Every mode prints its table with whether each target holds. ``--table FILE``
prints a stored run's table (as the README shows it) instead of running anything.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import time
from collections.abc import Callable, Iterable
from pathlib import Path

from cvtsc_bench.cli import add_controller_options
from cvtsc_bench.demand import DENSITY_LEVELS
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.runner import RunConfig, collisions_by_junction, run
from cvtsc_bench.scenario import custom_scenario, get_scenario
from cvtsc_bench.suite import Suite, get_suite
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
        what, bound = target_of(rows, suite, rate, demand)
        holds = None if score is None or bound is None else score <= bound
        if mine and int(mine["collisions"]) > 0:
            holds = False
        rivals = [rows.get((suite, rate, demand, name)) for name in RIVALS]
        scores = [float(r["score"]) if r else None for r in rivals]
        out.append((f"{suite} {rate:g} {demand}", what, score, bound, holds, scores))
    return out


def target_of(rows: dict, suite: str, rate: float, demand: str) -> tuple[str, float | None]:
    """(what the target is, its bound on the mean travel time) at one setting of a suite,
    from the board's rows (the bound None where its row is missing or there is no target).
    paper-t3: at most road signs + 2 % at 0-1000 v/h, at most 1.1 x the specialist from
    1000-2000 v/h up; corridor and Tullastraße: at most the shipped ``cvtsc``."""
    if suite.startswith("paper-t3"):
        if demand == LEVELS[1]:
            return NO_TARGET, None
        light = demand == LEVELS[0]
        other = rows.get((suite, rate, demand, "rs" if light else "cvtsc"))
        bound = float(other["score"]) * (1.02 if light else 1.10) if other else None
        return ("<= rs + 2 %" if light else "<= 1.1 x specialist"), bound
    other = rows.get((suite, rate, demand, "cvtsc"))
    return "< shipped cvtsc", float(other["score"]) if other else None


def _summary(
    scenario, controller: str, options: Iterable, duration: float | None = 3600.0, **settings
) -> dict:
    """One setting's pooled figures under ``controller`` (``duration`` None: the scenario's)."""
    config = RunConfig(scenario=scenario, controller=controller, controller_options=tuple(options),
                       duration=duration, **settings)  # fmt: skip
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
    cells: list[tuple[float, str]] | None = None,
    results: list[dict] | None = None,
    checkpoint: Callable[[list[dict]], None] | None = None,
) -> list[dict]:
    """``controller`` on the agent and ``cvtsc``'s nearest-rate pick on t3-v0 at the rates
    between agents (the pick's summaries from ``reused``: (rate, demand) -> summary, where
    given): every cell, or those of ``cells``, after the rows in ``results`` (a run resumed);
    ``checkpoint`` gets the rows after each cell."""
    t3, results = get_scenario("t3-v0"), list(results or [])
    for rate, demand in not_played(cells or between_rate_cells(), results):
        settings = dict(cav_rate=rate, demand=demand, episodes=episodes, workers=workers,
                        seed=BETWEEN_SEED + 1000 * LEVELS.index(demand))  # fmt: skip
        picked = (reused or {}).get((rate, demand)) or _summary(t3, "cvtsc", (), **settings)
        tried = _summary(t3, controller, (("agent_file", agent), *options), **settings)
        row = {"cav_rate": rate, "demand": demand, "controller": controller,
               "cvtsc": picked, controller: tried}  # fmt: skip
        mine, pick = tried["travel_time_mean"], picked["travel_time_mean"]
        row["holds"] = mine < pick and tried["collisions"] == 0
        results.append(row)
        if checkpoint is not None:
            checkpoint(results)
        verdict = "holds" if row["holds"] else "does not hold"
        print(f"t3 {rate:.0%} {demand:>9s}: nearest-rate cvtsc {pick:7.1f} s  agent "
              f"{mine:7.1f} s  {verdict}", flush=True)  # fmt: skip
    return results


def not_played(chosen: list[tuple[float, str]], results: list[dict]) -> list[tuple[float, str]]:
    """The (rate, demand) cells of ``chosen`` that no row of ``results`` holds yet."""
    done = {(r["cav_rate"], r["demand"]) for r in results}
    return [cell for cell in chosen if cell not in done]


def run_identity(args: argparse.Namespace, **extra: object) -> dict:
    """What decides a resumable run's rows: the agent, the controller and its options."""
    return {"agent": args.agent, "controller": args.controller,
            "options": [[k, str(v)] for k, v in args.agent_option], **extra}  # fmt: skip


def between_rate_cells(text: str | None = None) -> list[tuple[float, str]]:
    """The cells of ``between-rates`` (rate, demand), or those of ``RATE:DEMAND,...``;
    ValueError naming one that is not a cell."""
    every = [(rate, demand) for rate in BETWEEN_RATES for demand in LEVELS]
    return every if not text else _pick_settings(text, every, "a between-rates cell")


def suite_setting(
    suite: Suite,
    rate: float,
    demand: str,
    agent: str,
    controller: str,
    options: Iterable,
    workers: int,
    rows: dict,
) -> dict:
    """``controller`` on the agent at one setting of ``suite``, on the suite's own episodes
    (its seeds, count and duration, as ``cvtsc-bench evaluate`` plays them), judged against
    the board's bound there; the board's ``cvtsc`` and ``cvtsc-universal`` scores beside it."""
    k = suite.demands.index(demand)
    tried = _summary(get_scenario(suite.scenario), controller, (("agent_file", agent), *options),
                     cav_rate=rate, demand=demand, episodes=suite.episodes, workers=workers,
                     seed=suite.seed + 1000 * k, duration=suite.duration)  # fmt: skip
    what, bound = target_of(rows, suite.id, rate, demand)
    mine = tried["travel_time_mean"]
    holds = None if bound is None else bool(mine <= bound and tried["collisions"] == 0)
    board = {name: (float(r["score"]) if (r := rows.get((suite.id, rate, demand, name))) else None)
             for name in ("cvtsc", AGENT)}  # fmt: skip
    return {"suite": suite.id, "cav_rate": rate, "demand": demand, "controller": controller,
            controller: tried, "target": what, "bound": bound, "holds": holds,
            "board": board}  # fmt: skip


def parse_settings(text: str | None, suite: Suite) -> list[tuple[float, str]]:
    """``RATE:DEMAND,...`` (None: every setting of ``suite``, in its order); ValueError
    naming what is not one of its settings."""
    every = [(s.cav_rate, s.demand) for s in suite.settings()]
    return every if not text else _pick_settings(text, every, f"a setting of {suite.id}")


def _pick_settings(text: str, every: list[tuple[float, str]], what: str) -> list[tuple[float, str]]:
    """The (rate, demand) pairs of ``RATE:DEMAND,...``, each one of ``every``."""
    chosen = []
    for item in text.split(","):
        rate, _, demand = item.partition(":")
        try:
            setting: tuple[float, str] | None = (float(rate), demand)
        except ValueError:
            setting = None
        if setting not in every:
            raise ValueError(f"{item!r} is not {what} (RATE:DEMAND, e.g. "
                             f"{every[0][0]:g}:{every[0][1]})")  # fmt: skip
        chosen.append(setting)
    return chosen


def resumed_rows(out: Path, identity: dict) -> list[dict]:
    """The rows an earlier ``suite`` or ``between-rates`` run with the same ``identity``
    (what decides its rows) left in ``out``, none if there is no file; ValueError if it
    holds another run or cannot be read."""
    if not out.exists():
        return []
    try:
        payload = json.loads(out.read_text())
        earlier, rows = payload.get("identity"), payload["results"]
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        raise ValueError(f"cannot resume from {out}: {exc}") from None
    if not isinstance(earlier, dict):
        raise ValueError(f"{out} holds a run that cannot be resumed (no identity); "
                         "give another --out")  # fmt: skip
    if earlier != identity:
        changed = sorted(k for k in identity if earlier.get(k) != identity[k])
        raise ValueError(f"{out} holds another run (another {', '.join(changed)}); "
                         "give another --out")  # fmt: skip
    return rows


def suite_table(results: list[dict]) -> list[str]:
    """Markdown: per setting, the controller's mean travel time, the bound, whether it
    holds, and the board's ``cvtsc`` and ``cvtsc-universal``."""
    lines = ["| setting | target | tried | bound | holds | board cvtsc | board cvtsc-universal |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in results:
        verdict = {None: "-", True: "holds", False: "**does not hold**"}[r["holds"]]
        tried = r[tested(r)]["travel_time_mean"]
        board = r["board"]
        lines.append(f"| {r['suite']} {r['cav_rate']:g} {r['demand']} | {r['target']} | "
                     f"{_fmt(tried)} | {_fmt(r['bound'])} | {verdict} | "
                     f"{_fmt(board['cvtsc'])} | {_fmt(board[AGENT])} |")  # fmt: skip
    judged = [r for r in results if r["holds"] is not None]
    held = sum(bool(r["holds"]) for r in judged)
    lines.append(f"\nThe target holds in {held} of {len(judged)} settings.")
    return lines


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
    parser.add_argument("mode", choices=("board", "between-rates", "real-nets", "suite"))
    parser.add_argument("--agent", help="a layout-free agent file (.pt)")
    parser.add_argument("--episodes", type=int, default=None)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--nets", nargs="+", default=list(REAL_NETS), help="real-nets: which")
    parser.add_argument("--suite", help="suite: a suite on the board (tulla-real, corridor, ...)")
    parser.add_argument("--settings", help="suite: RATE:DEMAND,... (default: all of them)")
    parser.add_argument("--cells", help="between-rates: RATE:DEMAND,... (default: all 20)")
    parser.add_argument("--board", type=Path, default=BOARD)
    parser.add_argument("--out", type=Path)
    parser.add_argument("--table", type=Path, help="print this stored run's table and stop")
    parser.add_argument(
        "--controller",
        default=AGENT,
        help="between-rates, suite: the controller given --agent (default %(default)s)",
    )
    add_controller_options(parser, "--agent-option",
                           "between-rates, suite: an option of --controller")  # fmt: skip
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
        tables = {"between-rates": between_rates_table, "real-nets": real_nets_table,
                  "suite": suite_table}  # fmt: skip
        table = tables[args.mode]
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
    if args.mode == "suite":
        play_suite(parser, args)
        return
    out = args.out or HERE / f"universal-targets-{args.mode}.json"
    settings = {k: str(v) for k, v in vars(args).items()}
    if args.mode == "between-rates":
        episodes = args.episodes or 10
        identity = run_identity(args, episodes=episodes)
        try:
            reused = earlier_picks(args.baselines, episodes) if args.baselines else None
        except ValueError as exc:
            parser.error(f"--baselines: {exc}")
        try:
            cells = between_rate_cells(args.cells)
            earlier = resumed_rows(out, identity)
        except ValueError as exc:
            parser.error(str(exc))
        settings["episodes"] = str(episodes)

        def checkpoint(rows: list[dict]) -> None:
            _write_json(out, {"identity": identity, "settings": settings, "results": rows})

        results = between_rates(args.agent, episodes, args.workers, args.controller,
                                args.agent_option, reused, cells, earlier,
                                checkpoint)  # fmt: skip
        print("\n".join(between_rates_table(results)))
        return
    results = real_nets(args.agent, args.episodes or 2, args.workers, args.nets)
    _write_json(out, {"settings": settings, "results": results})


def _write_json(path: Path, payload: dict) -> None:
    """Write ``payload`` to ``path`` whole: through a file beside it, then renamed."""
    partial = path.with_name(path.name + ".part")
    partial.write_text(json.dumps(payload, indent=2) + "\n")
    partial.replace(path)


def play_suite(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """The ``suite`` mode: each chosen setting in turn, the file written after each, so
    that the same command run again goes on where it stopped."""
    if not args.suite or not args.out:
        parser.error("suite needs --suite NAME and --out FILE (it resumes from FILE)")
    try:
        suite = get_suite(args.suite)
        chosen = parse_settings(args.settings, suite)
    except (CvtscError, ValueError) as exc:
        parser.error(str(exc).splitlines()[0])
    identity = run_identity(args, suite=suite.id)
    try:
        results = resumed_rows(args.out, identity)
    except ValueError as exc:
        parser.error(str(exc))
    rows, settings = board_rows(args.board), {k: str(v) for k, v in vars(args).items()}
    for rate, demand in not_played(chosen, results):
        row = suite_setting(suite, rate, demand, args.agent, args.controller, args.agent_option,
                            args.workers, rows)  # fmt: skip
        results.append(row)
        _write_json(args.out, {"identity": identity, "settings": settings, "results": results})
        tried = row[args.controller]["travel_time_mean"]
        verdict = {None: "no target", True: "holds", False: "does not hold"}[row["holds"]]
        print(f"{suite.id} {rate:g} {demand}: {args.controller} {tried:.1f} s, bound "
              f"{_fmt(row['bound'])} ({row['target']}): {verdict}", flush=True)  # fmt: skip
    print("\n".join(suite_table(results)))


if __name__ == "__main__":
    main()
