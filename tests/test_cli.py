"""`cvtsc-bench` end to end: smoke runs, outputs, custom nets, determinism, bad input."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from conftest import T3_NET, netconvert, route_file, run_cli

from cvtsc_bench.cli import main

JSON_KEYS = {
    "scenario",
    "controller",
    "cav_rate",
    "episodes",
    "vehicles",
    "throughput",
    "travel_time_mean",
    "travel_time_std",
    "collisions",
    "teleports",
}


def _json_run(capsys, *args: str) -> dict:
    assert main(["run", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_run_json_has_the_promised_fields(capsys) -> None:
    out = _json_run(capsys, "--scenario", "t3", "--episodes", "2", "--duration", "300")
    assert set(out) >= JSON_KEYS
    assert out["scenario"] == "t3-v0" and out["controller"] == "rs" and out["episodes"] == 2
    assert 0.0 <= out["throughput"] <= 1.0 and out["vehicles"] > 50
    assert out["collisions"] == 0 and out["sumo_version"]
    # each episode's own figures, which pool to the run's
    first, second = out["per_episode"]
    assert (first["episode"], first["seed"], second["seed"]) == (0, 0, 1)
    assert first["vehicles"] + second["vehicles"] == out["vehicles"]
    released = first["throughput"] * first["vehicles"] + second["throughput"] * second["vehicles"]
    assert released == pytest.approx(out["throughput"] * out["vehicles"])


@pytest.mark.parametrize(
    ("scenario", "demand"), [("tulla", "morning"), ("tulla", "afternoon"), ("corridor", None)]
)
def test_run_other_scenarios(capsys, scenario: str, demand: str | None) -> None:
    args = ["--scenario", scenario, "--episodes", "1", "--duration", "300"]
    if demand:
        args += ["--demand", demand]
    out = _json_run(capsys, *args)
    assert out["vehicles"] > 20 and out["throughput"] > 0.5
    if scenario == "corridor":
        assert set(out["intersections"]) == {"J1", "J2", "J3"}


def test_run_table_and_out_folder(tmp_path: Path, capsys) -> None:
    out = tmp_path / "res"
    args = ["run", "--scenario", "t3", "--episodes", "2", "--duration", "200", "--out", str(out)]
    assert main([*args, "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "main-road CAV" in text and "side road" in text and "SUMO 1.28" in text
    assert sorted(p.name for p in out.iterdir()) == [
        "collisions.csv",
        "episodes.csv",
        "routes",
        "summary.json",
        "trips.csv",
        "vehicles.csv",
    ]
    assert len(list((out / "routes").glob("*.rou.xml"))) == 2
    with open(out / "episodes.csv") as fh:
        assert [row["seed"] for row in csv.DictReader(fh)] == ["0", "1"]


def test_results_identical_whatever_the_number_of_workers(tmp_path: Path) -> None:
    outs = []
    for workers in ("1", "2"):
        folder = tmp_path / f"w{workers}"
        done = run_cli(
            "run", "--scenario", "t3", "--controller", "rs", "--episodes", "3",
            "--duration", "300", "--workers", workers, "--out", str(folder), "--no-progress",
        )  # fmt: skip
        assert done.returncode == 0, done.stderr
        outs.append(folder)
    for name in ("vehicles.csv", "episodes.csv", "trips.csv"):
        assert (outs[0] / name).read_text() == (outs[1] / name).read_text()


def test_record_and_replay_in_separate_processes(tmp_path: Path) -> None:
    """Same seed -> identical per-vehicle results; another seed -> different ones."""

    def record(seed: str, name: str) -> str:
        folder = tmp_path / name
        done = run_cli(
            "run", "--scenario", "t3", "--controller", "tests/controllers.py:Alternating",
            "--episodes", "1", "--duration", "400", "--seed", seed, "--demand", "1500-2500",
            "--out", str(folder), "--no-progress",
            cwd=Path(__file__).resolve().parents[1],
        )  # fmt: skip
        assert done.returncode == 0, done.stderr
        return (folder / "vehicles.csv").read_text()

    first, replay, other = record("11", "a"), record("11", "b"), record("12", "c")
    assert first == replay
    assert first != other


def test_custom_net_without_routes_generates_demand(capsys) -> None:
    out = _json_run(capsys, "--net", str(T3_NET), "--episodes", "1", "--duration", "200")
    assert out["scenario"] == "custom:t3-v3" and out["vehicles"] > 10
    # users' nets v3: SUMO's vehicles stop yielding to one stood 60 s inside a junction
    options = out["sumo_options"]
    assert options[options.index("--ignore-junction-blocker") + 1] == "60"


def test_custom_net_with_routes_uses_cav_types(tmp_path: Path, capsys) -> None:
    routes = route_file(
        tmp_path / "r.rou.xml",
        [("a", "cav", "W-E", 0), ("b", "hv", "S-W", 1), ("c", "robo", "E-S", 2)],
    )
    args = ["--net", str(T3_NET), "--routes", str(routes), "--duration", "80", "--episodes", "1"]
    out = _json_run(capsys, *args, "--cav-types", "cav,robo")
    assert out["vehicles"] == 3 and out["throughput"] == 1.0
    assert out["cav_rate"] is None
    assert out["groups"]["main_cav"]["due"] == 2


def test_scenarios_list_and_show(capsys) -> None:
    assert main(["scenarios"]) == 0
    listing = capsys.readouterr().out
    assert {"t3-v0", "tulla-v0", "corridor-v0"} <= set(listing.split())
    assert "random-junction:SEED" in listing and "random-grid:SEED" in listing
    assert main(["scenarios", "show", "t3"]) == 0
    shown = capsys.readouterr().out
    assert "action 3: halt CAVs on (E-S, E-W, W-E)" in shown
    assert "observation: 10 lane segments, 73 slots x 11 features = 803" in shown
    assert main(["scenarios", "show", "--net", str(T3_NET)]) == 0
    assert "movement 3 S-W" in capsys.readouterr().out


def test_scenarios_show_on_a_lights_only_net_lists_its_lights(capsys) -> None:
    """SUMO's game/cross has one traffic light and no priority junction: shown, not refused."""
    from cvtsc_bench.sumo_home import ensure_sumo_home

    cross = Path(ensure_sumo_home() or ".") / "tools" / "game" / "cross" / "cross.net.xml"
    assert main(["scenarios", "show", "--net", str(cross)]) == 0
    shown = capsys.readouterr().out
    assert "courtesy agents: none" in shown and "traffic light 0 (junction 0):" in shown
    assert "phase 1: green for 1-4, 2-3" in shown


