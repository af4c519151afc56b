"""The API under load: GET a motion, download its BVH, synthesise 4 cycles, upload a clip.

Each operation is driven by ``wrk`` (a C load generator, ``apt-get install wrk``) from a second
process over loopback, with 32 and 128 keep-alive connections for ``--seconds`` each, and reports
requests/s, latency p50/p95/p99, errors (non-2xx and socket errors), the API's resident memory
(all its processes) before and after, and how the connections split over its processes (``ss``
every 0.5 s: the share of samples of each split). Beside it, in the same run: a trivial FastAPI route served
the same way (same uvicorn, same worker count, a fixed JSON body of a motion's size): the floor of
FastAPI + uvicorn + HTTP on this machine, run before and after the operations to show drift.
Uploads are also driven by one connection, the single-client rate the loaded rate is compared to.

Backends: the embedded default (SQLite, blobs on disk, as ``make run``) and Postgres + Redis with
blobs in the database (as docker compose), each with its own fresh database and a Celery worker
that trains the walk model the synthesis uses. Every request is a distinct piece of work: GETs
cycle over every stored motion, synthesis over nine speeds inside the model's knob range, and each
upload is a take with one value changed (its own content hash, so it is parsed and stored anew).

    python benchmarks/bench_api.py [--seconds 60] [--backends embedded,postgres]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import secrets
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import httpx

DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", Path(__file__).resolve().parents[2] / "shared" / "data"))
RESULTS = Path(__file__).resolve().parent / "results"
WALKS = sorted((DATA / "mocap" / "walk" / "bandai2").glob("dataset-2_walk_normal_*.bvh"))
POSTGRES_ADMIN_URL = os.environ.get(
    "MOTIONMODEL_BENCH_POSTGRES_URL", "postgresql://postgres@127.0.0.1:5432/test"
)
REDIS_URL = os.environ.get("MOTIONMODEL_BENCH_REDIS_URL", "redis://127.0.0.1:6379/14")
API_WORKERS = int(os.environ.get("MOTIONMODEL_BENCH_API_WORKERS", str(os.cpu_count() or 2)))
CONNECTIONS = (32, 128)
OPERATIONS = ("get", "bvh", "synthesize", "upload")

TRIVIAL_APP = """
import os
from fastapi import FastAPI
from fastapi.responses import Response
BODY = os.environ["TRIVIAL_BODY"].encode()
app = FastAPI()
@app.get("/items/{item_id}")
def item(item_id: str) -> Response:
    return Response(BODY, media_type="application/json")
