"""Semi-automatic labelling: keyframes labelled on one take found on others by frame distance."""

from __future__ import annotations

import pytest

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.labelling import propagate_keyframes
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


def test_labelling_needs_exemplars_on_the_clips_skeleton(walk_clips: list[Motion], mocap_dir) -> None:
    from motionmodel.io.bvh import read_bvh

    with pytest.raises(ModelError, match="at least one exemplar"):
        propagate_keyframes([(walk_clips[0], [])], walk_clips[1])
    with pytest.raises(ModelError, match="outside"):
        propagate_keyframes([(walk_clips[0], [Keyframe(10_000, "x")])], walk_clips[1])
    cmu = read_bvh(mocap_dir / "walk" / "cmu_cgspeed" / "02_01.bvh")
    with pytest.raises(ModelError, match="different skeleton"):
        propagate_keyframes([(cmu, [Keyframe(3, "x")])], walk_clips[1])
