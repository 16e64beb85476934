"""Copies of a running episode (``cvtsc_bench/branching.py``) and the ``lookahead`` controller
that plans with them, on real SUMO."""

from __future__ import annotations

import pytest

from cvtsc_bench.baselines.lookahead import (
    FOLLOW_BASE,
    BranchHelper,
    FreeFlowTime,
    Lookahead,
    SpecialistOrLookahead,
    ZoneArrivals,
    allowed_actions,
    vehicle_seconds_now,
)
from cvtsc_bench.branching import EXACT_OPTIONS, save_point
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError


def _busy_t3(tmp_path, **options):
    """t3 in heavy traffic, stepped under road signs until an agent may halt someone."""
    env = CvtscParallelEnv("t3", cav_rate=0.6, demand="2000-3000", duration=600, seed=5,
                           observation="tokens", **options)  # fmt: skip
    observations, _ = env.reset(seed=5)
    (agent,) = env.possible_agents
    while len(allowed_actions(observations[agent])) < 2 or env.time < 120:
        observations, *_ = env.step({agent: 0})
    return env, agent, observations


def _halt_request(env, agent, halt, point):
    """A branch point saved now, and the request to cost road signs and ``halt`` there
    (held 10 s of a 40 s horizon)."""
    return {"state_file": str(point), "saved": save_point(env, point), "actions": {agent: 0},
            "sumo_arguments": env.sumo_arguments(), "hold": 10.0, "horizon": 40.0,
            "agent": agent, "candidates": [FOLLOW_BASE, halt], "holds": {}}  # fmt: skip


def test_a_copy_of_the_episode_replays_it_exactly(tmp_path):
    """With EXACT_OPTIONS a copy resumed in the helper process goes on as the episode itself
    does under the same actions: the same estimated travel time to the last digit, for a
    halt held 10 s and for road signs throughout. The halt changes them, and the copies never touch
    the episode's own folder."""
    env, agent, observations = _busy_t3(tmp_path, sumo_options=EXACT_OPTIONS)
    halt = allowed_actions(observations[agent])[1]
    helper = BranchHelper(env.scenario, env.control, "rs", {})
    try:
        request = _halt_request(env, agent, halt, tmp_path / "point.xml")
        copies = helper.costs(request)
    finally:
        helper.close()
    assert env.route_file is not None and env.route_file.is_file()
    own = 0.0
    for second in range(40):
        observations, *_ = env.step({agent: halt if second < 10 else 0})
        own += vehicle_seconds_now(env.sumo)
    own += FreeFlowTime().owed(env.sumo)
    env.close()
    replay = CvtscParallelEnv("t3", cav_rate=0.6, demand="2000-3000", duration=600, seed=5,
                              observation="tokens", sumo_options=EXACT_OPTIONS)  # fmt: skip
    replay.reset(seed=5)
    while replay.time < env.time - 40:
        replay.step({agent: 0})
    signs = 0.0
    for _ in range(40):
        replay.step({agent: 0})
        signs += vehicle_seconds_now(replay.sumo)
    signs += FreeFlowTime().owed(replay.sumo)
    replay.close()
    assert copies == [signs, own]
    assert signs != own


def test_a_copy_that_sees_the_zone_holds_its_vehicles_alone(tmp_path):
    """``sees=zone``: a copy keeps only the vehicles it is given (the deciding zone's) and
    lets no later departure in. Given none, every copy costs nothing; given the zone, less
    than a copy of the whole net, and the controller gives it the zone's vehicles."""
    env, agent, observations = _busy_t3(tmp_path)
    zone = [v.id for v in env.zone_vehicles(agent)]
    assert zone and len(zone) < env.sumo.vehicle.getIDCount()
    halt = allowed_actions(observations[agent])[1]
    helper = BranchHelper(env.scenario, env.control, "rs", {})
    try:
        request = _halt_request(env, agent, halt, tmp_path / "point.xml")
        whole = helper.costs(request)
        empty = helper.costs({**request, "seen": []})
        seen = helper.costs({**request, "seen": zone})
    finally:
        helper.close()
    planner = Lookahead(sees="zone")
    planner.env = env
    assert planner._seen(agent) == zone and Lookahead()._seen(agent) is None
    env.close()
    assert empty == [0.0, 0.0]
    assert all(0 < mine < theirs for mine, theirs in zip(seen, whole, strict=True))


