"""Run inside Blender (``blender -b --python fbx_blender.py -- IN.glb OUT.fbx FPS FRAMES``): GLB to FBX.

Not imported by motionmodel: :mod:`motionmodel.io.fbx` hands this file to Blender's own Python,
where ``bpy`` exists. It imports the GLB with Blender's glTF importer and writes every armature,
its skinned mesh and the animation baked at every frame with Blender's FBX exporter.
"""

from __future__ import annotations

import sys


def main(argv: list[str]) -> None:
    import bpy
    import numpy

    # Debian bookworm pairs Blender 3.4's glTF importer, which still says ``np.bool``, with
    # numpy 1.24, which removed that alias (the importer was fixed in Blender 3.5).
    if "bool" not in numpy.__dict__:
        setattr(numpy, "bool", bool)  # noqa: B010 (mypy knows numpy 2, where np.bool is a type)

    glb_path, fbx_path, fps_text, frames_text = argv
    fps, n_frames = float(fps_text), int(frames_text)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    # Frame k of the file sits at k / fps seconds: with the scene's rate set to the file's
    # (an integer rate over a base for 29.97 or 30.00003) every key lands on a whole frame.
    rate = max(1, round(fps))
    scene.render.fps = rate
    scene.render.fps_base = rate / fps
    bpy.ops.import_scene.gltf(filepath=glb_path)
    armatures = [obj for obj in scene.objects if obj.type == "ARMATURE"]
    if not armatures:
        raise SystemExit("the GLB holds no skinned character (no armature after import)")
    scene.frame_start = 0
    scene.frame_end = max(0, n_frames - 1)
    bpy.ops.export_scene.fbx(
        filepath=fbx_path,
        use_selection=False,
        object_types={"ARMATURE", "MESH", "EMPTY"},
        add_leaf_bones=False,
        bake_anim=True,
        bake_anim_use_all_bones=True,
        bake_anim_use_nla_strips=False,
        bake_anim_use_all_actions=False,
        bake_anim_force_startend_keying=True,
        # Every frame keyed: simplification would drop keys a game engine then interpolates.
        bake_anim_simplify_factor=0.0,
        bake_anim_step=1.0,
        axis_forward="-Z",
        axis_up="Y",
        apply_unit_scale=True,
        apply_scale_options="FBX_SCALE_NONE",
        path_mode="AUTO",
    )
    print(f"motionmodel-fbx: {len(armatures)} armatures, frames 0..{scene.frame_end} at {fps:g} fps")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1 :])
