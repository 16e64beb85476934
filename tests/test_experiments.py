"""The experiments/ scripts that judge targets read their inputs as documented."""

from __future__ import annotations

import csv
import importlib
import itertools
import json
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario
from cvtsc_bench.sumo_home import resolve_net_path

ROOT = Path(__file__).resolve().parents[1]
TARGETS_SCRIPT = str(ROOT / "experiments" / "universal_targets.py")
SHIPPED_UNIVERSAL_RUN = str(ROOT / "training" / "universal-s20" / "best.pt")
"""the run whose weights ship as cvtsc-universal (its best.pt)"""


def _experiment(name: str) -> ModuleType:
    """The script ``experiments/NAME.py`` as a module (its folder on the path while it
    imports, as when it runs)."""
    sys.path.insert(0, str(ROOT / "experiments"))
    try:
        return importlib.import_module(name)
    finally:
        sys.path.remove(str(ROOT / "experiments"))


def _refuses_in_one_line(script: str, arguments: list[str], says: str) -> None:
    """``experiments/SCRIPT`` with ``arguments`` exits with 2, its last line saying ``says``."""
    done = subprocess.run([sys.executable, str(ROOT / "experiments" / script), *arguments],
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 2 and says in done.stderr.splitlines()[-1], arguments


def test_universal_targets_judge_the_boards_rows(tmp_path: Path) -> None:
    rows = [  # (suite, rate, demand, name, score, collisions)
        ("paper-t3-v0", 0.5, "0-1000", "rs", 25.0, 0),
        ("paper-t3-v0", 0.5, "0-1000", "cvtsc-universal", 25.4, 0),  # within rs + 2 %
        ("paper-t3-v0", 0.5, "500-1500", "cvtsc-universal", 39.0, 0),  # no target there
        ("paper-t3-v0", 0.5, "1000-2000", "cvtsc", 40.0, 0),
        ("paper-t3-v0", 0.5, "1000-2000", "cvtsc-universal", 45.0, 0),  # over 1.1 x
        ("corridor-v0", 0.5, "500-1500", "cvtsc", 30.0, 0),
        ("corridor-v0", 0.5, "500-1500", "cvtsc-universal", 20.0, 1),  # better, but collides
        ("corridor-v0", 0.7, "500-1500", "cvtsc", 30.0, 0),
        ("corridor-v0", 0.3, "500-1500", "cvtsc-universal", 20.0, 0),  # its bound has no row
    ]
    board = tmp_path / "board.csv"
    with open(board, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["suite", "cav_rate", "demand", "name", "score", "collisions"])
        writer.writerows(rows)
    done = subprocess.run(
        [sys.executable, str(ROOT / "experiments" / "universal_targets.py"), "board",
         "--board", str(board)],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    cells = [line.strip("| ").split(" | ") for line in done.stdout.splitlines()[2:]]
    verdicts = {cell[0]: cell[4] for cell in cells}
    rivals = {cell[0]: cell[5:] for cell in cells}  # courteous and rs beside the agent
    assert rivals["paper-t3-v0 0.5 0-1000"] == ["-", "25.0"]
    assert verdicts == {
        "corridor-v0 0.3 500-1500": "no row yet",
        "corridor-v0 0.5 500-1500": "**does not hold**",
        "corridor-v0 0.7 500-1500": "no row yet",
        "paper-t3-v0 0.5 0-1000": "holds",
        "paper-t3-v0 0.5 500-1500": "-",
        "paper-t3-v0 0.5 1000-2000": "**does not hold**",
    }


def test_zero_shot_ratios_take_each_controller_by_name() -> None:
    ratios = _experiment("universal_zero_shot").ratios
    row = {"rs": {"travel_time_mean": 150.0}, "courteous": {"travel_time_mean": 50.0},
           "cvtsc-universal": {"travel_time_mean": 60.0}}  # fmt: skip
    assert ratios(row) == {"vs_courteous": 1.2, "vs_rs": 0.4}


def test_a_saved_zero_shot_run_prints_as_a_table_with_the_bounds_counted(tmp_path: Path) -> None:
    def row(net: str, signs: float, rule: float, agent: float) -> dict:
        times = {"rs": signs, "courteous": rule, "cvtsc-universal": agent}
        row = {name: {"travel_time_mean": t, "collisions": 0} for name, t in times.items()}
        return {"net": net, **row, "vs_courteous": agent / rule, "vs_rs": agent / signs}

    saved = tmp_path / "run.json"
    saved.write_text(json.dumps({"settings": {}, "results": [
        row("random-junction-v0:1000000", 100.0, 50.0, 30.0),  # both bounds
        row("custom:four-way-2lane-v1", 100.0, 50.0, 60.0),  # neither
    ]}))  # fmt: skip
    done = subprocess.run(
        [sys.executable, str(ROOT / "experiments" / "universal_zero_shot.py"), "--table",
         str(saved)],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    lines = done.stdout.splitlines()
    assert lines[2].startswith("| random junction 1000000 | 100.0 | 50.0 | 30.0 | **0.60** |")
    assert lines[3].startswith("| four-way, two-lane main road | 100.0 | 50.0 | 60.0 | 1.20 |")
    assert "at most 0.8x the rule on 1, at most 0.4x road signs on 1, both on 1" in lines[-1]


def test_the_zero_shot_study_refuses_a_missing_agent_in_one_line(tmp_path: Path) -> None:
    missing = subprocess.run(
        [sys.executable, str(ROOT / "experiments" / "universal_zero_shot.py"), "--agent",
         str(tmp_path / "none.pt"), "--generated", "1"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert missing.returncode != 0 and missing.stderr.strip().count("\n") == 0
    assert "none.pt not found" in missing.stderr  # before any episode runs


def test_saved_target_runs_print_as_the_readmes_tables(tmp_path: Path) -> None:
    def times(agent: float, pick: float, hits: int = 0) -> dict:
        return {"cvtsc-universal": {"travel_time_mean": agent, "collisions": hits},
                "cvtsc": {"travel_time_mean": pick, "collisions": 0},
                "holds": agent < pick and hits == 0}  # fmt: skip

    between = tmp_path / "between.json"
    between.write_text(json.dumps({"settings": {}, "results": [
        {"cav_rate": 0.2, "demand": "0-1000", **times(24.0, 25.0)},
        {"cav_rate": 0.2, "demand": "1000-2000", **times(30.0, 25.0)},
        {"cav_rate": 0.4, "demand": "0-1000", **times(20.0, 25.0, hits=1)},
    ]}))  # fmt: skip
    script = str(ROOT / "experiments" / "universal_targets.py")
    done = subprocess.run([sys.executable, script, "between-rates", "--table", str(between)],
                          capture_output=True, text=True, check=True)  # fmt: skip
    lines = done.stdout.splitlines()
    assert lines[2] == "| 20% | 24.0 / 25.0 | - | 30.0 / 25.0 | - | - |"
    assert lines[3] == "| 40% | 20.0 / 25.0 | - | - | - | - |"
    assert lines[-1] == "The target holds in 1 of 3 cells."
    planned = tmp_path / "planned.json"  # another controller on the agent: its row by its name
    planned.write_text(json.dumps({"settings": {"episodes": "4"}, "results": [
        {"cav_rate": 0.2, "demand": "0-1000", "controller": "lookahead", "holds": True,
         "lookahead": {"travel_time_mean": 23.0, "collisions": 0},
         "cvtsc": {"travel_time_mean": 25.0, "collisions": 0}},
    ]}))  # fmt: skip
    done = subprocess.run([sys.executable, script, "between-rates", "--table", str(planned)],
                          capture_output=True, text=True, check=True)  # fmt: skip
    assert done.stdout.splitlines()[2] == "| 20% | 23.0 / 25.0 | - | - | - | - |"
    picks = _experiment("universal_targets").earlier_picks(planned, 4)
    assert picks == {(0.2, "0-1000"): {"travel_time_mean": 25.0, "collisions": 0}}
    _refuses_in_one_line("universal_targets.py", ["between-rates", "--agent", "a.pt",
                         "--baselines", str(planned), "--episodes", "10"],
                         "played 4 episodes per cell, not 10")  # fmt: skip
    _refuses_in_one_line("universal_targets.py", ["between-rates", "--agent", "a.pt",
                         "--baselines", str(tmp_path)], "--baselines: cannot read")  # fmt: skip
    net = {n: {"trip_time_mean": t, "collisions": c, "wall_s": w}
           for n, t, c, w in (("rs", 60.0, 1, 5.0), ("courteous", 61.0, 0, 6.0),
                              ("cvtsc-universal", 59.0, 0, 9.0))}  # fmt: skip
    nets = tmp_path / "nets.json"
    nets.write_text(json.dumps({"results": [{"net": "tools/game/x/x.net.xml", **net,
                                             "holds": True}]}))  # fmt: skip
    done = subprocess.run([sys.executable, script, "real-nets", "--table", str(nets)],
                          capture_output=True, text=True, check=True)  # fmt: skip
    assert "| game/x | 60.0 | 61.0 | 59.0 | 1 / 0 / 0 | 5.0 / 9.0 |" in done.stdout
    assert done.stdout.splitlines()[-1] == "The target holds on 1 of 1 nets."
    broken = subprocess.run([sys.executable, script, "real-nets", "--table", str(tmp_path)],
                            capture_output=True, text=True)  # fmt: skip
    assert broken.returncode == 2 and "cannot read" in broken.stderr
    board = subprocess.run([sys.executable, script, "board", "--table", str(nets)],
                           capture_output=True, text=True)  # fmt: skip
    assert board.returncode == 2 and "--table is for between-rates" in board.stderr


def test_a_suite_is_played_on_its_own_episodes_and_resumes_where_it_stopped(
    tmp_path: Path,
) -> None:
    script, agent = TARGETS_SCRIPT, SHIPPED_UNIVERSAL_RUN
    board = tmp_path / "board.csv"
    with open(board, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["suite", "cav_rate", "demand", "name", "score", "collisions"])
        writer.writerow(["quick-v0", 0.5, "1000-2000", "cvtsc", 1e6, 0])  # a bound it meets
    out = tmp_path / "quick.json"
    common = ["suite", "--suite", "quick", "--agent", agent, "--board", str(board),
              "--workers", "1", "--out", str(out)]  # fmt: skip
    subprocess.run([sys.executable, script, *common, "--settings", "0.5:1000-2000"],
                   capture_output=True, text=True, check=True)  # fmt: skip
    (first,) = json.loads(out.read_text())["results"]
    assert first["holds"] is True and first["board"] == {"cvtsc": 1e6, "cvtsc-universal": None}
    # the suite's own episodes: its seeds and duration, as `cvtsc-bench evaluate` plays them
    scenario = get_scenario("t3-v0")
    config = RunConfig(scenario=scenario, controller="cvtsc-universal", cav_rate=0.5,
                       demand="1000-2000", episodes=2, duration=600.0, seed=400_000,
                       controller_options=(("agent_file", agent),))  # fmt: skip
    expected = run(config, progress=False).summary["travel_time_mean"]
    assert first["cvtsc-universal"]["travel_time_mean"] == expected
    payload = json.loads(out.read_text())
    payload["results"][0]["cvtsc-universal"]["travel_time_mean"] = 1.0  # a mark: kept, not rerun
    out.write_text(json.dumps(payload))
    done = subprocess.run([sys.executable, script, *common], capture_output=True, text=True,
                          check=True)  # fmt: skip
    rows = json.loads(out.read_text())["results"]
    assert [(r["demand"], r["cvtsc-universal"]["travel_time_mean"] == 1.0) for r in rows] == [
        ("1000-2000", True), ("2000-3000", False)]  # fmt: skip
    assert rows[1]["holds"] is None  # the board has no bound there
    assert done.stdout.splitlines()[-1] == "The target holds in 1 of 1 settings."
    _refuses_in_one_line("universal_targets.py", [*common, "--controller", "lookahead"],
                         "holds another run (another controller)")  # fmt: skip
    _refuses_in_one_line("universal_targets.py", [*common[:-1], str(tmp_path / "n.json"),
                         "--settings", "0.4:1000-2000"],
                         "'0.4:1000-2000' is not a setting of quick-v0")  # fmt: skip
    _refuses_in_one_line("universal_targets.py", ["suite", "--agent", agent],
                         "suite needs --suite NAME and --out FILE")  # fmt: skip
    assert not (tmp_path / "n.json").exists()


def test_between_rates_plays_the_cells_asked_for_and_resumes_where_it_stopped(
    tmp_path: Path,
) -> None:
    script, agent = TARGETS_SCRIPT, SHIPPED_UNIVERSAL_RUN
    out = tmp_path / "between.json"
    common = ["between-rates", "--agent", agent, "--episodes", "1", "--workers", "1",
              "--out", str(out)]  # fmt: skip
    subprocess.run([sys.executable, script, *common, "--cells", "0.2:0-1000"],
                   capture_output=True, text=True, check=True)  # fmt: skip
    payload = json.loads(out.read_text())
    assert [(r["cav_rate"], r["demand"]) for r in payload["results"]] == [(0.2, "0-1000")]
    payload["results"][0]["cvtsc-universal"]["travel_time_mean"] = 1.0  # a mark: kept
    out.write_text(json.dumps(payload))
    done = subprocess.run([sys.executable, script, *common, "--cells",
                           "0.2:0-1000,0.4:0-1000"],
                          capture_output=True, text=True, check=True)  # fmt: skip
    rows = json.loads(out.read_text())["results"]
    assert [(r["cav_rate"], r["cvtsc-universal"]["travel_time_mean"] == 1.0) for r in rows] == [
        (0.2, True), (0.4, False)]  # fmt: skip
    assert rows[0]["holds"] is True and "| 40% |" in done.stdout  # the table of both
    assert _experiment("universal_targets").earlier_picks(out, 1).keys() == {
        (0.2, "0-1000"), (0.4, "0-1000")}  # fmt: skip
    _refuses_in_one_line("universal_targets.py", [*common, "--episodes", "2"],
                         "holds another run (another episodes)")  # fmt: skip
    _refuses_in_one_line("universal_targets.py", [*common, "--cells", "0.5:0-1000"],
                         "'0.5:0-1000' is not a between-rates cell")  # fmt: skip
    older = tmp_path / "older.json"
    older.write_text(json.dumps({"settings": {}, "results": []}))
    _refuses_in_one_line("universal_targets.py", [*common[:-1], str(older)],
                         "cannot be resumed (no identity)")  # fmt: skip


def test_light_baselines_are_reused_only_from_a_run_of_the_same_settings(tmp_path: Path) -> None:
    lights = _experiment("lights_zero_shot")
    settings = dict.fromkeys(lights.SAME_SETTINGS, 1) | {"agent": "a.pt"}
    row = {"net": "n", "rs": {"travel_time_mean": 9.0}, "tl-universal": {"travel_time_mean": 1.0}}
    namesake = {"net": "n", "rs": {"travel_time_mean": 5.0}}  # another file of the same name
    earlier = tmp_path / "earlier.json"
    nets = [row, namesake]
    earlier.write_text(json.dumps({"settings": settings, "seed": lights.SEED, "nets": nets}))
    reused = lights.earlier_baselines(earlier, settings | {"agent": "b.pt"})
    assert reused == [{"net": "n", "rs": row["rs"]}, namesake]  # by position: each its own
    with pytest.raises(CvtscError, match="ran other settings: min_green"):
        lights.earlier_baselines(earlier, settings | {"min_green": 5.0})
    # a run from before the merge guard existed ran without it
    older = tmp_path / "older.json"
    before = {k: v for k, v in settings.items() if k != "merge_guard"}
    older.write_text(json.dumps({"settings": before, "seed": lights.SEED, "nets": nets}))
    assert lights.earlier_baselines(older, settings | {"merge_guard": False})
    with pytest.raises(CvtscError, match="ran other settings: merge_guard"):
        lights.earlier_baselines(older, settings | {"merge_guard": True})
    (guarded,) = lights.held_out_scenarios(0, "", merge_guard=True)[:1]
    assert guarded.merge_guard and guarded.light_clearance


def test_the_light_study_plays_the_generated_nets_of_the_family_asked_for() -> None:
    lights = _experiment("lights_zero_shot")
    default, newest = (lights.held_out_scenarios(1, "", family=f)[0] for f in
                       (lights.HELD_OUT_FAMILY, "random-junction-v3"))  # fmt: skip
    assert (default.id, newest.id) == ("random-junction-v1:1000000", "random-junction-v3:1000000")
    assert newest.net_file != default.net_file and newest.light_clearance


def test_the_board_replay_names_a_missing_entry_in_one_line() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "experiments" / "replay_board.py"), "--suite", "corridor-v1",
         "--controllers", "no-such-controller"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and "no committed episodes" in done.stderr


def test_every_experiment_config_reads_as_a_training_config() -> None:
    """A config whose field was renamed or dropped would fail only when someone reruns it."""
    from cvtsc_bench.learn.config import TrainConfig

    configs = sorted((ROOT / "experiments" / "configs").glob("*.toml"))
    assert len(configs) > 10
    for path in configs:
        config = TrainConfig.from_toml(path)
        assert config.total_steps > 0, path.name
        if config.init_policy.startswith("training/"):
            assert (ROOT / config.init_policy).is_file(), f"{path.name}: {config.init_policy}"


def test_spot_checks_refuse_a_missing_agent_file_in_one_line(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "experiments" / "spot_checks.py"), str(tmp_path / "no.pt")],
        capture_output=True, text=True,
    )  # fmt: skip
    assert done.returncode == 2
    assert done.stderr.splitlines()[-1].endswith(f"no such agent file: {tmp_path / 'no.pt'}")


def test_the_training_net_survey_refuses_bad_choices_in_one_line(tmp_path: Path) -> None:
    for extra, says in (
        (["--controllers", "rs,actuated"], "controllers are some of"),
        (["--family", "random-junction-v9"], "the family is one of"),
        (["--controllers", "rs", "--agent", "a.pt"], "are for cvtsc-universal"),
        (["--controllers", "rs", "--agent-option", "serve_after=30"], "are for cvtsc-universal"),
        (["--controllers", "rs", "--lookahead-option", "sees=zone"], "is for lookahead"),
        (["--turn-pockets", "--without-turn-pockets"], "not allowed with argument"),
        ([], "cvtsc-universal needs --agent FILE"),
    ):
        _refuses_in_one_line("survey_training_nets.py", extra, says)


def test_the_survey_counts_rows_with_only_the_rules() -> None:
    """--controllers rs,courteous: rows without the agent have no ratio to the rule."""
    survey_net = _experiment("survey_training_nets").survey_net
    row = survey_net(5, None, 0.5, "1000-2000", 120.0, "random-junction-v2", ("rs",))
    assert row["net"] == "random-junction-v2:5" and "vs_courteous" not in row
    assert set(row["rs"]) == {"travel_time_mean", "collisions"}


def test_the_survey_selects_nets_with_or_without_turn_pockets() -> None:
    from cvtsc_bench.generator import draw_layout

    select_nets = _experiment("survey_training_nets").select_nets
    seeds = range(40)
    with_pockets, without = select_nets(seeds, True), select_nets(seeds, False)
    assert with_pockets and without and sorted(with_pockets + without) == list(seeds)
    assert all(draw_layout(s).turn_pockets > 0 for s in with_pockets)
    assert select_nets(seeds, None) == list(seeds)


def _survey_row(net: int, rs: float, rule: float, agent: float, hits: int = 0) -> dict:
    """A survey's row for net ``net``: each controller's travel time, the rule's collisions."""

    def cell(time: float, collisions: int = 0) -> dict:
        return {"travel_time_mean": time, "collisions": collisions}

    return {"net": f"random-junction-v1:{net}", "rs": cell(rs), "courteous": cell(rule, hits),
            "cvtsc-universal": cell(agent)}  # fmt: skip


def test_compare_surveys_pairs_nets_and_counts_what_moved(tmp_path: Path) -> None:
    compare = _experiment("compare_surveys").compare
    earlier = (_survey_row(1, 100, 50, 40, hits=2), _survey_row(2, 100, 50, 60))
    before = {r["net"]: r for r in earlier}
    after = [_survey_row(1, 100, 25, 45), _survey_row(2, 100, 100, 30)]
    lines = compare(after, before)
    assert lines[0] == "2 nets"
    rule = next(line for line in lines if line.startswith("courteous:"))
    # 0.5x and 2x: a geometric mean of 1, one net slower and one faster; 0 collisions, from 2
    assert "1.000x the earlier" in rule and "slower on 1 nets and faster on 1" in rule
    assert "collisions 0 on 0 nets (earlier 2 on 1)" in rule
    # the agent against the earlier rule: 45/50 and 30/50; only the second within both bounds
    assert lines[-2].startswith("agent now: 0.735x") and lines[-2].endswith("road signs on 1")
    with pytest.raises(ValueError, match="no earlier row for random-junction-v1:3"):
        compare([_survey_row(3, 1, 1, 1)], before)
    agent = next(line for line in lines if line.startswith("cvtsc-universal:"))
    # 45/40 and 30/60 resampled: every draw lies between 0.5x and 1.125x
    low, high = (float(x) for x in agent.split("over nets: ")[1].split(")")[0].split("-"))
    assert 0.5 <= low < 0.75 < high <= 1.125


def test_compare_surveys_reads_several_files_on_each_side_and_counts_a_net_once(
    tmp_path: Path,
) -> None:
    module = _experiment("compare_surveys")
    paths = []
    for name, rows in (("a", [(1, 40), (2, 60)]), ("b", [(2, 60), (3, 50)])):
        path = tmp_path / f"{name}.json"
        results = [_survey_row(n, 100, 50, agent) for n, agent in rows]
        path.write_text(json.dumps({"results": results}))
        paths.append(str(path))
    assert module.main([*paths, "--before", *paths]) == 0
    assert len(module.rows_by_net([Path(p) for p in paths])) == 3


def test_compare_surveys_compares_another_controller_as_the_agent(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--agent lookahead``: the new side's planner rows against the earlier side's
    cvtsc-universal rows, its line named after it; a file without its rows is one line."""
    module = _experiment("compare_surveys")
    before, after = tmp_path / "before.json", tmp_path / "after.json"
    before.write_text(json.dumps({"results": [_survey_row(1, 100, 50, 40)]}))
    planned = _survey_row(1, 100, 50, 40)
    planned["lookahead"] = planned.pop("cvtsc-universal")
    planned["lookahead"]["travel_time_mean"] = 20.0
    after.write_text(json.dumps({"results": [planned]}))
    assert module.main([str(after), "--before", str(before), "--agent", "lookahead"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(line.startswith("lookahead: travel time 0.500x the earlier") for line in lines)
    assert any(line.startswith("agent now: 0.400x the earlier rule") for line in lines)
    assert module.main([str(after), "--before", str(before)]) == 0  # no agent compared
    assert not any("agent now" in line for line in capsys.readouterr().out.splitlines())
    assert module.main([str(before), "--before", str(before), "--agent", "lookahead"]) == 2
    assert "no lookahead row for random-junction-v1:1" in capsys.readouterr().err


def test_survey_by_layout_groups_each_net_under_each_feature() -> None:
    table = _experiment("survey_by_layout").table
    from cvtsc_bench.generator import draw_layout

    first = draw_layout(0).junctions
    other = next(s for s in range(1, 50) if draw_layout(s).junctions == first)
    lines = table([_survey_row(0, 100, 50, 25), _survey_row(other, 100, 50, 100)])
    (row,) = [line for line in lines if line.startswith(f"| junctions | {first} |")]
    cells = [c.strip() for c in row.strip("|").split("|")]
    # both nets in the group: agent / rule 0.5 and 2 (geometric mean 1), one above the rule
    assert cells[2:4] == ["2", "1.000"] and cells[-1] == "1"


def test_survey_by_layout_reads_a_held_out_study_without_its_hand_made_nets(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    hand_made = {**_survey_row(0, 100, 50, 25), "net": "custom:four-way-2lane-v2"}
    study = tmp_path / "held-out.json"
    study.write_text(json.dumps({"results": [_survey_row(0, 100, 50, 25), hand_made]}))
    assert _experiment("survey_by_layout").main([str(study)]) == 0
    (row,) = [line for line in capsys.readouterr().out.splitlines() if "| junctions |" in line]
    assert row.split("|")[3].strip() == "1"  # the generated net alone


def test_action_churn_refuses_bad_nets_and_a_missing_agent_in_one_line(tmp_path: Path) -> None:
    for extra, says in (
        (["--nets", "9,x", "--agent", "a.pt"], "nets are seeds like"),
        (["--nets", "1000000", "--agent", "a.pt"], "training nets lie in"),
        (["--nets", "9", "--agent", str(tmp_path / "no.pt")], "no such agent file"),
    ):
        _refuses_in_one_line("action_churn.py", extra, says)


def test_action_churn_counts_a_rule_that_halts_steadily() -> None:
    churn = _experiment("action_churn").churn
    changes, halting = churn(9, "courteous", None, 300.0)
    assert 0 < changes < 50 and 0 < halting <= 1  # it halts, and not every decision anew
    assert churn(9, "rs", None, 300.0) == (0.0, 0.0)  # road signs never halt or change


def test_action_churn_leads_are_the_greedy_agents_margins_over_its_previous_action() -> None:
    from cvtsc_bench.baselines.cvtsc import universal_weights

    leads: list[float] = []
    agent = universal_weights("cvtsc-universal")
    changes, _ = _experiment("action_churn").churn(9, "cvtsc-universal", agent, 300.0, leads)
    assert changes > 0 and leads and min(leads) >= 0  # it acts on its best logit


def test_internal_junction_width_refuses_a_width_that_is_no_vehicle_in_one_line(
    tmp_path: Path,
) -> None:
    out = tmp_path / "o"
    _refuses_in_one_line("internal_junction_width.py", ["--width", "0", "--out", str(out)],
                         "a vehicle width in m")  # fmt: skip
    assert not out.exists()


def test_the_ring_gridlock_study_finds_grid6_s_locked_block(tmp_path: Path) -> None:
    """Under gap-out at seed 710000 (a 20-minute episode) the four links round one block of
    SUMO's grid6 lock; SUMO's actuated program there keeps them moving."""
    out = tmp_path / "rings.json"
    main = _experiment("ring_gridlock").main
    assert main(["--episodes", "1", "--duration", "1200", "--workers", "1",
                 "--rows", "gap-out,actuated", "--out", str(out)]) == 0  # fmt: skip
    (rows,) = json.loads(out.read_text())["nets"].values()
    assert rows["gap-out"]["episodes"][0]["locked_rings"] == [
        ["1/0to1/1", "1/1to2/1", "2/0to1/0", "2/1to2/0"]
    ]
    assert rows["actuated"]["locked"] == 0
    _refuses_in_one_line("ring_gridlock.py", ["--rows", "nothing"], "unknown row 'nothing'")
    _refuses_in_one_line("ring_gridlock.py", ["--nets", "nowhere:1"], "nowhere")


def test_the_light_margin_study_sums_each_margin_against_margin_0() -> None:
    study = _experiment("light_switch_margin")
    rows = [
        {"net": n, "margin": m, "travel_time_mean": t, "changes_per_20s": c, "collisions": k}
        for n, m, t, c, k in [("a", 0, 20.0, 1.2, 0), ("b", 0, 40.0, 0.8, 1),
                              ("a", 1, 22.0, 0.9, 0), ("b", 1, 40.0, 0.7, 0)]
    ]  # fmt: skip
    budgeted = [{**rows[0], "margin": 0, "change_budget": 10, "travel_time_mean": 24.0}]
    base, budget, held = study.summarise(rows + budgeted)
    assert (budget["margin"], budget["change_budget"]) == (0, 10)
    assert budget["time_vs_margin_0"] == pytest.approx(1.2)  # over its own net's margin 0
    assert base["time_vs_margin_0"] == 1.0 and base["nets_over_one_change"] == 1
    assert held["time_vs_margin_0"] == pytest.approx(1.1**0.5)  # 1.1 and 1.0
    assert held["changes_max"] == 0.9 and held["nets_over_one_change"] == 0
    assert (base["collisions"], held["collisions"]) == (1, 0)
    _refuses_in_one_line("light_switch_margin.py", ["--margins", "-1", "--out", "x.json"],
                         "a margin is at least 0")  # fmt: skip
    _refuses_in_one_line("light_switch_margin.py", ["--margin-for", "-1", "--out", "x.json"],
                         "--margin-for is in s")  # fmt: skip
    _refuses_in_one_line("light_switch_margin.py",
                         ["--change-budgets", "0.5", "--out", "x.json"],
                         "a change budget is at least 1")  # fmt: skip
    _refuses_in_one_line("light_switch_margin.py",
                         ["--change-budgets", "3", "--change-budget-starts", "4",
                          "--out", "x.json"], "a budget's start is at most the budget")  # fmt: skip
    _refuses_in_one_line("phase_usage.py", ["--scenario", "tulla-real"],
                         "unknown scenario 'tulla-real'")  # fmt: skip


def test_the_junction_lock_study_finds_ingolstadt_s_deadlock(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """As users' nets v2 ran (SUMO's vehicles yielding to one inside a junction however
    long it stood there), under tl-universal at seed 710012 (the first 720 s of the hour)
    vehicles stand inside Ingolstadt's gneJ21 from t = 560 s on (a deadlock SUMO without
    teleports never clears: they stand there to the hour's end); under SUMO's actuated
    program they keep moving. As users' nets run now (v3: they stop yielding to one that
    has stood 60 s), nothing locks there."""
    from cvtsc_bench.network import internal_junction

    study = _experiment("junction_lock")
    assert internal_junction(":gneJ21_12_0") == "gneJ21"
    assert internal_junction(":cluster_1_2_13_1") == "cluster_1_2"
    out = tmp_path / "locks.json"
    ingolstadt = ["--net", "sumo:tools/game/fkk_in/ingolstadt.net.xml.gz"]
    first_720_s = ["--seed", "710012", "--episodes", "1", "--until", "720", "--workers", "1"]
    assert study.main([*ingolstadt, *first_720_s, "--controllers", "tl-universal",
                       "--out", str(out)]) == 0  # fmt: skip
    (now,) = json.loads(out.read_text())["rows"]["tl-universal"]["episodes"]
    assert now["locks"] == {}
    assert study.main([*ingolstadt, *first_720_s, "--controllers", "tl-universal,actuated",
                       "--ignore-junction-blocker", "-1", "--out", str(out)]) == 0  # fmt: skip
    rows = json.loads(out.read_text())["rows"]
    (locked,) = rows["tl-universal"]["episodes"]
    assert next(iter(locked["locks"])) == "gneJ21"  # the first to lock
    assert locked["locks"]["gneJ21"]["locked_at"] == 680.0
    assert locked["locks"]["gneJ21"]["standing_inside_at_end"] >= 5
    # what its light showed round the lock: a green held from 485 s, the change at 560 s
    # as the first vehicle stood, an all-red the clearance extended, then the next green
    assert locked["locks"]["gneJ21"]["stood_from"] == 560.0
    shown = locked["locks"]["gneJ21"]["light_around"]
    assert shown[:2] == [[485.0, "gGgrrrGgrrrrrGrrGr"], [560.0, "yyyrrryyrrrrryrryr"]]
    assert shown[2][1] == "r" * 18 and shown[3][0] - shown[2][0] > 2  # extended past 2 s
    assert locked["locks"]["gneJ18"]["light_around"] == []  # no light there
    assert rows["actuated"]["locked"] == 0
    # a saved run split on a deadlock: the seeds where the first row's vehicles stand inside
    episode = {"seed": 1, "travel_time_mean": 30.0, "throughput": 1.0, "collisions": 0, "locks": {}}
    deadlocked = {**episode, "seed": 2, "travel_time_mean": 900.0,
                  "locks": {"J": {"locked_at": 600.0, "standing_inside_at_end": 4}}}  # fmt: skip
    saved = {"rows": {
        "a": {"travel_time_mean": 465.0, "locked": 1, "episodes": [episode, deadlocked]},
        "b": {"travel_time_mean": 50.0, "locked": 0, "episodes": [
            {**episode, "travel_time_mean": 40.0}, {**episode, "travel_time_mean": 60.0}]},
    }}  # fmt: skip
    table = tmp_path / "saved.json"
    table.write_text(json.dumps(saved))
    capsys.readouterr()
    assert study.main(["--table", str(table), "--split-on", "J"]) == 0
    *_, stuck, free = capsys.readouterr().out.splitlines()
    assert stuck == "the 1 seeds where a's vehicles stand inside J at the end: a 900.0 s, b 60.0 s"
    assert free.endswith("do not stand inside J at the end: a 30.0 s, b 40.0 s")
    _refuses_in_one_line("junction_lock.py", ["--net", "nowhere.net.xml"], "no net file")
    _refuses_in_one_line("junction_lock.py", [], "give --net")
    _refuses_in_one_line("junction_lock.py", [*ingolstadt, "--controllers", "nothing"],
                         "unknown controller")  # fmt: skip
    _refuses_in_one_line("junction_lock.py", [*ingolstadt, "--stuck", "5"], "--stuck is at least")
    _refuses_in_one_line("junction_lock.py", [*ingolstadt, "--until", "4000"], "--until lies")
    _refuses_in_one_line("junction_lock.py", [*ingolstadt, "--ignore-junction-blocker", "-2"],
                         "--ignore-junction-blocker is at least 0 s")  # fmt: skip


def test_the_merge_guard_reads_the_nets_unwatched_merges_and_is_off_by_default() -> None:
    """``Scenario.merge_guard`` (off unless asked) gives the lights the partners of the net's
    unwatched merges as the env runs it: Ingolstadt's 10 pairs; courtesy control none."""
    from cvtsc_bench.env import CvtscParallelEnv
    from cvtsc_bench.scenario import custom_scenario, with_overrides

    net = resolve_net_path("sumo:tools/game/fkk_in/ingolstadt.net.xml.gz")
    scenario = custom_scenario(net)
    assert scenario.merge_guard is False
    found = {}
    for control in ("signals", "cav"):
        env = CvtscParallelEnv(with_overrides(scenario, merge_guard=True), control=control,
                               duration=60, seed=1)  # fmt: skip
        try:
            env.reset(seed=1)
            clearance = getattr(env._actuator, "clearance", None)
            found[control] = getattr(clearance, "merge_partners", None)
        finally:
            env.close()
    partners = found["signals"]
    assert partners is not None and sum(len(p) for p in partners.values()) == 2 * 10
    assert all(lane in partners[other] for lane, mine in partners.items() for other in mine)
    assert found["cav"] is None


def test_the_merge_guard_stops_a_green_link_with_amber_first() -> None:
    """gneJ21 held in its first green all along: the guard stops links of its unwatched
    merges in turn, each through 3 s of amber before red, never straight from green."""
    from cvtsc_bench.actuators import AMBER
    from cvtsc_bench.env import CvtscParallelEnv
    from cvtsc_bench.scenario import custom_scenario, with_overrides

    net = resolve_net_path("sumo:tools/game/fkk_in/ingolstadt.net.xml.gz")
    scenario = with_overrides(custom_scenario(net), merge_guard=True)
    env = CvtscParallelEnv(scenario, control="signals", demand="1000-2000", duration=600, seed=3)
    shown: list[str] = []
    try:
        env.reset(seed=3)
        while env.agents:
            env.step({a: 0 for a in env.agents})
            if env.agents:
                shown.append(env.sumo.trafficlight.getRedYellowGreenState("gneJ21"))
    finally:
        env.close()
    stops = 0
    for before, after in itertools.pairwise(shown):
        for k, (was, now) in enumerate(zip(before, after, strict=True)):
            assert not (was in "Gg" and now in "rR"), f"link {k} went red without amber"
            stops += was in "Gg" and now == "y"
    assert stops > 0
    ambers = [len(list(run)) for k in range(len(shown[0]))
              for y, run in itertools.groupby(s[k] for s in shown) if y == "y"]  # fmt: skip
    assert ambers and all(n == AMBER for n in ambers[:-1])  # the last may be cut by the end


def test_target_floor_measures_a_held_out_net_below_its_busy_road_signs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The floor (road signs at a light demand) of a held-out net, on the study's settings,
    lies below what road signs take at the study's busier demand; a bound under the floor
    reads as no room."""
    monkeypatch.setenv("CVTSC_BENCH_CACHE", str(tmp_path / "cache"))
    module = _experiment("target_floor")
    settings = {"generated": "1", "first": "0", "family": "random-junction-v3",
                "episodes": "1", "duration": "300.0", "cav_rate": "0.5"}  # fmt: skip
    net = "random-junction-v3:1000000"
    times = (("rs", 500.0), ("courteous", 5.0), ("cvtsc-universal", 25.0))
    cells = {name: {"travel_time_mean": t, "throughput": 1.0, "collisions": 0}
             for name, t in times}  # fmt: skip
    study = tmp_path / "study.json"
    study.write_text(json.dumps({"settings": settings, "results": [{"net": net, **cells}]}))
    (row,) = module.floor_rows([study], light=60.0, workers=1)
    assert row["net"] == net and 5.0 < row["floor"] < 200.0
    # 0.4 x 500 = 200 s lies above the floor, 0.8 x 5 = 4 s below it
    lines = module.table_lines([row])
    assert "0.4x road signs on 1, for both bounds on 0;" in lines[-1]
    roomy = {**row, "rule_bound": 300.0}  # both bounds above the floor; the agent's 25 s meets them
    assert (
        "on 1; of those the agent meets both on 1, misses the rule's bound on 0"
        in (module.table_lines([roomy])[-1])
    )
    assert lines[2].endswith("| yes | no |")
    _refuses_in_one_line("target_floor.py", [str(study), "--light", "0"], "--light")
