"""/v1/rigs and ``rig=`` on the outputs, on real clips: a Mixamo-named and a CMU skeleton uploaded
as rigs, a stored Bandai walk and a synthesis asked on them as BVH, GLB and FBX; the hands, feet
and head where the source's put them (2% of a leg), no new foot sliding, and every failure a
422 or 404 that stores nothing."""

from __future__ import annotations

import re
import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import motionmodel as mm
from motionapi.exports import FBXPool
from motionapi.rigs.builtin import BUILTIN_RIGS
from motionmodel.analysis.measurements import skating_ratio
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.core.ops import slice_frames
from motionmodel.io.glb_container import pack_glb
from motionmodel.io.glb_read import read_glb_motion
from motionmodel.io.gltf import glb_bytes
from motionmodel.retarget import Rig, correspond
from motionmodel.retarget.check import effector_errors
from motionmodel.retarget.transfer import RestFrames
from motionstore.errors import TimedOut, Unavailable
from tests.api.conftest import Api
from tests.api.test_models_api import trained  # noqa: F401  (the fixture)
from tests.api.test_motions_flow import upload
from tests.motionmodel.io.gltf_validator import validate

WALK = "walk/bandai2/dataset-2_walk_normal_001.bvh"
CMU = "walk/cmu_cgspeed/02_01.bvh"
TOLERANCE = 0.02  # of the rig's leg length: the bound for hands, feet and head
# Bandai's joints as Mixamo names them (its chest is Spine2, the collar bones LeftShoulder).
MIXAMO_NAMES = {
    "joint_Root": "Root",
    "Hips": "Hips",
    "Spine": "Spine",
    "Chest": "Spine2",
    "Neck": "Neck",
    "Head": "Head",
    **{
        f"{bandai}_{side[0]}": f"{side}{mixamo}"
        for side in ("Left", "Right")
        for bandai, mixamo in (
            ("Shoulder", "Shoulder"),
            ("UpperArm", "Arm"),
            ("LowerArm", "ForeArm"),
            ("Hand", "Hand"),
            ("UpperLeg", "UpLeg"),
            ("LowerLeg", "Leg"),
            ("Foot", "Foot"),
            ("Toes", "ToeBase"),
        )
    },
}


def mixamo_hierarchy(bandai_bvh: str) -> str:
    """The Bandai take's HIERARCHY alone (a rig needs no frames) with Mixamo's joint names."""
    hierarchy = bandai_bvh[: bandai_bvh.index("MOTION")]
    return re.sub(
        r"^(\s*(?:ROOT|JOINT)\s+)(\S+)",
        lambda m: m.group(1) + "mixamorig:" + MIXAMO_NAMES[m.group(2)],
        hierarchy,
        flags=re.M,
    )


def upload_rig(api: Api, filename: str, data: bytes, **form: str) -> dict[str, Any]:
    r = api.client.post(
        "/v1/rigs",
        headers=api.auth(),
        files={"file": (filename, data, "application/octet-stream")},
        data=form,
    )
    assert r.status_code == 201, r.text
    assert r.headers["Location"] == f"/v1/rigs/{r.json()['id']}"
    body: dict[str, Any] = r.json()
    return body


@pytest.fixture
def walk(mocap_dir: Path) -> Motion:
    return mm.read_bvh(mocap_dir / WALK)


@pytest.fixture
def rigs(api: Api, mocap_dir: Path) -> dict[str, dict[str, Any]]:
    mixamo = mixamo_hierarchy((mocap_dir / WALK).read_text())
    return {
        "mixamo": upload_rig(api, "mixamo_character.bvh", mixamo.encode()),
        "cmu": upload_rig(api, "02_01.bvh", (mocap_dir / CMU).read_bytes()),
    }


def rig_of(out: Motion) -> Rig:
    return Rig.of(out.skeleton)


