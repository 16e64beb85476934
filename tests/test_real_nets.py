"""Nets nobody here wrote: the road nets inside the installed SUMO package, netgenerate's and
netconvert's defaults. Each loads and runs a short real episode with the controllers it suits."""

from __future__ import annotations

import json
import math
import re
import subprocess
from pathlib import Path

import pytest
from conftest import netconvert, run_cli

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.runner import RunConfig, result_json, run
from cvtsc_bench.scenario import (
    _cached_network,
    custom_scenario,
    get_scenario,
    reprocessed_net,
    with_overrides,
)
from cvtsc_bench.sumo_home import ensure_sumo_home, sumo_binary, sumo_example_nets

SUMO_HOME = Path(ensure_sumo_home() or ".")
EXAMPLE_NETS = sumo_example_nets()
SHARED_LIGHTS_ONLY = {  # one light spans both junctions of a divided road: nothing to drive yet
    "tools/sumolib/scenario/scenarios/RealWorld/RiLSA_example2/net.net.xml",
    "tools/sumolib/scenario/scenarios/RealWorld/RiLSA_example2/rilsa2.net.xml",
}
COURTESY = ("rs", "courteous")
LIGHTS = ("fixed-time", "max-pressure", "actuated", "gap-out")


def short_run(scenario, controller: str, duration: float = 120.0):
    return run(
        RunConfig(
            scenario=scenario,
            controller=controller,
            cav_rate=0.5,
            episodes=1,
            duration=duration,
            seed=0,
        ),
        progress=False,
    )


def test_the_sumo_package_ships_real_nets() -> None:
    names = {str(p.relative_to(SUMO_HOME)) for p in EXAMPLE_NETS}
    assert "tools/game/DRT/osm.net.xml" in names  # the largest: hundreds of junctions
    assert any(n.endswith(".net.xml.gz") for n in names)
    assert len(names) >= 20


@pytest.mark.parametrize("net", EXAMPLE_NETS, ids=lambda p: str(p.relative_to(SUMO_HOME / "tools")))
def test_every_sumo_example_net_runs_with_the_controllers_it_suits(net: Path) -> None:
    where = str(net.relative_to(SUMO_HOME))
    if where in SHARED_LIGHTS_ONLY:
        with pytest.raises(CvtscError, match="span several junctions"):
            custom_scenario(net)
        return
    scenario = custom_scenario(net)
    courtesy_agents = _cached_network(str(net), 150.0, 7.5, None).intersections
    controllers = (COURTESY if courtesy_agents else ()) + (LIGHTS if scenario.own_lights else ())
    assert controllers, f"{where}: nothing to run"
    for controller in controllers:
        result = short_run(scenario, controller)
        assert result.summary["vehicles"] > 0, (where, controller)
        json.dumps(result_json(result), allow_nan=False)  # strict JSON, whatever the net
    if not courtesy_agents:
        with pytest.raises(CvtscError, match="run a light controller"):
            short_run(scenario, "rs")


def netgenerate(tmp_path: Path, kind: str) -> Path:
    out = tmp_path / f"{kind}.net.xml"
    subprocess.run(
        [sumo_binary("netgenerate"), f"--{kind}", "--seed", "1", "-o", str(out)],
        check=True, capture_output=True,
    )  # fmt: skip
    return out


@pytest.mark.parametrize("kind", ["rand", "grid", "spider"])
def test_netgenerate_defaults_run(tmp_path: Path, kind: str) -> None:
    scenario = custom_scenario(netgenerate(tmp_path, kind))
    assert scenario.network().routes, "a closed net still gets routes from its boundary"
    result = short_run(scenario, "courteous")
    assert result.summary["vehicles"] > 20
    assert result.summary["released_travel_time_mean"] > 0


FOUR_WAY_NODES = (
    '<nodes><node id="C" x="0" y="0" type="priority"/><node id="W" x="-200" y="0"/>'
    '<node id="E" x="200" y="0"/><node id="N" x="0" y="200"/><node id="S" x="0" y="-200"/>'
    "</nodes>"
)
FOUR_WAY_EDGES = "<edges>" + "".join(
    f'<edge id="{a}2{b}" from="{a}" to="{b}" priority="{p}" numLanes="1" speed="13.9"/>'
    for a, b, p in [
        ("W", "C", 2), ("C", "E", 2), ("E", "C", 2), ("C", "W", 2),
        ("N", "C", 1), ("C", "S", 1), ("S", "C", 1), ("C", "N", 1),
    ]
) + "</edges>"  # fmt: skip


