"""How a light controller uses its phases: phase changes and seconds of green per phase, per
junction, over one episode (a diagnostic for learned or rule-based signal controllers). For
the env's phases the phases are the controller's actions; for a program SUMO runs itself
(``actuated``) they are the program's phases that show green (its amber and all-red ones
left out).

python experiments/phase_usage.py --scenario corridor --controller tl --demand 500-1500 \
    --seed 300000
python experiments/phase_usage.py --scenario random-grid:1000002 --as-users-net \
    --controller actuated --demand 1000-2000 --seed 710000 --duration 3600
python experiments/phase_usage.py --scenario random-grid:1000002 --as-users-net \
    --controller tl-universal --controller-option switch_margin=1 --demand 1000-2000 \
    --seed 710000 --duration 3600

``--as-users-net`` runs the scenario's lights as the held-out light studies do
(``experiments/lights_zero_shot.py``): the greens of netconvert's program as the env's
phases, a 5 s minimum green and the junction clearance. ``--net FILE`` (or
``sumo:RELATIVE``, a net under the installed SUMO's folder) runs a user's net instead, as
``cvtsc-bench run --net`` does:

python experiments/phase_usage.py --net sumo:tools/game/grid6/grid6.net.xml \
    --controller actuated --demand 1000-2000 --seed 710000 --duration 3600
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from cvtsc_bench.cli import add_controller_options
from cvtsc_bench.controllers import load_controller
from cvtsc_bench.env import ALL_RED, AMBER, CvtscParallelEnv
from cvtsc_bench.errors import CvtscError
from cvtsc_bench.metrics import passage_rows, summarize, trip_rows
from cvtsc_bench.runner import control_of, observation_of
from cvtsc_bench.scenario import (
    USERS_NET_MIN_GREEN,
    Scenario,
    custom_scenario,
    get_scenario,
    with_overrides,
)
from cvtsc_bench.sumo_home import resolve_net_path

Usage = dict[str, tuple[int, dict[int, int]]]
"""Junction -> (phase changes, {phase: seconds of green})."""


def phase_usage(
    scenario: Scenario | str,
    controller: Any,
    demand: str,
    seed: int,
    duration: float,
    cav_rate: float = 0.5,
) -> tuple[Usage, dict[str, Any]]:
    """Junction -> (phase changes, {phase: seconds of green}), and the episode's summary
    (``metrics.summarize``: travel times, throughput, collisions). ``controller``: a name
    or a controller object (e.g. one loaded with options)."""
    ctrl = load_controller(controller) if isinstance(controller, str) else controller
    scenario = get_scenario(scenario) if isinstance(scenario, str) else scenario
    control = control_of(ctrl, scenario)
    if control == "cav":
        raise SystemExit(f"phase_usage: {ctrl.name} drives no lights")
    env = CvtscParallelEnv(scenario, cav_rate=cav_rate, demand=demand, seed=seed,
                           duration=duration, control=control,
                           observation=observation_of(ctrl, scenario))  # fmt: skip
    try:
        observations, infos = env.reset(seed=seed)
        ctrl.reset(env)
        changes = dict.fromkeys(env.agents, 0)
        green: dict[str, dict[int, int]] = {a: {} for a in env.agents}
        shown: dict[str, int] = {}
        """a program's last green phase, per agent"""
        while env.agents:
            actions = ctrl.act(observations, infos)
            for agent in env.agents:
                if control == "signals":  # the env's phases
                    state = env._agents[agent]
                    if state.amber_left == 0:
                        green[agent][state.phase] = green[agent].get(state.phase, 0) + 1
                        changes[agent] += int(actions[agent] != state.phase)
                    continue
                # SUMO runs the program (actuated): its phases with a green and no amber
                tls = env.intersection(agent).tls_id
                lights = env.sumo.trafficlight.getRedYellowGreenState(tls)
                if "y" in lights.lower() or not any(c in "Gg" for c in lights):
                    continue
                phase = env.sumo.trafficlight.getPhase(tls)
                green[agent][phase] = green[agent].get(phase, 0) + 1
                changes[agent] += int(shown.get(agent, phase) != phase)
                shown[agent] = phase
            observations, _, _, _, infos = env.step(actions)
        record = env.episode_record()
    finally:
        env.close()
    summary = summarize(passage_rows(record, 0), trip_rows(record, 0), [record.safety])
    return {a: (changes[a], dict(sorted(green[a].items()))) for a in changes}, summary


def as_users_net(scenario: Scenario) -> Scenario:
    """The scenario's lights as the held-out light studies run a user's net: the greens of
    netconvert's program as the env's phases, the junction clearance, a 5 s minimum green."""
    return with_overrides(
        scenario, light_phases="program", light_clearance=True, min_green=USERS_NET_MIN_GREEN
    )


def changes_per(usage: Usage, duration: float, window: float = 20.0) -> float:
    """Phase changes per ``window`` s and junction, over a :func:`phase_usage` episode."""
    return sum(changes for changes, _ in usage.values()) / (len(usage) * duration / window)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="corridor")
    parser.add_argument("--net", help="a user's net instead: a file, or sumo:RELATIVE")
    parser.add_argument("--controller", default="tl")
    parser.add_argument("--demand", default="500-1500")
    parser.add_argument("--seed", type=int, default=300_000)
    parser.add_argument("--duration", type=float, default=1200.0)
    parser.add_argument(
        "--as-users-net",
        action="store_true",
        help="program greens, 5 s minimum green, junction clearance",
    )
    add_controller_options(parser, "--controller-option", "an option of the controller")
    args = parser.parse_args(argv)
    try:
        if args.net is not None:
            scenario = custom_scenario(resolve_net_path(args.net))
        else:
            scenario = get_scenario(args.scenario)
        if args.as_users_net:
            scenario = as_users_net(scenario)
        controller = load_controller(args.controller, **dict(args.controller_option))
    except CvtscError as exc:
        print(f"phase_usage: {exc}", file=sys.stderr)
        return 2
    usage, _ = phase_usage(scenario, controller, args.demand, args.seed, args.duration)
    options = "".join(f" {k}={v}" for k, v in args.controller_option)
    print(
        f"{scenario.id} {args.controller}{options} {args.demand} seed {args.seed}, "
        f"{args.duration:g} s; each change costs {AMBER + ALL_RED} s of amber and all-red"
    )
    for agent, (changes, green) in usage.items():
        seconds = ", ".join(f"phase {p}: {s} s" for p, s in green.items())
        print(f"  {agent}: {changes} phase changes; green {seconds}")
    print(f"  {changes_per(usage, args.duration):.2f} changes per 20 s and junction")
    return 0


if __name__ == "__main__":
    sys.exit(main())