def check_on_rig(
    source: Motion, out: Motion, rig: dict[str, Any], joint_map: dict[str, str] | None = None
) -> None:
    """``out`` is ``source`` performed by ``rig``: its joints, hands/feet/head within 2% of the
    rig's leg length of where the source's put them (scaled), and no new foot sliding."""
    assert list(out.skeleton.names) == [j["name"] for j in rig["hierarchy"]]
    assert out.n_joints == rig["joints"] and out.n_frames == source.n_frames
    target = rig_of(out)
    match = correspond(source.skeleton, out.skeleton, joint_map)
    leg = RestFrames.of(target, {r: t for r, (_, t) in match.roles.items()}).leg_length
    assert leg == pytest.approx(rig["leg_length_m"], rel=1e-3)
    worst = {k: float(e.max()) / leg for k, e in effector_errors(source, out, match, target).items()}
    assert max(worst.values()) < TOLERANCE, worst
    # Issue 2's measure: at most one more skating frame step than the source (a 2.5 cm
    # threshold on lift-off steps of 2.4-2.6 cm, which a stride scaled by 1.04 can cross).
    assert skating_ratio(out) <= skating_ratio(source) + 1.0 / (source.n_frames - 1) + 1e-12


# -- the resource -------------------------------------------------------------------------------


def test_uploaded_rigs_show_their_joints_family_leg_and_map(
    api: Api, rigs: dict[str, dict[str, Any]]
) -> None:
    mixamo, cmu = rigs["mixamo"], rigs["cmu"]
    assert (mixamo["joints"], mixamo["family"], mixamo["source_format"]) == (22, "motionbuilder", "bvh")
    assert mixamo["roles"]["chest"] == "mixamorig:Spine2"
    assert mixamo["roles"]["left_thigh"] == "mixamorig:LeftUpLeg"
    assert (cmu["joints"], cmu["family"]) == (31, "motionbuilder")
    assert cmu["leg_length_m"] == pytest.approx(0.84, abs=0.03)
    assert cmu["hierarchy"][0] == {"name": "Hips", "parent": -1}
    got = api.client.get(f"/v1/rigs/{cmu['id']}", headers=api.auth())
    assert got.status_code == 200 and got.json() == cmu
    assert api.client.get(f"/v1/rigs/{cmu['id']}", headers=api.auth(api.other_key)).status_code == 404


def test_the_list_holds_the_builtin_rigs_then_the_tenants(api: Api, rigs: dict[str, dict[str, Any]]) -> None:
    page = api.client.get("/v1/rigs", headers=api.auth()).json()
    ids = [item["id"] for item in page["items"]]
    builtin = sorted(BUILTIN_RIGS)  # the shared data holds every one
    assert ids == [*builtin, rigs["mixamo"]["id"], rigs["cmu"]["id"]]
    assert page["total"] == len(builtin) + 2
    families = {item["id"]: item["family"] for item in page["items"]}
    assert families["builtin:bandai"] == "bandai" and families["builtin:iclone"] == "iclone"
    window = api.client.get("/v1/rigs", headers=api.auth(), params={"offset": len(builtin) - 1, "limit": 2})
    assert [i["id"] for i in window.json()["items"]] == [builtin[-1], rigs["mixamo"]["id"]]
    other = api.client.get("/v1/rigs", headers=api.auth(api.other_key)).json()
    assert other["total"] == len(builtin)
    mixamo = api.client.get("/v1/rigs/builtin:mixamo", headers=api.auth()).json()
    assert mixamo["builtin"] and mixamo["created_at"] is None and mixamo["roles"]["hips"] == "mixamorig:Hips"


def test_delete_removes_the_rig_and_its_file(api: Api, rigs: dict[str, dict[str, Any]]) -> None:
    before = api.stored_blobs()
    rig_id = rigs["cmu"]["id"]
    assert api.client.delete(f"/v1/rigs/{rig_id}", headers=api.auth(api.other_key)).status_code == 404
    assert api.client.delete(f"/v1/rigs/{rig_id}", headers=api.auth()).status_code == 204
    assert api.client.get(f"/v1/rigs/{rig_id}", headers=api.auth()).status_code == 404
    assert len(api.stored_blobs()) == len(before) - 1
    builtin = api.client.delete("/v1/rigs/builtin:cmu", headers=api.auth())
    assert builtin.status_code == 409 and builtin.json()["type"] == "/problems/conflict"


