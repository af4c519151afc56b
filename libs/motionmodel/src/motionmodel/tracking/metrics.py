"""Scores of tracks against ground truth: HOTA, CLEAR MOT (MOTA, MOTP, ID switches) and IDF1.

Pure numpy/scipy, so the service can score a user's footage without the evaluation packages
(py-motmetrics 1.4 crashes on numpy 2's removed ``np.asfarray``; trackeval pins opencv-python,
which clashes with the project's OpenCV build). The definitions follow the references exactly:

- HOTA: Luiten et al., "HOTA: A Higher Order Metric for Evaluating Multi-Object Tracking",
  IJCV 2021, as trackeval 1.3 computes it (``trackeval/metrics/hota.py``): at each localisation
  threshold alpha in 0.05, 0.10, ..., 0.95 a per-frame Hungarian match that maximises IoU times
  the pair's global alignment score, then DetA, AssA and HOTA = sqrt(DetA * AssA); the reported
  figure is the mean over the 19 thresholds.
- CLEAR MOT: Bernardin & Stiefelhagen 2008, with py-motmetrics' matching (a pair matched in the
  last frame it was seen in stays matched while its IoU clears the threshold; the rest by Hungarian
  on 1 - IoU; a switch is a ground-truth id matched to another hypothesis than before).
- IDF1: Ristani et al. 2016: one global assignment of ground-truth ids to hypothesis ids that
  maximises the frames where the pair overlaps by at least the threshold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from motionmodel.errors import TrackingError
from motionmodel.io.trajectories import MOTTable
from motionmodel.tracking.boxes import iou_matrix

HOTA_ALPHAS = np.arange(0.05, 0.99, 0.05)
"""The 19 localisation thresholds HOTA averages over (trackeval's ``array_labels``)."""

_EPS = float(np.finfo(np.float64).eps)
_INFEASIBLE = 1e9


@dataclass(frozen=True)
class HotaScores:
    """HOTA and its parts, each the mean over :data:`HOTA_ALPHAS`; ``per_alpha`` holds the 19 HOTA values.

    Attributes
    ----------
    hota : sqrt(DetA * AssA).
    deta, detre, detpr : detection accuracy TP / (TP + FN + FP), recall, precision.
    assa, assre, aspr : association accuracy, recall, precision.
    loca : mean IoU of the matched pairs.
    per_alpha : array, shape (19,), HOTA at each threshold.
    """

    hota: float
    deta: float
    assa: float
    detre: float
    detpr: float
    assre: float
    asspr: float
    loca: float
    per_alpha: np.ndarray


@dataclass(frozen=True)
class ClearScores:
    """CLEAR MOT counts and the identity measures at one IoU threshold.

    ``motp`` is the mean of 1 - IoU over matches (py-motmetrics' convention: lower is better).
    """

    mota: float
    motp: float
    num_switches: int
    num_false_positives: int
    num_misses: int
    num_matches: int
    num_objects: int
    num_predictions: int
    precision: float
    recall: float
    idf1: float
    idp: float
    idr: float


@dataclass(frozen=True)
class TrackingScores:
    """Everything :func:`score_tracks` reports: CLEAR MOT and IDF1 at ``iou_threshold``, and HOTA."""

    clear: ClearScores
    hota: HotaScores
    iou_threshold: float

    def as_dict(self) -> dict[str, float]:
        """Flat ``name -> value`` (HOTA's per-threshold values left out), for JSON."""
        out: dict[str, float] = {k: float(v) for k, v in vars(self.clear).items()}
        out.update({k: float(v) for k, v in vars(self.hota).items() if k != "per_alpha"})
        out["iou_threshold"] = self.iou_threshold
        return out


@dataclass(frozen=True)
class _Frames:
    """Both tables split by frame: per frame, dense ground-truth and hypothesis id indices and IoUs."""

    gt_idx: list[np.ndarray]
    hyp_idx: list[np.ndarray]
    iou: list[np.ndarray]
    n_gt_ids: int
    n_hyp_ids: int
    gt_ids: np.ndarray
    hyp_ids: np.ndarray


def check_table(table: MOTTable, what: str) -> None:
    """Raise :class:`TrackingError` naming ``what`` and the data row (1-based) if ``table`` cannot be scored:
    shapes that disagree, a box not finite or of negative size, an id twice in one frame."""
    n = len(table)
    if table.boxes.shape != (n, 4) or table.ids.shape != (n,) or table.frames.shape != (n,):
        raise TrackingError(
            f"{what}: frames {table.frames.shape}, ids {table.ids.shape} and boxes {table.boxes.shape} "
            "must be (N,), (N,) and (N, 4)"
        )
    if not np.all(np.isfinite(table.boxes)):
        row = int(np.flatnonzero(~np.all(np.isfinite(table.boxes), axis=1))[0]) + 1
        raise TrackingError(f"{what}: data row {row} has a box that is not finite")
    if np.any(table.boxes[:, 2:] < 0):
        row = int(np.flatnonzero(np.any(table.boxes[:, 2:] < 0, axis=1))[0]) + 1
        raise TrackingError(f"{what}: data row {row} has a negative box width or height")
    if n:
        order = np.lexsort((table.ids, table.frames))
        f, i = table.frames[order], table.ids[order]
        dup = np.flatnonzero((np.diff(f) == 0) & (np.diff(i) == 0))
        if dup.size:
            k = order[dup[0] + 1]
            raise TrackingError(
                f"{what}: id {int(table.ids[k])} appears twice in frame {int(table.frames[k])} "
                f"(data row {int(k) + 1}); every id may have one box per frame"
            )


def _split(gt: MOTTable, hyp: MOTTable) -> _Frames:
    check_table(gt, "ground truth")
    check_table(hyp, "tracks")
    gt_ids, gt_dense = np.unique(gt.ids, return_inverse=True)
    hyp_ids, hyp_dense = np.unique(hyp.ids, return_inverse=True)
    frames = np.union1d(np.unique(gt.frames), np.unique(hyp.frames))
    g_order = np.argsort(gt.frames, kind="stable")
    h_order = np.argsort(hyp.frames, kind="stable")
    g_lo = np.searchsorted(gt.frames[g_order], frames, "left")
    g_hi = np.searchsorted(gt.frames[g_order], frames, "right")
    h_lo = np.searchsorted(hyp.frames[h_order], frames, "left")
    h_hi = np.searchsorted(hyp.frames[h_order], frames, "right")
    gi, hi, ious = [], [], []
    for k in range(len(frames)):
        g = g_order[g_lo[k] : g_hi[k]]
        h = h_order[h_lo[k] : h_hi[k]]
        gi.append(gt_dense[g])
        hi.append(hyp_dense[h])
        ious.append(iou_matrix(gt.boxes[g], hyp.boxes[h]))
    return _Frames(gi, hi, ious, len(gt_ids), len(hyp_ids), gt_ids, hyp_ids)


def hota(gt: MOTTable, hyp: MOTTable) -> HotaScores:
    """HOTA of tracks ``hyp`` against ground truth ``gt`` (boxes, IoU similarity), as trackeval computes it.

    Parameters
    ----------
    gt, hyp : MOT tables; ``frames`` (N,), ``ids`` (N,), ``boxes`` (N, 4) (left, top, width,
        height) pixels. Any preprocessing (MOT17's distractor classes) is the caller's.

    Returns
    -------
    HotaScores, each figure in [0, 1].

    Raises
    ------
    TrackingError : a table has an id twice in one frame, or a box that is not finite or has a
        negative size.
    """
    fr = _split(gt, hyp)
    return _hota(fr)


def _hota(fr: _Frames) -> HotaScores:
    n_a = len(HOTA_ALPHAS)
    if fr.n_gt_ids == 0 or fr.n_hyp_ids == 0:
        # As trackeval: no tracks, or no truth, scores zero (both empty too), LocA one.
        return HotaScores(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, np.zeros(n_a))
    potential = np.zeros((fr.n_gt_ids, fr.n_hyp_ids))
    gt_count = np.zeros((fr.n_gt_ids, 1))
    hyp_count = np.zeros((1, fr.n_hyp_ids))
    for g, h, sim in zip(fr.gt_idx, fr.hyp_idx, fr.iou, strict=True):
        denom = sim.sum(0)[None, :] + sim.sum(1)[:, None] - sim
        sim_iou = np.zeros_like(sim)
        mask = denom > _EPS
        sim_iou[mask] = sim[mask] / denom[mask]
        potential[g[:, None], h[None, :]] += sim_iou
        gt_count[g, 0] += 1
        hyp_count[0, h] += 1
    alignment = potential / (gt_count + hyp_count - potential)
    tp = np.zeros(n_a)
    fn = np.zeros(n_a)
    fp = np.zeros(n_a)
    loc = np.zeros(n_a)
    # Matched (alpha, gt id, track id) triples as codes, counted at the end: a dense (19, ids, ids)
    # count would not fit for long videos with thousands of track ids.
    codes: list[np.ndarray] = []
    for g, h, sim in zip(fr.gt_idx, fr.hyp_idx, fr.iou, strict=True):
        if len(g) == 0 or len(h) == 0:
            fp += len(h)
            fn += len(g)
            continue
        score = alignment[g[:, None], h[None, :]] * sim
        rows, cols = linear_sum_assignment(-score)
        matched_sim = sim[rows, cols]
        ok = matched_sim[None, :] >= HOTA_ALPHAS[:, None] - _EPS  # (19, matched pairs)
        n_ok = ok.sum(axis=1)
        tp += n_ok
        fn += len(g) - n_ok
        fp += len(h) - n_ok
        loc += (ok * matched_sim[None, :]).sum(axis=1)
        a_idx, k = np.nonzero(ok)
        codes.append((a_idx * fr.n_gt_ids + g[rows[k]]) * fr.n_hyp_ids + h[cols[k]])
    pairs, count_i = np.unique(np.concatenate(codes) if codes else np.zeros(0, np.int64), return_counts=True)
    count = count_i.astype(np.float64)
    a_of, rest = np.divmod(pairs, fr.n_gt_ids * fr.n_hyp_ids)
    g_of, h_of = np.divmod(rest, fr.n_hyp_ids)
    n_g, n_h = gt_count[g_of, 0], hyp_count[0, h_of]
    tp_1 = np.maximum(1.0, tp)
    assa = np.bincount(a_of, count * count / np.maximum(1.0, n_g + n_h - count), n_a) / tp_1
    assre = np.bincount(a_of, count * count / np.maximum(1.0, n_g), n_a) / tp_1
    asspr = np.bincount(a_of, count * count / np.maximum(1.0, n_h), n_a) / tp_1
    loca = np.maximum(1e-10, loc) / np.maximum(1e-10, tp)
    detre = tp / np.maximum(1.0, tp + fn)
    detpr = tp / np.maximum(1.0, tp + fp)
    deta = tp / np.maximum(1.0, tp + fn + fp)
    per_alpha = np.sqrt(deta * assa)
    return HotaScores(
        float(per_alpha.mean()),
        float(deta.mean()),
        float(assa.mean()),
        float(detre.mean()),
        float(detpr.mean()),
        float(assre.mean()),
        float(asspr.mean()),
        float(loca.mean()),
        per_alpha,
    )


def clear_mot(gt: MOTTable, hyp: MOTTable, *, iou_threshold: float = 0.5) -> ClearScores:
    """MOTA, MOTP, ID switches and IDF1 of ``hyp`` against ``gt``; a pair counts at IoU >= ``iou_threshold``.

    Matches py-motmetrics 1.4's ``MOTAccumulator`` with ``1 - IoU`` distances cut at
    ``1 - iou_threshold`` (its ``distth``).

    Raises
    ------
    TrackingError : as :func:`hota`, or a threshold outside (0, 1].
    """
    if not 0 < iou_threshold <= 1:
        raise TrackingError(f"iou_threshold must be in (0, 1], got {iou_threshold}")
    return _clear(_split(gt, hyp), iou_threshold)


def _clear(fr: _Frames, iou_threshold: float) -> ClearScores:
    min_iou = iou_threshold - 1e-12
    last: dict[int, int] = {}  # gt id -> the hypothesis it was last matched to
    switches = fp = fn = n_match = 0
    dist_sum = 0.0
    overlap = np.zeros((fr.n_gt_ids, fr.n_hyp_ids))  # frames each pair overlaps enough (IDF1)
    for g, h, sim in zip(fr.gt_idx, fr.hyp_idx, fr.iou, strict=True):
        ok = sim >= min_iou
        if ok.any():
            r, c = np.nonzero(ok)
            overlap[g[r], h[c]] += 1
        g_used = np.zeros(len(g), dtype=bool)
        h_used = np.zeros(len(h), dtype=bool)
        h_pos = {int(x): j for j, x in enumerate(h)}
        for i, gid in enumerate(g.tolist()):
            j = h_pos.get(last.get(gid, -1))
            if j is not None and not h_used[j] and ok[i, j]:
                g_used[i] = h_used[j] = True
                n_match += 1
                dist_sum += 1.0 - sim[i, j]
        free_g = np.flatnonzero(~g_used)
        free_h = np.flatnonzero(~h_used)
        if free_g.size and free_h.size:
            sub = ok[np.ix_(free_g, free_h)]
            cost = np.where(sub, 1.0 - sim[np.ix_(free_g, free_h)], _INFEASIBLE)
            rows, cols = linear_sum_assignment(cost)
            for a, b in zip(rows, cols, strict=True):
                if not sub[a, b]:
                    continue
                i, j = free_g[a], free_h[b]
                gid, hid = int(g[i]), int(h[j])
                if gid in last and last[gid] != hid:
                    switches += 1
                last[gid] = hid
                g_used[i] = h_used[j] = True
                n_match += 1
                dist_sum += 1.0 - sim[i, j]
        fn += int((~g_used).sum())
        fp += int((~h_used).sum())
    n_obj = sum(len(g) for g in fr.gt_idx)
    n_pred = sum(len(h) for h in fr.hyp_idx)
    if overlap.size:
        r, c = linear_sum_assignment(-overlap)
        idtp = float(overlap[r, c].sum())
    else:
        idtp = 0.0
    return ClearScores(
        mota=1.0 - (fn + fp + switches) / n_obj if n_obj else float("nan"),
        motp=dist_sum / n_match if n_match else float("nan"),
        num_switches=switches,
        num_false_positives=fp,
        num_misses=fn,
        num_matches=n_match,
        num_objects=n_obj,
        num_predictions=n_pred,
        precision=n_match / n_pred if n_pred else float("nan"),
        recall=n_match / n_obj if n_obj else float("nan"),
        idf1=2 * idtp / (n_obj + n_pred) if n_obj + n_pred else float("nan"),
        idp=idtp / n_pred if n_pred else float("nan"),
        idr=idtp / n_obj if n_obj else float("nan"),
    )


def score_tracks(gt: MOTTable, hyp: MOTTable, *, iou_threshold: float = 0.5) -> TrackingScores:
    """CLEAR MOT and IDF1 at ``iou_threshold``, and HOTA, of tracks ``hyp`` against ground truth ``gt``.

    One pass splits both tables by frame and computes the IoU matrices once for all three.

    Raises
    ------
    TrackingError : as :func:`clear_mot`.
    """
    if not 0 < iou_threshold <= 1:
        raise TrackingError(f"iou_threshold must be in (0, 1], got {iou_threshold}")
    fr = _split(gt, hyp)
    return TrackingScores(_clear(fr, iou_threshold), _hota(fr), iou_threshold)
