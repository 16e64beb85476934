"""The README's side-by-side with the paper (Table II and IV, Fig. 4 and 6, the findings that
must hold), computed from the committed paper-t3-v0 leaderboard rows.

python experiments/paper_comparison.py                    # rewrite the README block
python experiments/paper_comparison.py --check            # exit 1 if the README block is stale
python experiments/paper_comparison.py --measure ablation # rerun a group -> paper-t3-extra.json

Our figures come from ``leaderboard/leaderboard.csv`` (itself a pure function of the evidence in
``leaderboard/results/``); the paper's are quoted from its tables and figure data. Leaderboard
names used: ``rs``, ``tl`` and ``cvtsc`` (at each CAV rate the shipped agent trained nearest it:
a1 at 10 %, ..., a9 at 90 %). Two groups of settings are measured outside the leaderboard on
the suite's own episodes (same seeds), and their pooled figures stored in
``experiments/paper-t3-extra.json``: ``ablation`` (a5 trained without return scaling, 50 % CAVs,
0-1000 v/h, all 50 episodes) and ``table4`` (every agent at every other CAV rate, the first
20 episodes of each setting: Table IV's off-diagonal cells). The return-scaling ablation over
several seeds comes from ``experiments/return_scaling_ablation.py`` (its own JSON file).
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import math
import statistics
import sys
from pathlib import Path

from cvtsc_bench.suite import PAPER_LEVELS, PAPER_RATES, get_suite

sys.path.insert(0, str(Path(__file__).resolve().parent))
import return_scaling_ablation as ablation  # the sibling script, for its table
from readme_block import update_block

ROOT = Path(__file__).resolve().parents[1]
CSV = ROOT / "leaderboard" / "leaderboard.csv"
EXTRA = ROOT / "experiments" / "paper-t3-extra.json"
BEGIN = "<!-- paper-comparison:begin (python experiments/paper_comparison.py) -->"
END = "<!-- paper-comparison:end -->"
SUITE = "paper-t3-v0"
LEVELS = PAPER_LEVELS
HEAVY = LEVELS[2:]
AGENTS = {f"a{round(10 * rate)}": rate for rate in PAPER_RATES}
"""The paper's agents by name: a1 was trained at 10 % CAVs, ..., a9 at 90 %."""
MEASURED = {  # group -> [(controller, CAV rate, demand, episodes)]
    "ablation": [("cvtsc-a5-nors", 0.5, "0-1000", 50)],
    "table4": [(f"cvtsc-{a}", rate, level, 20) for a, own in AGENTS.items()
               for rate in AGENTS.values() if rate != own for level in LEVELS[1:]],
}  # fmt: skip
"""Settings measured outside the leaderboard, on the first episodes of the suite's own."""
PAPER_TABLE4 = {  # Table IV, mean travel time (s) of a1 a3 a5 a7 a9, per (CAV rate, level)
    (0.1, "500-1500"): (25.8, 25.7, 25.8, 26.3, 27.5),
    (0.1, "1000-2000"): (63.2, 69.9, 80.8, 102.1, 131.4),
    (0.1, "1500-2500"): (287.8, 299.3, 339.0, 364.2, 432.3),
    (0.1, "2000-3000"): (471.0, 482.5, 517.8, 554.4, 610.1),
    (0.3, "500-1500"): (24.7, 24.3, 24.4, 24.9, 24.8),
    (0.3, "1000-2000"): (42.1, 40.0, 43.4, 49.4, 58.7),
    (0.3, "1500-2500"): (213.4, 190.0, 204.2, 237.9, 274.1),
    (0.3, "2000-3000"): (367.3, 334.2, 347.0, 411.7, 430.6),
    (0.5, "500-1500"): (24.1, 23.6, 23.6, 23.9, 23.9),
    (0.5, "1000-2000"): (36.0, 33.7, 33.5, 35.6, 38.9),
    (0.5, "1500-2500"): (191.0, 145.5, 138.8, 159.7, 174.7),
    (0.5, "2000-3000"): (346.9, 269.0, 267.0, 308.6, 313.4),
    (0.7, "500-1500"): (23.6, 23.2, 23.1, 23.4, 23.3),
    (0.7, "1000-2000"): (32.6, 29.8, 28.6, 29.9, 30.0),
    (0.7, "1500-2500"): (176.3, 120.7, 101.1, 111.2, 112.1),
    (0.7, "2000-3000"): (323.2, 234.2, 203.5, 219.0, 217.0),
    (0.9, "500-1500"): (23.1, 22.8, 22.6, 23.1, 22.9),
    (0.9, "1000-2000"): (30.3, 27.9, 26.7, 27.4, 27.3),
    (0.9, "1500-2500"): (164.8, 105.5, 77.0, 76.5, 77.9),
    (0.9, "2000-3000"): (311.5, 192.0, 161.6, 154.5, 157.8),
}

