"""The Photo Composite operator: face photographs (with landmark files, or detected landmarks) in, a
textured plane out."""

from __future__ import annotations

import os
import warnings

import numpy as np

import bpy
from bpy.props import CollectionProperty, EnumProperty, StringProperty

from ..faces import photos as photo_composite
from ..faces.landmarks import photos as photo_landmarks
from ..io.landmarks import SIDECAR_ENDINGS, sidecar_path
from . import bake, face_objects
from .mesh_data import floats, new_mesh
from .operator_base import ReportingOperator, selected_objects
from .face_objects import textured_material
from .operators_faces import BUILT_IN_TEMPLATES

def landmark_file(image_path: str) -> str:
    """The landmark file beside an image (io.landmarks.sidecar_path); ValueError if none."""
    path = sidecar_path(image_path)
    if path is None:
        raise ValueError(f"{os.path.basename(image_path)}: no landmarks beside it "
                         f"({', '.join('NAME' + e for e in SIDECAR_ENDINGS)})")
    return path


class COREMORPH_OT_composite_photos(ReportingOperator, bpy.types.Operator):
    """Average face photographs into a textured plane (landmarks: the file beside each image, such as IMAGE.pts, else detected)"""

    bl_idname = "coremorph.composite_photos"
    bl_label = "Photo Composite"
    bl_options = {"REGISTER", "UNDO"}

    directory: StringProperty(subtype="DIR_PATH")
    files: CollectionProperty(type=bpy.types.OperatorFileListElement)
    filter_image: bpy.props.BoolProperty(default=True, options={"HIDDEN"})
    filter_folder: bpy.props.BoolProperty(default=True, options={"HIDDEN"})
    template: EnumProperty(name="Template", items=[("AUTO", "Auto", "iBUG 68 for 68 points, else the default")] + BUILT_IN_TEMPLATES)
    landmarks: EnumProperty(name="Landmarks", default="BESIDE", items=[
        ("BESIDE", "Beside, Else Detected", "Each image's landmark file (IMAGE.pts …); detected ones where there is none"),
        ("FILES", "Files Only", "Each image's landmark file; an image without one is an error"),
        ("DETECT", "Detect All", "Detected landmarks for every image (files beside them are not touched)")])
    warp: EnumProperty(name="Warp", items=[
        ("triangles", "Triangles", "Piecewise affine on the landmarks' triangulation (sharper, fast)"),
        ("beier_neely", "Beier–Neely", "The report's field warp on the template's segments")],
        default=photo_composite.DEFAULT_IMAGE_WARP)

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def _run(self, context, wm):
        paths = [os.path.join(bpy.path.abspath(self.directory), f.name) for f in self.files if f.name]
        if not paths:
            raise ValueError("choose at least one photograph")
        if self.landmarks == "FILES":
            marks, detected, caught = [landmark_file(p) for p in paths], [], []
        else:
            # A step this Blender cannot run (registration without OpenCV's Python module) warns.
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                marks, detected = photo_landmarks.landmarks_for_photos(
                    paths, [photo_landmarks.AUTO] if self.landmarks == "DETECT" else None)
        wm.progress_update(40)
        names = [os.path.splitext(os.path.basename(p))[0] for p in paths]
        result = photo_composite.composite_images(paths, marks, template=None if self.template == "AUTO" else self.template,
                                                  warp=self.warp, names=names)
        wm.progress_update(80)
        # Nothing in the file has changed so far.
        obj = photo_plane("Photo Composite", result, context.scene.collection)
        for o in selected_objects(context):
            o.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        if detected:
            self.report({"INFO"}, "detected landmarks for: " + ", ".join(f"{n} ({c:.2f})" for n, c in detected))
        for w in caught:
            self.report({"WARNING"}, str(w.message))
        self.report({"INFO"}, f"{obj.name}: average of {len(paths)} photographs, "
                              f"{result.image.shape[1]}×{result.image.shape[0]} ({self.warp} warp)")
        return {"FINISHED"}


def photo_plane(name: str, result, collection):
    """A plane of the composite's aspect (height 1) showing its image, with the mean landmarks
    (pixels, (L, 2)) in a custom property."""
    h, w = result.image.shape[:2]
    half_w, half_h = 0.5 * w / h, 0.5
    mesh = new_mesh(name, np.array([(-half_w, 0, -half_h), (half_w, 0, -half_h), (half_w, 0, half_h), (-half_w, 0, half_h)]))
    obj = bpy.data.objects.new(name, mesh)
    with bake.removed_on_failure(obj) as images:
        mesh.uv_layers.new(name="UVMap").data.foreach_set("uv", floats([0, 0, 1, 0, 1, 1, 0, 1]))
        images.append(face_objects.array_to_image(f"{name} image", result.image))
        mesh.materials.append(textured_material(f"{name} material", images[-1]))
        obj["coremorph_photos"] = list(result.names)
        obj["coremorph_landmarks_px"] = result.landmarks.reshape(-1).tolist()
        collection.objects.link(obj)
    return obj


CLASSES = (COREMORPH_OT_composite_photos,)