def test_bad_rig_files_are_422_naming_file_and_line_and_store_nothing(api: Api, mocap_dir: Path) -> None:
    good = mixamo_hierarchy((mocap_dir / WALK).read_text())
    broken = good.replace("OFFSET", "OFSET", 1)
    line = good[: good.index("OFFSET")].count("\n") + 1
    legless = good.replace("mixamorig:LeftUpLeg", "thigh.L.001").replace("mixamorig:RightLeg", "shin.R.002")
    cases: list[tuple[str, bytes, dict[str, str], str]] = [
        ("broken.bvh", broken.encode(), {}, f"line {line}"),
        ("legless.bvh", legless.encode(), {}, "left_thigh, right_shin"),
        (
            "mapped.bvh",
            good.encode(),
            {"joint_map": '{"nope": "left_thigh"}'},
            "'nope' is not a joint of the rig",
        ),
        ("mapped.bvh", good.encode(), {"joint_map": '{"mixamorig:Head": "LeftShoulder"}'}, "ambiguous"),
        ("mapped.bvh", good.encode(), {"joint_map": '{"mixamorig:Head": "Nose"}'}, "neither a role"),
        ("mapped.bvh", good.encode(), {"joint_map": '{"a": '}, "not valid JSON"),
        ("empty.glb", b"glTF\x02\x00\x00\x00", {}, "empty.glb"),
    ]
    for name, data, form, says in cases:
        r = api.client.post(
            "/v1/rigs",
            headers=api.auth(),
            files={"file": (name, data, "application/octet-stream")},
            data=form,
        )
        assert r.status_code == 422, (name, r.text)
        body = r.json()
        assert body["type"] == "/problems/invalid-input" and says in body["detail"], (name, body)
        assert body["errors"][0]["file"] in (name, "joint_map")
    first = api.client.post(
        "/v1/rigs", headers=api.auth(), files={"file": ("broken.bvh", broken.encode(), "text/plain")}
    ).json()
    assert first["errors"][0]["line"] == line
    assert api.stored_blobs() == []
    assert api.client.get("/v1/rigs", headers=api.auth()).json()["total"] == len(BUILTIN_RIGS)


def test_an_explicit_map_names_the_joints_the_names_miss(api: Api, mocap_dir: Path, walk: Motion) -> None:
    good = mixamo_hierarchy((mocap_dir / WALK).read_text())
    legless = good.replace("mixamorig:LeftUpLeg", "thigh.L.001").replace("mixamorig:RightLeg", "shin.R.002")
    rig = upload_rig(
        api,
        "mapped.bvh",
        legless.encode(),
        joint_map='{"thigh.L.001": "UpperLeg_L", "shin.R.002": "right_shin"}',
    )
    assert rig["joint_map"] == {"thigh.L.001": "UpperLeg_L", "shin.R.002": "right_shin"}
    assert (rig["roles"]["left_thigh"], rig["roles"]["right_shin"]) == ("thigh.L.001", "shin.R.002")
    motion = upload(api, mocap_dir / WALK)
    r = api.client.get(f"/v1/motions/{motion['id']}/bvh", headers=api.auth(), params={"rig": rig["id"]})
    assert r.status_code == 200, r.text
    check_on_rig(walk, mm.read_bvh(r.content), rig, {"UpperLeg_L": "thigh.L.001", "LowerLeg_R": "shin.R.002"})


def test_a_glb_rig_is_its_skins_joints(api: Api, mocap_dir: Path, walk: Motion) -> None:
    cmu = mm.read_bvh(mocap_dir / CMU)
    rig = upload_rig(api, "cmu.glb", glb_bytes(slice_frames(cmu, 0, 2)), name="cmu character")
    assert (rig["name"], rig["source_format"], rig["joints"]) == ("cmu character", "glb", 31)
    assert [j["name"] for j in rig["hierarchy"]] == list(cmu.skeleton.names)
    motion = upload(api, mocap_dir / WALK)
    r = api.client.get(f"/v1/motions/{motion['id']}/glb", headers=api.auth(), params={"rig": rig["id"]})
    assert r.status_code == 200, r.text
    check_on_rig(walk, read_glb_motion(r.content), rig)
    unskinned = api.client.post(
        "/v1/rigs",
        headers=api.auth(),
        files={"file": ("no_skin.glb", pack_glb({"asset": {"version": "2.0"}}, b""), "model/gltf-binary")},
    )
    assert unskinned.status_code == 422 and "no skin" in unskinned.json()["detail"]


