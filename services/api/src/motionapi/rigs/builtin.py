"""The built-in rigs: one skeleton per shared naming family, asked for as ``rig=builtin:<name>``.

Each is the hierarchy of a clip in the shared data (read in place from ``MOTIONMODEL_DATA_DIR``,
never copied into the package), so the output has exactly the joints, names and proportions a
file of that family has. A server without the data offers none of them. The shared data's
SOURCES.md gives no licence for the Perception Neuron clip ("a local test fixture only"): an
operator offering ``builtin:neuron`` publicly should check that first.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

PREFIX = "builtin:"


@dataclass(frozen=True)
class BuiltinRig:
    """A built-in rig: its id, what it is, and the clip (under ``mocap/``) holding its skeleton."""

    name: str
    title: str
    clip: str

    @property
    def id(self) -> str:
        return PREFIX + self.name

    def path(self, data_dir: Path | None) -> Path | None:
        """The clip's file when the data folder holds it, else None."""
        if data_dir is None:
            return None
        path = data_dir / "mocap" / self.clip
        return path if path.is_file() else None


BUILTIN_RIGS: dict[str, BuiltinRig] = {
    rig.id: rig
    for rig in (
        BuiltinRig(
            "bandai", "Bandai Namco motion dataset (22 joints)", "walk/bandai2/dataset-2_walk_normal_001.bvh"
        ),
        BuiltinRig(
            "cmu", "CMU mocap, cgspeed MotionBuilder-friendly names (31 joints)", "walk/cmu_cgspeed/02_01.bvh"
        ),
        BuiltinRig("cmu-3dsmax", "CMU mocap, cgspeed 3dsMax-friendly names", "walk/cmu_3dsmax/131_01.bvh"),
        BuiltinRig("iclone", "Reallusion iClone / Character Creator CC_Base", "walk/cmu07_iclone/007_02.bvh"),
        BuiltinRig("mixamo", "Mixamo (mixamorig: names)", "misc/parser_tests/test_freebvh.bvh"),
        BuiltinRig("neuron", "Perception Neuron", "misc/squat/down_1Char00_neuron.bvh"),
    )
}


def available(data_dir: Path | None) -> list[BuiltinRig]:
    """The built-in rigs this server can offer (their clips are in ``data_dir``), by id."""
    return [rig for _, rig in sorted(BUILTIN_RIGS.items()) if rig.path(data_dir) is not None]
