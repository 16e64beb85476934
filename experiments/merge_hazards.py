"""Merges that no internal junction watches (``cvtsc_bench.junction_model``), net by net.

Inside a junction netconvert splits a turning link at an internal junction (the point where
the turner waits for the traffic it yields to); the lane after that point is an internal
lane of its own, and the internal junction lists the lanes its vehicles must watch. Where two
such second parts end on the same lane and neither internal junction lists the other's
second part, two vehicles that have both passed their waiting points merge with nothing
between them but the car-following on the target lane, and SUMO can report them colliding
side by side. On SUMO's ``game/fkk_in`` Ingolstadt net (re-processed as users' nets are)
every collision of ``tl-universal`` without driver impatience is on ``:gneJ21_39_0``, one of
such a pair (``docs/tl-universal-runs.md``).

    python experiments/merge_hazards.py              # the package's nets, as users' nets run
    python experiments/merge_hazards.py --as-published
    python experiments/merge_hazards.py NET [NET ...] --list

Prints per net the number of such pairs (and with ``--list`` the pairs: the two second parts
and their target lane). It only reads the nets.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cvtsc_bench.junction_model import unwatched_merges


def package_nets(as_published: bool) -> list[tuple[str, Path]]:
    """The road nets inside the installed SUMO package, re-processed as users' nets run
    (``scenario.reprocessed_net``) unless ``as_published``."""
    from cvtsc_bench.scenario import reprocessed_net
    from cvtsc_bench.sumo_home import ensure_sumo_home

    home = Path(ensure_sumo_home() or "")
    nets = sorted((home / "tools").rglob("*.net.xml*"))
    named = [(str(p.relative_to(home / "tools")), p) for p in nets]
    return named if as_published else [(name, reprocessed_net(p)) for name, p in named]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("nets", nargs="*", type=Path, help="nets to read (default: the package's)")
    parser.add_argument("--as-published", action="store_true",
                        help="the package's nets as they ship, not re-processed")  # fmt: skip
    parser.add_argument("--list", action="store_true", help="print each pair")
    args = parser.parse_args()
    named = [(str(p), p) for p in args.nets] or package_nets(args.as_published)
    for name, path in named:
        pairs = unwatched_merges(path)
        print(f"{len(pairs):5d}  {name}")
        for merge in pairs if args.list else ():
            print(f"         {merge.first} + {merge.second} -> {merge.target}")


if __name__ == "__main__":
    main()
