"""The layout-free token observation: its space, and that the same junction rotated, renamed
or mirrored gives the same tokens."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import at_netconverts_width

from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.generator import build_net, draw_layout
from cvtsc_bench.loop import play_episode
from cvtsc_bench.network import load_network
from cvtsc_bench.scenario import custom_scenario
from cvtsc_bench.tokens import MOVEMENT_DESCRIPTOR, TokenObservation

SEED = 9  # a single four-way: 12 movements, 9 actions, asymmetric angles


def _routes(net: Path, out: Path, prefix: str = "") -> Path:
    """A route file over every fringe route of the unrenamed net, ids given ``prefix``."""
    routes = load_network(net.with_name("plain.net.xml")).routes
    lines = ["<routes>", '<vType id="hv"/>', '<vType id="cav"/>']
    for k in range(60):
        route = routes[k % len(routes)]
        edges = " ".join(prefix + e for e in route.edges)
        vtype = "cav" if k % 2 else "hv"
        lines.append(f'<vehicle id="v{k}" type="{vtype}" depart="{2 * k}"><route edges="{edges}"/>'
                     "</vehicle>")  # fmt: skip
    out.write_text("\n".join([*lines, "</routes>"]) + "\n")
    return out


def _episode(net: Path, routes: Path, steps: int = 150) -> list[dict]:
    # netconvert's default internal junctions: at the users' 2.5 m the rotated net's
    # millimetre rounding leaves one vehicle a few mm/s faster at step 146, across the
    # halted threshold (3 halted against 4). What this checks is the encoder, not SUMO's
    # float noise.
    scenario = at_netconverts_width(custom_scenario(net, routes, cav_types=("cav",)))
    env = CvtscParallelEnv(scenario, cav_rate=None, duration=steps, seed=1,
                           observation="tokens")  # fmt: skip
    try:
        observations, _ = env.reset()
        (agent,) = env.possible_agents
        seen = [observations[agent]]
        while env.agents:
            observations, *_ = env.step({agent: 0})
            if agent in observations:
                seen.append(observations[agent])
    finally:
        env.close()
    return seen


def _rows(array: np.ndarray) -> np.ndarray:
    """Rows in an order that does not depend on the token order (sorted, rounded keys)."""
    keys = np.round(array, 2)
    return array[np.lexsort(keys.T[::-1])] if len(array) else array


def _signature(obs: dict, vehicles: bool = True) -> tuple:
    """The tokens as sets: movement and vehicle rows sorted, each action by its features and the
    descriptors of the movements it halts and frees, the foe relation by descriptors."""
    n_desc = len(MOVEMENT_DESCRIPTOR)
    movements = obs["movements"][obs["movement_mask"] > 0]
    desc = [tuple(np.round(row[:n_desc], 3)) for row in movements]
    actions = []
    for k in np.flatnonzero(obs["action_mask"]):
        halted = sorted(desc[i] for i in np.flatnonzero(obs["halts"][k]))
        freed = sorted(desc[i] for i in np.flatnonzero(obs["frees"][k]))
        actions.append((tuple(np.round(obs["actions"][k], 3)), tuple(halted), tuple(freed)))
    yields = sorted((desc[i], desc[j]) for i, j in zip(*np.nonzero(obs["yields"]), strict=True))
    arrays = [_rows(movements if vehicles else movements[:, :n_desc])]
    if vehicles:
        arrays.append(_rows(obs["vehicles"][obs["vehicle_mask"] > 0]))
    return (sorted(actions), yields), arrays


def _same_tokens(a: tuple, b: tuple) -> bool:
    """Equal descriptors and relations; live values equal up to SUMO's rounding of a net's
    lengths (a rotated net's lanes differ in the last millimetres)."""
    (exact_a, arrays_a), (exact_b, arrays_b) = a, b
    return exact_a == exact_b and all(
        x.shape == y.shape and np.allclose(x, y, atol=0.01)
        for x, y in zip(arrays_a, arrays_b, strict=True)
    )


@pytest.fixture(scope="module")
def nets(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("tokens")
    layout = draw_layout(SEED)
    placements = {"plain": {}, "rotated": {"rotate": 73.0}, "renamed": {"prefix": "x"},
                  "mirrored": {"mirror": True}}  # fmt: skip
    return {
        name: build_net(layout, folder / f"{name}.net.xml", **placement)
        for name, placement in placements.items()
    }


def test_tokens_fit_their_space_and_mark_real_entries(nets: dict[str, Path]) -> None:
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1000-2000", duration=120, seed=2,
                           observation="tokens")  # fmt: skip
    try:
        observations, _ = env.reset()
        space = env.observation_space("C")
        while env.agents:
            assert space.contains(observations["C"])
            observations, *_ = env.step({"C": 0})
    finally:
        env.close()
    obs = observations["C"] if observations else None
    inter = env.network.intersections[0]
    assert obs is None or obs["movement_mask"].sum() == len(inter.movements)
    encoder = TokenObservation(inter, 150.0, 120.0, True, len(inter.actions))
    empty = encoder.empty(np.empty(0), 0)
    assert empty["action_mask"].sum() == len(inter.actions)
    assert empty["actions"][0, 0] == 1.0 and empty["halts"][0].sum() == 0  # road signs


@pytest.mark.parametrize("variant", ["rotated", "renamed"])
def test_rotating_or_renaming_a_junction_leaves_its_tokens_unchanged(
    nets: dict[str, Path], variant: str, tmp_path: Path
) -> None:
    plain = _episode(nets["plain"], _routes(nets["plain"], tmp_path / "p.rou.xml"))
    prefix = "x" if variant == "renamed" else ""
    other = _episode(nets[variant], _routes(nets["plain"], tmp_path / "o.rou.xml", prefix))
    assert len(plain) == len(other) > 100
    busy = [o for o in plain if o["vehicle_mask"].sum() >= 3]
    assert len(busy) > 30  # the comparison is not about empty zones
    for mine, theirs in zip(plain, other, strict=True):
        assert _same_tokens(_signature(mine), _signature(theirs))


def test_mirroring_a_junction_leaves_its_movement_and_action_tokens_unchanged(
    nets: dict[str, Path],
) -> None:
    def static(net: Path) -> tuple:
        inter = load_network(net).intersections[0]
        encoder = TokenObservation(inter, 150.0, 3600.0, True, len(inter.actions))
        return _signature(encoder.empty(np.empty(0), 0), vehicles=False)

    assert _same_tokens(static(nets["plain"]), static(nets["mirrored"]))


def test_the_padding_fits_the_env_s_largest_junction() -> None:
    from cvtsc_bench.tokens import TokenLimits

    env = CvtscParallelEnv("t3", cav_rate=0.5, duration=5, seed=0, observation="tokens")
    try:
        space = env.observation_space("C")
        assert space["movements"].shape[0] == 6 and space["actions"].shape[0] == 4
    finally:
        env.close()
    fixed = CvtscParallelEnv("t3", cav_rate=0.5, duration=5, seed=0, observation="tokens",
                             token_limits=TokenLimits())  # fmt: skip
    try:
        assert fixed.observation_space("C")["movements"].shape[0] == TokenLimits().movements
    finally:
        fixed.close()


def test_a_queue_reaching_back_from_an_exit_fills_its_movements_exit_queue(
    tmp_path: Path,
) -> None:
    """Six cars stand on t3's west exit (a stop near its far end, five queued behind): the
    movements leaving by that exit read 6 x 7.5 m over its length; the others read 0."""
    from conftest import T3_NET

    from cvtsc_bench.tokens import MOVEMENT_STATE

    lines = ["<routes>", '<vType id="hv" length="5" minGap="2.5" sigma="0"/>',
             '<vehicle id="blocker" type="hv" depart="0"><route edges="E2C C2W"/>'
             '<stop lane="C2W_0" endPos="240" duration="1000"/></vehicle>',
             *(f'<vehicle id="q{k}" type="hv" depart="{3 + 3 * k}"><route edges="E2C C2W"/>'
               "</vehicle>" for k in range(5)),
             '<vehicle id="side" type="hv" depart="70"><route edges="S2C C2E"/></vehicle>',
             "</routes>"]  # fmt: skip
    routes = tmp_path / "queue.rou.xml"
    routes.write_text("\n".join(lines) + "\n")
    env = CvtscParallelEnv(custom_scenario(T3_NET, routes), cav_rate=None, duration=100,
                           seed=1, observation="tokens")  # fmt: skip
    try:
        observations, _ = env.reset()
        (agent,) = env.possible_agents
        for _ in range(90):
            observations, *_ = env.step({agent: 0})
        assert env.sumo.edge.getLastStepHaltingNumber("C2W") == 6
        length = env.sumo.lane.getLength("C2W_0")
        encoder = env._agents[agent].encoder
        column = len(MOVEMENT_DESCRIPTOR) + MOVEMENT_STATE.index("exit_queue")
        for m in env.intersection(agent).movements:
            read = observations[agent]["movements"][encoder.token_of[m.index], column]
            assert read == pytest.approx(6 * 7.5 / length if m.to_edge == "C2W" else 0.0)
    finally:
        env.close()


def test_a_halt_is_allowed_only_where_it_frees_a_vehicle_on_an_approach() -> None:
    """``action_allowed``: road signs always; a halt once a movement it frees has a vehicle
    before the stop line (inside the junction it needs no freeing); every token otherwise
    stays in ``action_mask``. Checked at every step of a short t3 episode."""
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1000-2000", duration=300,
                           observation="tokens")  # fmt: skip
    seen = {True: 0, False: 0}
    (agent,) = env.possible_agents
    inter = env.intersection(agent)

    def check(observations: dict, _infos: dict) -> dict[str, int]:
        obs = observations[agent]
        waiting = {v.movement for v in env.zone_vehicles(agent)
                   if inter.segments[v.segment].kind != "internal"}  # fmt: skip
        for k, halted in enumerate(inter.actions):
            freed = {m.index for m in inter.movements if m.yields_to and m.yields_to <= halted}
            allowed = k == 0 or bool(freed & waiting)
            assert obs["action_allowed"][k] == allowed
            assert obs["action_mask"][k] == 1.0
            seen[allowed] += k > 0
        assert env.observation_space(agent).contains(obs)
        return {agent: 0}

    try:
        play_episode(env, 3, check)
    finally:
        env.close()
    assert seen[True] > 50 and seen[False] > 50  # both cases occur