# The paper's numbers, per level (LEVELS order).
PAPER_THROUGHPUT = {  # Table II, %
    "RS": (99.4, 99.2, 91.1, 72.2, 59.8),
    "a1": (99.4, 99.3, 97.7, 85.3, 74.6),
    "a3": (99.4, 99.3, 98.6, 90.6, 82.1),
    "a5": (99.4, 99.4, 99.0, 93.5, 85.8),
    "a7": (99.4, 99.3, 99.1, 94.7, 88.5),
    "a9": (99.4, 99.4, 99.2, 96.8, 91.9),
    "TL": (99.4, 99.2, 98.5, 88.5, 77.9),
}
PAPER_TRAVEL = {  # Fig. 4: mean and std of travel time over all vehicles, s
    "RS": ((21.24, 29.96, 181.72, 507.09, 726.52), (4.02, 36.52, 381.99, 759.44, 901.04)),
    "a1": ((21.32, 25.76, 63.16, 287.76, 471.01), (3.99, 12.43, 82.38, 366.58, 501.44)),
    "a3": ((21.19, 24.26, 40.01, 189.96, 334.18), (3.70, 8.92, 36.1, 257.84, 384.46)),
    "a5": ((21.20, 23.60, 33.50, 138.83, 266.96), (3.58, 7.29, 26.88, 197.46, 321.35)),
    "a7": ((21.15, 23.44, 29.90, 111.15, 218.99), (3.55, 7.03, 16.19, 189.97, 297.81)),
    "a9": ((21.13, 22.90, 27.29, 77.88, 157.84), (3.27, 5.65, 11.57, 115.18, 216.89)),
    "TL": ((23.97, 29.10, 46.42, 228.02, 409.32), (6.54, 11.57, 32.99, 278.49, 390.97)),
}
PAPER_GROUPS = {  # Fig. 6 at 1000-2000 v/h: median released travel time (s), throughput (%)
    "main_hv": {"RS": (21.61, 98.87), "a1": (23.9, 98.65), "a3": (22.81, 99.15),
                "a5": (22.12, 99.24), "a7": (21.63, 99.35), "a9": (21.58, 99.13)},
    "main_cav": {"RS": (21.61, 98.87), "a1": (34.66, 98.27), "a3": (24.56, 99.01),
                 "a5": (23.27, 99.18), "a7": (22.32, 99.23), "a9": (22.26, 99.25)},
    "side": {"RS": (162.34, 74.27), "a1": (63.39, 95.61), "a3": (39.28, 97.64),
             "a5": (33.73, 98.34), "a7": (33.18, 98.66), "a9": (27.14, 99.08)},
}  # fmt: skip
GROUP_NAMES = {"main_hv": "main-road HV", "main_cav": "main-road CAV", "side": "side road"}
HV_MEDIAN_SLACK = 5.0
"""'Main-road HVs lose little': their median released travel time rises by at most this (s)."""

Rows = dict[tuple[str, float, str], dict[str, str]]


def load_rows(path: Path = CSV, extra: Path = EXTRA) -> Rows:
    """Leaderboard rows of the suite, plus the measured extras (named by their controller)."""
    with open(path) as fh:
        rows: Rows = {
            (r["name"], round(float(r["cav_rate"]), 2), r["demand"]): r
            for r in csv.DictReader(fh)
            if r["suite"] == SUITE
        }
    if extra.exists():
        for item in json.loads(extra.read_text()):
            rows[(item["controller"], item["cav_rate"], item["demand"])] = {
                "name": item["controller"],
                **{k: str(v) for k, v in item.items()},
            }
    return rows


