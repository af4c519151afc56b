"""Semi-automatic labelling: keyframes labelled on one take found on others by frame distance."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.signal import find_peaks

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.generate import generate
from motionmodel.model.labelling import propagate_keyframes
from motionmodel.model.training import train_units, units_from_exemplars
from motionmodel.model.units import foot_events


def _take(clips: list[Motion], name: str) -> Motion:
    return next(c for c in clips if c.name == name)


@pytest.mark.parametrize(
    "name", ["dataset-2_walk_normal_003", "dataset-2_walk_normal_007", "dataset-2_walk_active_002"]
)
def test_labels_from_one_exemplar_land_on_the_detected_events(walk_clips: list[Motion], name: str) -> None:
    exemplar = _take(walk_clips, "dataset-2_walk_normal_001")
    # The "user's" labels: the exemplar's foot events, as a person would mark them.
    labels = foot_events(detect_contacts(exemplar))
    clip = _take(walk_clips, name)
    truth = foot_events(detect_contacts(clip))
    found = propagate_keyframes([(exemplar, labels)], clip)

    def near(k: Keyframe, pool: list[Keyframe]) -> bool:
        return any(p.label == k.label and abs(p.frame - k.frame) <= 2 for p in pool)

    hits = sum(near(t, found) for t in truth)
    spurious = sum(not near(f, truth) for f in found)
    assert hits >= 0.8 * len(truth), (hits, len(truth))
    assert spurious <= 0.3 * len(found), (spurious, len(found))
    assert found == sorted(found)


def test_labelling_needs_exemplars_on_the_clips_skeleton(walk_clips: list[Motion], mocap_dir: Path) -> None:
    with pytest.raises(ModelError, match="at least one exemplar"):
        propagate_keyframes([(walk_clips[0], [])], walk_clips[1])
    with pytest.raises(ModelError, match="outside"):
        propagate_keyframes([(walk_clips[0], [Keyframe(10_000, "x")])], walk_clips[1])
    cmu = read_bvh(mocap_dir / "walk" / "cmu_cgspeed" / "02_01.bvh")
    with pytest.raises(ModelError, match="different skeleton"):
        propagate_keyframes([(cmu, [Keyframe(3, "x")])], walk_clips[1])


ARM = ("Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R")


def _hand_lateral(motion: Motion) -> np.ndarray:
    """The right hand's sideways offset from the pelvis in the body's frame (m), per frame."""
    pos = forward_kinematics(motion)
    sk = motion.skeleton
    rel = pos[:, sk.index("Hand_R")] - pos[:, sk.pelvis]
    yaw = ops.headings(motion)
    return rel[:, 0] * np.cos(yaw) - rel[:, 2] * np.sin(yaw)


def _wave_labels(motion: Motion) -> list[Keyframe]:
    """What a user would mark on a wave: the hand's outermost and innermost frames."""
    lateral = _hand_lateral(motion)
    out, _ = find_peaks(lateral, prominence=0.05)
    back, _ = find_peaks(-lateral, prominence=0.05)
    return sorted([Keyframe(int(f), "hand_out") for f in out] + [Keyframe(int(f), "hand_in") for f in back])


@pytest.fixture(scope="module")
def waves(mocap_dir: Path) -> list[Motion]:
    return [
        read_bvh(f) for f in sorted((mocap_dir / "misc" / "wave").glob("dataset-2_wave-right-hand_*.bvh"))
    ]


@pytest.mark.parametrize("style", ["normal", "masculine", "youthful"])
def test_a_wave_labelled_in_one_style_is_found_in_another(waves: list[Motion], style: str) -> None:
    exemplar = next(w for w in waves if "_active_" in w.name)
    clip = next(w for w in waves if f"_{style}_" in w.name)
    truth = [k.frame for k in _wave_labels(clip) if k.label == "hand_out"]
    found = [k.frame for k in propagate_keyframes([(exemplar, _wave_labels(exemplar))], clip)
             if k.label == "hand_out"]  # fmt: skip
    # Within a quarter of a wave (about 23 frames): a slower style reaches the exemplar's
    # "out" pose a few frames before its hand's outermost point.
    hits = sum(any(abs(f - t) <= 6 for f in found) for t in truth)
    assert hits >= 0.7 * len(truth), (found, truth)
    assert len(found) <= len(truth) + 2


def test_a_wave_model_from_one_labelled_exemplar(waves: list[Motion]) -> None:
    exemplar = next(w for w in waves if "_active_" in w.name)
    units = units_from_exemplars(
        waves, [(exemplar, _wave_labels(exemplar))], boundary="hand_out", action="wave"
    )
    assert units[0].labels == ("hand_out", "hand_in", "hand_out")
    assert len(units) >= 20 and len({u.source for u in units}) >= 5
    model = train_units(units, knobs=False)
    assert model.action == "wave" and model.split_frame is None
    motion = generate(model, cycles=3).motions[0]
    lateral = _hand_lateral(motion)
    out, _ = find_peaks(lateral, prominence=0.03)
    assert len(out) >= 2  # the synthesised hand waves out and in again
    with pytest.raises(ModelError, match="no joints"):
        propagate_keyframes([(exemplar, _wave_labels(exemplar))], waves[1], joints=("Hand_X",))
    arm_only = propagate_keyframes([(exemplar, _wave_labels(exemplar))], waves[1], joints=ARM)
    assert {k.label for k in arm_only} <= {"hand_out", "hand_in"}
