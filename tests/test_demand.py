"""The paper's demand generator, real counts and CAV flags."""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from cvtsc_bench.demand import (
    VEHICLE_TYPE_ATTRS,
    DemandSpec,
    _even_linear,
    counts_demand,
    parse_demand,
    random_demand,
    random_flows,
    write_route_file,
)
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.scenario import get_scenario

ROUTES = get_scenario("t3").network().routes


def test_flows_sum_to_f_begin_and_f_end() -> None:
    rng = np.random.default_rng(1)
    for _ in range(200):
        F_begin, F_end, begins, ends = random_flows(DemandSpec("train", 0, 3000), 6, rng)
        assert begins.sum() == pytest.approx(F_begin)
        assert ends.sum() == pytest.approx(F_end)
        assert (begins >= 0).all() and (ends >= 0).all()
        assert 0 <= F_begin <= 3000 and 0 <= F_end <= 3000
        assert abs(F_end - F_begin) <= 1500 + 1e-9


def test_test_levels_draw_begin_and_end_in_the_range() -> None:
    rng = np.random.default_rng(2)
    for _ in range(100):
        F_begin, F_end, _, _ = random_flows(DemandSpec("range", 1000, 2000), 6, rng)
        assert 1000 <= F_begin <= 2000 and 1000 <= F_end <= 2000


def test_total_vehicles_match_the_mean_flow() -> None:
    # mean arrivals = (F_begin + F_end) / 2 * duration; check over many seeds
    ratios = []
    for seed in range(40):
        ep = random_demand(ROUTES, DemandSpec("range", 1000, 2000), 3600, seed)
        begin, end = (float(x.split("=")[1]) for x in ep.description.split(": ")[1].split(", "))
        ratios.append(len(ep.vehicles) / ((begin + end) / 2))
    assert np.mean(ratios) == pytest.approx(1.0, abs=0.02)


def test_constant_total_rate_fills_both_halves_equally() -> None:
    rng_counts: Counter[bool] = Counter()
    for seed in range(5):
        ep = random_demand(ROUTES, DemandSpec("range", 0, 0), 3600, seed)
        assert ep.vehicles == ()  # zero flow, no vehicle
    spec = DemandSpec("range", 2000, 2000)
    for seed in range(30):
        for v in random_demand(ROUTES, spec, 3600, seed).vehicles:
            rng_counts[v.depart >= 1800] += 1
    # constant total rate 2000 v/h: both halves equal within noise
    assert rng_counts[True] / rng_counts[False] == pytest.approx(1.0, abs=0.05)


def test_linear_ramp_shape() -> None:
    from cvtsc_bench.demand import _poisson_linear

    rng = np.random.default_rng(5)
    times = np.concatenate([_poisson_linear(0.0, 3600.0, 3600.0, rng) for _ in range(50)])
    first, second = (times < 1800).sum(), (times >= 1800).sum()
    assert second / first == pytest.approx(3.0, rel=0.08)  # integral of a ramp: 1/4 vs 3/4


def test_same_spawns_at_every_cav_rate_and_cav_set_grows(tmp_path: Path) -> None:
    ep = random_demand(ROUTES, DemandSpec("range", 2000, 3000), 3600, seed=7)
    assert len(ep.vehicles) > 1500
    rates = [0.1, 0.3, 0.5, 0.7, 0.9]
    cav_sets = [{v.id for v in ep.vehicles if v.is_cav(r)} for r in rates]
    for smaller, larger in itertools.pairwise(cav_sets):
        assert smaller <= larger
    n = len(ep.vehicles)
    for r, cavs in zip(rates, cav_sets, strict=True):
        assert len(cavs) / n == pytest.approx(r, abs=0.05)
    # the route files differ only in vType flags
    texts = []
    for rate in (0.1, 0.9):
        path = tmp_path / f"{rate}.rou.xml"
        write_route_file(path, ep, ROUTES, rate)
        lines = path.read_text().splitlines()[2:]  # past the header comment
        texts.append([x.replace('type="cav"', "").replace('type="hv"', "") for x in lines])
    assert texts[0] == texts[1]


def test_same_seed_gives_byte_identical_route_file(tmp_path: Path) -> None:
    spec = DemandSpec("train", 0, 3000)
    paths = []
    for name, seed in (("a", 3), ("b", 3), ("c", 4)):
        path = tmp_path / f"{name}.rou.xml"
        write_route_file(path, random_demand(ROUTES, spec, 1200, seed), ROUTES, 0.5)
        paths.append(path.read_bytes())
    assert paths[0] == paths[1]
    assert paths[0] != paths[2]


