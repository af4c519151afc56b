"""CMU subject 35 (ASF/AMC skeleton, 30 fps): the 22 training walks of the GPmat array file
become a walk model on another skeleton family than Bandai's."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.io import loadmat

from motionmodel.analysis.measurements import measure
from motionmodel.core.motion import Motion
from motionmodel.io.asfamc import read_asf_amc
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.evaluation import error_report
from motionmodel.model.generate import generate
from motionmodel.model.training import collect_units, train_units
from motionmodel.model.units import MotionUnit

# Channel layout of the array file (SOURCES.md): AMC degrees in ASF hierarchy order.
CHANNELS = (
    ("root", 6), ("lfemur", 3), ("ltibia", 1), ("lfoot", 2), ("ltoes", 1), ("rfemur", 3), ("rtibia", 1),
    ("rfoot", 2), ("rtoes", 1), ("lowerback", 3), ("upperback", 3), ("thorax", 3), ("lowerneck", 3),
    ("upperneck", 3), ("head", 3), ("lclavicle", 2), ("lhumerus", 3), ("lradius", 1), ("lwrist", 1),
    ("lhand", 2), ("lfingers", 1), ("lthumb", 2), ("rclavicle", 2), ("rhumerus", 3), ("rradius", 1),
    ("rwrist", 1), ("rhand", 2), ("rfingers", 1), ("rthumb", 2),
)  # fmt: skip
WALKS = [*range(16), *range(25, 31)]  # sequences 0-15 and 25-30 are walks (16-24 are jogs)


def _amc_text(rows: np.ndarray) -> str:
    lines = [":FULLY-SPECIFIED", ":DEGREES"]
    for t, row in enumerate(rows, start=1):
        lines.append(str(t))
        k = 0
        for bone, n in CHANNELS:
            lines.append(" ".join([bone, *(f"{v:.6f}" for v in row[k : k + n])]))
            k += n
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def cmu35_walks(mocap_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> list[Motion]:
    folder = mocap_dir / "walk" / "cmu35"
    data = loadmat(folder / "cmu35WalkJog.mat")
    Y, labels = data["Y"], data["lbls"].argmax(axis=1)
    assert Y.shape[1] == sum(n for _, n in CHANNELS)
    out = tmp_path_factory.mktemp("cmu35")
    motions = []
    for seq in WALKS:
        amc = out / f"seq{seq:02d}.amc"
        amc.write_text(_amc_text(Y[labels == seq]))
        motions.append(read_asf_amc(folder / "35.asf", amc, fps=30.0, name=f"35_seq{seq:02d}"))
    return motions


@pytest.fixture(scope="module")
def cmu35_units(cmu35_walks: list[Motion]) -> list[MotionUnit]:
    return collect_units(cmu35_walks, "walk")


@pytest.fixture(scope="module")
def cmu35_model(cmu35_units: list[MotionUnit]) -> DeformableModel:
    return train_units(cmu35_units, action="walk")


def test_the_array_file_matches_the_amc_take(cmu35_walks: list[Motion], mocap_dir: Path) -> None:
    """SOURCES.md: sequence 0 is 35_01.amc taken every 4th frame."""
    original = read_asf_amc(
        mocap_dir / "walk" / "cmu35" / "35.asf", mocap_dir / "walk" / "cmu35" / "35_01.amc"
    )
    seq0 = cmu35_walks[0]
    n = seq0.n_frames
    np.testing.assert_allclose(
        np.abs(np.sum(seq0.rotations * original.rotations[::4][:n], axis=-1)), 1.0, atol=1e-6
    )


def test_every_walk_gives_cycles_and_a_model(
    cmu35_units: list[MotionUnit], cmu35_model: DeformableModel
) -> None:
    assert len(cmu35_units) >= 20
    assert len({u.source for u in cmu35_units}) >= 15
    curve = np.cumsum(cmu35_model.geometry.variance_ratio)
    assert curve[cmu35_model.m - 1] >= 0.95
    assert cmu35_model.fps == 30.0


def test_cmu35_reconstruction_error(cmu35_units: list[MotionUnit]) -> None:
    report = error_report(cmu35_units, variance=0.95)
    train, loto = report["train"], report["leave_one_take_out"]
    assert isinstance(train, dict) and isinstance(loto, dict)
    assert train["all"]["aligned_cm"] < 1e-6
    assert loto["at_m"]["aligned_cm"] < 3.0


def test_cmu35_speed_knob_and_clean_feet(cmu35_model: DeformableModel) -> None:
    lo, hi = cmu35_model.knob_set.training_range("speed")
    for value in np.linspace(lo, hi, 3):
        motion = generate(cmu35_model, knobs={"speed": float(value)}, cycles=4).motions[0]
        ms = measure(motion)
        assert ms.speed_mps == pytest.approx(value, rel=0.05)
        assert ms.skating_ratio <= 0.1
