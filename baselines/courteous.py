"""A rule-based courteous controller: the strong non-learned reference for CVTSC.

When a vehicle on a yielding movement has been in the zone longer than ``threshold`` seconds
and stands near the stop line, CAVs on the movements it must yield to are halted (the action
made for exactly that movement). The halt holds while vehicles of that movement are still
at the line or crossing, at most ``max_hold`` seconds, so a discharging side queue is not cut
off after every vehicle. Several waiting: the one that waited longest is served.

The threshold (30 s) was tuned with ``python benchmarks/tune_courteous.py`` on the training-time
evaluation episodes (seeds 900000+, never a test suite), 50 % CAVs, 2 x 1200 s per density:
mean travel time over the five levels 141.8 / 141.8 / 138.8 / 137.1 / 141.9 s for thresholds
5 / 10 / 20 / 30 / 45 s. The spread is within the noise of so few episodes: the rule is not
sensitive to it between 20 and 30 s.
"""

from __future__ import annotations

from typing import Any

from cvtsc_bench.controllers import Controller


class RuleCourteous(Controller):
    """Halt main-road CAVs for side-road vehicles that waited longer than ``threshold``."""

    name = "courteous"

    def __init__(
        self, threshold: float = 30.0, near_line: float = 10.0, max_hold: float = 30.0
    ) -> None:
        self.threshold = float(threshold)
        self.near_line = float(near_line)
        self.max_hold = float(max_hold)

    def reset(self, env: Any) -> None:
        self.env = env
        self.halt_for: dict[str, dict[int, int]] = {}
        self.serving: dict[str, tuple[int, float] | None] = {}
        for agent in env.possible_agents:
            inter = env.intersection(agent)
            by_set = {halted: k for k, halted in enumerate(inter.actions)}
            self.halt_for[agent] = {
                m.index: by_set[m.yields_to] for m in inter.movements if m.yields_to
            }
            self.serving[agent] = None

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        actions = {}
        now = self.env.time
        for agent in observations:
            if not infos[agent]["vehicles"]:  # an empty zone: nothing to serve
                self.serving[agent] = None
                actions[agent] = 0
                continue
            halt_for = self.halt_for[agent]
            near = [
                z
                for z in self.env.zone_vehicles(agent)
                if z.movement in halt_for and z.distance <= self.near_line
            ]
            serving = self.serving[agent]
            if serving is not None:
                movement, since = serving
                still = any(z.movement == movement for z in near)
                if not still or now - since > self.max_hold:
                    serving = None
            if serving is None:
                waiting = [
                    (now - z.entered, z.movement)
                    for z in near
                    if z.distance >= -1.0 and z.speed < 1.0 and now - z.entered >= self.threshold
                ]
                if waiting:
                    serving = (max(waiting)[1], now)
            self.serving[agent] = serving
            actions[agent] = halt_for[serving[0]] if serving is not None else 0
        return actions
