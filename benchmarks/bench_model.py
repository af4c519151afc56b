"""The deformable motion model: training time per stage, synthesis and constraint-solve latency,
reconstruction error beside DFKI's morphablegraphs, and how natural the synthesis is beside the
same model with linear time normalisation.

Peer: DFKI morphablegraphs (Motion Graphs++ style functional PCA on B-splines plus a GMM) was
measured on this machine on 16 cycles cut from ``walk/bandai2`` normal walks (two per take):
train 2.2-4.0 s, one sample 2.7-3.8 ms, 1.08 cm mean joint position error on its own training
clips (root-relative, 95% variance, 7-10 spatial components); 14 cycles of 7 styles 1.52 cm.
It is not on PyPI and its time-warp model needs a proprietary library, so it is not re-run here;
its figures are set beside ours. Re-run in this process as the in-run peer: the same PCA with the
cycles linearly time-normalised instead of DTW-aligned (what functional PCA without a warp
model does), scored the same way.

Runs on one core (BLAS threads pinned to 1 before numpy loads).

    python benchmarks/bench_model.py [--repeat N] [--requests N]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import uuid  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402
from functools import partial  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

from motionmodel.core.motion import Motion  # noqa: E402
from motionmodel.errors import ModelError  # noqa: E402
from motionmodel.io.bvh import read_bvh  # noqa: E402
from motionmodel.model.alignment import sample_rows  # noqa: E402
from motionmodel.model.constraints import Constraints, solve, suggested_cycles  # noqa: E402
from motionmodel.model.deformable import DeformableModel  # noqa: E402
from motionmodel.model.evaluation import error_report, root_relative_positions  # noqa: E402
from motionmodel.model.generate import generate  # noqa: E402
from motionmodel.model.pca import PCA  # noqa: E402
from motionmodel.model.storage import model_from_bytes, model_to_bytes  # noqa: E402
from motionmodel.model.synthesis import Piece, synthesize_chain  # noqa: E402
from motionmodel.model.training import collect_units, mirrored, train_units  # noqa: E402
from motionmodel.model.units import MotionUnit  # noqa: E402

DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", Path(__file__).resolve().parents[2] / "shared" / "data"))
RESULTS = Path(__file__).resolve().parent / "results"
PEER_TRAIN_S = (2.2, 4.0)
PEER_SAMPLE_MS = (2.7, 3.8)
PEER: dict[str, Any] = {
    "name": "DFKI morphablegraphs (reported, not re-run)",
    "train_s": list(PEER_TRAIN_S),
    "sample_ms": list(PEER_SAMPLE_MS),
    "train_error_16_cm": 1.08,
    "train_error_14_styles_cm": 1.52,
    "spatial_components": [7, 10],
}
SYNTH_CYCLES = (1, 2, 4, 8)
"""Chain lengths timed for in-process synthesis (the target is per cycle at every count)."""
STYLES = ("active", "elderly", "exhausted", "feminine", "masculine", "normal", "youthful")


def _median_ms(fn: Callable[[], object], repeat: int) -> float:
    fn()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1000.0 * statistics.median(times)


def _clips(folder: str) -> list[Motion]:
    return [read_bvh(f) for f in sorted((DATA / "mocap" / folder).glob("*.bvh"))]


def _two_per_take(
    units: Sequence[MotionUnit], match: Callable[[str], bool], per_take: int = 2
) -> list[MotionUnit]:
    out: list[MotionUnit] = []
    for take in sorted({u.source for u in units if match(u.source)}):
        out += [u for u in units if u.source == take][1 : 1 + per_take]
    return out


def _is_take(marker: str, source: str) -> bool:
    return marker in source


def _linear_baseline(units: Sequence[MotionUnit], variance: float) -> dict[str, float]:
    """Training-set and leave-one-take-out error of PCA on linearly time-normalised cycles."""
    model = train_units(units, variance=1.0, knobs=False)
    layout, n_ref = model.layout, model.n_ref
    w = np.tile(layout.weights, n_ref)
    shapes = []
    for u in units:
        poses = layout.encode(u.motions)
        shapes.append(sample_rows(poses, np.linspace(0.0, len(poses) - 1.0, n_ref)))
    X = np.stack(shapes).reshape(len(units), -1) * w
    zero = (np.zeros(2), 0.0)

    def error(rows: np.ndarray, pca: PCA) -> float:
        rebuilt = pca.inverse_transform(pca.transform(rows))
        errs = []
        for a, b in zip(rows, rebuilt, strict=True):
            ma = layout.decode((a / w).reshape(n_ref, -1), *zero, model.fps)
            mb = layout.decode((b / w).reshape(n_ref, -1), *zero, model.fps)
            errs.append(
                np.linalg.norm(
                    root_relative_positions(model, ma) - root_relative_positions(model, mb), axis=-1
                ).mean()
            )
        return 100.0 * float(np.mean(errs))

    full = PCA(variance).fit(X)
    out = {"train_at_m_cm": error(X, full), "m": float(full.n_components_)}
    sources = np.array([u.source for u in units])
    held = []
    for take in sorted(set(sources)):
        pca = PCA(variance).fit(X[sources != take])
        held += [error(X[sources == take], pca)] * int(np.sum(sources == take))
    out["loto_at_m_cm"] = float(np.mean(held))
    return out


def bench_training(walk: list[Motion], run: list[Motion]) -> dict[str, Any]:
    """Per-stage training time on 100+ cycles: all walk and run cycles, mirrored."""
    out: dict[str, Any] = {}
    for action, clips in (("walk", walk), ("run", run)):
        data = clips + mirrored(clips)
        t = time.perf_counter()
        units = collect_units(data, action)
        cut = time.perf_counter() - t
        t = time.perf_counter()
        model = train_units(units, action=action)
        total = time.perf_counter() - t
        out[action] = {
            "cycles": len(units),
            "clips": len(data),
            "stages_s": {"units": cut, **model.info["timings_s"]},
            "total_s": cut + total,
            "m": model.m,
            "n": model.n,
        }
    # Exactly 100 cycles (walk, mirrored), the target's size.
    units = collect_units(walk + mirrored(walk), "walk")[:100]
    t = time.perf_counter()
    model = train_units(units, action="walk")
    out["walk_100"] = {"cycles": 100, "total_s": time.perf_counter() - t, "stages_s": model.info["timings_s"]}
    return out


def bench_synthesis(model: DeformableModel, repeat: int) -> dict[str, Any]:
    rng = np.random.default_rng(0)
    a, b = model.sample(rng)
    out: dict[str, Any] = {}
    # Sub-millisecond calls: many more repeats than the slow stages, so the median is steady.
    fast_repeat = max(repeat, 300)
    for cycles in SYNTH_CYCLES:
        pieces = [Piece(a, b)] * cycles
        with_feet = _median_ms(partial(synthesize_chain, model, pieces), fast_repeat)
        raw = _median_ms(partial(synthesize_chain, model, pieces, clean_feet=False), fast_repeat)
        out[f"{cycles}_cycles"] = {
            "ms": with_feet,
            "ms_per_cycle": with_feet / cycles,
            "ms_without_foot_cleanup": raw,
        }
    out["prior_sample_and_one_cycle_ms"] = _median_ms(lambda: generate(model, rng=rng, cycles=1), repeat)
    out["knob_request_one_cycle_ms"] = _median_ms(
        lambda: generate(model, knobs={"speed": 1.2}, cycles=1), repeat
    )
    data = model_to_bytes(model)
    out["model_bytes"] = len(data)
    out["model_load_ms"] = _median_ms(lambda: model_from_bytes(data), repeat)
    return out


def bench_constraints(model: DeformableModel) -> dict[str, Any]:
    rng = np.random.default_rng(1)
    times, errors, cycles = [], [], []
    for bearing in range(0, 360, 30):
        d = 3.0 + 5.0 * rng.random()
        target = (d * math.sin(math.radians(bearing)), d * math.cos(math.radians(bearing)))
        n = suggested_cycles(model, target)
        solve(model, ["cycle"] * n, Constraints(end_position=target))  # warm
        t = time.perf_counter()
        sol = solve(model, ["cycle"] * n, Constraints(end_position=target))
        times.append(1000.0 * (time.perf_counter() - t))
        errors.append(sol.errors["end_position_m"])
        cycles.append(n)
    return {
        "targets": len(times),
        "cycles": cycles,
        "solve_ms_median": statistics.median(times),
        "solve_ms_max": max(times),
        "end_error_cm_max": 100.0 * max(errors),
    }


def _naturalness_cases(model: DeformableModel) -> dict[str, dict[str, Any]]:
    sweep = (0.8, 1.0, 1.2, 1.4) if model.action == "walk" else (2.5, 3.0, 3.5)
    cases: dict[str, dict[str, Any]] = {"mean": {"cycles": 4}}
    cases.update({f"speed={v:g}": {"knobs": {"speed": v}, "cycles": 4} for v in sweep})
    cases.update({f"draw {s}": {"rng": np.random.default_rng(s), "cycles": 4} for s in range(20)})
    if model.action == "walk":
        for steps in (2, 4, 6, 8, 10):
            d = 0.62 * steps
            angle = math.radians(60.0 if steps >= 5 else 30.0)
            cases[f"{steps} steps to a point"] = {
                "steps": steps,
                "to": (d * math.sin(angle), d * math.cos(angle)),
            }
    return cases


def _naturalness_of(model: DeformableModel) -> dict[str, Any]:
    rows: dict[str, dict[str, Any]] = {}
    for name, kwargs in _naturalness_cases(model).items():
        try:
            result = generate(model, allow_unnatural=True, **kwargs)
        except ModelError as exc:
            rows[name] = {"refused": str(exc)}
            continue
        q = result.quality
        assert q is not None
        rows[name] = {
            "natural": q.natural,
            "pelvis_to_median": q.pelvis_accel_ratio_to_median,
            "joints_to_median": q.joint_accel_ratio_to_median,
            "pelvis_to_speed_matched": q.pelvis_accel_ratio,
            "joints_to_speed_matched": q.joint_accel_ratio,
            "skating": q.skating,
            "speed_mps": q.speed_mps,
        }
    done = [r for r in rows.values() if "natural" in r]
    return {
        "cases": rows,
        "natural": sum(bool(r["natural"]) for r in done),
        "judged": len(done),
        "max_pelvis_to_median": max(r["pelvis_to_median"] for r in done),
        "max_joints_to_median": max(r["joints_to_median"] for r in done),
        "median_pelvis_to_median": statistics.median(r["pelvis_to_median"] for r in done),
        "median_joints_to_median": statistics.median(r["joints_to_median"] for r in done),
        "max_skating": max(r["skating"] for r in done),
    }


def bench_naturalness(walk: list[Motion], run: list[Motion], repeat: int) -> dict[str, Any]:
    """Issue 10's measures on ours and on the in-run peer (the same PCA, linear time
    normalisation instead of DTW), every output judged by the same quality report; and the
    report's own cost beside the synthesis it judges (alternating, one process)."""
    out: dict[str, Any] = {}
    for action, clips in (("walk", walk), ("run", run)):
        units = collect_units(clips, action)
        ours = train_units(units, action=action, takes=clips)
        peer = train_units(units, action=action, takes=clips, linear_time=True)
        out[action] = {"ours": _naturalness_of(ours), "linear_time_peer": _naturalness_of(peer)}
        if action == "walk":
            from motionmodel.analysis.quality import quality_report

            reference = ours.quality_reference
            assert reference is not None
            a, b = ours.split(np.zeros(ours.n_parameters))
            costs = {}
            for cycles in (1, 4):
                pieces = [Piece(a, b)] * cycles
                motions = synthesize_chain(ours, pieces)
                synth_ms, report_ms = _alternating_ms(
                    partial(synthesize_chain, ours, pieces),
                    partial(quality_report, motions, reference),
                    repeat,
                )
                costs[f"{cycles}_cycles"] = {
                    "synthesis_ms": synth_ms,
                    "report_ms": report_ms,
                    "report_ms_per_cycle": report_ms / cycles,
                }
            out["report_cost"] = costs
    return out


