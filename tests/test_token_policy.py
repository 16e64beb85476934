"""The layout-free policy: order- and count-free, masks respected, trains on a mixture."""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
from conftest import run_cli

from cvtsc_bench import shipped
from cvtsc_bench.baselines import cvtsc as cvtsc_baseline
from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import ALL_RED, AMBER, CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.inference import stack
from cvtsc_bench.learn.policy import AgentFile
from cvtsc_bench.learn.ppo import make_optimizer, ppo_update
from cvtsc_bench.learn.token_policy import EnsembleActor, TokenActorCritic
from cvtsc_bench.learn.trainer import Trainer
from cvtsc_bench.metrics import passage_rows, summarize, trip_rows
from cvtsc_bench.runner import RunConfig, run
from cvtsc_bench.scenario import get_scenario
from cvtsc_bench.tokens import TokenLimits


@pytest.fixture(autouse=True)
def _cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CVTSC_BENCH_CACHE", str(tmp_path / "cache"))


def _busy_observation(scenario: str, steps: int = 90) -> dict[str, np.ndarray]:
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="1500-2500", duration=steps + 10,
                           seed=4, observation="tokens", token_limits=TokenLimits())  # fmt: skip
    try:
        observations, _ = env.reset()
        for _ in range(steps):
            observations, *_ = env.step(dict.fromkeys(env.agents, 0))
        return observations[env.possible_agents[0]]
    finally:
        env.close()


def test_the_order_of_vehicles_and_movements_does_not_matter() -> None:
    obs = _busy_observation("t3")
    assert obs["vehicle_mask"].sum() >= 3
    rng = np.random.default_rng(0)

    def shuffled(mask: np.ndarray) -> np.ndarray:  # tokens stay packed before the padding
        used = int(mask.sum())
        return np.concatenate([rng.permutation(used), np.arange(used, len(mask))])

    perm, vperm = shuffled(obs["movement_mask"]), shuffled(obs["vehicle_mask"])
    moved = {k: a.copy() for k, a in obs.items()}
    moved["movements"], moved["movement_mask"] = obs["movements"][perm], obs["movement_mask"][perm]
    moved["vehicle_movement"] = np.argsort(perm)[obs["vehicle_movement"]]
    for key in ("halts", "frees"):
        moved[key] = obs[key][:, perm]
    moved["yields"] = obs["yields"][perm][:, perm]
    for key in ("vehicles", "vehicle_mask", "vehicle_movement"):
        moved[key] = moved[key][vperm]
    torch.manual_seed(0)
    actor = TokenActorCritic().frozen()
    (logits, value), (logits2, value2) = actor.forward(stack([obs])), actor.forward(stack([moved]))
    assert np.allclose(logits, logits2, atol=1e-5) and np.allclose(value, value2, atol=1e-5)


def test_one_network_reads_junctions_with_different_action_counts() -> None:
    t3 = _busy_observation("t3")
    four_way = _busy_observation("random-junction:9")  # a single four-way: 9 actions
    assert t3["action_mask"].sum() == 4 and four_way["action_mask"].sum() == 9
    torch.manual_seed(0)
    actor = TokenActorCritic().frozen()
    batch = stack([t3, four_way])
    logits, values = actor.forward(batch)
    assert logits.shape == (2, 9) and values.shape == (2,)  # padding beyond 9 actions is cut
    allowed = batch["action_allowed"][:, :9] > 0  # halts that free someone, and road signs
    assert (logits[0, 4:] < -1e8).all() and ((logits > -1e8) == allowed).all()
    assert allowed[1].sum() >= 2
    actions, _ = actor.sample_actions(stack([t3] * 200), np.random.default_rng(1))
    assert set(actions.tolist()) <= {0, 1, 2, 3}


