"""Tune max-pressure's minimum green (not on any test suite).

Grid over ``min_green`` on training-time evaluation episodes (seeds 900000+): t3's five
density levels (1200 s) and Tullastrasse's two count periods (first 3600 s), 50 % CAVs;
prints mean travel time per setting and the mean over them.

    python benchmarks/tune_max_pressure.py [--episodes 2] [--workers 2]
"""

from __future__ import annotations

from tuning import T3_LEVELS, grid_main

MIN_GREENS = (5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0)
SETTINGS = [*T3_LEVELS, ("tulla", "morning", 3600.0), ("tulla", "afternoon", 3600.0)]

if __name__ == "__main__":
    grid_main(__doc__, "max-pressure", "min_green", MIN_GREENS, SETTINGS,
              [f"{s}:{d}" for s, d, _ in SETTINGS])  # fmt: skip
