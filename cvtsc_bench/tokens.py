"""The layout-free observation (``observation="tokens"``): vehicles, movements, actions as tokens.

Nothing in it comes from names or ids; every descriptor is computed from the net's geometry
and right-of-way rules, so the same junction rotated, renamed, or mirrored (its traffic then
driving on the other side) gives the same tokens (``tests/test_tokens.py``), and one policy
can read any junction:

* a **movement token** per movement: its descriptor (turn class: far side, straight, near side
  or U-turn; main or side road, how far its
  approach bears from the priority road, lane counts, how many movements it yields to and how
  many yield to it) and the zone's state on it now (vehicles, CAVs, halted ones, the longest
  time in the zone, the nearest vehicle's distance, vehicles inside the junction) and how far
  a standing queue on its exit reaches back (``exit_queue``: 1 once the next junction's queue
  fills a lane of it, and freeing the movement may move nobody);
* a **vehicle token** per zone vehicle, nearest to the stop line first: distance, speed, time in
  zone, CAV flag, inside the junction or not, whether its movement is known, and its movement's
  descriptor; ``vehicle_movement`` points at its movement token;
* an **action token** per action of the env, in the env's action order (token k is action k):
  is it action 0 (road signs), how many movements it halts and frees, how many of those are on
  the main road, whether it is the action in force (chosen at the last decision) and for how
  long it has been (``current``, ``held_time``: the rule and the planners hold a halt for a
  while, which a policy cannot tell from the zone alone); ``halts`` and ``frees`` say which
  movement tokens, ``yields`` is the foe relation (row yields to column);
* on the signalized variant the actions are green phases, so each action token is a **phase
  token** (:data:`PHASE_FEATURES`): whether it is the green shown now and for how long (choosing
  it keeps it), and the shares of movements it gives green, protected (no green foe) and
  permissive; it frees its green movements and halts the rest.

``action_allowed`` marks the actions that may be chosen now (the policies mask the rest; it
lies within ``action_mask``): for courtesy, road signs and each halt that frees a movement
with a vehicle on its approach (a halt that frees nobody can only delay the CAVs it stops);
on the signalized variant every phase.

Arrays are padded to the env's :class:`TokenLimits` with masks, in a ``gymnasium.spaces.Dict``.
Movements come in an order decided by their descriptors; where those tie (a symmetric junction),
the order falls back to the approach's heading, so only the *set* of tokens is invariant there:
policies over these tokens pool over sets.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from cvtsc_bench.errors import CvtscError
from cvtsc_bench.network import Intersection, Movement
from cvtsc_bench.observation import REFERENCE_SPEED, TIME_SCALE
from cvtsc_bench.records import ZoneRow

TURN_CLASSES = ("far", "straight", "near", "uturn")
"""Turns as the traffic side sees them: ``far`` crosses the oncoming lanes (left where traffic
keeps right, right where it keeps left), ``near`` does not."""
MOVEMENT_DESCRIPTOR = (
    *(f"turn_{t}" for t in TURN_CLASSES), "main_road", "bearing_from_priority_road",
    "turn_angle", "from_lanes", "to_lanes", "yields_to_share", "yielded_by_share",
)  # fmt: skip
"""What a movement is, from the net: part of its token and of each of its vehicles' tokens."""
MOVEMENT_STATE = (
    "vehicles", "cavs", "halted", "longest_in_zone", "nearest_distance", "inside_junction",
    "exit_queue",
)  # fmt: skip
"""The zone's state on a movement now (counts in tens, times in 100 s, distance per zone) and
how much of its exit edge's fullest lane halted vehicles fill (``zones.ExitQueues``).
Features are only ever appended here: older agents load with a zero weight for each new one
(``token_policy.widen_movement_input``)."""
VEHICLE_FEATURES = (
    "distance", "speed", "time_in_zone", "is_cav", "inside_junction", "movement_known",
    *MOVEMENT_DESCRIPTOR,
)  # fmt: skip
ACTION_FEATURES = (
    "road_signs", "halted_share", "freed_share", "halted_main_share", "current", "held_time",
)  # fmt: skip
"""A courtesy action token's features. Features are only ever appended here: older agents load
with a zero weight for each new one (``token_policy.TokenEncoder``)."""
PHASE_FEATURES = (
    "current", "green_time", "green_share", "protected_share", "permissive_share",
    "green_main_share",
)  # fmt: skip
"""An action token's features on the signalized variant (phases as actions)."""


