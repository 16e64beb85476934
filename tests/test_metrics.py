"""Episode figures against a tiny hand-computed case, and the same through real SUMO."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from conftest import T3_NET, route_file

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.metrics import passage_rows, summarize, trip_rows
from cvtsc_bench.records import EpisodeRecord, Passage, VehicleRecord
from cvtsc_bench.scenario import custom_scenario

MOVES = {"C": (("W-E", True), ("S-W", False))}


def _vehicle(vid, scheduled, is_cav, movement, release, arrival) -> VehicleRecord:
    v = VehicleRecord(id=vid, scheduled=scheduled, is_cav=is_cav, route=())
    v.passages.append(Passage("C", movement, scheduled, release))
    v.arrival = arrival
    return v


def _record(vehicles, movements=MOVES) -> EpisodeRecord:
    return EpisodeRecord(
        scenario="hand",
        duration=100.0,
        seed=0,
        cav_rate=0.5,
        demand="hand",
        vehicles=tuple(vehicles),
        movements=movements,
        safety={"collisions": 0, "teleports": 1, "emergency_brakes": 2, "emergency_stops": 0},
        sumo_options=(),
    )


def test_hand_computed_single_intersection() -> None:
    record = _record(
        [
            _vehicle("a", 0.0, False, 0, 20.0, 30.0),  # main HV, tt 20
            _vehicle("b", 10.0, True, 0, 40.0, 50.0),  # main CAV, tt 30
            _vehicle("c", 20.0, False, 1, 80.0, None),  # side, tt 60
            _vehicle("d", 50.0, True, 1, None, None),  # side, not released: 100 - 50
        ]
    )
    s = summarize(passage_rows(record, 0), trip_rows(record, 0), [record.safety])
    assert s["vehicles"] == 4 and s["due"] == 4 and s["released"] == 3
    assert s["throughput"] == pytest.approx(0.75)
    assert s["travel_time_mean"] == pytest.approx(40.0)
    assert s["travel_time_std"] == pytest.approx(math.sqrt(250.0))
    assert s["released_travel_time_mean"] == pytest.approx(110.0 / 3)
    assert s["released_travel_time_std"] == pytest.approx(math.sqrt(2600.0 / 9))
    g = s["groups"]
    assert g["main_hv"]["due"] == 1 and g["main_hv"]["travel_time_mean"] == pytest.approx(20.0)
    assert g["main_cav"]["travel_time_mean"] == pytest.approx(30.0)
    assert g["side"]["throughput"] == pytest.approx(0.5)
    assert g["side"]["travel_time_mean"] == pytest.approx(55.0)
    assert g["side"]["released_travel_time_median"] == pytest.approx(60.0)
    # trips: 30, 40, 100-20, 100-50
    assert s["trip_time_mean"] == pytest.approx(50.0)
    assert s["arrived"] == 2
    assert s["teleports"] == 1 and s["emergency_brakes"] == 2
    assert "intersections" not in s


def test_hand_computed_two_intersections() -> None:
    v = VehicleRecord(id="a", scheduled=0.0, is_cav=False, route=())
    v.passages += [Passage("J1", 0, 0.0, 20.0), Passage("J2", 0, 20.0, 45.0)]
    w = VehicleRecord(id="b", scheduled=5.0, is_cav=True, route=())
    w.passages += [Passage("J1", 1, 5.0, None)]
    moves = {"J1": (("W-E", True), ("S-W", False)), "J2": (("W-E", True),)}
    record = _record([v, w], moves)
    s = summarize(passage_rows(record, 0), trip_rows(record, 0), [record.safety])
    j1, j2 = s["intersections"]["J1"], s["intersections"]["J2"]
    assert j1["due"] == 2 and j1["throughput"] == pytest.approx(0.5)
    assert j1["travel_time_mean"] == pytest.approx((20.0 + 95.0) / 2)
    assert j2["travel_time_mean"] == pytest.approx(25.0)
    assert s["throughput"] == pytest.approx(2 / 3)


def test_real_run_travel_time_is_release_minus_scheduled_spawn(
    tmp_path: Path, closing: list
) -> None:
    # two vehicles scheduled in the same second on one lane: the second is inserted late,
    # and its insertion delay must count
    routes = route_file(tmp_path / "r.rou.xml", [("a", "hv", "W-E", 3.0), ("b", "hv", "W-E", 3.0)])
    env = CvtscParallelEnv(custom_scenario(T3_NET, routes), cav_rate=None, duration=60)
    closing.append(env)
    env.reset(seed=0)
    released: dict[str, tuple[float, float]] = {}
    while env.agents:
        _, _, _, _, infos = env.step({"C": 0})
        for vid, tau in infos["C"]["released"]:
            released[vid] = (env.time, tau)
    for vid in ("a", "b"):
        t, tau = released[vid]
        assert tau == pytest.approx(t - 3.0)
    assert released["b"][1] > released["a"][1]  # waited for insertion
    rows = passage_rows(env.episode_record(), 0)
    assert {r["vehicle"]: r["travel_time"] for r in rows} == {
        vid: pytest.approx(tau) for vid, (_, tau) in released.items()
    }
