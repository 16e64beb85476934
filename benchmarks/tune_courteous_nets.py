"""The courteous rule's threshold and longest hold on the training nets of the layout-free
courtesy policy (issue 14), never a test suite or a held-out net.

Six ``random-junction-v0`` nets of the seeds training draws from (1-6; the held-out ones
start at 1 000 000), with the courtesy clearance as users' nets run, one-hour episodes at
1000-2000 v/h, and t3 at 1000-2000 and 2000-3000 v/h (1200 s); 50 % CAVs; training-time
evaluation seeds (900000+). Prints mean travel time per net and the mean, then road signs.
Measured 2026-12-17 (2 episodes): (threshold, max_hold) = (30, 30), the rule's defaults,
120.1 s; (10, 30) 127.6 s; (10, 15) 138.6 s; (60, 30) 122.5 s; road signs 194.0 s. The best
of these per net would give 115.0 s: no setting of the rule is the better teacher that
gap-out was for the light policy.

    python benchmarks/tune_courteous_nets.py [--episodes 2] [--workers 2]
"""

from __future__ import annotations

from tuning import Setting, grid_main

from cvtsc_bench.scenario import get_scenario, with_overrides

NETS = tuple(f"random-junction-v0:{seed}" for seed in range(1, 7))
VALUES = [(30.0, 30.0), (10.0, 30.0), (10.0, 15.0), (60.0, 30.0)]


def settings() -> list[Setting]:
    """The training nets above (courtesy clearance on), then t3's two busiest levels."""
    nets: list[Setting] = [
        (with_overrides(get_scenario(name), courtesy_clearance=True), "1000-2000", 3600.0)
        for name in NETS
    ]
    return [*nets, ("t3", "1000-2000", 1200.0), ("t3", "2000-3000", 1200.0)]


if __name__ == "__main__":
    labels = [*(f"rj{n.split(':')[1]}" for n in NETS), "t3:1-2k", "t3:2-3k"]
    grid_main(__doc__, "courteous", ("threshold", "max_hold"), VALUES, settings(), labels,
              references=("rs",))  # fmt: skip
