"""The signalized variant: phases from the road's rules, amber then all-red clearance."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import at_netconverts_width
from tests_support import strip_xml_comments

from cvtsc_bench.actuators import JunctionClearance
from cvtsc_bench.env import ALL_RED, AMBER, CvtscParallelEnv
from cvtsc_bench.scenario import build_signals_net, get_scenario, shipped_scenarios


def test_t3_phases() -> None:
    (inter,) = get_scenario("t3").signals_network().intersections
    assert inter.phase_names() == ["(E-W, W-E, W-S)", "(E-S, E-W)", "(S-E, S-W)"]


@pytest.mark.parametrize("kind", ["signals", "actuated"])
@pytest.mark.parametrize("scenario_id", sorted(shipped_scenarios()))
def test_signalized_net_rebuilds_from_the_committed_net(
    scenario_id: str, kind: str, tmp_path
) -> None:
    scenario = get_scenario(scenario_id)
    built = build_signals_net(scenario, tmp_path / "variant.net.xml", kind)
    assert strip_xml_comments(built.read_text()) == strip_xml_comments(
        scenario.signals_net_file(kind).read_text()
    )


def test_actuated_lights_run_by_themselves(closing: list) -> None:
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1000-2000", duration=300, control="actuated")
    closing.append(env)
    env.reset(seed=3)
    assert env.action_space("C").n == 1
    seen = set()
    released = 0
    while env.agents:
        _, _, _, _, infos = env.step({"C": 0})
        if env.agents:
            seen.add(env.sumo.trafficlight.getRedYellowGreenState("C"))
            assert infos["C"]["needs_action"] is False
            released += len(infos["C"]["released"])
    assert len(seen) >= 3 and released > 50  # SUMO switched phases; traffic flowed


def test_phase_change_passes_amber_then_all_red(closing: list) -> None:
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1000-2000", duration=80, control="signals")
    closing.append(env)
    env.reset(seed=1)
    states, needs = [], []
    for t in range(40):
        _, _, _, _, infos = env.step({"C": 2 if t >= 30 else 0})
        states.append(env.sumo.trafficlight.getRedYellowGreenState("C"))
        needs.append(infos["C"]["needs_action"])
    main_green, side_green = states[29], states[-1]
    assert "G" in main_green and side_green.count("G") == 2
    transition = states[30 : 30 + AMBER + ALL_RED]
    assert all("y" in s for s in transition[:AMBER])
    assert all(set(s) <= {"r"} for s in transition[AMBER:])  # nothing green in t3's change
    assert states[30 + AMBER + ALL_RED] == side_green
    assert not any(needs[30 : 30 + AMBER + ALL_RED - 1])  # no decision while switching


def test_no_cav_flag_under_lights(closing: list) -> None:
    env = CvtscParallelEnv("t3", cav_rate=1.0, demand="1000-2000", duration=60, control="signals")
    closing.append(env)
    observations, _ = env.reset(seed=2)
    for _ in range(50):
        observations, *_ = env.step({"C": 0})
    rows = observations["C"].reshape(-1, 11)
    assert rows[:, 0].sum() > 0 and rows[:, 4].sum() == 0  # vehicles present, CAV flag hidden


def test_phase_usage_diagnostic_counts_changes_and_green() -> None:
    import re
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "experiments" / "phase_usage.py"
    args = ["--scenario", "t3", "--controller", "fixed-time", "--duration", "200"]
    done = subprocess.run([sys.executable, str(script), *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    (line,) = [row for row in done.stdout.splitlines() if row.strip().startswith("C:")]
    changes = int(re.search(r"(\d+) phase changes", line).group(1))
    green = sum(int(s) for s in re.findall(r"phase \d: (\d+) s", line))
    # fixed-time: 30 s main green, 15 s for each other phase, 5 s of clearance per change
    assert changes >= 3 and green + changes * (AMBER + ALL_RED) <= 200 + AMBER + ALL_RED
    rate = float(re.search(r"([\d.]+) changes per 20 s", done.stdout).group(1))
    assert rate == round(changes / (200 / 20), 2)  # one junction: its changes per 20 s


def test_phase_usage_runs_a_users_net() -> None:
    """``--net sumo:RELATIVE``: a net inside the installed SUMO, run as ``run --net`` runs
    it (users' nets' version in the header); its light's program, as SUMO's actuated one."""
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "experiments" / "phase_usage.py"
    args = ["--net", "sumo:tools/game/cross/cross.net.xml", "--controller", "actuated",
            "--demand", "1000-2000", "--duration", "120"]  # fmt: skip
    done = subprocess.run([sys.executable, str(script), *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("custom:cross-v3 actuated 1000-2000")
    assert "phase changes" in done.stdout and "changes per 20 s and junction" in done.stdout


def test_phase_usage_reads_a_program_that_sumo_runs_itself() -> None:
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "experiments"))
    from phase_usage import phase_usage

    usage, _ = phase_usage("t3", "actuated", "1000-2000", 300_000, 300.0)
    ((changes, green),) = usage.values()
    assert changes >= 2 and len(green) >= 2  # the program's green phases, by their index
    assert sum(green.values()) + changes * (AMBER + ALL_RED) <= 300 + AMBER + ALL_RED


def test_phase_usage_summary_is_the_runner_s_and_hysteresis_holds_phases() -> None:
    """The diagnostic's episode summary is ``cvtsc-bench run``'s for the same episode, and
    tl-universal's ``switch_margin`` (a margin no logit gap reaches) changes phase less."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "experiments"))
    from phase_usage import changes_per, phase_usage

    from cvtsc_bench.controllers import load_controller
    from cvtsc_bench.runner import RunConfig, run
    from cvtsc_bench.scenario import get_scenario

    usage, summary = phase_usage("t3", "tl-universal", "1000-2000", 300_000, 300.0)
    ran = run(RunConfig(scenario=get_scenario("t3"), controller="tl-universal", cav_rate=0.5,
                        demand="1000-2000", episodes=1, duration=300.0, seed=300_000,
                        workers=1), progress=False).summary  # fmt: skip
    assert summary["travel_time_mean"] == ran["travel_time_mean"] > 0
    assert summary["throughput"] == ran["throughput"]
    held = load_controller("tl-universal", switch_margin=1e9)
    usage_held, _ = phase_usage("t3", held, "1000-2000", 300_000, 300.0)
    assert changes_per(usage_held, 300.0) < changes_per(usage, 300.0)


