"""Correspondence Morph: the active closed mesh morphs into each other selected one, through
the sphere domain (coremorph.growth.similar). One shape key per target on a copy of the
active mesh, its UVs and materials kept; with several targets the keys are a multimorph with
live weights. Coordinates are each mesh's own (object space), as Blender's Join as Shapes."""

import bpy
import numpy as np
from bpy.props import BoolProperty

from ..growth import similar
from . import compat, face_objects
from .mesh_data import floats
from .operator_base import ReportingOperator, active_object, selected_objects


def _mesh_arrays(obj):
    """(vertices (V,3) in object space, triangles (F,3)) of a mesh object's own data."""
    mesh = obj.data
    v = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", v)
    mesh.calc_loop_triangles()
    t = np.empty(len(mesh.loop_triangles) * 3, np.int64)
    mesh.loop_triangles.foreach_get("vertices", t)
    return v.reshape(-1, 3), t.reshape(-1, 3)


def _landmarks(obj):
    """{name: position in obj's object space} of its landmark empties."""
    inverse = obj.matrix_world.inverted()
    return {name: np.array(inverse @ e.matrix_world.translation) for name, e in face_objects.landmark_empties(obj).items()}


class COREMORPH_OT_morph_similar(ReportingOperator, bpy.types.Operator):
    """Morph the active closed mesh into each other selected one, vertex by vertex: each target is remeshed onto the
    active mesh's connectivity through the sphere domain and becomes a shape key on a copy of it (UVs and materials
    kept)"""

    bl_idname = "coremorph.morph_similar"
    bl_label = "Correspondence Morph"
    bl_options = {"REGISTER", "UNDO"}

    use_landmarks: BoolProperty(
        name="Use Landmarks", default=True,
        description="Align by the landmark empties that the meshes share (at least 3); otherwise, or when they share "
                    "too few, by the principal axes")

    def _run(self, context, wm):
        base = active_object(context)
        if base is None or base.type != "MESH":
            raise ValueError("the active object must be the mesh to morph from")
        targets = [o for o in selected_objects(context) if o is not base and o.type == "MESH"]
        if not targets:
            raise ValueError("select the meshes to morph into, and make the one to morph from active")
        va, fa = _mesh_arrays(base)
        marks_a = _landmarks(base) if self.use_landmarks else {}
        morphs, how = [], []
        for k, target in enumerate(targets):  # everything is computed before the file changes
            vb, fb = _mesh_arrays(target)
            marks_b = _landmarks(target) if self.use_landmarks else {}
            names = [n for n in marks_a if n in marks_b]
            pairs = (np.array([marks_a[n] for n in names]), np.array([marks_b[n] for n in names])) if len(names) >= 3 else False
            m = similar.morph_similar((va, fa), (vb, fb), landmarks=pairs, names=(base.name, target.name))
            morphs.append(m)
            how.append(f"{target.name} by {len(names)} landmarks" if m.by_landmarks else f"{target.name} by principal axes")
            wm.progress_update(int(90 * (k + 1) / len(targets)))
        obj = base.copy()
        obj.data = base.data.copy()
        obj.name = obj.data.name = f"{base.name} morph"
        for c in base.users_collection or [context.scene.collection]:
            c.objects.link(obj)
        if obj.data.shape_keys is None:
            compat.new_shape_key(obj, "Basis")
        for target, m in zip(targets, morphs):
            kb = compat.new_shape_key(obj, f"morph: {target.name}")
            kb.data.foreach_set("co", floats(m.vertices))
            kb.slider_min, kb.slider_max = 0.0, 1.0
        for o in selected_objects(context):
            o.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        self.report({"INFO"}, f"{obj.name}: aligned {', '.join(how)}")
        return {"FINISHED"}


CLASSES = (COREMORPH_OT_morph_similar,)