def test_a_teachers_choice_the_observation_bars_is_learned_as_road_signs() -> None:
    from cvtsc_bench.learn.rollout import allowed_label

    obs = {"action_allowed": np.array([1.0, 0.0, 1.0], np.float32)}
    assert [allowed_label(obs, k) for k in range(3)] == [0, 0, 2]
    assert allowed_label(np.zeros(4, np.float32), 3) == 3  # slot observations: as chosen


def test_courtesy_action_tokens_show_the_action_in_force_and_for_how_long() -> None:
    """``current`` and ``held_time``: after an agent chooses an action, its next observations
    mark that action's token, with the seconds since it was chosen (kept while it is chosen
    again, restarted when it changes); an empty zone's observation marks none."""
    from cvtsc_bench.observation import TIME_SCALE
    from cvtsc_bench.tokens import ACTION_FEATURES

    current, held = ACTION_FEATURES.index("current"), ACTION_FEATURES.index("held_time")
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1000-2000", duration=400,
                           observation="tokens")  # fmt: skip
    (agent,) = env.possible_agents
    last = {"action": 0, "since": 0.0}  # as reset leaves every agent
    checked = {"kept": 0, "changed": 0, "empty": 0}

    def act(observations: dict, infos: dict) -> dict[str, int]:
        obs, now = observations[agent], infos[agent]["time"]
        marked = np.flatnonzero(obs["actions"][:, current])
        if infos[agent]["vehicles"]:
            assert marked.tolist() == [last["action"]]
            assert obs["actions"][marked[0], held] == pytest.approx(
                (now - last["since"]) / TIME_SCALE
            )
            checked["kept" if now - last["since"] > 1 else "changed"] += 1
        else:
            assert not obs["actions"][:, current:].any()
            checked["empty"] += 1
        # a halt for 20 s, then road signs for 20 s, where allowed
        want = 1 if (now // 20) % 2 and obs["action_allowed"][1] else 0
        action = want if infos[agent]["needs_action"] else 0
        if action != last.get("action"):
            last.update(action=action, since=now)
        return {agent: action}

    try:
        play_episode(env, 5, act)
    finally:
        env.close()
    assert checked["kept"] > 20 and checked["changed"] > 5 and checked["empty"] > 0