# -- rig= on a stored motion ---------------------------------------------------------------------


def test_a_stored_walk_on_the_uploaded_rigs_as_bvh_and_glb(
    api: Api, rigs: dict[str, dict[str, Any]], mocap_dir: Path, walk: Motion, tmp_path: Path
) -> None:
    motion = upload(api, mocap_dir / WALK)
    for rig in rigs.values():
        bvh = api.client.get(f"/v1/motions/{motion['id']}/bvh", headers=api.auth(), params={"rig": rig["id"]})
        assert bvh.status_code == 200 and bvh.headers["content-type"].startswith("application/x-bvh")
        on_rig = mm.read_bvh(bvh.content)
        check_on_rig(walk, on_rig, rig)
        glb = api.client.get(f"/v1/motions/{motion['id']}/glb", headers=api.auth(), params={"rig": rig["id"]})
        assert glb.status_code == 200 and glb.headers["content-type"] == "model/gltf-binary"
        from_glb = read_glb_motion(glb.content)
        assert list(from_glb.skeleton.names) == list(on_rig.skeleton.names)
        assert np.abs(forward_kinematics(from_glb) - forward_kinematics(on_rig)).max() < 1e-3
        (tmp_path / f"{rig['name']}.glb").write_bytes(glb.content)
    reports = validate(sorted(tmp_path.glob("*.glb")))
    assert len(reports) == len(rigs)
    for file, report in reports.items():
        assert (report["numErrors"], report["numWarnings"]) == (0, 0), (file, report["messages"])
    # A built-in rig by its id, and the previews take a rig too.
    cmu = api.client.get(f"/v1/motions/{motion['id']}/bvh", headers=api.auth(), params={"rig": "builtin:cmu"})
    assert mm.read_bvh(cmu.content).skeleton.names == mm.read_bvh(mocap_dir / CMU).skeleton.names
    png = api.client.get(
        f"/v1/motions/{motion['id']}/preview.png", headers=api.auth(), params={"rig": "builtin:iclone"}
    )
    assert png.status_code == 200 and png.content[:4] == b"\x89PNG"


def test_unknown_rigs_are_404_and_unmappable_motions_422(
    api: Api, rigs: dict[str, dict[str, Any]], mocap_dir: Path
) -> None:
    motion = upload(api, mocap_dir / WALK)
    url = f"/v1/motions/{motion['id']}/glb"
    for rig in ("builtin:nope", "3f1b2f2e-0000-4000-8000-000000000000", "not-an-id"):
        r = api.client.get(url, headers=api.auth(), params={"rig": rig})
        assert r.status_code == 404 and r.json()["type"] == "/problems/not-found", r.text
    other = api.client.get(url, headers=api.auth(api.other_key), params={"rig": rigs["cmu"]["id"]})
    assert other.status_code == 404
    # A stored clip whose legs no naming family knows cannot drive a rig: 422 naming the parts.
    text = (
        (mocap_dir / WALK)
        .read_text()
        .replace("UpperLeg_L", "thigh.L.001")
        .replace("LowerLeg_R", "shin.R.002")
    )
    odd = api.client.post(
        "/v1/motions", headers=api.auth(), files={"file": ("odd.bvh", text.encode(), "text/plain")}
    ).json()
    r = api.client.get(f"/v1/motions/{odd['id']}/bvh", headers=api.auth(), params={"rig": rigs["cmu"]["id"]})
    assert r.status_code == 422, r.text
    assert "left_thigh, right_shin" in r.json()["detail"] and r.json()["errors"][0]["field"] == "rig"


# -- FBX ------------------------------------------------------------------------------------------


