"""The `inspect` and `convert` commands."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.summary import SUMMARY_KEYS, summarize_motion
from motionmodel.cli import main
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.io.bvh import read_bvh
from tests.motionmodel.analysis.clips import clip

WALK = "walk/bandai2/dataset-2_walk_normal_001.bvh"


def test_inspect_json(mocap_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["inspect", str(mocap_dir / WALK), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert tuple(out) == SUMMARY_KEYS
    expected = json.loads(json.dumps(summarize_motion(clip(WALK)).to_dict()))
    assert expected["fps"] == pytest.approx(30.00003) and out["fps"] == 30.0  # the file's nominal rate
    assert out == {**expected, "fps": 30.0}
    assert out["joints"] == 22 and out["frames"] == 273 and out["unit"] == "cm" and out["steps"] == 15


def test_inspect_text(mocap_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["inspect", str(mocap_dir / "walk/cmu35/35_01.amc")]) == 0
    text = capsys.readouterr().out
    assert "joints        31" in text and "inch/0.45" in text and "steps" in text
    assert "left_heel_strike" in text


def test_inspect_prints_the_rate_the_file_means(mocap_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # iClone writes Frame Time 0.016667: 59.9988 fps, printed "59.9988" by a plain %g.
    assert main(["inspect", str(mocap_dir / "walk/cmu07_iclone/007_01.bvh")]) == 0
    assert " at 60 fps (" in capsys.readouterr().out


def test_inspect_reports_a_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["inspect", str(tmp_path / "nope.bvh")]) == 2
    assert "nope.bvh" in capsys.readouterr().err


def test_convert_amc_to_bvh_with_resampling_and_rotation_order(mocap_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "35_01.bvh"
    source = clip("walk/cmu35/35_01.amc")
    assert (
        main(
            [
                "convert",
                str(mocap_dir / "walk/cmu35/35_01.amc"),
                str(out),
                "--fps",
                "30",
                "--rotation-order",
                "zxy",
            ]
        )
        == 0
    )
    back = read_bvh(out)
    assert back.fps == pytest.approx(30.0, rel=1e-6)
    assert back.n_frames == (source.n_frames - 1) // 4 + 1
    assert all(back.skeleton.rotation_order(j) in (None, "ZXY") for j in range(back.n_joints))
    np.testing.assert_allclose(forward_kinematics(back), forward_kinematics(source)[::4], atol=1e-4)


def test_convert_bvh_round_trip_keeps_the_motion(mocap_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "walk.bvh"
    assert main(["convert", str(mocap_dir / WALK), str(out)]) == 0
    np.testing.assert_allclose(forward_kinematics(read_bvh(out)), forward_kinematics(clip(WALK)), atol=1e-5)


@pytest.mark.parametrize(("flag", "value"), [("--fps", "0"), ("--fps", "fast"), ("--rotation-order", "XXY")])
def test_convert_rejects_bad_options(
    flag: str, value: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["convert", "in.bvh", str(tmp_path / "out.bvh"), flag, value])
    assert exc.value.code == 2
    assert flag in capsys.readouterr().err


def test_convert_refuses_an_unknown_output_type(
    mocap_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["convert", str(mocap_dir / WALK), str(tmp_path / "out.xyz")]) == 2
    assert ".xyz" in capsys.readouterr().err
