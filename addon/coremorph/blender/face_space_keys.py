"""The face space on a Composite object, live: shape keys, vertex groups and drivers.

- face keys "face: NAME" (already there) get the slider range −1…2: past 1 a face is
  caricatured away from the average, between 0 and 1 it is blended toward it;
- "PC1" … "PCk" keys are one standard deviation along each principal component, with sliders
  from −3 to +3 (σ);
- vertex groups eyes, nose, mouth and rest, and region-masked keys "face: NAME [region]";
- "trait: NAME" (−1 low … +1 high, ±2 extrapolates) with its hidden partner "trait: NAME
  offset", driven by |value|, so that ±1 are exactly the high and low group composites (see
  face_space.trait_blend); "trait: NAME [region]" does the same on one region;
- the mirror map of the supermesh is stored on the mesh (attributes coremorph_mirror_0..2 and
  coremorph_mirror_w0..2), so that any key can be symmetrized later (symmetrize_key);
- the material adds, to the composite texture, each key's texture difference scaled by the
  key's value (float images, drivers), so shape and colour move together. A region key adds
  its face's difference scaled by its value times the region's weight, which the mesh also
  holds as a point attribute (coremorph_region_NAME) that the renderer interpolates like the
  shape, so the colour is masked as smoothly as the shape and a face's region keys all at 1
  give that face's colour. At most MAX_LIVE_TEXTURES differences are mixed (region keys
  share their face's), at up to TEXTURE_SIZE pixels.
"""

from __future__ import annotations

import numpy as np

import bpy

from ..faces import space as face_space
from ..faces.templates import DEFAULT_TEMPLATE
from . import compat, drivers
from .mesh_data import floats

MAX_LIVE_TEXTURES = 32
TEXTURE_SIZE = 512


def srgb_to_linear(c):
    c = np.asarray(c, np.float32) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _delta_image(name, delta_linear):
    """A float, non-colour image holding a signed texture difference (top row first)."""
    h, w = delta_linear.shape[:2]
    img = bpy.data.images.new(name, w, h, alpha=True, float_buffer=True)
    img.colorspace_settings.name = "Non-Color"
    rgba = np.zeros((h, w, 4), np.float32)
    rgba[..., :3] = delta_linear
    rgba[..., 3] = 1
    img.pixels.foreach_set(rgba[::-1].reshape(-1))
    img.pack()
    return img


def _drive_with_key(socket_owner, path, key, block_name, expression=None):
    """Drives socket_owner.path from key_blocks[block_name].value (or an expression of it, v)."""
    return drivers.drive(socket_owner, path, key, f'key_blocks["{block_name}"].value', expression)


class LiveTexture:
    """The Composite material's colour: composite texture + Σ factor · difference, where a
    difference's factor is its key's value plus, for each masked term, a region key's value
    times that region's weight attribute."""

    def __init__(self, obj):
        self.obj = obj
        self.mat = obj.active_material
        if self.mat is None or not self.mat.use_nodes:
            raise ValueError(f"{obj.name} has no node material to blend textures in")
        nodes, links = self.mat.node_tree.nodes, self.mat.node_tree.links
        self.bsdf = nodes["Principled BSDF"]
        base = next(n for n in nodes if n.type == "TEX_IMAGE")
        self.base_image = base.image
        self.size = tuple(base.image.size)
        self.tail = base.outputs["Color"]
        self.count = 0
        self.left_out = []  # labels of the differences past MAX_LIVE_TEXTURES
        self.nodes, self.links = nodes, links
        self.attributes = {}  # attribute name → its Attribute node
        self.links.new(self.tail, self.bsdf.inputs["Base Color"])

    def _attribute(self, name):
        node = self.attributes.get(name)
        if node is None:
            node = self.attributes[name] = self.nodes.new("ShaderNodeAttribute")
            node.attribute_type = "GEOMETRY"
            node.attribute_name = name
        return node.outputs["Fac"]

    def add(self, label, delta_linear, key, block_name, expression=None, masked=()):
        """Mixes in a difference driven by block_name's value (or expression of it, v);
        masked: (attribute, block name) terms that add that block's value (through the same
        expression) times the attribute."""
        if self.count >= MAX_LIVE_TEXTURES:
            self.left_out.append(label)
            return False
        img = _delta_image(f"{self.obj.name} Δ {label}", delta_linear)
        tex = self.nodes.new("ShaderNodeTexImage")
        tex.image = img
        tex.interpolation = "Linear"
        scale = self.nodes.new("ShaderNodeVectorMath")
        scale.operation = "SCALE"
        self.links.new(tex.outputs["Color"], scale.inputs[0])
        if masked:
            value = self.nodes.new("ShaderNodeValue")
            _drive_with_key(value.outputs[0], "default_value", key, block_name, expression)
            factor = value.outputs[0]
            for attribute, region_block in masked:
                term = self.nodes.new("ShaderNodeMath")
                term.operation = "MULTIPLY_ADD"  # attribute × region value + factor so far
                self.links.new(self._attribute(attribute), term.inputs[0])
                _drive_with_key(term.inputs[1], "default_value", key, region_block, expression)
                self.links.new(factor, term.inputs[2])
                factor = term.outputs[0]
            self.links.new(factor, scale.inputs["Scale"])
        else:
            _drive_with_key(scale.inputs["Scale"], "default_value", key, block_name, expression)
        add = self.nodes.new("ShaderNodeVectorMath")
        add.operation = "ADD"
        self.links.new(self.tail, add.inputs[0])
        self.links.new(scale.outputs["Vector"], add.inputs[1])
        self.tail = add.outputs["Vector"]
        self.links.new(self.tail, self.bsdf.inputs["Base Color"])
        self.count += 1
        return True