def blender_check(data: bytes, motion_frames: int, names: list[str], tmp_path: Path) -> None:
    from tests.motionmodel.io.test_fbx import inspect_fbx

    (armature,) = inspect_fbx(data, 30.0, [0, motion_frames - 1], tmp_path)
    assert armature["bones"] == names
    assert armature["frame_range"] == [0.0, float(motion_frames - 1)]
    assert armature["keys"] == [motion_frames]


def test_a_stored_walk_as_fbx_on_a_rig_imports_in_blender(
    api: Api, rigs: dict[str, dict[str, Any]], mocap_dir: Path, walk: Motion, tmp_path: Path
) -> None:
    from tests.motionmodel.io.test_fbx import blender

    blender()
    motion = upload(api, mocap_dir / WALK)
    r = api.client.get(
        f"/v1/motions/{motion['id']}/fbx", headers=api.auth(), params={"rig": rigs["cmu"]["id"]}
    )
    assert r.status_code == 200, r.text
    assert r.headers["content-type"] == "model/vnd.autodesk.fbx"
    assert r.headers["content-disposition"] == f'attachment; filename="{Path(WALK).stem}.fbx"'
    assert r.content[:18] == b"Kaydara FBX Binary"
    blender_check(r.content, walk.n_frames, [j["name"] for j in rigs["cmu"]["hierarchy"]], tmp_path)


def test_fbx_requests_beyond_the_pool_are_503_and_past_the_limit_504() -> None:
    release = threading.Event()
    pool = FBXPool(workers=1, waiting=0, timeout_s=30.0)
    busy = threading.Thread(target=pool.run, args=(lambda: release.wait(30) and b"done",))
    busy.start()
    try:
        while pool._slots._value != 0:  # type: ignore[attr-defined]  (the one slot taken)
            threading.Event().wait(0.01)
        with pytest.raises(Unavailable, match="1 FBX converters are busy"):
            pool.run(lambda: b"never")
    finally:
        release.set()
        busy.join()
    assert pool.run(lambda: b"free again") == b"free again"
    slow = FBXPool(workers=1, waiting=1, timeout_s=0.05)
    with pytest.raises(TimedOut, match=r"within 0\.05 s"):
        slow.run(lambda: threading.Event().wait(1.0) or b"late")
    pool.close()
    slow.close()


# -- a synthesis on rigs ------------------------------------------------------------------------


def test_a_synthesis_on_the_rigs_as_bvh_glb_and_fbx(
    trained: tuple[Api, str, list[str]],  # noqa: F811  (the imported fixture)
    rigs: dict[str, dict[str, Any]],
    tmp_path: Path,
) -> None:
    api, model_id, _ = trained
    url = f"/v1/models/{model_id}/synthesize"
    body = {"knobs": {"speed": 1.1}, "cycles": 3, "seed": 1}
    plain = api.client.post(url, headers=api.auth(), json=body)
    assert plain.status_code == 200, plain.text
    source = mm.read_bvh(plain.content)
    for rig in rigs.values():
        bvh = api.client.post(url, headers=api.auth(), json=body, params={"rig": rig["id"]})
        assert bvh.status_code == 200, bvh.text
        check_on_rig(source, mm.read_bvh(bvh.content), rig)
        glb = api.client.post(url, headers=api.auth(), json=body, params={"rig": rig["id"], "format": "glb"})
        assert glb.headers["content-type"] == "model/gltf-binary"
        assert list(read_glb_motion(glb.content).skeleton.names) == [j["name"] for j in rig["hierarchy"]]
    from tests.motionmodel.io.test_fbx import blender

    blender()
    fbx = api.client.post(
        url,
        headers={**api.auth(), "Accept": "model/vnd.autodesk.fbx"},
        json=body,
        params={"rig": rigs["mixamo"]["id"]},
    )
    assert fbx.status_code == 200, fbx.text
    assert fbx.headers["content-type"] == "model/vnd.autodesk.fbx"
    blender_check(fbx.content, source.n_frames, [j["name"] for j in rigs["mixamo"]["hierarchy"]], tmp_path)