"""

# wrk's Lua: requests spread over a list of paths/bodies, latency percentiles and non-2xx counted
# (response() runs in wrk's threads, done() in its main state, which reads each thread's count).
LUA = """
local paths = {%(paths)s}
local bodies = {%(bodies)s}
local headers = {%(headers)s}
local template_head, template_tail = %(template)s
counter = 0
thread_id = 0
bad = 0
threads = {}
function setup(thread)
  thread:set("thread_id", #threads)
  table.insert(threads, thread)
end
function request()
  counter = counter + 1
  local path = paths[(counter %% #paths) + 1]
  local body = nil
  if template_head then
    -- A take with its first value changed: a distinct file (content hash) per request.
    body = template_head .. string.format("%%d%%07d", thread_id + 1, counter) .. template_tail
  elseif #bodies > 0 then
    body = bodies[(counter %% #bodies) + 1]
  end
  return wrk.format("%(method)s", path, headers, body)
end
function response(status, hdrs, body)
  if status < 200 or status > 299 then
    bad = bad + 1
    if bad == 1 then io.stderr:write("first non-2xx: " .. status .. " " .. body:sub(1, 300) .. "\\n") end
  end
end
function done(summary, latency, requests)
  local e = summary.errors
  local non2xx = 0
  for _, t in ipairs(threads) do non2xx = non2xx + t:get("bad") end
  io.write(string.format("RESULT %%d %%f %%f %%f %%f %%d %%d\\n", summary.requests, summary.duration / 1e6,
    latency:percentile(50) / 1e3, latency:percentile(95) / 1e3, latency:percentile(99) / 1e3,
    e.connect + e.read + e.write + e.timeout, non2xx))
end
"""


@dataclass
class Run:
    backend: str
    operation: str
    connections: int
    requests: int
    seconds: float
    rps: float
    p50_ms: float
    p95_ms: float
    p99_ms: float
    errors: int
    cpu_ms_per_request: float
    rss_start_mib: float
    rss_end_mib: float
    split: str = ""  # connections per API process, sampled during the run (most seen first)


def lua_string(s: str) -> str:
    """``s`` as a quoted Lua literal (not a long bracket: Lua turns CRLF in those into LF)."""
    escaped = s.replace("\\", "\\\\").replace('"', '\\"')
    return '"' + re.sub(r"[\x00-\x1f]", lambda m: f"\\{ord(m.group()):03d}", escaped) + '"'


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def tree_usage(pid: int) -> tuple[float, float]:
    """Resident memory (MiB) and CPU seconds used so far by ``pid`` and all its descendants
    (uvicorn's master and workers). CPU per request is the figure a loaded machine distorts
    least: throughput there is shared with whatever else runs."""
    rss_kib, ticks = 0, 0
    pending = [pid]
    while pending:
        p = pending.pop()
        try:
            status = Path(f"/proc/{p}/status").read_text()
            stat = Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()
            children = Path(f"/proc/{p}/task/{p}/children").read_text().split()
        except OSError:
            continue
        match = re.search(r"VmRSS:\s+(\d+) kB", status)
        rss_kib += int(match.group(1)) if match else 0
        ticks += int(stat[11]) + int(stat[12])  # utime + stime
        pending += [int(c) for c in children]
    return rss_kib / 1024, ticks / os.sysconf("SC_CLK_TCK")


@contextmanager
def process(args: list[str], env: dict[str, str], log: Path) -> Iterator[subprocess.Popen[bytes]]:
    with log.open("wb") as out:
        proc = subprocess.Popen(args, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        yield proc
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()


def wait_http(url: str, proc: subprocess.Popen[bytes], log: Path, timeout_s: float = 180) -> None:
    deadline = time.monotonic() + timeout_s
    while True:
        if proc.poll() is not None:
            raise RuntimeError(f"{proc.args!r} exited:\n{log.read_text()[-3000:]}")
        try:
            httpx.get(url, timeout=2)
            return
        except httpx.HTTPError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.5)


def wrk(
    url: str,
    paths: list[str],
    *,
    seconds: float,
    connections: int,
    method: str = "GET",
    headers: dict[str, str] | None = None,
    bodies: list[str] | None = None,
    template: tuple[str, str] | None = None,
    scripts: Path,
) -> dict[str, Any]:
    lua = LUA % {
        "paths": ", ".join(lua_string(p) for p in paths),
        "bodies": ", ".join(lua_string(b) for b in bodies or []),
        "headers": ", ".join(f"[ {lua_string(k)} ] = {lua_string(v)}" for k, v in (headers or {}).items()),
        "template": f"{lua_string(template[0])}, {lua_string(template[1])}" if template else "nil, nil",
        "method": method,
    }
    script = scripts / f"wrk-{secrets.token_hex(4)}.lua"
    script.write_text(lua)
    threads = min(2, connections)
    done = subprocess.run(
        [
            "wrk",
            f"-t{threads}",
            f"-c{connections}",
            f"-d{seconds:g}s",
            "--timeout",
            "30s",
            "-s",
            str(script),
            url,
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    out = done.stdout + done.stderr
    if os.environ.get("BENCH_API_DEBUG"):
        print(done.stderr[:2000])
    line = next((x for x in out.splitlines() if x.startswith("RESULT ")), None)
    if line is None:
        raise RuntimeError(f"wrk printed no summary:\n{out}")
    n, seconds_, p50, p95, p99, socket_errors, non2xx = line.split()[1:]
    return {
        "requests": int(n),
        "seconds": float(seconds_),
        "p50_ms": float(p50),
        "p95_ms": float(p95),
        "p99_ms": float(p99),
        "socket_errors": int(socket_errors),
        "non2xx": int(non2xx),
    }


@contextmanager
def connection_split(port: int) -> Iterator[list[str]]:
    """While the block runs, the established connections to ``port`` per process, every 0.5 s
    (``ss``); afterwards the list holds one summary, e.g. ``16/16 80%, 15/17 20%``. The processes
    of one uvicorn share its socket and keep the connections they accepted, so this says how
    evenly the clients were served. Empty without ``ss``."""
    summary: list[str] = []
    if shutil.which("ss") is None:
        yield summary
        return
    stop, seen = threading.Event(), Counter[str]()

    def sample() -> None:
        while not stop.wait(0.5):
            out = subprocess.run(
                ["ss", "-tnpH", "state", "established", f"( sport = :{port} )"],
                capture_output=True,
                text=True,
            ).stdout
            counts = sorted(Counter(re.findall(r"pid=(\d+)", out)).values())
            if len(counts) > 1:
                seen["/".join(map(str, counts))] += 1

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    try:
        yield summary
    finally:
        stop.set()
        sampler.join()
        total = sum(seen.values())
        summary.append(
            ", ".join(f"{k} {100 * n / total:.0f}%" for k, n in seen.most_common(4)) if total else ""
        )


def upload_template(clip: Path) -> tuple[str, str, str]:
    """A multipart body of ``clip`` split around its first frame's first value, and the boundary."""
    text = clip.read_text()
    motion = text.index("Frame Time:")
    first_value = re.compile(r"\n\s*(-?\d+\.\d+)").search(text, motion + len("Frame Time:"))
    if first_value is None:
        raise SystemExit(f"{clip}: no frame data")
    # The value becomes "<original integer part>.<thread><counter>": a few micrometres apart.
    start, end = first_value.span(1)
    integer = first_value.group(1).split(".")[0]
    boundary = "benchapi" + secrets.token_hex(8)
    head = (
        f'--{boundary}\r\nContent-Disposition: form-data; name="file"; filename="{clip.name}"\r\n'
        f"Content-Type: application/octet-stream\r\n\r\n" + text[:start] + integer + "."
    )
    tail = text[end:] + f"\r\n--{boundary}--\r\n"
    return head, tail, boundary


@contextmanager
def serve(args: list[str], env: dict[str, str], port: int) -> Iterator[str]:
    """A server started with ``args`` until it answers on ``port``; yields its base URL."""
    with (
        tempfile.NamedTemporaryFile(prefix="serve-", suffix=".log") as log,
        process(args, env, Path(log.name)) as proc,
    ):
        url = f"http://127.0.0.1:{port}"
        wait_http(f"{url}/healthz" if "motionapi" in args else f"{url}/items/x", proc, Path(log.name))
        yield url


def embedded_env(tmp: Path | str, port: int, key: str) -> dict[str, str]:
    return {
        **os.environ,
        "MOTIONMODEL_DATABASE_URL": f"sqlite:///{tmp}/api.sqlite3",
        "MOTIONMODEL_BLOB_STORE": f"file://{tmp}/blobs",
        "MOTIONMODEL_BROKER_URL": f"sqla+sqlite:///{tmp}/broker.sqlite3",
        "MOTIONMODEL_BOOTSTRAP_API_KEY": key,
        "MOTIONMODEL_AUTO_MIGRATE": "true",
        "MOTIONMODEL_PORT": str(port),
        "MOTIONMODEL_API_WORKERS": str(API_WORKERS),
        "MOTIONMODEL_LOG_LEVEL": "warning",
    }


@contextmanager
def postgres_database() -> Iterator[str]:
    """A fresh database on the machine's Postgres, dropped afterwards; yields its SQLAlchemy URL."""
    import psycopg

    name = f"bench_api_{secrets.token_hex(4)}"
    with psycopg.connect(POSTGRES_ADMIN_URL, autocommit=True) as conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    base = POSTGRES_ADMIN_URL.rsplit("/", 1)[0].replace("postgresql://", "postgresql+psycopg://")
    try:
        yield f"{base}/{name}"
    finally:
        with psycopg.connect(POSTGRES_ADMIN_URL, autocommit=True) as conn:
            conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')


def postgres_env(tmp: Path, port: int, key: str, url: str) -> dict[str, str]:
    return {
        **embedded_env(tmp, port, key),
        "MOTIONMODEL_DATABASE_URL": url,
        "MOTIONMODEL_BLOB_STORE": "database",
        "MOTIONMODEL_BROKER_URL": REDIS_URL,
    }


def seed(base: str, headers: dict[str, str]) -> tuple[list[str], str, list[float]]:
    """The walk takes uploaded, a walk model trained on them (through the worker), nine speeds."""
    with httpx.Client(base_url=base, headers=headers, timeout=300) as client:
        ids = []
        for clip in WALKS:
            r = client.post(
                "/v1/motions", files={"file": (clip.name, clip.read_bytes())}, data={"labels": "walk"}
            )
            r.raise_for_status()
            ids.append(r.json()["id"])
        r = client.post("/v1/models", json={"motion_ids": ids, "action": "walk"})
        r.raise_for_status()
        job = r.json()
        job_url = f"/v1/jobs/{job['id']}" if "id" in job else job["links"]["job"]
        deadline = time.monotonic() + 600
        while (state := client.get(job_url).json())["state"] not in ("succeeded", "failed", "cancelled"):
            if time.monotonic() > deadline:
                raise RuntimeError(f"training did not finish: {state}")
            time.sleep(1)
        if state["state"] != "succeeded":
            raise RuntimeError(f"training failed: {state}")
        model_id = state["result"]["model_id"]
        report = client.get(f"/v1/models/{model_id}").json()["report"]
        low, high = next(k["training_range"] for k in report["knobs"] if k["name"] == "speed")
        speeds = [low + (high - low) * (0.2 + 0.6 * i / 8) for i in range(9)]
        for s in speeds:  # every body the benchmark sends is answered 200 when asked alone
            client.post(
                f"/v1/models/{model_id}/synthesize", json={"cycles": 4, "knobs": {"speed": s}}
            ).raise_for_status()
        return ids, model_id, speeds


def measure_backend(name: str, env: dict[str, str], tmp: Path, args: argparse.Namespace) -> list[Run]:
    port = int(env["MOTIONMODEL_PORT"])
    base = f"http://127.0.0.1:{port}"
    key = env["MOTIONMODEL_BOOTSTRAP_API_KEY"]
    headers = {"Authorization": f"Bearer {key}"}
    bin_dir = Path(sys.executable).parent
    runs: list[Run] = []
    api_log, worker_log = tmp / f"{name}-api.log", tmp / f"{name}-worker.log"
    if env["MOTIONMODEL_DATABASE_URL"].startswith("sqlite"):
        subprocess.run([sys.executable, "-m", "motionapi.admin", "migrate"], env=env, check=True)
    worker_cmd = [
        str(bin_dir / "celery"),
        *["-A", "motionworker.app", "worker", "--concurrency", "1", "--loglevel", "warning"],
    ]
    with (
        process([sys.executable, "-m", "motionapi"], env, api_log) as api,
        process(worker_cmd, env, worker_log),
    ):
        wait_http(f"{base}/healthz", api, api_log)
        ids, model_id, speeds = seed(base, headers)
        head, tail, boundary = upload_template(WALKS[0])
        json_headers = {**headers, "Content-Type": "application/json"}
        plan: dict[str, dict[str, Any]] = {
            "get": {"paths": [f"/v1/motions/{i}" for i in ids], "headers": headers},
            "bvh": {"paths": [f"/v1/motions/{i}/bvh" for i in ids], "headers": headers},
            "synthesize": {
                "paths": [f"/v1/models/{model_id}/synthesize?format=bvh"],
                "method": "POST",
                "headers": json_headers,
                "bodies": [json.dumps({"cycles": 4, "knobs": {"speed": s}}) for s in speeds],
            },
            "upload": {
                "paths": ["/v1/motions"],
                "method": "POST",
                "headers": {**headers, "Content-Type": f"multipart/form-data; boundary={boundary}"},
                "template": (head, tail),
            },
        }
        for op in args.operations:
            levels = ((1,) if op == "upload" else ()) + CONNECTIONS
            for run, c in enumerate(levels):
                if op == "upload":
                    # wrk's counters restart every run: a digit per run keeps the takes new (a
                    # re-upload of a stored take is a cheaper request, answered 200).
                    plan[op]["template"] = (head + str(run + 1), tail)
                before = tree_usage(api.pid)
                with connection_split(port) as split:
                    r = wrk(base, seconds=args.seconds, connections=c, scripts=tmp, **plan[op])
                runs.append(summarise(name, op, c, r, before, tree_usage(api.pid), split=split[0]))
                print(format_run(runs[-1]), flush=True)
    return runs


def summarise(
    backend: str,
    op: str,
    c: int,
    r: dict[str, Any],
    before: tuple[float, float],
    after: tuple[float, float],
    split: str = "",
) -> Run:
    return Run(
        backend=backend,
        operation=op,
        connections=c,
        requests=r["requests"],
        seconds=r["seconds"],
        rps=r["requests"] / r["seconds"],
        p50_ms=r["p50_ms"],
        p95_ms=r["p95_ms"],
        p99_ms=r["p99_ms"],
        errors=r["socket_errors"] + r["non2xx"],
        cpu_ms_per_request=1e3 * (after[1] - before[1]) / max(r["requests"], 1),
        rss_start_mib=before[0],
        rss_end_mib=after[0],
        split=split,
    )


def measure_trivial(tmp: Path, body: str, args: argparse.Namespace, label: str) -> list[Run]:
    port = free_port()
    app = tmp / "trivial_app.py"
    app.write_text(TRIVIAL_APP)
    env = {**os.environ, "TRIVIAL_BODY": body, "PYTHONPATH": str(tmp)}
    cmd = [
        sys.executable,
        "-m",
        "uvicorn",
        "trivial_app:app",
        "--port",
        str(port),
        "--workers",
        str(API_WORKERS),
    ]
    cmd += ["--log-level", "warning"]
    runs = []
    log = tmp / "trivial.log"
    with process(cmd, env, log) as proc:
        wait_http(f"http://127.0.0.1:{port}/items/x", proc, log)
        for c in CONNECTIONS:
            before = tree_usage(proc.pid)
            r = wrk(
                f"http://127.0.0.1:{port}",
                ["/items/1", "/items/2"],
                seconds=args.seconds,
                connections=c,
                scripts=tmp,
            )
            runs.append(summarise(label, "trivial route", c, r, before, tree_usage(proc.pid)))
            print(format_run(runs[-1]), flush=True)
    return runs


def format_run(r: Run) -> str:
    return (
        f"{r.backend:<16} {r.operation:<14} c={r.connections:<4} {r.rps:8.1f} req/s  p50 {r.p50_ms:7.1f}  "
        f"p95 {r.p95_ms:7.1f}  p99 {r.p99_ms:7.1f} ms  errors {r.errors:<4} "
        f"CPU {r.cpu_ms_per_request:5.2f} ms/req  "
        f"RSS {r.rss_start_mib:6.0f} -> {r.rss_end_mib:6.0f} MiB" + (f"  split {r.split}" if r.split else "")
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="length of each wrk run")
    parser.add_argument("--backends", default="embedded,postgres", help="embedded, postgres or both")
    parser.add_argument(
        "--operations", default=",".join(OPERATIONS), help=f"a subset of {','.join(OPERATIONS)}"
    )
    args = parser.parse_args()
    args.operations = [op for op in args.operations.split(",") if op]
    if shutil.which("wrk") is None:
        raise SystemExit("bench_api needs wrk (a C load generator): apt-get install wrk")
    if not WALKS:
        raise SystemExit(f"no walk takes under {DATA}/mocap/walk/bandai2; set MOTIONMODEL_DATA_DIR")
    runs: list[Run] = []
    with tempfile.TemporaryDirectory(prefix="bench-api-") as tmp_name:
        tmp = Path(tmp_name)
        body = json.dumps({"pad": "x" * 2900})  # a GET motion answers about 3 kB of JSON
        runs += measure_trivial(tmp, body, args, "floor (before)")
        for backend in args.backends.split(","):
            key = f"bench-{secrets.token_hex(8)}"
            work = tmp / backend
            work.mkdir()
            database = postgres_database() if backend == "postgres" else nullcontext("")
            with database as url:
                env = embedded_env(work, free_port(), key)
                if backend == "postgres":
                    env = postgres_env(work, int(env["MOTIONMODEL_PORT"]), key, url)
                runs += measure_backend(backend, env, work, args)
        runs += measure_trivial(tmp, body, args, "floor (after)")
    report = {
        "cores": os.cpu_count(),
        "api_workers": API_WORKERS,
        "python": sys.version.split()[0],
        "seconds": args.seconds,
        "load_average_at_end": os.getloadavg(),
        "runs": [asdict(r) for r in runs],
    }
    lines = [
        f"bench_api: {os.cpu_count()} cores, {API_WORKERS} API processes, wrk over loopback, "
        f"{args.seconds:g} s a run, load average at the end {os.getloadavg()[0]:.1f}",
        *(format_run(r) for r in runs),
    ]
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "bench_api.json").write_text(json.dumps(report, indent=2) + "\n")
    (RESULTS / "bench_api.md").write_text("```\n" + "\n".join(lines) + "\n```\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