def test_a_zone_copy_replays_the_arrivals_its_junction_counted(tmp_path):
    """``arrivals=replay``: the vehicles first seen on the zone's approaches over the last
    40 s, each on its lane and route from there, enter the zone's copy again over its 40 s
    (the oldest first), so every copy costs more than with the zone alone, and the planner
    sends them with each choice."""
    env = CvtscParallelEnv("t3", cav_rate=0.6, demand="2000-3000", duration=600, seed=5,
                           observation="tokens")  # fmt: skip
    observations, _ = env.reset(seed=5)
    (agent,) = env.possible_agents
    counted = ZoneArrivals(40.0)
    while len(allowed_actions(observations[agent])) < 2 or env.time < 120:
        observations, *_ = env.step({agent: 0})
        counted.observe(env, list(observations))
    due = counted.replayed(agent, env.time)
    approaches = env.intersection(agent).incoming_edges
    assert len(due) >= 3 and [o for o, _ in due] == sorted(o for o, _ in due)
    assert all(0 <= offset < 40 and a.edges[0] in approaches for offset, a in due)
    assert any(a.is_cav for _, a in due) and not all(a.is_cav for _, a in due)
    zone = [v.id for v in env.zone_vehicles(agent)]
    halt = allowed_actions(observations[agent])[1]
    helper = BranchHelper(env.scenario, env.control, "rs", {})
    try:
        request = {**_halt_request(env, agent, halt, tmp_path / "point.xml"), "seen": zone}
        alone = helper.costs(request)
        replayed = helper.costs({**request, "arrivals": [(o, tuple(a)) for o, a in due]})
    finally:
        helper.close()
    assert all(mine > theirs for mine, theirs in zip(replayed, alone, strict=True))
    planner = Lookahead(sees="zone", arrivals="replay", every=20.0, horizon=20.0, hold=5.0)
    observations, infos = env.reset(seed=5)
    planner.reset(env)
    sent, real_costs = [], planner.helper.costs
    planner.helper.costs = lambda request: sent.append(request["arrivals"]) or real_costs(request)
    try:
        while env.time < 200:
            observations, _, _, _, infos = env.step(planner.act(observations, infos))
    finally:
        planner.helper.close()
        env.close()
    assert sent and any(sent) and all(0 <= o < 20 for arrivals in sent for o, _ in arrivals)


def test_lookahead_acts_on_the_cheapest_copy(tmp_path):
    """Each choice takes the copy with the fewest vehicle-seconds (the base policy on a tie),
    and a halt it chose is held until ``hold`` s have passed."""
    env = CvtscParallelEnv("t3", cav_rate=0.6, demand="2000-3000", duration=300, seed=5,
                           observation="tokens")  # fmt: skip
    controller = Lookahead(every=20.0, hold=5.0, horizon=20.0)
    observations, infos = env.reset(seed=5)
    controller.reset(env)
    asked = []
    real_costs = controller.helper.costs

    def spy(request):
        costs = real_costs(request)
        asked.append((env.time, request["candidates"], costs))
        return costs

    controller.helper.costs = spy
    taken = []
    try:
        while env.agents:
            actions = controller.act(observations, infos)
            if asked and asked[-1][0] == env.time:
                _, tried, costs = asked[-1]
                best = tried[costs.index(min(costs))]
                assert actions["C"] == best or best == FOLLOW_BASE
                priced = controller.priced["C"]  # each candidate's copy; the base's own action
                assert set(tried[1:]) <= set(priced) and min(priced.values()) == min(costs)
                assert all(priced[a] <= cost for a, cost in zip(tried[1:], costs[1:], strict=True))
            else:  # between choices: the prices of a choice still held, of no other
                assert set(controller.priced) == set(controller.holding)
            taken.append((env.time, actions["C"]))
            observations, _, _, _, infos = env.step(actions)
    finally:
        controller.helper.close()
        env.close()
    assert len(asked) >= 5 and controller.choices == len(asked)
    chosen = [(t, tried[costs.index(min(costs))]) for t, tried, costs in asked]
    assert any(action != FOLLOW_BASE for _, action in chosen)
    for when, action in chosen:
        if action != FOLLOW_BASE:  # taken, and held while allowed for hold s
            held = [a for t, a in taken if when <= t < when + 5.0]
            assert held[0] == action and set(held) <= {action, 0}


def test_a_margin_leaves_the_base_policy_in_charge_unless_a_copy_saves_more():
    """With a margin no copy's saving reaches, lookahead still tries the candidates (and
    records what the cheapest would have saved) but never holds one: the base policy acts."""
    env = CvtscParallelEnv("t3", cav_rate=0.6, demand="2000-3000", duration=240, seed=5,
                           observation="tokens")  # fmt: skip
    controller = Lookahead(every=20.0, hold=5.0, horizon=20.0, margin=1e9)
    observations, infos = env.reset(seed=5)
    controller.reset(env)
    try:
        while env.agents:
            actions = controller.act(observations, infos)
            assert not controller.holding
            observations, _, _, _, infos = env.step(actions)
    finally:
        controller.helper.close()
        env.close()
    assert controller.choices == len(controller.gains) >= 3
    assert any(gain > 0 for _, gain in controller.gains)
    assert all(gain >= 0 and cost > 0 for cost, gain in controller.gains)


