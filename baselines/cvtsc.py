"""CVTSC: the paper's learned courteous controller (PPO agents shipped in baselines/agents/).

``cvtsc`` picks, for the env's scenario, the agent trained nearest the env's CAV rate (as the
paper did for tulla), and where no specialist ships (a user's net, a generated junction) the
layout-free ``cvtsc-universal`` (saying so on stderr). ``cvtsc-a5``
(or any agent name in the scenario's ``index.toml``) picks one explicitly; ``agent_file=PATH``
(a controller option) loads any agent file, e.g. a training run's ``best.pt``. Agents act
greedily, and only where a CAV is in the zone.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from cvtsc_bench import shipped
from cvtsc_bench.baselines.courteous import RuleCourteous
from cvtsc_bench.controllers import Controller
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.observation import SlotObservation
from cvtsc_bench.tokens import resting_action


def agents_folder(scenario_name: str) -> Path:
    return shipped.agents_folder() / scenario_name


def agent_index(scenario_name: str) -> dict[str, dict[str, Any]]:
    """Shipped agents of a scenario: name -> {file, cav_rate, nearest}."""
    path = agents_folder(scenario_name) / "index.toml"
    if not path.is_file():
        return {}
    return tomllib.loads(path.read_text())


def nearest_candidates(scenario_name: str, controls: str = "cav") -> dict[str, dict[str, Any]]:
    """Shipped agents ``cvtsc`` may pick by CAV rate: ``nearest`` ones for these controls."""
    return {
        name: entry
        for name, entry in agent_index(scenario_name).items()
        if entry.get("nearest", True) and entry.get("controls", "cav") == controls
    }


RULES_INSTEAD = {"cav": "courteous", "signals": "max-pressure, fixed-time or actuated"}
"""What to run where no learned agent ships, by what the agent controls."""


def choose_agent(
    scenario_name: str, cav_rate: float | None, variant: str | None, controls: str = "cav"
) -> str:
    """The agent name to use: ``variant`` if given, else the nearest CAV rate."""
    index = agent_index(scenario_name)
    if not index:
        ships = sorted(p.name for p in shipped.agents_folder().iterdir()
                       if p.is_dir() and p.name != "universal")  # fmt: skip
        what = "learned light controller (tl)" if controls == "signals" else "CVTSC agent"
        raise CvtscError(
            f"no trained {what} ships for scenario {scenario_name!r} (they ship for "
            f"{', '.join(ships)}); run a rule there: {RULES_INSTEAD.get(controls, 'rs')}"
        )
    if variant is not None:
        if variant not in index:
            raise CvtscError(
                f"no agent {variant!r} for {scenario_name}; shipped: {', '.join(sorted(index))}"
            )
        return variant
    rate = 0.5 if cav_rate is None else cav_rate
    candidates = nearest_candidates(scenario_name)
    if not candidates:
        raise CvtscError(f"no CVTSC agent ships for scenario {scenario_name!r}")
    return min(candidates, key=lambda k: (abs(candidates[k]["cav_rate"] - rate), k))


def universal_weights(name: str = "cvtsc-universal") -> Path | None:
    """A shipped layout-free agent's weights (``universal/NAME.pt``), or None while none ship."""
    path = shipped.agents_folder() / "universal" / f"{name}.pt"
    return path if path.is_file() else None


