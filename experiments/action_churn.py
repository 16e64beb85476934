"""How often a courtesy controller changes its mind: per decision (an agent with a CAV to
command), how often the action differs from that agent's previous one, and how often it halts.

Each change cancels some CAVs' stops and sets others, so a controller that flips between
halts stops and starts CAVs that a steadier one would leave alone. Training nets of
``random-junction-v1`` (seeds below 1 000 000), one episode each at the surveys' settings
(50 % CAVs, 1000-2000 v/h, seed 760000 + net):

    python experiments/action_churn.py --nets 9,21,23,29,30,2,5,6,7,11 \\
        --agent training/universal-s20/best.pt

``--leads`` prints, over all the nets, by how much the agent's new action's logit led the
previous one's where it changed while the previous was still allowed (the hysteresis that
``switch_margin`` tries, ``docs/cvtsc-universal-runs.md``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from survey_training_nets import EPISODE_SEED, FAMILY

from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.generator import HELD_OUT_SEEDS, JunctionLayout, draw_layout
from cvtsc_bench.learn.inference import is_allowed_logit, stack
from cvtsc_bench.runner import control_of, observation_of
from cvtsc_bench.scenario import get_scenario


def churn(
    net: int, controller: str, agent: Path | None, duration: float, leads: list[float] | None = None
) -> tuple[float, float]:
    """(action changes per 100 decisions, share of decisions that halt) on one episode; for
    the agent, ``leads`` gets each change's logit lead over the previous action (if given)."""
    options = {"agent_file": str(agent)} if controller == "cvtsc-universal" else {}
    acting = load_controller(controller, **options)
    scenario = get_scenario(f"{FAMILY}:{net}")
    seed = EPISODE_SEED + net
    env = CvtscParallelEnv(scenario, cav_rate=0.5, demand="1000-2000", duration=duration,
                           seed=seed, control=control_of(acting, scenario),
                           observation=observation_of(acting, scenario))  # fmt: skip
    last: dict[str, int] = {}
    decisions = changes = halts = 0
    try:
        observations, infos = env.reset(seed=seed)
        acting.reset(env)
        while env.agents:
            actions = acting.act(observations, infos)
            deciding = [a for a in actions if infos[a]["needs_action"]]
            if leads is not None and deciding and controller == "cvtsc-universal":
                logits = acting.actor.logits(stack([observations[a] for a in deciding]))
                for row, agent_id in enumerate(deciding):
                    before = last.get(agent_id, 0)
                    if actions[agent_id] != before and is_allowed_logit(logits[row, before]):
                        leads.append(float(logits[row, actions[agent_id]] - logits[row, before]))
            for agent_id in deciding:
                action = actions[agent_id]
                decisions += 1
                halts += action != 0
                changes += action != last.get(agent_id, 0)
                last[agent_id] = action
            observations, _, _, _, infos = env.step(actions)
    finally:
        env.close()
    return 100.0 * changes / max(decisions, 1), halts / max(decisions, 1)


def shape(layout: JunctionLayout) -> str:
    """``T``, ``four-way`` or ``mixed`` (junctions of both kinds), and the side roads' lanes."""
    legs = {len(side) for side in layout.side_legs}
    kind = "mixed" if len(legs) > 1 else "four-way" if legs == {2} else "T"
    return f"{kind}, {layout.junctions} junction(s), {layout.side_lanes}-lane side road"


def net_list(text: str) -> list[int]:
    try:
        nets = [int(n) for n in text.split(",") if n]
    except ValueError:
        raise argparse.ArgumentTypeError(f"nets are seeds like 9,21,23, got {text!r}") from None
    if not nets or any(not 0 <= n < HELD_OUT_SEEDS for n in nets):
        raise argparse.ArgumentTypeError(f"training nets lie in 0-{HELD_OUT_SEEDS - 1}")
    return nets


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nets", type=net_list, required=True, help="training seeds, e.g. 9,21")
    parser.add_argument("--agent", type=Path, required=True, help="a token agent file (.pt)")
    parser.add_argument("--duration", type=float, default=1800.0)
    parser.add_argument(
        "--leads",
        action="store_true",
        help="also the agent's logit leads where it changed its action",
    )
    args = parser.parse_args(argv)
    if not args.agent.is_file():
        parser.error(f"no such agent file: {args.agent}")
    print("| net | shape | controller | changes per 100 decisions | decisions that halt |")
    print("|---|---|---|---|---|")
    leads: list[float] | None = [] if args.leads else None
    try:
        for net in args.nets:
            for controller in ("courteous", "cvtsc-universal"):
                changes, halting = churn(net, controller, args.agent, args.duration, leads)
                print(f"| {net} | {shape(draw_layout(net))} | {controller} | {changes:.1f} | "
                      f"{100 * halting:.1f} % |", flush=True)  # fmt: skip
    except CvtscError as exc:
        print(f"action_churn: {exc}", file=sys.stderr)
        return 2
    if leads:
        q1, median, q3 = np.percentile(leads, [25, 50, 75])
        print(
            f"\nthe agent's {len(leads)} changes with the previous action allowed: the new "
            f"action led by {median:.2f} logits (median; quartiles {q1:.2f} and {q3:.2f})"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
