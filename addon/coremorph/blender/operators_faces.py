"""Face composite operators: landmark empties, and the Composite object."""

from __future__ import annotations

import numpy as np

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty
from mathutils import Vector

from ..faces import space as face_space
from ..faces import synthetic
from ..faces import templates as face_templates
from ..faces.composite import composite, similarity
from ..faces.inputs import DEFAULT_WARP
from .operator_base import ReportingOperator, active_object, selected_objects
from . import bake, compat, face_objects, face_space_keys
from .mesh_data import floats, new_mesh
from .recovery import recovery_copy


BUILT_IN_TEMPLATES = [("default", "Default (10 points)", "The report's ten landmarks and five segments"),
                      ("ibug68", "iBUG 68", "The 68-point iBUG/dlib layout (p00–p67, as .pts files number them), dense segments")]


class COREMORPH_OT_add_landmarks(bpy.types.Operator):
    """Create the face's missing landmark empties at estimated places and snap all of them to its surface"""

    bl_idname = "coremorph.add_landmarks"
    bl_label = "Add Face Landmarks"
    bl_options = {"REGISTER", "UNDO"}

    template: EnumProperty(name="Template", items=BUILT_IN_TEMPLATES, description="The landmark layout to place")

    @classmethod
    def poll(cls, context):
        return active_object(context) is not None and active_object(context).type == "MESH"

    def execute(self, context):
        obj = active_object(context)
        try:
            existing = face_objects.landmark_empties(obj)
        except ValueError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        names = face_templates.TEMPLATES[self.template].landmarks
        missing = [n for n in names if n not in existing]
        # Estimate missing places from the canonical face, fitted to the landmarks there are
        # (a similarity from ≥ 3 of them), else to the object's bounding box.
        canon = synthetic.canonical_landmarks(self.template)
        existing = {n: e for n, e in existing.items() if n in canon}
        world = np.array(obj.matrix_world)
        if len(existing) >= 3:
            src = np.array([canon[n] for n in existing])
            dst = np.array([e.matrix_world.translation for e in existing.values()])
            m = similarity(src, dst)
            place = lambda p: m[:, :3] @ p + m[:, 3]
        else:
            corners = np.array([world[:3, :3] @ np.array(c) + world[:3, 3] for c in obj.bound_box])
            lo, hi = corners.min(0), corners.max(0)
            c_lo = np.min(list(canon.values()), axis=0) - 2.0
            c_hi = np.max(list(canon.values()), axis=0) + 2.0
            place = lambda p: lo + (p - c_lo) / (c_hi - c_lo) * (hi - lo)
        inverse = obj.matrix_world.inverted()
        for name in missing:
            empty = bpy.data.objects.new(name, None)
            empty[face_objects.LANDMARK_PROP] = name
            empty.empty_display_type = "SPHERE"
            empty.empty_display_size = 0.02 * max(obj.dimensions)
            for coll in obj.users_collection:
                coll.objects.link(empty)
            empty.parent = obj
            empty.matrix_world.translation = Vector(place(np.array(canon[name])))
            existing[name] = empty
        # Snap every landmark to the surface (closest point, in the object's space).
        for empty in existing.values():
            local = inverse @ empty.matrix_world.translation
            hit, loc, _, _ = obj.closest_point_on_mesh(local)
            if hit:
                empty.matrix_world.translation = obj.matrix_world @ loc
        if missing:
            self.report({"WARNING"}, f"{obj.name}: were absent, placed by estimate (check them): {', '.join(missing)}")
        else:
            self.report({"INFO"}, f"{obj.name}: all {len(names)} landmarks present, snapped to the surface")
        return {"FINISHED"}