class CvtscAgent(Controller):
    """Greedy shipped PPO policy per intersection."""

    name = "cvtsc"
    controls = "cav"
    universal_name = "cvtsc-universal"
    """The layout-free agent that acts where no specialist ships."""

    def __init__(self, variant: str | None = None, agent_file: str | Path | None = None) -> None:
        self.variant = variant
        self.named = variant is not None or agent_file is not None
        """A variant or file the user picked: it never falls back."""
        self.agent_file = Path(agent_file) if agent_file is not None else None
        self.policies: dict[str, Any] = {}
        self.agent_name = ""
        self.universal: UniversalCvtsc | None = None
        """Acts instead where no specialist ships (see :meth:`falls_back_on`)."""
        self.slot_encoders: dict[str, SlotObservation] = {}
        """On an env giving token observations (a distillation teacher's): each agent's slot
        observation, encoded here from its zone."""

    def specialist_ships(self, scenario_name: str) -> bool:
        """Whether a shipped agent of this controller (its variant, or any for the nearest
        CAV rate) exists for ``scenario_name``."""
        if self.variant is not None:
            return self.variant in agent_index(scenario_name)
        return bool(nearest_candidates(scenario_name, self.controls))

    def falls_back_on(self, scenario: Any) -> bool:
        """True where no specialist ships for ``scenario`` and the universal agent does
        (plain ``cvtsc`` / ``tl`` only: a named variant or ``agent_file`` never falls back)."""
        return self._fallback(scenario.name) is not None

    def _fallback(self, scenario_name: str) -> Path | None:
        """The universal agent's weights where this controller falls back to them."""
        if self.named or self.specialist_ships(scenario_name):
            return None
        return universal_weights(self.universal_name)

    def observation_on(self, scenario: Any) -> str:
        """The observation the env must give on ``scenario``: tokens where it falls back."""
        return "tokens" if self.falls_back_on(scenario) else "slots"

    def notes_on(self, scenario: Any) -> list[str]:
        """What a run on ``scenario`` should tell its user."""
        if not self.falls_back_on(scenario):
            return []
        return [f"{self.name}: no specialist ships for {scenario.id}; acting with "
                f"{self.universal_name}, the layout-free policy"]  # fmt: skip

    def fingerprint_files(self, scenario_name: str) -> list[Path]:
        """The agent files this controller may load on a scenario (part of its leaderboard
        hash): the named variant's, or every candidate for the nearest CAV rate, or the
        universal agent where it falls back. Agents it never loads leave the hash alone."""
        if self.agent_file is not None:
            return [self.agent_file]
        fallback = self._fallback(scenario_name)
        if fallback is not None:
            return [fallback]
        index = agent_index(scenario_name)
        if self.variant is not None:
            names = [self.variant] if self.variant in index else []
        else:
            names = sorted(nearest_candidates(scenario_name, self.controls))
        folder = agents_folder(scenario_name)
        return [folder / index[name]["file"] for name in names]

    def declared_settings(self, scenario_name: str) -> dict[str, Any]:
        """The universal agent's, where it acts with it (part of the leaderboard hash)."""
        if self._fallback(scenario_name) is None:
            return {}
        return UNIVERSAL_CLASSES[self.universal_name]().declared_settings(scenario_name)

    def reset(self, env: Any) -> None:
        if self.falls_back_on(env.scenario):
            universal = UNIVERSAL_CLASSES[self.universal_name]
            self.universal = self.universal or universal()
            self.universal.reset(env)
            self.agent_name = self.universal_name
            return
        self.universal = None
        from cvtsc_bench.learn.policy import AgentFile, resolve_agent_path  # torch: only here

        scenario = env.scenario.name
        if self.agent_file is not None:
            self.agent_name = str(self.agent_file)
            agent = AgentFile.load(resolve_agent_path(str(self.agent_file)))
        else:
            self.agent_name = choose_agent(scenario, env.cav_rate, self.variant, self.controls)
            entry = agent_index(scenario)[self.agent_name]
            agent = AgentFile.load(agents_folder(scenario) / entry["file"])
        self.policies, self.slot_encoders, self.env = {}, {}, env
        for a in env.possible_agents:
            shape = env.observation_space(a).shape
            if shape is None:  # the token observation: the agent reads the paper's slots
                inter, zone_range = env.intersection(a), env.scenario.zone_range
                encoder = SlotObservation(inter, zone_range, env.duration, self.controls == "cav")
                self.slot_encoders[a] = encoder
                shape = (encoder.size,)
            obs_dim = int(np.prod(shape))
            if agent.policy.obs_dim != obs_dim or agent.policy.n_actions != env.action_space(a).n:
                raise CvtscError(
                    f"agent {self.agent_name} was trained for another layout than {a} of "
                    f"{env.scenario.id} ({agent.policy.obs_dim} inputs, {obs_dim} given)"
                )
            self.policies[a] = agent.policy.frozen()

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        if self.universal is not None:
            return self.universal.act(observations, infos)
        if self.slot_encoders:
            now, env = self.env.time, self.env
            observations = {
                a: self.slot_encoders[a].encode(env.zone_vehicles(a), now)
                if infos[a]["needs_action"] else None
                for a in observations
            }  # fmt: skip
        return {
            a: self.policies[a].greedy(obs) if infos[a]["needs_action"] else 0
            for a, obs in observations.items()
        }