def test_console_script_runs_in_a_fresh_process() -> None:
    done = run_cli("run", "--scenario", "t3", "--episodes", "1", "--duration", "100", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["episodes"] == 1


# ---------------------------------------------------------------- bad input


def _bad(capsys, args: list[str], needle: str) -> None:
    code = main(args)
    err = capsys.readouterr().err
    assert code != 0
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    assert needle in err


def _argparse_bad(capsys, args: list[str], needle: str) -> None:
    with pytest.raises(SystemExit) as exc:
        main(args)
    err = capsys.readouterr().err
    assert exc.value.code != 0
    assert len(err.strip().splitlines()) == 1, err
    assert needle in err


def test_missing_net(capsys, tmp_path: Path) -> None:
    _bad(capsys, ["run", "--net", str(tmp_path / "none.net.xml")], "net file not found")


def test_corrupt_net(capsys, tmp_path: Path) -> None:
    bad = tmp_path / "bad.net.xml"
    bad.write_text("<net><edge id='x'")
    _bad(capsys, ["run", "--net", str(bad)], "not valid XML")


def test_an_edge_file_given_as_the_net(capsys, tmp_path: Path) -> None:
    """netconvert's input, not its output: one line naming the root element, no traceback."""
    edges = tmp_path / "roads.edg.xml"
    edges.write_text('<edges><edge id="ab" from="a" to="b" numLanes="1"/></edges>')
    _bad(capsys, ["run", "--net", str(edges)], "is not a SUMO net: its root element is <edges>")


def test_route_file_with_unknown_edges(capsys, tmp_path: Path) -> None:
    routes = tmp_path / "r.rou.xml"
    routes.write_text(
        '<routes><vehicle id="a" depart="0"><route edges="W2C nowhere"/></vehicle></routes>'
    )
    _bad(capsys, ["run", "--net", str(T3_NET), "--routes", str(routes)], "not in the net: nowhere")


def test_net_without_controllable_intersection(capsys, tmp_path: Path) -> None:
    net = netconvert(
        tmp_path / "line.net.xml",
        '<nodes><node id="a" x="0" y="0"/><node id="b" x="100" y="0" type="priority"/>'
        '<node id="c" x="200" y="0"/></nodes>',
        '<edges><edge id="ab" from="a" to="b"/><edge id="bc" from="b" to="c"/></edges>',
    )
    _bad(capsys, ["run", "--net", str(net)], "net line.net.xml has no controllable intersection")


def test_a_lit_net_run_with_courtesy_is_named_as_the_user_gave_it(capsys, tmp_path: Path) -> None:
    """Users' nets run re-processed (a temp copy): the error names the user's file."""
    net = netconvert(
        tmp_path / "lit.net.xml",
        '<nodes><node id="w" x="0" y="0"/><node id="c" x="100" y="0" type="traffic_light"/>'
        '<node id="e" x="200" y="0"/><node id="s" x="100" y="-100"/></nodes>',
        '<edges><edge id="wc" from="w" to="c"/><edge id="ce" from="c" to="e"/>'
        '<edge id="sc" from="s" to="c"/></edges>',
    )
    _bad(capsys, ["run", "--net", str(net), "--controller", "courteous"],
         "net lit.net.xml has no controllable intersection for courtesy control")  # fmt: skip


def test_unknown_scenario_lists_valid_ones(capsys) -> None:
    _bad(capsys, ["run", "--scenario", "t4"], "valid: corridor-v0, corridor-v1, t3-v0, tulla-v0")


def test_unknown_controller_lists_valid_ones(capsys) -> None:
    _bad(
        capsys,
        ["run", "--scenario", "t3", "--controller", "magic"],
        "valid names: actuated, courteous, cvtsc, cvtsc-universal, fixed-time, gap-out, "
        "lookahead, max-pressure, rs, tl",
    )
    # NAME-VARIANT only for a controller that takes a variant (rs has none)
    _bad(capsys, ["run", "--scenario", "t3", "--controller", "rs-x"], "unknown controller 'rs-x'")


@pytest.mark.parametrize("rate", ["1.5", "-0.1", "half"])
def test_cav_rate_outside_unit_interval(capsys, rate: str) -> None:
    _argparse_bad(capsys, ["run", "--scenario", "t3", "--cav-rate", rate], "CAV rate")


@pytest.mark.parametrize("demand", ["fast", "2000-1000", "evening"])
def test_malformed_demand(capsys, demand: str) -> None:
    _bad(capsys, ["run", "--scenario", "tulla", "--demand", demand], "demand")


@pytest.mark.parametrize(
    ("cls", "needle"),
    [
        ("OutOfRange", "returned an invalid action"),
        ("NotADict", "expected a dict"),
        ("Raises", "raised RuntimeError"),
        ("RaisesOnReset", "raised KeyError"),
    ],
)
def test_bad_controller_fails_cleanly_and_writes_nothing(
    capsys, tmp_path: Path, cls: str, needle: str
) -> None:
    ctrl = Path(__file__).with_name("controllers.py")
    out = tmp_path / "out"
    args = ["run", "--scenario", "t3", "--duration", "120", "--episodes", "2", "--out", str(out)]
    _bad(capsys, [*args, "--controller", f"{ctrl}:{cls}", "--no-progress"], needle)
    assert not out.exists() or not any(out.iterdir())


def test_bad_controller_in_worker_processes(capsys, tmp_path: Path) -> None:
    ctrl = Path(__file__).with_name("controllers.py")
    args = ["run", "--scenario", "t3", "--duration", "100", "--episodes", "2", "--workers", "2"]
    _bad(capsys, [*args, "--controller", f"{ctrl}:Raises", "--no-progress"], "raised")


def test_controller_file_missing(capsys, tmp_path: Path) -> None:
    spec = f"{tmp_path / 'nope.py'}:X"
    _bad(capsys, ["run", "--scenario", "t3", "--controller", spec], "controller file not found")


def test_debug_shows_the_traceback(capsys) -> None:
    with pytest.raises(Exception, match="unknown scenario"):
        main(["--debug", "run", "--scenario", "t4"])


def test_controller_options_reach_the_controller(capsys) -> None:
    args = ["--scenario", "t3", "--controller", "courteous", "--demand", "1500-2500",
            "--episodes", "1", "--duration", "600"]  # fmt: skip
    default = _json_run(capsys, *args)
    assert _json_run(capsys, *args, "--controller-option", "threshold=30") == default
    eager = _json_run(capsys, *args, "--controller-option", "threshold=1")
    assert eager["travel_time_mean"] != default["travel_time_mean"]


def test_bad_controller_option(capsys) -> None:
    args = ["run", "--scenario", "t3", "--controller", "courteous", "--duration", "60"]
    for malformed in ("threshold", "2x=1"):
        _argparse_bad(capsys, [*args, "--controller-option", malformed], "KEY=VALUE")
    _bad(capsys, [*args, "--controller-option", "nope=1"], "could not be created")


def test_an_extra_sumo_option_runs_every_episode_and_is_recorded(capsys) -> None:
    """``--sumo-option NAME=VALUE`` reaches SUMO (driver impatience off changes the traffic
    of a heavy t3 hour's first 600 s) and is recorded with the results."""
    args = ["--scenario", "t3", "--demand", "2000-3000", "--episodes", "1", "--duration", "600"]
    plain = _json_run(capsys, *args)
    patient = _json_run(capsys, *args, "--sumo-option", "time-to-impatience=0")
    assert patient["sumo_options"][-4:-2] == ["--time-to-impatience", "0"]
    assert "--time-to-impatience" not in plain["sumo_options"]
    assert patient["travel_time_mean"] != plain["travel_time_mean"]


@pytest.mark.parametrize(
    ("option", "needle"),
    [("no-such-option=1", "No option with the name 'no-such-option'"),
     ("time-to-impatience=0", "sets SUMO's --time-to-impatience itself (to 0)")],
)  # fmt: skip
def test_a_sumo_option_sumo_refuses_fails_in_one_line(capsys, option: str, needle: str) -> None:
    # corridor-v1 sets --time-to-impatience 0 itself
    _bad(capsys, ["run", "--scenario", "corridor-v1", "--sumo-option", option], needle)


@pytest.mark.parametrize(
    ("option", "needle"), [("seed=3", "set by the env"), ("--end", "NAME=VALUE")]
)
def test_a_sumo_option_the_env_sets_or_a_malformed_one_is_refused(
    capsys, option: str, needle: str
) -> None:
    _argparse_bad(capsys, ["run", "--scenario", "t3", f"--sumo-option={option}"], needle)
