"""One versioned file per model: an uncompressed ``.npz`` of arrays plus a JSON header.

The header (array ``header``, UTF-8 JSON) holds the format name and version, the action, frame
rate, keyframes, skeletons' names and channels, knob names and training facts; every number
array is its own entry. Nothing is pickled, so loading reads a few hundred kilobytes and
takes milliseconds, and a file from an untrusted source cannot run code.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from typing import IO, Any

import numpy as np

from motionmodel.analysis.keyframes import Keyframe
from motionmodel.core.skeleton import EndSite, Skeleton
from motionmodel.errors import ModelError
from motionmodel.model.deformable import (
    FORMAT_VERSION,
    READABLE_VERSIONS,
    DeformableModel,
    FootPlan,
    Subspace,
)
from motionmodel.model.encoding import PoseLayout, SceneLayout
from motionmodel.model.knobs import KnobSet

FORMAT_NAME = "motionmodel.deformable"
_LAYOUT_ARRAYS = (
    "forward_axis",
    "free_joints",
    "pelvis_mean",
    "joint_means",
    "fixed_rotations",
    "fixed_root_pos",
    "weights",
)


def _skeleton_header(sk: Skeleton) -> dict[str, Any]:
    return {
        "names": list(sk.names),
        "channels": [list(c) for c in sk.channels],
        "pelvis": sk.pelvis,
        "unit": sk.unit,
        "metres_per_unit": sk.metres_per_unit,
        "position_mode": sk.position_mode,
    }


def model_to_bytes(model: DeformableModel) -> bytes:
    """The model as the bytes of one ``.npz`` file (see ``save_model``)."""
    arrays: dict[str, np.ndarray] = {}
    characters = []
    for k, c in enumerate(model.layout.characters):
        sk = c.skeleton
        arrays[f"c{k}_parents"] = sk.parents
        arrays[f"c{k}_offsets"] = sk.offsets
        arrays[f"c{k}_end_site_parents"] = np.array([e.parent for e in sk.end_sites], dtype=np.int64)
        arrays[f"c{k}_end_site_offsets"] = np.array([e.offset for e in sk.end_sites]).reshape(-1, 3)
        for name in _LAYOUT_ARRAYS:
            arrays[f"c{k}_{name}"] = np.asarray(getattr(c, name))
        characters.append(_skeleton_header(sk))
    for prefix, sub in (("geometry", model.geometry), ("timing", model.timing)):
        for name in ("mean", "components", "variance", "variance_ratio"):
            arrays[f"{prefix}_{name}"] = getattr(sub, name)
    arrays["reference_poses"] = model.reference_poses
    if model.prior_covariance is not None:
        arrays["prior_covariance"] = model.prior_covariance
    if model.timing_bounds is not None:
        arrays["timing_bounds"] = model.timing_bounds
    header: dict[str, Any] = {
        "format": FORMAT_NAME,
        "version": FORMAT_VERSION,
        "action": model.action,
        "fps": model.fps,
        "n_ref": model.n_ref,
        "keyframes": [[k.frame, k.label] for k in model.keyframes],
        "split_frame": model.split_frame,
        "characters": characters,
        "info": model.info,
    }
    if model.feet is not None:
        header["feet"] = {
            "legs": {s: list(v) for s, v in model.feet.legs.items()},
            "toes": model.feet.toes,
        }
        for side in model.feet.planted:
            arrays[f"feet_planted_{side}"] = model.feet.planted[side]
            for k, masks in enumerate(model.feet.others, start=2):
                arrays[f"feet_planted_c{k}_{side}"] = masks[side]
            arrays[f"feet_toe_down_{side}"] = model.feet.toe_down[side]
    if model.knobs is not None:
        header["knobs"] = list(model.knob_set.names)
        arrays["knob_values"] = model.knobs.values
        arrays["knob_params"] = model.knobs.params
        arrays["knob_r2"] = model.knob_set.r2
    arrays["header"] = np.frombuffer(json.dumps(header).encode("utf-8"), dtype=np.uint8)
    buffer = io.BytesIO()
    np.savez(buffer, allow_pickle=False, **arrays)
    return buffer.getvalue()


def save_model(model: DeformableModel, path: str | os.PathLike[str]) -> None:
    """Write the model to ``path`` (conventionally ``*.npz``)."""
    with open(path, "wb") as f:
        f.write(model_to_bytes(model))


def _need(arrays: Any, key: str, source: str) -> np.ndarray:
    if key not in arrays:
        raise ModelError(f"{source}: not a complete model file, array {key!r} is missing")
    return np.asarray(arrays[key])


def model_from_bytes(data: bytes | IO[bytes], *, source: str = "<bytes>") -> DeformableModel:
    """A model from the bytes (or a binary file) written by ``model_to_bytes``."""
    stream = io.BytesIO(data) if isinstance(data, bytes | bytearray) else data
    try:
        arrays = np.load(stream, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise ModelError(f"{source}: not a model file ({exc})") from None
    with arrays:
        try:
            header = json.loads(bytes(_need(arrays, "header", source)).decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ModelError(f"{source}: the model header is not valid JSON ({exc})") from None
        if header.get("format") != FORMAT_NAME:
            raise ModelError(f"{source}: format {header.get('format')!r}, expected {FORMAT_NAME!r}")
        if header.get("version") not in READABLE_VERSIONS:
            raise ModelError(
                f"{source}: model format version {header.get('version')}, this library reads versions "
                f"{', '.join(map(str, READABLE_VERSIONS))}; retrain the model"
            )
        characters = []
        for k, ch in enumerate(header["characters"]):
            sites = tuple(
                EndSite(int(p), o)
                for p, o in zip(
                    _need(arrays, f"c{k}_end_site_parents", source),
                    _need(arrays, f"c{k}_end_site_offsets", source),
                    strict=True,
                )
            )
            sk = Skeleton(
                names=tuple(ch["names"]),
                parents=_need(arrays, f"c{k}_parents", source),
                offsets=_need(arrays, f"c{k}_offsets", source),
                channels=tuple(tuple(c) for c in ch["channels"]),
                end_sites=sites,
                pelvis=int(ch["pelvis"]),
                unit=ch["unit"],
                metres_per_unit=float(ch["metres_per_unit"]),
                position_mode=ch["position_mode"],
            )
            values = {name: _need(arrays, f"c{k}_{name}", source) for name in _LAYOUT_ARRAYS}
            characters.append(PoseLayout(skeleton=sk, **values))
        subspaces = {
            prefix: Subspace(
                *(
                    _need(arrays, f"{prefix}_{name}", source)
                    for name in ("mean", "components", "variance", "variance_ratio")
                )
            )
            for prefix in ("geometry", "timing")
        }
        feet = None
        if "feet" in header:
            f = header["feet"]
            feet = FootPlan(
                legs={s: (int(v[0]), int(v[1]), int(v[2])) for s, v in f["legs"].items()},
                toes={s: (None if v is None else int(v)) for s, v in f["toes"].items()},
                planted={s: _need(arrays, f"feet_planted_{s}", source).astype(bool) for s in f["legs"]},
                others=tuple(
                    {s: np.asarray(arrays[f"feet_planted_c{k}_{s}"]).astype(bool) for s in f["legs"]}
                    for k in range(2, len(header["characters"]) + 1)
                    if f"feet_planted_c{k}_left" in arrays
                ),
                toe_down={s: _need(arrays, f"feet_toe_down_{s}", source).astype(bool) for s in f["legs"]},
            )
        knobs = None
        if "knobs" in header:
            knobs = KnobSet(
                tuple(header["knobs"]),
                _need(arrays, "knob_values", source),
                _need(arrays, "knob_params", source),
                _need(arrays, "knob_r2", source),
            )
        return DeformableModel(
            action=header["action"],
            fps=float(header["fps"]),
            layout=SceneLayout(tuple(characters)),
            n_ref=int(header["n_ref"]),
            keyframes=tuple(Keyframe(int(f), str(label)) for f, label in header["keyframes"]),
            split_frame=header["split_frame"],
            geometry=subspaces["geometry"],
            timing=subspaces["timing"],
            reference_poses=_need(arrays, "reference_poses", source),
            feet=feet,
            knobs=knobs,
            info=header.get("info", {}),
            prior_covariance=np.asarray(arrays["prior_covariance"]) if "prior_covariance" in arrays else None,
            timing_bounds=np.asarray(arrays["timing_bounds"]) if "timing_bounds" in arrays else None,
        )


def load_model(path: str | os.PathLike[str]) -> DeformableModel:
    """Read a model written by ``save_model``; ModelError if it is not one (or too new)."""
    with open(path, "rb") as f:
        return model_from_bytes(f.read(), source=os.fspath(path))
