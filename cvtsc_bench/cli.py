"""``cvtsc-bench``: run controllers on scenarios and inspect scenarios.

Errors in the user's input print one line on stderr and exit non-zero (2); ``--debug`` shows
the traceback instead.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any, NoReturn

from cvtsc_bench.errors import CvtscError


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (no usage block)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _cav_rate(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"CAV rate must be a number in [0, 1], got {text!r}"
        ) from None
    if not 0.0 <= value <= 1.0 or math.isnan(value):
        raise argparse.ArgumentTypeError(f"CAV rate must be in [0, 1], got {text}")
    return value


def add_controller_options(parser: argparse.ArgumentParser, flag: str, help: str) -> None:
    """A repeatable ``FLAG KEY=VALUE`` option collecting (key, value) pairs for a controller
    (``cvtsc-bench run --controller-option``, the experiments' ``--agent-option``)."""
    parser.add_argument(flag, type=parse_controller_option, action="append", default=[],
                        metavar="KEY=VALUE", help=help)  # fmt: skip


def parse_controller_option(text: str) -> tuple[str, Any]:
    """``KEY=VALUE`` -> (key, value); the value read as an int, a float, or else a string."""
    key, sep, raw = text.partition("=")
    if not sep or not key.isidentifier():
        raise argparse.ArgumentTypeError(
            f"controller option must look like KEY=VALUE, got {text!r}"
        )
    for kind in (int, float):
        try:
            return key, kind(raw)
        except ValueError:
            pass
    return key, raw


EPISODE_SUMO_OPTIONS = frozenset({
    "n", "net-file", "r", "route-files", "c", "configuration-file", "seed", "b", "begin", "e",
    "end", "statistic-output", "collision-output", "no-step-log", "no-warnings", "start",
    "quit-on-end",
})  # fmt: skip
"""SUMO options each episode sets itself (files, seed, timing, records, the GUI's start);
beside them every scenario's ``PINNED_SUMO_OPTIONS``."""


def _sumo_option(text: str) -> tuple[str, str]:
    """``NAME=VALUE`` -> ("--NAME", "VALUE") for SUMO, refusing what the env sets itself."""
    from cvtsc_bench.scenario import PINNED_SUMO_OPTIONS

    name, sep, value = text.partition("=")
    name = name.lstrip("-")
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError(
            f"a SUMO option looks like NAME=VALUE (e.g. time-to-impatience=0), got {text!r}"
        )
    pinned = {option.lstrip("-") for option in PINNED_SUMO_OPTIONS[::2]}
    if name in EPISODE_SUMO_OPTIONS or name in pinned:
        raise argparse.ArgumentTypeError(f"SUMO's --{name} is set by the env itself")
    return f"--{name}", value


def check_sumo_options(scenario_options: tuple[str, ...], options: tuple[str, ...]) -> None:
    """Fail in one line, before any episode, on an option name SUMO does not know or one the
    scenario sets already."""
    if not options:
        return
    from cvtsc_bench.sim import sumo_option_pairs

    own = sumo_option_pairs(scenario_options)
    for name in options[::2]:
        if name in own:
            raise CvtscError(f"the scenario sets SUMO's {name} itself (to {own[name]}), "
                             "and its results are tied to that value")  # fmt: skip
    from cvtsc_bench.sumo_home import ensure_sumo_home, sumo_binary

    ensure_sumo_home()
    command = [sumo_binary(), *scenario_options, *options, "--version"]
    done = subprocess.run(command, capture_output=True, text=True)
    errors = [line for line in (done.stdout + done.stderr).splitlines()
              if line.strip() and not line.strip().startswith("Possible synonym")]  # fmt: skip
    if done.returncode != 0 or (errors and errors[0].startswith("Error")):
        detail = " ".join(line.strip() for line in errors[:2])
        raise CvtscError(f"SUMO refuses the --sumo-option given: {detail}")


def _positive(kind: type) -> Any:
    """An argparse type: a positive ``int`` or ``float``."""
    noun = "integer" if kind is int else "number"

    def parse(text: str) -> Any:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a positive {noun}, got {text!r}") from None
        if not value > 0:
            raise argparse.ArgumentTypeError(f"expected a positive {noun}, got {text}")
        return value

    return parse


_positive_int = _positive(int)
_positive_float = _positive(float)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="cvtsc-bench",
        description="Courteous virtual traffic signals: a SUMO benchmark for mixed traffic.",
    )
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser("run", help="run a controller on a scenario for some episodes")
    where = run.add_mutually_exclusive_group(required=True)
    where.add_argument(
        "--scenario",
        help="shipped scenario id or name (t3, tulla, corridor), or a generated net "
        "(random-junction:SEED, random-grid:SEED)",
    )
    where.add_argument("--net", type=Path, help="your own SUMO .net.xml")
    run.add_argument("--routes", type=Path, help="route file for --net (default: generated)")
    run.add_argument(
        "--cav-types",
        default="cav",
        help="comma-separated vTypes that are CAVs in --routes (default: cav)",
    )
    run.add_argument("--controller", default="rs", help="name, module:Class or file.py:Class")
    add_controller_options(
        run, "--controller-option",
        "keyword argument for the controller (repeatable), e.g. agent_file=runs/x/best.pt",
    )  # fmt: skip
    run.add_argument(
        "--cav-rate", type=_cav_rate, default=None, help="share of CAVs in [0, 1] (default 0.5)"
    )
    run.add_argument(
        "--demand", help="flow range in v/h (1000-2000), 'train', or counts (morning|afternoon)"
    )
    run.add_argument("--episodes", type=_positive_int, default=5)
    run.add_argument("--duration", type=_positive_float, help="episode length in s")
    run.add_argument("--seed", type=int, default=0, help="seed of episode 0 (episode i: seed+i)")
    run.add_argument("--workers", type=_positive_int, default=1, help="worker processes")
    run.add_argument(
        "--sumo-option",
        type=_sumo_option,
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="an extra SUMO option for every episode (repeatable), e.g. time-to-impatience=0; "
        "recorded with the results",
    )
    run.add_argument("--out", type=Path, help="folder for route files and CSVs")
    run.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    run.add_argument("--gui", action="store_true", help="watch the run in sumo-gui")
    run.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    run.set_defaults(func=_cmd_run)

    train = sub.add_parser("train", help="train a learned controller (PPO)")
    train.add_argument("--scenario", help="scenario id or name (default: from --config)")
    train.add_argument(
        "--controller",
        choices=["cvtsc", "tl", *UNIVERSAL_RECIPES],
        help="what to learn (cvtsc-universal, tl-universal: their shipped recipes, "
        "layout-free, over a mixture)",
    )
    train.add_argument("--net", type=Path, help="train on this SUMO net instead of a scenario")
    train.add_argument("--cav-rate", type=_cav_rate, help="CAV share of the training traffic")
    train.add_argument("--config", type=Path, help="TOML training config (TrainConfig fields)")
    train.add_argument("--steps", type=_positive_int, help="simulated seconds to train for")
    train.add_argument("--workers", type=_positive_int, help="rollout worker processes")
    train.add_argument("--seed", type=int, help="training seed")
    train.add_argument("--out", type=Path, help="run folder (default runs/SCENARIO-...)")
    train.add_argument("--resume", type=Path, help="continue the run in this folder")
    train.add_argument(
        "--ray", metavar="ADDRESS", help="rollouts on a Ray cluster ('local': start one)"
    )
    train.add_argument(
        "--no-return-scaling", action="store_true", help="ablation: train without eq. 4"
    )
    train.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    _config_flags(train)
    train.set_defaults(func=_cmd_train)

    ev = sub.add_parser("evaluate", help="evaluate a controller on a fixed, versioned suite")
    ev.add_argument("--controller", required=True, help="name, module:Class or file.py:Class")
    ev.add_argument("--suite", required=True, help="paper-t3, tulla-real, corridor or quick")
    ev.add_argument("--workers", type=_positive_int, default=1, help="worker processes")
    ev.add_argument("--ray", metavar="ADDRESS", help="run on a Ray cluster ('local': start one)")
    ev.add_argument("--out", type=Path, help="evaluation folder (default evaluations/SUITE/NAME)")
    ev.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    ev.set_defaults(func=_cmd_evaluate)

    sb = sub.add_parser("submit", help="evaluate a controller on a suite and add it to the board")
    sb.add_argument("--controller", required=True, help="name, module:Class or file.py:Class")
    sb.add_argument("--suite", required=True, help="paper-t3, tulla-real, corridor or quick")
    sb.add_argument("--name", required=True, help="the name shown on the leaderboard")
    sb.add_argument(
        "--leaderboard", type=Path, help="CSV file (default leaderboard/leaderboard.csv)"
    )
    sb.add_argument("--workers", type=_positive_int, default=1, help="worker processes")
    sb.add_argument("--ray", metavar="ADDRESS", help="run on a Ray cluster ('local': start one)")
    sb.add_argument("--replace", action="store_true", help="replace an existing entry")
    sb.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    sb.set_defaults(func=_cmd_submit)

    lb = sub.add_parser("leaderboard", help="print, rebuild or render the leaderboard")
    lb.add_argument("--suite", help="only this suite")
    lb.add_argument("--cav-rate", type=_cav_rate, help="only this CAV rate")
    lb.add_argument(
        "--leaderboard", type=Path, help="CSV file (default leaderboard/leaderboard.csv)"
    )
    lb.add_argument("--rebuild", action="store_true", help="regenerate the CSV from the evidence")
    lb.add_argument("--html", type=Path, help="write a static page with plots into this folder")
    lb.set_defaults(func=_cmd_leaderboard)

    scen = sub.add_parser("scenarios", help="list scenarios, or show one")
    scen.add_argument("action", nargs="?", choices=["list", "show"], default="list")
    scen.add_argument("name", nargs="?", help="scenario to show")
    scen.add_argument("--net", type=Path, help="show a SUMO .net.xml instead")
    scen.add_argument(
        "--all", action="store_true", help="list every route and agent of a large net"
    )
    scen.set_defaults(func=_cmd_scenarios)
    return parser


