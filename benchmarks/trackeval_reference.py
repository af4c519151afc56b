"""trackeval 1.3's HOTA, run in .venv-peers, as the reference our ``tracking.metrics`` is checked against."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

import numpy as np

from motionmodel.io.trajectories import MOTTable
from motionmodel.tracking.boxes import iou_matrix

PEERS_PYTHON = Path(__file__).resolve().parents[1] / ".venv-peers" / "bin" / "python"

# trackeval's HOTA metric class fed the per-frame ids and IoUs directly (its own dataset loaders
# would re-read MOT files; the preprocessing is the caller's, the same for both scorers).
_SCRIPT = """
import json, sys
import numpy as np
from trackeval.metrics import HOTA
out = []
for d in json.load(sys.stdin):
    sims = [np.asarray(s, float).reshape(len(g), len(t))
            for s, g, t in zip(d['sim'], d['gt_ids'], d['tracker_ids'])]
    data = {'gt_ids': [np.asarray(g, int) for g in d['gt_ids']],
            'tracker_ids': [np.asarray(t, int) for t in d['tracker_ids']], 'similarity_scores': sims,
            'num_gt_dets': d['num_gt_dets'], 'num_tracker_dets': d['num_tracker_dets'],
            'num_gt_ids': d['num_gt_ids'], 'num_tracker_ids': d['num_tracker_ids']}
    r = HOTA().eval_sequence(data)
    out.append({k: float(np.mean(r[k])) for k in ('HOTA', 'DetA', 'AssA', 'LocA')})
print(json.dumps(out))
"""


def available() -> bool:
    return PEERS_PYTHON.exists()


def payload(gt: MOTTable, hyp: MOTTable) -> dict[str, Any]:
    """What trackeval's ``HOTA.eval_sequence`` needs, for every frame either table has, as JSON."""
    _, g_dense = np.unique(gt.ids, return_inverse=True)
    _, h_dense = np.unique(hyp.ids, return_inverse=True)
    d: dict[str, Any] = {"gt_ids": [], "tracker_ids": [], "sim": []}
    for f in np.union1d(gt.frames, hyp.frames):
        g, h = gt.frames == f, hyp.frames == f
        d["gt_ids"].append(g_dense[g].tolist())
        d["tracker_ids"].append(h_dense[h].tolist())
        d["sim"].append(iou_matrix(gt.boxes[g], hyp.boxes[h]).ravel().tolist())
    d.update(
        num_gt_dets=len(gt),
        num_tracker_dets=len(hyp),
        num_gt_ids=int(g_dense.max() + 1) if len(gt) else 0,
        num_tracker_ids=int(h_dense.max() + 1) if len(hyp) else 0,
    )
    return d


def trackeval_hota(payloads: list[dict[str, Any]]) -> list[dict[str, float]] | None:
    """HOTA, DetA, AssA and LocA of each payload by trackeval; None when .venv-peers is missing."""
    if not available() or not payloads:
        return None
    out = subprocess.run(
        [str(PEERS_PYTHON), "-c", _SCRIPT],
        input=json.dumps(payloads),
        capture_output=True,
        text=True,
        check=True,
        timeout=1800,
    )
    values: list[dict[str, float]] = json.loads(out.stdout)
    return values
