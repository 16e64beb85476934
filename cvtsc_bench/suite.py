"""Evaluation suites: fixed, versioned sets of (CAV rate, demand) settings and seeds.

The seed of an episode depends on the suite, the demand and the episode index, never on the
CAV rate, so every CAV rate (and every controller) sees the same spawn times and routes
(paper Sec. IV-E).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from cvtsc_bench.versioning import pick

PAPER_RATES = (0.1, 0.3, 0.5, 0.7, 0.9)
PAPER_LEVELS = ("0-1000", "500-1500", "1000-2000", "1500-2500", "2000-3000")


@dataclass(frozen=True)
class Setting:
    """One cell of a suite: a CAV rate and a demand."""

    cav_rate: float
    demand: str

    @property
    def key(self) -> str:
        return f"cav{round(100 * self.cav_rate):02d}-{self.demand}"


@dataclass(frozen=True)
class Task:
    """One episode of a suite."""

    setting: Setting
    index: int
    seed: int


@dataclass(frozen=True)
class Suite:
    """A versioned evaluation suite."""

    name: str
    version: int
    scenario: str
    cav_rates: tuple[float, ...]
    demands: tuple[str, ...]
    episodes: int
    duration: float | None
    seed: int
    description: str

    @property
    def id(self) -> str:
        return f"{self.name}-v{self.version}"

    def settings(self) -> list[Setting]:
        return [Setting(r, d) for d in self.demands for r in self.cav_rates]

    def tasks(self) -> list[Task]:
        """Every episode, demand-major; seeds shared across CAV rates."""
        out = []
        for k, demand in enumerate(self.demands):
            for rate in self.cav_rates:
                for i in range(self.episodes):
                    out.append(Task(Setting(rate, demand), i, self.seed + 1000 * k + i))
        return out


_ALL = (
    Suite(
        name="paper-t3",
        version=0,
        scenario="t3-v0",
        cav_rates=PAPER_RATES,
        demands=PAPER_LEVELS,
        episodes=50,
        duration=3600.0,
        seed=100_000,
        description="the paper's test (Sec. IV-E): 5 densities x 50 one-hour episodes x 5 rates",
    ),
    Suite(
        name="tulla-real",
        version=0,
        scenario="tulla-v0",
        cav_rates=PAPER_RATES,
        demands=("morning", "afternoon"),
        episodes=10,
        duration=None,
        seed=200_000,
        description="real 15-min counts (Table III), both rush hours, 10 seeds, 5 CAV rates",
    ),
    CORRIDOR_V0 := Suite(
        name="corridor",
        version=0,
        scenario="corridor-v0",
        cav_rates=(0.3, 0.5, 0.7),
        demands=("500-1500", "1000-2000", "1500-2500"),
        episodes=10,
        duration=3600.0,
        seed=300_000,
        description="three junctions: 3 densities x 10 one-hour episodes x 3 CAV rates "
        "(superseded by corridor-v1: three of its baselines collide here)",
    ),
    replace(
        CORRIDOR_V0,
        version=1,
        scenario="corridor-v1",
        description="corridor-v0's settings and seeds on corridor-v1 (courtesy and junction "
        "clearance, no driver impatience): 3 densities x 10 one-hour episodes x 3 CAV rates",
    ),
    Suite(
        name="quick",
        version=0,
        scenario="t3-v0",
        cav_rates=(0.5,),
        demands=("1000-2000", "2000-3000"),
        episodes=2,
        duration=600.0,
        seed=400_000,
        description="a few short t3 episodes for CI and fast iteration",
    ),
)
SUITES: dict[str, Suite] = {s.id: s for s in _ALL}


def get_suite(name: str) -> Suite:
    """A suite by id (``paper-t3-v0``) or name (``paper-t3``: its newest version)."""
    return pick(name, SUITES, "suite")