@pytest.mark.parametrize("extra", [(), ("--lefthand",)], ids=["defaults", "lefthand"])
def test_netconvert_defaults_with_turnarounds_get_fringe_routes(
    tmp_path: Path, extra: tuple[str, ...]
) -> None:
    net = netconvert(tmp_path / "four.net.xml", FOUR_WAY_NODES, FOUR_WAY_EDGES, *extra)
    assert re.search(r'dir="[tT]"', net.read_text())  # netconvert's turnarounds
    scenario = custom_scenario(net)
    names = sorted(r.name for r in scenario.network().routes)
    # every entry to every other exit: 4 x 3, no U-turn
    assert names == sorted(f"{a}-{b}" for a in "ENSW" for b in "ENSW" if a != b)
    result = short_run(scenario, "rs")
    assert result.summary["vehicles"] > 20 and result.summary["throughput"] > 0.3


def test_gzipped_net_and_route_file_load_like_plain_ones(tmp_path: Path) -> None:
    import gzip
    import shutil

    plain = netconvert(tmp_path / "four.net.xml", FOUR_WAY_NODES, FOUR_WAY_EDGES)
    packed = tmp_path / "packed.net.xml.gz"
    with open(plain, "rb") as src, gzip.open(packed, "wb") as dst:
        shutil.copyfileobj(src, dst)
    routes = tmp_path / "r.rou.xml.gz"
    with gzip.open(routes, "wt") as fh:
        fh.write(
            '<routes><vehicle id="a" depart="0"><route edges="W2C C2E"/></vehicle>'
            '<vehicle id="b" depart="2"><route edges="S2C C2N"/></vehicle></routes>'
        )
    scenario = custom_scenario(packed, routes)
    assert scenario.name == "custom:packed"
    result = short_run(scenario, "rs", duration=100.0)
    assert result.summary["vehicles"] == 2 and result.summary["throughput"] == 1.0


def test_a_net_without_routes_names_the_cure(tmp_path: Path) -> None:
    ring = netconvert(
        tmp_path / "ring.net.xml",
        '<nodes><node id="a" x="0" y="0" type="priority"/><node id="b" x="200" y="0"/>'
        '<node id="c" x="100" y="150" type="priority"/><node id="d" x="100" y="-150"/></nodes>',
        '<edges><edge id="ab" from="a" to="b" allow="bus"/><edge id="bc" from="b" to="c" '
        'allow="bus"/><edge id="ca" from="c" to="a" allow="bus"/><edge id="da" from="d" '
        'to="a" allow="bus"/><edge id="cd" from="c" to="d" allow="bus"/></edges>',
    )
    done = run_cli("run", "--net", str(ring), "--episodes", "1", "--duration", "60")
    assert done.returncode == 2
    assert "--routes FILE" in done.stderr and done.stderr.count("\n") == 1


def test_json_is_strict_where_a_figure_is_undefined(tmp_path: Path) -> None:
    net = netconvert(tmp_path / "four.net.xml", FOUR_WAY_NODES, FOUR_WAY_EDGES)
    routes = tmp_path / "r.rou.xml"
    routes.write_text('<routes><vehicle id="a" depart="0"><route edges="W2C C2E"/></vehicle>'
                      "</routes>")  # fmt: skip
    done = run_cli("run", "--net", str(net), "--routes", str(routes), "--episodes", "1",
                   "--duration", "60", "--json")  # fmt: skip
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
    assert result["groups"]["side"]["travel_time_mean"] is None  # no side-road vehicle


def test_no_demand_is_an_error(tmp_path: Path) -> None:
    done = run_cli("run", "--scenario", "t3", "--demand", "0-0", "--episodes", "1")
    assert done.returncode == 2 and "generates no vehicle" in done.stderr


