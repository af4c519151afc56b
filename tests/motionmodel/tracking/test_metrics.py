"""HOTA, CLEAR MOT and IDF1: hand-made cases with known answers, py-motmetrics, trackeval where installed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from benchmarks import trackeval_reference
from motionmodel.errors import TrackingError
from motionmodel.io.trajectories import MOTTable, read_mot
from motionmodel.tracking.boxes import iou_matrix
from motionmodel.tracking.metrics import HOTA_ALPHAS, clear_mot, hota, score_tracks


def _table(rows: list[tuple[int, int, float, float, float, float]]) -> MOTTable:
    a = np.array(rows, dtype=np.float64).reshape(-1, 6)
    n = len(a)
    return MOTTable(
        a[:, 0].astype(np.int64), a[:, 1].astype(np.int64), a[:, 2:6], np.ones(n), np.full((n, 3), -1.0)
    )


def _walker(pid: int, frames: range, x0: float = 0.0, dx: float = 20.0) -> list:
    return [(f, pid, x0 + dx * f, 10.0, 10.0, 10.0) for f in frames]


def test_perfect_tracks_score_one() -> None:
    gt = _table(_walker(1, range(1, 6)) + _walker(2, range(2, 8), x0=500.0))
    s = score_tracks(gt, gt)
    assert s.hota.hota == pytest.approx(1.0)
    assert s.hota.deta == pytest.approx(1.0) and s.hota.assa == pytest.approx(1.0)
    assert s.clear.mota == 1.0 and s.clear.idf1 == 1.0 and s.clear.num_switches == 0


def test_one_identity_switch_halves_association() -> None:
    # One person, four frames, boxes exact; the tracker calls them A twice, then B twice.
    gt = _table(_walker(1, range(1, 5)))
    hyp = _table(_walker(7, range(1, 3)) + _walker(8, range(3, 5)))
    s = score_tracks(gt, hyp)
    # Each of the 4 true positives has association IoU 2 / (4 + 2 - 2) = 0.5; DetA is 1.
    assert s.hota.deta == pytest.approx(1.0)
    assert s.hota.assa == pytest.approx(0.5)
    assert s.hota.hota == pytest.approx(np.sqrt(0.5))
    assert s.hota.assre == pytest.approx(0.5) and s.hota.asspr == pytest.approx(1.0)
    assert s.clear.num_switches == 1
    assert s.clear.mota == pytest.approx(0.75)
    assert s.clear.idf1 == pytest.approx(0.5)  # 2 * 2 / (4 + 4)


def test_localisation_threshold_counts_alphas() -> None:
    # A box of 10 x 6.25 inside the true 10 x 10 box: IoU exactly 0.625, matched at alpha
    # 0.05 ... 0.60 (12 of 19 thresholds), a miss and a false positive above.
    gt = _table([(f, 1, 0.0, 0.0, 10.0, 10.0) for f in range(1, 4)])
    hyp = _table([(f, 3, 0.0, 0.0, 10.0, 6.25) for f in range(1, 4)])
    h = hota(gt, hyp)
    assert np.count_nonzero(h.per_alpha > 0.99) == 12
    assert np.count_nonzero(h.per_alpha == 0.0) == len(HOTA_ALPHAS) - 12
    assert h.hota == pytest.approx(12 / 19)
    assert h.loca == pytest.approx((0.625 * 12 + 1.0 * 7) / 19)  # trackeval: LocA is 1 where TP = 0
    c = clear_mot(gt, hyp)
    assert c.mota == 1.0 and c.motp == pytest.approx(0.375)
    assert clear_mot(gt, hyp, iou_threshold=0.7).mota == -1.0  # 3 misses and 3 false positives of 3


def test_false_positive_lowers_detection_only() -> None:
    gt = _table(_walker(1, range(1, 3)))
    hyp = _table([*_walker(5, range(1, 3)), (1, 9, 300.0, 300.0, 10.0, 10.0)])
    s = score_tracks(gt, hyp)
    assert s.hota.deta == pytest.approx(2 / 3)
    assert s.hota.assa == pytest.approx(1.0)
    assert s.hota.hota == pytest.approx(np.sqrt(2 / 3))
    assert s.clear.num_false_positives == 1 and s.clear.mota == pytest.approx(0.5)


def test_hota_prefers_the_globally_consistent_match() -> None:
    # Two people 4 px apart. In frame 3 the hypotheses drift past each other: IoU alone would pair
    # them crosswise (0.818 twice against 0.538 twice); HOTA's global alignment keeps each on the
    # person it follows everywhere else, so association is perfect wherever the frame-3 pairs count.
    rows = [(f, p, x, 0.0, 10.0, 10.0) for f in range(1, 6) for p, x in ((1, 0.0), (2, 4.0))]
    hyp = [(f, h, x, 0.0, 10.0, 10.0) for f in (1, 2, 4, 5) for h, x in ((10, 0.0), (20, 4.0))]
    hyp += [(3, 10, 3.0, 0.0, 10.0, 10.0), (3, 20, 1.0, 0.0, 10.0, 10.0)]
    h = hota(_table(rows), _table(hyp))
    low = HOTA_ALPHAS <= 7 / 13
    np.testing.assert_allclose(h.per_alpha[low], 1.0)
    assert np.all(h.per_alpha[~low] < 1.0)


def test_empty_inputs() -> None:
    gt = _table(_walker(1, range(1, 4)))
    empty = _table([])
    assert hota(gt, empty).hota == 0.0
    assert hota(empty, gt).hota == 0.0
    c = clear_mot(gt, empty)
    assert c.mota == 0.0 and c.num_misses == 3


def test_bad_input_is_named() -> None:
    gt = _table([(1, 1, 0.0, 0.0, 10.0, 10.0), (1, 1, 5.0, 0.0, 10.0, 10.0)])
    with pytest.raises(TrackingError, match=r"ground truth: id 1 appears twice in frame 1 \(data row 2\)"):
        hota(gt, gt.select(np.array([True, False])))
    nan = _table([(1, 1, float("nan"), 0.0, 10.0, 10.0)])
    with pytest.raises(TrackingError, match="tracks: data row 1 has a box that is not finite"):
        score_tracks(_table(_walker(1, range(1, 2))), nan)
    with pytest.raises(TrackingError, match="iou_threshold"):
        clear_mot(nan, nan, iou_threshold=0.0)


def _motmetrics(gt: MOTTable, hyp: MOTTable) -> dict[str, float]:
    mm = pytest.importorskip("motmetrics")
    acc = mm.MOTAccumulator(auto_id=True)
    for f in range(1, int(max(gt.frames.max(), hyp.frames.max())) + 1):
        g, h = gt.in_frame(f), hyp.in_frame(f)
        dist = 1.0 - iou_matrix(g.boxes, h.boxes)
        dist[dist > 0.5] = np.nan
        acc.update(g.ids.tolist(), h.ids.tolist(), dist)
    names = ["mota", "motp", "idf1", "num_switches", "num_false_positives", "num_misses"]
    summary = mm.metrics.create().compute(acc, metrics=names, name="s")
    return {k: float(summary[k].iloc[0]) for k in names}


def _perturbed(gt: MOTTable, seed: int) -> MOTTable:
    """The ground truth with jitter, dropped boxes, swapped ids over a stretch, and false positives."""
    rng = np.random.default_rng(seed)
    keep = rng.random(len(gt)) > 0.15
    boxes = gt.boxes + rng.normal(0, 0.08, gt.boxes.shape) * gt.boxes[:, 3:4]
    ids = gt.ids.copy()
    u = np.unique(ids)
    a, b = u[0], u[1]
    span = (gt.frames > gt.frames.max() // 3) & (gt.frames < gt.frames.max() // 2)
    ids[span & (gt.ids == a)], ids[span & (gt.ids == b)] = b, a
    ids = ids + 1000 * (gt.frames > 2 * gt.frames.max() // 3) * (gt.ids % 2)  # a late break of odd ids
    n_fp = len(gt) // 20
    fp_boxes = np.column_stack([rng.uniform(0, 400, (n_fp, 2)), np.tile([20.0, 50.0], (n_fp, 1))])
    frames = np.concatenate([gt.frames[keep], rng.integers(1, gt.frames.max() + 1, n_fp)])
    n = len(frames)
    return MOTTable(
        frames,
        np.concatenate([ids[keep], 5000 + np.arange(n_fp)]),
        np.concatenate([boxes[keep], fp_boxes]),
        np.ones(n),
        np.full((n, 3), -1.0),
    )


def test_clear_and_idf1_equal_motmetrics_on_real_ground_truth(crowd_dir: Path) -> None:
    gt = read_mot(crowd_dir / "video/PETS09-S2L1/gt/gt.txt")
    for seed in (0, 1):
        hyp = _perturbed(gt, seed)
        ours = clear_mot(gt, hyp)
        ref = _motmetrics(gt, hyp)
        assert ours.num_switches == ref["num_switches"] > 0
        assert ours.num_false_positives == ref["num_false_positives"] > 0
        assert ours.num_misses == ref["num_misses"]
        assert ours.mota == pytest.approx(ref["mota"], abs=1e-12)
        assert ours.motp == pytest.approx(ref["motp"], abs=1e-9)
        assert ours.idf1 == pytest.approx(ref["idf1"], abs=1e-12)


def test_motmetrics_fixture_reference_numbers(crowd_dir: Path) -> None:
    # SOURCES.md: motmetrics 1.4.0 on the TUD-Campus tracker output shipped with its wheel.
    d = crowd_dir / "motmetrics_fixtures/TUD-Campus"
    gt = read_mot(d / "gt.txt")
    c = clear_mot(gt.select(gt.scores >= 1), read_mot(d / "test.txt"))
    assert c.mota == pytest.approx(0.526462, abs=5e-7)
    assert c.motp == pytest.approx(0.277201, abs=5e-7)
    assert c.idf1 == pytest.approx(0.557659, abs=5e-7)
    assert (c.num_switches, c.num_false_positives, c.num_misses) == (7, 13, 150)


@pytest.mark.skipif(
    not trackeval_reference.available(), reason="trackeval is in .venv-peers (make bench-peers)"
)
def test_hota_equals_trackeval(crowd_dir: Path) -> None:
    gt = read_mot(crowd_dir / "video/PETS09-S2L1/gt/gt.txt")
    hyp = _perturbed(gt, 3)
    (ref,) = trackeval_reference.trackeval_hota([trackeval_reference.payload(gt, hyp)]) or [{}]
    ours = hota(gt, hyp)
    assert 0.3 < ours.hota < 0.95
    assert ours.hota == pytest.approx(ref["HOTA"], abs=1e-9)
    assert ours.deta == pytest.approx(ref["DetA"], abs=1e-9)
    assert ours.assa == pytest.approx(ref["AssA"], abs=1e-9)
    assert ours.loca == pytest.approx(ref["LocA"], abs=1e-9)