class SpecialistOrRule(Controller):
    """A teacher for distilling the shipped agents into a layout-free policy (``teacher =
    "cvtsc_bench.baselines.cvtsc:SpecialistOrRule"`` in a training config): on each
    episode's scenario the specialist ``cvtsc`` picks there (nearest CAV rate) where one
    ships, else the ``courteous`` rule; never the universal agent. Acts on slot and token
    observations alike."""

    name = "specialist-or-courteous"
    controls = "cav"

    def __init__(self) -> None:
        self.specialist = CvtscAgent()
        self.fallback: Controller = self.make_fallback()
        """What acts where the specialist does not teach."""
        self.acting: Controller = self.fallback

    def make_fallback(self) -> Controller:
        return RuleCourteous()

    def teaches(self, scenario_name: str) -> bool:
        """Whether the specialist teaches on this scenario (else the fallback does)."""
        return self.specialist.specialist_ships(scenario_name)

    def reset(self, env: Any) -> None:
        self.acting = self.specialist if self.teaches(env.scenario.name) else self.fallback
        self.acting.reset(env)

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        return self.acting.act(observations, infos)

    @property
    def priced(self) -> dict[str, dict[int, float]]:
        """The acting controller's candidates priced this step (a planner's), else none."""
        return getattr(self.acting, "priced", {})


class SpecialistWhereShipped(SpecialistOrRule):
    """A watching teacher for kickstarting (``teacher_coef``; ``teacher =
    "cvtsc_bench.baselines.cvtsc:SpecialistWhereShipped"``): it names the shipped
    specialist's choice on the scenarios where one ships (t3, tulla, the corridor) and no
    choice anywhere else (``labels`` is False there), so that PPO alone shapes the policy on
    generated and users' nets while the specialists pull it towards their skill where they
    exist. It cannot play an episode: cloning and DAgger refuse it (``kickstart_only``)."""

    name = "specialist-where-shipped"
    kickstart_only = True

    def __init__(self) -> None:
        super().__init__()
        self.labels = False
        """Whether this episode's choices are labels (a specialist ships for its scenario)."""

    def reset(self, env: Any) -> None:
        self.labels = self.teaches(env.scenario.name)
        if self.labels:
            self.acting = self.specialist
            self.acting.reset(env)

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        if not self.labels:
            return dict.fromkeys(observations, 0)
        return self.acting.act(observations, infos)


class SpecialistOrUniversal(SpecialistOrRule):
    """A teacher for refining the layout-free policy by DAgger (``teacher =
    "cvtsc_bench.baselines.cvtsc:SpecialistOrUniversal"``): the specialist ``cvtsc`` picks
    (nearest CAV rate) on the scenario families in :attr:`SPECIALIST_FAMILIES`, where the
    specialists beat the shipped ``cvtsc-universal`` on the board, and that universal policy
    everywhere else (generated nets, and the corridor, whose shipped agent it beats:
    ``python experiments/universal_targets.py board``). Starting from the universal policy,
    DAgger then pulls it towards the specialists where they are better and holds it to
    itself elsewhere. "Shipped" is whatever ships when the run starts: training/universal-s19
    and -s20 ran while s13's weights shipped (commit 7045b60 reproduces them), -s21 while
    s20's did (commit 86d10de)."""

    name = "specialist-or-universal"

    SPECIALIST_FAMILIES = ("t3", "tulla")
    """Scenario names (families: every version) taught by their specialists."""

    def make_fallback(self) -> Controller:
        return UniversalCvtsc()

    def teaches(self, scenario_name: str) -> bool:
        taught = scenario_name in self.SPECIALIST_FAMILIES
        if taught and not super().teaches(scenario_name):
            raise CvtscError(f"no specialist ships for {scenario_name}")
        return taught


class LearnedTrafficLights(CvtscAgent):
    """TL: a PPO policy choosing the green phase every second on the signalized variant
    (the paper's learned signal baseline, Yan et al. 2020); same reward and trainer."""

    name = "tl"
    controls = "signals"
    cav_blind = True  # lights apply to everyone; its observation has no CAV flag

    universal_name = "tl-universal"

    def __init__(self, variant: str | None = None) -> None:
        super().__init__(variant or "tl")
        self.named = variant is not None


