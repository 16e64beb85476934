"""RS: the road signs rule. Never halts anyone (action 0 at every intersection)."""

from __future__ import annotations

from typing import Any

from cvtsc_bench.controllers import Controller


class RoadSigns(Controller):
    """The unsignalized baseline: static priorities from the signs, no courtesy."""

    name = "rs"
    cav_blind = True

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        return {agent: 0 for agent in observations}
