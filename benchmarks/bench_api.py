"""API speed over loopback: upload-and-parse rate and GET /v1/motions/{id} latency, beside peers.

The API runs in a uvicorn subprocess in its embedded configuration (SQLite, blobs on local
disk), one process, as ``make run`` starts it. Peers in the same run:

* upload: motionmodel's own ``read_bvh`` + ``summarize_motion`` on the same bytes, in this
  process with no HTTP, database or disk (the floor of the work an upload must do);
* GET: a trivial FastAPI app in its own uvicorn subprocess whose route returns a fixed JSON
  body of the same size (the floor of FastAPI + uvicorn + HTTP on this machine).

Each is measured with 1 and 16 concurrent clients (threads, one keep-alive connection each).

    python benchmarks/bench_api.py [--uploads N] [--gets N]
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx

DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", Path(__file__).resolve().parents[2] / "shared" / "data"))
RESULTS = Path(__file__).resolve().parent / "results"
CLIPS = sorted((DATA / "mocap" / "walk" / "bandai2").glob("*.bvh"))
CONCURRENCY = (1, 16)

PEER_APP = """
import json, sys
from fastapi import FastAPI
from fastapi.responses import Response
body = sys.argv[1].encode()
app = FastAPI()
@app.get("/items/{item_id}")
def item(item_id: str) -> Response:
    return Response(body, media_type="application/json")
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def embedded_env(tmp: str, port: int, key: str) -> dict[str, str]:
    """Environment for the API in its embedded configuration, in ``tmp``, with one key."""
    return {
        **os.environ,
        "MOTIONMODEL_DATABASE_URL": f"sqlite:///{tmp}/api.sqlite3",
        "MOTIONMODEL_BLOB_STORE": f"file://{tmp}/blobs",
        "MOTIONMODEL_BROKER_URL": "memory://",
        "MOTIONMODEL_BOOTSTRAP_API_KEY": key,
        "MOTIONMODEL_AUTO_MIGRATE": "true",
        "MOTIONMODEL_PORT": str(port),
        "MOTIONMODEL_LOG_LEVEL": "warning",
    }


@contextmanager
def serve(args: list[str], env: dict[str, str], port: int) -> Iterator[str]:
    proc = subprocess.Popen(args, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            if proc.poll() is not None:
                raise RuntimeError(
                    f"server exited: {proc.stderr.read().decode()[-2000:] if proc.stderr else ''}"
                )
            try:
                httpx.get(f"{url}/healthz" if "motionapi" in args else f"{url}/items/x", timeout=1)
                break
            except httpx.HTTPError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)
        yield url
    finally:
        proc.terminate()
        proc.wait(timeout=20)


def run_clients(
    n_requests: int,
    concurrency: int,
    make_call: Callable[[httpx.Client, int], None],
    base: str,
    headers: dict[str, str],
) -> tuple[float, list[float]]:
    """Wall time and per-request latencies of ``n_requests`` spread over ``concurrency`` threads."""
    latencies: list[float] = []
    lock = threading.Lock()
    counter = iter(range(n_requests))

    def client_loop() -> None:
        with httpx.Client(base_url=base, headers=headers, timeout=120) as client:
            while True:
                with lock:
                    i = next(counter, None)
                if i is None:
                    return
                start = time.perf_counter()
                make_call(client, i)
                elapsed = time.perf_counter() - start
                with lock:
                    latencies.append(elapsed)

    threads = [threading.Thread(target=client_loop) for _ in range(concurrency)]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - start, latencies


def percentile(values: list[float], q: float) -> float:
    return statistics.quantiles(values, n=100, method="inclusive")[int(q) - 1]