def action_features(signals: bool) -> tuple[str, ...]:
    """The features of an action token: phases on the signalized variant, else courtesy."""
    return PHASE_FEATURES if signals else ACTION_FEATURES


def resting_action(obs: dict[str, np.ndarray], signals: bool) -> int:
    """The action of an agent that takes no decision this step: road signs (0), or on the
    signalized variant the phase shown now (kept)."""
    return int(np.argmax(obs["actions"][:, 0])) if signals else 0


HALTED_SPEED = 0.5
"""m/s: below this a vehicle counts as halted."""
COUNT_SCALE = 10.0


@dataclass(frozen=True)
class TokenLimits:
    """Padding sizes: the most vehicles, movements and actions one observation holds."""

    vehicles: int = 48
    """Zone vehicles beyond these (the farthest from the stop line) are left out."""
    movements: int = 24
    actions: int = 24

    @classmethod
    def for_network(cls, intersections: tuple[Intersection, ...]) -> TokenLimits:
        """An env's own maxima: room for its largest junction (a training run that mixes
        nets passes one fixed size instead, so that batches stack)."""
        return cls(
            movements=max((len(i.movements) for i in intersections), default=1),
            actions=max((max(len(i.actions), len(i.signal_phases)) for i in intersections),
                        default=1),
        )  # fmt: skip


def _angle(a: float, b: float) -> float:
    """Unsigned difference of two headings, degrees in [0, 180]."""
    d = abs(a - b) % 360.0
    return 360.0 - d if d > 180.0 else d


def _turn_class(turn: str, lefthand: bool) -> str:
    far, near = ("right", "left") if lefthand else ("left", "right")
    return {far: "far", near: "near"}.get(turn, turn)


def movement_descriptors(inter: Intersection) -> np.ndarray:
    """One row of :data:`MOVEMENT_DESCRIPTOR` per movement, in the net's movement order.
    Angles are whole degrees: a rotated net's shapes differ in the last digits."""
    movements = inter.movements
    n = len(movements)
    priority_headings = [m.heading for m in movements if m.main_road] or [0.0]
    yielded_by = [sum(m.index in other.yields_to for other in movements) for m in movements]
    rows = np.zeros((n, len(MOVEMENT_DESCRIPTOR)), np.float32)
    for m in movements:
        row = rows[m.index]
        row[TURN_CLASSES.index(_turn_class(m.turn, inter.lefthand))] = 1.0
        row[4] = float(m.main_road)
        row[5] = round(min(_angle(m.heading, h) for h in priority_headings)) / 180.0
        row[6] = round(_angle(m.heading, m.exit_heading)) / 180.0
        row[7] = m.from_lanes / 2.0
        row[8] = m.to_lanes / 2.0
        row[9] = len(m.yields_to) / n
        row[10] = yielded_by[m.index] / n
    return rows


def canonical_order(inter: Intersection, descriptors: np.ndarray) -> list[int]:
    """Movement indices in token order: by descriptor, then by approach heading."""

    def key(m: Movement) -> tuple:
        return (*(-float(v) for v in descriptors[m.index]), m.heading)

    return [m.index for m in sorted(inter.movements, key=key)]


