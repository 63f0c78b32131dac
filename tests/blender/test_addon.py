"""Headless test of the Blender add-on (lib/python/blender/cagex_blender).

blender -b --factory-startup --python-exit-code 1 --python test_addon.py -- ADDON.zip CAGEX EXAMPLES WORKDIR

Installs the add-on zip, imports the example OBJs (quadruped rest and gallop,
the long-necked target), runs "Transfer pose through a cage" with two objects
and with two shape keys of one object, and checks the shape keys (count,
positions against the frames `cagex run` writes, keyframes) and the cage
objects. Blender stores positions as float32, so the add-on's inputs are the
OBJ coordinates rounded to float32 and its results are compared with the
command line's within 1e-5 of the target's bounding-box diagonal.
"""
import json
import os
import subprocess
import sys
import traceback

import bpy
import numpy as np

args = sys.argv[sys.argv.index("--") + 1:]
ZIP, CLI, EXAMPLES, WORK = args
FRAMES = 3
PARAMS = dict(interpolation_frames=FRAMES, interpolation_method="geodesic", detail_enabled=True)
CLI_PARAMS = ["--frames", str(FRAMES), "--interp", "geodesic", "--optimize"]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def import_obj(name):
    path = os.path.join(EXAMPLES, name + ".obj")
    before = set(bpy.data.objects)
    # Y forward, Z up: the file's coordinates unchanged (no axis conversion).
    bpy.ops.wm.obj_import(filepath=path, forward_axis="Y", up_axis="Z")
    (obj,) = set(bpy.data.objects) - before
    obj.name = name
    return obj


def positions(data):
    co = np.empty(len(data) * 3, dtype=np.float32)
    data.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def read_obj_vertices(path):
    return np.array([[float(x) for x in line.split()[1:4]] for line in open(path) if line.startswith("v ")])