def measure(groups: list[str], workers: int = 2) -> None:
    """Run MEASURED groups on the suite's own episodes and store their pooled figures
    (replacing those groups' earlier figures, keeping the others')."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    from tqdm import tqdm

    from cvtsc_bench.evaluate import EpisodeJob, run_job
    from cvtsc_bench.metrics import pool

    suite = get_suite(SUITE)
    out = json.loads(EXTRA.read_text()) if EXTRA.exists() else []
    out = [item for item in out if item.get("group") not in groups]
    settings = [(g, *m) for g in groups for m in MEASURED[g]]
    for group, controller, rate, demand, episodes in tqdm(settings, desc="measure"):
        jobs = [EpisodeJob(suite.id, suite.scenario, controller, rate, demand, suite.duration,
                           t.index, t.seed)
                for t in suite.tasks()
                if t.setting.cav_rate == rate and t.setting.demand == demand
                and t.index < episodes]  # fmt: skip
        with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as ex:
            evidence = [r["evidence"] for r in ex.map(run_job, jobs)]
        s = pool(evidence)
        item = {"group": group, "controller": controller, "cav_rate": rate, "demand": demand,
                "episodes": s["episodes"], "throughput": s["throughput"],
                "travel_time_mean": s["travel_time_mean"], "travel_time_std": s["travel_time_std"],
                "collisions": s["collisions"],
                "seeds": f"{jobs[0].seed}-{jobs[-1].seed}"}  # fmt: skip
        out.append(item)
        tmp = EXTRA.with_suffix(".json.part")  # after every setting: an interruption keeps them
        tmp.write_text(json.dumps(out, indent=1) + "\n")
        tmp.replace(EXTRA)


def _value(rows: Rows, name: str, rate: float, level: str, key: str) -> float:
    row = rows.get((name, rate, level))
    return float(row[key]) if row else math.nan


def _ours(rows: Rows, method: str, level: str, key: str) -> float:
    """A paper method's figure from our rows: aN is cvtsc at its own rate; RS/TL at 50 %."""
    if method in AGENTS:
        return _value(rows, "cvtsc", AGENTS[method], level, key)
    return _value(rows, method.lower(), 0.5, level, key)


def _cell(x: float, fmt: str) -> str:
    return "n/a" if math.isnan(x) else fmt.format(x)


def throughput_table(rows: Rows) -> list[str]:
    methods = list(PAPER_THROUGHPUT)
    out = ["**Throughput, % (Table II)** — ours / paper", "",
           "| v/h | " + " | ".join(methods) + " |", "|---" * (len(methods) + 1) + "|"]  # fmt: skip
    for i, level in enumerate(LEVELS):
        cells = [f"{_cell(100 * _ours(rows, m, level, 'throughput'), '{:.1f}')} / "
                 f"{PAPER_THROUGHPUT[m][i]:.1f}" for m in methods]  # fmt: skip
        out.append(f"| {level} | " + " | ".join(cells) + " |")
    return out


def travel_table(rows: Rows) -> list[str]:
    methods = list(PAPER_TRAVEL)
    out = ["**Mean ± std travel time over all vehicles, s (Fig. 4; the diagonal of Table IV)** — "
           "ours / paper", "",
           "| v/h | " + " | ".join(methods) + " |", "|---" * (len(methods) + 1) + "|"]  # fmt: skip
    for i, level in enumerate(LEVELS):
        cells = []
        for m in methods:
            mean = _ours(rows, m, level, "travel_time_mean")
            std = _ours(rows, m, level, "travel_time_std")
            pm, ps = PAPER_TRAVEL[m][0][i], PAPER_TRAVEL[m][1][i]
            ours = "n/a" if math.isnan(mean) else f"{mean:.1f} ± {std:.0f}"
            cells.append(f"{ours} / {pm:.1f} ± {ps:.0f}")
        out.append(f"| {level} | " + " | ".join(cells) + " |")
    return out


def groups_table(rows: Rows) -> list[str]:
    methods = ["RS", *AGENTS]
    out = ["**Vehicle groups at 1000-2000 v/h (Fig. 6)** — median released travel time, s / "
           "throughput, %; ours ‖ paper", "",
           "| group | " + " | ".join(methods) + " |",
           "|---" * (len(methods) + 1) + "|"]  # fmt: skip
    for group, label in GROUP_NAMES.items():
        cells = []
        for m in methods:
            median = _ours(rows, m, "1000-2000", f"{group}_travel_time_median")
            tp = 100 * _ours(rows, m, "1000-2000", f"{group}_throughput")
            pm, pt = PAPER_GROUPS[group][m]
            ours = "n/a" if math.isnan(median) else f"{median:.1f} / {tp:.1f}"
            cells.append(f"{ours} ‖ {pm:.1f} / {pt:.1f}")
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    return out


