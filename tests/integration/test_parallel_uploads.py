"""200 uploads at once, on the embedded default (``make run``: SQLite) and on Postgres + Redis:
every one answers 201 (no 500: a request holds a database connection only while it uses it, and
the pool is sized by a setting), and every one is stored once."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx

from tests.integration.conftest import Stack
from tests.integration.test_make_run import KEY, make_run  # noqa: F401  (the fixture)

N = 200


def upload_in_parallel(base: str, key: str, clip: Path, n: int = N) -> list[int]:
    data = clip.read_bytes()
    limits = httpx.Limits(max_connections=n, max_keepalive_connections=n)
    with httpx.Client(
        base_url=base, headers={"Authorization": f"Bearer {key}"}, timeout=300, limits=limits
    ) as c:

        def one(k: int) -> int:
            # k + 1 trailing newlines: the same clip, bytes no other upload has (identical bytes
            # are one motion)
            files = {"file": (f"clip{k}.bvh", data + b"\n" * (k + 1), "application/octet-stream")}
            return c.post("/v1/motions", files=files, data={"labels": "parallel"}).status_code

        with ThreadPoolExecutor(n) as pool:
            return list(pool.map(one, range(n)))


def stored(base: str, key: str) -> int:
    r = httpx.get(f"{base}/v1/motions?label=parallel&limit=1", headers={"Authorization": f"Bearer {key}"})
    return int(r.json()["total"])


def test_200_parallel_uploads_on_make_run(make_run: str, mocap_dir: Path) -> None:  # noqa: F811
    clip = sorted((mocap_dir / "walk" / "bandai2").glob("*.bvh"))[0]
    statuses = upload_in_parallel(make_run, KEY, clip)
    assert sorted(set(statuses)) == [201], {s: statuses.count(s) for s in set(statuses)}
    assert stored(make_run, KEY) == N


def test_200_parallel_uploads_on_postgres(stack: Stack, mocap_dir: Path) -> None:
    clip = sorted((mocap_dir / "walk" / "bandai2").glob("*.bvh"))[1]
    before = stored(stack.base_url, stack.key)
    statuses = upload_in_parallel(stack.base_url, stack.key, clip)
    assert sorted(set(statuses)) == [201], {s: statuses.count(s) for s in set(statuses)}
    assert stored(stack.base_url, stack.key) == before + N