def test_real_counts_follow_table_iii() -> None:
    scenario = get_scenario("tulla")
    table = scenario.counts
    assert table is not None and set(table.periods) == {"morning", "afternoon"}
    assert table.duration("morning") == 8 * 900
    expected = sum(sum(row.values()) for row in table.periods["morning"])
    # Table III morning: N-S 653, N-E 290, S-N 663, S-E 366, E-N 197, E-S 224
    assert expected == 2393
    totals = [
        len(counts_demand(scenario.network().routes, table, "morning", s).vehicles)
        for s in range(20)
    ]
    assert np.mean(totals) == pytest.approx(expected, rel=0.02)
    first = counts_demand(scenario.network().routes, table, "morning", 0)
    by_interval = Counter(int(v.depart // 900) for v in first.vehicles if v.route == "N-S")
    assert by_interval[2] > by_interval[0]  # 101 vs 55 N-S vehicles in those quarters


@pytest.mark.parametrize("text", ["", "abc", "2000-1000", "1000-", "-5", "10 20"])
def test_malformed_demand_is_refused(text: str) -> None:
    with pytest.raises(CvtscError, match="demand"):
        parse_demand(text, ("morning",))


def test_demand_forms() -> None:
    assert parse_demand("1000-2000") == DemandSpec("range", 1000, 2000)
    assert parse_demand("train") == DemandSpec("train", 0, 3000)
    assert parse_demand("morning", ("morning", "afternoon")).period == "morning"


def test_even_arrivals_keep_a_steady_headway_under_a_changing_flow() -> None:
    rng = np.random.default_rng(5)
    steady = _even_linear(900.0, 900.0, 3600.0, rng)
    assert len(steady) == 900 and np.allclose(np.diff(steady), 4.0)
    rising = _even_linear(600.0, 1200.0, 3600.0, rng)
    assert len(rising) == 900  # (600 + 1200) / 2 v/h over one hour
    gaps = np.diff(rising)
    assert gaps[0] == pytest.approx(6.0, abs=0.05) and gaps[-1] == pytest.approx(3.0, abs=0.05)
    assert (np.diff(gaps) < 0).all()  # the headway shrinks as the flow grows
    spec = DemandSpec("range", 1000, 2000)
    even = random_demand(ROUTES, spec, 3600, 8, arrivals_kind="even")
    poisson = random_demand(ROUTES, spec, 3600, 8)
    assert even.description == poisson.description  # the same flows, spaced otherwise
    assert abs(len(even.vehicles) - len(poisson.vehicles)) < 0.1 * len(poisson.vehicles)


def test_a_scenario_overrides_vehicle_type_attributes(tmp_path: Path) -> None:
    path = tmp_path / "r.rou.xml"
    episode = random_demand(ROUTES, DemandSpec("range", 500, 600), 300, 1)
    write_route_file(path, episode, ROUTES, 0.5, (("sigma", "0"), ("jmTimegapMinor", "0.5")))
    types = {t.get("id"): t.attrib for t in ET.parse(path).getroot().iter("vType")}
    for attrs in types.values():
        assert attrs["sigma"] == "0" and attrs["jmTimegapMinor"] == "0.5"
        assert attrs["length"] == "5"  # the rest as shipped
    plain = tmp_path / "p.rou.xml"
    write_route_file(plain, episode, ROUTES, 0.5)
    assert f'<vType id="hv" {VEHICLE_TYPE_ATTRS} ' in plain.read_text()


def test_a_declaration_with_unknown_arrivals_is_one_clear_error(tmp_path: Path) -> None:
    from cvtsc_bench.scenario import _from_declaration

    (tmp_path / "scenario.toml").write_text(
        'name = "x"\nversion = 0\nnet = "x.net.xml"\n[demand]\narrivals = "bursty"\n'
    )
    with pytest.raises(CvtscError, match="arrivals must be one of poisson, even"):
        _from_declaration(tmp_path)


def test_a_declaration_sets_vehicles_arrivals_insertion_and_clearance(tmp_path: Path) -> None:
    from cvtsc_bench.scenario import _from_declaration

    (tmp_path / "scenario.toml").write_text(
        'name = "x"\nversion = 1\nnet = "x.net.xml"\n[demand]\narrivals = "even"\n'
        'depart_speed = "0"\n[vehicles]\nsigma = 0\n[control]\nclearance = true\n'
    )
    scenario = _from_declaration(tmp_path)
    assert (scenario.arrivals, scenario.depart_speed) == ("even", "0")
    assert scenario.vehicle_attributes == (("sigma", "0"),)
    assert scenario.courtesy_clearance
    assert not get_scenario("t3-v0").courtesy_clearance  # the published v0 behaviour
