"""A collision never pays: vehicles it removes count as never released, to the episode's end."""

from __future__ import annotations

from itertools import takewhile
from pathlib import Path

import pytest
from conftest import T3_NET, at_netconverts_width, route_file

from cvtsc_bench import actuators
from cvtsc_bench.actuators import ALL_RED, CLEARANCE_EXTENSION_MAX, JunctionClearance
from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.metrics import passage_rows, trip_rows
from cvtsc_bench.runner import RunConfig, control_of, observation_of, run
from cvtsc_bench.scenario import (
    ACTUATED_ALL_RED,
    Scenario,
    custom_scenario,
    get_scenario,
    with_overrides,
)
from cvtsc_bench.sumo_home import ensure_sumo_home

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


def test_road_signs_one_corridor_collision_comes_from_sumo_impatience() -> None:
    """The board's only collision under road signs (corridor-v0, 1500-2500 v/h, episode 7,
    seed 302007): a side-road driver grown impatient over a long wait (SUMO's
    ``--time-to-impatience``, 300 s in SUMO 1.28) forces its way into the main road at J3.
    Without impatience it does not happen; corridor-v1 runs without it (v0 keeps it)."""
    found = {}
    for extra in ((), ("--time-to-impatience", "1000000")):
        env = CvtscParallelEnv(
            "corridor-v0", cav_rate=0.5, demand="1500-2500", seed=302007, sumo_options=extra
        )
        try:
            env.reset(seed=302007)
            while env.agents:
                env.step({a: 0 for a in env.agents})
            found[extra] = env.episode_record().collisions
        finally:
            env.close()
    (collision,) = found[()]
    assert (collision.time, collision.junction) == (1350.0, "J3")
    assert {collision.collider, collision.victim} == {"v00385", "v00817"}  # side S3, main E
    assert found[("--time-to-impatience", "1000000")] == ()


def _impatient_left_turner(tmp_path: Path, impatience: float) -> tuple:
    """Four cars on t3's one junction, no CAV, road signs, no randomness (sigma 0), the state
    of corridor-v0's J3 ten seconds before its collision (seed 302007, t=1340; printed by
    ``experiments/impatience_state.py``; the same distances from the stop line): a side-road
    left turner stands at the line; two main-road cars cross the junction ahead of a
    main-road left turner, into an exit whose queue crawls at 1.2 m/s (the queue of J2 in
    the corridor, held here by setting their speed once they are on it)."""
    routes = tmp_path / "impatience.rou.xml"
    routes.write_text("\n".join([
        "<routes>",
        '<vType id="car" length="5" minGap="2.5" accel="2.6" decel="4.5" sigma="0"/>',
        f'<vType id="waited" length="5" minGap="2.5" accel="2.6" decel="4.5" sigma="0" '
        f'impatience="{impatience}"/>',
        '<vehicle id="side" type="waited" depart="0" departPos="235.2" departSpeed="0">'
        '<route edges="S2C C2W"/></vehicle>',
        '<vehicle id="ahead1" type="car" depart="0" departPos="last" departSpeed="2.0">'
        '<route edges="E2C C2W"/></vehicle>',
        '<vehicle id="ahead2" type="car" depart="0" departPos="last" departSpeed="3.99">'
        '<route edges="E2C C2W"/></vehicle>',
        '<vehicle id="turner" type="car" depart="0" departPos="232.38" departSpeed="3.56">'
        '<route edges="E2C C2S"/></vehicle>',
        "</routes>",
    ]) + "\n")  # fmt: skip
    scenario = at_netconverts_width(custom_scenario(T3_NET, routes))
    env = CvtscParallelEnv(scenario, cav_rate=None, duration=15.0,
                           seed=1, sumo_options=("--time-to-impatience", "0"))  # fmt: skip
    try:
        env.reset(seed=1)
        env.step({"C": 0})
        env.sumo.vehicle.moveTo("ahead1", ":C_0_0", 11.46)  # inside the junction, as at J3
        env.sumo.vehicle.moveTo("ahead2", ":C_0_0", 1.69)
        while env.agents:
            for vid in ("ahead1", "ahead2"):
                if env.sumo.vehicle.getRoadID(vid) == "C2W":
                    env.sumo.vehicle.setSpeed(vid, 1.2)
            env.step({"C": 0})
        return env.episode_record().collisions
    finally:
        env.close()


