"""A start-to-walk that turns toward a place behind as it starts: a step-turn, pivoting on the toe.

A person walking off to a place behind them does not turn on the spot first and then start:
they pivot on the standing foot as the other steps out, and that foot lands already turned
toward the place. Here the start is turned progressively, from nothing on its standing first
frame to ``angle`` where the stepping foot lands, then held, about the vertical through the toe
of the foot that stands while the other takes the first step, and its feet are held where the
unturned start plants them (``footplant.pinned_where_planted``).

The turn follows the pelvis's travel, not the clock (``_eased_share``): a body that turns while
it still stands is not standing. Measured on the walk takes' start model (51 frames at 30 fps,
the right foot lifts at frame 18 and lands at 31; its own fastest joint over the first 0.3 s
0.40 m/s, walk_normal_001's 0.40): turned with the clock (a smoothstep in time to the landing)
the fastest joint over the first 0.3 s was 0.56 / 0.80 m/s for a quarter turn right / left,
1.02 at 135 degrees left and 0.97 / 1.23 for half a turn right / left; following travel,
0.38 / 0.48 for the quarter turns (the grid's bound 0.48), 0.70 at 135 left, 0.78 / 1.04 for
the half turns, which follow travel less (``travel_weight``). The pelvis then turns at most
160 / 214 degrees a second over 0.2 s for the quarter turns (with the clock 128 / 168) and
233 / 288 for the half turns (248 / 293; the normal-style turning walks in walk/bandai2_turns
95-161, the active style 238-264, and the one turn-around in those takes, the end of
walk-turn-right_normal_004, 145 degrees pivoting on the left foot in 0.6 s: 314). Turned about
the pelvis instead of the toe, the standing foot swivels about its heel (its toe slid 11 cm over
a 120-degree turn; a normal-style Bandai turning walk's toe at most 1.9 cm). Turning on to the
start's last frame instead of the landing, the stepping foot, down but not yet held, was swept
round with the body.

Beyond a quarter turn, turned by the first landing alone, the turn is either restless at first or
too fast later. With ``split`` the share beyond a quarter turn (``second_share``: half at half a
turn) is made on the start's second step instead, about the landed foot's toe while the standing
foot swings (from its lift-off to the start's last frame, with the clock): the fastest joint
over the first 0.3 s is then 0.39 / 0.53 at 135 degrees right / left and 0.38 / 0.48 for half a
turn. The start then ends off the line to the place (the second pivot swings its end round), so
it is aimed to face the place from where it ends instead, and it walks less far toward it: 4
steps to (-0.6, -2.0) left the walk 1.67 m for its one step. The planner tries it first and the
turn by the first landing after it.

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
from motionmodel.core.rotations import heading_angles
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.feasibility import gait_range
from motionmodel.model.footplant import pinned_where_planted
from motionmodel.model.units import foot_events
from motionmodel.semantics.turn_in_place import ground_drift_scaled
from motionmodel.semantics.two_steps import REACH_SCALE

TRAVEL_WEIGHT_HALF_TURN = 0.3
"""``travel_weight`` at half a turn."""
"""The share of the turn made on the first step (the rest on the second)."""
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


def travel_weight(angle: float) -> float:
    """How much a turn of ``angle`` radians follows the pelvis's travel rather than time
    (``_eased_share``): all of it up to a quarter turn, falling to ``TRAVEL_WEIGHT_HALF_TURN``
    at half a turn. Turned wholly by the landing, a half turn held back until the pelvis moves
    turns too fast: following travel alone, 4 steps to (0, -1.5) jerked the start -> walk join
    1.63x its takes and 8 steps to (-0.6, -2.0) slid the feet on 2.3% of frame steps (the takes
    1.9%); at half that weight the 8 steps still slid; at 0.3 both play from the start."""
    beyond = min(1.0, max(0.0, (abs(angle) - math.pi / 2.0) / (math.pi / 2.0)))
    return 1.0 - beyond * (1.0 - TRAVEL_WEIGHT_HALF_TURN)


def _eased_share(motion: Motion, lo: int, hi: int, weight: float = 1.0) -> np.ndarray:
    """Per frame, the share of a step's turn done between frames ``lo`` and ``hi``: a smoothstep
    of the pelvis's ground travel over the step (none before ``lo``, all from ``hi``), so the
    body turns as it moves off, not while it still stands; with ``weight`` below 1 that share
    of travel mixed with the share of time."""
    pelvis, _ = ops.pelvis_transforms(motion)
    moved = np.r_[0.0, np.linalg.norm(np.diff(pelvis[:, [0, 2]], axis=0), axis=1)]
    travel = np.cumsum(moved) - np.cumsum(moved)[lo]
    u = np.clip(travel / max(float(travel[hi]), 1e-9), 0.0, 1.0)
    t = np.clip((np.arange(motion.n_frames) - lo) / max(hi - lo, 1), 0.0, 1.0)
    u = weight * u + (1.0 - weight) * t
    u[:lo], u[hi:] = 0.0, 1.0
    return u * u * (3.0 - 2.0 * u)


def _toe_on_ground(motion: Motion, toe: int, frame: int) -> np.ndarray:
    at = forward_kinematics(motion[frame : frame + 1])[0, toe].copy()
    at[1] = 0.0
    return at


def turning_start(
    motion: Motion, model: DeformableModel, angle: float, reach: float = 1.0, split: bool = False
) -> Motion:
    """``motion`` (a start from standing, world frame) turned progressively by ``angle``
    radians (positive left), from its first frame to the stepping foot's landing as the pelvis
    travels (``_eased_share``, ``travel_weight``), about the vertical through its standing
    foot's toe at the first frame, its feet held where ``motion`` plants them; its pelvis's
    ground drift first scaled by ``reach``. With ``split`` the ``second_share`` of it is made
    on the second step instead, about the first landed toe (the module docstring).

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
    plants = foot_plants(detect_contacts(motion))
    landing = plants[0][0] if plants else motion.n_frames - 1
    later = second_share(angle) if split else 0.0
    first = (1.0 - later) * angle
    yaw = first * _eased_share(motion, 0, landing, travel_weight(first))
    scaled = ground_drift_scaled(motion, reach)
    pivot = _toe_on_ground(scaled, toe, 0)
    turned = ops.transform_motion(scaled, yaw, pivot, pivot)
    stepping = "right" if standing_foot(motion) == "left" else "left"
    landed_toe = model.feet.toes[stepping]
    if later > 0.0 and landed_toe is not None:
        events = foot_events(detect_contacts(motion))
        last = motion.n_frames - 1
        lift = next((k.frame for k in events if k.label.endswith("_foot_off") and k.frame > landing), last)
        more = later * angle * _eased_share(motion, lift, last, 0.0)
        landed = _toe_on_ground(turned, landed_toe, landing)
        turned = ops.transform_motion(turned, more, landed, landed)
    return pinned_where_planted(turned, motion, model, pivot_on_toe=True)