def test_the_policy_as_prior_copies_only_the_actions_it_ranks_highest():
    """``prior=2``: each choice tries the base policy's own copy and the two allowed actions
    its logits rank highest, in that order; the planner counts its copies and their time."""
    from cvtsc_bench.learn.inference import stack

    env = CvtscParallelEnv("t3", cav_rate=0.6, demand="2000-3000", duration=240, seed=5,
                           observation="tokens")  # fmt: skip
    controller = Lookahead(every=20.0, hold=5.0, horizon=20.0, prior=2)
    observations, infos = env.reset(seed=5)
    controller.reset(env)
    asked, real_costs = [], controller.helper.costs

    def spy(request):
        asked.append((observations["C"], request["candidates"]))
        return real_costs(request)

    controller.helper.costs = spy
    try:
        while env.agents:
            actions = controller.act(observations, infos)
            observations, _, _, _, infos = env.step(actions)
    finally:
        controller.helper.close()
        env.close()
    assert controller.choices == len(asked) >= 3
    assert controller.copies == sum(len(tried) for _, tried in asked)
    assert controller.planning_seconds > 0
    assert any(len(allowed_actions(obs)) > 2 for obs, _ in asked)  # so the prior cut some
    for obs, tried in asked:
        allowed = allowed_actions(obs)
        logits = controller.base.actor.logits(stack([obs]))[0]
        best = sorted(allowed, key=lambda a: -float(logits[a]))[:2]
        assert tried == [FOLLOW_BASE, *best]


def test_lookahead_says_what_is_wrong_with_its_options():
    with pytest.raises(CvtscError, match="hold must be"):
        Lookahead(hold=90.0, horizon=60.0)
    with pytest.raises(CvtscError, match="margin must be"):
        Lookahead(margin=-1.0)
    with pytest.raises(CvtscError, match="sees must be one of all, zone"):
        Lookahead(sees="net")
    with pytest.raises(CvtscError, match="arrivals must be one of none, replay"):
        Lookahead(sees="zone", arrivals="counted")
    with pytest.raises(CvtscError, match="give sees=zone"):
        Lookahead(arrivals="replay")
    with pytest.raises(CvtscError, match="must read tokens"):
        Lookahead(base="courteous")
    with pytest.raises(CvtscError, match="prior is a count of actions"):
        Lookahead(prior=1.5)
    with pytest.raises(CvtscError, match="prior is a count of actions"):
        Lookahead(prior=-1)
    with pytest.raises(CvtscError, match="prior is a count of actions"):
        Lookahead(prior="two")


def test_the_free_flow_time_owed_falls_as_vehicles_drive_on():
    """A net's owed free-flow seconds: every vehicle's remaining route at its edges' limits;
    in light traffic they fall by about one second per vehicle and second."""
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="0-1000", duration=200, seed=3,
                           observation="tokens")  # fmt: skip
    env.reset(seed=3)
    owed = FreeFlowTime()
    while env.sumo.vehicle.getIDCount() < 3:
        env.step({"C": 0})
    falls = None
    for _ in range(100):  # a second in which no one enters or leaves
        vehicles, before = set(env.sumo.vehicle.getIDList()), owed.owed(env.sumo)
        env.step({"C": 0})
        if vehicles == set(env.sumo.vehicle.getIDList()):
            falls = (len(vehicles), before, before - owed.owed(env.sumo))
            break
    env.close()
    assert falls is not None
    count, before, fall = falls
    assert before > 0 and count * 0.5 < fall < count * 1.2


def test_the_planning_teacher_asks_the_specialists_on_t3_and_lookahead_elsewhere():
    from cvtsc_bench.baselines.cvtsc import CvtscAgent

    teacher = SpecialistOrLookahead()
    assert isinstance(teacher.fallback, Lookahead) and isinstance(teacher.specialist, CvtscAgent)
    assert teacher.teaches("t3") and not teacher.teaches("random-junction")


def test_the_confident_teacher_departs_from_its_base_only_past_its_margin():
    from cvtsc_bench.baselines.lookahead import SpecialistOrConfidentLookahead

    teacher = SpecialistOrConfidentLookahead()
    assert teacher.fallback.margin == SpecialistOrConfidentLookahead.MARGIN > 0
    assert teacher.teaches("tulla") and not teacher.teaches("random-junction")


def test_the_zone_teacher_plans_with_the_deciding_zone_alone():
    from cvtsc_bench.baselines.lookahead import SpecialistOrZoneLookahead

    teacher = SpecialistOrZoneLookahead()
    assert teacher.fallback.sees == "zone" and SpecialistOrLookahead().fallback.sees == "all"
    assert teacher.teaches("t3") and not teacher.teaches("random-junction")


def test_a_lost_helper_process_is_one_clear_error(tmp_path):
    env, agent, _ = _busy_t3(tmp_path)
    helper = BranchHelper(env.scenario, env.control, "rs", {})
    helper.process.kill()
    helper.process.join()
    point = tmp_path / "point.xml"
    request = {"state_file": str(point), "saved": save_point(env, point), "holds": {},
               "actions": {agent: 0}, "sumo_arguments": env.sumo_arguments(), "hold": 10.0,
               "horizon": 40.0, "agent": agent, "candidates": [FOLLOW_BASE]}  # fmt: skip
    try:
        with pytest.raises(CvtscError, match="helper process ended"):
            helper.costs(request)
    finally:
        helper.close()
        env.close()