@pytest.fixture(scope="module")
def tiny_agent(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small token agent trained briefly on a mixture (its run folder holds final.pt)."""
    folder = tmp_path_factory.mktemp("tiny-agent")
    cfg = TrainConfig(observation="tokens", scenario="mixture", cav_rate_range=(0.05, 0.95),
                      episode_duration=150.0, episodes_per_iteration=2, total_steps=300,
                      eval_every=1, eval_episodes=1, eval_duration=60.0, workers=1,
                      token_width=16)  # fmt: skip
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("CVTSC_BENCH_CACHE", str(folder / "cache"))
        return Trainer(cfg, folder / "run").train(progress=False)


def test_a_token_policy_trains_on_a_mixture_and_ships(tiny_agent: Path) -> None:
    agent = AgentFile.load(tiny_agent)
    assert isinstance(agent.policy, TokenActorCritic) and agent.policy.shape[0] == 16
    assert agent.meta["config"]["cav_rate_range"] == [0.05, 0.95]
    obs = _busy_observation("random-junction:9", steps=30)
    assert 0 <= agent.policy.frozen().greedy(obs) < obs["action_mask"].sum()
    final = tiny_agent.parent / "final.pt"
    done = run_cli("run", "--scenario", "random-junction:9", "--controller", "cvtsc-universal",
                   "--controller-option", f"agent_file={final}", "--duration", "120",
                   "--episodes", "1", "--no-progress", "--json")  # fmt: skip
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["controller"] == "cvtsc-universal" and result["vehicles"] > 0


def test_cvtsc_acts_with_the_universal_policy_where_no_specialist_ships(
    tiny_agent: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(cvtsc_baseline, "universal_weights", {"cvtsc-universal": tiny_agent}.get)
    junction = get_scenario("random-junction:9")
    result = run(RunConfig(junction, "cvtsc", episodes=1, duration=120.0), progress=False)
    assert result.summary["vehicles"] > 0
    assert result.notes == [f"cvtsc: no specialist ships for {junction.id}; acting with "
                            "cvtsc-universal, the layout-free policy"]  # fmt: skip
    controller = load_controller("cvtsc")
    assert controller.fingerprint_files(junction.name) == [tiny_agent]
    t3 = get_scenario("t3")  # a specialist ships: the slot agents act, nothing is said
    assert controller.observation_on(t3) == "slots" and not controller.notes_on(t3)
    assert load_controller("cvtsc-a5").observation_on(junction) == "slots"  # named: no fallback


def test_universal_controller_without_weights_says_how_to_get_them() -> None:
    if (shipped.agents_folder() / "universal" / "cvtsc-universal.pt").is_file():
        pytest.skip("a trained cvtsc-universal ships")
    done = run_cli("run", "--scenario", "t3", "--controller", "cvtsc-universal",
                   "--duration", "30", "--no-progress")  # fmt: skip
    assert done.returncode != 0 and "train --controller cvtsc-universal" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_the_universal_recipe_trains_layout_free_over_a_mixture() -> None:
    recipe = shipped.agents_folder() / "universal" / "cvtsc-universal.toml"
    config = TrainConfig.from_toml(recipe)
    assert (config.observation, config.scenario) == ("tokens", "mixture")
    assert config.cav_rate_range == (0.05, 0.95)
    assert config.junction_version == 2  # the nets whose turn pockets do not collide


def test_workers_act_with_numpy_maths_equal_to_the_network() -> None:
    obs = stack([_busy_observation("t3"), _busy_observation("random-junction:9")])
    torch.manual_seed(1)
    net = TokenActorCritic()
    for parameter in net.parameters():  # not the near-uniform start: a real test of the maths
        torch.nn.init.normal_(parameter, std=0.2)
    with torch.no_grad():
        logits, values = net({k: torch.as_tensor(v) for k, v in obs.items()})
    mine, my_values = net.frozen().forward(obs)
    used = mine.shape[1]  # the batch's largest action count: the rest is padding
    assert used == 9 and (logits.numpy()[:, used:] < -1e8).all()
    assert np.allclose(mine, logits.numpy()[:, :used], atol=1e-4, rtol=1e-4)
    assert np.allclose(my_values, values.numpy(), atol=1e-4, rtol=1e-4)


def _random_actor(seed: int) -> Any:
    torch.manual_seed(seed)
    net = TokenActorCritic()
    for parameter in net.parameters():
        torch.nn.init.normal_(parameter, std=0.2)
    return net.frozen()


def test_an_ensemble_acts_on_the_mean_of_its_members_log_probabilities() -> None:
    obs = stack([_busy_observation("t3"), _busy_observation("random-junction:9")])
    one, other = _random_actor(1), _random_actor(2)
    logits = [torch.log_softmax(torch.as_tensor(a.logits(obs)), dim=1) for a in (one, other)]
    mean = ((logits[0] + logits[1]) / 2).numpy()
    mine = EnsembleActor([one, other]).logits(obs)
    masked = one.logits(obs) < -1e8  # t3 has fewer actions than the four-way: padding
    assert masked.any() and (mine[masked] < -1e8).all()
    assert np.allclose(mine[~masked], mean[~masked], atol=1e-5)
    alone = EnsembleActor([one]).logits(obs)
    assert (alone.argmax(axis=1) == one.logits(obs).argmax(axis=1)).all()


def test_agent_files_joined_by_plus_act_as_one_ensemble(tiny_agent: Path) -> None:
    single = load_controller("cvtsc-universal", agent_file=str(tiny_agent))
    double = load_controller("cvtsc-universal", agent_file=f"{tiny_agent}+{tiny_agent}")
    assert double.fingerprint_files("t3") == single.fingerprint_files("t3") * 2
    assert _play_t3(double) == _play_t3(single)  # two equal members: the member's choices
    assert isinstance(double.actor, EnsembleActor) and len(double.actor.members) == 2
    missing = load_controller("cvtsc-universal", agent_file=f"{tiny_agent}+nowhere.pt")
    with pytest.raises(CvtscError, match="nowhere"):
        missing.fingerprint_files("t3")


def test_the_value_loss_cannot_reach_the_policy() -> None:
    obs = stack([_busy_observation("t3"), _busy_observation("random-junction:9")])
    torch.manual_seed(2)
    net = TokenActorCritic()
    logits, values = net({k: torch.as_tensor(v) for k, v in obs.items()})
    (values**2).mean().backward()
    assert all(p.grad is None or not p.grad.any() for p in net.actor.parameters())
    assert all(p.grad is None or not p.grad.any() for p in net.pointer.parameters())
    net.zero_grad()
    logits, _ = net({k: torch.as_tensor(v) for k, v in obs.items()})
    torch.log_softmax(logits, -1)[:, 1].sum().backward()  # a policy loss reaches the actor
    assert sum(float(p.grad.abs().sum()) for p in net.actor.parameters() if p.grad is not None) > 0


def _update_once(obs: dict[str, np.ndarray], advantages: float, returns: float) -> TokenActorCritic:
    torch.manual_seed(3)
    net = TokenActorCritic(width=16)
    cfg = TrainConfig(observation="tokens", epochs=5, minibatch=8, entropy_coef=0.0)
    n = len(obs["action_mask"])
    batch = {
        "obs": obs, "actions": np.arange(n) % 4, "logps": np.full(n, -np.log(4.0)),
        "advantages": np.linspace(-advantages, advantages, n), "returns": np.full(n, returns),
    }  # fmt: skip
    ppo_update(net, make_optimizer(net, cfg), batch, cfg, np.random.default_rng(0))
    return net


def test_a_large_value_loss_neither_shrinks_nor_decays_the_policy() -> None:
    """Regression: one global gradient clip let the value's gradient scale the policy's to
    nothing, and Adam's L2 decay then drove every actor weight to ~0 (``TokenActorCritic``)."""
    obs = stack([_busy_observation("t3")] * 16)
    calm, stormy = _update_once(obs, 1.0, 0.0), _update_once(obs, 1.0, 1e4)
    for mine, theirs in zip(calm.actor.parameters(), stormy.actor.parameters(), strict=True):
        assert torch.equal(mine, theirs)  # the policy's step ignores the value loss
    torch.manual_seed(3)
    start = TokenActorCritic(width=16)
    idle = _update_once(obs, 0.0, 1e4)  # no policy gradient at all: the actor must stay put
    for before, after in zip(start.actor.parameters(), idle.actor.parameters(), strict=True):
        assert torch.allclose(before, after, rtol=1e-5, atol=1e-7)


def test_train_on_a_net_fine_tunes_the_universal_policy_by_default(
    tiny_agent: Path, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from cvtsc_bench.cli import main

    monkeypatch.setattr(cvtsc_baseline, "universal_weights", {"cvtsc-universal": tiny_agent}.get)
    net = get_scenario("random-junction:9").net_file
    out = tmp_path / "fine-tuned"
    assert main(["train", "--net", str(net), "--steps", "300", "--episode-duration", "150",
                 "--episodes-per-iteration", "2", "--eval-every", "1", "--eval-episodes", "1",
                 "--eval-duration", "60", "--workers", "1", "--out", str(out),
                 "--no-progress"]) == 0  # fmt: skip
    config = TrainConfig.from_toml(out / "config.toml")
    assert (config.observation, config.init_policy, config.token_width) == (
        "tokens", str(tiny_agent), 16)  # fmt: skip
    assert isinstance(AgentFile.load(out / "final.pt").policy, TokenActorCritic)


def test_the_pointer_stays_out_of_saturation_however_large_the_embeddings_grow() -> None:
    """Regression: a run kept a uniform policy because the pointer's tanh layer saturated
    (pre-activations ~20) once the attention's residual stream had grown."""
    obs = {k: torch.as_tensor(v) for k, v in stack([_busy_observation("t3")] * 4).items()}
    torch.manual_seed(5)
    net = TokenActorCritic()
    with torch.no_grad():
        for name, parameter in net.actor.named_parameters():
            if "norm" not in name:
                parameter.mul_(10.0)  # embeddings ten times as large as at the start
        actions, summary = net.actor(obs)
        context = summary[:, : net.width].unsqueeze(1).expand_as(actions)
        pre = net.pointer[1](net.pointer[0](torch.cat([actions, context], -1)))
    assert (pre.abs() > 3.0).float().mean() < 0.1


class _PrefersTheFirstHalt:
    """Logits that always rank action 1 first and road signs second."""

    def logits(self, batch: dict[str, np.ndarray]) -> np.ndarray:
        out = np.full(batch["action_mask"].shape, -1e9)
        out[:, 1], out[:, 0] = 1.0, 0.0
        return out


def test_max_hold_bars_an_action_chosen_that_long_for_the_cooldown() -> None:
    controller = cvtsc_baseline.UniversalCvtsc(max_hold=5)
    controller.actor = _PrefersTheFirstHalt()  # set: reset loads no weights
    env = CvtscParallelEnv("t3", cav_rate=0.9, demand="1500-2500", seed=1, duration=400,
                           observation="tokens")  # fmt: skip
    chosen = []
    try:
        observations, infos = env.reset(seed=1)
        controller.reset(env)
        while env.agents:
            (action,) = controller.act(observations, infos).values()
            chosen.append(action)
            observations, _, _, _, infos = env.step({a: action for a in env.agents})
    finally:
        env.close()
    text = "".join("h" if a == 1 else "." for a in chosen)  # h: the halt chosen
    assert max(len(p) for p in text.split(".")) == 5  # held up to max_hold, never past it
    for start in range(len(text) - 5):
        if text[start : start + 5] == "hhhhh":
            cooldown = int(controller.HOLD_COOLDOWN)
            assert "h" not in text[start + 5 : start + 5 + cooldown]  # then barred


class _FlipsBetweenTwoHalts:
    """Logits that rank halts 1 and 2 first in turn, 0.5 apart, at each call."""

    def __init__(self) -> None:
        self.calls = 0

    def logits(self, batch: dict[str, np.ndarray]) -> np.ndarray:
        out = np.full(batch["action_mask"].shape, -1e9)
        self.calls += 1
        out[:, 1], out[:, 2] = (1.0, 0.5) if self.calls % 2 else (0.5, 1.0)
        return out


def _direct_switches(margin: float, margin_for: float = 0.0) -> int:
    """How often a busy t3 episode goes straight from one halt to the other."""
    controller = cvtsc_baseline.UniversalCvtsc(switch_margin=margin, switch_margin_for=margin_for)
    controller.actor = _FlipsBetweenTwoHalts()  # set: reset loads no weights
    chosen, _ = _play_t3(controller)
    return sum(1 for a, b in itertools.pairwise(chosen) if a and b and a != b)


def test_switch_margin_keeps_the_previous_action_against_a_smaller_lead() -> None:
    assert _direct_switches(0.0) > 50  # without it the flipping policy flips
    assert _direct_switches(0.25) == _direct_switches(0.0)  # a lead above the margin wins
    assert _direct_switches(1.0) == 0  # kept while the other leads by less than the margin
    # for 5 s of a choice only: an older choice gives way to the lead, a young one does not
    assert 0 < _direct_switches(1.0, margin_for=5.0) < _direct_switches(0.0) / 3
    with pytest.raises(CvtscError, match="switch_margin_for"):
        cvtsc_baseline.UniversalCvtsc(switch_margin_for=-1)
    with pytest.raises(CvtscError, match="switch_margin"):
        cvtsc_baseline.UniversalCvtsc(switch_margin=-1)


class _HaltLeadsRoadSigns:
    """Logits that rank halt 1 first, 0.5 above road signs (action 0)."""

    def logits(self, batch: dict[str, np.ndarray]) -> np.ndarray:
        out = np.full(batch["action_mask"].shape, -1e9)
        out[:, 0], out[:, 1] = 0.0, 0.5
        return out


def test_halt_margin_keeps_road_signs_against_a_smaller_lead() -> None:
    def halts(margin: float) -> int:
        controller = cvtsc_baseline.UniversalCvtsc(halt_margin=margin)
        controller.actor = _HaltLeadsRoadSigns()  # set: reset loads no weights
        chosen, _ = _play_t3(controller)
        return sum(1 for a in chosen if a)

    assert halts(0.0) > 50 and halts(0.25) == halts(0.0)  # a lead above the margin halts
    assert halts(1.0) == 0  # a smaller lead: road signs
    with pytest.raises(CvtscError, match="halt_margin is a logit margin"):
        cvtsc_baseline.UniversalCvtsc(halt_margin=-1)
    with pytest.raises(CvtscError, match="tl-universal has no halt_margin"):
        cvtsc_baseline.UniversalLights(halt_margin=1)


class _FlipsBetweenPhases:
    """Logits that rank each light's phases first in turn, one more at each call; for the
    first ``calm_calls`` calls the phase shown first."""

    def __init__(self, calm_calls: int = 0) -> None:
        self.calls, self.calm_calls = 0, calm_calls

    def logits(self, batch: dict[str, np.ndarray]) -> np.ndarray:
        mask = batch["action_mask"].astype(bool)
        self.calls += 1
        out = np.where(mask, 0.0, -1e9)
        for row in range(len(out)):
            allowed = np.flatnonzero(mask[row])
            best = allowed[self.calls % len(allowed)]
            if self.calls <= self.calm_calls:
                best = int(np.argmax(batch["actions"][row, :, 0]))  # the phase shown
            out[row, best] = 1.0
        return out


def _phase_change_times(
    budget: float = 0.0, calm_calls: int = 0, start: float = 0.0
) -> list[float]:
    """When a busy signalized t3 light starts a phase change in 600 s under a flipping policy
    (``start``: the changes saved at the start)."""
    controller = cvtsc_baseline.UniversalLights(change_budget=budget, change_budget_start=start)
    controller.actor = _FlipsBetweenPhases(calm_calls)  # set: reset loads no weights
    env = CvtscParallelEnv("t3", cav_rate=0.5, demand="1500-2500", seed=4, duration=600,
                           control="signals", observation="tokens")  # fmt: skip
    starts = []
    try:
        observations, infos = env.reset(seed=4)
        controller.reset(env)
        while env.agents:
            now = env.time
            observations, _, _, _, infos = env.step(controller.act(observations, infos))
            if env.agents and env._agents["C"].amber_left == AMBER + ALL_RED:
                starts.append(now)  # the env began the amber of a change this step
    finally:
        env.close()
    return starts


def test_change_budget_earns_one_change_per_20_s_and_saves_a_few() -> None:
    free = _phase_change_times()
    starts = _phase_change_times(budget=3)
    interval = cvtsc_baseline.UniversalLights.CHANGE_INTERVAL
    # by any time t at most t / 20 changes, the first at 20 s; and the budget is spent
    assert all(t >= interval * k for k, t in enumerate(starts, start=1))
    assert 600 / 20 - 2 <= len(starts) <= 600 / 20 < len(free)
    # after a calm spell of about 200 s the changes saved (three, and what the budget earns
    # meanwhile) come as fast as the env lets them, then one per 20 s on average again
    calm = _phase_change_times(budget=3, calm_calls=200)
    gaps = np.diff(calm)
    assert calm[0] >= 200 and max(gaps[:3]) < interval
    assert all(t >= interval * k for k, t in enumerate(calm, start=1))
    assert np.mean(gaps[4:]) == pytest.approx(interval, abs=1)
    # tl-universal keeps 10 changes' budget unless told otherwise; 0 turns it off
    assert cvtsc_baseline.UniversalLights().change_budget == 10
    assert cvtsc_baseline.UniversalLights(change_budget=0).change_budget == 0
    assert cvtsc_baseline.UniversalCvtsc().change_budget == 0
    with pytest.raises(CvtscError, match="change_budget"):
        cvtsc_baseline.UniversalLights(change_budget=0.5)
    with pytest.raises(CvtscError, match="change_budget"):
        cvtsc_baseline.UniversalCvtsc(change_budget=3)


def test_a_budget_started_with_changes_saved_keeps_the_episodes_bound() -> None:
    interval = cvtsc_baseline.UniversalLights.CHANGE_INTERVAL
    starts = _phase_change_times(budget=3, start=2)
    # two changes at once, then by time t at most 2 + t / 20; never more than 600 / 20 in all
    assert starts[0] < interval and starts[1] < interval < starts[2]
    assert all(t >= interval * (k - 2) for k, t in enumerate(starts, start=1))
    assert 600 / 20 - 2 <= len(starts) <= 600 / 20
    assert len(_phase_change_times(budget=3)) <= len(starts)
    settings = cvtsc_baseline.UniversalLights(change_budget_start=1).declared_settings("t3")
    assert settings == {"change_budget": 10, "change_budget_start": 1}
    assert "change_budget_start" not in cvtsc_baseline.UniversalLights().declared_settings("t3")
    with pytest.raises(CvtscError, match="change_budget_start"):
        cvtsc_baseline.UniversalLights(change_budget=3, change_budget_start=4)


class _PrefersRoadSigns:
    """Logits that always rank road signs first."""

    def logits(self, batch: dict[str, np.ndarray]) -> np.ndarray:
        out = np.zeros(batch["action_mask"].shape)
        out[:, 0] = 1.0
        return out


def _play_t3(controller: Any, seed: int = 3) -> tuple[list[int], float]:
    """Actions taken on a busy t3 episode (400 s) and the vehicles' mean travel time."""
    env = CvtscParallelEnv("t3", cav_rate=0.9, demand="1500-2500", seed=seed, duration=400,
                           observation="tokens")  # fmt: skip
    chosen = []
    try:
        observations, infos = env.reset(seed=seed)
        controller.reset(env)
        while env.agents:
            (action,) = controller.act(observations, infos).values()
            chosen.append(action)
            observations, _, _, _, infos = env.step({a: action for a in env.agents})
        record = env.episode_record()
    finally:
        env.close()
    summary = summarize(passage_rows(record, 0), trip_rows(record, 0), [record.safety])
    return chosen, float(summary["travel_time_mean"])


def test_serve_after_gives_the_rule_its_way_where_the_policy_would_starve_a_side_road() -> None:
    from cvtsc_bench.baselines.courteous import RuleCourteous

    guarded = cvtsc_baseline.UniversalCvtsc(serve_after=20)
    guarded.actor = _PrefersRoadSigns()  # set: reset loads no weights
    plain = cvtsc_baseline.UniversalCvtsc()
    plain.actor = _PrefersRoadSigns()
    guarded_actions, guarded_time = _play_t3(guarded)
    plain_actions, plain_time = _play_t3(plain)
    rule_actions, rule_time = _play_t3(RuleCourteous(threshold=20))
    assert not any(plain_actions) and any(guarded_actions)  # the guard stepped in
    # a policy that never halts, guarded, is the rule wherever a CAV can be told anything
    assert guarded_time == pytest.approx(rule_time) and guarded_time != pytest.approx(plain_time)
    assert all(g in (0, r) for g, r in zip(guarded_actions, rule_actions, strict=True))
    with pytest.raises(CvtscError, match="serve_after"):
        cvtsc_baseline.UniversalCvtsc(serve_after=-1)


def test_agents_saved_before_the_exit_queue_feature_load_and_act_the_same() -> None:
    """An agent saved without the newest movement state feature (``exit_queue``) loads with a
    zero weight for it: the same logits and values as before; its optimizer moments too."""
    from cvtsc_bench.learn.token_policy import widen_optimizer_moments
    from cvtsc_bench.tokens import MOVEMENT_DESCRIPTOR, MOVEMENT_STATE

    obs = stack([_busy_observation("t3"), _busy_observation("random-junction:9")])
    torch.manual_seed(3)
    net = TokenActorCritic()
    for parameter in net.parameters():
        torch.nn.init.normal_(parameter, std=0.2)
    column = len(MOVEMENT_DESCRIPTOR) + MOVEMENT_STATE.index("exit_queue")
    keys = ("actor.movement.0.weight", "critic.movement.0.weight")
    with torch.no_grad():
        for key in keys:
            net.state_dict()[key][:, column] = 0.0  # what an older agent computes
        logits, values = net({k: torch.as_tensor(v) for k, v in obs.items()})
    old = {k: v.clone() for k, v in net.state_dict().items()}
    for key in keys:
        old[key] = torch.cat([old[key][:, :column], old[key][:, column + 1 :]], 1)
    loaded = TokenActorCritic()
    loaded.load_state_dict(old)
    with torch.no_grad():
        again, values_again = loaded({k: torch.as_tensor(v) for k, v in obs.items()})
    assert torch.equal(again, logits) and torch.equal(values_again, values)
    optimizer = make_optimizer(loaded, TrainConfig(observation="tokens"))
    weight = loaded.actor.movement[0].weight
    optimizer.state[weight] = {"exp_avg": old[keys[0]].clone(), "step": torch.tensor(3.0)}
    widen_optimizer_moments(loaded, optimizer)
    moment = optimizer.state[weight]["exp_avg"]
    assert moment.shape == weight.shape and not moment[:, column].any()


def test_agents_saved_before_the_action_clock_load_and_act_the_same(tmp_path: Path) -> None:
    """A courtesy agent saved with the four action features before ``current`` and
    ``held_time`` loads with zero weights for them: the same logits as before, whatever the
    new features say; its optimizer moments widen too; the shipped one loads so."""
    from cvtsc_bench.learn.policy import AgentFile
    from cvtsc_bench.learn.token_policy import widen_optimizer_moments
    from cvtsc_bench.tokens import ACTION_FEATURES

    obs = stack([_busy_observation("t3"), _busy_observation("random-junction:9")])
    obs["actions"][:, 1, ACTION_FEATURES.index("current")] = 1.0
    obs["actions"][:, 1, ACTION_FEATURES.index("held_time")] = 0.3
    torch.manual_seed(4)
    net = TokenActorCritic()
    for parameter in net.parameters():
        torch.nn.init.normal_(parameter, std=0.2)
    old_features = ACTION_FEATURES.index("current")
    key = "actor.action.0.weight"
    with torch.no_grad():
        net.state_dict()[key][:, old_features : len(ACTION_FEATURES)] = 0.0
        logits, values = net({k: torch.as_tensor(v) for k, v in obs.items()})
    old = {k: v.clone() for k, v in net.state_dict().items()}
    old[key] = torch.cat([old[key][:, :old_features], old[key][:, len(ACTION_FEATURES) :]], 1)
    loaded = TokenActorCritic()
    loaded.load_state_dict(old)
    with torch.no_grad():
        again, values_again = loaded({k: torch.as_tensor(v) for k, v in obs.items()})
    assert torch.allclose(again, logits, atol=1e-6) and torch.equal(values_again, values)
    optimizer = make_optimizer(loaded, TrainConfig(observation="tokens"))
    weight = loaded.actor.action[0].weight
    optimizer.state[weight] = {"exp_avg": old[key].clone(), "step": torch.tensor(3.0)}
    widen_optimizer_moments(loaded, optimizer)
    moment = optimizer.state[weight]["exp_avg"]
    assert moment.shape == weight.shape
    assert not moment[:, old_features : len(ACTION_FEATURES)].any()
    shipped_file = cvtsc_baseline.universal_weights()
    assert shipped_file is not None
    agent = AgentFile.load(shipped_file).policy
    assert not agent.signals and agent.action_features == len(ACTION_FEATURES)
    assert not agent.actor.action[0].weight[:, old_features : len(ACTION_FEATURES)].any()
    saved = tmp_path / "new.pt"
    AgentFile(policy=loaded, meta={}).save(saved)
    assert not AgentFile.load(saved).policy.signals
