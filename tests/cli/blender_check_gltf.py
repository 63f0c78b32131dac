# Run inside Blender (blender -b --factory-startup --python THIS -- ARGS): imports a
# glTF written by `cagex export`/`cagex run --export-gltf` with Blender's own
# importer and checks what a user would get: one mesh object, the rest mesh's
# vertex count, one shape key per frame (plus Basis), a keyed action covering
# every frame, and the vertex positions of a few frames against the OBJ frames.
# usage: ... -- FILE.glb FPS REST.obj FRAME_0.obj FRAME_1.obj ...
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 glTF importer (io_scene_gltf2/blender/imp/
# gltf2_blender_mesh.py, line 612) still uses numpy.bool, which numpy 1.24
# removed: every glTF import fails with "module 'numpy' has no attribute
# 'bool'". The alias it meant is the builtin bool (README: the same line in
# Blender's Python console before importing by hand).
if "bool" not in vars(numpy):
    try:
        numpy.bool = bool
    except Exception:
        pass

args = sys.argv[sys.argv.index("--") + 1:]
path, fps, rest_obj, frame_objs = args[0], float(args[1]), args[2], args[3:]


def read_obj(p):
    with open(p) as f:
        return [tuple(map(float, line.split()[1:4])) for line in f if line.startswith("v ")]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.scene.render.fps = int(round(fps))
bpy.ops.import_scene.gltf(filepath=path)
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
if len(meshes) != 1:
    fail("expected one mesh object, got %d" % len(meshes))
obj = meshes[0]
rest = read_obj(rest_obj)
mesh = obj.data
if len(mesh.vertices) != len(rest):
    fail("Blender has %d vertices, the rest mesh %d" % (len(mesh.vertices), len(rest)))
keys = mesh.shape_keys
if keys is None or len(keys.key_blocks) != len(frame_objs) + 1:
    fail("expected %d shape keys (Basis + one per frame), got %s"
         % (len(frame_objs) + 1, 0 if keys is None else len(keys.key_blocks)))
action = keys.animation_data.action if keys.animation_data else None
if action is None:
    fail("the shape keys have no action")
start, end = action.frame_range
if round(end - start) != len(frame_objs) - 1:
    fail("the action spans frames %g..%g, expected %d frames" % (start, end, len(frame_objs)))
print("ok: %s: object '%s', %d vertices, %d shape keys, action frames %g..%g"
      % (path, obj.name, len(mesh.vertices), len(keys.key_blocks), start, end))

# glTF is +Y up, Blender +Z up: the importer maps (x, y, z) to (x, -z, y).
def to_blender(p):
    return (p[0], -p[2], p[1])


diag = max(max(c[i] for c in rest) - min(c[i] for c in rest) for i in range(3))
picks = sorted(set([0, len(frame_objs) // 2, len(frame_objs) - 1]))
for k in picks:
    frame = read_obj(frame_objs[k])
    block = keys.key_blocks[k + 1]
    worst = max(max(abs(a - b) for a, b in zip(block.data[i].co, to_blender(frame[i]))) for i in range(len(frame)))
    if worst > 1e-5 * diag:
        fail("frame %d (%s): shape key '%s' is %g from the OBJ frame" % (k, frame_objs[k], block.name, worst))
    # The animation shows that frame at its time: its key's weight is 1 there.
    scene = bpy.context.scene
    scene.frame_set(int(round(start)) + k)
    if abs(block.value - 1.0) > 1e-4:
        fail("at frame %d the weight of '%s' is %g, expected 1" % (int(start) + k, block.name, block.value))
    print("ok: frame %d matches the OBJ within %.2g (of diagonal %.3g), weight 1 at frame %d"
          % (k, worst, diag, int(start) + k))
sys.exit(0)
