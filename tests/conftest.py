"""Shared fixtures: where the real data lives (one setting, MOTIONMODEL_DATA_DIR)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]


def data_dir() -> Path:
    """The shared data folder: MOTIONMODEL_DATA_DIR, default ../shared/data beside the checkout."""
    return Path(os.environ.get("MOTIONMODEL_DATA_DIR", REPO_ROOT.parent / "shared" / "data")).resolve()


@pytest.fixture(scope="session")
def data_root() -> Path:
    root = data_dir()
    if not (root / "mocap").is_dir():
        pytest.fail(f"shared data not found at {root}; set MOTIONMODEL_DATA_DIR")
    return root


@pytest.fixture(scope="session")
def mocap_dir(data_root: Path) -> Path:
    return data_root / "mocap"


@pytest.fixture(scope="session")
def crowd_dir(data_root: Path) -> Path:
    return data_root / "crowd"
