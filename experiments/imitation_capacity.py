"""Can the token policy copy the specialists at all? Its capacity, offline.

Cloning the shipped specialists (``distill-specialists.toml``, s10) ranked only 0.68-0.78 of
their choices first, and DAgger runs since agree with their teachers 0.73-0.91: too little
network, too little optimisation (each batch fits 4 epochs, then is dropped), or too little
in the tokens? This separates them off line: ``collect`` plays a config's teacher through the
trainer's own rollouts and keeps every batch (token observations and the teacher's choices);
``fit`` trains fresh token policies of a given width on all but the last batches for many
epochs and reports, per epoch, the share of the teacher's choices ranked first on the
training rows and on the held-out last batches (other episodes and seeds).

The runs in ``experiments/imitation-capacity/`` (``docs/cvtsc-universal-runs.md``): the
episodes of ``distill-specialists.toml`` (the shipped scenarios, CAV rates drawn from
[0.05, 0.95], the nearest-rate specialist teaching); 8 iterations are the first 8 of 32 (the
same seeds):

    python experiments/imitation_capacity.py collect --iterations 8 --data /tmp/cap8
    python experiments/imitation_capacity.py fit --data /tmp/cap8 --width 64 --epochs 30 \
        --out experiments/imitation-capacity/width-64-8-batches.json      # and --width 128
    python experiments/imitation_capacity.py collect --iterations 32 --data /tmp/cap32
    python experiments/imitation_capacity.py fit --data /tmp/cap32 --held-out 2 --first 7 \
        --epochs 30 --out experiments/imitation-capacity/width-64-first-7-of-32.json
        # and --pooling mean+lead+max (-lead-max.json); without --first, --epochs 10

Each fit ran with ``OMP_NUM_THREADS=1``. The batches are large (100-230 MB each) and are not
committed; the JSON of each fit is.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

DEFAULT_CONFIG = Path(__file__).parent / "configs" / "distill-specialists.toml"


def collect(config_file: Path, iterations: int, data: Path) -> None:
    """Play ``iterations`` teacher iterations of the config, saving each batch to ``data``."""
    from cvtsc_bench.learn.config import TrainConfig
    from cvtsc_bench.learn.trainer import Trainer

    cfg = TrainConfig.from_toml(config_file)
    steps = iterations * cfg.episodes_per_iteration * cfg.episode_duration
    cfg = replace(cfg, total_steps=int(steps), teacher_iterations=iterations,
                  dagger_iterations=0, eval_every=10**6, eval_episodes=1,
                  rule_reference="")  # fmt: skip
    data.mkdir(parents=True, exist_ok=True)
    saved = 0

    def keep(self: Trainer, policy: object, optimizer: object, batch: dict) -> dict:
        nonlocal saved
        arrays = {f"obs/{k}": v for k, v in batch["obs"].items()}
        np.savez(data / f"batch-{saved:02d}.npz", actions=batch["actions"], **arrays)
        saved += 1
        return {}

    Trainer._update = keep  # type: ignore[method-assign]  # the teacher's batches, no update
    with tempfile.TemporaryDirectory() as tmp:
        Trainer(cfg, Path(tmp)).train(progress=True)
    print(f"{saved} batches in {data}")


def _load(files: list[Path]) -> tuple[dict[str, np.ndarray], np.ndarray]:
    from cvtsc_bench.learn.inference import concatenate

    obs, actions = [], []
    for f in files:
        with np.load(f) as z:
            obs.append({k.removeprefix("obs/"): z[k] for k in z.files if k.startswith("obs/")})
            actions.append(z["actions"])
    return concatenate(obs), np.concatenate(actions)


def lead_pooling_policy(width: int) -> Any:
    """A token policy whose movement tokens also read their lead vehicle's embedding (the
    nearest to the stop line) and the largest of each vehicle feature's embedding, beside the
    mean the shipped encoder pools: a probe of what mean pooling hides (which vehicle is
    first, and whether it is a CAV). Torch only; not in the package."""
    import torch

    from cvtsc_bench.learn import token_policy as tp

    class LeadEncoder(tp.TokenEncoder):
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            n_movement = len(tp.MOVEMENT_DESCRIPTOR) + len(tp.MOVEMENT_STATE)
            self.movement = tp._mlp(n_movement + 3 * width + 1, width, width)

        def movement_inputs(self, obs: dict, movements: Any, embedded: Any, onto: Any,
                            counts: Any) -> list:  # fmt: skip
            slots = len(counts)
            first = torch.full((slots,), len(onto)).scatter_reduce(
                0, onto, torch.arange(len(onto)), "amin"
            )
            has = first < len(onto)
            lead = embedded.new_zeros(slots, width)
            lead[has] = embedded[first[has]]
            peak = embedded.new_full((slots, width), -1e9).scatter_reduce(
                0, onto.unsqueeze(-1).expand_as(embedded), embedded, "amax"
            )
            peak = torch.where(counts > 0, peak, torch.zeros_like(peak))
            features, mean, log_counts = super().movement_inputs(
                obs, movements, embedded, onto, counts
            )
            own = movements.flat
            return [features, mean, lead[own], peak[own], log_counts]

    policy = tp.TokenActorCritic(width=width)
    policy.actor = LeadEncoder(width, policy.layers, policy.heads)
    return policy


def fit(
    data: Path,
    width: int,
    epochs: int,
    held_out: int,
    lr: float,
    seed: int,
    first: int | None,
    pooling: str = "mean",
) -> dict:
    """Train a fresh actor of ``width`` on the batches but the last ``held_out`` (or on the
    ``first`` of them alone)."""
    import torch

    from cvtsc_bench.learn.adam import FusedAdam
    from cvtsc_bench.learn.token_policy import TokenActorCritic, trim

    files = sorted(data.glob("batch-*.npz"))
    if len(files) <= held_out:
        raise SystemExit(f"{data} has {len(files)} batches; need more than {held_out}")
    train_files = files[:-held_out][:first]
    train_obs, train_actions = _load(train_files)
    test_obs, test_actions = _load(files[-held_out:])
    torch.manual_seed(seed)
    policy = TokenActorCritic(width=width) if pooling == "mean" else lead_pooling_policy(width)
    actor = policy.parameter_groups()[0]
    optimizer = FusedAdam(actor, lr=lr, decoupled=True)
    rng = np.random.default_rng(seed)
    n = len(train_actions)

    def tensors(obs: dict, rows: np.ndarray) -> dict:
        return trim({k: torch.as_tensor(v[rows]) for k, v in obs.items()})

    def agreement(obs: dict, actions: np.ndarray) -> float:
        hits = 0
        with torch.no_grad():
            for start in range(0, len(actions), 2048):
                rows = np.arange(start, min(start + 2048, len(actions)))
                chosen = policy.logits(tensors(obs, rows)).argmax(-1).numpy()
                hits += int((chosen == actions[rows]).sum())
        return hits / len(actions)

    curve = []
    for epoch in range(1, epochs + 1):
        started, losses, hits = time.perf_counter(), [], 0
        order = rng.permutation(n)
        for start in range(0, n, 256):
            rows = order[start : start + 256]
            logits = policy.logits(tensors(train_obs, rows))
            labels = torch.as_tensor(train_actions[rows]).long()
            loss = torch.nn.functional.cross_entropy(logits, labels)
            optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(actor, 0.5)
            optimizer.step()
            losses.append(loss.item())
            hits += int((logits.argmax(-1) == labels).sum())
        row = {"epoch": epoch, "loss": float(np.mean(losses)), "train_agreement": hits / n,
               "held_out_agreement": agreement(test_obs, test_actions),
               "seconds": time.perf_counter() - started}  # fmt: skip
        curve.append(row)
        print(json.dumps(row), flush=True)
    return {"width": width, "pooling": pooling, "epochs": epochs, "learning_rate": lr, "seed": seed,
            "training_rows": n, "held_out_rows": len(test_actions),
            "training_batches": [f.name for f in train_files],
            "held_out_batches": [f.name for f in files[-held_out:]],
            "curve": curve}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("collect", help="play the teacher, keep its batches")
    c.add_argument("--config", type=Path, default=DEFAULT_CONFIG)
    c.add_argument("--iterations", type=int, default=8)
    c.add_argument("--data", type=Path, required=True)
    f = sub.add_parser("fit", help="fit a fresh policy to the kept batches")
    f.add_argument("--data", type=Path, required=True)
    f.add_argument("--width", type=int, default=64)
    f.add_argument("--epochs", type=int, default=30)
    f.add_argument("--held-out", type=int, default=1, help="last batches kept for testing")
    f.add_argument("--lr", type=float, default=3e-4)
    f.add_argument("--seed", type=int, default=0)
    f.add_argument("--first", type=int, help="train on the first N batches alone")
    f.add_argument(
        "--pooling",
        choices=("mean", "mean+lead+max"),
        default="mean",
        help="how movement tokens read their vehicles (mean: the shipped encoder)",
    )
    f.add_argument("--out", type=Path)
    args = parser.parse_args()
    if args.command == "collect":
        collect(args.config, args.iterations, args.data)
        return
    result = fit(
        args.data,
        args.width,
        args.epochs,
        args.held_out,
        args.lr,
        args.seed,
        args.first,
        args.pooling,
    )
    if args.out:
        args.out.write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
