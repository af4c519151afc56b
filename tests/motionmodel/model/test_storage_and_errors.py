"""Model files (round trip, speed of loading, refusal of foreign files) and bad training input."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest

from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.deformable import FORMAT_VERSION, DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.storage import load_model, model_from_bytes, model_to_bytes, save_model
from motionmodel.model.training import train_model
from motionmodel.model.units import MotionUnit


def test_a_saved_model_loads_back_and_synthesises_the_same(
    walk_model: DeformableModel, tmp_path: Path
) -> None:
    path = tmp_path / "walk.npz"
    save_model(walk_model, path)
    loaded = load_model(path)
    assert (loaded.m, loaded.n, loaded.n_ref, loaded.action) == (
        walk_model.m,
        walk_model.n,
        walk_model.n_ref,
        "walk",
    )
    assert loaded.keyframes == walk_model.keyframes
    assert loaded.knob_set.names == walk_model.knob_set.names
    assert walk_model.prior_covariance is not None and walk_model.timing_bounds is not None
    np.testing.assert_array_equal(loaded.prior_covariance, walk_model.prior_covariance)
    np.testing.assert_array_equal(loaded.timing_bounds, walk_model.timing_bounds)
    rng_a, rng_b = np.random.default_rng(3), np.random.default_rng(3)
    a = generate(walk_model, rng=rng_a, cycles=2, to=(1.0, 3.0)).motions[0]
    b = generate(loaded, rng=rng_b, cycles=2, to=(1.0, 3.0)).motions[0]
    np.testing.assert_allclose(a.rotations, b.rotations, atol=1e-12)
    np.testing.assert_allclose(a.joint_translations[1], b.joint_translations[1], atol=1e-12)


def test_the_file_is_plain_arrays_and_a_json_header(walk_model: DeformableModel) -> None:
    """Nothing pickled (a file from elsewhere cannot run code); load speed is in bench_model."""
    data = model_to_bytes(walk_model)
    assert len(data) < 2_000_000
    arrays = np.load(io.BytesIO(data), allow_pickle=False)
    assert all(arrays[name].dtype != object for name in arrays.files)
    header = json.loads(bytes(arrays["header"]).decode())
    assert header["format"] == "motionmodel.deformable" and header["version"] == FORMAT_VERSION
    assert header["n_ref"] == walk_model.n_ref and len(header["characters"]) == 1


def test_foreign_and_future_files_are_refused(walk_model: DeformableModel) -> None:
    with pytest.raises(ModelError, match="not a model file"):
        model_from_bytes(b"PK\x03\x04 not really a zip")
    buffer = io.BytesIO()
    np.savez(buffer, something=np.zeros(3))
    with pytest.raises(ModelError, match="'header' is missing"):
        model_from_bytes(buffer.getvalue())
    arrays = dict(np.load(io.BytesIO(model_to_bytes(walk_model))))
    header = json.loads(bytes(arrays["header"]).decode())
    header["version"] = 99
    arrays["header"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    with pytest.raises(ModelError, match=r"version 99.*retrain"):
        model_from_bytes(buffer.getvalue())


def test_too_few_clips_to_train(walk_clips: list[Motion]) -> None:
    short = walk_clips[2][0:60]  # under two gait cycles
    with pytest.raises(ModelError, match=r"too few units to train: got \d, need at least 3"):
        train_model([short])
    with pytest.raises(ModelError, match="no clips"):
        train_model([])


def test_clips_of_different_skeletons(walk_clips: list[Motion], mocap_dir: Path) -> None:
    cmu = read_bvh(mocap_dir / "walk" / "cmu_cgspeed" / "02_01.bvh")
    with pytest.raises(ModelError, match=r"different skeletons.*31 joints.*22.*one model per skeleton"):
        train_model([walk_clips[0], cmu])


def test_clips_at_different_frame_rates(walk_clips: list[Motion]) -> None:
    from motionmodel.core.ops import resample

    with pytest.raises(ModelError, match=r"60 fps.*resample"):
        train_model([walk_clips[0], resample(walk_clips[1], 60.0)])


def test_only_gait_actions_cut_automatically(walk_clips: list[Motion]) -> None:
    with pytest.raises(ModelError, match="automatic units exist for walk, run"):
        train_model(walk_clips[:3], action="jump")


def test_raw_parameters_of_the_wrong_size(walk_model: DeformableModel) -> None:
    with pytest.raises(ModelError, match=f"alpha has {walk_model.m + 1} entries"):
        generate(walk_model, alpha=np.zeros(walk_model.m + 1))
    with pytest.raises(ModelError, match="Generator"):
        walk_model.sample(np.random.RandomState(0))  # type: ignore[arg-type]


def test_projection_refuses_another_skeleton(walk_model: DeformableModel, mocap_dir: Path) -> None:
    from motionmodel.model.evaluation import project
    from motionmodel.model.units import gait_cycles

    cmu = read_bvh(mocap_dir / "walk" / "cmu_cgspeed" / "02_01.bvh")
    units: list[MotionUnit] = gait_cycles(cmu)
    assert units
    with pytest.raises(ModelError, match="different skeleton"):
        project(walk_model, units[0])