def test_net_with_neither_kind_of_junction_says_so(tmp_path: Path) -> None:
    line = netconvert(
        tmp_path / "line.net.xml",
        '<nodes><node id="a" x="0" y="0"/><node id="b" x="100" y="0" type="priority"/>'
        '<node id="c" x="200" y="0"/></nodes>',
        '<edges><edge id="ab" from="a" to="b"/><edge id="bc" from="b" to="c"/></edges>',
    )
    done = run_cli("run", "--net", str(line), "--controller", "max-pressure")
    assert done.returncode == 2
    assert "neither a priority junction" in done.stderr and "nor a traffic light" in done.stderr


def test_own_lights_keep_their_program_phases() -> None:
    cross = SUMO_HOME / "tools" / "game" / "cross" / "cross.net.xml"
    scenario = custom_scenario(cross)
    assert scenario.own_lights
    (inter,) = scenario.signals_network("signals").intersections
    assert inter.program_states == ("GGgrrrGGgrrr", "rrGrrrrrGrrr", "rrrGGgrrrGGg", "rrrrrGrrrrrG")
    assert len(inter.signal_phases) == 4
    static = scenario.signals_net_file("static")  # fixed-time: the net's own program,
    assert static != cross and static == scenario.signals_net_file("signals")  # re-processed
    assert program_phases(static) == program_phases(cross)


def test_a_light_s_own_phases_count_a_movement_where_all_its_lanes_go() -> None:
    """Ingolstadt's main light greens one left turn's first lane (link 15) in five of its
    green states and its other two lanes (link 5, which also carries their U-turn) in one.
    The movement belongs to that one; before, a link named one movement only, and gap-out
    picked a state with link 15 for this turn's vehicles: its other lanes waited all hour."""
    net = SUMO_HOME / "tools" / "game" / "fkk_in" / "ingolstadt.net.xml.gz"
    light = next(i for i in custom_scenario(net).signals_network().intersections
                 if i.id == "gneJ21")  # fmt: skip
    left = light.movement_index("30399663#1", "28639688#1")
    uturn = light.movement_index("30399663#1", "-30399663#1")
    assert light.link_movements[5] == {left, uturn} and left in light.link_movements[15]
    serving = [k for k, phase in enumerate(light.signal_phases) if left in phase]
    both = [k for k, s in enumerate(light.program_states) if s[5] in "Gg" and s[15] in "Gg"]
    assert serving == both
    assert len(serving) == 1 and uturn in light.signal_phases[serving[0]]
    assert sum(s[15] in "Gg" for s in light.program_states) == 5


def test_no_lane_of_a_light_waits_the_whole_episode_under_gap_out() -> None:
    net = SUMO_HOME / "tools" / "game" / "fkk_in" / "ingolstadt.net.xml.gz"
    config = RunConfig(scenario=custom_scenario(net), controller="gap-out", cav_rate=0.5,
                       episodes=1, duration=900.0, seed=0, demand="1000-2000")  # fmt: skip
    trips = run(config, progress=False).episodes[0].trips
    early = [t["trip_time"] for t in trips if t["scheduled"] < 300.0]
    assert max(early) < 600.0  # when that left turn's two lanes stayed red: near 900 s


def program_phases(net: Path) -> list[tuple[str, str]]:
    """Every light's phases in a net file: (duration, state) in file order."""
    return re.findall(r'<phase duration="([\d.]+)"\s+state="([^"]+)"', net.read_text())


def test_a_lit_net_runs_with_the_right_of_way_today_s_netconvert_derives() -> None:
    """sumolib's RiLSA_example4 was written by an older netconvert: one through link yields to
    none of the left turns green beside it. Driven as published, its own program collides
    (5 times in 300 s at seed 0); re-processed, programs kept, it does not."""
    net = SUMO_HOME / "tools/sumolib/scenario/scenarios/RealWorld/RiLSA_example4/net.net.xml"
    scenario = custom_scenario(net)
    assert program_phases(scenario.signals_net_file("static")) == program_phases(net)
    published = with_overrides(scenario, reprocess=False)
    assert published.signals_net_file("static") == net
    collisions = []
    for each in (scenario, published):
        config = RunConfig(scenario=each, controller="fixed-time", cav_rate=0.5, episodes=1,
                           duration=300.0, seed=0, demand="1000-2000")  # fmt: skip
        collisions.append(run(config, progress=False).summary["collisions"])
    assert collisions[0] == 0 < collisions[1]