SECOND_SHARE_HALF_TURN = 0.5
"""``second_share`` at half a turn."""


def second_share(angle: float) -> float:
    """The share of a turn of ``angle`` radians made on the start's second step, about the
    landed foot's toe: none up to a quarter turn, ``SECOND_SHARE_HALF_TURN`` at half a turn."""
    beyond = min(1.0, max(0.0, (abs(angle) - math.pi / 2.0) / (math.pi / 2.0)))
    return beyond * SECOND_SHARE_HALF_TURN


def _bearing(frm: np.ndarray | Point, to: Point | np.ndarray) -> float:
    """Radians from ``frm`` (x, z) toward ``to``, 0 facing +Z and pi/2 facing +X."""
    return math.atan2(float(to[0] - frm[0]), float(to[1] - frm[1]))


def start_toward(
    motion: Motion,
    model: DeformableModel,
    heading: float,
    target: Point,
    rest_m: tuple[float, float],
    split: bool = False,
) -> Motion:
    """The start ``motion`` (standing facing ``heading``, radians, world frame) turned by up
    to half a turn so it ends on the line from where it starts to ``target`` (x, z), or with
    ``split`` (``turning_start``) facing ``target`` from where it ends. Its drift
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
    turned = turning_start(motion, model, angle, reach, split)
    forward = model.layout.characters[0].forward_axis
    for _ in range(AIM_ROUNDS):
        end, quat = ops.pelvis_transforms(turned[turned.n_frames - 1 :])
        if split and second_share(angle) > 0.0:
            # Turning on its second step about the other toe, the start ends off the line:
            # aim it to face the place from where it ends.
            facing = float(heading_angles(quat, forward)[0])
            off = math.remainder(_bearing(end[0, [0, 2]], target) - facing, 2.0 * math.pi)
        else:
            off = math.remainder(_bearing(at, target) - _bearing(at, end[0, [0, 2]]), 2.0 * math.pi)
        aimed = max(-math.pi, min(math.pi, angle + off))
        if abs(aimed - angle) < math.radians(0.5):
            break
        angle, turned = aimed, turning_start(motion, model, aimed, reach, split)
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


def first_step_turned(
    step: Motion, model: DeformableModel, target: Point, steps: int, carried: float = 0.0
) -> Motion:
    """``step`` (the start's first step and stance, ``two_steps.first_step``, placed standing in
    the world) as a step-turn ending with the pelvis on ``target`` (x, z): turned about the
    standing toe (``turning_start``) by the angle, and its drift scaled by the factor, that put
    its last pelvis position there. For a place off to the side or behind, where the straight
    step's turn through its swing about the pelvis (``two_steps.first_step_to``) would snap.
    ``steps`` names the walk in the refusal, and ``carried`` (metres) is how much further toward
    the place the pelvis goes after ``step`` (a close onto the idle), added to the distances it
    states.

    Raises
    ------
    ModelError
        the scale falls outside ``REACH_SCALE`` (the message gives the distances toward
        ``target`` the step reaches)
    """
    if model.feet is None or (toe := model.feet.toes[standing_foot(step)]) is None:
        raise ModelError(f"the {model.action} model's feet have no toe joints to pivot on")
    pivot = _toe_on_ground(step, toe, 0)[[0, 2]]
    pelvis, _ = ops.pelvis_transforms(step)
    a, d = pelvis[0, [0, 2]] - pivot, pelvis[-1, [0, 2]] - pelvis[0, [0, 2]]
    # |a + s d| = |target - pivot|: the scaled end as far from the pivot as the place is.
    r = float(np.hypot(*(np.asarray(target) - pivot)))
    scale = _root(float(a @ d), float(d @ d), float(a @ a) - r * r)
    if not REACH_SCALE[0] <= scale <= REACH_SCALE[1]:
        # The same on the line toward the place: ends rho from the start, |a + rho u| = |a + s d|.
        away = np.asarray(target) - pelvis[0, [0, 2]]
        u = away / max(float(np.hypot(*away)), 1e-9)
        ends = [a + k * d for k in REACH_SCALE]
        lo, hi = (carried + _root(float(a @ u), 1.0, float(a @ a) - float(e @ e)) for e in ends)
        reach = "1 step reaches" if steps == 1 else f"{steps} steps reach"
        raise ModelError(
            f"{reach} {lo:.2f}-{hi:.2f} m toward this place from where the character stands, stepping "
            f"round on the standing foot (this place is {carried + float(np.hypot(*away)):.2f} m away)"
        )
    angle = math.remainder(_bearing(pivot, target) - _bearing(pivot, pivot + a + scale * d), 2.0 * math.pi)
    return turning_start(step, model, angle, scale)


def _root(b: float, a: float, c: float) -> float:
    """The larger root of ``a x^2 + 2 b x + c`` (inf where there is none)."""
    disc = b * b - a * c
    return (-b + math.sqrt(disc)) / a if disc >= 0.0 and a > 0.0 else math.inf
