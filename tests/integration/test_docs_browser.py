"""/docs and /redoc render in headless Chromium with no internet: their assets are served locally."""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile

import pytest

from tests.integration.conftest import Stack
from tests.integration.infra import unavailable

pytestmark = pytest.mark.integration

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--virtual-time-budget=15000",
]


def dump_dom(url: str) -> str:
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        unavailable("Chromium", FileNotFoundError("no chromium on PATH (apt-get install chromium)"))
        raise AssertionError("unreachable")
    with tempfile.TemporaryDirectory(prefix="chromium-profile-") as profile:
        result = subprocess.run(
            [browser, *FLAGS, f"--user-data-dir={profile}", "--dump-dom", url],
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout


def test_swagger_ui_lists_the_operations(stack: Stack) -> None:
    dom = dump_dom(f"{stack.base_url}/docs")
    paths = set(re.findall(r'data-path="([^"]+)"', dom))
    assert {
        "/v1/motions",
        "/v1/motions:batch",
        "/v1/motions/{motion_id}/bvh",
        "/v1/jobs/{job_id}",
    } <= paths, paths
    assert "Upload a motion clip" in dom


def test_redoc_renders_the_operations(stack: Stack) -> None:
    dom = dump_dom(f"{stack.base_url}/redoc")
    for summary in ("Upload a motion clip", "Import a zip of clips in the background", "Cancel a job"):
        assert summary in dom