def test_program_phases_are_netconvert_s_greens_and_derived_stay_the_default() -> None:
    """``light_phases = "program"``: the added lights' phases are the greens of the program
    netconvert builds (opposing approaches together, permissive turns included); every
    scenario, users' nets too, keeps the phases derived from the road's rules by default."""
    from pathlib import Path

    from cvtsc_bench.scenario import custom_scenario, with_overrides

    net = Path(__file__).resolve().parents[1] / "experiments" / "nets" / "four-way-2lane.net.xml"
    user = custom_scenario(net)
    assert user.light_phases == "derived" and get_scenario("t3").light_phases == "derived"
    (derived,) = user.signals_network().intersections
    (program,) = with_overrides(user, light_phases="program").signals_network().intersections
    assert (len(derived.signal_phases), len(program.signal_phases)) == (7, 2)
    permissive = [
        phase for phase in program.signal_phases
        if any(program.movements[m].yields_to & phase for m in phase)
    ]  # fmt: skip
    assert permissive  # a movement shown green with a foe it yields to
    side = {m.from_edge for m in program.movements if not m.main_road}

    def sharing(inter) -> list:
        return [p for p in inter.signal_phases if {inter.movements[m].from_edge for m in p} >= side]

    assert sharing(program) and not sharing(derived)  # the two side approaches share a green


def _skewed_pair_under_fixed_time(until: float) -> tuple[list, list]:
    """Junction B's collisions and the changes at which it stopped a carried-on green
    (time, links), on the hand-made skewed pair, program phases, fixed-time, seed 710003."""
    from pathlib import Path

    from cvtsc_bench.controllers import load_controller
    from cvtsc_bench.scenario import custom_scenario, with_overrides

    net = Path(__file__).resolve().parents[1] / "experiments" / "nets" / "pair-skewed.net.xml"
    scenario = at_netconverts_width(with_overrides(custom_scenario(net), light_phases="program"))
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="1000-2000", duration=3600,
                           seed=710003, control="signals")  # fmt: skip
    rule = load_controller("fixed-time")
    collisions, stops = [], []
    try:
        observations, infos = env.reset(seed=710003)
        rule.reset(env)
        while env.time < until:
            observations, _, _, _, infos = env.step(rule.act(observations, infos))
            collisions += [(env.time, c.lane, c.collider, c.victim)
                           for c in env.sumo.simulation.getCollisions()]  # fmt: skip
            b = env._agents["B"]
            if b.stopping and b.amber_left == AMBER + ALL_RED - 1:
                stops.append((env.time, sorted(b.stopping)))
    finally:
        env.close()
    return collisions, stops


