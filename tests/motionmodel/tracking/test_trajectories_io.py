"""Trajectory files: ETH obsmat, UCY splines, ``frame id x y``, MOTChallenge text, tracks JSON."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motionmodel.errors import MotionShapeError, TrajectoryParseError
from motionmodel.io.trajectories import (
    Trajectory,
    read_eth_obsmat,
    read_frame_id_xy,
    read_mot,
    read_tracks_json,
    read_trajectories,
    read_ucy_vsp,
    write_mot,
    write_tracks_json,
)


def test_eth_obsmat(crowd_dir: Path) -> None:
    tracks = read_eth_obsmat(crowd_dir / "trajectories" / "eth" / "obsmat.txt")
    assert len(tracks) == 360
    assert sum(len(t) for t in tracks) == 8908
    first = tracks[0]
    assert first.id == 1 and first.first_frame == 780
    assert first.ground is not None
    np.testing.assert_allclose(first.ground[0], [8.4568443, 3.5880664])


def test_sgan_split_and_dispatch(crowd_dir: Path) -> None:
    path = crowd_dir / "trajectories" / "sgan_format" / "crowds_zara01.txt"
    tracks = read_frame_id_xy(path)
    assert len(tracks) == 148
    assert sum(len(t) for t in tracks) == 5153
    assert [t.id for t in read_trajectories(path)] == [t.id for t in tracks]


def test_ucy_splines_agree_with_the_sgan_split(crowd_dir: Path) -> None:
    """The vsp, interpolated and mapped through the shipped matrix, reproduces the sgan file (SOURCES.md)."""
    traj = crowd_dir / "trajectories"
    vsp = read_ucy_vsp(
        traj / "zara01" / "annotation.vsp", vsp_to_world=np.loadtxt(traj / "H_ucy_vsp_to_world.txt")
    )
    sgan = {t.id: t for t in read_frame_id_xy(traj / "sgan_format" / "crowds_zara01.txt")}
    assert len(vsp) == 148
    a, b = vsp[0], sgan[1]
    common, ia, ib = np.intersect1d(a.frames, b.frames, return_indices=True)
    assert common.size > 5
    assert a.ground is not None and b.ground is not None
    np.testing.assert_allclose(a.ground[ia], b.ground[ib], atol=0.01)


def test_mot_read_and_round_trip(crowd_dir: Path, tmp_path: Path) -> None:
    gt = read_mot(crowd_dir / "video" / "PETS09-S2L1" / "gt" / "gt.txt")
    assert len(gt) == 4650
    assert np.unique(gt.ids).size == 19
    tracks = read_trajectories(crowd_dir / "video" / "PETS09-S2L1" / "gt" / "gt.txt")
    out = tmp_path / "mot.txt"
    write_mot(tracks, out)
    again = read_mot(out)
    np.testing.assert_array_equal(np.sort(again.frames), np.sort(gt.frames))
    order_a = np.lexsort((again.ids, again.frames))
    order_g = np.lexsort((gt.ids, gt.frames))
    np.testing.assert_allclose(again.boxes[order_a], gt.boxes[order_g], atol=0.006)


def test_tracks_json_round_trip(tmp_path: Path) -> None:
    t = Trajectory(
        4,
        np.array([3, 4, 6]),
        image=np.array([[1.0, 2.0], [2.0, 3.0], [4.0, 5.0]]),
        ground=np.array([[0.1, 0.2], [0.2, 0.3], [0.4, 0.5]]),
        boxes=np.array([[0.0, 0.0, 2.0, 4.0]] * 3),
        scores=np.array([0.9, np.nan, 0.8]),
        interpolated=np.array([False, True, False]),
    )
    path = tmp_path / "tracks.json"
    write_tracks_json([t], path, meta={"fps": 7}, extras={4: {"speed": [1.0, 1.1, 1.2]}})
    (back,) = read_tracks_json(path)
    assert back.id == 4
    np.testing.assert_array_equal(back.frames, t.frames)
    assert back.ground is not None and t.ground is not None
    np.testing.assert_allclose(back.ground, t.ground)
    assert back.scores is not None and np.isnan(back.scores[1])
    np.testing.assert_array_equal(back.interpolated, t.interpolated)


def test_parse_errors_name_the_line(tmp_path: Path) -> None:
    bad = tmp_path / "paths.txt"
    bad.write_text("1 1 0.5 0.5\n2 1 oops 0.5\n")
    with pytest.raises(TrajectoryParseError, match="line 2") as info:
        read_frame_id_xy(bad)
    assert info.value.line == 2
    bad.write_text("1 1 0.5 0.5\n1 1 0.6 0.5\n")
    with pytest.raises(TrajectoryParseError, match="two rows for frame 1"):
        read_frame_id_xy(bad)
    bad.write_text("1,1,10,10,0,20,1\n")
    with pytest.raises(TrajectoryParseError, match="positive"):
        read_mot(bad)
    bad.write_text("")
    with pytest.raises(TrajectoryParseError, match="no data"):
        read_trajectories(bad)
    vsp = tmp_path / "a.vsp"
    vsp.write_text("2 - the number of splines\n1 - Num of control points\n1 2 3 4 - (2D point, m_id)\n")
    with pytest.raises(TrajectoryParseError, match="spline 2"):
        read_ucy_vsp(vsp)
    js = tmp_path / "t.json"
    js.write_text('{"format": "other"}')
    with pytest.raises(TrajectoryParseError, match="format"):
        read_tracks_json(js)


def test_trajectory_checks_shapes() -> None:
    with pytest.raises(MotionShapeError, match="increasing"):
        Trajectory(1, np.array([2, 1]))
    with pytest.raises(MotionShapeError, match="image"):
        Trajectory(1, np.array([1, 2]), image=np.zeros((3, 2)))