def main():
    bpy.ops.preferences.addon_install(filepath=ZIP)
    bpy.ops.preferences.addon_enable(module="cagex_blender")
    try:
        bpy.ops.object.cagex_transfer_pose.get_rna_type()
        registered = True
    except KeyError:
        registered = False
    check(registered, "the operator is registered")
    # The module the add-on runs is the build's copy inside the installed zip
    # (not one installed elsewhere on Blender's sys.path).
    module = sys.modules.get("cagex")
    where = os.path.realpath(getattr(module, "__file__", "") or "")
    check(where.startswith(os.path.realpath(os.environ["BLENDER_USER_SCRIPTS"])),
          "the add-on uses the cagex module of its zip ({})".format(where))
    menu = "".join(getattr(f, "__name__", "") for f in bpy.types.VIEW3D_MT_object._dyn_ui_initialize())
    check("_menu" in menu, "the operator is in the 3D view's Object menu")

    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    s0 = import_obj("quadruped-rest")
    s1 = import_obj("quadruped-gallop")
    t0 = import_obj("longneck-rest")
    file_V = read_obj_vertices(os.path.join(EXAMPLES, "longneck-rest.obj"))
    check(np.array_equal(positions(t0.data.vertices), file_V.astype(np.float32).astype(np.float64)),
          "the importer keeps the OBJ's vertex order and coordinates")

    # The command line on the same example.
    out = os.path.join(WORK, "cli")
    subprocess.run([CLI, "run", "--s0", os.path.join(EXAMPLES, "quadruped-rest.obj"),
                    "--s1", os.path.join(EXAMPLES, "quadruped-gallop.obj"),
                    "--t0", os.path.join(EXAMPLES, "longneck-rest.obj"), "--out", out, "--quiet"] + CLI_PARAMS,
                   check=True)
    cli_frames = [read_obj_vertices(os.path.join(out, f))
                  for f in sorted(f for f in os.listdir(out) if f.startswith("frame_"))]
    check(len(cli_frames) == FRAMES + 2, "the command line wrote {} frames".format(FRAMES + 2))
    diag = np.linalg.norm(file_V.max(0) - file_V.min(0))

    result = bpy.ops.object.cagex_transfer_pose(source="OBJECTS", s0=s0.name, s1=s1.name, target=t0.name,
                                                frame_start=1, frame_step=10, add_cage=True, **PARAMS)
    check(result == {"FINISHED"}, "the operator finished: {}".format(result))
    keys = t0.data.shape_keys.key_blocks
    check(len(keys) == 1 + FRAMES + 2, "{} shape keys: Basis and one per frame (got {})".format(
        1 + FRAMES + 2, len(keys)))
    worst = 0.0
    for i, X in enumerate(cli_frames):
        key = keys.get("cagex_frame_{:03d}".format(i))
        check(key is not None, "shape key cagex_frame_{:03d}".format(i))
        if key is not None:
            worst = max(worst, np.abs(positions(key.data) - X).max() / diag)
    print("largest difference to the command line's frames: {:.3g} of the diagonal".format(worst))
    check(worst < 1e-5, "shape keys equal the command line's frames within 1e-5 of the diagonal")

    # Keyed on the timeline: frame i fully on at 1 + 10 i, the others off.
    scene = bpy.context.scene
    for i in range(FRAMES + 2):
        scene.frame_set(1 + 10 * i)
        values = [keys["cagex_frame_{:03d}".format(j)].value for j in range(FRAMES + 2)]
        check(values == [1.0 if j == i else 0.0 for j in range(FRAMES + 2)],
              "at frame {} only cagex_frame_{:03d} is on ({})".format(1 + 10 * i, i, values))
    check(scene.frame_end >= 1 + 10 * (FRAMES + 1), "the scene's range covers the path")
    cage = bpy.data.objects.get("cagex cage")
    with open(os.path.join(out, "metrics.json")) as f:
        cage_vertices = json.load(f)["cage"]["vertices"]
    check(cage is not None and cage.display_type == "WIRE" and len(cage.data.vertices) == cage_vertices,
          "the cage is added as a wireframe object of the command line's {} vertices".format(cage_vertices))
    check(bpy.data.objects.get("cagex cage (deformed)") is not None, "the deformed cage is added")

    # S0 and S1 as two shape keys of one object give the same shape keys.
    src = s0.copy()
    src.data = s0.data.copy()
    src.name = "quadruped-keys"
    bpy.context.collection.objects.link(src)
    src.shape_key_add(name="Basis", from_mix=False)
    gallop = src.shape_key_add(name="gallop", from_mix=False)
    gallop.data.foreach_set("co", positions(s1.data.vertices).astype(np.float32).ravel())
    t0b = t0.copy()
    t0b.data = t0.data.copy()
    t0b.shape_key_clear()
    t0b.name = "longneck-2"
    bpy.context.collection.objects.link(t0b)
    result = bpy.ops.object.cagex_transfer_pose(source="SHAPE_KEYS", s0=src.name, s0_key="Basis", s1_key="gallop",
                                                target=t0b.name, **PARAMS)
    check(result == {"FINISHED"}, "the operator finished with shape keys as sources")
    keys_b = t0b.data.shape_keys.key_blocks
    check(len(keys_b) == len(keys) and all(
        np.array_equal(positions(keys_b[k.name].data), positions(k.data)) for k in keys),
        "shape keys as sources give the same result as two objects")

    # A bad choice is refused with lib/core's message, nothing is added.
    t0c = t0b.copy()
    t0c.data = t0b.data.copy()
    t0c.shape_key_clear()
    bpy.context.collection.objects.link(t0c)
    try:
        result = bpy.ops.object.cagex_transfer_pose(source="OBJECTS", s0=s0.name, s1=t0.name, target=t0c.name)
    except RuntimeError as e:  # the operator's ERROR report, raised in background mode
        result = str(e)
    check("the poses must be isomorphic" in str(result) or "has " in str(result),
          "mismatched sources are refused: {}".format(result))
    check(t0c.data.shape_keys is None, "and nothing is added to the target")


try:
    main()
except Exception:
    traceback.print_exc()
    failures.append("exception")
print("blender_addon: {} failure(s)".format(len(failures)))
sys.exit(1 if failures else 0)