def _texture_delta(image_u8, base_linear):
    small = face_space.downsample(np.asarray(image_u8)[..., :3], TEXTURE_SIZE)
    return srgb_to_linear(small) - base_linear


def region_attribute(region):
    """The point attribute that holds a region's weight for the material."""
    return f"coremorph_region_{region}"


def _add_key(obj, name, co, vertex_group="", slider=(0.0, 1.0)):
    kb = compat.new_shape_key(obj, name)
    kb.data.foreach_set("co", floats(co))
    kb.slider_min, kb.slider_max = slider
    kb.vertex_group = vertex_group
    return kb


def build_face_space(obj, result, pca_components=None, texture_pca=False, scores=None, trait_k=None,
                     regions=True, falloff=0.5, live_texture=True):
    """Adds the face space to a Composite object made from `result` (see the module doc).
    Returns {"explained": [...], "traits": {name: (high names, low names)},
    "textures_left_out": [labels of key differences past MAX_LIVE_TEXTURES]}."""
    key = obj.data.shape_keys
    basis = result.vertices
    report = {"explained": [], "traits": {}}
    live = LiveTexture(obj) if live_texture and result.texture is not None else None
    base_lin = None if live is None else srgb_to_linear(face_space.downsample(result.texture[..., :3], TEXTURE_SIZE))

    face_blocks = [kb for kb in key.key_blocks if kb.name.startswith("face: ")]
    region_names = [r for r, _ in result.template.regions] + ["rest"] if regions else []
    if regions:  # groups and keys first: the texture's drivers read the region keys
        weights = {r: np.round(w, 4) for r, w in face_space.region_weights(result, falloff).items()}
        # rest from the rounded others, so that a face's region keys still sum to the face
        weights["rest"] = np.clip(1.0 - np.sum([w for r, w in weights.items() if r != "rest"], axis=0), 0.0, 1.0)
        for region, w in weights.items():
            group = obj.vertex_groups.get(region) or obj.vertex_groups.new(name=region)
            for value in np.unique(w):  # one add() per distinct weight, not per vertex
                if value > 0:
                    group.add(np.nonzero(w == value)[0].tolist(), float(value), "REPLACE")
            obj.data.attributes.new(region_attribute(region), "FLOAT", "POINT")
            obj.data.attributes[region_attribute(region)].data.foreach_set("value", w.astype(np.float32))
        for i, kb in enumerate(face_blocks):
            for region in weights:
                _add_key(obj, f"{kb.name} [{region}]", result.remeshed[i], vertex_group=region, slider=(-1.0, 2.0))

    def masked(block_name):
        return [(region_attribute(r), f"{block_name} [{r}]") for r in region_names]

    for i, kb in enumerate(face_blocks):
        kb.slider_min, kb.slider_max = -1.0, 2.0  # caricature above 1, anti-caricature below
        if live is not None:
            live.add(kb.name, _texture_delta(result.warped_textures[i], base_lin), key, kb.name, masked=masked(kb.name))

    space = face_space.shape_space(result, pca_components)
    report["explained"] = [float(e) for e in space.explained]
    tex_space = face_space.texture_space(result, pca_components, size=TEXTURE_SIZE) if texture_pca and live else None
    for k in range(len(space.stddev)):
        name = f"PC{k + 1}"
        _add_key(obj, name, basis + space.stddev[k] * space.components[k].reshape(-1, 3), slider=(-3.0, 3.0))
        if tex_space is not None:
            h, w = base_lin.shape[:2]
            delta = (tex_space.stddev[k] * tex_space.components[k]).reshape(h, w, 3) / 255.0
            live.add(name, delta.astype(np.float32), key, name)
    obj["coremorph_explained_variance"] = report["explained"]

    for trait, table in (scores or {}).items():
        high, low = face_space.trait_groups(table, result.names, k=trait_k)
        hs, ht = face_space.group_composite(result, high)
        ls, lt = face_space.group_composite(result, low)
        report["traits"][trait] = ([result.names[i] for i in high], [result.names[i] for i in low])
        main = f"trait: {trait}"
        for suffix, group in [("", "")] + [(f" [{r}]", r) for r in region_names]:
            name = main + suffix
            _add_key(obj, name, basis + (hs - ls) / 2, vertex_group=group, slider=(-2.0, 2.0))
            offset = _add_key(obj, f"{name} offset", (hs + ls) / 2, vertex_group=group, slider=(0.0, 2.0))
            _drive_with_key(offset, "value", key, name, expression="abs(v)")
        if live is not None and ht is not None:
            lh = srgb_to_linear(face_space.downsample(ht, TEXTURE_SIZE))
            ll = srgb_to_linear(face_space.downsample(lt, TEXTURE_SIZE))
            live.add(main, (lh - ll) / 2, key, main, masked=masked(main))
            live.add(f"{main} offset", (lh + ll) / 2 - base_lin, key, main, expression="abs(v)", masked=masked(main))
    obj["coremorph_traits"] = {t: {"high": h, "low": l} for t, (h, l) in report["traits"].items()}
    report["textures_left_out"] = [] if live is None else live.left_out
    store_mirror_map(obj, result)
    return report


