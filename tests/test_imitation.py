"""Behaviour cloning as a warm start (``TrainConfig.teacher``) and the rule's reference line."""

from __future__ import annotations

import copy
import csv
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import torch

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.learn.config import TrainConfig
from cvtsc_bench.learn.policy import AgentFile
from cvtsc_bench.learn.ppo import (
    _tensors,
    grouped_optimizer_state,
    imitation_update,
    make_optimizer,
    ppo_update,
)
from cvtsc_bench.learn.rollout import TOKENS, collect_episode, priced_target
from cvtsc_bench.learn.token_policy import TokenActorCritic
from cvtsc_bench.learn.trainer import Trainer, build_policies, frozen_policies

TEACHING = TrainConfig(observation="tokens", scenario="t3", demand="1500-2500", token_width=16,
                       episode_duration=400.0, teacher="courteous", teacher_iterations=1,
                       epochs=10, minibatch=64)  # fmt: skip


def _teacher_batch(seed_of_student: int) -> dict:
    torch.manual_seed(seed_of_student)
    student = {TOKENS: TokenActorCritic(width=16).frozen()}
    return collect_episode(TEACHING, student, seed=11, teach=True)["batches"][TOKENS]


def _taught_for_one_iteration(**fields: object) -> TrainConfig:
    """A tiny run on t3: one iteration of the courteous rule, one of PPO."""
    return TrainConfig(observation="tokens", scenario="t3", token_width=16, workers=1,
                       episode_duration=150.0, episodes_per_iteration=1, total_steps=300,
                       teacher="courteous", teacher_iterations=1, eval_episodes=1,
                       **fields)  # type: ignore[arg-type]  # fmt: skip


def test_the_teacher_plays_whatever_the_student_would_have_chosen() -> None:
    one, other = _teacher_batch(0), _teacher_batch(1)
    assert np.array_equal(one["actions"], other["actions"])  # the rule chose, not the student
    assert (one["actions"] > 0).sum() >= 5  # the rule halted CAVs for the side road
    assert not np.array_equal(one["returns"], other["returns"])  # returns: the student's critic


def test_imitation_fits_the_teachers_choices() -> None:
    batch = _teacher_batch(0)
    torch.manual_seed(0)
    student = TokenActorCritic(width=16)
    optimizer = make_optimizer(student, TEACHING)
    rng = np.random.default_rng(0)
    first = imitation_update(student, optimizer, batch, TEACHING, rng)
    for _ in range(20):  # until it fits (about 12 updates), at most 20
        last = imitation_update(student, optimizer, batch, TEACHING, rng)
        fitted = last["policy_loss"] < 0.5 * first["policy_loss"]  # the cross-entropy
        if fitted and last["imitation/accuracy"] > 0.8:
            break
    assert last["policy_loss"] < 0.5 * first["policy_loss"]
    assert last["imitation/accuracy"] > 0.75  # from 0.45 (a random policy)
    greedy = frozen_policies({TOKENS: student})[TOKENS]
    logits, _ = greedy.forward(batch["obs"])
    assert (logits.argmax(axis=1) == batch["actions"]).mean() > 0.75


def test_a_run_learns_from_its_teacher_then_goes_on_with_ppo(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CVTSC_BENCH_CACHE", str(tmp_path / "cache"))
    cfg = _taught_for_one_iteration(rule_reference="courteous", eval_every=2,
                                    eval_duration=200.0)  # fmt: skip
    final = Trainer(cfg, tmp_path / "run").train(progress=False)
    with open(tmp_path / "run" / "progress.csv", newline="") as fh:
        taught, tuned = csv.DictReader(fh)
    assert taught["imitation/accuracy"] and not tuned["imitation/accuracy"]
    assert tuned["approx_kl"] and not taught["approx_kl"]
    rule = json.loads((tmp_path / "run" / "rule_eval.json").read_text())
    signs = json.loads((tmp_path / "run" / "reference_eval.json").read_text())
    assert rule["controller"] == "courteous" and rule.keys() == signs.keys()
    assert any(rule[k] != signs[k] for k in rule if k != "controller")
    assert AgentFile.load(final).meta["reference_eval_rule"] == rule
    assert AgentFile.load(tmp_path / "run" / "taught.pt").meta["iteration"] == 1


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"teacher": "tl-universal"}, "teacher tl-universal acts on signals"),
        ({"teacher_iterations": 3}, "no teacher is named"),
        ({"teacher_coef": 0.1}, "no teacher is named"),
        ({"rule_reference": "no-such-rule"}, "no-such-rule"),
        ({"teacher_cost_temperature": 10.0}, "needs a teacher"),
        ({"teacher": "courteous", "teacher_cost_temperature": -1.0}, "at least 0"),
    ],
)
def test_a_teacher_that_cannot_teach_this_run_is_refused(fields: dict, message: str) -> None:
    with pytest.raises(CvtscError, match=message):
        Trainer(TrainConfig(observation="tokens", **fields), Path("unused"))