def test_the_clearance_stops_a_green_that_a_turner_trapped_inside_yields_to(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """On program phases junction B of the skewed pair gives EB's left turn a permissive
    green. A turner still at its point inside the junction when it ends yields to AB's
    right turn into the same exit, whose green carries on through the change: the
    all-red alone cannot clear it. Without more, the clearance holds its 10 s, the next phase
    starts and the turner moves off into the traffic entering on it (t = 1593; SUMO ignores a
    vehicle stuck inside the junction once cross traffic has green, eclipse-sumo/sumo#2975).
    So the clearance stops such a carried-on green for the change as well
    (``JunctionClearance.carried_foes``): no collision. Keeping the next green's links red
    across a vehicle still inside once the hold has run out (``JunctionClearance.crossing``)
    is a second guard: it alone also avoids this collision."""
    collisions, stops = _skewed_pair_under_fixed_time(1595)
    assert collisions == [] and stops == [(1577.0, [4])]
    monkeypatch.setattr(JunctionClearance, "carried_foes", lambda self, agent, target: frozenset())
    collisions, stops = _skewed_pair_under_fixed_time(1595)
    assert collisions == [] and stops == []
    monkeypatch.setattr(JunctionClearance, "crossing", lambda self, tls, state: frozenset())
    collisions, stops = _skewed_pair_under_fixed_time(1595)
    assert collisions == [(1593.0, ":B_3_0", "v00396", "v00609")] and stops == []


def test_light_phases_in_a_declaration_is_checked(tmp_path) -> None:
    from cvtsc_bench.errors import CvtscError
    from cvtsc_bench.scenario import _from_declaration

    folder = get_scenario("t3").directory
    text = (folder / "scenario.toml").read_text() + '\n[control]\nlight_phases = "cycles"\n'
    (tmp_path / "scenario.toml").write_text(text)
    with pytest.raises(CvtscError, match="light_phases must be one of derived, program"):
        _from_declaration(tmp_path)


def test_program_phases_train_on_lights_as_a_users_net_has_them() -> None:
    from cvtsc_bench.learn.config import TrainConfig
    from cvtsc_bench.learn.rollout import episode_scenario
    from cvtsc_bench.scenario import USERS_NET_MIN_GREEN

    plain = episode_scenario(TrainConfig(scenario="mixture", controller="tl"), 5)
    lit = episode_scenario(TrainConfig(scenario="mixture", controller="tl", program_phases=True), 5)
    assert lit.net_file == plain.net_file and plain.id.startswith("random-junction-v1")
    # random-junction-v1 runs as a user's net: junction clearance and minimum green its own
    assert (plain.light_phases, plain.light_clearance) == ("derived", True)
    assert (lit.light_phases, lit.light_clearance) == ("program", True)
    held = episode_scenario(TrainConfig(scenario="mixture", controller="tl", min_green=8.0), 5)
    assert (plain.min_green, held.min_green) == (USERS_NET_MIN_GREEN, 8.0)


def test_a_published_share_of_episodes_keeps_the_net_as_published(tmp_path) -> None:
    """``published_share``: that share of episodes runs each scenario as it declares itself
    (derived phases; a minimum green only where it has its own, as random-junction-v1 has),
    not with the run's overrides; the draw picks no other net, and a share outside 0-1 is
    refused."""
    from dataclasses import replace

    from cvtsc_bench.errors import CvtscError
    from cvtsc_bench.learn.config import TrainConfig
    from cvtsc_bench.learn.rollout import episode_scenario
    from cvtsc_bench.learn.trainer import Trainer

    base = TrainConfig(scenario="mixture", controller="tl", program_phases=True, min_green=5.0)
    seeds = range(40)
    overridden = [episode_scenario(base, s) for s in seeds]
    mixed = [episode_scenario(replace(base, published_share=0.5), s) for s in seeds]
    assert [m.net_file for m in mixed] == [o.net_file for o in overridden]
    assert {(o.light_phases, o.min_green) for o in overridden} == {("program", 5.0)}
    declared = [episode_scenario(TrainConfig(scenario="mixture", controller="tl"), s)
                for s in seeds]  # fmt: skip
    as_declared = [(d.light_phases, d.min_green) for d in declared]
    assert set(as_declared) == {("derived", 0.0), ("derived", 5.0)}  # shipped, generated
    kinds = [(m.light_phases, m.min_green) for m in mixed]
    assert all(k in (("program", 5.0), d) for k, d in zip(kinds, as_declared, strict=True))
    assert ("program", 5.0) in kinds and any(phases == "derived" for phases, _ in kinds)
    published = [episode_scenario(replace(base, published_share=1.0), s) for s in seeds]
    assert [(p.light_phases, p.min_green) for p in published] == as_declared
    with pytest.raises(CvtscError, match="published_share"):
        Trainer(replace(base, published_share=1.5), tmp_path)


def _green_runs(
    controller: str | object, duration: float = 400.0, demand: str = "1500-2500"
) -> list[tuple[int, int]]:
    """(phase, seconds) of each green shown at t3's light in one episode, in order."""
    from cvtsc_bench.controllers import load_controller

    env = CvtscParallelEnv("t3", cav_rate=0.5, demand=demand, duration=duration, seed=5,
                           control="signals")  # fmt: skip
    rule = load_controller(controller) if isinstance(controller, str) else controller
    runs: list[list[int]] = []
    try:
        observations, infos = env.reset(seed=5)
        rule.reset(env)
        while env.agents:
            observations, _, _, _, infos = env.step(rule.act(observations, infos))
            state = env._agents["C"]
            if state.amber_left == 0:  # this second shows a green
                if runs and runs[-1][0] == state.phase and state.green_for > 1:
                    runs[-1][1] += 1
                else:
                    runs.append([state.phase, 1])
    finally:
        env.close()
    return [(phase, seconds) for phase, seconds in runs]


def test_fixed_time_and_max_pressure_greens_last_what_their_docs_say() -> None:
    """fixed-time: 30 s of green for the main road, 15 s for the other phases, the 5 s change
    (``AMBER + ALL_RED``) on top; the first green also holds the first change's 5 s, the
    last one is cut by the episode's end. max-pressure: every green lasts its 30 s minimum."""
    from cvtsc_bench.baselines.signals import CHANGE

    assert CHANGE == AMBER + ALL_RED == 5
    runs = _green_runs("fixed-time")
    assert runs[0] == (0, 30 + CHANGE)
    assert {(p, s) for p, s in runs[1:-1]} == {(0, 30), (1, 15), (2, 15)}
    assert [p for p, _ in runs[:7]] == [0, 1, 2, 0, 1, 2, 0]
    pressured = _green_runs("max-pressure")
    assert len(pressured) >= 3 and all(s >= 30 for _, s in pressured[:-1])


def test_gap_out_holds_greens_within_its_bounds_and_cuts_them_sooner_when_traffic_is_light(
) -> None:  # fmt: skip
    """gap-out: every green lasts from its minimum to its maximum (the run cut by the
    episode's end aside); in light traffic its greens end sooner than in heavy traffic,
    where fixed-time's would not; ``green_phase`` tells controllers the green shown."""
    from cvtsc_bench.baselines.signals import GapOut

    bounded = _green_runs(GapOut(min_green=6.0, max_green=20.0), duration=900)
    lengths = [seconds for _, seconds in bounded[1:-1]]
    assert len(lengths) >= 10 and min(lengths) >= 6 and max(lengths) <= 21
    mean_green = {}
    for demand in ("0-1000", "2000-3000"):
        runs = _green_runs(GapOut(), duration=900, demand=demand)[1:-1]
        mean_green[demand] = sum(s for _, s in runs) / len(runs)
    assert mean_green["0-1000"] < 0.6 * mean_green["2000-3000"]
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1500-2500", duration=30, seed=5,
                           control="signals")  # fmt: skip
    try:
        env.reset(seed=5)
        for _ in range(10):
            env.step({"C": 1})
        assert env.green_phase("C") == (1, 5.0)  # asked at 0 s: 5 s of change, 5 s of green
    finally:
        env.close()
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1500-2500", duration=30, seed=5)
    try:
        env.reset(seed=5)
        with pytest.raises(ValueError, match="drives no phases"):
            env.green_phase("C")
    finally:
        env.close()


