"""Training any action of the command vocabulary: cyclic gaits as cycles, the rest as whole units.

Gaits (walk, run, dash, walking backwards, sidesteps, turning walks) are cut into cycles at
left foot landings (``training.select_gait_units``). Gestures become one unit per take,
standing pose to standing pose (``action_units``), standing idle is the takes' standing-still
spans, starting to walk is a take's opening from its standing pose to its first left
landing, stopping ("walk_stop") a take's last left landing to standing at rest
(``stop_units``), and turning on the spot ("turn_left", "turn_right") is every standing pivot of the
takes and of their mirror images (``turn_units``). A non-cyclic action with fewer than
``training.MIN_UNITS`` takes still gets a model: its PCA has no or one geometry direction,
and a uniform-tempo timing direction (``training.with_tempo``) lets it play its take faster
or slower; the model's info says how few takes it has (``few_takes``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.analysis.semantic_keyframes import body_tracks, standing_pose
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.action_units import UNIT_START, action_units, reference_takes, standing_units
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.stop_units import STOP_SUFFIX, stop_units
from motionmodel.model.training import MIN_UNITS, Progress, check_clips, train_model, train_units
from motionmodel.model.turn_units import turn_units, unit_sources
from motionmodel.model.units import CYCLE_START, GAIT_ACTIONS, MotionUnit, foot_events

STAND = "stand"
TURN = "turn"
START_SUFFIX = "_start"
TEMPO_SD = 0.15
"""Prior sd of the uniform tempo of a model of few takes, in log rate (about 16%: a gesture
played that much faster or slower than its take is still one a person makes)."""
SIDES = ("right", "left", "both")
SPELLINGS = {"pickup": "pick_up"}
"""Other names an action is trained under (``train_action("pickup", ...)`` is "pick_up")."""


def model_name(action: str, side: str | None = None) -> str:
    """The name a model of ``action`` done with ``side`` is kept under ("wave_right")."""
    return f"{action}_{side}" if side else action


def split_name(name: str) -> tuple[str, str | None]:
    """("wave", "right") from "wave_right"; (name, None) for a name without a side. Other
    spellings of an action (``SPELLINGS``: "pickup_left") give its vocabulary name."""
    for side in SIDES:
        if name.endswith(f"_{side}") and len(name) > len(side) + 1:
            base = name[: -len(side) - 1]
            return SPELLINGS.get(base, base), side
    return SPELLINGS.get(name, name), None


def start_units(clips: Sequence[Motion], gait: str) -> list[MotionUnit]:
    """Each take that opens standing still, from its stillest standing frame before the first
    foot lifts to the first left landing after it (where a ``gait`` cycle begins). Of the
    Bandai walks and runs here only walk/bandai2 ``walk_normal_001`` does."""
    out = []
    for m in clips:
        tracks = body_tracks(m)
        events = foot_events(detect_contacts(m))
        offs = [k.frame for k in events if k.label.endswith("_foot_off")]
        if not offs or not standing_pose(tracks)[: offs[0]].any():
            continue
        pose = standing_pose(tracks)[: offs[0]]
        frames = [f for f in range(offs[0]) if pose[f]]
        start = min(frames, key=lambda f: tracks.max_speed[f])
        if tracks.max_speed[start] >= tracks.thresholds.still_speed:
            continue  # double support in mid-walk has the standing pose too, not its stillness
        landings = [k for k in events if k.label == CYCLE_START and k.frame > offs[0]]
        if not landings:
            continue
        end = landings[0].frame
        inner = [Keyframe(k.frame - start, k.label) for k in events if start < k.frame < end]
        keys = (Keyframe(0, UNIT_START), *inner, Keyframe(end - start, CYCLE_START))
        out.append(MotionUnit((m[start : end + 1],), keys, gait + START_SUFFIX, m.name, start))
    return out


def train_action(
    clips: Sequence[Motion],
    name: str,
    *,
    variance: float = 0.95,
    progress: Progress | None = None,
) -> DeformableModel:
    """A model of the action ``name`` (a gait, "stand", "walk_start", "walk_stop", or a gesture with an
    optional side: "wave_right", "bow") from its takes.

    An action is named as the vocabulary does or by another spelling (``SPELLINGS``): a
    "pickup" model is kept as "pick_up". A pick-up's unit opens standing, reaches the grasp
    (its hand lowest) and closes standing; a take that repeats it without standing between
    gives one unit (``repeated_units``). The iClone take scoops with its right hand; a
    left-hand model learns from its mirror image on the same skeleton
    (``core.mirror_same_skeleton``: ``ops.mirror`` alone reflects the skeleton too, which keeps
    a rest pose only when its bones' axes are symmetric in the world, and Bandai's are not).

    Raises
    ------
    ModelError
        no take shows the action, or the takes differ in skeleton or frame rate
    """
    check_clips(clips)
    if name in GAIT_ACTIONS:
        return train_model(clips, action=name, variance=variance, progress=progress)
    action, side = split_name(name)
    name = model_name(action, side)
    if name == STAND:
        units = standing_units(clips)
        if not units:
            raise ModelError(f"none of the {len(clips)} takes stands still for a second or more")
    elif action == TURN and side in ("left", "right"):
        units = turn_units(clips, side)
        if not units:
            raise ModelError(
                f"none of the {len(clips)} takes (or their mirror images) turns {side} on the spot"
            )
    elif name.endswith(START_SUFFIX) and name[: -len(START_SUFFIX)] in GAIT_ACTIONS:
        units = start_units(clips, name[: -len(START_SUFFIX)])
        if not units:
            raise ModelError(f"none of the {len(clips)} takes starts from standing ({name} needs one)")
    elif name.endswith(STOP_SUFFIX) and name[: -len(STOP_SUFFIX)] in GAIT_ACTIONS:
        units, refused = stop_units(clips, name[: -len(STOP_SUFFIX)])
        if not units:
            why = f": {'; '.join(refused)}" if refused else " (the Bandai walks here end mid-stride)"
            raise ModelError(f"none of the {len(clips)} takes walks to a stop and stands at rest{why}")
    else:
        units = action_units(clips, action, side=side)
    few = len(units) < MIN_UNITS
    used = {u.source for u in units}
    takes = None if name == STAND else [m for m in clips if m.name in used]
    if takes and units[0].labels.count("grasp"):
        takes = reference_takes(takes, action, side=side)
    if action == TURN or name.endswith(STOP_SUFFIX):
        takes = unit_sources(units, clips)  # a right turn may come from a left one's mirror image
    model = train_units(
        units,
        action=name,
        variance=variance,
        knobs=False,
        progress=progress,
        takes=takes,
        min_units=1,
        tempo_sd=TEMPO_SD if few else None,
    )
    # A start unit holds a right landing, which ``train_units`` takes for a gait's step split:
    # a non-cyclic unit plays whole (no half units, no settle after it).
    model = dataclasses.replace(model, split_frame=None)
    model.info.update(
        {
            "kind": "action",
            "gesture": action,
            "side": side,
            "takes": len(used),
            "clips": [m.name for m in clips],
            "left_out": sorted({m.name for m in clips} - used),
            "few_takes": few,
        }
    )
    if few:
        model.info["note"] = (
            f"only {len(units)} unit(s) from {len(used)} take(s): the model replays its take(s) "
            f"with {model.m} geometry direction(s) and a uniform tempo of sd {TEMPO_SD:g} in log rate; "
            f"it knows nothing of how else a {action} may look"
        )
    return model
