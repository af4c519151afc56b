"""How far a retargeted motion's hands, feet and head are from the source's, scaled."""

from __future__ import annotations

import numpy as np

from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.retarget.joint_map import SIDES, Correspondence
from motionmodel.retarget.rig import Rig
from motionmodel.retarget.transfer import RestFrames, hip_midpoint, scale_points


def _path_length(rest: np.ndarray, parents: np.ndarray, top: int, bottom: int) -> float:
    """Summed bone lengths from ``bottom`` up to its ancestor ``top`` in a pose (J, 3)."""
    total, j = 0.0, bottom
    while j != top and j >= 0:
        p = int(parents[j])
        total += float(np.linalg.norm(rest[j] - rest[p])) if p >= 0 else 0.0
        j = p
    return total


def effector_errors(
    source: Motion, target: Motion, match: Correspondence, rig: Rig | None = None
) -> dict[str, np.ndarray]:
    """Per end effector, its distance (T,), metres, from where the source's puts it.

    Each end is compared where the two bodies can agree on it: a foot in the world, against
    the source's scaled by the legs' length ratio about the first hip midpoint
    (`transfer.scale_points`, what strides and plants follow); a hand from its shoulder
    (upper-arm joint), the source's reach scaled by the arms' length ratio; the head from the
    chest, scaled by the ratio of the chest-to-head bone paths. Torsos differ in proportion
    (the hips-to-head path is 48 cm on Bandai, 43 on CMU, 70 on iClone at their leg lengths
    of 80, 84 and 98 cm), so neither hands nor head can sit on the source's scaled world
    positions.

    Returns
    -------
    dict "left_foot", "right_foot", "left_hand", "right_hand", "head" -> array (T,), metres
    """
    rig = Rig.of(target.skeleton) if rig is None else rig
    ps, pt = forward_kinematics(source), forward_kinematics(target)
    s_rest, t_rest = source.skeleton.rest_positions(), rig.rest_transforms()[0]
    s_roles = {r: s for r, (s, _) in match.roles.items()}
    t_roles = {r: t for r, (_, t) in match.roles.items()}
    scale = (
        RestFrames.of(rig, t_roles).leg_length / RestFrames.of(Rig.of(source.skeleton), s_roles).leg_length
    )
    out: dict[str, np.ndarray] = {}
    mid = hip_midpoint(ps, match, 0)
    for side in SIDES:
        s, t = match.roles[f"{side}_foot"]
        out[f"{side}_foot"] = np.linalg.norm(pt[:, t] - scale_points(ps[:, s], mid[0], scale), axis=-1)
    for side, (top, end) in ((s, (f"{s}_upper_arm", f"{s}_hand")) for s in SIDES):
        (s_top, t_top), (s_end, t_end) = match.roles[top], match.roles[end]
        ratio = _path_length(t_rest, target.skeleton.parents, t_top, t_end) / max(
            _path_length(s_rest, source.skeleton.parents, s_top, s_end), 1e-9
        )
        reach = ratio * (ps[:, s_end] - ps[:, s_top])
        out[f"{side}_hand"] = np.linalg.norm(pt[:, t_end] - pt[:, t_top] - reach, axis=-1)
    (s_top, t_top), (s_end, t_end) = match.roles["chest"], match.roles["head"]
    ratio = _path_length(t_rest, target.skeleton.parents, t_top, t_end) / max(
        _path_length(s_rest, source.skeleton.parents, s_top, s_end), 1e-9
    )
    out["head"] = np.linalg.norm(pt[:, t_end] - pt[:, t_top] - ratio * (ps[:, s_end] - ps[:, s_top]), axis=-1)
    return out
