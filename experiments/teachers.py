"""Teachers for refining the universal policy that rest on this folder's studies (so they
live here, not in the package): name one in a training config as
``teacher = "experiments/teachers.py:CLASS"`` and train from the repository's root.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from cvtsc_bench.baselines.courteous import RuleCourteous
from cvtsc_bench.baselines.cvtsc import SpecialistOrUniversal
from cvtsc_bench.controllers import Controller

HERE = Path(__file__).resolve().parent


def nets_where_the_rule_wins(surveys: tuple[Path, ...], margin: float) -> frozenset[str]:
    """Training nets (scenario ids) on which ``courteous`` beat the surveyed agent by more
    than ``margin`` (a ratio of mean travel times) in ``survey_training_nets.py``'s runs."""
    nets = set()
    for survey in surveys:
        for row in json.loads(survey.read_text())["results"]:
            ratio = row.get("vs_courteous")
            if ratio is not None and ratio > margin:
                nets.add(row["net"])
    return frozenset(nets)


class SpecialistRuleOrUniversal(SpecialistOrUniversal):
    """SpecialistOrUniversal (the specialists on t3 and Tullastraße, the shipped universal
    policy elsewhere), except on the surveyed training nets where the ``courteous`` rule
    beat that universal policy (``SURVEYS``, at 50 % CAVs and 1000-2000 v/h for an hour):
    there the rule teaches. The universal policy taught itself on every generated net
    before, so DAgger could not move it where it loses to the rule."""

    name = "specialist-rule-or-universal"

    SURVEYS = (HERE / "training-nets-survey-s20.json",
               HERE / "training-nets-survey-s20-100-299.json")  # fmt: skip
    """``survey_training_nets.py`` runs of s20 (the shipped policy when they ran)."""
    MARGIN = 1.02
    """The rule teaches where the agent's mean travel time was more than this times its."""

    def __init__(self) -> None:
        super().__init__()
        self.rule = RuleCourteous()
        self.rule_nets = nets_where_the_rule_wins(self.SURVEYS, self.MARGIN)

    def reset(self, env: Any) -> None:
        if env.scenario.id in self.rule_nets:
            self.acting: Controller = self.rule
            self.acting.reset(env)
        else:
            super().reset(env)


class SpecialistRuleOrUniversalAllNets(SpecialistRuleOrUniversal):
    """SpecialistRuleOrUniversal over the survey of every training net (0-999), so that
    a mixture need not narrow its generated episodes to the surveyed seeds."""

    name = "specialist-rule-or-universal-all-nets"

    SURVEYS = (
        *SpecialistRuleOrUniversal.SURVEYS,
        HERE / "training-nets-survey-s20-300-599.json",
        HERE / "training-nets-survey-s20-600-999.json",
    )
