"""Export speed: GLB and BVH bytes of one long clip and of a 20-character scene, beside peers.

GLB: motionmodel's writer against the same file built with pygltflib 1.16 (its object model
and ``save_to_bytes``; the arrays, box mesh included, are computed the same way for both, so
the difference is the glTF assembly; the peer leaves out materials, extras and quaternion
renormalisation, so it does slightly less). BVH: motionmodel's ``format_bvh`` against pybvh 0.9
and bvhio 1.5.4 writing the same clip to a file (each from its own loaded structure).

Cases: CMU 01_01 (2752 frames x 31 joints, 120 fps) alone, and a scene of 20 Bandai walkers
(22 joints, 195 frames) side by side. Target: under 50 ms for the single-clip GLB.

    python benchmarks/bench_export.py [--repeat N]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from motionmodel.core.motion import Motion, Scene
from motionmodel.io.bone_mesh import bone_mesh
from motionmodel.io.bvh import format_bvh, read_bvh
from motionmodel.io.bvh_zip import write_scene_bvh_zip
from motionmodel.io.glb_read import animation_times, read_glb, skin_world_positions
from motionmodel.io.gltf import glb_bytes

DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", Path(__file__).resolve().parents[2] / "shared" / "data"))
CLIP = DATA / "mocap/jump/cmu/01_01_cgspeed.bvh"
WALK = DATA / "mocap/walk/bandai1/dataset-1_walk_normal_001.bvh"
N_CHARACTERS = 20
RESULTS = Path(__file__).resolve().parent / "results"


def median_ms(*fns: Callable[[], Any], repeat: int) -> list[float]:
    """Median wall time of each function, in ms, running them in turn within every round.

    Taking turns spreads the load of a shared machine evenly over the contenders, so their
    ratio holds even when the absolute figures wander.
    """
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeat):
        for k, fn in enumerate(fns):
            start = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - start)
    return [statistics.median(t) * 1e3 for t in times]


@contextlib.contextmanager
def quiet() -> Any:
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        yield


def crowd(walk: Motion, n: int) -> Scene:
    """``n`` copies of a walk, 1 m apart across and 2 m apart along, each its own character.

    Moving the file root moves everything below it, the Bandai Hips included.
    """
    shifts = [np.array([k % 5, 0.0, 2.0 * (k // 5)]) for k in range(n)]
    return Scene.of(
        [walk.with_arrays(root_pos=walk.root_pos + s, name=f"walker_{k + 1}") for k, s in enumerate(shifts)]
    )


def pygltflib_glb(scene: Scene) -> bytes:
    """The same skinned, animated file as ``glb_bytes``, assembled with pygltflib objects."""
    import pygltflib as g

    blob = bytearray()
    doc = g.GLTF2(asset=g.Asset(version="2.0"), scene=0, scenes=[g.Scene(nodes=[])])

    def add(data: np.ndarray, kind: str, target: int | None = None, bounds: bool = False) -> int:
        raw = np.ascontiguousarray(data).tobytes()
        doc.bufferViews.append(
            g.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(raw), target=target)
        )
        blob.extend(raw + b"\0" * (-len(raw) % 4))
        flat = data.reshape(len(data), -1)
        ctype = {np.float32: g.FLOAT, np.uint8: g.UNSIGNED_BYTE, np.uint16: g.UNSIGNED_SHORT}[data.dtype.type]
        acc = g.Accessor(bufferView=len(doc.bufferViews) - 1, componentType=ctype, count=len(data), type=kind)
        if bounds:
            acc.min, acc.max = flat.min(axis=0).tolist(), flat.max(axis=0).tolist()
        doc.accessors.append(acc)
        return len(doc.accessors) - 1

    times = add((np.arange(scene.n_frames) / scene.fps).astype(np.float32), g.SCALAR, bounds=True)
    anim = g.Animation(name=scene.names[0], channels=[], samplers=[])
    for motion, name in zip(scene.motions, scene.names, strict=True):
        sk = motion.skeleton
        first = len(doc.nodes) + 1
        doc.nodes.append(g.Node(name=name, children=[first]))
        for j in range(sk.n_joints):
            kids = [first + c for c in sk.children(j)]
            doc.nodes.append(g.Node(name=sk.names[j], translation=sk.offsets[j].tolist(), children=kids))
        rest = sk.rest_positions()
        ibm = np.tile(np.eye(4, dtype=np.float32), (sk.n_joints, 1, 1))
        ibm[:, :3, 3] = -rest
        joints = list(range(first, first + sk.n_joints))
        doc.skins.append(
            g.Skin(
                name=name,
                joints=joints,
                skeleton=first - 1,
                inverseBindMatrices=add(ibm.transpose(0, 2, 1).copy(), g.MAT4),
            )
        )
        mesh = bone_mesh(sk, rest)
        jw = np.zeros((len(mesh.joints), 4), dtype=np.uint8)
        jw[:, 0] = mesh.joints
        w = np.zeros((len(mesh.joints), 4), dtype=np.float32)
        w[:, 0] = 1.0
        attrs = g.Attributes(
            POSITION=add(mesh.positions.astype(np.float32), g.VEC3, g.ARRAY_BUFFER, bounds=True),
            NORMAL=add(mesh.normals.astype(np.float32), g.VEC3, g.ARRAY_BUFFER),
            JOINTS_0=add(jw, g.VEC4, g.ARRAY_BUFFER),
            WEIGHTS_0=add(w, g.VEC4, g.ARRAY_BUFFER),
        )
        indices = add(mesh.triangles.reshape(-1).astype(np.uint16), g.SCALAR, g.ELEMENT_ARRAY_BUFFER)
        doc.meshes.append(
            g.Mesh(name=f"{name}/body", primitives=[g.Primitive(attributes=attrs, indices=indices)])
        )
        doc.nodes.append(g.Node(name=f"{name}/body", mesh=len(doc.meshes) - 1, skin=len(doc.skins) - 1))
        doc.scenes[0].nodes += [first - 1, len(doc.nodes) - 1]
        q = motion.rotations.astype(np.float32)
        tracks = [(j, "rotation", add(np.ascontiguousarray(q[:, j]), g.VEC4)) for j in range(sk.n_joints)]
        moving = {0: motion.root_pos, **motion.joint_translations}
        tracks += [(j, "translation", add(t.astype(np.float32), g.VEC3)) for j, t in moving.items()]
        for j, path, out in tracks:
            anim.samplers.append(g.AnimationSampler(input=times, output=out, interpolation="LINEAR"))
            anim.channels.append(
                g.AnimationChannel(
                    sampler=len(anim.samplers) - 1, target=g.AnimationChannelTarget(node=first + j, path=path)
                )
            )
    doc.animations.append(anim)
    doc.buffers.append(g.Buffer(byteLength=len(blob)))
    doc.set_binary_blob(bytes(blob))
    return b"".join(doc.save_to_bytes())


def check_glb(data: bytes, scene: Scene) -> str:
    """'correct' when every character's joints read back within 1 mm of forward kinematics."""
    from motionmodel.core.kinematics import forward_kinematics

    asset = read_glb(data)
    times = animation_times(asset)
    worst = max(
        float(np.abs(skin_world_positions(asset, times, skin=k) - forward_kinematics(m)).max())
        for k, m in enumerate(scene.motions)
    )
    return "correct" if worst < 1e-3 else f"off by {worst * 1e3:.1f} mm"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args(argv)
    import bvhio
    import pybvh

    clip = read_bvh(CLIP)
    single = Scene.of([clip], [clip.name])
    scene = crowd(read_bvh(WALK), N_CHARACTERS)
    rows: list[dict[str, Any]] = []
    tmp = Path(tempfile.mkdtemp())

    def row(case: str, fmt: str, library: str, ms: float, status: str, base: float | None) -> None:
        rows.append(
            {
                "case": case,
                "format": fmt,
                "library": library,
                "ms": ms,
                "status": status,
                "vs_motionmodel": None if base is None else ms / base,
            }
        )

    for case, source in (
        ("CMU 01_01, 2752 f x 31 j", single),
        (f"{N_CHARACTERS} Bandai walkers, 195 f x 22 j", scene),
    ):
        target: Motion | Scene = source.motions[0] if source.n_characters == 1 else source
        ours, peer = median_ms(partial(glb_bytes, target), partial(pygltflib_glb, source), repeat=args.repeat)
        row(case, "GLB", "motionmodel", ours, check_glb(glb_bytes(target), source), None)
        row(case, "GLB", "pygltflib 1.16.5", peer, check_glb(pygltflib_glb(source), source), ours)

    back = read_bvh(format_bvh(clip).encode())
    same = np.allclose(back.rotations, clip.rotations, atol=1e-5)
    with quiet():
        pb = pybvh.read_bvh_file(CLIP)
        bi = bvhio.readAsBvh(str(CLIP))
        ours_bvh, t_pybvh, t_bvhio = median_ms(
            partial(format_bvh, clip),
            partial(pybvh.write_bvh_file, pb, tmp / "pybvh.bvh"),
            partial(bvhio.writeBvh, str(tmp / "bvhio.bvh"), bi, percision=6),
            repeat=max(3, args.repeat // 3),
        )
    case = "CMU 01_01, 2752 f x 31 j"
    row(case, "BVH", "motionmodel (format_bvh)", ours_bvh, "re-reads equal" if same else "differs", None)
    row(case, "BVH", "pybvh 0.9 (write_bvh_file)", t_pybvh, "-", ours_bvh)
    row(case, "BVH", "bvhio 1.5.4 (writeBvh)", t_bvhio, "-", ours_bvh)
    (ours_zip,) = median_ms(partial(write_scene_bvh_zip, scene, io.BytesIO()), repeat=3)
    row(f"{N_CHARACTERS} Bandai walkers, 195 f x 22 j", "BVH zip", "motionmodel", ours_zip, "-", None)

    print(f"{'case':<34} {'format':<8} {'library':<28} {'median ms':>10} {'x ours':>7}  status")
    for r in rows:
        ratio = "" if r["vs_motionmodel"] is None else f"{r['vs_motionmodel']:.2f}"
        print(
            f"{r['case']:<34} {r['format']:<8} {r['library']:<28} {r['ms']:>10.2f} {ratio:>7}  {r['status']}"
        )
    single_glb = rows[0]["ms"]
    print(f"single-clip GLB: {single_glb:.1f} ms (target < 50 ms): {'met' if single_glb < 50 else 'NOT met'}")
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "bench_export.json").write_text(json.dumps({"cores": os.cpu_count(), "rows": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
