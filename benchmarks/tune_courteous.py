"""Tune the rule-based courteous controller's waiting threshold (not on any test suite).

Grid over ``threshold`` on the training-time evaluation episodes (seeds 900000+, 1200 s, the
five density levels, 50 % CAVs); prints mean travel time per level and the mean over levels.

    python benchmarks/tune_courteous.py [--episodes 2] [--workers 2]
"""

from __future__ import annotations

from tuning import T3_LEVELS, grid_main

THRESHOLDS = (5.0, 10.0, 20.0, 30.0, 45.0)

if __name__ == "__main__":
    grid_main(__doc__, "courteous", "threshold", THRESHOLDS, T3_LEVELS,
              [demand for _, demand, _ in T3_LEVELS])  # fmt: skip