class COREMORPH_OT_composite(ReportingOperator, bpy.types.Operator):
    """Average the selected textured faces (the active one is the reference) into a Composite object with one shape key per face"""

    bl_idname = "coremorph.composite"
    bl_label = "Face Composite"
    bl_options = {"REGISTER", "UNDO"}

    face_space: BoolProperty(name="Face Space", default=True,
                             description="Add PCA, region, trait and symmetry keys, and live texture blending")
    pca_components: IntProperty(name="PCA Components", default=0, min=0, description="0: all (faces − 1)")
    texture_pca: BoolProperty(name="Texture PCA", default=False)
    regions: BoolProperty(name="Regions", default=True, description="Eyes, nose, mouth and rest vertex groups and keys")
    falloff: FloatProperty(name="Region Falloff", default=0.5, min=0.01, max=5.0,
                           description="Border width, in inter-ocular distances")
    scores_csv: StringProperty(name="Trait Scores", subtype="FILE_PATH", default="",
                               description="CSV: face (object name), then one column per trait")
    trait_k: IntProperty(name="Group Size", default=0, min=0, description="Faces per trait group (0: a third)")
    template: EnumProperty(name="Template", items=BUILT_IN_TEMPLATES + [("FILE", "JSON File", "A template file")],
                           description="Which landmark layout the faces' empties follow")
    template_path: StringProperty(name="Template File", subtype="FILE_PATH", default="",
                                  description='JSON {"landmarks": [...], "segments": [[a, b], ...]}')
    supermesh: StringProperty(name="Supermesh", default="",
                              description="A mesh object (with UVs and landmark empties) whose topology the Composite "
                                          "takes; empty: the reference face")
    warp_a: FloatProperty(name="Warp a", default=DEFAULT_WARP[0], min=1e-6, max=1.0, precision=4,
                          description="Beier–Neely a, relative to the landmarks' extent: small holds points to their segments")
    warp_b: FloatProperty(name="Warp b", default=DEFAULT_WARP[1], min=0.0, max=4.0,
                          description="Beier–Neely b: how fast a segment's pull falls off with distance")
    texture_size: IntProperty(name="Texture Size", default=0, min=0, max=8192,
                              description="Width and height of the composite texture (0: the reference's image size)")
    warp_p: FloatProperty(name="Warp p", default=DEFAULT_WARP[2], min=0.0, max=2.0,
                          description="Beier–Neely p: how much longer segments pull harder")

    @classmethod
    def poll(cls, context):
        return getattr(context, "mode", "OBJECT") == "OBJECT" and active_object(context) is not None

    def _run(self, context, wm):
        ref = active_object(context)
        objs = [ref] + sorted((o for o in selected_objects(context) if o is not ref and o.type == "MESH"), key=lambda o: o.name)
        if len(objs) < 2:
            raise ValueError("select at least 2 face meshes (the active one is the reference)")
        depsgraph = context.evaluated_depsgraph_get()
        template = face_templates.resolve(bpy.path.abspath(self.template_path) if self.template == "FILE" else self.template)
        data = [face_objects.face_data(o, depsgraph) for o in objs]
        supermesh = None
        if self.supermesh:
            holder = bpy.data.objects.get(self.supermesh)
            if holder is None:
                raise ValueError(f"supermesh: no object named {self.supermesh!r}")
            supermesh = face_objects.face_data(holder, depsgraph, need_image=False)
        try:
            with recovery_copy(lambda m: self.report({"WARNING"}, m)):
                result = composite(data, reference=0, progress=lambda f: wm.progress_update(90 * f),
                                           names=[o.name for o in objs], template=template, supermesh=supermesh,
                                           warp=(self.warp_a, self.warp_b, self.warp_p),
                                           texture_size=self.texture_size or None)
        except ValueError as exc:
            # name the object rather than "face i"
            msg = str(exc)
            for i, o in enumerate(objs):
                msg = msg.replace(f"face {i}:", f"{o.name}:").replace(f"face {i} ", f"{o.name} ")
            raise ValueError(msg) from None
        scores = face_space.read_scores(bpy.path.abspath(self.scores_csv), result.names) if self.scores_csv else None
        if self.face_space:  # check what can fail before anything is created
            face_space.shape_space(result, self.pca_components or None)
            for table in (scores or {}).values():
                face_space.trait_groups(table, result.names, k=self.trait_k or None)
        # Nothing in the file has changed so far.
        obj = build_composite_object("Composite", result, [o.name for o in objs],
                                     ref.users_collection[0] if ref.users_collection else context.scene.collection)
        if self.face_space:
            try:
                info = face_space_keys.build_face_space(obj, result, self.pca_components or None, self.texture_pca,
                                                   scores, self.trait_k or None, self.regions, self.falloff)
                face_space_keys.symmetrize_key(obj, "Basis").name = "symmetric"
            except Exception:
                bake.remove_object(obj)
                raise
            explained = ", ".join(f"{100 * e:.0f}%" for e in info["explained"][:5])
            self.report({"INFO"}, f"PCA explained variance: {explained}")
            if info["textures_left_out"]:
                self.report({"WARNING"}, f"{len(info['textures_left_out'])} keys move the shape only: the material mixes at "
                                         f"most {face_space_keys.MAX_LIVE_TEXTURES} textures "
                                         f"(first left out: {info['textures_left_out'][0]})")
        for o in selected_objects(context):
            o.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        holed = [f"{n} {100 * h:.1f}%" for n, h in zip([o.name for o in objs], result.in_holes) if h > 0]
        if holed:
            self.report({"INFO"}, f"supermesh share filled in holes: {', '.join(holed)}")
        self.report({"INFO"}, f"{obj.name}: average of {len(objs)} faces, {len(result.vertices)} vertices")
        return {"FINISHED"}