def _alternating_ms(a: Callable[[], object], b: Callable[[], object], repeat: int) -> tuple[float, float]:
    """Medians (ms) of two calls timed alternately, so a slow spell of the machine hits both."""
    ta, tb = [], []
    for _ in range(max(repeat, 100)):
        t = time.perf_counter()
        a()
        ta.append(time.perf_counter() - t)
        t = time.perf_counter()
        b()
        tb.append(time.perf_counter() - t)
    return 1000.0 * statistics.median(ta), 1000.0 * statistics.median(tb)


def bench_peer_sets(walk_units: list[MotionUnit], repeat: int) -> dict[str, Any]:
    """Our figures the way the peer was scored, on its two sets, and the linear baseline."""
    sets = {
        "16_normal": _two_per_take(walk_units, lambda s: "_walk_normal_" in s),
        "14_styles": [
            u for style in STYLES for u in _two_per_take(walk_units, partial(_is_take, f"_walk_{style}_001"))
        ],
    }
    out: dict[str, Any] = {}
    for name, units in sets.items():
        t = time.perf_counter()
        model = train_units(units, variance=0.95)
        train_s = time.perf_counter() - t
        rng = np.random.default_rng(0)
        report = error_report(units, variance=0.95)
        out[name] = {
            "cycles": len(units),
            "takes": report["takes"],
            "train_s": train_s,
            "sample_ms": _median_ms(partial(generate, model, rng=rng, cycles=1), repeat),
            "m": report["m"],
            "n": report["n"],
            "errors_cm": {"train": report["train"], "leave_one_take_out": report["leave_one_take_out"]},
            "linear_time_baseline": _linear_baseline(units, 0.95),
        }
    return out