def _seconds_a_standing_vehicle_holds_gap_out(moving_speed: float) -> int:
    """Seconds gap-out keeps t3's green once a vehicle on it is stopped near the line."""
    from cvtsc_bench.baselines.signals import GapOut

    rule = GapOut(moving_speed=moving_speed)
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1500-2500", duration=600, seed=5,
                           control="signals")  # fmt: skip
    frozen: int | None = None  # the phase shown when the vehicle was stopped
    held = 0
    try:
        observations, infos = env.reset(seed=5)
        rule.reset(env)
        while env.agents:
            observations, _, _, _, infos = env.step(rule.act(observations, infos))
            phase, green = env.green_phase("C")
            if frozen is not None:
                if phase != frozen:
                    return held
                held += 1
            elif green >= 6:
                movements = env.intersection("C").signal_phases[phase]
                stops_at = {
                    z.id: z.distance - z.speed**2 / 9.0
                    for z in env.zone_vehicles("C")
                    if z.movement in movements and z.on_approach
                }  # at 4.5 m/s2
                near = [v for v, at in stops_at.items() if 2.0 < at < 10.0]
                if near:
                    env.sumo.vehicle.setSpeed(near[0], 0.0)  # it stands there from now on
                    frozen = phase
    finally:
        env.close()
    raise AssertionError("no green was ever cut")


