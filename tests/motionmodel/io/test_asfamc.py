"""ASF/AMC reading: CMU subject 35 into the same Motion as BVH."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import motionmodel as mm
from motionmodel.core.kinematics import end_site_positions, forward_kinematics, forward_kinematics_full
from motionmodel.io.formats import read_motion


@pytest.fixture(scope="module")
def cmu35(mocap_dir: Path) -> mm.Motion:
    return mm.read_asf_amc(mocap_dir / "walk/cmu35/35.asf", mocap_dir / "walk/cmu35/35_01.amc")


def test_frames_joints_and_units(cmu35: mm.Motion, mocap_dir: Path) -> None:
    amc = (mocap_dir / "walk/cmu35/35_01.amc").read_text().split()
    last_frame = max(int(w) for w in amc if w.isdigit() and len(w) <= 4)
    assert cmu35.n_frames == last_frame
    assert cmu35.n_joints == 31  # the root and 30 bones
    assert cmu35.fps == 120.0
    assert cmu35.skeleton.unit == "inch/0.45"


def test_the_walker_stands_on_the_floor_and_walks_forward(cmu35: mm.Motion) -> None:
    pos, quats = forward_kinematics_full(cmu35)
    points = np.concatenate([pos, end_site_positions(cmu35, pos, quats)], axis=1)
    height = np.ptp(points[0, :, 1])
    assert 1.5 < height < 1.9  # subject 35 is an adult
    assert np.all(np.abs(points[..., 1].min(axis=1)) < 0.08)  # a foot is always near the floor
    travel = pos[-1, 0] - pos[0, 0]
    assert np.linalg.norm(travel[[0, 2]]) > 3.0


def test_read_motion_finds_the_asf_beside_an_amc(cmu35: mm.Motion, mocap_dir: Path) -> None:
    again = read_motion(mocap_dir / "walk/cmu35/35_01.amc")
    np.testing.assert_allclose(forward_kinematics(again), forward_kinematics(cmu35))


def test_amc_to_bvh_keeps_the_motion(cmu35: mm.Motion) -> None:
    again = mm.read_bvh(mm.format_bvh(cmu35).encode())
    np.testing.assert_allclose(forward_kinematics(again), forward_kinematics(cmu35), atol=1e-6)


def test_bad_amc_names_file_and_line(tmp_path: Path, mocap_dir: Path) -> None:
    text = (mocap_dir / "walk/cmu35/35_01.amc").read_text().splitlines()
    bad = tmp_path / "bad.amc"
    text[6] = "lowerbak 1 2 3"
    bad.write_text("\n".join(text))
    with pytest.raises(mm.ASFAMCParseError) as info:
        mm.read_asf_amc(mocap_dir / "walk/cmu35/35.asf", bad)
    assert (
        info.value.line == 7 and "unknown bone 'lowerbak'" in str(info.value) and str(bad) in str(info.value)
    )
    text[6] = "lowerback 1 2"
    bad.write_text("\n".join(text))
    with pytest.raises(mm.ASFAMCParseError, match="lowerback has 2 values, expected 3"):
        mm.read_asf_amc(mocap_dir / "walk/cmu35/35.asf", bad)


def test_bad_asf(tmp_path: Path, mocap_dir: Path) -> None:
    asf = (
        (mocap_dir / "walk/cmu35/35.asf")
        .read_text()
        .replace("direction 0.34202 -0.939693 0  ", "direction x y z", 1)
    )
    bad = tmp_path / "bad.asf"
    bad.write_text(asf)
    with pytest.raises(mm.ASFAMCParseError, match="direction must be numbers") as info:
        mm.read_asf_amc(bad, mocap_dir / "walk/cmu35/35_01.amc")
    assert info.value.line is not None