def build_composite_object(name, result, face_names, collection):
    """The Composite object: average mesh with UVs and texture, one shape key per input face."""
    mesh = new_mesh(name, result.vertices, result.triangles)
    obj = bpy.data.objects.new(name, mesh)
    with bake.removed_on_failure(obj) as images:
        uv = mesh.uv_layers.new(name="UVMap")
        uv.data.foreach_set("uv", floats(result.uvs))
        mesh.polygons.foreach_set("use_smooth", np.ones(len(mesh.polygons), bool))
        if result.texture is not None:
            images.append(face_objects.array_to_image(f"{name} texture", result.texture))
            mesh.materials.append(face_objects.textured_material(f"{name} material", images[-1]))
        compat.new_shape_key(obj, "Basis")
        for face_name, co in zip(face_names, result.remeshed):
            kb = compat.new_shape_key(obj, f"face: {face_name}")
            kb.data.foreach_set("co", floats(co))
        obj["coremorph_faces"] = list(face_names)
        collection.objects.link(obj)
    return obj


def _face_keys(obj):
    key = obj.data.shape_keys if obj is not None and obj.type == "MESH" else None
    if key is None:
        return []
    return [kb for kb in key.key_blocks if kb.name.startswith("face: ") and "[" not in kb.name]


def _shape_keys(context):
    obj = active_object(context)
    if obj is None or obj.type != "MESH" or obj.data.shape_keys is None:
        raise ValueError("the active object has no shape keys")
    return obj


class COREMORPH_OT_normalise_weights(ReportingOperator, bpy.types.Operator):
    """Scale the face keys of the active Composite so that their values sum to 1"""

    bl_idname = "coremorph.normalise_weights"
    bl_label = "Normalise Weights"
    bl_options = {"REGISTER", "UNDO"}

    def _run(self, context, wm):
        keys = _face_keys(_shape_keys(context))
        total = sum(kb.value for kb in keys)
        if not keys or total <= 0:
            raise ValueError("no face key has a positive value to normalise")
        for kb in keys:
            kb.value = kb.value / total
        return {"FINISHED"}


class COREMORPH_OT_reset_weights(ReportingOperator, bpy.types.Operator):
    """Set every key of the active Composite to 0: the average face"""

    bl_idname = "coremorph.reset_weights"
    bl_label = "Reset to Average"
    bl_options = {"REGISTER", "UNDO"}

    def _run(self, context, wm):
        for kb in _shape_keys(context).data.shape_keys.key_blocks[1:]:
            if not kb.name.endswith(" offset"):  # driven
                kb.value = 0.0
        return {"FINISHED"}


class COREMORPH_OT_symmetrize_key(ReportingOperator, bpy.types.Operator):
    """Add a copy of the active shape key averaged with its mirror image (Basis: the composite)"""

    bl_idname = "coremorph.symmetrize_key"
    bl_label = "Symmetrize Key"
    bl_options = {"REGISTER", "UNDO"}

    def _run(self, context, wm):
        obj = _shape_keys(context)
        kb = face_space_keys.symmetrize_key(obj, obj.active_shape_key.name)
        self.report({"INFO"}, f"added {kb.name}")
        return {"FINISHED"}


CLASSES = (COREMORPH_OT_add_landmarks, COREMORPH_OT_composite, COREMORPH_OT_normalise_weights,
           COREMORPH_OT_reset_weights, COREMORPH_OT_symmetrize_key)