def test_gap_out_extends_a_green_for_moving_vehicles_only() -> None:
    """A vehicle standing at the line (a left turner waiting for a gap, a full exit) does
    not keep a green alive: gap-out moves on once the traffic behind it has stopped too,
    where counting standing vehicles held the green to its 90 s maximum."""
    assert _seconds_a_standing_vehicle_holds_gap_out(0.5) < 40
    assert _seconds_a_standing_vehicle_holds_gap_out(0.0) >= 60


def test_a_minimum_green_holds_every_green_and_asks_no_decision_before() -> None:
    """``min_green``: a controller asking for another phase every second still gets greens
    of at least that many seconds, and ``needs_action`` stays false until then; users' nets
    hold 5 s, the shipped scenarios none (their published behaviour)."""
    from pathlib import Path

    from cvtsc_bench.scenario import USERS_NET_MIN_GREEN, custom_scenario, with_overrides

    net = Path(__file__).resolve().parents[1] / "experiments" / "nets" / "four-way-2lane.net.xml"
    assert custom_scenario(net).min_green == USERS_NET_MIN_GREEN == 5.0
    assert get_scenario("t3").min_green == 0.0
    greens: dict[float, list[int]] = {}
    for hold in (0.0, 8.0):
        held = with_overrides(get_scenario("t3"), min_green=hold)
        env = CvtscParallelEnv(held, cav_rate=0.5, demand="1500-2500", duration=200, seed=5,
                               control="signals")  # fmt: skip
        runs: list[int] = []
        try:
            _, infos = env.reset(seed=5)
            while env.agents:
                state = env._agents["C"]
                if infos["C"]["needs_action"]:
                    assert state.green_for >= hold
                _, _, _, _, infos = env.step({"C": (state.phase + 1) % 3})  # always another
                if state.amber_left == 0:
                    if state.green_for == 1:
                        runs.append(0)
                    runs[-1] += 1
        finally:
            env.close()
        greens[hold] = runs
    assert set(greens[0.0]) == {1}  # every green cut after its first second
    assert len(greens[8.0]) >= 5 and set(greens[8.0][:-1]) == {8}


