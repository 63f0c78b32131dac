"""Cage Explorer for Blender: "Transfer pose through a cage" (3D view,
Object menu). Transfers the pose change S0 -> S1 of one model (two objects,
or two shape keys of one object) onto another model, the target, through a
cage around both (Meng et al., "Shape Exploration of 3D Heterogeneous Models
based on Cages"), with the cagex Python module: the result and the
interpolation path become shape keys of the target, one per frame, keyed on
the timeline; the cage can be added as wireframe objects.

The options are lib/core's parameter table (the same names, defaults,
ranges and choices as `cagex run`).
"""

bl_info = {
    "name": "Cage Explorer: transfer pose through a cage",
    "author": "Cage Explorer",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Object > Transfer pose through a cage",
    "description": "Transfer a pose change between different models through a shared cage (cagex)",
    "category": "Animation",
}

import os
import sys
import threading

import bpy
import numpy as np


def _import_cagex():
    """The cagex module: the copy bundled in this add-on's folder (the zip the
    build makes: the module built with this add-on), else an installed one
    (site-packages, PYTHONPATH) when the add-on is used from its source folder."""
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lib")
    if os.path.isdir(os.path.join(here, "cagex")) and here not in sys.path:
        sys.path.insert(0, here)
    import cagex
    return cagex


cagex = _import_cagex()
_TABLE = {p["key"]: p for p in cagex.parameter_table()}


def _enum(key, exclude=()):
    p = _TABLE[key]
    items = [(c, c, "") for c in p["choices"] if c not in exclude]
    return bpy.props.EnumProperty(name=p["label"], description=p["help"], items=items, default=p["default"])


def _number(key, **extra):
    p = _TABLE[key]
    kind = bpy.props.IntProperty if p["type"] == "int" else bpy.props.FloatProperty
    return kind(name=p["label"], description=p["help"], default=p["default"], min=p["minimum"],
                max=p["maximum"], **extra)


def _bool(key):
    p = _TABLE[key]
    return bpy.props.BoolProperty(name=p["label"], description=p["help"], default=p["default"])


# ---- Blender meshes <-> cagex.Mesh (world coordinates, float64)

def _world(obj, co):
    """(N, 3) local coordinates of obj -> world, float64."""
    m = np.array(obj.matrix_world, dtype=np.float64)
    return co @ m[:3, :3].T + m[:3, 3]


def _local(obj, co):
    m = np.array(obj.matrix_world.inverted(), dtype=np.float64)
    return co @ m[:3, :3].T + m[:3, 3]


def _positions(data):
    co = np.empty(len(data) * 3, dtype=np.float32)
    data.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def _faces(mesh):
    n = len(mesh.polygons)
    starts = np.empty(n, dtype=np.int64)
    sizes = np.empty(n, dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", starts)
    mesh.polygons.foreach_get("loop_total", sizes)
    loops = np.empty(len(mesh.loops), dtype=np.int64)
    mesh.loops.foreach_get("vertex_index", loops)
    corners = np.concatenate([loops[s:s + k] for s, k in zip(starts, sizes)]) if n else loops[:0]
    return corners, sizes


def blender_to_cagex(obj, shape_key=None):
    """A cagex.Mesh of obj's mesh (world coordinates): its vertex positions,
    or those of one of its shape keys."""
    mesh = obj.data
    if shape_key:
        keys = mesh.shape_keys
        if keys is None or shape_key not in keys.key_blocks:
            raise ValueError("{} has no shape key '{}'".format(obj.name, shape_key))
        co = _positions(keys.key_blocks[shape_key].data)
    else:
        co = _positions(mesh.vertices)
    corners, sizes = _faces(mesh)
    return cagex.Mesh(_world(obj, co), face_vertices=corners, face_sizes=sizes)


def _add_cage_object(context, name, V, F):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in V], [], [tuple(int(i) for i in f) for f in F])
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    obj.display_type = "WIRE"
    obj.hide_render = True
    context.collection.objects.link(obj)
    return obj


