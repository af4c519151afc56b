"""Regenerate the Python client from the service's OpenAPI document (``make client``).

Writes ``clients/openapi.json`` (``motionapi.openapi_dump``: the app's document, no server) and
regenerates ``clients/python`` from it with openapi-python-client and
``clients/openapi-python-client.yaml``. Fails on any generator warning: a warning is a response or
a body the client would silently lack. ``--output``/``--document`` write elsewhere (the drift test).

    python clients/generate.py [--output DIR] [--document FILE]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

from motionapi.openapi_dump import document, dumps

HERE = Path(__file__).resolve().parent
CONFIG = HERE / "openapi-python-client.yaml"


def generate(output: Path, spec_file: Path) -> str:
    """Write the document to ``spec_file`` and the client to ``output`` (replaced); the
    generator's output, or ``RuntimeError`` with it when it failed or warned."""
    spec_file.write_text(dumps(document()), encoding="utf-8")
    bin_dir = Path(sys.executable).parent
    # The generator's post-hooks run `ruff` by name: the venv's, whatever PATH the caller has.
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"}
    command = [
        str(bin_dir / "openapi-python-client"),
        "generate",
        "--path", str(spec_file),
        "--config", str(CONFIG),
        "--meta", "uv",
        "--output-path", str(output),
        "--overwrite",
        "--fail-on-warning",
    ]  # fmt: skip
    run = subprocess.run(command, env=env, capture_output=True, text=True, check=False)
    printed = run.stdout + run.stderr
    if run.returncode != 0 or "warning" in printed.lower():
        raise RuntimeError(f"openapi-python-client failed or warned (exit {run.returncode}):\n{printed}")
    return printed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=HERE / "python", help="the client's folder")
    parser.add_argument("--document", type=Path, default=HERE / "openapi.json", help="the OpenAPI JSON")
    args = parser.parse_args()
    try:
        print(generate(args.output.resolve(), args.document.resolve()), end="")
    except RuntimeError as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