class TokenObservation:
    """The layout-free observation of one intersection (see the module docstring)."""

    size = 0
    """It takes no room in the env's block of flat observations."""

    def __init__(
        self,
        inter: Intersection,
        zone_range: float,
        duration: float,
        cav_flag: bool,
        n_actions: int,
        limits: TokenLimits | None = None,
        phases: tuple[frozenset[int], ...] | None = None,
        phase_clock: Callable[[], tuple[int, float]] | None = None,
        exit_queue: Callable[[str], float] | None = None,
        action_clock: Callable[[], tuple[int, float]] | None = None,
    ) -> None:
        """``phases``: the actions are these green phases (the signalized variant): a phase
        token halts the movements it gives red and frees those it gives green;
        ``phase_clock`` tells the phase shown (or being changed to) and its green seconds;
        ``action_clock`` (courtesy) the action in force and since when (s of the episode);
        ``exit_queue(edge)`` how far a standing queue on an exit edge reaches (0 without it)."""
        self.limits = limits or TokenLimits()
        n_mov = len(inter.movements)
        if n_mov > self.limits.movements or n_actions > self.limits.actions:
            raise CvtscError(
                f"junction {inter.id} has {n_mov} movements and {n_actions} actions; the token "
                f"observation holds {self.limits.movements} and {self.limits.actions} "
                "(raise TokenLimits)"
            )
        self.inter = inter
        self.phases, self.phase_clock = phases, phase_clock
        self.action_clock = action_clock
        self.exit_queue = exit_queue
        self.inv_range = 1.0 / zone_range
        self.cav_flag = cav_flag
        self.internal = [seg.kind == "internal" for seg in inter.segments]
        descriptors = movement_descriptors(inter)
        order = canonical_order(inter, descriptors)
        self.token_of = {movement: k for k, movement in enumerate(order)}
        self.exits = [(self.token_of[m.index], m.to_edge) for m in inter.movements]
        """(movement token, its exit edge)"""
        self.descriptor = descriptors  # by the net's movement index
        self.space = self._space(duration)
        self._empty = self._static(descriptors, order, n_actions, phases)

    def _space(self, duration: float) -> spaces.Dict:
        lim = self.limits
        n_desc = len(MOVEMENT_DESCRIPTOR)

        def box(*shape: int, high: float = 1.0, low: float = 0.0) -> spaces.Box:
            return spaces.Box(low, high, shape=shape, dtype=np.float32)

        return spaces.Dict(
            {
                "vehicles": box(
                    lim.vehicles,
                    len(VEHICLE_FEATURES),
                    low=-1.0,
                    high=max(COUNT_SCALE, duration / TIME_SCALE),
                ),
                "vehicle_mask": box(lim.vehicles),
                "vehicle_movement": spaces.Box(0, lim.movements - 1, (lim.vehicles,), np.int64),
                "movements": box(
                    lim.movements,
                    n_desc + len(MOVEMENT_STATE),
                    high=max(COUNT_SCALE, duration / TIME_SCALE),
                ),
                "movement_mask": box(lim.movements),
                "actions": box(
                    lim.actions,
                    len(action_features(self.phases is not None)),
                    high=max(1.0, duration / TIME_SCALE),
                ),
                "action_mask": box(lim.actions),
                "action_allowed": box(lim.actions),
                "halts": box(lim.actions, lim.movements),
                "frees": box(lim.actions, lim.movements),
                "yields": box(lim.movements, lim.movements),
            }
        )

    def _static(
        self,
        descriptors: np.ndarray,
        order: list[int],
        n_actions: int,
        phases: tuple[frozenset[int], ...] | None,
    ) -> dict:
        inter = self.inter
        n_mov, n_desc = len(order), len(MOVEMENT_DESCRIPTOR)
        obs: dict[str, np.ndarray] = {
            key: np.zeros(space.shape, space.dtype) for key, space in self.space.spaces.items()
        }
        obs["movements"][:n_mov, :n_desc] = descriptors[order]
        obs["movements"][:n_mov, n_desc + MOVEMENT_STATE.index("nearest_distance")] = 1.0
        obs["movement_mask"][:n_mov] = 1.0
        for m in inter.movements:
            for other in m.yields_to:
                obs["yields"][self.token_of[m.index], self.token_of[other]] = 1.0
        everyone = frozenset(range(n_mov))
        for k in range(n_actions):
            if phases is not None:
                freed, halted = sorted(phases[k]), everyone - phases[k]
                protected = [i for i in freed if not inter.movements[i].yields_to & phases[k]]
                obs["actions"][k] = (
                    0.0, 0.0, len(freed) / n_mov, len(protected) / n_mov,
                    (len(freed) - len(protected)) / n_mov,
                    sum(inter.movements[i].main_road for i in freed) / n_mov,
                )  # fmt: skip
            else:
                halted = inter.actions[k] if n_actions == len(inter.actions) else frozenset()
                freed = [m.index for m in inter.movements
                         if halted and m.yields_to and m.yields_to <= halted]  # fmt: skip
                obs["actions"][k] = (
                    float(not halted), len(halted) / n_mov, len(freed) / n_mov,
                    sum(inter.movements[i].main_road for i in halted) / n_mov,
                    0.0, 0.0,  # current, held_time: set by encode
                )  # fmt: skip
            for i in halted:
                obs["halts"][k, self.token_of[i]] = 1.0
            for i in freed:
                obs["frees"][k, self.token_of[i]] = 1.0
        obs["action_mask"][:n_actions] = 1.0
        # courtesy: an empty zone has nobody to free (encode allows the halts that free someone)
        obs["action_allowed"][: n_actions if phases is not None else 1] = 1.0
        return obs

    def empty(self, block: np.ndarray, offset: int) -> dict[str, np.ndarray]:
        """The observation of an empty zone (``block``, ``offset``: unused here); on the
        signalized variant with the phase shown and its green time (a courtesy agent with an
        empty zone takes no decision, and its tokens show no action in force)."""
        obs = {key: value.copy() for key, value in self._empty.items()}
        if self.phase_clock is not None:
            shown, green = self.phase_clock()
            obs["actions"][shown, :2] = (1.0, green / TIME_SCALE)
        return obs

    def encode(self, zone: list[ZoneRow], now: float) -> dict[str, Any]:
        """Tokens from the zone snapshot."""
        obs = self.empty(np.empty(0), 0)
        vehicles, vmask, vmov = obs["vehicles"], obs["vehicle_mask"], obs["vehicle_movement"]
        movements = obs["movements"]
        n_desc = len(MOVEMENT_DESCRIPTOR)
        state = n_desc  # first column of the movement state
        inv_range, inv_speed, inv_time = self.inv_range, 1.0 / REFERENCE_SPEED, 1.0 / TIME_SCALE
        nearest = state + MOVEMENT_STATE.index("nearest_distance")
        rows = sorted(zone, key=lambda r: r.distance)
        for k, row in enumerate(rows):
            distance, speed, movement = row.distance, row.speed, row.movement
            inside = self.internal[row.segment]
            cav = bool(row.is_cav and self.cav_flag)
            in_zone = (now - row.entered) * inv_time
            if movement >= 0:
                token = self.token_of[movement]
                mrow = movements[token]
                mrow[state] += 1.0 / COUNT_SCALE
                mrow[state + 1] += cav / COUNT_SCALE
                mrow[state + 2] += (speed < HALTED_SPEED) / COUNT_SCALE
                mrow[state + 3] = max(mrow[state + 3], in_zone)
                if not inside:
                    mrow[nearest] = min(mrow[nearest], distance * inv_range)
                mrow[state + 5] += inside / COUNT_SCALE
            if k >= self.limits.vehicles:
                continue
            vrow = vehicles[k]
            vrow[0] = distance * inv_range
            vrow[1] = min(speed * inv_speed, 2.0)
            vrow[2] = in_zone
            vrow[3] = cav
            vrow[4] = inside
            if movement >= 0:
                vrow[5] = 1.0
                vrow[6:] = self.descriptor[movement]
                vmov[k] = self.token_of[movement]
            vmask[k] = 1.0
        if self.exit_queue is not None:
            column = state + MOVEMENT_STATE.index("exit_queue")
            for token, edge in self.exits:
                movements[token, column] = self.exit_queue(edge)
        if self.phases is None:
            if self.action_clock is not None and rows:  # an empty zone's shows none (empty)
                action, since = self.action_clock()
                obs["actions"][action, -2:] = (1.0, (now - since) * inv_time)
            vehicles_at = movements[:, state + MOVEMENT_STATE.index("vehicles")]
            inside_at = movements[:, state + MOVEMENT_STATE.index("inside_junction")]
            frees_someone = obs["frees"] @ (vehicles_at - inside_at) > 0.5 / COUNT_SCALE
            frees_someone[0] = True  # road signs
            obs["action_allowed"][:] = frees_someone * obs["action_mask"]
        return obs