def store_mirror_map(obj, result):
    """Keeps the supermesh's mirror partners and the landmarks' nearest vertices on the mesh."""
    idx, w, exact = face_space.mirror_map(result)
    mesh = obj.data
    k = idx.shape[1]
    for j in range(3):
        # each attribute is filled before the next is made: adding one invalidates references
        mesh.attributes.new(f"coremorph_mirror_{j}", "INT", "POINT")
        mesh.attributes[f"coremorph_mirror_{j}"].data.foreach_set("value", idx[:, min(j, k - 1)].astype(np.int32))
        mesh.attributes.new(f"coremorph_mirror_w{j}", "FLOAT", "POINT")
        weights = w[:, j] if j < k else np.zeros(len(idx))
        mesh.attributes[f"coremorph_mirror_w{j}"].data.foreach_set("value", weights.astype(np.float32))
    near = {n: int(np.argmin(np.linalg.norm(result.vertices - p, axis=1))) for n, p in result.landmarks.items()
            if np.all(np.isfinite(p))}
    obj["coremorph_landmark_vertices"] = near
    obj["coremorph_mirror_pairs"] = [list(p) for p in result.template.mirror_pairs]
    obj["coremorph_mirror_exact"] = bool(exact)


def symmetrize_key(obj, block_name):
    """Adds "<key> symmetric": that key's shape averaged with its mirror image."""
    mesh = obj.data
    if "coremorph_mirror_0" not in mesh.attributes:
        raise ValueError(f"{obj.name} has no mirror map (made by Face Composite with Face Space)")
    kb = mesh.shape_keys.key_blocks.get(block_name)
    if kb is None:
        raise ValueError(f"{obj.name} has no shape key {block_name!r}")
    n = len(mesh.vertices)
    co = np.empty(n * 3)
    kb.data.foreach_get("co", co)
    shape = co.reshape(-1, 3)
    idx = np.empty((n, 3), np.int32)
    w = np.empty((n, 3), np.float32)
    for j in range(3):
        a = np.empty(n, np.int32)
        mesh.attributes[f"coremorph_mirror_{j}"].data.foreach_get("value", a)
        idx[:, j] = a
        b = np.empty(n, np.float32)
        mesh.attributes[f"coremorph_mirror_w{j}"].data.foreach_get("value", b)
        w[:, j] = b
    marks = {name: shape[i] for name, i in obj["coremorph_landmark_vertices"].items()}
    pairs = obj.get("coremorph_mirror_pairs")
    plane = face_space.mirror_plane(marks, [tuple(p) for p in pairs] if pairs else DEFAULT_TEMPLATE.mirror_pairs)
    partner = (shape[idx] * w[..., None]).sum(1)
    sym = 0.5 * (shape + face_space.reflect(partner, plane))
    out = compat.new_shape_key(obj, f"{block_name} symmetric")
    out.data.foreach_set("co", floats(sym))
    return out
