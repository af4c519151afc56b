"""K = 2: one model over two characters' concatenated features, built from real takes placed
side by side and crossing; character 2 is expressed in character 1's unit frame."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from motionmodel.core import ops
from motionmodel.core.motion import Motion, Scene
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.evaluation import error_report, project
from motionmodel.model.generate import generate
from motionmodel.model.storage import model_from_bytes, model_to_bytes
from motionmodel.model.training import collect_units, train_units
from motionmodel.model.units import MotionUnit


def _pair(a: Motion, b: Motion, yaw_deg: float, offset: tuple[float, float]) -> Scene:
    """b placed in a's frame: facing a's first heading turned by ``yaw_deg``, its pelvis
    starting at ``offset`` (x, z metres; +x is a's left) from a's first pelvis position."""
    n = min(a.n_frames, b.n_frames)
    a, b = a[0:n], b[0:n]
    pa = ops.pelvis_transforms(a[0:1])[0][0]
    pb = ops.pelvis_transforms(b[0:1])[0][0]
    ha, hb = (float(np.angle(np.exp(1j * ops.headings(m)[:30]).mean())) for m in (a, b))
    c, s = math.cos(ha), math.sin(ha)
    dx, dz = c * offset[0] + s * offset[1], -s * offset[0] + c * offset[1]
    target = np.array([pa[0] + dx, 0.0, pa[2] + dz])
    b = ops.transform_motion(b, ha - hb + math.radians(yaw_deg), pb * np.array([1.0, 0.0, 1.0]), target)
    return Scene.of([a, b.with_arrays(name=f"{b.name}_partner")])


@pytest.fixture(scope="module")
def side_by_side(walk_clips: list[Motion]) -> list[MotionUnit]:
    # Two takes at different speeds drift metres apart over a take; each take beside itself
    # half a cycle later walks at one speed, in the opposite gait phase.
    normal = [c for c in walk_clips if "_walk_normal_" in c.name]
    scenes = [_pair(c[: c.n_frames - 17], c[17:], 0.0, (1.5, 0.0)) for c in normal]
    return collect_units(scenes, "walk")


@pytest.fixture(scope="module")
def crossing(walk_clips: list[Motion]) -> list[MotionUnit]:
    normal = [c for c in walk_clips if "_walk_normal_" in c.name]
    # B walks along +X, starting 4 m to A's side and 4 m ahead: their paths cross.
    scenes = [_pair(normal[i], normal[(i + 3) % len(normal)], 90.0, (-4.0, 4.0)) for i in range(len(normal))]
    return collect_units(scenes, "walk")


@pytest.fixture(scope="module")
def pair_model(side_by_side: list[MotionUnit]) -> DeformableModel:
    return train_units(side_by_side, action="walk")


def test_the_pair_model_has_two_characters(
    pair_model: DeformableModel, side_by_side: list[MotionUnit]
) -> None:
    assert pair_model.n_characters == 2
    assert pair_model.layout.width == 2 * pair_model.layout.characters[0].width
    assert len(side_by_side) >= 40


def test_the_partner_is_placed_relative_to_character_1(pair_model: DeformableModel) -> None:
    c1, c2 = generate(pair_model, cycles=2).motions
    p1, p2 = ops.pelvis_transforms(c1)[0], ops.pelvis_transforms(c2)[0]
    np.testing.assert_allclose(p1[0, [0, 2]], 0.0, atol=1e-9)
    gap = p2[:, [0, 2]] - p1[:, [0, 2]]
    # Side by side: 1.5 m to character 1's left (+X), level with it (the pairs start level
    # and walk at one speed; only the opposite gait phases sway the gap).
    assert np.all(np.abs(gap[:, 0] - 1.5) < 0.15)
    assert np.all(np.abs(gap[:, 1]) < 0.3)
    assert c2.n_frames == c1.n_frames


def test_the_partner_follows_character_1_to_a_target(pair_model: DeformableModel) -> None:
    c1, c2 = generate(pair_model, to=(3.0, 4.0)).motions
    p1, p2 = ops.pelvis_transforms(c1)[0], ops.pelvis_transforms(c2)[0]
    assert math.hypot(p1[-1, 0] - 3.0, p1[-1, 2] - 4.0) < 0.05
    assert 1.3 < float(np.hypot(*(p2[-1, [0, 2]] - p1[-1, [0, 2]]))) < 2.0


def test_crossing_pairs_are_rebuilt_exactly_with_all_components(crossing: list[MotionUnit]) -> None:
    model = train_units(crossing, variance=1.0, knobs=False)
    for unit in crossing[:: max(1, len(crossing) // 6)]:
        proj = project(model, unit)
        np.testing.assert_allclose(model.shape(proj.alpha), proj.shape, atol=1e-9)
    # Character 2's relative placement varies from cycle to cycle as the paths cross.
    offsets = model.layout.offsets
    x2 = np.stack([project(model, u).shape[0, offsets[1]] for u in crossing])
    assert np.ptp(x2) > 2.0


def test_pair_round_trip_and_leave_one_take_out(
    side_by_side: list[MotionUnit], pair_model: DeformableModel
) -> None:
    report = error_report(side_by_side[:24], variance=0.95)
    train, loto = report["train"], report["leave_one_take_out"]
    assert isinstance(train, dict) and isinstance(loto, dict)
    assert train["all"]["aligned_cm"] < 1e-6
    # The partner's gait phase is unrelated to character 1's (the takes were paired at
    # random), so a held-out pair is harder to explain than a held-out single walk.
    assert 0.0 < loto["at_m"]["aligned_cm"] < 15.0
    loaded = model_from_bytes(model_to_bytes(pair_model))
    a = generate(pair_model, cycles=1).motions
    b = generate(loaded, cycles=1).motions
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(x.rotations, y.rotations, atol=1e-12)


def test_scene_frames_must_match(walk_clips: list[Motion], mocap_dir: Path) -> None:
    from motionmodel.errors import MotionShapeError

    with pytest.raises(MotionShapeError):
        Scene.of([walk_clips[0], walk_clips[1]])


def test_cli_synth_writes_one_bvh_per_character(pair_model: DeformableModel, tmp_path: Path) -> None:
    from motionmodel.cli import main
    from motionmodel.io.bvh import read_bvh
    from motionmodel.model.storage import save_model

    model_path = tmp_path / "pair.npz"
    save_model(pair_model, model_path)
    out = tmp_path / "pair.bvh"
    assert main(["synth", str(model_path), "--cycles", "2", "-o", str(out)]) == 0
    first, second = read_bvh(out), read_bvh(tmp_path / "pair_2.bvh")
    assert first.n_frames == second.n_frames
    gap = ops.pelvis_transforms(second)[0][0] - ops.pelvis_transforms(first)[0][0]
    assert abs(gap[0] - 1.5) < 0.15
