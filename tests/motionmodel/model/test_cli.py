"""`motionmodel train`, `synth` and `reconstruct` on real takes."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from motionmodel.cli import main
from motionmodel.core import ops
from motionmodel.io.bvh import read_bvh


@pytest.fixture(scope="module")
def trained(mocap_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, list[Path]]:
    out = tmp_path_factory.mktemp("cli")
    takes = sorted((mocap_dir / "walk" / "bandai2").glob("dataset-2_walk_normal_00[1-4].bvh"))
    model, report = out / "walk.npz", out / "report.json"
    code = main(["train", "--action", "walk", *map(str, takes), "-o", str(model), "--report", str(report)])
    assert code == 0
    return model, report, takes


def test_train_writes_a_model_and_a_report(trained: tuple[Path, Path, list[Path]]) -> None:
    model, report_path, _ = trained
    assert model.stat().st_size > 10_000
    report = json.loads(report_path.read_text())
    assert report["units"] >= 20 and report["takes"] == 4
    assert report["m"] >= 1 and report["n"] >= 1
    curve = report["geometry_variance_curve"]
    assert curve[report["m"] - 1] >= 0.95 and curve[-1] == pytest.approx(1.0)
    errors = report["reconstruction_error_cm"]
    assert 0.0 < errors["leave_one_take_out"]["at_m"]["aligned_cm"] < 3.0
    assert errors["train"]["all"]["aligned_cm"] < 1e-6
    names = {k["name"] for k in report["knobs"]}
    assert {"speed", "stride"} <= names
    assert all("r2" in k and len(k["training_range"]) == 2 for k in report["knobs"])


def test_synth_keeps_the_training_skeleton_and_units(
    trained: tuple[Path, Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    model, _, takes = trained
    out = tmp_path / "out.bvh"
    assert main(["synth", str(model), "--knob", "speed=1.05", "--cycles", "3", "-o", str(out)]) == 0
    motion, source = read_bvh(out), read_bvh(takes[0])
    assert motion.skeleton.names == source.skeleton.names
    assert motion.skeleton.unit == source.skeleton.unit == "cm"
    np.testing.assert_allclose(motion.skeleton.offsets, source.skeleton.offsets, atol=1e-6)
    assert motion.skeleton.channels == source.skeleton.channels
    assert motion.fps == source.fps
    pos = ops.pelvis_transforms(motion)[0]
    np.testing.assert_allclose(pos[0, [0, 2]], 0.0, atol=1e-6)
    assert "frames at 30 fps" in capsys.readouterr().out


def test_synth_to_a_point(trained: tuple[Path, Path, list[Path]], tmp_path: Path) -> None:
    model, _, _ = trained
    out = tmp_path / "to.bvh"
    assert main(["synth", str(model), "--to=-3,4", "--heading=-90", "--seed", "5", "-o", str(out)]) == 0
    end = ops.pelvis_transforms(read_bvh(out))[0][-1]
    assert math.hypot(end[0] + 3.0, end[2] - 4.0) < 0.05


def test_synth_bad_requests_exit_2_with_the_allowed_values(
    trained: tuple[Path, Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    model, _, _ = trained
    assert main(["synth", str(model), "--knob", "hop=1", "-o", str(tmp_path / "x.bvh")]) == 2
    assert "unknown knob 'hop'" in capsys.readouterr().err
    assert main(["synth", str(model), "--knob", "speed=30", "-o", str(tmp_path / "x.bvh")]) == 2
    assert "allowed" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["synth", str(model), "--knob", "speed", "-o", str(tmp_path / "x.bvh")])


def test_reconstruct_rebuilds_every_cycle(
    trained: tuple[Path, Path, list[Path]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    model, _, takes = trained
    out = tmp_path / "rebuilt.bvh"
    assert main(["reconstruct", str(model), str(takes[1]), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    errors = [
        float(line.split("error ")[1].split(" cm")[0]) for line in text.splitlines() if "error " in line
    ]
    assert len(errors) >= 5 and max(errors) < 2.0
    rebuilt, source = read_bvh(out), read_bvh(takes[1])
    assert rebuilt.skeleton.names == source.skeleton.names
    assert 0.6 * source.n_frames < rebuilt.n_frames <= source.n_frames
