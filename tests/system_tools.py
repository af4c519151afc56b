"""System programs some tests drive (Blender, Chromium): found on PATH, or skipped, or failed in CI."""

from __future__ import annotations

import os
import shutil

import pytest


def system_tool(*names: str, install: str) -> str:
    """The first of ``names`` on PATH; skips the test without one, fails it under ``CI=true``.

    ``install`` says how to get it (``.ci/prepare-machine`` installs every tool CI needs).
    """
    for name in names:
        found = shutil.which(name)
        if found is not None:
            return found
    message = f"{' or '.join(names)} not on PATH ({install}; .ci/prepare-machine installs it)"
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(message + " (CI=true: these tests must run)", pytrace=False)
    pytest.skip(message)