# The operator's options that are run() keywords (the parameter table's).
_RUN_OPTIONS = ("cage_kind", "cage_vertices", "cage_margin", "coordinates_kind", "fit_regularizer", "fit_weight",
                "fit_local_cages", "fit_local_parts", "fit_local_blend", "fit_local_margin", "fit_local_anchor", "refine_enabled", "refine_weight", "detail_enabled", "detail_omega", "interpolation_frames",
                "interpolation_method")


class CAGEX_OT_transfer_pose(bpy.types.Operator):
    """Transfer the pose change S0 -> S1 onto the target through a cage (cagex)"""

    bl_idname = "object.cagex_transfer_pose"
    bl_label = "Transfer pose through a cage"
    bl_options = {"REGISTER", "UNDO"}

    source: bpy.props.EnumProperty(
        name="Source", description="Where S0 and S1 come from",
        items=[("OBJECTS", "Two objects", "S0 and S1 are two objects with the same vertices and faces"),
               ("SHAPE_KEYS", "Shape keys", "S0 and S1 are two shape keys of one object")],
        default="OBJECTS")
    s0: bpy.props.StringProperty(name="S0", description="Source object in its rest pose (or with the shape keys)")
    s1: bpy.props.StringProperty(name="S1", description="Source object in the pose to transfer")
    s0_key: bpy.props.StringProperty(name="S0 key", description="Shape key of the rest pose", default="Basis")
    s1_key: bpy.props.StringProperty(name="S1 key", description="Shape key of the pose to transfer")
    target: bpy.props.StringProperty(name="Target", description="The model that receives the pose (T0)")

    cage_kind: _enum("cage.kind", exclude=("file",))
    cage_vertices: _number("cage.vertices")
    cage_margin: _number("cage.margin")
    coordinates_kind: _enum("coordinates.kind")
    fit_regularizer: _enum("fit.regularizer")
    fit_weight: _number("fit.weight")
    fit_local_cages: _bool("fit.local_cages")
    fit_local_parts: _number("fit.local_parts")
    fit_local_blend: _number("fit.local_blend")
    fit_local_margin: _number("fit.local_margin")
    fit_local_anchor: _number("fit.local_anchor")
    refine_enabled: _bool("refine.enabled")
    refine_weight: _number("refine.weight")
    detail_enabled: _bool("detail.enabled")
    detail_omega: _number("detail.omega")
    interpolation_frames: _number("interpolation.frames")
    interpolation_method: _enum("interpolation.method")
    frame_start: bpy.props.IntProperty(name="First frame", description="Timeline frame of T0", default=1)
    frame_step: bpy.props.IntProperty(name="Frame step", description="Timeline frames between path frames",
                                      default=10, min=1)
    add_cage: bpy.props.BoolProperty(name="Add cage", description="Add the rest and deformed cage as wireframes",
                                     default=False)

    @classmethod
    def poll(cls, context):
        return any(o.type == "MESH" for o in context.scene.objects)

    def invoke(self, context, event):
        selected = [o for o in context.selected_objects if o.type == "MESH"]
        active = context.active_object
        if active is not None and active.type == "MESH" and not self.target:
            self.target = active.name
        others = [o.name for o in selected if o.name != self.target]
        if len(others) >= 2 and not self.s0:
            self.s0, self.s1 = others[0], others[1]
        return context.window_manager.invoke_props_dialog(self, width=420)

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "source", expand=True)
        layout.prop_search(self, "s0", bpy.data, "objects", text="S0" if self.source == "OBJECTS" else "Source")
        if self.source == "OBJECTS":
            layout.prop_search(self, "s1", bpy.data, "objects")
        else:
            obj = bpy.data.objects.get(self.s0)
            if obj is not None and obj.data.shape_keys is not None:
                layout.prop_search(self, "s0_key", obj.data.shape_keys, "key_blocks")
                layout.prop_search(self, "s1_key", obj.data.shape_keys, "key_blocks")
        layout.prop_search(self, "target", bpy.data, "objects")
        col = layout.column(align=True)
        for name in _RUN_OPTIONS + ("frame_start", "frame_step", "add_cage"):
            col.prop(self, name)

    def _sources(self):
        if self.source == "OBJECTS":
            names = [(self.s0, None), (self.s1, None)]
        else:
            names = [(self.s0, self.s0_key), (self.s0, self.s1_key)]
        meshes = []
        for name, key in names:
            obj = bpy.data.objects.get(name)
            if obj is None or obj.type != "MESH":
                raise ValueError("'{}' is not a mesh object".format(name))
            meshes.append(blender_to_cagex(obj, key))
        return meshes

    def execute(self, context):
        target = bpy.data.objects.get(self.target)
        if target is None or target.type != "MESH":
            self.report({"ERROR"}, "'{}' is not a mesh object (choose the target)".format(self.target))
            return {"CANCELLED"}
        wm = context.window_manager
        try:
            s0, s1 = self._sources()
            t0 = blender_to_cagex(target)
            params = {}
            for name in _RUN_OPTIONS:
                value = getattr(self, name)
                # Blender keeps float properties in single precision: 0.1 is
                # passed as 0.1, the value shown, not 0.100000001.
                params[name] = float("%.7g" % value) if isinstance(value, float) else value
            main = threading.main_thread()

            def progress(stage, fraction):
                # Blender's API only from its main thread (stages also report from workers).
                if threading.current_thread() is main:
                    wm.progress_update(int(100 * fraction))
            wm.progress_begin(0, 100)
            try:
                result = cagex.run(s0=s0, s1=s1, t0=t0, progress=progress, **params)
            finally:
                wm.progress_end()
        except (cagex.Error, ValueError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        t = result.targets[0]
        frames = t.frames if t.frames else [t0.V, t.result.V]
        keys = add_frames_as_shape_keys(context.scene, target, frames, self.frame_start, self.frame_step)
        if self.add_cage:
            _add_cage_object(context, "cagex cage", result.cage.V, result.cage.F)
            _add_cage_object(context, "cagex cage (deformed)", result.deformed_cage_V, result.cage.F)
        for w in result.warnings:
            self.report({"WARNING"}, w)
        self.report({"INFO"}, "cagex: {} shape keys on {} (cage {} vertices, fit residual {:.3g})".format(
            len(keys), target.name, result.cage.num_vertices, result.fit.residual_relative))
        return {"FINISHED"}


def add_frames_as_shape_keys(scene, obj, frames, frame_start, frame_step):
    """One shape key per frame (world positions (N, 3) each), keyed so that
    frame i is fully on at frame_start + i * frame_step and off at its
    neighbours' frames; the scene's range is widened to show them all."""
    if obj.data.shape_keys is None:
        obj.shape_key_add(name="Basis", from_mix=False)
    keys = []
    for i, X in enumerate(frames):
        key = obj.shape_key_add(name="cagex_frame_{:03d}".format(i), from_mix=False)
        key.data.foreach_set("co", _local(obj, np.asarray(X)).astype(np.float32).ravel())
        at = frame_start + i * frame_step
        for frame, value in ((at - frame_step, 0.0), (at, 1.0), (at + frame_step, 0.0)):
            if (i == 0 and frame < at) or (i == len(frames) - 1 and frame > at):
                continue
            key.value = value
            key.keyframe_insert("value", frame=frame)
        key.value = 0.0
        keys.append(key)
    scene.frame_start = min(scene.frame_start, frame_start)
    scene.frame_end = max(scene.frame_end, frame_start + (len(frames) - 1) * frame_step)
    return keys


def _menu(self, context):
    self.layout.separator()
    self.layout.operator(CAGEX_OT_transfer_pose.bl_idname, text=CAGEX_OT_transfer_pose.bl_label)


def register():
    bpy.utils.register_class(CAGEX_OT_transfer_pose)
    bpy.types.VIEW3D_MT_object.append(_menu)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(_menu)
    bpy.utils.unregister_class(CAGEX_OT_transfer_pose)