class UniversalCvtsc(Controller):
    """cvtsc-universal: one layout-free PPO policy (token observation, attention over
    movements, a pointer over actions) for any junction and any CAV rate, zero-shot.
    ``agent_file=PATH`` loads another token agent, e.g. a training run's ``best.pt``;
    ``agent_file=A.pt+B.pt+...`` (an experiment) acts with their ensemble (the mean of
    their log-probabilities, ``EnsembleActor``).
    ``max_hold=S`` (an experiment; off by default): an action chosen for S s in a row is
    barred for ``HOLD_COOLDOWN`` s, so no halt lasts longer than S s at a stretch.
    ``serve_after=S`` (an experiment; off by default): a wait guard. Where the ``courteous``
    rule with threshold S serves a yielding movement (one of its vehicles stood near the
    line S s or more) and the policy's action does not halt every movement it yields to,
    the rule's action is taken instead, so no side-road vehicle starves behind the policy.
    ``switch_margin=M`` (an experiment; off by default): hysteresis. A deciding agent keeps
    its previous action while that is still allowed and the best action's logit beats it by
    less than M, so the policy stops flipping between near-equal halts;
    ``switch_margin_for=S`` (with it): only while the kept action has been chosen for less
    than S s in a row, so a young choice is protected from flicker and an old one is not.
    ``halt_margin=M`` (an experiment; off by default; courtesy only): road signs unless a
    halt's logit beats action 0's by at least M, so a halt the policy barely prefers is not
    taken.
    ``change_budget=C`` (lights only; ``tl-universal``'s default 10, 0 turns it off): a
    light earns one phase change per ``CHANGE_INTERVAL`` s from the episode's start and
    saves at most C; a change spends one, and without one the phase shown stays. So by any
    time t it has changed at most t / ``CHANGE_INTERVAL`` times, and after a calm spell it
    may change C times in a row. ``change_budget_start=S`` (with it; default 0): each light
    starts with S changes saved, and makes at most duration / ``CHANGE_INTERVAL`` in the
    whole episode, so the bound still holds on the episode's average (by time t: at most
    S + t / ``CHANGE_INTERVAL``)."""

    name = "cvtsc-universal"
    controls = "cav"
    observation = "tokens"
    train_hint = "--controller cvtsc-universal"

    HOLD_COOLDOWN = 10.0
    """s an action stays barred once it reached ``max_hold``."""
    CHANGE_INTERVAL = 20.0
    """s per phase change on average that ``change_budget`` allows (issue 15's flicker bound)."""
    DEFAULT_CHANGE_BUDGET = 0.0
    """Courtesy has no phases to change."""

    def __init__(
        self,
        agent_file: str | Path | None = None,
        max_hold: float = 0.0,
        serve_after: float = 0.0,
        switch_margin: float = 0.0,
        switch_margin_for: float = 0.0,
        halt_margin: float = 0.0,
        change_budget: float | None = None,
        change_budget_start: float = 0.0,
    ) -> None:
        self.agent_files = (
            [Path(f) for f in str(agent_file).split("+")] if agent_file is not None else []
        )
        self.switch_margin = float(switch_margin)
        if self.switch_margin < 0:
            raise CvtscError(f"switch_margin is a logit margin (0: off), got {switch_margin}")
        self.switch_margin_for = float(switch_margin_for)
        if self.switch_margin_for < 0:
            raise CvtscError(f"switch_margin_for is in s (0: always), got {switch_margin_for}")
        self.halt_margin = float(halt_margin)
        if self.halt_margin < 0:
            raise CvtscError(f"halt_margin is a logit margin (0: off), got {halt_margin}")
        if self.halt_margin and self.controls != "cav":
            raise CvtscError(f"{self.name} has no halt_margin: it keeps courtesy halts rare")
        if change_budget is None:
            change_budget = self.DEFAULT_CHANGE_BUDGET
        self.change_budget = float(change_budget)
        if self.change_budget < 0 or (0 < self.change_budget < 1):
            raise CvtscError(f"change_budget is at least 1 change (0: off), got {change_budget}")
        if self.change_budget and self.controls != "signals":
            raise CvtscError(f"{self.name} has no change_budget: it limits a light's changes")
        self.change_budget_start = float(change_budget_start)
        if not 0 <= self.change_budget_start <= self.change_budget:
            raise CvtscError(
                f"change_budget_start is the changes saved at the start, from 0 to "
                f"change_budget ({self.change_budget:g}), got {change_budget_start}"
            )
        self.max_hold = float(max_hold)
        self.serve_after = float(serve_after)
        if self.serve_after < 0:
            raise CvtscError(f"serve_after is a wait in s (0: off), got {serve_after}")
        if self.serve_after and self.controls != "cav":
            raise CvtscError(f"{self.name} has no serve_after: it is a courtesy guard")
        self.guard = RuleCourteous(threshold=self.serve_after) if self.serve_after else None
        self.actor: Any = None
        self._held: dict[str, tuple[int, float]] = {}
        """agent -> (its action, since when it has chosen it)"""
        self._barred: dict[str, tuple[int, float]] = {}
        """agent -> (an action it may not choose, until when)"""

    def weight_files(self) -> list[Path]:
        """Every agent file it acts with (several: an ensemble)."""
        if self.agent_files:
            from cvtsc_bench.learn.policy import resolve_agent_path

            return [resolve_agent_path(str(f)) for f in self.agent_files]
        path = universal_weights(self.name)
        if path is None:
            raise CvtscError(
                f"no trained {self.name} ships yet: train one with `cvtsc-bench train "
                f"{self.train_hint}`, then pass --controller-option agent_file=PATH"
            )
        return [path]

    def fingerprint_files(self, scenario_name: str) -> list[Path]:
        return self.weight_files()

    def declared_settings(self, scenario_name: str) -> dict[str, Any]:
        """Defaults that decide its behaviour beside its weights (part of its leaderboard
        hash): the change budget, where it has one."""
        if not self.change_budget:
            return {}
        settings = {"change_budget": self.change_budget}
        if self.change_budget_start:
            settings["change_budget_start"] = self.change_budget_start
        return settings

    def reset(self, env: Any) -> None:
        if self.actor is None:
            from cvtsc_bench.learn.token_policy import EnsembleActor

            actors = [self._load_actor(path) for path in self.weight_files()]
            self.actor = actors[0] if len(actors) == 1 else EnsembleActor(actors)
        self.env, self._held, self._barred, self._previous = env, {}, {}, {}
        self._chosen_since: dict[str, float] = {}
        """agent -> since when its previous action has been chosen without a break"""
        self._credit: dict[str, tuple[float, float]] = {}
        """agent -> (s of credit it has saved, the time it had that): a change costs
        ``CHANGE_INTERVAL`` s of credit"""
        self._changes: dict[str, int] = {}
        """agent -> the changes it has made this episode"""
        self._start = env.time
        self._most_changes = int(env.duration // self.CHANGE_INTERVAL + 1e-9)
        if self.guard is not None:
            self.guard.reset(env)
            self._halts = {a: env.intersection(a).actions for a in env.possible_agents}

    def _load_actor(self, path: Path) -> Any:
        """A token agent file's numpy actor, checked to be of this controller's kind."""
        from cvtsc_bench.learn.policy import AgentFile
        from cvtsc_bench.learn.token_policy import TokenActorCritic

        policy = AgentFile.load(path).policy
        if not isinstance(policy, TokenActorCritic):
            raise CvtscError(f"{path} is not a layout-free (token) agent")
        if policy.signals != (self.controls == "signals"):
            kind = "light (phase)" if self.controls == "signals" else "courtesy"
            raise CvtscError(f"{path} is not a layout-free {kind} agent")
        return policy.frozen()

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        from cvtsc_bench.learn.inference import is_allowed_logit, stack

        signals = self.controls == "signals"
        resting = {a: resting_action(obs, signals) for a, obs in observations.items()}
        actions = dict(resting)
        deciding = [a for a in observations if infos[a]["needs_action"]]
        if deciding:
            logits = self.actor.logits(stack([observations[a] for a in deciding]))
            if self.max_hold > 0:
                self._bar_long_holds(deciding, logits)
            for row, (agent, best) in enumerate(zip(deciding, logits.argmax(axis=1), strict=True)):
                if self.halt_margin > 0 and logits[row, best] - logits[row, 0] < self.halt_margin:
                    best = 0  # road signs: the halt does not lead by enough
                actions[agent] = int(best)
                previous = self._previous.get(agent)
                if self.switch_margin > 0 and previous is not None and self._young(agent):
                    kept = logits[row, previous]
                    if is_allowed_logit(kept) and logits[row, best] - kept < self.switch_margin:
                        actions[agent] = previous
        if self.switch_margin > 0 and self.switch_margin_for > 0:
            now = self.env.time
            self._chosen_since = {
                a: self._chosen_since.get(a, now) if actions[a] == self._previous.get(a) else now
                for a in deciding
            }
        if self.switch_margin > 0:
            self._previous = {a: actions[a] for a in deciding}
        if self.guard is not None:
            self._guard_waits(observations, infos, actions)
        if self.change_budget:
            self._spend_budget(resting, deciding, actions)
        if self.max_hold > 0:
            now = self.env.time
            for agent, action in actions.items():
                held = self._held.get(agent)
                if held is None or held[0] != action:
                    self._held[agent] = (action, now)
        return actions

    def _young(self, agent: str) -> bool:
        """Whether ``agent``'s previous action is young enough for the switch margin."""
        if self.switch_margin_for <= 0:
            return True
        return self.env.time - self._chosen_since.get(agent, self.env.time) < self.switch_margin_for

    def _spend_budget(
        self, shown_phases: dict[str, int], deciding: list[str], actions: dict[str, int]
    ) -> None:
        """Keep (in place) the phase shown where a light has not saved a whole change; the
        changes that go ahead spend one. Credit is kept in seconds, exact for whole-second
        times."""
        now, most = self.env.time, self.change_budget * self.CHANGE_INTERVAL
        first = (self.change_budget_start * self.CHANGE_INTERVAL, self._start)
        for agent in deciding:
            shown = shown_phases[agent]
            if actions[agent] == shown:
                continue
            saved, since = self._credit.get(agent, first)
            saved = min(most, saved + now - since)
            made = self._changes.get(agent, 0)
            if saved >= self.CHANGE_INTERVAL and made < self._most_changes:
                saved -= self.CHANGE_INTERVAL
                self._changes[agent] = made + 1
            else:
                actions[agent] = shown
            self._credit[agent] = (saved, now)

    def _guard_waits(
        self, observations: dict[str, Any], infos: dict[str, dict], actions: dict[str, int]
    ) -> None:
        """Replace (in place) the actions that leave a movement the rule serves unfreed.
        The rule sees every step, so its serving state is the rule's own."""
        assert self.guard is not None
        served = self.guard.act(observations, infos)
        for agent, rule_action in served.items():
            if rule_action and infos[agent]["needs_action"]:
                halts = self._halts[agent]
                if not halts[rule_action] <= halts[actions[agent]]:
                    actions[agent] = rule_action

    def _bar_long_holds(self, deciding: list[str], logits: Any) -> None:
        """Mask (in place) each deciding agent's action held ``max_hold`` s, and those still
        barred from an earlier hold."""
        now = self.env.time
        for row, agent in enumerate(deciding):
            held = self._held.get(agent)
            if held is not None and held[0] != 0 and now - held[1] >= self.max_hold:
                self._barred[agent] = (held[0], now + self.HOLD_COOLDOWN)
            barred = self._barred.get(agent)
            if barred is not None and now < barred[1]:
                logits[row, barred[0]] = -np.inf


class UniversalLights(UniversalCvtsc):
    """tl-universal: the layout-free light policy. Each green phase is an action token (the
    movements it gives green, protected or permissive; whether it is shown now and for how
    long), and a pointer lets the phases compete, keeping the current one included. Amber
    and all-red as the env has them. Runs on the signalized variant of any net."""

    name = "tl-universal"
    controls = "signals"
    cav_blind = True  # lights apply to everyone; its observation has no CAV flag
    train_hint = "--controller tl-universal"
    DEFAULT_CHANGE_BUDGET = 10.0
    """Tuned on training nets (``experiments/light_switch_margin.py``): the flicker bound by
    construction at 1.01x the time there (docs/tl-universal-runs.md)."""


UNIVERSAL_CLASSES: dict[str, type[UniversalCvtsc]] = {
    UniversalCvtsc.name: UniversalCvtsc, UniversalLights.name: UniversalLights,
}  # fmt: skip
UNIVERSAL_OF: dict[str, str] = {
    CvtscAgent.name: CvtscAgent.universal_name,
    LearnedTrafficLights.name: LearnedTrafficLights.universal_name,
    **{name: name for name in UNIVERSAL_CLASSES},
}
"""The layout-free agent each learned controller falls back on (a universal one: itself)."""
