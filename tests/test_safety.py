"""A collision never pays: vehicles it removes count as never released, to the episode's end."""

from __future__ import annotations

from pathlib import Path

from conftest import T3_NET, route_file

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.metrics import passage_rows, trip_rows
from cvtsc_bench.scenario import custom_scenario

DURATION = 80.0


def crash_episode(tmp_path: Path, side_depart: float):
    """A main-road car W-E and a side-road left-turner S-W told to ignore right of way and
    safe speeds (SUMO's speed mode 0): with this timing they meet inside the junction."""
    routes = route_file(
        tmp_path / "crash.rou.xml", [("main", "hv", "W-E", 0.0), ("side", "hv", "S-W", side_depart)]
    )
    env = CvtscParallelEnv(custom_scenario(T3_NET, routes), duration=DURATION, seed=0)
    try:
        env.reset(seed=0)
        while env.agents:
            if "side" in env._api.vehicle.getIDList():
                env._api.vehicle.setSpeedMode("side", 0)
            env.step({a: 0 for a in env.agents})
        return env.episode_record()
    finally:
        env.close()


def test_vehicles_removed_by_a_collision_count_until_the_episode_ends(tmp_path: Path) -> None:
    record = crash_episode(tmp_path, side_depart=7.0)
    assert record.safety["collisions"] == 1
    (collision,) = record.collisions
    assert collision.junction == "C" and {collision.collider, collision.victim} == {"main", "side"}
    for v in record.vehicles:
        assert v.collided and v.arrival is None
    passages = passage_rows(record, 0)
    assert {(p["vehicle"], p["released"]) for p in passages} == {("main", 0), ("side", 0)}
    assert {p["vehicle"]: p["travel_time"] for p in passages} == {"main": 80.0, "side": 73.0}
    assert all(t["arrived"] == 0 and t["trip_time"] == DURATION - t["scheduled"]
               for t in trip_rows(record, 0))  # fmt: skip


def test_the_same_pair_without_a_crash_is_released(tmp_path: Path) -> None:
    record = crash_episode(tmp_path, side_depart=8.0)  # a second later: no collision
    assert record.safety["collisions"] == 0 and not record.collisions
    assert all(not v.collided and v.arrival is not None for v in record.vehicles)
    crashed = crash_episode(tmp_path, side_depart=7.0)
    fine = sum(p["travel_time"] for p in passage_rows(record, 0))
    worse = sum(p["travel_time"] for p in passage_rows(crashed, 0))
    assert worse > fine  # the collision makes the score worse, never better