def bench_http(n_requests: int) -> dict[str, Any]:
    """POST /v1/models/{id}/synthesize over loopback with a warm cache: a uvicorn subprocess in
    the embedded configuration (as ``bench_api``), the model trained by running its queued job
    here against the same database and blob folder."""
    import secrets
    import tempfile

    import httpx
    from bench_api import embedded_env, free_port, serve

    from motionstore.blobs import blob_store_from_url
    from motionstore.db import make_engine, make_sessionmaker
    from motionworker.pipelines import train_model
    from motionworker.runner import run_job

    takes = sorted((DATA / "mocap" / "walk" / "bandai2").glob("dataset-2_walk_normal_00*.bvh"))
    key = f"bench-{secrets.token_hex(8)}"
    with tempfile.TemporaryDirectory(prefix="bench-model-") as tmp:
        port = free_port()
        env = embedded_env(tmp, port, key)
        headers = {"Authorization": f"Bearer {key}"}
        with (
            serve([sys.executable, "-m", "motionapi"], env, port) as base,
            httpx.Client(base_url=base) as client,
        ):
            for path in takes:
                r = client.post(
                    "/v1/motions",
                    headers=headers,
                    files={"file": (path.name, path.read_bytes(), "application/octet-stream")},
                    data={"labels": ["walk"]},
                )
                r.raise_for_status()
            job = client.post("/v1/models", headers=headers, json={"label": "walk"}).json()
            engine = make_engine(env["MOTIONMODEL_DATABASE_URL"])
            outcome = run_job(
                uuid.UUID(job["id"]),
                train_model.run,
                sessions=make_sessionmaker(engine),
                blobs=blob_store_from_url(env["MOTIONMODEL_BLOB_STORE"], engine=engine),
            )
            engine.dispose()
            model_id = client.get(f"/v1/jobs/{job['id']}", headers=headers).json()["result"]["model_id"]
            url = f"/v1/models/{model_id}/synthesize"
            body = {"knobs": {"speed": 1.1}, "cycles": 1}
            client.post(url, headers=headers, json=body).raise_for_status()  # fills the cache
            times = []
            for _ in range(n_requests):
                t = time.perf_counter()
                client.post(url, headers=headers, json=body).raise_for_status()
                times.append(1000.0 * (time.perf_counter() - t))
    times.sort()
    return {
        "training_job": outcome,
        "requests": n_requests,
        "p50_ms": times[len(times) // 2],
        "p95_ms": times[int(0.95 * (len(times) - 1))],
        "body": body,
    }


def _markdown(result: dict[str, Any]) -> str:
    tr, sy, co, ps = result["training"], result["synthesis"], result["constraints"], result["peer_sets"]
    lines = [
        "# bench_model",
        "",
        "One core. Medians. Peer figures are DFKI morphablegraphs' as measured here before (not re-run).",
        "",
        "| what | ours | target / peer |",
        "|---|---|---|",
    ]
    for action in ("walk", "run"):
        t = tr[action]
        stages = ", ".join(f"{k} {v:.2f}" for k, v in t["stages_s"].items())
        lines.append(
            f"| train {action}, {t['cycles']} cycles (mirrored) | {t['total_s']:.2f} s ({stages}) "
            "| 100 cycles < 10 s |"
        )
    lines.append(f"| train walk, 100 cycles | {tr['walk_100']['total_s']:.2f} s | < 10 s |")
    for k in (f"{c}_cycles" for c in SYNTH_CYCLES):
        s = sy[k]
        lines.append(
            f"| synthesis {k.replace('_', ' ')} | {s['ms']:.2f} ms ({s['ms_per_cycle']:.2f} ms/cycle; "
            f"{s['ms_without_foot_cleanup']:.2f} ms without foot clean-up) | < 1 ms per cycle |"
        )
    lines.append(
        f"| constraint solve, end point 3-8 m | median {co['solve_ms_median']:.1f} ms, "
        f"max {co['solve_ms_max']:.1f} ms, "
        f"end error max {co['end_error_cm_max']:.3f} cm | < 100 ms |"
    )
    lines.append(
        f"| model file | {sy['model_bytes'] / 1024:.0f} KiB, loads in {sy['model_load_ms']:.2f} ms | ms |"
    )
    http = result.get("http")
    if http:
        lines.append(
            f"| POST /v1/models/{{id}}/synthesize, warm cache, one cycle, speed knob, {http['requests']} "
            f"requests | p50 {http['p50_ms']:.1f} ms, p95 {http['p95_ms']:.1f} ms | p50 < 20 ms |"
        )
    for name, peer_err in (
        ("16_normal", PEER["train_error_16_cm"]),
        ("14_styles", PEER["train_error_14_styles_cm"]),
    ):
        p = ps[name]
        e = p["errors_cm"]
        base = p["linear_time_baseline"]
        lines.append(
            f"| {p['cycles']} cycles ({name}): train {p['train_s']:.2f} s, sample {p['sample_ms']:.2f} ms, "
            f"m={p['m']}, n={p['n']} | training-set {e['train']['at_m']['aligned_cm']:.2f} cm at m "
            f"(0 with all); leave-one-take-out {e['leave_one_take_out']['at_m']['aligned_cm']:.2f} cm at m, "
            f"{e['leave_one_take_out']['all']['aligned_cm']:.2f} cm with all "
            f"| DFKI {peer_err} cm training-set "
            f"(train 2.2-4.0 s, sample 2.7-3.8 ms); linear-time PCA here {base['train_at_m_cm']:.2f} cm "
            f"training-set, {base['loto_at_m_cm']:.2f} cm leave-one-take-out (m={base['m']:.0f}) |"
        )
    nat = result.get("naturalness")
    if nat:
        lines += [
            "",
            "Naturalness (issue 10): acceleration p99 as a ratio to the median of the training takes, "
            "over the mean, a speed sweep, 20 prior draws and steps to points; every output judged by "
            "analysis.quality. Peer: the same PCA with linear time normalisation, in this run.",
            "",
            "| model | natural | pelvis p99 / median (median, max) | joints p99 / median (median, max) "
            "| skating max |",
            "|---|---|---|---|---|",
        ]
        for action in ("walk", "run"):
            for who in ("ours", "linear_time_peer"):
                n = nat[action][who]
                lines.append(
                    f"| {action}, {who} | {n['natural']} of {n['judged']} "
                    f"| {n['median_pelvis_to_median']:.2f}, "
                    f"{n['max_pelvis_to_median']:.2f} | {n['median_joints_to_median']:.2f}, "
                    f"{n['max_joints_to_median']:.2f} | {n['max_skating']:.3f} |"
                )
        for k, c in nat["report_cost"].items():
            lines.append(
                f"- quality report, {k.replace('_', ' ')}: {c['report_ms']:.3f} ms "
                f"({c['report_ms_per_cycle']:.3f} ms per cycle; target < 0.2) beside synthesis "
                f"{c['synthesis_ms']:.3f} ms"
            )
    lines += ["", "Ratios (ours / peer; below 1 is better for us):", ""]
    for name, key in (("16_normal", "train_error_16_cm"), ("14_styles", "train_error_14_styles_cm")):
        p = ps[name]
        e, base = p["errors_cm"], p["linear_time_baseline"]
        lines.append(
            f"- {name}: training-set error vs DFKI {e['train']['at_m']['aligned_cm'] / PEER[key]:.2f}; "
            f"train time vs DFKI (midpoint) {p['train_s'] / statistics.mean(PEER_TRAIN_S):.3f}; "
            f"one sample vs DFKI (midpoint) {p['sample_ms'] / statistics.mean(PEER_SAMPLE_MS):.2f}; "
            "vs linear-time PCA: training-set "
            f"{e['train']['at_m']['aligned_cm'] / base['train_at_m_cm']:.2f}, "
            f"leave-one-take-out {e['leave_one_take_out']['at_m']['aligned_cm'] / base['loto_at_m_cm']:.2f}"
        )
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=30)
    parser.add_argument("--requests", type=int, default=200, help="HTTP synthesis requests")
    parser.add_argument("--only", choices=("naturalness",), help="run one part (the others are skipped)")
    args = parser.parse_args(argv)
    walk, run = _clips("walk/bandai2"), _clips("run/bandai2")
    if args.only == "loto":
        # Issue 10: leave-one-take-out error at m on the straight walks of walk/bandai2 (one
        # retraining per take; 30-40 minutes on a loaded 2-core machine).
        straight = [c for c in walk if "_walk_" in c.name and "turn" not in c.name]
        report = error_report(collect_units(straight, "walk"), variance=0.95)
        print(json.dumps(report, indent=1, default=float))
        return 0
    if args.only == "naturalness":
        nat = bench_naturalness(walk, run, args.repeat)
        RESULTS.mkdir(exist_ok=True)
        (RESULTS / "bench_model_naturalness.json").write_text(json.dumps(nat, indent=2, default=float))
        print(
            json.dumps(
                {
                    a: {w: {k: v for k, v in n.items() if k != "cases"} for w, n in nat[a].items()}
                    for a in ("walk", "run")
                },
                indent=1,
                default=float,
            )
        )
        print(json.dumps(nat["report_cost"], indent=1))
        return 0
    training = bench_training(walk, run)
    walk_units = collect_units(walk, "walk")
    model = train_units(walk_units, action="walk")
    result = {
        "peer": PEER,
        "training": training,
        "synthesis": bench_synthesis(model, args.repeat),
        "constraints": bench_constraints(model),
        "peer_sets": bench_peer_sets(walk_units, args.repeat),
        "naturalness": bench_naturalness(walk, run, args.repeat),
        "http": bench_http(args.requests),
    }
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "bench_model.json").write_text(json.dumps(result, indent=2, default=float))
    md = _markdown(result)
    (RESULTS / "bench_model.md").write_text(md)
    print(md)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