def table4(rows: Rows) -> list[str]:
    names = list(AGENTS)
    measured = sorted({r["episodes"] for r in rows.values() if r.get("group") == "table4"}) or ["?"]
    out = ["**Every agent at every CAV rate: mean travel time, s (Table IV)** — ours / paper; "
           "the diagonal (bold) is the leaderboard's 50 episodes, the rest the first "
           f"{'/'.join(measured)} of each setting", "",
           "| CAV rate | v/h | " + " | ".join(names) + " |",
           "|---" * (len(names) + 2) + "|"]  # fmt: skip
    for (rate, level), paper in PAPER_TABLE4.items():
        cells = []
        for name, p in zip(names, paper, strict=True):
            if AGENTS[name] == rate:
                ours = _cell(_value(rows, "cvtsc", rate, level, "travel_time_mean"), "{:.1f}")
                cells.append(f"**{ours}** / {p:.1f}")
            else:
                ours = _cell(_value(rows, f"cvtsc-{name}", rate, level, "travel_time_mean"),
                             "{:.1f}")  # fmt: skip
                cells.append(f"{ours} / {p:.1f}")
        out.append(f"| {rate:.0%} | {level} | " + " | ".join(cells) + " |")
    return out


def findings(rows: Rows) -> list[tuple[str, bool | None, str]]:
    """The paper's findings (issue 3 §4): (claim, holds? None = not computed yet, evidence)."""

    def tt(m: str, level: str) -> float:
        return _ours(rows, m, level, "travel_time_mean")

    def tp(m: str, level: str) -> float:
        return _ours(rows, m, level, "throughput")

    def verdict(pairs: list[tuple[float, float]]) -> bool | None:
        """All ``a < b``; None when a figure is missing."""
        if any(math.isnan(a) or math.isnan(b) for a, b in pairs):
            return None
        return all(a < b for a, b in pairs)

    out: list[tuple[str, bool | None, str]] = []
    pairs = [(tt(a, lv), tt("RS", lv)) for a in AGENTS for lv in HEAVY]
    pairs += [(-tp(a, lv), -tp("RS", lv)) for a in AGENTS for lv in HEAVY]
    worst = max((tt(a, lv) / tt("RS", lv) for a in AGENTS for lv in HEAVY), default=math.nan)
    out.append(
        (
            "every CVTSC agent beats RS in mean travel time and throughput from 1000-2000 v/h",
            verdict(pairs),
            f"largest travel-time ratio agent/RS {_cell(worst, '{:.2f}')}",
        )
    )
    a5, rs = tt("a5", "1000-2000"), tt("RS", "1000-2000")
    out.append(
        (
            "a5 at 1000-2000 v/h: mean travel time at most half of RS's (paper: 33.5 vs 181.7 s)",
            verdict([(a5, 0.5 * rs + 1e-9)]),
            f"{_cell(a5, '{:.1f}')} vs {_cell(rs, '{:.1f}')} s",
        )
    )
    names = list(AGENTS)
    pairs = [(tt(b, lv), tt(a, lv)) for lv in HEAVY for a, b in itertools.pairwise(names)]
    seq = " > ".join(_cell(tt(a, "1500-2500"), "{:.0f}") for a in names)
    out.append(
        (
            "performance improves with the CAV rate (a1 ... a9 at their own rates, from "
            "1000-2000 v/h)",
            verdict(pairs),
            f"mean travel time at 1500-2500: {seq} s",
        )
    )
    pairs = [(tt("TL", lv), tt("RS", lv)) for lv in HEAVY]
    out.append(
        (
            "TL beats RS from 1000-2000 v/h",
            verdict(pairs),
            " / ".join(
                f"{_cell(tt('TL', lv), '{:.0f}')} vs {_cell(tt('RS', lv), '{:.0f}')}"
                for lv in HEAVY
            )
            + " s",
        )
    )
    pairs = [(tt(a, lv), tt("TL", lv)) for a in ("a3", "a5", "a7", "a9") for lv in HEAVY[1:]]
    out.append(
        (
            "CVTSC at 30 % CAVs or more beats TL from 1500-2500 v/h",
            verdict(pairs),
            f"a3 {_cell(tt('a3', '1500-2500'), '{:.0f}')} vs TL "
            f"{_cell(tt('TL', '1500-2500'), '{:.0f}')} s at 1500-2500",
        )
    )
    nors = _value(rows, "cvtsc-a5-nors", 0.5, "0-1000", "travel_time_mean")
    out.append(
        (
            "a5 without return scaling is worse than a5 at 0-1000 v/h (shipped a5-nors and a5, "
            "one seed each)",
            verdict([(tt("a5", "0-1000"), nors)]),
            f"{_cell(nors, '{:.1f}')} vs {_cell(tt('a5', '0-1000'), '{:.1f}')} s",
        )
    )
    runs = ablation.load()
    on, off = (ablation.by_seed(runs, arm, "0-1000") for arm in ("on", "off"))
    seeded = (
        None if not (on and off) else statistics.fmean(off.values()) > statistics.fmean(on.values())
    )
    out.append(
        (
            f"the same, {len(off)}/{len(on)} seeds per arm at an equal "
            f"{ablation.BUDGET / 1e6:g} M simulated s (`experiments/return_scaling_ablation.py`)",
            seeded,
            f"without {_seed_list(off)} vs with {_seed_list(on)} s (mean over seeds, then each)",
        )
    )
    rises = [
        _ours(rows, a, "1000-2000", "main_hv_travel_time_median")
        - _ours(rows, "RS", "1000-2000", "main_hv_travel_time_median")
        for a in AGENTS
    ]
    top = max(rises, default=math.nan)
    out.append(
        (
            f"the gain is shared: main-road HVs lose little (median rise <= "
            f"{HV_MEDIAN_SLACK:g} s at 1000-2000 v/h)",
            verdict([(top, HV_MEDIAN_SLACK + 1e-9)]),
            f"largest rise {_cell(top, '{:+.1f}')} s",
        )
    )
    ours = [r for r in rows.values() if r["name"] in ("rs", "tl", "cvtsc", "cvtsc-a5-nors")]
    collisions = sum(int(r["collisions"]) for r in ours)
    complete = all((n, r, lv) in rows for n in ("rs", "tl", "cvtsc")
                   for r in AGENTS.values() for lv in LEVELS)  # fmt: skip
    out.append(
        (
            "no collisions",
            (collisions == 0) if complete else None,
            f"{collisions} in {sum(int(r['episodes']) for r in ours)} episodes",
        )
    )
    return out


