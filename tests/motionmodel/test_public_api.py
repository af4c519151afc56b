"""The top-level names resolve, and reading BVH does not pay for OpenCV."""

from __future__ import annotations

import subprocess
import sys

import motionmodel


def test_every_public_name_resolves() -> None:
    for name in motionmodel.__all__:
        assert getattr(motionmodel, name) is not None, name
    assert sorted(motionmodel.__all__) == sorted(set(motionmodel.__all__))


def test_reading_bvh_does_not_import_opencv() -> None:
    code = (
        "import sys, motionmodel as mm\n"
        "mm.read_bvh(b'HIERARCHY\\nROOT a\\n{\\nOFFSET 0 0 0\\nCHANNELS 3 Zrotation Xrotation Yrotation\\n"
        "End Site\\n{\\nOFFSET 0 1 0\\n}\\n}\\nMOTION\\nFrames: 1\\nFrame Time: 0.1\\n0 0 0\\n')\n"
        "print('cv2' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
