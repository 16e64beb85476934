"""Training curves (paper Fig. 3): evaluation throughput and travel time per density level
against simulated seconds, with road signs (dashed) and a rule (dotted, where asked for) on
the same episodes as references."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from cvtsc_bench.demand import DENSITY_LEVELS


def plot_curves(run: Path, out: Path, title: str = "") -> Path:
    """Write a PNG of a run's evaluations (``progress.csv``, ``reference_eval.json`` and,
    where the run has one, ``rule_eval.json``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(run / "progress.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r.get("eval/score")]
    reference_path = run / "reference_eval.json"
    reference = json.loads(reference_path.read_text()) if reference_path.exists() else {}
    rule_path = run / "rule_eval.json"
    rule = json.loads(rule_path.read_text()) if rule_path.exists() else {}
    levels = [f"{lo:g}-{hi:g}" for lo, hi in DENSITY_LEVELS]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    x = [float(r["sim_seconds"]) / 1e6 for r in rows]
    colors = plt.cm.viridis([i / (len(levels) - 1) for i in range(len(levels))])
    for metric, ax, label in (
        ("throughput", axes[0], "throughput"),
        ("travel_time_mean", axes[1], "mean travel time (s)"),
        ("travel_time_std", axes[2], "std travel time (s)"),
    ):
        for level, color in zip(levels, colors, strict=True):
            key = f"{level}/{metric}"
            ys = [float(r[f"eval/{key}"]) for r in rows if r.get(f"eval/{key}")]
            ax.plot(x[: len(ys)], ys, color=color, label=f"{level} v/h")
            if key in reference:
                ax.axhline(reference[key], color=color, linestyle="--", linewidth=0.8)
            if key in rule:
                ax.axhline(rule[key], color=color, linestyle=":", linewidth=0.8)
        ax.set_xlabel("simulated seconds (millions)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    lines = "dashed: road signs" + (f"; dotted: {rule['controller']}" if rule else "")
    fig.suptitle(f"{title}  ({lines} on the same episodes)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out
