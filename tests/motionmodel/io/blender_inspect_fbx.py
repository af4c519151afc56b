"""Run inside Blender (``blender -b --python THIS -- FILE.fbx FPS F1,F2,...``): what an FBX holds, as JSON.

Imports the file with Blender's FBX importer (no animation offset) and prints one line
``motionmodel-inspect {...}``: per armature its bones, the action's frame range and key counts,
the meshes skinned to it with their vertex groups, and every bone's world head position at the
requested frames (Blender's Z-up world, metres).
"""

import json
import sys


def main(argv):
    import bpy

    fbx_path, fps_text, frames_text = argv[:3]
    fps, frames = float(fps_text), [int(f) for f in frames_text.split(",")]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    rate = max(1, round(fps))
    scene.render.fps, scene.render.fps_base = rate, rate / fps
    bpy.ops.import_scene.fbx(filepath=fbx_path, anim_offset=0.0)
    out = {"armatures": []}
    for arm in (o for o in scene.objects if o.type == "ARMATURE"):
        action = arm.animation_data.action if arm.animation_data else None
        meshes = [
            o
            for o in scene.objects
            if o.type == "MESH" and any(m.type == "ARMATURE" and m.object == arm for m in o.modifiers)
        ]
        entry = {
            "name": arm.name,
            "bones": [b.name for b in arm.data.bones],
            "frame_range": list(action.frame_range) if action else None,
            "keys": sorted({len(fc.keyframe_points) for fc in action.fcurves}) if action else [],
            "meshes": [
                {
                    "name": m.name,
                    "vertices": len(m.data.vertices),
                    "groups": sorted(g.name for g in m.vertex_groups),
                }
                for m in meshes
            ],
            "heads": {},
        }
        for f in frames:
            scene.frame_set(f)
            entry["heads"][str(f)] = {pb.name: list(arm.matrix_world @ pb.head) for pb in arm.pose.bones}
        out["armatures"].append(entry)
    print("motionmodel-inspect " + json.dumps(out))


main(sys.argv[sys.argv.index("--") + 1 :])
