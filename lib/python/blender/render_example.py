"""Renders the README's Blender picture: the add-on on the bundled example.

scripts/with-display.sh blender -b --factory-startup --python lib/python/blender/render_example.py -- \
    build/lib/python/cagex_blender.zip resources/examples resources/screenshots/blender-addon.png

Installs the add-on zip (in a throw-away user scripts folder when
BLENDER_USER_SCRIPTS is set), imports S0, S1 and T0, runs "Transfer pose
through a cage" with the defaults and the cage, then shows, left to right,
S0, S1, T0 and T0 with its shape keys at the last frame of the path inside
the deformed cage, and renders with Workbench (which needs an OpenGL
context: an X display, Xvfb is fine).
"""
import math
import os
import sys

import bpy
from mathutils import Matrix, Vector

ZIP, EXAMPLES, PNG = sys.argv[sys.argv.index("--") + 1:]

bpy.ops.preferences.addon_install(filepath=ZIP)
bpy.ops.preferences.addon_enable(module="cagex_blender")
for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)


def import_obj(name):
    before = set(bpy.data.objects)
    bpy.ops.wm.obj_import(filepath=os.path.join(EXAMPLES, name + ".obj"), forward_axis="Y", up_axis="Z")
    (obj,) = set(bpy.data.objects) - before
    obj.name = name
    return obj


s0, s1, t0 = import_obj("quadruped-rest"), import_obj("quadruped-gallop"), import_obj("longneck-rest")
rest = t0.copy()
rest.data = t0.data.copy()
rest.name = "longneck (T0)"
bpy.context.collection.objects.link(rest)
frames = 3
assert bpy.ops.object.cagex_transfer_pose(source="OBJECTS", s0=s0.name, s1=s1.name, target=t0.name,
                                          interpolation_frames=frames, add_cage=True,
                                          frame_start=1, frame_step=10) == {"FINISHED"}
bpy.data.objects["cagex cage"].hide_render = True
cage = bpy.data.objects["cagex cage (deformed)"]
cage.hide_render = False
# A render draws faces, not the viewport's wireframe: thin tubes along the
# cage's edges instead, so that the result inside stays visible.
wire = cage.modifiers.new("wire", "WIREFRAME")
wire.thickness = 0.012
wire.use_replace = True

# The example is Y-up (OBJ): stand everything up and put the four side by side.
up = Matrix.Rotation(math.radians(90), 4, "X")
for x, obj in zip((-4.8, -1.6, 1.6, 4.8), (s0, s1, rest, t0)):
    obj.matrix_world = Matrix.Translation((x, 0, 0)) @ up
cage.matrix_world = t0.matrix_world
for obj, colour in ((s0, (0.55, 0.62, 0.75, 1)), (s1, (0.55, 0.62, 0.75, 1)), (rest, (0.85, 0.6, 0.35, 1)),
                    (t0, (0.9, 0.5, 0.2, 1)), (cage, (0.1, 0.1, 0.1, 1))):
    obj.color = colour

# A caption under each model.
for x, text in zip((-4.8, -1.6, 1.6, 4.8), ("S0 (rest)", "S1 (posed)", "T0 (target)", "result: shape keys")):
    curve = bpy.data.curves.new(text, "FONT")
    curve.body = text
    curve.align_x = "CENTER"
    curve.size = 0.32
    label = bpy.data.objects.new(text, curve)
    label.matrix_world = Matrix.Translation((x, 0, -0.75)) @ up
    label.color = (0.15, 0.15, 0.15, 1)
    bpy.context.collection.objects.link(label)

scene = bpy.context.scene
scene.frame_set(1 + 10 * (frames + 1))  # the last frame: the detail-optimised result
scene.render.engine = "BLENDER_WORKBENCH"
scene.display.shading.light = "STUDIO"
scene.display.shading.color_type = "OBJECT"
scene.display.shading.show_cavity = True
scene.render.resolution_x, scene.render.resolution_y = 1600, 560
scene.render.film_transparent = False
scene.world = scene.world or bpy.data.worlds.new("World")
scene.world.color = (1, 1, 1)
cam_data = bpy.data.cameras.new("camera")
cam_data.type = "ORTHO"
cam_data.ortho_scale = 13.6
cam = bpy.data.objects.new("camera", cam_data)
bpy.context.collection.objects.link(cam)
cam.location = Vector((0.35, -20, 1.0))
cam.rotation_euler = (math.radians(90), 0, 0)
scene.camera = cam
scene.render.filepath = PNG
bpy.ops.render.render(write_still=True)
print("wrote", PNG)
