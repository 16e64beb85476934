"""``render_mode="rgb_array"``: a top-down picture of every intersection's zone.

Lanes in grey, HVs blue, CAVs green, CAVs holding a courtesy stop red with a white ring.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from PIL import Image, ImageDraw

if TYPE_CHECKING:
    from cvtsc_bench.env import CvtscParallelEnv

SIZE = 480
BACKGROUND = (245, 245, 240)
ROAD = (150, 150, 150)
HV = (40, 90, 220)
CAV = (30, 170, 60)
HALTED = (220, 40, 40)


def render_zones(env: CvtscParallelEnv) -> np.ndarray:
    """An RGB ``(SIZE, SIZE * n_agents, 3)`` uint8 image, one panel per intersection."""
    panels = [_panel(env, agent) for agent in env.possible_agents]
    out = Image.new("RGB", (SIZE * len(panels), SIZE), BACKGROUND)
    for k, panel in enumerate(panels):
        out.paste(panel, (k * SIZE, 0))
    return np.asarray(out, dtype=np.uint8).copy()


def _panel(env: CvtscParallelEnv, agent: str) -> Image.Image:
    inter = env.intersection(agent)
    r = env.scenario.zone_range
    scale = SIZE / (2.0 * r)

    def to_px(x: float, y: float) -> tuple[float, float]:
        return ((x - inter.x + r) * scale, (inter.y + r - y) * scale)

    img = Image.new("RGB", (SIZE, SIZE), BACKGROUND)
    draw = ImageDraw.Draw(img)
    net = env.network
    for lane, shape in net.lane_shapes.items():
        if all(abs(x - inter.x) > r or abs(y - inter.y) > r for x, y in shape):
            continue
        width = max(1, round(net.lane_widths.get(lane, 3.2) * scale))
        draw.line([to_px(x, y) for x, y in shape], fill=ROAD, width=width)
    halted = set(env.halted_vehicles(agent)) if env.agents else set()
    radius = max(2.0, 2.5 * scale)
    for zv in env.zone_vehicles(agent):
        position = env.vehicle_position(zv.id)
        if position is None:
            continue
        px, py = to_px(*position)
        color = HALTED if zv.id in halted else (CAV if zv.is_cav else HV)
        box = (px - radius, py - radius, px + radius, py + radius)
        draw.ellipse(box, fill=color, outline=(255, 255, 255) if zv.id in halted else None)
    draw.text((6, 6), f"{agent}  t={env.time:.0f}s", fill=(0, 0, 0))
    for k, (label, color) in enumerate((("HV", HV), ("CAV", CAV), ("halted CAV", HALTED))):
        y = SIZE - 16 * (3 - k)
        draw.ellipse((6, y, 16, y + 10), fill=color)
        draw.text((22, y - 1), label, fill=(0, 0, 0))
    return img