def test_a_protected_turn_losing_its_priority_goes_yellow_then_red() -> None:
    """SUMO's game/cross under its own program's phases: from the protected lefts (phase 3)
    to the through phase (2) the left arrows (links 5 and 11) turn from G to g; they show
    amber, then red during the all-red, and only the new phase makes them permissive. From
    the through phase to the protected lefts the lefts lose nothing: they stay permissive
    through the change."""
    from cvtsc_bench.scenario import custom_scenario, with_overrides
    from cvtsc_bench.sumo_home import ensure_sumo_home

    cross = Path(ensure_sumo_home() or ".") / "tools" / "game" / "cross" / "cross.net.xml"
    scenario = with_overrides(custom_scenario(cross), light_phases="program")
    env = CvtscParallelEnv(scenario, cav_rate=0.5, control="signals", duration=10)
    try:
        state = env._agents[env.possible_agents[0]]
        assert state.green_states[3] == "rrrrrGrrrrrG" and state.green_states[2] == "rrrGGgrrrGGg"
        state.phase = 3
        assert state.amber_state(2) == "rrrrryrrrrry"
        assert state.clearance_state(2) == "rrrrrrrrrrrr"
        state.phase = 2
        assert state.amber_state(3) == "rrryygrrryyg"
        assert state.clearance_state(3) == "rrrrrgrrrrrg"
    finally:
        env.close()


def test_links_crossing_a_vehicle_stuck_inside_stay_red_until_it_is_out(closing: list) -> None:
    """A vehicle that stands inside the junction on a link gone red (its exit full) beyond
    the all-red's bound: the next green shows, but its links whose way crosses the stuck
    vehicle's lane stay red until it is out (``JunctionClearance.crossing``); then the whole
    green shows. Without it the next phase's traffic drives into the stuck vehicle (random
    grids under fixed-time: a left turner 16 s inside, hit after 12 s of all-red)."""
    from cvtsc_bench.actuators import CLEARANCE_EXTENSION_MAX
    from cvtsc_bench.scenario import with_overrides

    scenario = with_overrides(get_scenario("t3"), light_clearance=True)
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="0-100", duration=200, seed=1,
                           control="signals")  # fmt: skip
    closing.append(env)
    env.reset(seed=1)
    api, agent = env.sumo, env._agents["C"]
    clearance = env._actuator.clearance
    chains = clearance._chain("C")
    main, side = agent.green_states[0], agent.green_states[2]
    # a link green on the main road's phase, red on the side road's, crossing its greens
    lane, link = next(
        (lanes[0], k) for k, lanes in enumerate(chains)
        if main[k] in "Gg" and side[k] == "r" and lanes
        and any(clearance._foes(lanes[0]).intersection(chains[j])
                for j, c in enumerate(side) if c in "Gg")
    )  # fmt: skip
    start, end = api.trafficlight.getControlledLinks("C")[link][0][:2]
    api.route.add("stuck-route", [start.rsplit("_", 1)[0], end.rsplit("_", 1)[0]])
    api.vehicle.add("stuck", "stuck-route", departSpeed="0")
    env.step({"C": 0})
    api.vehicle.moveTo("stuck", lane, 1.0)
    api.vehicle.setSpeed("stuck", 0.0)
    env.step({"C": 0})
    states = []
    for _ in range(AMBER + ALL_RED + CLEARANCE_EXTENSION_MAX + 3):
        env.step({"C": 2})
        states.append(api.trafficlight.getRedYellowGreenState("C"))
    held = agent.held
    shown = states[-1]
    assert held and link not in held and agent.phase == 2
    assert all(shown[k] == "r" for k in held)  # kept red across the stuck vehicle's way
    assert all(shown[k] == side[k] for k in range(len(side)) if k not in held)
    api.vehicle.remove("stuck")
    env.step({"C": 2})
    assert api.trafficlight.getRedYellowGreenState("C") == side and not agent.held


