"""``render_mode="rgb_array"``: a top-down picture of every intersection's zone.

Lanes in grey, HVs blue, CAVs green, CAVs holding a courtesy stop red with a white ring.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from PIL import Image, ImageDraw

SIZE = 480
BACKGROUND = (245, 245, 240)
ROAD = (150, 150, 150)
HV = (40, 90, 220)
CAV = (30, 170, 60)
HALTED = (220, 40, 40)


@dataclass(frozen=True)
class PanelVehicle:
    x: float
    y: float
    is_cav: bool
    halted: bool


@dataclass(frozen=True)
class Panel:
    """One intersection's zone: its centre and the vehicles in it."""

    agent: str
    x: float
    y: float
    vehicles: tuple[PanelVehicle, ...]


@dataclass(frozen=True)
class Snapshot:
    """What a picture shows: the lanes, the zones and their vehicles, at one time."""

    time: float
    zone_range: float
    lane_shapes: dict[str, list[tuple[float, float]]]
    lane_widths: dict[str, float]
    panels: tuple[Panel, ...]

    @classmethod
    def of(cls, env: Any) -> Snapshot:
        """From an env's public API (zones, positions, halted CAVs) after a step."""
        panels = []
        for agent in env.possible_agents:
            inter = env.intersection(agent)
            halted = set(env.halted_vehicles(agent)) if env.agents else set()
            vehicles = []
            for zv in env.zone_vehicles(agent):
                position = env.vehicle_position(zv.id)
                if position is not None:
                    vehicles.append(PanelVehicle(*position, zv.is_cav, zv.id in halted))
            panels.append(Panel(agent, inter.x, inter.y, tuple(vehicles)))
        net = env.network
        return cls(env.time, env.scenario.zone_range, net.lane_shapes, net.lane_widths,
                   tuple(panels))  # fmt: skip


def render_zones(snapshot: Snapshot) -> np.ndarray:
    """An RGB ``(SIZE, SIZE * n_agents, 3)`` uint8 image, one panel per intersection."""
    panels = [_panel(snapshot, panel) for panel in snapshot.panels]
    out = Image.new("RGB", (SIZE * len(panels), SIZE), BACKGROUND)
    for k, panel in enumerate(panels):
        out.paste(panel, (k * SIZE, 0))
    return np.asarray(out, dtype=np.uint8).copy()


def _panel(snapshot: Snapshot, panel: Panel) -> Image.Image:
    r = snapshot.zone_range
    scale = SIZE / (2.0 * r)

    def to_px(x: float, y: float) -> tuple[float, float]:
        return ((x - panel.x + r) * scale, (panel.y + r - y) * scale)

    img = Image.new("RGB", (SIZE, SIZE), BACKGROUND)
    draw = ImageDraw.Draw(img)
    for lane, shape in snapshot.lane_shapes.items():
        if all(abs(x - panel.x) > r or abs(y - panel.y) > r for x, y in shape):
            continue
        width = max(1, round(snapshot.lane_widths.get(lane, 3.2) * scale))
        draw.line([to_px(x, y) for x, y in shape], fill=ROAD, width=width)
    radius = max(2.0, 2.5 * scale)
    for vehicle in panel.vehicles:
        px, py = to_px(vehicle.x, vehicle.y)
        color = HALTED if vehicle.halted else (CAV if vehicle.is_cav else HV)
        box = (px - radius, py - radius, px + radius, py + radius)
        draw.ellipse(box, fill=color, outline=(255, 255, 255) if vehicle.halted else None)
    draw.text((6, 6), f"{panel.agent}  t={snapshot.time:.0f}s", fill=(0, 0, 0))
    for k, (label, color) in enumerate((("HV", HV), ("CAV", CAV), ("halted CAV", HALTED))):
        y = SIZE - 16 * (3 - k)
        draw.ellipse((6, y, 16, y + 10), fill=color)
        draw.text((22, y - 1), label, fill=(0, 0, 0))
    return img
