"""One training configuration: every field documented, stored as TOML next to each agent.

The paper trained 343-2048-1024 MLPs with 32 actors; a 2-core machine cannot, so the
defaults below are tuned for this machine (smaller networks, larger learning rate and clip).
"""

from __future__ import annotations

import tomllib
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from cvtsc_bench.errors import CvtscError


@dataclass
class TrainConfig:
    """PPO settings of one agent (see the field docstrings; TOML keys are the field names)."""

    scenario: str = "t3"
    """Scenario id or name the agent is trained on; ``mixture``: each episode draws a
    generated junction (seeds 0-999) or, with ``shipped_share``, a shipped scenario."""
    shipped_share: float = 0.25
    """Mixtures only: share of the episodes played on the shipped scenarios (t3, tulla, the
    corridor); the rest on generated nets. 1: the shipped ones only."""
    shipped_weights: tuple[float, ...] = ()
    """Mixtures only: relative weights of t3, tulla and the corridor (in that order) among
    the shipped episodes, e.g. ``[2, 2, 1]``; empty: each as likely, and every episode's
    draw as before the field existed."""
    generated_seeds: tuple[int, ...] = ()
    """Mixtures only: (low, high), both included: the seeds the generated episodes draw
    their nets from, inside 0-999; empty: all of 0-999, every episode's draw as before."""
    generated_features: tuple[str, ...] = ()
    """Mixtures only: the generated episodes draw only nets that match one of these
    alternatives, each a feature of :data:`cvtsc_bench.generator.LAYOUT_FEATURES` or several
    joined by ``+`` (e.g. ``["single+four-ways-only", "two-side-lanes"]``), within
    ``generated_seeds``; empty: every net, each episode's draw as before the field existed."""
    generated_features_share: float = 1.0
    """Mixtures with ``generated_features`` only: share of the generated episodes drawn from
    the matching nets, on a random stream of its own; the others draw from every net of
    ``generated_seeds``. 1: all of them from the matching nets."""
    junction_version: int = 1
    """Mixtures only: the ``random-junction`` version whose nets the generated episodes play,
    pinned so that a run's episodes stay the same when the family gets a new version. 1: as
    from its release until the field existed (runs up to s13 played 0, the newest then);
    2: the nets whose turn pockets no longer make SUMO itself collide under road signs
    (:mod:`cvtsc_bench.generator`), what the shipped recipes train on; 3: v2's nets with
    the internal junctions placed for a wider vehicle."""
    grid_share: float = 0.0
    """Mixtures only: share of the generated episodes played on a generated grid
    (``random-grid``, seeds 0-999: roads that form loops) instead of a chain; 0 leaves every
    episode's net as before."""
    observation: str = "slots"
    """``slots`` (the paper's vector, an MLP per junction layout) or ``tokens`` (the
    layout-free observation and its attention policy: one network for every junction)."""
    cav_rate_range: tuple[float, ...] = ()
    """(low, high): each episode draws its CAV rate uniformly from it; empty: ``cav_rate``."""
    token_width: int = 64
    """Tokens only: width of the token embeddings and attention layers."""
    controller: str = "cvtsc"
    """``cvtsc`` (courteous stops for CAVs) or ``tl`` (traffic lights, signalized variant)."""
    cav_rate: float = 0.5
    """Share of CAVs in the training traffic."""
    demand: str = "train"
    """Training demand: the paper's generator over the whole flow range (Sec. IV-C)."""
    episode_duration: float = 1200.0
    """Seconds per training episode (paper: 1200)."""
    total_steps: int = 2_000_000
    """Simulated seconds to train for (all workers together)."""
    episodes_per_iteration: int = 8
    """Training episodes collected before each PPO update."""
    seed: int = 0
    """Seed of network initialisation and of the training episodes."""
    hidden: tuple[int, ...] = (256, 256)
    """Hidden layer sizes of both the policy and the value MLP (ReLU). Paper: (2048, 1024)."""
    learning_rate: float = 3e-4
    """Adam learning rate for both networks (paper: 5e-6 with far larger networks)."""
    policy_learning_rate: float = 0.0
    """Token policies only: the policy network's learning rate in PPO updates (the value's
    stays ``learning_rate``, as does the cloning's); 0: ``learning_rate``."""
    weight_decay: float = 1e-5
    """Adam weight decay (paper: 1e-3)."""
    gamma: float = 0.98
    """Discount per simulated second (paper: 0.98); a step of k seconds discounts by gamma^k."""
    gae_lambda: float = 0.95
    """GAE lambda per decision."""
    clip: float = 0.2
    """PPO clipping threshold (paper: 0.001 with 32 actors and a tiny learning rate)."""
    epochs: int = 4
    """Passes over each batch (paper: 8; 4 here, as every shipped agent)."""
    minibatch: int = 256
    """Transitions per minibatch (paper: 100; 256 here: a quarter of the update time, see
    ``benchmarks/train_overhead.py``)."""
    value_coef: float = 0.5
    """Weight of the value loss."""
    entropy_coef: float = 0.01
    """Weight of the entropy bonus."""
    target_kl: float = 0.0
    """Stop the policy's steps in an update once a minibatch's approximate KL from the policy
    that played the batch exceeds 1.5 x this (0: never); the value trains on. A policy cloned
    from a rule is peaked: unchecked, its first PPO updates moved it by a KL of 0.1-0.2 each."""
    max_grad_norm: float = 0.5
    """Gradient clipping (global norm) per network."""
    return_scaling: bool = True
    """Scale returns by rho(s) = (N_c / n) ** scaling_power (paper eq. 4); False: the ablation."""
    scaling_power: float = 0.2
    """Exponent of the return scaling (paper: 0.2)."""
    eta_a: float = 0.0027
    """Reward per released vehicle: eta_a * travel time + eta_b (paper: 0.0027)."""
    eta_b: float = 0.946
    """See eta_a (paper: 0.946)."""
    eval_every: int = 10
    """Evaluate every this many iterations at the five density levels."""
    eval_episodes: int = 2
    """Evaluation episodes per density level."""
    eval_duration: float = 1200.0
    """Seconds per evaluation episode."""
    workers: int = 2
    """Rollout worker processes (one SUMO each)."""
    overlap_update: bool = False
    """Play the next iteration's episodes while the update runs, with the policy from before
    the update (one iteration stale; PPO's clipped ratio treats it as the old policy); the
    same results for any number of workers. Pays where there are more cores than workers;
    on 2 cores with 2 workers it is slower (``benchmarks/train_overhead.py --overlap``)."""
    init_policy: str = ""
    """Agent file (.pt) whose policy starts this run: a warm start, e.g. another CAV rate's
    agent (``baselines/agents/t3/a5.pt``; resolved in the installed package too). Empty: random."""
    value_warmup: int = 0
    """First iterations that train only the value net, so a fresh critic cannot wreck a
    warm-started policy with its early, meaningless advantages."""
    teacher: str = ""
    """A controller (e.g. ``courteous``) that plays the first ``teacher_iterations`` iterations:
    the policy learns its choices (cross-entropy) and the value its returns, then PPO goes on
    from there (behaviour cloning as a warm start). Its episodes count towards
    ``total_steps``. Empty: none."""
    teacher_iterations: int = 0
    """Iterations the ``teacher`` plays before PPO takes over."""
    dagger_iterations: int = 0
    """Iterations after the ``teacher``'s in which the policy plays and the teacher names its
    choice at every decision the policy takes; the policy learns those choices, the value the
    returns (DAgger). A cloned policy meets states its teacher never led to (having halted
    where the teacher would not, it halts on), and cloning alone never shows it the teacher's
    way out of them. ``taught.pt`` is saved at their end."""
    teacher_coef: float = 0.0
    """Once PPO runs, the ``teacher`` keeps watching: it names its choice at each of the
    policy's own decisions, and a cross-entropy towards that choice with this weight joins
    the PPO loss (kickstarting), so the policy leaves the rule only where the advantages
    say so consistently. 0: the teacher stops at ``teacher_iterations``."""
    teacher_cost_temperature: float = 0.0
    """s. Where the ``teacher`` prices its candidates at a decision (``lookahead``'s choices:
    each candidate's estimated travel time in copies of the episode, its ``priced``),
    cloning and DAgger learn softmax(-(cost - cheapest) / this) over them instead of its one
    choice, so the policy learns what each alternative costs, not only which won
    (cost-sensitive imitation, as in AggreVaTe). 0: the choice alone."""
    rule_reference: str = ""
    """A controller evaluated once on the evaluation episodes beside road signs, the second
    line the curves are read against (``rule_eval.json``); empty: none."""
    program_phases: bool = False
    """Every episode's lights show the greens of netconvert's program as phases
    (``Scenario.light_phases = "program"``: opposing approaches together, permissive turns
    included), with the junction clearance on. False: each scenario's own."""
    min_green: float = 0.0
    """s every episode's env lights hold a green before it may change
    (``Scenario.min_green``); 0: each scenario's own."""
    published_share: float = 0.0
    """Share of episodes that ``program_phases`` and ``min_green`` leave alone: their
    scenario as it declares itself (derived phases; no minimum green on the shipped
    scenarios, the users' one on random-junction-v1, which runs as a user's net), drawn per
    episode on a random stream of its own, so a policy also meets the phases users' nets
    do not have. 0: every episode has the overrides."""

    @classmethod
    def from_toml(cls, path: str | Path, **overrides: Any) -> TrainConfig:
        try:
            data = tomllib.loads(Path(path).read_text())
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise CvtscError(f"cannot read training config {path}: {exc}") from None
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise CvtscError(f"unknown field(s) in {path}: {', '.join(unknown)}")
        data.update({k: v for k, v in overrides.items() if v is not None})
        if "hidden" in data:
            data["hidden"] = tuple(int(h) for h in data["hidden"])
        if "cav_rate_range" in data:
            data["cav_rate_range"] = tuple(float(r) for r in data["cav_rate_range"])
        if "generated_seeds" in data:
            data["generated_seeds"] = tuple(int(x) for x in data["generated_seeds"])
        if "generated_features" in data:
            data["generated_features"] = tuple(str(f) for f in data["generated_features"])
        if "shipped_weights" in data:
            data["shipped_weights"] = tuple(float(w) for w in data["shipped_weights"])
        return cls(**data)

    def to_toml(self) -> str:
        lines = ["# cvtsc-bench training configuration (fields: cvtsc_bench/learn/config.py)"]
        for key, value in asdict(self).items():
            lines.append(f"{key} = {_toml_value(value)}")
        return "\n".join(lines) + "\n"


def field_docs() -> dict[str, str]:
    """Each field's docstring (the string under it in :class:`TrainConfig`)."""
    import ast
    import inspect
    import itertools

    tree = ast.parse(inspect.getsource(TrainConfig))
    body = tree.body[0].body  # type: ignore[attr-defined]
    docs: dict[str, str] = {}
    for node, after in itertools.pairwise(body):
        documented = isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant)
        if documented and isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            docs[node.target.id] = " ".join(str(after.value.value).split())  # type: ignore[attr-defined]
    return docs


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, tuple | list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)
