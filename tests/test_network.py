"""Intersections, movements, actions and zones read from the shipped nets."""

from __future__ import annotations

from pathlib import Path

import pytest
from tests_support import strip_xml_comments

from cvtsc_bench.scenario import build_net, get_scenario, shipped_scenarios

PAPER_T3_ACTIONS = {
    frozenset(),
    frozenset({"W-E"}),
    frozenset({"W-E", "W-S"}),
    frozenset({"W-E", "E-W", "E-S"}),
}


def _named_actions(inter) -> list[frozenset[str]]:
    return [frozenset(inter.movements[i].name for i in a) for a in inter.actions]


def test_t3_actions_are_exactly_the_papers_four() -> None:
    (inter,) = get_scenario("t3").network().intersections
    actions = _named_actions(inter)
    assert actions[0] == frozenset()
    assert len(actions) == 4
    assert set(actions) == PAPER_T3_ACTIONS


def test_t3_priorities_follow_the_road_signs() -> None:
    (inter,) = get_scenario("t3").network().intersections
    by_name = {m.name: m for m in inter.movements}
    assert {n for n, m in by_name.items() if m.main_road} == {"W-E", "W-S", "E-W", "E-S"}
    assert {n for n, m in by_name.items() if not m.yields_to} == {"W-E", "W-S", "E-W"}
    assert {inter.movements[i].name for i in by_name["S-W"].yields_to} == {"W-E", "E-W", "E-S"}


def test_t3_zone_lies_inside_the_approaches() -> None:
    scenario = get_scenario("t3")
    (inter,) = scenario.network().intersections
    approaches = [s for s in inter.segments if s.kind == "approach"]
    assert len(approaches) == 3
    for seg in approaches:
        assert seg.length + seg.centre_offset > scenario.zone_range  # zone inside the lane
        assert seg.capacity == 20  # ~143 m of lane / 7.5 m per jammed vehicle


def test_tulla_fork_and_directions() -> None:
    net = get_scenario("tulla").network()
    (inter,) = net.intersections
    names = {m.name for m in inter.movements}
    assert names == {"N-S", "N-E", "S-N", "S-E", "E-N", "E-S"}
    assert {r.name for r in net.routes} == names
    # the forked approach: two stop-line lanes fed by one upstream lane, all in the zone
    approach_lanes = {s.lane for s in inter.segments if s.kind == "approach"}
    assert {"F2C_0", "F2C_1", "N2F_0"} <= approach_lanes
    main = {m.name for m in inter.movements if m.main_road}
    assert main == {"N-S", "N-E", "S-N", "S-E"}


def test_corridor_has_three_agents_each_a_t() -> None:
    net = get_scenario("corridor").network()
    assert [i.id for i in net.intersections] == ["J1", "J2", "J3"]
    for inter in net.intersections:
        assert len(inter.movements) == 6
        assert len(inter.actions) == 4
    assert len(net.routes) == 20


@pytest.mark.parametrize("scenario_id", sorted(shipped_scenarios()))
def test_net_rebuilds_from_its_sources(scenario_id: str, tmp_path: Path) -> None:
    scenario = get_scenario(scenario_id)
    out = build_net(scenario, tmp_path / "rebuilt.net.xml")
    assert strip_xml_comments(out.read_text()) == strip_xml_comments(scenario.net_file.read_text())


def test_program_phases_count_a_movement_on_the_states_that_green_all_its_lanes() -> None:
    from cvtsc_bench.network import program_phases

    # links 0, 1: movement 0's two lanes; link 1 also carries movement 1; link 2: movement 2,
    # whose two links (2, 3) no state greens together
    links = (frozenset({0}), frozenset({0, 1}), frozenset({2}), frozenset({2}))
    states = ("Grrr", "GGGr", "rrrG")
    assert program_phases(states, links) == (
        frozenset(), frozenset({0, 1, 2}), frozenset({2}),
    )  # fmt: skip
