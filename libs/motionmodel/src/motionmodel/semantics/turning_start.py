"""A start-to-walk that turns toward a place behind as it starts: a step-turn, pivoting on the toe.

A person walking off to a place behind them does not turn on the spot first and then start:
they pivot on the standing foot as the other steps out, and that foot lands already turned
toward the place. Here the start is turned progressively (a smoothstep from nothing on its
standing first frame to ``angle`` where the stepping foot lands, then held) about the vertical
through the toe of the foot that stands while the other takes the first step, and its feet
are held where the unturned start plants them (``footplant.pinned_where_planted``).

Measured on the walk takes' start model (51 frames, the right foot lands at frame 31): turned
about the pelvis instead, the standing foot swivels about its heel (its toe slid 11 cm over a
120-degree turn; a normal-style Bandai turning walk's toe at most 1.9 cm); about the toe it
slides 1.1 cm (0.8-2.0 over 90-180 degrees) and the heel swings round it, as a pivot's does.
Turning on to the start's last frame instead of the landing, the stepping foot, down but not
yet held, was swept round with the body: under 3 cm above the floor it travelled 0.95-1.29 m
(the unturned start's 0.70); turned by the landing, 0.46-0.78 m. The pelvis then turns at most
168-293 degrees a second over 0.2 s for 90-180 degrees (the normal-style turning walks in
walk/bandai2_turns 95-161, the active style 238-264, and the one turn-around in those takes,
the end of walk-turn-right_normal_004, 145 degrees pivoting on the left foot in 0.6 s: 314),
and its pelvis p99 is 0.70-0.71x the start takes'.

``start_toward`` aims it: the turn that ends the start on the line to the place (its pivot
and its own drift move that end), and its ground drift scaled within
``two_steps.REACH_SCALE`` when the steps left after it could not walk the rest otherwise.
"""

from __future__ import annotations

import math

import numpy as np

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.feasibility import gait_range
from motionmodel.model.footplant import pinned_where_planted
from motionmodel.semantics.turn_in_place import ground_drift_scaled
from motionmodel.semantics.two_steps import REACH_SCALE

AIM_ROUNDS = 3
"""Times the turn is re-aimed from where the turned start ends (its pivot is the toe, not the
pelvis, so the end moves with the angle)."""

Point = tuple[float, float]


def standing_foot(motion: Motion) -> str:
    """The foot that stays planted longest from the first frame (the other steps first)."""
    contacts = detect_contacts(motion)
    lifts = {}
    for side, contact in contacts.items():
        off = np.flatnonzero(~contact.planted)
        lifts[side] = int(off[0]) if off.size else motion.n_frames
    return max(lifts, key=lambda s: lifts[s])


def turning_start(motion: Motion, model: DeformableModel, angle: float, reach: float = 1.0) -> Motion:
    """``motion`` (a start from standing, world frame) turned progressively by ``angle``
    radians (positive left), from its first frame to the stepping foot's landing, about the
    vertical through its standing foot's toe at the first frame, its feet held where ``motion``
    plants them; its pelvis's ground drift first scaled by ``reach``.

    Raises
    ------
    ModelError
        the model knows no feet (there is no toe to pivot on)
    """
    if angle == 0.0 and reach == 1.0:
        return motion
    if model.feet is None:
        raise ModelError(f"the {model.action} model knows no feet to pivot on")
    toe = model.feet.toes[standing_foot(motion)]
    if toe is None:
        raise ModelError(f"the {model.action} model's feet have no toe joints to pivot on")
    pivot = forward_kinematics(motion[:1])[0, toe].copy()
    pivot[1] = 0.0
    plants = foot_plants(detect_contacts(motion))
    landing = plants[0][0] if plants else motion.n_frames - 1
    t = np.clip(np.arange(motion.n_frames) / max(landing, 1), 0.0, 1.0)
    yaw = angle * t * t * (3.0 - 2.0 * t)
    scaled = ground_drift_scaled(motion, reach)
    return pinned_where_planted(ops.transform_motion(scaled, yaw, pivot, pivot), motion, model)


def _bearing(frm: np.ndarray, to: Point | np.ndarray) -> float:
    """Radians from ``frm`` (x, z) toward ``to``, 0 facing +Z and pi/2 facing +X."""
    return math.atan2(float(to[0] - frm[0]), float(to[1] - frm[1]))


def start_toward(
    motion: Motion, model: DeformableModel, heading: float, target: Point, rest_m: tuple[float, float]
) -> Motion:
    """The start ``motion`` (standing facing ``heading``, radians, world frame) turned by up
    to half a turn so it ends on the line from where it starts to ``target`` (x, z). Its drift
    is kept unless the steps after it would then walk less or more than ``rest_m`` (low, high)
    metres; then it is scaled toward that range, within ``REACH_SCALE``.

    (Aimed instead to face the place from where it ends, it did not settle for a near place:
    the nearer the place, the more a degree more moves that end across it.)
    """
    pelvis, _ = ops.pelvis_transforms(motion)
    at = pelvis[0, [0, 2]]
    travel = float(np.hypot(*(pelvis[-1, [0, 2]] - at)))
    distance = math.hypot(target[0] - at[0], target[1] - at[1])
    rest = min(rest_m[1], max(rest_m[0], distance - travel))
    reach = min(REACH_SCALE[1], max(REACH_SCALE[0], (distance - rest) / travel)) if travel > 0 else 1.0
    angle = math.remainder(_bearing(at, target) - heading, 2.0 * math.pi)
    turned = turning_start(motion, model, angle, reach)
    for _ in range(AIM_ROUNDS):
        end, _ = ops.pelvis_transforms(turned[turned.n_frames - 1 :])
        off = math.remainder(_bearing(at, target) - _bearing(at, end[0, [0, 2]]), 2.0 * math.pi)
        aimed = max(-math.pi, min(math.pi, angle + off))
        if abs(aimed - angle) < math.radians(0.5):
            break
        angle, turned = aimed, turning_start(motion, model, aimed, reach)
    return turned


WALKABLE_SHARE = (1.15, 0.85)
"""How far inside its reach (``feasibility.gait_range``, low and high ends) a gait after a
turning start is asked to walk. Asked for its mean stride's distance instead, 4 steps to 2 m
at 180 and -135 degrees were refused for the start -> walk join's pelvis jerk; moved only
toward this band, the start keeps its own drift where it can and both play."""


def steps_walkable(model: DeformableModel, steps: int) -> tuple[float, float]:
    """(low, high) metres ``steps`` steps of the gait ``model`` walk comfortably (any distance
    for a model without stride knobs)."""
    ranges = gait_range(model)
    if ranges is None:
        return 0.0, math.inf
    lo, hi = ranges.step_m
    return steps * lo * WALKABLE_SHARE[0], steps * hi * WALKABLE_SHARE[1]
