"""Face scans as Blender objects: evaluated mesh, UVs, texture image and landmark empties."""

from __future__ import annotations

import re

import numpy as np

import bpy

from .mesh_data import floats, new_mesh

LANDMARK_PROP = "coremorph_landmark"


def landmark_name(empty) -> str:
    """The template name an empty stands for: its coremorph_landmark property, else its
    object name without Blender's .001 suffix (object names are unique per file)."""
    return str(empty.get(LANDMARK_PROP) or re.sub(r"\.\d{3}$", "", empty.name))


def landmark_empties(obj) -> dict:
    """{name: empty} of the landmark empties parented to obj; duplicates are refused."""
    out = {}
    for child in obj.children:
        if child.type != "EMPTY":
            continue
        name = landmark_name(child)
        if name in out:
            raise ValueError(f"{obj.name}: duplicate landmark {name!r} ({out[name].name} and {child.name})")
        out[name] = child
    return out


def face_image(obj):
    """The first image of an Image Texture node in obj's materials, or None."""
    for slot in obj.material_slots:
        mat = slot.material
        if mat is None or not mat.use_nodes:
            continue
        for node in mat.node_tree.nodes:
            if node.type == "TEX_IMAGE" and node.image is not None:
                return node.image
    return None


def image_to_array(image) -> np.ndarray:
    """(H, W, 4) uint8, top row first."""
    w, h = image.size
    if w == 0 or h == 0:
        raise ValueError(f"image {image.name} is empty or missing on disk")
    px = np.empty(w * h * 4, np.float32)
    image.pixels.foreach_get(px)
    return np.ascontiguousarray((np.clip(px, 0, 1) * 255 + 0.5).astype(np.uint8).reshape(h, w, 4)[::-1])


def array_to_image(name: str, arr: np.ndarray):
    """A packed Blender image from (H, W, 3|4) uint8, top row first."""
    h, w = arr.shape[:2]
    rgba = np.empty((h, w, 4), np.float32)
    rgba[..., :3] = arr[..., :3] / 255.0
    rgba[..., 3] = arr[..., 3] / 255.0 if arr.shape[2] == 4 else 1.0
    image = bpy.data.images.new(name, w, h, alpha=True)
    image.pixels.foreach_set(rgba[::-1].reshape(-1))
    image.pack()
    return image


def face_data(obj, depsgraph, need_image=True) -> dict:
    """The face dict of coremorph.faces.composite, in world space."""
    if obj.type != "MESH":
        raise ValueError(f"{obj.name}: a {obj.type.lower()} object is not a face mesh")
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        mesh.calc_loop_triangles()
        n_tri = len(mesh.loop_triangles)
        if n_tri == 0:
            raise ValueError(f"{obj.name} has no faces")
        co = np.empty(len(mesh.vertices) * 3)
        mesh.vertices.foreach_get("co", co)
        tris = np.empty(n_tri * 3, np.int64)
        mesh.loop_triangles.foreach_get("vertices", tris)
        loops = np.empty(n_tri * 3, np.int64)
        mesh.loop_triangles.foreach_get("loops", loops)
        layer = mesh.uv_layers.active
        if layer is None:
            raise ValueError(f"{obj.name} has no UVs")
        uv = np.empty(len(mesh.loops) * 2)
        layer.data.foreach_get("uv", uv)
    finally:
        evaluated.to_mesh_clear()
    m = np.array(obj.matrix_world)
    verts = co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    image = face_image(obj)
    if need_image and image is None:
        raise ValueError(f"{obj.name} has no image (add an Image Texture node to its material)")
    marks = {name: np.array(e.matrix_world.translation) for name, e in landmark_empties(obj).items()}
    return {"vertices": verts, "triangles": tris.reshape(-1, 3), "uvs": uv.reshape(-1, 2)[loops].reshape(-1, 3, 2),
            "image": image_to_array(image) if image is not None else None, "landmarks": marks}


def textured_material(name, image):
    """A material that shows `image` through the mesh's UVs."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    bsdf = nodes["Principled BSDF"]
    bsdf.inputs["Roughness"].default_value = 0.6
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    mat.node_tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    return mat


def create_face_object(name: str, face: dict, collection, landmark_size: float = 0.3):
    """A textured face object from a face dict (as coremorph.faces.composite takes), with landmark
    empties."""
    mesh = new_mesh(name, np.asarray(face["vertices"], float), face["triangles"])
    tris = np.asarray(face["triangles"], np.int64)
    uvs = np.asarray(face["uvs"], float)
    corner = uvs[tris] if uvs.ndim == 2 else uvs
    mesh.uv_layers.new(name="UVMap").data.foreach_set("uv", floats(corner))
    mesh.polygons.foreach_set("use_smooth", np.ones(len(mesh.polygons), bool))
    if face.get("image") is not None:
        mesh.materials.append(textured_material(f"{name} material", array_to_image(f"{name} image", face["image"])))
    obj = bpy.data.objects.new(name, mesh)
    collection.objects.link(obj)
    for lm_name, p in face["landmarks"].items():
        empty = bpy.data.objects.new(lm_name, None)
        empty[LANDMARK_PROP] = lm_name
        empty.empty_display_type = "SPHERE"
        empty.empty_display_size = landmark_size
        collection.objects.link(empty)
        empty.parent = obj
        empty.matrix_world.translation = tuple(p)
    return obj
