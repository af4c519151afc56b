"""Figures of the walk and run models: explained-variance curves and a sweep of every knob.

Trains on ``walk/bandai2`` and ``run/bandai2`` and writes PNGs:

- ``variance_<action>.png``: cumulative explained variance of the geometry and timing PCA, with
  the 95% line and m, n marked;
- ``knob_<action>_<knob>.png``: the knob swept across its training range: asked against measured
  (``analysis.measurements.measure`` on a four-cycle chain), and side views of the pose at the
  unit's step split for five values;
- ``pelvis_<action>.png``: the pelvis's ground speed and acceleration per frame (finite
  differences of the written joint positions) of syntheses (the mean, a speed knob, a prior
  draw, steps to a point) beside a real take;
- ``warps_<action>.png``: the warp slopes of every training cycle (clip frames per reference
  frame over the cycle's mean rate), with the slope bounds;
- ``command_chain.png``: the chained command "walk to A, then wave with the right hand, then
  run to B, then bow" on the walk, run and action models (gestures, standing, start to walk):
  the pelvis path from above, coloured by segment, with the points and the joins, and a side
  view of each segment's key pose, with the quality figures at every join;
- ``command_turns.png``: the same for "walk to A, then wave for 3 seconds, then face B, then
  bow" with A behind the start: turning on the spot toward A, the wave's stroke cycles, the
  turn toward B; grey arrows show which way the pelvis faces every half second.

    python scripts/figures.py [--out benchmarks/results/figures] [--only models|command]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from motionmodel.analysis.measurements import measure
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.io.bvh import read_bvh
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.training import train_model

DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", Path(__file__).resolve().parents[2] / "shared" / "data"))
MEASURED = {
    "speed": "speed_mps",
    "stride": "stride_length_m",
    "cadence": "cadence_spm",
    "duration": None,
    "arm_swing": "arm_swing_deg",
    "turn": "turn_angle_deg",
    "root_height_range": "root_height_range_m",
}


def variance_figure(model: DeformableModel, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(6, 4))
    for sub, label, n in ((model.geometry, "geometry", model.m), (model.timing, "timing", model.n)):
        curve = np.cumsum(sub.variance_ratio)
        line = ax.plot(np.arange(1, len(curve) + 1), curve, marker=".", label=f"{label} ({n} at 95%)")[0]
        ax.axvline(n, color=line.get_color(), ls=":", lw=1)
    ax.axhline(0.95, color="grey", ls="--", lw=1)
    ax.set_xlabel("components")
    ax.set_ylabel("explained variance (cumulative)")
    ax.set_title(f"{model.action}: {model.info.get('units', '?')} cycles")
    ax.set_xlim(0, min(40, len(model.geometry.variance_ratio)) + 1)
    ax.set_ylim(0.0, 1.02)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _chain_value(model: DeformableModel, knob: str, value: float) -> tuple[float, np.ndarray]:
    """Measured value of a four-cycle chain at the knob value, and the split-frame pose (J, 3)."""
    result = generate(model, knobs={knob: value}, cycles=4, allow_unnatural=True)
    motion = result.motions[0]
    ms = measure(motion)
    field = MEASURED.get(knob)
    if knob == "duration":
        got = motion.duration / 4.0
    elif knob == "turn":
        got = ms.turn_angle_deg / 4.0
    else:
        got = float(getattr(ms, field)) if field else float("nan")
    cycle = round(model.warp(result.pieces[0].beta)[model.split_frame or 0])
    pos = forward_kinematics(motion[cycle : cycle + 1])[0]
    return got, pos - pos[motion.skeleton.pelvis] * np.array([1.0, 0.0, 1.0])


def knob_figure(model: DeformableModel, knob: str, path: Path) -> None:
    lo, hi = model.knob_set.training_range(knob)
    if knob == "turn":
        lo, hi = -45.0, 45.0
    values = np.linspace(lo, hi, 5)
    results = [_chain_value(model, knob, float(v)) for v in values]
    fig, (ax, ay) = plt.subplots(1, 2, figsize=(11, 4), gridspec_kw={"width_ratios": [1, 2]})
    ax.plot(values, [r[0] for r in results], "o-", label="measured")
    ax.plot(values, values, "k--", lw=1, label="asked")
    ax.set_xlabel(f"{knob} asked")
    ax.set_ylabel(f"{knob} measured" + (" (per cycle)" if knob in ("duration", "turn") else ""))
    r2 = model.knob_set.r2[model.knob_set.index(knob)]
    ax.set_title(f"{model.action}: {knob} (R^2 {r2:.2f})")
    ax.legend()
    skeleton = model.layout.characters[0].skeleton
    body = set(model.layout.characters[0].free_joints.tolist())
    for k, (value, (_, pose)) in enumerate(zip(values, results, strict=True)):
        shift = 1.2 * k
        for j, p in enumerate(skeleton.parents):
            if j in body:  # bones of the body only, not the fixed link above the pelvis
                ay.plot(
                    [pose[p, 2] + shift, pose[j, 2] + shift], [pose[p, 1], pose[j, 1]], color=f"C{k}", lw=1.5
                )
        ay.text(shift, -0.1, f"{value:.3g}", ha="center", fontsize=8)
    ay.set_aspect("equal")
    ay.set_axis_off()
    ay.set_title("side view at the step split (forward to the right)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _pelvis_curves(motion: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time (s), ground speed (m/s) and acceleration magnitude (m/s2) of the pelvis."""
    from motionmodel.core.motion import Motion

    assert isinstance(motion, Motion)
    p = forward_kinematics(motion)[:, motion.skeleton.pelvis]
    speed = np.linalg.norm(np.diff(p[:, [0, 2]], axis=0), axis=1) * motion.fps
    acc = np.linalg.norm(p[2:] - 2 * p[1:-1] + p[:-2], axis=1) * motion.fps**2
    return np.arange(len(speed)) / motion.fps, speed, acc


