"""Runs the Khronos glTF-Validator (npm ``gltf-validator``, installed by ``make setup``) on files."""

from __future__ import annotations

import json
import shutil
import subprocess
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest

from tests.conftest import REPO_ROOT

SCRIPT = REPO_ROOT / "tools" / "validate_gltf.mjs"


def validate(files: Sequence[Path]) -> dict[str, dict[str, Any]]:
    """One validator report per file (keyed by path), from a single node process."""
    node = shutil.which("node")
    if node is None or not (REPO_ROOT / "node_modules" / "gltf-validator").is_dir():
        pytest.fail("the glTF validator needs node and `npm ci` (run `make setup`)")
    result = subprocess.run(
        [node, str(SCRIPT), *map(str, files)], capture_output=True, text=True, cwd=REPO_ROOT, timeout=600
    )
    if result.returncode not in (0, 1):
        pytest.fail(f"validator failed to run: {result.stderr}")
    reports = [json.loads(line) for line in result.stdout.splitlines() if line.strip()]
    return {r["file"]: r for r in reports}