def test_minimal_reproduction_an_impatient_side_road_driver_cuts_off_a_left_turner(
    tmp_path: Path,
) -> None:
    """SUMO's driver impatience lets a side-road left turner enter the junction just after
    the main road's left turner has: both crawl behind the slow exit and meet inside the
    junction. A patient driver waits. The impatience is the vType's here (0.26, what the
    corridor's driver had grown to over its wait; ``--time-to-impatience 0`` so it does not
    grow). corridor-v1 runs without impatience."""
    (collision,) = _impatient_left_turner(tmp_path, impatience=0.26)
    assert (collision.collider, collision.victim, collision.lane) == ("side", "turner", ":C_3_0")
    assert _impatient_left_turner(tmp_path, impatience=0.0) == ()


def _collisions_until(
    scenario: Scenario, controller, seed: int, until: float, **settings: object
) -> int:
    """Collisions in the first ``until`` s of an episode (``settings``: cav_rate, demand,
    duration; by default 50 % CAVs, 2000-3000 v/h, one hour)."""
    settings = {"cav_rate": 0.5, "demand": "2000-3000", "duration": 3600, **settings}
    env = CvtscParallelEnv(scenario, seed=seed, control=control_of(controller, scenario),
                           observation=observation_of(controller, scenario),
                           **settings)  # fmt: skip
    collisions = 0
    try:
        observations, infos = env.reset(seed=seed)
        controller.reset(env)
        while env.time < until:
            observations, _, _, _, infos = env.step(controller.act(observations, infos))
            collisions += env.sumo.simulation.getCollidingVehiclesNumber() // 2
    finally:
        env.close()
    return collisions


def _courteous_collisions_until(scenario: Scenario, seed: int, until: float) -> int:
    return _collisions_until(scenario, load_controller("courteous"), seed, until)


def test_courtesy_clearance_keeps_a_resumed_cav_out_of_a_busy_junction() -> None:
    """On a two-lane four-way (experiments/nets/four-way-2lane), seed 800000: the rule frees
    the side road's S-W left turn, then a moment later lets a halted W-N CAV go; SUMO lets the
    CAV, resuming from its stop at the line, drive into the turner already crossing (t=339).
    With the clearance (on for users' nets) its stop holds until the junction is clear."""
    net = Path(__file__).resolve().parents[1] / "experiments" / "nets" / "four-way-2lane.net.xml"
    safe = at_netconverts_width(custom_scenario(net))
    assert safe.courtesy_clearance
    unsafe = with_overrides(safe, courtesy_clearance=False)
    assert _courteous_collisions_until(unsafe, 800000, 345.0) == 1
    assert _courteous_collisions_until(safe, 800000, 345.0) == 0


def test_random_junction_v1_keeps_the_universal_agents_released_cav_out() -> None:
    """random-junction-v0 has neither clearance. There (net 457, 18 % CAVs, 0-1000 v/h,
    seed 900000) universal-s13 halts a main-road CAV at J0 and a side-road CAV that yields
    to it goes; one second later the agent lets the main-road CAV go into it (t=921). v1 is
    the same net with both clearances on, as on a user's net: its stop holds until the
    junction is clear."""
    agent = Path(__file__).resolve().parents[1] / "training" / "universal-s13" / "best.pt"
    found = {}
    for name in ("random-junction-v0:457", "random-junction-v1:457"):
        scenario = get_scenario(name)
        controller = load_controller("cvtsc-universal", agent_file=str(agent))
        found[scenario.id, scenario.courtesy_clearance] = _collisions_until(
            scenario, controller, 900000, 925, cav_rate=0.1831, demand="0-1000", duration=1200
        )
    assert found == {("random-junction-v0:457", False): 1, ("random-junction-v1:457", True): 0}


def test_random_junction_v2_turn_pockets_keep_road_signs_from_colliding() -> None:
    """On v1's net 69 (turn pockets before a four-way) SUMO collides under plain road signs:
    the main straight, moved a lane sideways inside the junction, runs into the opposite
    left turner waiting there. v2 builds its nets with the roadCenter lane spread; the same
    episode there has none, and about the same travel time."""
    found = {}
    for name in ("random-junction-v1:69", "random-junction-v2:69"):
        config = RunConfig(get_scenario(name), "rs", cav_rate=0.5, demand="1000-2000",
                           episodes=1, duration=600.0, seed=760069)  # fmt: skip
        found[name] = run(config, progress=False).summary
    before, after = found["random-junction-v1:69"], found["random-junction-v2:69"]
    assert (before["collisions"] > 0, after["collisions"]) == (True, 0)
    assert abs(after["travel_time_mean"] / before["travel_time_mean"] - 1) < 0.1