def _seed_list(values: dict[int, float]) -> str:
    """'28.1 (27.0 / 28.4 / 29.0)': the mean over seeds, then each seed's figure."""
    if not values:
        return "n/a"
    each = " / ".join(f"{values[k]:.1f}" for k in sorted(values))
    return f"{statistics.fmean(values.values()):.1f} ({each})"


def ablation_table() -> list[str]:
    runs = ablation.load()
    if not runs:
        return ["**Return scaling on and off, several seeds**: not measured yet "
                "(`python experiments/return_scaling_ablation.py`)."]  # fmt: skip
    seeds = ", ".join(map(str, sorted({r["seed"] for r in runs})))
    return [f"**Return scaling on and off, a5's config with seeds {seeds}, {ablation.BUDGET:,} "
            "simulated s each, best.pt as selected in training** — mean travel time over all "
            "vehicles, s, on paper-t3-v0's 50 episodes per level at 50 % CAVs", "",
            ablation.table(runs)]  # fmt: skip


def block(rows: Rows) -> str:
    mark = {True: "holds", False: "**does not hold**", None: "not computed yet"}
    lines = [BEGIN, "", *throughput_table(rows), "", *travel_table(rows), "",
             *groups_table(rows), "", *table4(rows), "", *ablation_table(), "",
             "**The paper's findings on our numbers**", "",
             "| finding | verdict | ours |", "|---|---|---|"]  # fmt: skip
    for claim, holds, evidence in findings(rows):
        lines.append(f"| {claim} | {mark[holds]} | {evidence} |")
    lines += ["", END]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="fail if the README is stale")
    parser.add_argument("--measure", nargs="+", choices=sorted(MEASURED), default=[],
                        help="rerun these groups of episodes first")  # fmt: skip
    args = parser.parse_args(argv)
    if args.measure:
        measure(args.measure)
    return update_block(BEGIN, END, block(load_rows()), args.check, "paper_comparison")


if __name__ == "__main__":
    sys.exit(main())
