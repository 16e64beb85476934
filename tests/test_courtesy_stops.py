"""Stop-command semantics on the t3 net with hand-placed vehicles (no driver noise)."""

from __future__ import annotations

from pathlib import Path

from conftest import T3_NET, route_file

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.scenario import custom_scenario

HALT_W_E = 1  # action (W-E)
HALT_ALL_MAIN = 3  # action (W-E, E-W, E-S)


def _env(tmp_path: Path, vehicles, closing: list, duration: float = 120) -> CvtscParallelEnv:
    routes = route_file(tmp_path / "r.rou.xml", vehicles)
    env = CvtscParallelEnv(custom_scenario(T3_NET, routes), cav_rate=None, duration=duration)
    closing.append(env)
    env.reset(seed=0)
    return env


def _zone(env: CvtscParallelEnv, vid: str):
    return next((z for z in env.zone_vehicles("C") if z.id == vid), None)


def test_halted_cav_waits_at_the_line_and_release_cancels_the_stop(
    tmp_path: Path, closing: list
) -> None:
    env = _env(tmp_path, [("cav1", "cav", "W-E", 0), ("hv1", "hv", "E-W", 0)], closing)
    released: dict[str, float] = {}
    for _ in range(60):
        _, _, _, _, infos = env.step({"C": HALT_ALL_MAIN})
        released.update(infos["C"]["released"])
    cav = _zone(env, "cav1")
    assert cav is not None, "the halted CAV must still be in the zone"
    assert 0.0 <= cav.distance < 1.0 and cav.speed < 0.1  # standing at the stop line
    assert env.halted_vehicles("C") == ["cav1"]
    assert "hv1" in released  # the HV on a halted movement is never commanded
    # back to road signs: the stop is cancelled and the CAV goes
    for _ in range(15):
        _, _, _, _, infos = env.step({"C": 0})
        released.update(infos["C"]["released"])
    assert "cav1" in released
    assert env.halted_vehicles("C") == []


def test_cav_too_close_to_stop_comfortably_ignores_the_command(
    tmp_path: Path, closing: list
) -> None:
    env = _env(tmp_path, [("cav1", "cav", "W-E", 0)], closing)
    action = 0
    released = {}
    commanded = False
    for _ in range(40):
        _, _, _, _, infos = env.step({"C": action})
        released.update(infos["C"]["released"])
        commanded |= bool(env.halted_vehicles("C"))
        cav = _zone(env, "cav1")
        if cav is not None and 0 < cav.distance < 15.0 and cav.speed > 10.0:
            action = HALT_W_E  # braking needs v^2 / (2 * 4.5) > 11 m: too late
    assert action == HALT_W_E
    assert "cav1" in released
    assert not commanded


def test_only_cavs_on_halted_movements_before_the_line_are_touched(
    tmp_path: Path, closing: list
) -> None:
    env = _env(tmp_path, [("side", "cav", "S-W", 0), ("main", "cav", "W-E", 30)], closing)
    released = {}
    for _ in range(45):
        _, _, _, _, infos = env.step({"C": HALT_W_E})
        released.update(infos["C"]["released"])
        # the side-road CAV is on a yielding movement: never halted
        assert "side" not in env.halted_vehicles("C")
    assert "side" in released
    assert env.halted_vehicles("C") == ["main"]


def test_vehicle_inside_the_junction_is_never_stopped(tmp_path: Path, closing: list) -> None:
    env = _env(tmp_path, [("cav1", "cav", "W-E", 0)], closing)
    for _ in range(40):
        cav = _zone(env, "cav1")
        action = HALT_W_E if cav is not None and cav.distance < 0 else 0
        _, _, _, _, infos = env.step({"C": action})
        assert env.halted_vehicles("C") == []
        if infos["C"]["released"]:
            break
    assert [vid for vid, _ in infos["C"]["released"]] == ["cav1"]


def test_needs_action_only_with_a_cav_in_the_zone(tmp_path: Path, closing: list) -> None:
    env = _env(tmp_path, [("hv1", "hv", "W-E", 0), ("cav1", "cav", "E-W", 40)], closing)
    seen_hv_only = seen_cav = False
    for _ in range(70):
        _, _, _, _, infos = env.step({"C": 0})
        ids = {z.id for z in env.zone_vehicles("C")}
        if ids == {"hv1"}:
            seen_hv_only = True
            assert infos["C"]["needs_action"] is False
        if "cav1" in ids:
            seen_cav = True
            assert infos["C"]["needs_action"] is True
    assert seen_hv_only and seen_cav