def test_a_program_leaves_its_plan_while_a_stuck_vehicle_is_in_its_next_greens_way(
    closing: list,
) -> None:
    """The same for a program SUMO runs itself (actuated; its all-red is a phase of the
    program): once the all-red's hold has run out, the next green shows with the links
    crossing the stuck vehicle red (the light leaves its program), and the program comes
    back in that green once the vehicle is out."""
    from cvtsc_bench.actuators import CLEARANCE_EXTENSION_MAX, ProgramClearance
    from cvtsc_bench.scenario import with_overrides

    scenario = with_overrides(get_scenario("t3"), light_clearance=True)
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="0-100", duration=400, seed=1,
                           control="actuated")  # fmt: skip
    closing.append(env)
    env.reset(seed=1)
    api, actuator = env.sumo, env._actuator
    assert isinstance(actuator, ProgramClearance)
    tls = env.intersection("C").tls_id
    program, states, _ = actuator._program(tls)
    chains, clearance = actuator.clearance._chain(tls), actuator.clearance
    all_reds = actuator._phases(tls)
    red_at = min(all_reds)  # an all-red phase and the green after it
    green_at = (red_at + 1) % len(states)
    green = states[green_at]

    def crosses_the_green(lanes: tuple[str, ...]) -> bool:
        foes = clearance._foes(lanes[0])
        return any(foes.intersection(chains[j]) for j, c in enumerate(green) if c in "Gg")

    lane = next(lanes[0] for k, lanes in enumerate(chains)
                if green[k] == "r" and lanes and crosses_the_green(lanes))  # fmt: skip
    link = next(k for k, lanes in enumerate(chains) if lanes and lanes[0] == lane)
    start, end = api.trafficlight.getControlledLinks(tls)[link][0][:2]
    api.route.add("stuck-route", [start.rsplit("_", 1)[0], end.rsplit("_", 1)[0]])
    api.vehicle.add("stuck", "stuck-route", departSpeed="0")
    env.step({"C": 0})
    api.vehicle.moveTo("stuck", lane, 1.0)
    api.vehicle.setSpeed("stuck", 0.0)
    masked = None
    for _ in range(300 + CLEARANCE_EXTENSION_MAX):
        env.step({"C": 0})
        if tls in actuator._masked:
            masked = api.trafficlight.getRedYellowGreenState(tls)
            break
    assert masked is not None and masked != green
    assert all(m == g or (m == "r" and g in "Gg") for m, g in zip(masked, green, strict=True))
    api.vehicle.remove("stuck")
    env.step({"C": 0})  # the vehicle is gone after this step: the next one unmasks
    env.step({"C": 0})
    assert tls not in actuator._masked
    assert api.trafficlight.getProgram(tls) == program  # back in its plan, in that green,
    assert api.trafficlight.getPhase(tls) in (green_at, green_at + 1)  # timed by it again


def test_fixed_time_cycles_a_lit_net_s_own_greens_when_asked() -> None:
    from cvtsc_bench.controllers import load_controller
    from cvtsc_bench.scenario import custom_scenario
    from cvtsc_bench.sumo_home import ensure_sumo_home

    cross = custom_scenario(Path(ensure_sumo_home() or ".") / "tools/game/cross/cross.net.xml")
    assert load_controller("fixed-time").controls_on(cross) == "static"  # its own program
    assert load_controller("fixed-time", own_program=0).controls_on(cross) == "signals"


def test_gap_out_s_spillback_guard_serves_no_movement_whose_exit_is_full() -> None:
    """``spillback=S``: vehicles of a movement whose exit edge's standing queue fills S of
    it count for nothing, so a green it moves to always has someone waiting who can leave;
    on a busy corridor that changes some of gap-out's choices."""
    from cvtsc_bench.baselines.signals import GapOut
    from cvtsc_bench.errors import CvtscError

    with pytest.raises(CvtscError, match="spillback"):
        GapOut(spillback=1.5)
    guarded, plain = GapOut(spillback=0.3), GapOut()
    env = CvtscParallelEnv("corridor-v1", cav_rate=0.5, demand="2000-3000", duration=900,
                           seed=5, control="signals")  # fmt: skip
    moved = differed = 0
    try:
        observations, infos = env.reset(seed=5)
        guarded.reset(env)
        plain.reset(env)
        while env.agents:
            actions = guarded.act(observations, infos)
            differed += actions != plain.act(observations, infos)
            for agent, phase in actions.items():
                if phase == env.green_phase(agent)[0]:
                    continue
                moved += 1
                inter = env.intersection(agent)
                free = {m.index for m in inter.movements
                        if guarded.exit_queues.share(m.to_edge) < 0.3}  # fmt: skip
                served = set(inter.signal_phases[phase]) & free
                assert any(z.movement in served and z.distance >= 0
                           for z in env.zone_vehicles(agent))  # fmt: skip
            observations, _, _, _, infos = env.step(actions)
    finally:
        env.close()
    assert moved >= 20 and differed >= 5