def test_random_junction_v3_internal_junctions_keep_road_signs_from_colliding() -> None:
    """On v2's net 38 (no turn pockets) SUMO collides under plain road signs within the
    first half hour: a main-road left turner drives into a side-road vehicle waiting inside
    the junction at one of netconvert's internal junctions, placed for a 1.8 m wide vehicle.
    v3 builds the same layout with them placed for a 2.5 m one; the same episode has none."""
    found = {}
    for name in ("random-junction-v2:38", "random-junction-v3:38"):
        config = RunConfig(get_scenario(name), "rs", cav_rate=0.5, demand="1000-2000",
                           episodes=1, duration=1800.0, seed=760038)  # fmt: skip
        found[name] = run(config, progress=False).summary["collisions"]
    assert found == {"random-junction-v2:38": 1, "random-junction-v3:38": 0}


def test_the_entry_guard_keeps_a_main_road_left_turner_out_while_a_side_vehicle_crosses(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """On v1's net 173 (three junctions, no turn pockets) the rule halts a main straight at
    J2 (t = 2615 s on); a side-road straight goes into the gap and waits inside the junction,
    and an oncoming main-road left turner, a CAV the halt does not concern, drives into it
    (t = 2631 s; traced). Road signs do not collide there. The courtesy clearance's entry
    guard (``actuators.CourtesyStops._guard_entries``) stops such a CAV at its line while
    the side vehicle is inside: no collision, and about the same travel time."""
    found = {}
    for guard in (False, True):
        if not guard:
            monkeypatch.setattr(actuators, "GUARD_RANGE", -1.0)  # no CAV is near enough
        else:
            monkeypatch.undo()
        config = RunConfig(get_scenario("random-junction-v1:173"), "courteous",
                           cav_rate=0.5, demand="1000-2000", episodes=1, duration=3600.0,
                           seed=760173)  # fmt: skip
        found[guard] = run(config, progress=False).summary
    assert (found[False]["collisions"], found[True]["collisions"]) == (1, 0)
    assert abs(found[True]["travel_time_mean"] / found[False]["travel_time_mean"] - 1) < 0.05


def test_cvtsc_corridor_collision_on_the_board_is_a_resumed_cav() -> None:
    """The board's one cvtsc collision (corridor-v0, 500-1500 v/h, 30 % CAVs, seed 300007)
    goes with the courtesy clearance, and the jam behind it too."""
    found = {}
    for clearance in (False, True):
        scenario = with_overrides(get_scenario("corridor-v0"), courtesy_clearance=clearance)
        config = RunConfig(scenario, "cvtsc", cav_rate=0.3, demand="500-1500", episodes=1,
                           duration=3600.0, seed=300007)  # fmt: skip
        found[clearance] = run(config, progress=False).summary
    assert (found[False]["collisions"], found[True]["collisions"]) == (1, 0)
    assert found[True]["travel_time_mean"] < found[False]["travel_time_mean"] / 5


def _actuated_corridor(
    seed: int, demand: str, until: float, impatience: bool, light_clearance: bool = False
) -> tuple:
    """(collisions as (time, colliding lane, collider, victim), whether J2's side-road green
    ever began with a main-road left turner standing inside the junction, the longest all-red
    at J2 in s) of an actuated corridor-v0 episode (one hour of demand), watched until
    ``until``; ``light_clearance``: with the junction clearance."""
    extra = () if impatience else ("--time-to-impatience", "1000000")
    scenario = with_overrides(get_scenario("corridor-v0"), light_clearance=light_clearance)
    env = CvtscParallelEnv(scenario, cav_rate=0.3, demand=demand, seed=seed,
                           sumo_options=extra, control="actuated")  # fmt: skip
    collisions, trapped, before, all_red, longest = [], False, "", 0, 0
    try:
        env.reset(seed=seed)
        while env.time < until:
            began = env.time  # the step in which a collision happens, as the record has it
            env.step({a: 0 for a in env.agents})
            api = env._api
            collisions += [(began, c.lane, c.collider, c.victim)
                           for c in api.simulation.getCollisions()]  # fmt: skip
            state = api.trafficlight.getRedYellowGreenState("J2")
            if state == "GGGrrr" and before == "rrrrrr":  # the side road's green begins
                inside = [v for v in api.lane.getLastStepVehicleIDs(":J2_5_0")
                          if api.vehicle.getSpeed(v) < 0.1]  # fmt: skip
                trapped = trapped or bool(inside)
            all_red = all_red + 1 if state == "rrrrrr" else 0
            longest = max(longest, all_red)
            before = state
        return collisions, trapped, longest
    finally:
        env.close()


def test_an_actuated_corridor_collision_is_a_left_turner_trapped_in_the_junction() -> None:
    """Of actuated's three corridor-v0 collisions on the board, two go without SUMO's
    impatience (as road signs' one); the third (1500-2500 v/h, episode 9, seed 302009) does
    not: a main-road left turner (J1 -> N2, permissive) stands at its waiting point inside J2
    through amber and all-red, and when the side road's green begins it moves off into the
    side road's left turner entering on that green. SUMO's junction model lets both go: a
    known limitation of permissive turns, documented rather than hidden."""
    assert _actuated_corridor(301006, "1000-2000", 3480.0, impatience=False)[0] == []
    collisions, trapped, _ = _actuated_corridor(302009, "1500-2500", 2706.0, impatience=False)
    ((time, lane, collider, victim),) = collisions
    assert (time, lane, {collider, victim}) == (2705.0, ":J2_1_0", {"v01391", "v01320"})
    assert trapped


def test_the_junction_clearance_holds_the_all_red_until_the_trapped_turner_is_out() -> None:
    """The same episode with the junction clearance (``actuators.JunctionClearance``, on in
    corridor-v1): J2's all-red lasts past its 2 s while the turner is inside, the side road's
    green never begins with it there, and nobody collides."""
    collisions, trapped, longest = _actuated_corridor(
        302009, "1500-2500", 2720.0, impatience=False, light_clearance=True
    )
    assert collisions == [] and not trapped
    assert ACTUATED_ALL_RED < longest <= ACTUATED_ALL_RED + CLEARANCE_EXTENSION_MAX


def test_the_envs_own_all_red_waits_for_a_vehicle_inside_the_junction() -> None:
    """The env's phases (``signals``) get the same clearance: a vehicle held inside the
    junction as its link goes amber keeps the all-red on, up to the bound; without the
    clearance the all-red lasts its ALL_RED s. Past the bound, with the vehicle still
    there, the next green keeps red the links whose way crosses it."""
    lengths, held = {}, {}
    for clearance in (False, True):
        scenario = with_overrides(get_scenario("t3-v0"), light_clearance=clearance)
        env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="2000-3000", seed=3,
                               control="signals", duration=600)  # fmt: skip
        try:
            env.reset(seed=3)
            api, (light,) = env._api, env.possible_agents
            links = api.trafficlight.getControlledLinks(light)
            states: list[str] = []
            changing: list[bool] = []
            held_at = None
            while env.agents and (held_at is None or len(states) < held_at + 20):
                env.step({light: int(env.time // 30) % 2})
                states.append(api.trafficlight.getRedYellowGreenState(light))
                changing.append(env._agents[light].amber_left > 0)
                if held_at is None and "y" in states[-1]:  # hold one on a link going amber
                    inside = [v for link, sig in zip(links, states[-1], strict=True)
                              if sig == "y" and link
                              for v in api.lane.getLastStepVehicleIDs(link[0][2])]  # fmt: skip
                    if inside:
                        api.vehicle.setSpeed(inside[0], 0.0)
                        held_at = len(states) - 1
        finally:
            env.close()
        assert held_at is not None
        after = list(zip(states[held_at:], changing[held_at:], strict=True))
        begins = next(k for k, (st, _) in enumerate(after) if "y" not in st)
        all_red = (after[begins][0], True)  # the all-red shown, the change still under way
        lengths[clearance] = len(list(takewhile(all_red.__eq__, after[begins:])))
        held[clearance] = env._agents[light].held
    assert lengths == {False: ALL_RED, True: ALL_RED + CLEARANCE_EXTENSION_MAX}
    assert not held[False] and held[True]


COLLIDED = [  # every corridor-v0 board episode with a collision, and the first v1 run's one
    ("actuated", 0.3, "1000-2000", 301006),
    ("actuated", 0.3, "1500-2500", 302001),
    ("actuated", 0.3, "1500-2500", 302009),
    ("cvtsc", 0.3, "500-1500", 300007),
    ("rs", 0.3, "1500-2500", 302007),
    # releasing halted main-road CAVs at J1 set off a side-road and a main-road left turner,
    # both waiting inside the junction, into each other (the clearance's first version)
    ("cvtsc", 0.7, "1500-2500", 302006),
]


@pytest.mark.parametrize(("controller", "cav_rate", "demand", "seed"), COLLIDED)
def test_corridor_v1_replays_the_collided_episodes_without_a_collision(
    controller: str, cav_rate: float, demand: str, seed: int
) -> None:
    config = RunConfig(get_scenario("corridor-v1"), controller, cav_rate=cav_rate, demand=demand,
                       episodes=1, duration=3600.0, seed=seed)  # fmt: skip
    assert run(config, progress=False).summary["collisions"] == 0


CROSS = Path(ensure_sumo_home() or ".") / "tools" / "game" / "cross" / "cross.net.xml"
LIGHT_AGENT = Path(__file__).parent.parent / "training" / "tl-universal-s0" / "best.pt"


def _cross_collisions(until: float) -> list[tuple[float, list[str]]]:
    """(time, colliding vehicles) of the layout-free light agent on SUMO's game/cross with its
    own program's phases and a 5 s minimum green, the second episode (seed 710001) of
    ``experiments/lights_zero_shot.py --real game/cross --light-phases program --min-green
    5``, without the junction clearance: the collision below needs no vehicle trapped inside,
    and the clearance's holds (since its chains follow a turn's every internal lane) change the
    traffic enough that this seed no longer meets it."""
    scenario = with_overrides(custom_scenario(CROSS), light_clearance=False, min_green=5.0,
                              light_phases="program", internal_junction_width=None)  # fmt: skip
    agent = load_controller("tl-universal", agent_file=str(LIGHT_AGENT))
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="1000-2000", duration=3600,
                           seed=710001, control=control_of(agent, scenario),
                           observation=observation_of(agent, scenario))  # fmt: skip

    def colliding(env: CvtscParallelEnv) -> list[tuple[float, list[str]]]:
        found = sorted(env.sumo.simulation.getCollidingVehiclesIDList())
        return [(env.time, found)] if found else []

    return _play_until(env, agent, 710001, until, colliding)


def _play_until(env: CvtscParallelEnv, controller, seed: int, until: float, seen) -> list:
    """Play ``controller`` from ``reset(seed)`` until ``until`` s; ``seen(env)`` -> what to
    keep of each step; the env closed at the end."""
    found: list = []
    try:
        observations, infos = env.reset(seed=seed)
        controller.reset(env)
        while env.time < until:
            observations, _, _, _, infos = env.step(controller.act(observations, infos))
            found += seen(env)
    finally:
        env.close()
    return found


def test_a_protected_turn_losing_its_priority_shows_amber_and_all_red(monkeypatch) -> None:
    """From the protected lefts (phase 3, ``rrrrrGrrrrrG``) to the through phase (2,
    ``rrrGGgrrrGGg``) the lefts stayed green through the change and turned permissive just as
    the oncoming through traffic got its green: a left turner coming on at speed met a
    through car at t = 2823 s. A protected turn now goes yellow, then red, like a yellow
    arrow, when it loses its priority."""
    import cvtsc_bench.agent as agent

    fixed = _cross_collisions(2830.0)
    monkeypatch.setattr(agent, "_stops", lambda now, nxt, stopping: nxt == "r" or stopping)
    before = _cross_collisions(2830.0)
    assert before == [(2824.0, ["v01085", "v01100"])]  # the step from 2823 s
    assert fixed == []


KUEHNE = Path(ensure_sumo_home() or ".") / "tools" / "game" / "kuehne" / "kuehne.net.xml"


def _kuehne_collisions(until: float) -> list[tuple[float, str]]:
    """(time, lane) of each collision under max-pressure on SUMO's game/kuehne, its own
    program's phases, a 5 s minimum green and the junction clearance, seed 710000: the first
    episode of ``experiments/lights_zero_shot.py --real kuehne --light-phases program
    --min-green 5``."""
    scenario = with_overrides(custom_scenario(KUEHNE), light_clearance=True, min_green=5.0,
                              light_phases="program", internal_junction_width=None)  # fmt: skip
    rule = load_controller("max-pressure")
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="1000-2000", duration=3600,
                           seed=710000, control="signals")  # fmt: skip

    def collisions(env: CvtscParallelEnv) -> list[tuple[float, str]]:
        return [(env.time, c.lane) for c in env.sumo.simulation.getCollisions()]

    return _play_until(env, rule, 710000, until, collisions)


def test_the_junction_clearance_sees_a_turner_on_every_internal_lane_of_its_turn(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A left turn that waits inside the junction crosses it on two internal lanes: up to its
    waiting point and beyond it (SUMO's internal junction). The clearance must follow a
    link's via lane to the second. Watching the first alone, the all-red at kuehne's B1 ended
    once a trapped turner had passed its waiting point and was still crossing, and the next
    phase's traffic met it (t = 2885 s)."""
    assert _kuehne_collisions(2890.0) == []
    chains = JunctionClearance._chain
    first_lane_only = lambda self, tls: [chain[:1] for chain in chains(self, tls)]  # noqa: E731
    monkeypatch.setattr(JunctionClearance, "_chain", first_lane_only)
    assert _kuehne_collisions(2890.0) == [(2885.0, ":B1_2_0")]