def _exit_on_sigterm(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt  # unwinds like Ctrl-C: worker pools shut down, files stay whole


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _exit_on_sigterm)
    try:
        return int(args.func(args) or 0)
    except CvtscError as exc:
        if args.debug:
            raise
        print(f"cvtsc-bench: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115
        return 0
    except KeyboardInterrupt:
        what = (
            "the run folder keeps its last checkpoint"
            if args.command == "train"
            else ("no results written")
        )
        print(f"cvtsc-bench: interrupted; {what}", file=sys.stderr)
        return 130


def _scenario_from_args(args: argparse.Namespace) -> Any:
    from cvtsc_bench.scenario import custom_scenario, get_scenario

    if args.net is not None:
        types = tuple(t.strip() for t in args.cav_types.split(",") if t.strip())
        return custom_scenario(args.net, args.routes, cav_types=types)
    if args.routes is not None:
        raise CvtscError("--routes goes with --net (shipped scenarios generate their demand)")
    return get_scenario(args.scenario)


def _cmd_run(args: argparse.Namespace) -> int:
    from cvtsc_bench.runner import RunConfig, result_json, run, write_outputs

    if args.gui:
        from cvtsc_bench.sumo_home import check_gui_possible

        check_gui_possible()
    scenario = _scenario_from_args(args)
    cav_rate = args.cav_rate
    if cav_rate is None and scenario.route_file is None:
        cav_rate = 0.5
    spec = scenario.parse_demand(args.demand)  # validate before starting any worker
    sumo_options = tuple(part for option in args.sumo_option for part in option)
    check_sumo_options(scenario.sumo_options, sumo_options)
    if spec.kind != "counts" and spec.high <= 0 and scenario.route_file is None:
        raise CvtscError(f"demand {spec.label} v/h generates no vehicle: give a flow above 0")
    config = RunConfig(
        scenario=scenario,
        controller=args.controller,
        cav_rate=cav_rate,
        demand=spec.label if args.demand else None,
        episodes=args.episodes,
        duration=args.duration,
        seed=args.seed,
        workers=1 if args.gui else args.workers,
        gui=args.gui,
        controller_options=tuple(args.controller_option),
        sumo_options=sumo_options,
    )
    result = run(config, progress=not (args.no_progress or args.json))
    for note in result.notes:
        print(note, file=sys.stderr)
    if args.out is not None:
        write_outputs(result, args.out)
    if args.json:
        print(json.dumps(result_json(result), default=_json_default, allow_nan=False))
    else:
        print(format_table(result))
        if args.out is not None:
            print(f"results written to {args.out}")
    return 0


UNIVERSAL_RECIPES = ("cvtsc-universal", "tl-universal")
"""Layout-free agents ``train --controller NAME`` trains by their shipped recipe."""

HAND_WRITTEN_FLAGS = ("scenario", "controller", "cav_rate", "total_steps", "workers", "seed",
                      "return_scaling")  # fmt: skip
"""TrainConfig fields with a flag of their own above; every other field gets ``--FIELD``."""


def _config_flags(train: argparse.ArgumentParser) -> None:
    """A ``--field-name`` flag per TrainConfig field, documented by the field's docstring."""
    from dataclasses import fields

    from cvtsc_bench.learn.config import TrainConfig, field_docs

    docs = field_docs()
    group = train.add_argument_group("training settings (TrainConfig fields; override --config)")
    for f in fields(TrainConfig):
        if f.name in HAND_WRITTEN_FLAGS:
            continue
        flag, default = "--" + f.name.replace("_", "-"), f.default
        kwargs: dict[str, Any] = {
            "dest": f"config_{f.name}", "help": docs.get(f.name, ""), "metavar": f.name.upper(),
        }  # fmt: skip
        if isinstance(default, bool):
            kwargs["action"] = argparse.BooleanOptionalAction
        elif isinstance(default, tuple):
            kwargs.update(nargs="+", type=int if f.name == "hidden" else float)
        else:
            kwargs["type"] = type(default)
        group.add_argument(flag, **kwargs)


def _cmd_train(args: argparse.Namespace) -> int:
    from cvtsc_bench.learn.config import TrainConfig
    from cvtsc_bench.learn.rollout import episode_scenario
    from cvtsc_bench.learn.trainer import Trainer

    universal = args.controller in UNIVERSAL_RECIPES
    if args.net is not None and args.scenario:
        raise CvtscError("give --scenario or --net, not both")
    overrides = {
        "scenario": str(args.net) if args.net is not None else args.scenario,
        "controller": None if universal else args.controller,
        "cav_rate": args.cav_rate,
        "total_steps": args.steps,
        "workers": args.workers,
        "seed": args.seed,
        "return_scaling": False if args.no_return_scaling else None,
        **{
            key.removeprefix("config_"): tuple(v) if isinstance(v, list) else v
            for key, v in vars(args).items()
            if key.startswith("config_") and v is not None
        },
    }
    if args.net is not None and args.config is None and args.resume is None:
        _fine_tune_universal_by_default(args, overrides)
    if args.resume is not None:
        trainer = Trainer.resume(args.resume, **_resume_overrides(args, overrides))
    else:
        recipe = args.config
        if recipe is None and universal:
            from cvtsc_bench import shipped

            recipe = shipped.agents_folder() / "universal" / f"{args.controller}.toml"
        if recipe is not None:
            config = TrainConfig.from_toml(recipe, **overrides)
        else:
            config = TrainConfig(**{k: v for k, v in overrides.items() if v is not None})
        episode_scenario(config, 0)  # one clear line for an unknown scenario
        out = args.out or Path("runs") / (
            f"{Path(config.scenario).name.split('.')[0]}-{config.controller}"
            f"{'-tokens' if config.observation == 'tokens' else ''}"
            f"-p{round(100 * config.cav_rate)}"
            f"{'' if config.return_scaling else '-nors'}-s{config.seed}"
        )
        if (out / "checkpoint.pt").exists():
            raise CvtscError(f"{out} already holds a run: use --resume {out} or another --out")
        trainer = Trainer(config, out)
    final = trainer.train(progress=not args.no_progress, ray_address=args.ray)
    print(f"trained {trainer.config.scenario} {trainer.config.controller}: {final}")
    return 0


FIXED_ON_RESUME = ("scenario", "controller", "observation", "token_width", "hidden")
"""TrainConfig fields a resumed run keeps: what it trains on and the networks' shape."""


def _resume_overrides(args: argparse.Namespace, overrides: dict) -> dict:
    """The settings given beside ``--resume`` (e.g. ``--steps``, ``--dagger-iterations``),
    which the resumed run takes; one line for those it cannot change."""
    if args.config is not None:
        raise CvtscError("--config starts a run; --resume continues one with its own config")
    given = {k: v for k, v in overrides.items() if v is not None}
    fixed = [k for k in FIXED_ON_RESUME if k in given]
    if fixed:
        flags = ", ".join("--" + ("net or --scenario" if k == "scenario" else k.replace("_", "-"))
                          for k in fixed)  # fmt: skip
        raise CvtscError(f"a resumed run keeps its {flags}: start a new run to change it")
    return given


def _fine_tune_universal_by_default(args: argparse.Namespace, overrides: dict) -> None:
    """``train --net FILE`` starts from the shipped layout-free policy (cvtsc-universal, or
    tl-universal for ``--controller tl``: token observation, its width) unless the user
    picked an observation or a warm start."""
    from cvtsc_bench.baselines.cvtsc import UNIVERSAL_OF, universal_weights
    from cvtsc_bench.learn.policy import AgentFile

    name = UNIVERSAL_OF[args.controller or "cvtsc"]  # no --controller: cvtsc, the default
    weights = universal_weights(name)
    if weights is None:
        return
    if overrides.get("observation") is not None or overrides.get("init_policy") is not None:
        return
    width = AgentFile.load(weights).policy.shape[0]
    overrides.update(observation="tokens", init_policy=str(weights), token_width=width)
    print(f"fine-tuning {name} on {args.net} (--observation slots trains a slot policy "
          "from scratch)", file=sys.stderr)  # fmt: skip


def _label(spec: str) -> str:
    """The results-table name of a controller spec (its registered name or class name)."""
    from cvtsc_bench.controllers import controller_label, load_controller

    return controller_label(spec, load_controller(spec))


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from cvtsc_bench.evaluate import Evaluation, format_tables
    from cvtsc_bench.suite import get_suite

    suite = get_suite(args.suite)
    out = args.out or Path("evaluations") / suite.id / _label(args.controller)
    evaluation = Evaluation(suite, args.controller, out)
    summary = evaluation.run(
        workers=args.workers, progress=not args.no_progress, ray_address=args.ray
    )
    print(format_tables(suite, evaluation.label, summary))
    failures = evaluation.failures()
    if failures:
        for line in failures[:5]:
            print(f"failed: {line}", file=sys.stderr)
        print(
            f"cvtsc-bench: error: {len(failures)} episode(s) failed; see {out}/episodes/*/"
            "*.error.json (rerun to retry them)",
            file=sys.stderr,
        )
        return 1
    print(f"evidence in {out}")
    return 0


def _board_paths(args: argparse.Namespace) -> tuple[Path, Path]:
    """The board's folder and CSV: ``--leaderboard``, the working tree's, or ./leaderboard."""
    from cvtsc_bench.leaderboard import working_tree_board

    if args.leaderboard is not None:
        return args.leaderboard.parent, args.leaderboard
    root = working_tree_board()
    if root is None:
        root = Path("leaderboard")
        print(
            f"cvtsc-bench: no cvtsc-bench working tree here: the board is {root.resolve()}/ "
            "(choose another with --leaderboard FILE)",
            file=sys.stderr,
        )
    return root, root / "leaderboard.csv"


def _cmd_submit(args: argparse.Namespace) -> int:
    from cvtsc_bench.evaluate import Evaluation, format_tables
    from cvtsc_bench.leaderboard import format_ranking, submit, verify
    from cvtsc_bench.suite import get_suite

    root, csv_path = _board_paths(args)
    verify(root, csv_path)  # refuse a damaged board before spending time on episodes
    suite = get_suite(args.suite)
    folder = Path("evaluations") / suite.id / _label(args.controller)
    evaluation = Evaluation(suite, args.controller, folder)
    summary = evaluation.run(
        workers=args.workers, progress=not args.no_progress, ray_address=args.ray
    )
    print(format_tables(suite, evaluation.label, summary))
    rows = submit(evaluation, args.name, root, csv_path, replace=args.replace)
    print(format_ranking(rows, suite.id, None))
    print(f"added {args.name!r} to {csv_path}")
    crashes = sum(int(r["collisions"]) for r in rows if r["name"] == args.name)
    if crashes:
        warning = (f"warning: {args.name!r} had {crashes} collision(s) on {suite.id}; each row "
                   "with one ranks below every collision-free row of its setting")  # fmt: skip
        print(warning, file=sys.stderr)
    return 0


def _cmd_leaderboard(args: argparse.Namespace) -> int:
    from cvtsc_bench.leaderboard import build_rows, format_ranking, verify, write_csv

    root, csv_path = _board_paths(args)
    if not args.rebuild and not csv_path.is_file():
        raise CvtscError(
            f"no leaderboard at {csv_path.resolve()}: run in a clone of cvtsc-bench, pass "
            "--leaderboard FILE, or add rows with `cvtsc-bench submit`"
        )
    if args.rebuild:
        rows = write_csv(root, csv_path)
        print(f"rebuilt {csv_path} from {root / 'results'}: {len(rows)} rows")
    else:
        verify(root, csv_path)
        rows = build_rows(root)
    if args.html is not None:
        from cvtsc_bench.report import write_html

        print(f"wrote {write_html(rows, args.html)}")
    print(format_ranking(rows, args.suite, args.cav_rate))
    return 0


def _json_default(value: Any) -> Any:
    return str(value)


def _pct(x: float) -> str:
    return "-" if x != x else f"{100 * x:.1f}%"


def _sec(x: float) -> str:
    return "-" if x != x else f"{x:.1f}"


SHOWN_JUNCTIONS = 10


def format_table(result: Any) -> str:
    """A plain-text results table: overall, per group, per intersection."""
    from cvtsc_bench.runner import result_duration

    s = result.summary
    c = result.config
    head = (
        f"{c.scenario.id}  controller={result.controller_name}  cav_rate="
        f"{'route file' if c.cav_rate is None else f'{c.cav_rate:g}'}  "
        f"demand={result.episodes[0].demand}  episodes={len(result.episodes)}  "
        f"duration={result_duration(result):g}s  seeds={c.seed}..{c.seed + c.episodes - 1}"
    )
    rows = [("all vehicles", s)]
    names = {"main_hv": "main-road HV", "main_cav": "main-road CAV", "side": "side road"}
    rows += [(names[g], s["groups"][g]) for g in names]
    junctions = list(s.get("intersections", {}).items())
    if len(junctions) > SHOWN_JUNCTIONS:  # a large net: the busiest ones (--out has them all)
        junctions = sorted(junctions, key=lambda item: -item[1]["due"])[:SHOWN_JUNCTIONS]
    rows += [(f"junction {j}", f) for j, f in junctions]
    header = (
        f"{'':16}{'due':>8}{'through':>9}{'TT mean':>9}{'TT std':>8}"
        f"{'rel mean':>9}{'rel std':>8}{'median':>8}{'q1':>7}{'q3':>7}"
    )
    lines = [head, header]
    hidden = len(s.get("intersections", {})) - len(junctions)
    for label, f in rows:
        lines.append(
            f"{label:16}{f['due']:>8}{_pct(f['throughput']):>9}{_sec(f['travel_time_mean']):>9}"
            f"{_sec(f['travel_time_std']):>8}{_sec(f['released_travel_time_mean']):>9}"
            f"{_sec(f['released_travel_time_std']):>8}{_sec(f['released_travel_time_median']):>8}"
            f"{_sec(f['released_travel_time_q1']):>7}{_sec(f['released_travel_time_q3']):>7}"
        )
    if hidden > 0:
        lines.append(
            f"... and {hidden} more junctions (the {SHOWN_JUNCTIONS} with most vehicles shown; "
            "--out writes them all to vehicles.csv, --json lists them)"
        )
    lines.append(
        f"vehicles {s['vehicles']}  arrived {s['arrived']}  trip time "
        f"{_sec(s['trip_time_mean'])} ± {_sec(s['trip_time_std'])} s  collisions {s['collisions']}"
        f"  teleports {s['teleports']}  emergency brakes {s['emergency_brakes']}"
    )
    from cvtsc_bench.runner import collisions_by_junction

    for junction, found in collisions_by_junction(result).items():
        when = ", ".join(f"ep {c['episode']} t={c['time']:g}s" for c in found[:5])
        more = f", ... {len(found) - 5} more" if len(found) > 5 else ""
        lines.append(f"collisions at junction {junction}: {len(found)} ({when}{more})")
    lines.append(f"SUMO {result.sumo_version}; options: {' '.join(result.sumo_options)}")
    return "\n".join(lines)


def _cmd_scenarios(args: argparse.Namespace) -> int:
    from cvtsc_bench.scenario import custom_scenario, get_scenario, shipped_scenarios

    if args.action == "list" and args.net is None:
        print(f"{'id':14}{'agents':>7}{'routes':>7}  title")
        for sid, scenario in shipped_scenarios().items():
            net = scenario.network()
            print(f"{sid:14}{len(net.intersections):>7}{len(net.routes):>7}  {scenario.title}")
        print("generated, a net per seed: random-junction:SEED (1-3 junctions on a road, "
              "v2; v1: turn pockets built as first published, v0: also without the "
              "clearances), random-grid:SEED (4 or 6 in a grid); seeds from 1000000 on held "
              "out")  # fmt: skip
        return 0
    if args.net is not None:
        scenario = custom_scenario(args.net)
    elif args.name:
        scenario = get_scenario(args.name)
    else:
        raise CvtscError("scenarios show needs a NAME or --net FILE")
    print(describe_scenario(scenario, everything=args.all))
    return 0


SHOWN_ROUTES = 12
SHOWN_AGENTS = 3


def describe_scenario(scenario: Any, everything: bool = False) -> str:
    """Agents, movements with priorities, action sets and observation size of a scenario,
    and the phases of the net's own traffic lights where it has some.

    A large net is summarised (counts, the first routes and agents) unless ``everything``.
    """
    try:
        courtesy = scenario.network()
    except CvtscError:
        if not scenario.own_lights:
            raise
        courtesy = None  # a lights-only net: nothing for courtesy control, its lights below
    lights = scenario.signals_network("static") if scenario.own_lights else None
    net = courtesy or lights
    lines = [f"{scenario.id}: {scenario.title}", f"net: {scenario.net_file}"]
    lines.append(
        f"zone {scenario.zone_range:g} m; demand default {scenario.default_demand}; "
        f"episodes train {scenario.train_duration:g} s, test {scenario.test_duration:g} s"
    )
    names = [r.name for r in net.routes]
    shown = names if everything else names[:SHOWN_ROUTES]
    more = f", ... {len(names) - len(shown)} more (--all lists them)" if shown != names else ""
    lines.append(f"routes ({len(names)}): {', '.join(shown)}{more}")
    if courtesy is None:
        lines.append("courtesy agents: none (no priority junction with a yielding connection)")
    else:
        lines += _courtesy_agents(courtesy.intersections, everything)
    if lights is not None:
        lines += _light_agents(lights.intersections, everything)
    lines += _unwatched_merges(scenario.run_net_file(), everything)
    return "\n".join(lines)


def _unwatched_merges(net_file: Path, everything: bool) -> list[str]:
    """The line on merges SUMO's junction model leaves unwatched (``junction_model``)."""
    from cvtsc_bench.junction_model import merges_by_junction, unwatched_merges

    merges = unwatched_merges(net_file)
    if not merges:
        return []
    counts = [f"{j} ({n})" for j, n in merges_by_junction(merges).items()]
    shown = counts if everything else counts[:SHOWN_AGENTS]
    more = f", ... {len(counts) - len(shown)} more junctions" if shown != counts else ""
    where = ", ".join(shown)
    return [f"SUMO's junction model: {len(merges)} merges no internal junction watches, "
            f"where vehicles past their waiting points can meet: {where}{more}"]  # fmt: skip


def _shown(agents: tuple, everything: bool, what: str) -> tuple[tuple, list[str]]:
    """The agents to list and, where some are left out, the line that says so."""
    kept = agents if everything else agents[:SHOWN_AGENTS]
    if len(kept) == len(agents):
        return kept, []
    return kept, [f"{what} ({len(agents)}): the first {len(kept)} below (--all shows every one)"]


def _courtesy_agents(agents: tuple, everything: bool) -> list[str]:
    from cvtsc_bench.env import FEATURES

    kept, lines = _shown(agents, everything, "agents")
    for inter in kept:
        slots = sum(s.capacity for s in inter.segments)
        n_feat = len(FEATURES) + len(inter.movements)
        lines.append(f"agent {inter.id}:")
        for m in inter.movements:
            road = "main road" if m.main_road else "side road"
            yields = ", ".join(inter.movements[i].name for i in sorted(m.yields_to))
            rule = f"yields to {yields}" if yields else "priority"
            lines.append(f"  movement {m.index} {m.name:10} {road:10} {rule}")
        for k, name in enumerate(inter.action_names()):
            lines.append(f"  action {k}: halt CAVs on {name}")
        lines.append(
            f"  observation: {len(inter.segments)} lane segments, {slots} slots x {n_feat} "
            f"features = {slots * n_feat}"
        )
    return lines


def _light_agents(agents: tuple, everything: bool) -> list[str]:
    """The net's own traffic lights: each light's green phases (its program's greens)."""
    kept, lines = _shown(agents, everything, "traffic lights")
    for inter in kept:
        lines.append(f"traffic light {inter.tls_id or inter.id} (junction {inter.id}):")
        for k, phase in enumerate(inter.signal_phases):
            green = ", ".join(inter.movements[i].name for i in sorted(phase)) or "nothing"
            lines.append(f"  phase {k}: green for {green}")
    return lines


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