def test_a_users_net_runs_re_processed_and_a_shipped_one_as_committed() -> None:
    drt = SUMO_HOME / "tools" / "game" / "DRT" / "osm.net.xml"
    users = custom_scenario(drt)
    assert users.reprocess and users.network().path == reprocessed_net(drt) != drt
    assert with_overrides(users, reprocess=False).network().path == drt
    t3 = get_scenario("t3")
    assert not t3.reprocess and t3.network().path == t3.net_file


def test_vehicle_reader_reads_zones_as_the_lane_reader_does(monkeypatch) -> None:
    import cvtsc_bench.zones as zones

    net = SUMO_HOME / "tools" / "game" / "fkk_in" / "ingolstadt.net.xml.gz"
    scenario = custom_scenario(net)
    lanes = short_run(scenario, "courteous", duration=300.0)
    monkeypatch.setattr(zones, "LANE_READER_MAX_LANES", 0)  # every net counts as large
    vehicles = short_run(scenario, "courteous", duration=300.0)
    assert lanes.episodes[0].passages == vehicles.episodes[0].passages
    assert lanes.summary == vehicles.summary


def test_collisions_are_reported_per_junction() -> None:
    net = SUMO_HOME / "tools/sumolib/scenario/scenarios/RealWorld/RiLSA_example1/net.net.xml"
    published = with_overrides(custom_scenario(net), reprocess=False)  # its program collides
    result = short_run(published, "fixed-time", duration=600.0)
    found = result_json(result)["collisions_by_junction"]
    total = sum(len(v) for v in found.values())
    assert total == result.summary["collisions"] > 0
    assert all(c["time"] <= 600 and c["lane"] for v in found.values() for c in v)
    assert not math.isnan(result.summary["travel_time_mean"])


@pytest.mark.parametrize(("controller", "rule"), [("cvtsc", "courteous"), ("tl", "max-pressure")])
def test_learned_controllers_on_a_users_net_name_a_rule_instead(controller: str, rule: str) -> None:
    """On a user's net a learned controller acts with its layout-free policy where that
    ships (saying so), and otherwise names a rule to run instead."""
    from cvtsc_bench.baselines.cvtsc import UNIVERSAL_OF, universal_weights

    ramp = SUMO_HOME / "tools" / "game" / "ramp" / "ramp.net.xml"
    done = run_cli("run", "--net", str(ramp), "--controller", controller, "--episodes", "1",
                   "--duration", "30", "--no-progress")  # fmt: skip
    universal = UNIVERSAL_OF[controller]
    if universal_weights(universal) is not None:
        assert done.returncode == 0, done.stderr
        assert f"acting with {universal}" in done.stderr
    else:
        assert done.returncode == 2 and rule in done.stderr and "ships for" in done.stderr


def test_the_table_of_a_large_net_shows_its_busiest_junctions(capsys) -> None:
    from cvtsc_bench.cli import SHOWN_JUNCTIONS, main

    net = SUMO_HOME / "tools" / "game" / "bs3d" / "bs.net.xml"
    assert main(["run", "--net", str(net), "--episodes", "1", "--duration", "200",
                 "--no-progress"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert out.count("\njunction ") == SHOWN_JUNCTIONS
    assert "more junctions (the 10 with most vehicles shown" in out


def test_the_re_processed_copy_of_a_users_net_is_removed_when_the_process_ends(
    tmp_path: Path,
) -> None:
    import os
    import sys

    net = SUMO_HOME / "tools" / "game" / "cross" / "cross.net.xml"
    code = ("import sys; from pathlib import Path; from cvtsc_bench.scenario import "
            "reprocessed_net; copy = reprocessed_net(Path(sys.argv[1])); "
            "print(copy, copy.is_file())")  # fmt: skip
    done = subprocess.run([sys.executable, "-c", code, str(net)], capture_output=True, text=True,
                          env={**os.environ, "TMPDIR": str(tmp_path)})  # fmt: skip
    assert done.returncode == 0, done.stderr
    copy, existed = done.stdout.split()
    assert existed == "True" and Path(copy).parent.parent == tmp_path
    assert list(tmp_path.iterdir()) == []