def peer_parse_rate(payloads: list[bytes], n: int) -> float:
    import motionmodel
    from motionmodel.analysis.summary import summarize_motion

    for data in payloads[:2]:  # warm-up: first calls pay for imports
        summarize_motion(motionmodel.read_bvh(data))
    start = time.perf_counter()
    for i in range(n):
        summarize_motion(motionmodel.read_bvh(payloads[i % len(payloads)]))
    return n / (time.perf_counter() - start)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--uploads", type=int, default=48, help="uploads per concurrency level")
    parser.add_argument("--gets", type=int, default=400, help="GETs per concurrency level")
    args = parser.parse_args()
    if not CLIPS:
        raise SystemExit(f"no clips under {DATA}/mocap/walk/bandai2; set MOTIONMODEL_DATA_DIR")
    payloads = [p.read_bytes() for p in CLIPS]
    key = f"bench-{secrets.token_hex(8)}"
    results: dict[str, Any] = {
        "cores": os.cpu_count(),
        "python": sys.version.split()[0],
        "clip_bytes_median": statistics.median(len(p) for p in payloads),
        "upload": {},
        "get": {},
    }

    with tempfile.TemporaryDirectory(prefix="bench-api-") as tmp:
        port = free_port()
        env = embedded_env(tmp, port, key)
        headers = {"Authorization": f"Bearer {key}"}
        with serve([sys.executable, "-m", "motionapi"], env, port) as base:
            ids: list[str] = []

            def upload(client: httpx.Client, i: int) -> None:
                clip = CLIPS[i % len(CLIPS)]
                response = client.post(
                    "/v1/motions", files={"file": (clip.name, payloads[i % len(payloads)])}
                )
                response.raise_for_status()
                ids.append(response.json()["id"])

            for c in CONCURRENCY:
                wall, lat = run_clients(args.uploads, c, upload, base, headers)
                results["upload"][f"c{c}"] = {
                    "clips_per_s": args.uploads / wall,
                    "p50_ms": 1e3 * percentile(lat, 50),
                    "p95_ms": 1e3 * percentile(lat, 95),
                    "n": args.uploads,
                }
            results["upload"]["peer_in_process_parse_clips_per_s"] = peer_parse_rate(payloads, args.uploads)

            sample = httpx.get(f"{base}/v1/motions/{ids[0]}", headers=headers).content

            def get(client: httpx.Client, i: int) -> None:
                client.get(f"/v1/motions/{ids[i % len(ids)]}").raise_for_status()

            for c in CONCURRENCY:
                get(httpx.Client(base_url=base, headers=headers), 0)
                wall, lat = run_clients(args.gets, c, get, base, headers)
                results["get"][f"c{c}"] = {
                    "rps": args.gets / wall,
                    "p50_ms": 1e3 * percentile(lat, 50),
                    "p95_ms": 1e3 * percentile(lat, 95),
                    "n": args.gets,
                }

        peer_port = free_port()
        peer_cmd = [
            sys.executable,
            "-c",
            PEER_APP + f"\nimport uvicorn; uvicorn.run(app, host='127.0.0.1', "
            f"port={peer_port}, log_level='warning')",
            sample.decode(),
        ]
        with serve(peer_cmd, dict(os.environ), peer_port) as peer:

            def peer_get(client: httpx.Client, i: int) -> None:
                client.get(f"/items/{i}").raise_for_status()

            for c in CONCURRENCY:
                wall, lat = run_clients(args.gets, c, peer_get, peer, {})
                results["get"][f"peer_c{c}"] = {
                    "rps": args.gets / wall,
                    "p50_ms": 1e3 * percentile(lat, 50),
                    "p95_ms": 1e3 * percentile(lat, 95),
                    "n": args.gets,
                }

    lines = [
        f"bench_api on {results['cores']} cores (Python {results['python']}), loopback, one uvicorn process",
        f"median clip {results['clip_bytes_median'] / 1e3:.0f} kB (walk/bandai2)",
        "",
    ]
    peer_rate = results["upload"]["peer_in_process_parse_clips_per_s"]
    lines.append(f"upload+parse  peer (read_bvh+summarize in-process): {peer_rate:6.1f} clips/s")
    for c in CONCURRENCY:
        r = results["upload"][f"c{c}"]
        lines.append(
            f"upload+parse  c={c:<2}: {r['clips_per_s']:6.1f} clips/s  p50 {r['p50_ms']:7.1f} ms  "
            f"p95 {r['p95_ms']:7.1f} ms  ratio to peer {r['clips_per_s'] / peer_rate:.2f}"
        )
    for c in CONCURRENCY:
        r, p = results["get"][f"c{c}"], results["get"][f"peer_c{c}"]
        lines.append(
            f"GET motion    c={c:<2}: {r['rps']:6.0f} req/s  p50 {r['p50_ms']:6.2f} ms  "
            f"p95 {r['p95_ms']:6.2f} ms"
            f" | peer (trivial FastAPI JSON) {p['rps']:6.0f} req/s  p50 {p['p50_ms']:6.2f} ms  "
            f"p95 {p['p95_ms']:6.2f} ms | p50 ratio {r['p50_ms'] / p['p50_ms']:.2f}"
        )
    print("\n".join(lines))
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "bench_api.json").write_text(json.dumps(results, indent=2) + "\n")
    (RESULTS / "bench_api.md").write_text("```\n" + "\n".join(lines) + "\n```\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
