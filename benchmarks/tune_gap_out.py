"""Tune the gap-out rule's gap and maximum green (not on any test suite or held-out net).

Grid over (``gap``, ``max_green``) on training-time evaluation episodes (seeds 900000+):
four ``random-junction-v0`` nets and one ``random-grid-v0`` net of the seeds training draws
from (never the held-out ones, 1 000 000 and up), on the greens of netconvert's program with
a 5 s minimum green and the junction clearance, as users' nets run, one-hour episodes at
1000-2000 v/h, and t3's signalized variant at 1000-2000 and 2000-3000 v/h; 50 % CAVs (the
rule ignores them).
Prints mean travel time per net and the mean over them, then SUMO's ``actuated`` and
``max-pressure`` on the same episodes. Measured 2026-12-17 (2 episodes):
gap 5 s with maximum greens of 70, 90 and 120 s gave 86.0, 84.3 and 83.1 s; gap 3 s and 50 s
95.3 s, gap 2 s 168-174 s (every maximum); ``actuated`` 91.9 s, ``max-pressure`` 132.9 s.
That grid ran while standing vehicles on a green still extended it; since they no longer do,
only (5 s, 90 s) was rerun: 81.8 s.

    python benchmarks/tune_gap_out.py [--episodes 2] [--workers 2]
"""

from __future__ import annotations

import itertools

from tuning import Setting, grid_main

from cvtsc_bench.scenario import USERS_NET_MIN_GREEN, get_scenario, with_overrides

GAPS = (2.0, 3.0, 4.0, 5.0, 6.0)
MAX_GREENS = (30.0, 50.0, 70.0, 90.0, 120.0)
NETS = (*(f"random-junction-v0:{seed}" for seed in range(1, 5)), "random-grid:1")


def settings() -> list[Setting]:
    """The nets above on program greens, then t3's two busiest levels."""
    nets: list[Setting] = [
        (with_overrides(get_scenario(name), light_phases="program", light_clearance=True,
                        min_green=USERS_NET_MIN_GREEN), "1000-2000", 3600.0)
        for name in NETS
    ]  # fmt: skip
    return [*nets, ("t3", "1000-2000", 1200.0), ("t3", "2000-3000", 1200.0)]


if __name__ == "__main__":
    chosen = settings()
    labels = [*(n.split(":")[0][7] + n.split(":")[1] for n in NETS), "t3:1-2k", "t3:2-3k"]
    grid_main(__doc__, "gap-out", ("gap", "max_green"), list(itertools.product(GAPS, MAX_GREENS)),
              chosen, labels, references=("actuated", "max-pressure"))  # fmt: skip
