"""The committed client is what `make client` generates from the current app, without a warning:
an API change without `make client` (or a generator that would drop a response) fails here."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from tests.conftest import REPO_ROOT

CLIENTS = REPO_ROOT / "clients"
# What the generator's own ruff post-hook leaves behind, not part of the client.
NOT_GENERATED = {".ruff_cache", "__pycache__"}


def _tree(root: Path) -> dict[str, bytes]:
    return {
        str(path.relative_to(root)): path.read_bytes()
        for path in sorted(root.rglob("*"))
        if path.is_file() and not NOT_GENERATED & set(path.relative_to(root).parts)
    }


def test_the_committed_client_is_what_make_client_generates(tmp_path: Path) -> None:
    out, document = tmp_path / "python", tmp_path / "openapi.json"
    run = subprocess.run(
        [sys.executable, str(CLIENTS / "generate.py"), "--output", str(out), "--document", str(document)],
        capture_output=True,
        text=True,
        check=False,
    )
    printed = run.stdout + run.stderr
    assert run.returncode == 0, printed
    assert "warning" not in printed.lower(), printed
    assert document.read_text(encoding="utf-8") == (CLIENTS / "openapi.json").read_text(encoding="utf-8"), (
        "clients/openapi.json is out of date: run `make client`"
    )
    generated, committed = _tree(out), _tree(CLIENTS / "python")
    assert len(generated) > 50
    stale = sorted(
        name for name in generated.keys() | committed.keys() if generated.get(name) != committed.get(name)
    )
    assert stale == [], f"clients/python differs from the generated client in {stale}: run `make client`"