def pelvis_figure(model: DeformableModel, real: object, path: Path) -> None:
    fast = 1.0 if model.action == "walk" else 3.0
    runs = {
        f"real take ({getattr(real, 'name', '')})": real,
        "mean, 4 cycles": generate(model, cycles=4).motions[0],
        f"speed={fast:g}, 4 cycles": generate(model, knobs={"speed": fast}, cycles=4).motions[0],
        "prior draw (seed 3), 4 cycles": generate(
            model, rng=np.random.default_rng(3), cycles=4, allow_unnatural=True
        ).motions[0],
    }
    if model.action == "walk":
        runs["8 steps to (1, 4.5)"] = generate(model, steps=8, to=(1.0, 4.5), allow_unnatural=True).motions[0]
    fig, (ax, ay) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for k, (label, motion) in enumerate(runs.items()):
        t, speed, acc = _pelvis_curves(motion)
        keep = t <= 4.5
        style = {"color": "k", "lw": 2.0} if k == 0 else {"lw": 1.2}
        ax.plot(t[keep], speed[keep], label=label, **style)
        ay.plot(t[1:][keep[1:]], acc[keep[1:]], **style)
    ax.set_ylabel("pelvis ground speed (m/s)")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(f"{model.action}: pelvis per frame, synthesis beside a real take (first 4.5 s)")
    ay.set_ylabel("pelvis acceleration (m/s2)")
    ay.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def warps_figure(clips: list, action: str, path: Path) -> None:
    from motionmodel.model.alignment import align_units
    from motionmodel.model.encoding import PoseLayout, SceneLayout
    from motionmodel.model.training import collect_units
    from motionmodel.model.warps import SLOPE_RANGE

    units = collect_units(clips, action)
    layout = SceneLayout((PoseLayout.from_motions([u.motions[0] for u in units]),))
    warps = align_units(units, layout).warps
    slopes = np.diff(warps, axis=1)
    rel = slopes / (warps[:, -1:] / (warps.shape[1] - 1))
    fig, ax = plt.subplots(figsize=(8, 4))
    x = np.arange(rel.shape[1]) + 0.5
    ax.plot(x, rel.T, color="C0", alpha=0.15, lw=0.8)
    ax.plot(x, np.median(rel, axis=0), color="k", lw=2, label="median")
    for bound in SLOPE_RANGE:
        ax.axhline(bound, color="grey", ls="--", lw=1)
    ax.set_xlabel("reference frame")
    ax.set_ylabel("warp slope / the cycle's mean rate")
    ax.set_title(f"{action}: warp slopes of {len(units)} training cycles (bounds dashed)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


CHAIN_SCRIPT = "walk to A, then wave with the right hand, then run to B, then bow"
CHAIN_POINTS = {"A": (0.0, 3.0), "B": (4.0, 9.0)}
ACTION_TAKES = {
    "wave_right": "misc/wave/dataset-2_wave-right-hand_*.bvh",
    "bow": "misc/bow/*.bvh",
    "stand": "misc/[bgcs]*/dataset-1_*.bvh",
    "walk_start": "walk/bandai2/dataset-2_walk_normal_*.bvh",
    "turn_left": "misc/guide/dataset-1_guide_*.bvh",
    "turn_right": "misc/guide/dataset-1_guide_*.bvh",
}
TURN_SCRIPT = "walk to A, then wave for 3 seconds, then face B, then bow"
TURN_POINTS = {"A": (0.5, -2.5), "B": (3.0, -2.0)}
SEGMENT_COLOURS = ("tab:blue", "tab:orange", "tab:red", "tab:green", "tab:purple", "tab:brown")


def _key_frame(motion: object, lo: int, hi: int, action: str) -> int:
    """The segment's key pose: a gesture's semantic keyframe (the hand highest, the bow deepest),
    a gait's middle frame."""
    from motionmodel.analysis.semantic_keyframes import semantic_keyframes

    if action in ("wave", "bow"):
        piece = motion[lo : hi + 1]  # type: ignore[index]
        keys = [k for k in semantic_keyframes(piece, action) if k.label in ("hand_highest", "bow_deepest")]
        if keys:
            return lo + max(keys, key=lambda k: k.end - k.start).frame
    return (lo + hi) // 2


FACING_ARROW_M = 0.35
"""Facing arrows' length on the top view, metres (a short stride)."""


def command_figure(path: Path, script: str = CHAIN_SCRIPT, points: dict | None = None) -> None:
    """A chained command's top view and key poses (see the module docstring)."""
    from motionmodel.model.actions import train_action
    from motionmodel.render.figures import SIDE, figure_of
    from motionmodel.semantics import parse
    from motionmodel.semantics.planner import ModelSet, plan_motion

    models = []
    for action in ("walk", "run"):
        clips = [read_bvh(f) for f in sorted((DATA / "mocap" / action / "bandai2").glob("*.bvh"))]
        models.append(train_model(clips, action=action))
    for name, pattern in ACTION_TAKES.items():
        models.append(train_action([read_bvh(f) for f in sorted((DATA / "mocap").glob(pattern))], name))
    model_set = ModelSet.of(models)
    points = CHAIN_POINTS if points is None else points
    plan = parse(script, actions=model_set.playable, points=points)
    (character,) = plan_motion(plan, model_set, points=points).characters
    motion = character.motion
    stick = figure_of(motion)
    root = stick.root
    n = len(character.timeline)
    fig = plt.figure(figsize=(4 * n, 9))
    grid = fig.add_gridspec(2, n, height_ratios=(1.3, 1.0))
    top = fig.add_subplot(grid[0, :])
    for k, entry in enumerate(character.timeline):
        colour = SEGMENT_COLOURS[k % len(SEGMENT_COLOURS)]
        lo, hi = entry.start_frame, entry.end_frame
        top.plot(
            root[lo : hi + 1, 0], root[lo : hi + 1, 2], color=colour, lw=2, label=f"{k + 1}. {entry.label}"
        )
        key = _key_frame(motion, lo, hi, entry.action)
        top.plot(root[key, 0], root[key, 2], "o", color=colour, ms=6)
        ax = fig.add_subplot(grid[1, k])
        pts = stick.points[key]
        for (a, b), side in zip(stick.segments, stick.sides, strict=True):
            shade = {1: 0.45, 0: 0.0, -1: -0.3}[int(side)]
            ax.plot(
                [pts[a] @ np.asarray(SIDE.right), pts[b] @ np.asarray(SIDE.right)],
                [pts[a, 1], pts[b, 1]],
                color=colour,
                alpha=1.0 if shade <= 0 else 0.55,
                lw=2,
            )
        ax.axhline(0.0, color="grey", lw=1)
        ax.set_aspect("equal")
        centre = float((pts @ np.asarray(SIDE.right)).mean())
        ax.set_xlim(centre - 1.0, centre + 1.0)
        ax.set_ylim(-0.05, 1.9)
        ax.set_title(f"{k + 1}. {entry.label}\nframe {key} (of {lo}-{hi}), side view (z, y)", fontsize=9)
        ax.set_xlabel("z (m)")
    # Joins are numbered on the path and described in one box, so labels of joins at one place
    # (before and after a wave) neither stack nor run into the legend.
    join_lines = []
    for i, j in enumerate(character.joins):
        q = j.quality
        top.plot(root[j.frame, 0], root[j.frame, 2], "kx", ms=9)
        top.annotate(
            f"J{i + 1}",
            (root[j.frame, 0], root[j.frame, 2]),
            fontsize=8,
            xytext=(5, 5 + 9 * (i % 2)),
            textcoords="offset points",
        )
        if q is not None:
            join_lines.append(
                f"J{i + 1}. {j.before} -> {j.after}: pelvis {q.pelvis_accel_ratio:.2f}x, "
                f"joints {q.joint_accel_ratio:.2f}x, skating {q.skating:.1%}"
            )
    if join_lines:  # beside the view, under the legend: never over the path
        top.text(
            1.02, 0.0, "\n".join(join_lines), transform=top.transAxes, ha="left", va="bottom", fontsize=7
        )
    # Which way the pelvis faces, every half second: turns on the spot show as fanned arrows.
    from motionmodel.core import ops
    from motionmodel.core.rotations import heading_angles

    _, quat = ops.pelvis_transforms(motion)
    yaw = heading_angles(quat, model_set["walk"].layout.characters[0].forward_axis)
    every = max(1, round(0.5 * motion.fps))
    top.quiver(
        root[::every, 0],
        root[::every, 2],
        np.sin(yaw[::every]),
        np.cos(yaw[::every]),
        color="grey",
        alpha=0.6,
        angles="xy",
        scale_units="xy",
        scale=1 / FACING_ARROW_M,
        width=0.003,
    )
    for name, (x, z) in points.items():
        top.plot(x, z, "k*", ms=14)
        top.annotate(name, (x, z), fontsize=12, xytext=(8, 4), textcoords="offset points")
    top.plot(root[0, 0], root[0, 2], "ks", ms=8)
    top.annotate("start", (root[0, 0], root[0, 2]), fontsize=9, xytext=(8, -4), textcoords="offset points")
    top.set_aspect("equal")
    top.set_xlabel("x (m)")
    top.set_ylabel("z (m)")
    top.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    top.set_title(f"top view: {script!r}; x = joins (join window acceleration p99 / takes'); arrows: facing")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--out",
        default="benchmarks/results/figures",
        help="folder for the PNGs (default benchmarks/results/figures)",
    )
    parser.add_argument("--only", choices=("models", "command"), help="only these figures (default all)")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.only in (None, "command"):
        command_figure(out / "command_chain.png")
        print(f"command: wrote {out}/command_chain.png")
        command_figure(out / "command_turns.png", TURN_SCRIPT, TURN_POINTS)
        print(f"command: wrote {out}/command_turns.png")
    if args.only == "command":
        return 0
    for action in ("walk", "run"):
        clips = [read_bvh(f) for f in sorted((DATA / "mocap" / action / "bandai2").glob("*.bvh"))]
        model = train_model(clips, action=action)
        variance_figure(model, out / f"variance_{action}.png")
        real = next(c for c in clips if f"_{action}_normal_001" in c.name)
        pelvis_figure(model, real, out / f"pelvis_{action}.png")
        warps_figure(clips, action, out / f"warps_{action}.png")
        for knob in model.knob_set.names:
            knob_figure(model, knob, out / f"knob_{action}_{knob}.png")
        print(
            f"{action}: wrote {out}/variance_{action}.png, pelvis_{action}.png, warps_{action}.png and "
            f"{len(model.knob_set.names)} knob sweeps"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