@pytest.mark.parametrize("count", ["eval_every", "workers", "episodes_per_iteration"])
def test_a_count_of_zero_is_refused_before_anything_runs(count: str, tmp_path: Path) -> None:
    with pytest.raises(CvtscError, match=f"{count} is a count, at least 1"):
        Trainer(TrainConfig(**{count: 0}), tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_max_pressure_teaches_the_light_policy() -> None:
    """tl-universal's recipe starts from max-pressure: on the signalized variant the rule's
    phases, not the student's, are played and recorded."""
    cfg = TrainConfig(observation="tokens", scenario="t3", controller="tl", token_width=16,
                      demand="1500-2500", episode_duration=300.0, teacher="max-pressure",
                      teacher_iterations=1)  # fmt: skip
    played = []
    for seed_of_student in (0, 1):
        torch.manual_seed(seed_of_student)
        student = frozen_policies(build_policies(cfg))
        played.append(collect_episode(cfg, student, seed=5, teach=True)["batches"][TOKENS])
    assert np.array_equal(played[0]["actions"], played[1]["actions"])
    assert len(set(played[0]["actions"].tolist())) >= 2  # max-pressure switches phases


def test_a_watching_teacher_labels_the_students_own_decisions() -> None:
    """With ``teacher_coef`` the student plays and the rule names its choice at each of the
    student's decisions; without, the decisions carry no label."""
    torch.manual_seed(0)
    student = {TOKENS: TokenActorCritic(width=16).frozen()}
    watched = collect_episode(replace(TEACHING, teacher_coef=0.5), student, seed=12)
    alone = collect_episode(TEACHING, student, seed=12)
    labelled, unlabelled = watched["batches"][TOKENS], alone["batches"][TOKENS]
    assert np.array_equal(labelled["actions"], unlabelled["actions"])  # the student played
    assert (labelled["taught"] >= 0).all() and (unlabelled["taught"] == -1).all()
    assert (labelled["taught"] > 0).any()  # the rule would have halted CAVs here
    assert (labelled["taught"] != labelled["actions"]).any()


def test_kickstarting_pulls_the_policy_towards_the_teachers_choices() -> None:
    """The cross-entropy towards the watching teacher's labels joins the PPO loss: the same
    updates of the same batch leave the rule's choices far likelier with it than without."""
    torch.manual_seed(0)
    start = TokenActorCritic(width=16)
    cfg = replace(TEACHING, teacher_coef=1.0, epochs=4)
    played = collect_episode(cfg, {TOKENS: start.frozen()}, seed=12)["batches"][TOKENS]
    agreement = {}
    for coef in (0.0, 1.0):
        net, run = copy.deepcopy(start), replace(cfg, teacher_coef=coef)
        optimizer, rng = make_optimizer(net, run), np.random.default_rng(0)
        for _ in range(4):
            stats = ppo_update(net, optimizer, played, run, rng)
        with torch.no_grad():
            dist, _ = net.evaluate({k: torch.as_tensor(v) for k, v in played["obs"].items()})
            taught = torch.as_tensor(played["taught"])
            agreement[coef] = float(dist.log_prob(taught).mean())  # mean log-likelihood
    assert "teacher/agreement" in stats
    assert agreement[1.0] > agreement[0.0] + 0.1, agreement


@pytest.fixture
def pinned_numerics():
    """Torch's process-wide numerics pinned: denormals flushed, as a training run leaves
    them, and two threads (this machine's cores; the count put back afterwards), so that a
    test of one update's figures does not depend on the tests before it in the process (a
    run with ``overlap_update`` set one thread) or on the machine. The figures differ with
    the thread count: on one thread the KL bound below is missed (0.036)."""
    threads = torch.get_num_threads()
    torch.set_flush_denormal(True)
    torch.set_num_threads(2)
    yield
    torch.set_num_threads(threads)


@pytest.mark.usefixtures("pinned_numerics")
def test_target_kl_ends_an_update_before_the_policy_moves_far() -> None:
    """A policy cloned from the rule is peaked; one PPO update of its own episode moves it
    far unless ``target_kl`` ends the minibatch passes."""
    torch.manual_seed(0)
    start = TokenActorCritic(width=16)
    cloning = replace(TEACHING, learning_rate=1e-3)  # a peaked policy in fewer passes
    optimizer, rng = make_optimizer(start, cloning), np.random.default_rng(0)
    taught = _teacher_batch(0)
    for _ in range(4):
        imitation_update(start, optimizer, taught, cloning, rng)
    for group in optimizer.param_groups:  # PPO goes on at the recipe's rate
        group["lr"] = TEACHING.learning_rate
    played = collect_episode(TEACHING, {TOKENS: start.frozen()}, seed=12)["batches"][TOKENS]
    obs = {k: torch.as_tensor(v) for k, v in played["obs"].items()}
    moved = {}
    for target in (0.0, 0.01):
        net, cfg = copy.deepcopy(start), replace(TEACHING, target_kl=target)
        going_on = make_optimizer(net, cfg)  # with the moments of the cloning, as in a run
        going_on.load_state_dict(optimizer.state_dict())
        stats = ppo_update(net, going_on, played, cfg, np.random.default_rng(0))
        with torch.no_grad():
            kl = torch.distributions.kl_divergence(start.evaluate(obs)[0], net.evaluate(obs)[0])
        moved[target] = (stats["steps"], float(kl.mean()))
    assert moved[0.01][0] < moved[0.0][0]  # fewer minibatch steps
    assert moved[0.01][1] < min(moved[0.0][1], 3 * 0.01)  # near the target, not past it


def test_past_the_kl_stop_the_value_trains_on_and_the_policy_stays() -> None:
    torch.manual_seed(0)
    net = TokenActorCritic(width=16)
    played = collect_episode(TEACHING, {TOKENS: net.frozen()}, seed=12)["batches"][TOKENS]
    cfg = replace(TEACHING, target_kl=1e-12)
    optimizer = make_optimizer(net, cfg)
    first = ppo_update(net, optimizer, played, cfg, np.random.default_rng(0))
    assert first["steps"] == 1.0  # the second minibatch already passes the bound
    # the policy has moved since it played: a second update stops before its first step
    before = copy.deepcopy(net)
    second = ppo_update(net, optimizer, played, cfg, np.random.default_rng(1))
    assert second["steps"] == 0.0 and second["value_loss"] < first["value_loss"]
    for (name, now), then in zip(net.named_parameters(), before.parameters(), strict=True):
        policy_side = name.startswith(("actor.", "pointer."))
        assert torch.equal(now, then) == policy_side, name


def test_past_the_kl_stop_the_actor_is_not_run_and_the_update_is_unchanged() -> None:
    """After the stop only the critic runs (its encoder, not the actor's): the same update,
    to the last bit, as when both networks ran on every minibatch."""
    torch.manual_seed(0)
    start = TokenActorCritic(width=16)
    played = collect_episode(TEACHING, {TOKENS: start.frozen()}, seed=12)["batches"][TOKENS]
    cfg = replace(TEACHING, target_kl=1e-12)
    results = {}
    for both in (False, True):
        net = copy.deepcopy(start)
        if both:  # the actor runs beside the critic, as before
            critic = net.value_of
            net.value_of = lambda obs, net=net, critic=critic: (net.actor(obs), critic(obs))[1]  # type: ignore[method-assign]
        runs: list[int] = []
        net.actor.register_forward_hook(lambda *_, runs=runs: runs.append(1))
        stats = ppo_update(net, make_optimizer(net, cfg), played, cfg, np.random.default_rng(0))
        results[both] = (stats, [p.detach().clone() for p in net.parameters()], len(runs))
    (fast, fast_params, fast_runs), (slow, slow_params, slow_runs) = results[False], results[True]
    assert fast == slow
    assert all(torch.equal(a, b) for a, b in zip(fast_params, slow_params, strict=True))
    assert fast_runs == 2 < slow_runs  # the minibatch that stepped and the one that stopped


def test_the_policy_learns_at_its_own_rate_once_ppo_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CVTSC_BENCH_CACHE", str(tmp_path / "cache"))
    cfg = _taught_for_one_iteration(policy_learning_rate=1e-5, eval_every=5, eval_duration=60.0)
    trainer = Trainer(cfg, tmp_path / "run")
    trainer.train(progress=False)
    policy_group, value_group = trainer.optimizers[TOKENS].param_groups
    assert (policy_group["lr"], value_group["lr"]) == (1e-5, cfg.learning_rate)
    resumed = Trainer.resume(tmp_path / "run")
    assert [g["lr"] for g in resumed.optimizers[TOKENS].param_groups] == [1e-5, cfg.learning_rate]


def test_a_checkpoint_with_one_optimizer_group_resumes_grouped() -> None:
    """Token checkpoints before the policy and value got groups of their own load as two."""
    torch.manual_seed(0)
    net = TokenActorCritic(width=16)
    single = torch.optim.AdamW(net.parameters(), lr=1e-3)
    for p in net.parameters():
        p.grad = torch.full_like(p, 0.5)
    single.step()
    grouped = make_optimizer(net, TEACHING)
    grouped.load_state_dict(grouped_optimizer_state(net, single.state_dict()))
    for param in net.parameters():
        assert torch.equal(grouped.state[param]["exp_avg"], single.state[param]["exp_avg"])


def _actions_played(controller: str, scenario: str, observation: str) -> list[dict[str, int]]:
    """The actions ``controller`` takes in a short 1000-2000 v/h episode (seed 900000)."""
    from cvtsc_bench.controllers import load_controller
    from cvtsc_bench.env import parallel_env
    from cvtsc_bench.loop import play_episode

    env = parallel_env(scenario, cav_rate=0.5, duration=300.0, demand="1000-2000",
                       observation=observation)  # fmt: skip
    chosen = load_controller(controller)
    played: list[dict[str, int]] = []

    def decide(observations: dict, infos: dict) -> dict[str, int]:
        played.append(chosen.act(observations, infos))
        return played[-1]

    try:
        play_episode(env, 900000, decide, on_reset=lambda: chosen.reset(env))
    finally:
        env.close()
    return played


SPECIALIST_TEACHER = "cvtsc_bench.baselines.cvtsc:SpecialistOrRule"


def test_a_specialist_teaches_on_the_token_observation_as_it_acts_on_its_own() -> None:
    on_slots = _actions_played("cvtsc", "t3", "slots")
    assert sum(any(a.values()) for a in on_slots) >= 10  # a5 halts CAVs in this episode
    assert _actions_played("cvtsc", "t3", "tokens") == on_slots
    assert _actions_played(SPECIALIST_TEACHER, "t3", "tokens") == on_slots


def test_where_no_specialist_ships_the_teacher_is_the_courteous_rule() -> None:
    rule = _actions_played("courteous", "random-junction:5", "tokens")
    assert any(any(a.values()) for a in rule)
    assert _actions_played(SPECIALIST_TEACHER, "random-junction:5", "tokens") == rule


def test_dagger_plays_the_policy_and_learns_the_teachers_labels_for_its_states(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``dagger_iterations``: after cloning, the student plays, the teacher labels each of
    its decisions, and the update fits those labels (not the student's own actions)."""
    torch.manual_seed(0)
    student = {TOKENS: TokenActorCritic(width=16).frozen()}
    dagger = replace(TEACHING, teacher_iterations=0, dagger_iterations=1)
    batch = collect_episode(dagger, student, seed=12, watch=True)["batches"][TOKENS]
    alone = collect_episode(dagger, student, seed=12)["batches"][TOKENS]
    assert np.array_equal(batch["actions"], alone["actions"])  # the student played
    assert (batch["taught"] >= 0).all() and (alone["taught"] == -1).all()
    assert (batch["taught"] != batch["actions"]).mean() > 0.3  # an untrained student errs

    monkeypatch.setenv("CVTSC_BENCH_CACHE", str(tmp_path / "cache"))
    cfg = replace(_taught_for_one_iteration(dagger_iterations=1), total_steps=450)
    Trainer(cfg, tmp_path / "run").train(progress=False)
    with open(tmp_path / "run" / "progress.csv", newline="") as fh:
        cloned, daggered, tuned = csv.DictReader(fh)
    assert cloned["imitation/accuracy"] and daggered["imitation/accuracy"]
    assert tuned["approx_kl"] and not daggered["approx_kl"]
    assert AgentFile.load(tmp_path / "run" / "taught.pt").meta["iteration"] == 2


def test_dagger_learns_the_labels_not_the_actions_played() -> None:
    """The DAgger update's targets are the teacher's labels: fitting them raises the
    student's agreement with the teacher on the states it reached itself."""
    torch.manual_seed(0)
    policy = TokenActorCritic(width=16)
    dagger = replace(TEACHING, teacher_iterations=0, dagger_iterations=1, epochs=20)
    batch = collect_episode(dagger, {TOKENS: policy.frozen()}, seed=12, watch=True)
    batch = batch["batches"][TOKENS]
    trainer = Trainer(replace(dagger, workers=1), Path("unused"))
    trainer.policies[TOKENS].load_state_dict(policy.state_dict())
    stats = trainer._update(trainer.policies[TOKENS], trainer.optimizers[TOKENS], batch)
    logits, _ = trainer.policies[TOKENS].frozen().forward(batch["obs"])
    assert stats["imitation/accuracy"] > 0.0
    assert (logits.argmax(axis=1) == batch["taught"]).mean() > 0.75


def test_priced_candidates_become_a_soft_label_over_the_allowed_ones() -> None:
    obs = {"action_mask": np.array([1, 1, 1, 0], np.float32),
           "action_allowed": np.array([1, 1, 0, 0], np.float32)}  # fmt: skip
    target = priced_target({0: 110.0, 1: 100.0, 2: 50.0}, obs, temperature=10.0)
    assert target is not None and target[2] == target[3] == 0.0  # 2 is not allowed now
    assert target[1] / target[0] == pytest.approx(np.e) and target.sum() == pytest.approx(1.0)
    assert priced_target({1: 100.0}, obs, 10.0) is None  # one price: the choice alone
    assert priced_target(None, obs, 10.0) is None


def test_a_planning_teacher_s_prices_are_soft_labels_that_imitation_fits() -> None:
    """With ``teacher_cost_temperature``, the decisions where ``lookahead`` priced its
    candidates carry the softmax of their costs, whose peak is the teacher's own label;
    imitation on them learns those distributions, where its choice alone would not."""
    torch.manual_seed(0)
    policy = TokenActorCritic(width=16)
    priced = replace(TEACHING, teacher="cvtsc_bench.baselines.lookahead:Lookahead",
                     teacher_iterations=0, dagger_iterations=1, episode_duration=120.0,
                     teacher_cost_temperature=10.0, learning_rate=3e-3)  # fmt: skip
    batch = collect_episode(priced, {TOKENS: policy.frozen()}, seed=12, watch=True)
    batch = batch["batches"][TOKENS]
    rows = np.flatnonzero(batch["targets"].sum(axis=1) > 0)
    assert len(rows) >= 5 and np.allclose(batch["targets"][rows].sum(axis=1), 1.0)
    targets = batch["targets"][rows]
    assert (targets[np.arange(len(rows)), batch["taught"][rows]] == targets.max(axis=1)).all()
    assert (targets * (1 - batch["obs"]["action_allowed"][rows])).sum() == 0
    # the priced decisions alone, labelled as the trainer's DAgger update labels them
    obs = {key: value[rows] for key, value in batch["obs"].items()}
    choices = {"obs": obs, "actions": batch["taught"][rows], "returns": batch["returns"][rows]}

    def gap_after_fitting(labels: dict) -> float:
        """The mean KL(target || policy) on those decisions after 8 imitation updates."""
        student = copy.deepcopy(policy)
        optimizer, rng = make_optimizer(student, priced), np.random.default_rng(0)
        for _ in range(8):
            stats = imitation_update(student, optimizer, labels, priced, rng)
        with torch.no_grad():
            log_probs = student.evaluate(_tensors(obs))[0].logits
        target = torch.as_tensor(targets)[:, : log_probs.shape[-1]]
        assert stats.get("imitation/priced_share", 1.0) == 1.0
        return float(
            torch.where(target > 0, target * (target.log() - log_probs), 0.0).sum(-1).mean()
        )

    soft = gap_after_fitting({**choices, "targets": targets})
    assert soft < 0.2 and gap_after_fitting(choices) > 4 * soft


KICKSTART_TEACHER = "cvtsc_bench.baselines.cvtsc:SpecialistWhereShipped"


def test_the_kickstarting_teacher_labels_only_where_a_specialist_ships(tmp_path: Path) -> None:
    """SpecialistWhereShipped names a5's choices on t3 and none on a generated junction, so
    the cross-entropy term pulls towards the specialists only where they exist."""
    torch.manual_seed(0)
    student = {TOKENS: TokenActorCritic(width=16).frozen()}
    watching = replace(TEACHING, teacher=KICKSTART_TEACHER, teacher_iterations=0,
                       teacher_coef=0.1, episode_duration=200.0)  # fmt: skip
    on_t3 = collect_episode(watching, student, seed=12)["batches"][TOKENS]["taught"]
    junction = replace(watching, scenario="random-junction:5")
    elsewhere = collect_episode(junction, student, seed=12)["batches"][TOKENS]["taught"]
    assert (on_t3 >= 0).all() and len(elsewhere) > 0 and (elsewhere == -1).all()
    for playing in ({"teacher_iterations": 1}, {"dagger_iterations": 1}):
        with pytest.raises(CvtscError, match="only watches"):
            Trainer(replace(watching, **playing), tmp_path)


SELF_TEACHER = "cvtsc_bench.baselines.cvtsc:SpecialistOrUniversal"


def test_the_refining_teacher_is_the_specialist_on_t3_and_the_universal_policy_elsewhere() -> None:
    """SpecialistOrUniversal plays a5 on t3 (as ``cvtsc`` does there) and the shipped
    cvtsc-universal on a generated junction and on the corridor, whose shipped agent the
    universal policy beats."""
    assert _actions_played(SELF_TEACHER, "t3", "tokens") == _actions_played("cvtsc", "t3", "slots")
    for scenario in ("random-junction:5", "corridor"):
        universal = _actions_played("cvtsc-universal", scenario, "tokens")
        assert any(any(a.values()) for a in universal)
        assert _actions_played(SELF_TEACHER, scenario, "tokens") == universal


def test_the_survey_teacher_lets_the_rule_teach_where_it_beat_the_universal_policy() -> None:
    """experiments/teachers.py: on training net 23, where courteous beat the shipped policy
    in the committed survey, the rule's actions; on net 68, where it lost, the universal
    policy's; on t3 the specialist's, as SpecialistOrUniversal."""
    root = Path(__file__).resolve().parents[1]
    teacher = f"{root / 'experiments' / 'teachers.py'}:SpecialistRuleOrUniversal"
    from cvtsc_bench.controllers import load_controller

    rule_nets = load_controller(teacher).rule_nets
    assert "random-junction-v1:23" in rule_nets and "random-junction-v1:68" not in rule_nets
    rule = _actions_played("courteous", "random-junction-v1:23", "tokens")
    assert rule != _actions_played("cvtsc-universal", "random-junction-v1:23", "tokens")
    assert _actions_played(teacher, "random-junction-v1:23", "tokens") == rule
    universal = _actions_played("cvtsc-universal", "random-junction-v1:68", "tokens")
    assert any(any(a.values()) for a in universal)
    assert _actions_played(teacher, "random-junction-v1:68", "tokens") == universal
    assert _actions_played(teacher, "t3", "tokens") == _actions_played("cvtsc", "t3", "slots")
