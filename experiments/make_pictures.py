"""Render the README's pictures from real runs (rerun to regenerate them).

python experiments/make_pictures.py
"""

from __future__ import annotations

from pathlib import Path

from PIL import Image

from cvtsc_bench.env import CvtscParallelEnv

PICTURES = Path(__file__).resolve().parents[1] / "docs"


def snapshot(scenario: str, action: int, steps: int, out: str, seed: int = 3) -> None:
    env = CvtscParallelEnv(
        scenario, cav_rate=0.5, demand="2000-3000", duration=steps + 1, seed=seed,
        render_mode="rgb_array",
    )  # fmt: skip
    try:
        env.reset(seed=seed)
        for t in range(steps):
            env.step({a: action if (t // 20) % 2 else 0 for a in env.agents})
        Image.fromarray(env.render()).save(PICTURES / out)
    finally:
        env.close()


if __name__ == "__main__":
    snapshot("t3", action=3, steps=275, out="t3-zone.png", seed=5)
    snapshot("tulla", action=3, steps=275, out="tulla-zone.png")
