"""The leaderboard as a static HTML page with plots (paper Fig. 4, 6/8 and Tables II/IV)."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

from cvtsc_bench.metrics import GROUPS
from cvtsc_bench.suite import get_suite

GROUP_NAMES = {"main_hv": "main-road HV", "main_cav": "main-road CAV", "side": "side road"}


def _plots(rows: list[dict[str, Any]], suite_id: str, out: Path) -> list[tuple[str, str]]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    suite = get_suite(suite_id)
    images = []
    names = sorted({r["name"] for r in rows})
    for rate in suite.cav_rates:
        cell = [r for r in rows if abs(float(r["cav_rate"]) - rate) < 1e-9]
        if not cell:
            continue
        fig, ax = plt.subplots(figsize=(9, 3.6))
        width = 0.8 / max(len(names), 1)
        for k, name in enumerate(names):
            xs, means, stds = [], [], []
            for i, demand in enumerate(suite.demands):
                match = [r for r in cell if r["name"] == name and r["demand"] == demand]
                if match:
                    xs.append(i + (k - (len(names) - 1) / 2) * width)
                    means.append(float(match[0]["travel_time_mean"]))
                    stds.append(float(match[0]["travel_time_std"]))
            ax.bar(xs, means, width, yerr=[[0.0] * len(stds), stds], capsize=2, label=name)
        ax.set_xticks(range(len(suite.demands)), [f"{d} v/h" for d in suite.demands])
        ax.set_ylabel("travel time, mean ± std (s)")
        ax.set_title(f"{suite.id}, CAV rate {rate:.0%}: all vehicles")
        ax.legend(fontsize=7, ncol=4)
        ax.grid(axis="y", alpha=0.3)
        fig.tight_layout()
        name_png = f"{suite.id}-tt-cav{round(100 * rate):02d}.png"
        fig.savefig(out / name_png, dpi=80)
        plt.close(fig)
        images.append((name_png, f"Mean and std of travel time, CAV rate {rate:.0%}"))
        # per-group boxes (median, quartiles of released vehicles) at each demand
        fig, axes = plt.subplots(1, len(suite.demands), figsize=(3 * len(suite.demands), 3.4),
                                 squeeze=False)  # fmt: skip
        for ax, demand in zip(axes[0], suite.demands, strict=True):
            stats, labels = [], []
            for name in names:
                match = [r for r in cell if r["name"] == name and r["demand"] == demand]
                for g in GROUPS:
                    if match:
                        q1 = float(match[0][f"{g}_travel_time_q1"])
                        med = float(match[0][f"{g}_travel_time_median"])
                        q3 = float(match[0][f"{g}_travel_time_q3"])
                        if med == med:  # not NaN
                            stats.append({"med": med, "q1": q1, "q3": q3, "whislo": q1,
                                          "whishi": q3, "label": f"{name}\\n{g}"})  # fmt: skip
                            labels.append(g)
            if stats:
                ax.bxp(stats, showfliers=False)
                ax.tick_params(axis="x", labelrotation=90, labelsize=6)
            ax.set_title(f"{demand} v/h", fontsize=9)
        axes[0][0].set_ylabel("released travel time (s)")
        fig.suptitle(f"{suite.id}, CAV rate {rate:.0%}: groups (median, quartiles)", fontsize=9)
        fig.tight_layout()
        name_png = f"{suite.id}-groups-cav{round(100 * rate):02d}.png"
        fig.savefig(out / name_png, dpi=80)
        plt.close(fig)
        images.append((name_png, f"Vehicle groups, CAV rate {rate:.0%}"))
    return images


def _table(rows: list[dict[str, Any]], columns: list[tuple[str, str]]) -> str:
    head = "".join(f"<th>{html.escape(label)}</th>" for _, label in columns)
    body = []
    for r in rows:
        cells = []
        for key, _ in columns:
            value = r[key]
            if key in ("throughput",) or key.endswith("_throughput"):
                text = f"{100 * float(value):.1f}%"
            elif isinstance(value, float) or key in ("score", "travel_time_std"):
                text = f"{float(value):.1f}"
            else:
                text = str(value)
            cells.append(f"<td>{html.escape(text)}</td>")
        collided = int(r.get("collisions", 0)) > 0
        style = " class='collided' style='background:#fde2e2'" if collided else ""
        body.append(f"<tr{style}>" + "".join(cells) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def write_html(rows: list[dict[str, Any]], out: Path) -> Path:
    """Write ``index.html`` and its PNGs into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    columns = [
        ("rank", "rank"), ("name", "name"), ("demand", "demand (v/h)"),
        ("cav_rate", "CAV rate"), ("score", "score: mean TT all (s)"),
        ("throughput", "throughput"), ("travel_time_std", "TT std (s)"),
        ("side_travel_time_median", "side median (s)"), ("main_hv_throughput", "main HV thr."),
        ("collisions", "collisions"), ("emergency_brakes", "emergency brakes"),
        ("episodes", "episodes"), ("fingerprint", "fingerprint"),
    ]  # fmt: skip
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>cvtsc-bench leaderboard</title>",
        "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;"
        "font-size:13px}td,th{border:1px solid #ccc;padding:3px 6px;text-align:right}"
        "img{max-width:100%}</style></head><body>",
        "<h1>cvtsc-bench leaderboard</h1>",
        "<p>Score: mean travel time over all scheduled vehicles (s, lower is better); "
        "vehicles not released count until the episode ends. A row with a collision (shaded) "
        "ranks below every collision-free row of its setting. Generated from the committed "
        "evidence in <code>leaderboard/results/</code>.</p>",
    ]
    for suite_id in sorted({r["suite"] for r in rows}):
        suite_rows = [r for r in rows if r["suite"] == suite_id]
        parts.append(f"<h2>{html.escape(suite_id)}</h2>")
        parts.append(f"<p>{html.escape(get_suite(suite_id).description)}</p>")
        parts.append(_table(suite_rows, columns))
        for png, caption in _plots(suite_rows, suite_id, out):
            parts.append(f"<figure><img src='{png}' alt='{html.escape(caption)}'>"
                         f"<figcaption>{html.escape(caption)}</figcaption></figure>")  # fmt: skip
    parts.append(
        "<div id='status'></div><script>window.addEventListener('load',()=>{"
        "const imgs=[...document.images];document.getElementById('status').textContent="
        "'images loaded: '+imgs.filter(i=>i.complete&&i.naturalWidth>0).length+'/'+imgs.length;"
        "});</script></body></html>"
    )
    page = out / "index.html"
    page.write_text("\n".join(parts) + "\n")
    return page
