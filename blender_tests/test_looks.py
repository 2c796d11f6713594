"""3D morph pieces keep their inputs' looks: materials, per-face material indices and UVs."""

import os
import tempfile

import bpy
import numpy as np

from helpers import select

START, END = 1, 11


def uv_sphere(name, location, material_names):
    """A UV sphere with its generated UV map; faces above z = location.z use the second material."""
    bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=1.0, location=location)
    obj = bpy.context.active_object
    obj.name = name
    for m in material_names:
        obj.data.materials.append(bpy.data.materials.get(m) or bpy.data.materials.new(m))
    if len(material_names) > 1:
        for poly in obj.data.polygons:
            poly.material_index = 1 if poly.center.z > 0 else 0
    return obj


def grown(a, b):
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = START, END
    select(a, b)
    assert bpy.ops.coremorph.grow(method="perimeter", shape_keys=4) == {"FINISHED"}
    return sorted(bpy.context.active_object.children, key=lambda o: o.name)


def corner_table(obj):
    """{rounded corner position: uv} over the triangles of obj's mesh (world space)."""
    mesh = obj.data
    mesh.calc_loop_triangles()
    m = np.array(obj.matrix_world)
    uv = mesh.uv_layers.active.data
    out = {}
    for tri in mesh.loop_triangles:
        for v, loop in zip(tri.vertices, tri.loops):
            p = np.array(mesh.vertices[v].co) @ m[:3, :3].T + m[:3, 3]
            out.setdefault(tuple(np.round(p, 6)), []).append(tuple(uv[loop].uv))
    return out


def test_pieces_carry_their_inputs_materials_and_face_material_indices():
    a = uv_sphere("A", (0, 0, 0), ["a low", "a high"])
    b = uv_sphere("B", (0.9, 0, 0), ["b"])
    pieces = grown(a, b)
    assert [m.name for m in pieces[0].data.materials] == ["a low", "a high"]
    assert [m.name for m in pieces[1].data.materials] == ["b"]
    # A face of piece 0 lies in one face of A: it takes that face's material index.
    rest = pieces[0].data.shape_keys.key_blocks["Basis"].data
    index = np.array([p.material_index for p in pieces[0].data.polygons])
    centre_z = np.array([np.mean([rest[v].co.z for v in p.vertices]) for p in pieces[0].data.polygons])
    away = np.abs(centre_z) > 0.05  # clear of the equator, where A's two materials meet
    assert set(index[away & (centre_z > 0)]) == {1} and set(index[away & (centre_z < 0)]) == {0}


def test_unsplit_faces_keep_their_uvs_and_split_faces_interpolate_them():
    a = uv_sphere("A", (0, 0, 0), ["a"])
    b = uv_sphere("B", (0.9, 0, 0.1), ["b"])
    table = corner_table(a)
    pieces = grown(a, b)
    piece = pieces[0]
    assert piece.data.uv_layers.active is not None and piece.data.uv_layers.active.name == a.data.uv_layers.active.name
    rest = piece.data.shape_keys.key_blocks["Basis"].data
    uv = piece.data.uv_layers.active.data
    matched = 0
    for poly in piece.data.polygons:
        for v, loop in zip(poly.vertices, poly.loop_indices):
            key = tuple(np.round(np.array(rest[v].co), 6))
            if key in table:  # an original corner: its UV is one of that corner's own
                matched += 1
                got = np.array(uv[loop].uv)
                assert min(np.abs(got - np.array(c)).max() for c in table[key]) < 1e-6
    assert matched > 0.5 * 3 * len(piece.data.polygons)
    # corners made by corefinement lie inside A's faces: their UVs lie inside A's UV range
    all_uv = np.array([tuple(d.uv) for d in uv])
    assert all_uv.min() >= -1e-9 and all_uv.max() <= 1 + 1e-9


def solid_colour_material(name, rgb):
    """An emission material whose colour comes through the UV map from a one-colour image."""
    image = bpy.data.images.new(name, 8, 8)
    image.pixels.foreach_set(np.tile([*rgb, 1.0], 64).astype(np.float32))
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    uv = nodes.new("ShaderNodeUVMap")
    emit = nodes.new("ShaderNodeEmission")
    out = nodes.new("ShaderNodeOutputMaterial")
    links.new(uv.outputs["UV"], tex.inputs["Vector"])
    links.new(tex.outputs["Color"], emit.inputs["Color"])
    links.new(emit.outputs["Emission"], out.inputs["Surface"])
    return mat


def small_cycles_view():
    """A 48-px Cycles render on the CPU, transparent film, looking at the spheres from -y.
    Standard view transform: AgX, the default from Blender 4.0, desaturates the colours."""
    scene = bpy.context.scene
    scene.view_settings.view_transform = "Standard"
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 4
    scene.cycles.use_denoising = False
    scene.render.film_transparent = True
    scene.render.resolution_x = scene.render.resolution_y = 48
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGBA"
    cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam"))
    scene.collection.objects.link(cam)
    cam.location = (0.45, -6, 0)
    cam.rotation_euler = (np.pi / 2, 0, 0)
    scene.camera = cam


def mean_render_colour(frame, path):
    scene = bpy.context.scene
    scene.frame_set(frame)
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(path)
    px = np.array(img.pixels[:], np.float32).reshape(-1, 4)
    bpy.data.images.remove(img)
    covered = px[:, 3] > 0.5
    return px[covered, :3].mean(axis=0)


def red_and_blue_spheres():
    """Two overlapping UV spheres whose image textures are one colour each: A red, B blue."""
    a = uv_sphere("A", (0, 0, 0), [])
    b = uv_sphere("B", (0.9, 0, 0), [])
    a.data.materials.append(solid_colour_material("red", (0.8, 0.05, 0.05)))
    b.data.materials.append(solid_colour_material("blue", (0.05, 0.05, 0.8)))
    return a, b


def test_a_render_shows_a_texture_at_the_start_and_b_texture_at_the_end():
    a, b = red_and_blue_spheres()
    grown(a, b)
    small_cycles_view()
    with tempfile.TemporaryDirectory() as tmp:
        start = mean_render_colour(START, os.path.join(tmp, "start.png"))
        end = mean_render_colour(END, os.path.join(tmp, "end.png"))
    assert start[0] > 3 * start[2], start  # A's red
    assert end[2] > 3 * end[0], end  # B's blue


def grown_harmonic(a, b, cap_material=""):
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = START, END
    select(a, b)
    assert bpy.ops.coremorph.grow(method="harmonic", shape_keys=4, cap_material=cap_material) == {"FINISHED"}
    pieces = sorted(bpy.context.active_object.children, key=lambda o: o.name)
    assert len(pieces) == 3
    return pieces[2]  # A, B, and the growth between them


def test_harmonic_growth_keeps_b_materials_and_uvs_on_its_revealed_skin():
    a = uv_sphere("A", (0, 0, 0), ["a"])
    b = uv_sphere("B", (0.9, 0, 0.1), ["b low", "b high"])
    table = corner_table(b)
    growth = grown_harmonic(a, b)
    assert [m.name for m in growth.data.materials] == ["a", "b low", "b high"]
    # The growth rests as B: a face whose corners are all B's own vertices is B's skin, shown whole.
    rest = growth.data.shape_keys.key_blocks["Basis"].data
    uv = growth.data.uv_layers.active.data
    whole = 0
    for poly in growth.data.polygons:
        keys = [tuple(np.round(np.array(rest[v].co), 6)) for v in poly.vertices]
        if len(set(keys)) < 3 or not all(k in table for k in keys) or min(np.linalg.norm(np.array(k)) for k in keys) < 1.0:
            continue  # a front or a face collapsed at the end, or B's skin inside A
        whole += 1
        centre_z = np.mean([k[2] for k in keys])
        if abs(centre_z - 0.1) > 0.05:
            assert growth.data.materials[poly.material_index].name == ("b high" if centre_z > 0.1 else "b low")
        for key, loop in zip(keys, poly.loop_indices):
            got = np.array(uv[loop].uv)
            assert min(np.abs(got - np.array(c)).max() for c in table[key]) < 1e-5
    assert whole > 0.25 * len(b.data.polygons), whole


def test_harmonic_fronts_take_the_cap_material_and_uvs_without_tears():
    a = uv_sphere("A", (0, 0, 0), ["a"])
    b = uv_sphere("B", (0.9, 0, 0.1), ["b"])
    cap = bpy.data.materials.new("cap")
    growth = grown_harmonic(a, b, cap_material="cap")
    names = [m.name for m in growth.data.materials]
    assert names == ["a", "b", "cap"]
    index = np.array([p.material_index for p in growth.data.polygons])
    assert (index == 2).sum() > 0 and (index == 1).sum() > 0 and (index == 0).sum() > 0
    # At a middle frame, where a front meets B's skin (one vertex once welded), the two
    # faces' UVs agree there: the texture runs on without a tear.
    bpy.context.scene.frame_set((START + END) // 2)
    evaluated = growth.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    uv = mesh.uv_layers.active.data
    seen = {1: {}, 2: {}}
    for poly in mesh.polygons:
        if poly.material_index in seen:
            for v, loop in zip(poly.vertices, poly.loop_indices):
                seen[poly.material_index].setdefault(v, []).append(np.array(uv[loop].uv))
    # The sphere's seam (u = 0 and 1 at one place) is a tear of B's own map: leave it out.
    gaps = [min(np.abs(c - k).max() for c in seen[2][v] for k in seen[1][v]) for v in seen[2]
            if v in seen[1] and all(0.05 < k[0] < 0.95 for k in seen[1][v])]
    evaluated.to_mesh_clear()
    assert len(gaps) > 10
    assert np.median(gaps) < 1e-4 and np.percentile(gaps, 95) < 1e-4, (np.median(gaps), max(gaps))


def test_a_harmonic_growth_renders_in_its_inputs_colours_at_every_frame():
    a, b = red_and_blue_spheres()
    grown_harmonic(a, b)
    small_cycles_view()
    with tempfile.TemporaryDirectory() as tmp:
        for frame in range(START, END + 1, 2):
            colour = mean_render_colour(frame, os.path.join(tmp, f"{frame}.png"))
            # Only the two inputs' colours show: no face falls back to the default grey.
            assert max(colour[0], colour[2]) > 3 * colour[1], (frame, colour)


def test_harmonic_fronts_do_not_smear_textures_across_uv_islands():
    a = uv_sphere("A", (0, 0, 0), ["a"])
    b = uv_sphere("B", (0.9, 0, 0.1), ["b"])
    # B's map in many islands, as Smart UV Project makes them for creatures.
    select(b, b)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.uv.smart_project(angle_limit=0.5)
    bpy.ops.object.mode_set(mode="OBJECT")
    b.data.calc_loop_triangles()
    corners = np.array([[b.data.vertices[v].co for v in t.vertices] for t in b.data.loop_triangles])
    b_uv = np.array([[b.data.uv_layers.active.data[loop].uv for loop in t.loops] for t in b.data.loop_triangles])
    scale = np.median(np.linalg.norm(b_uv - np.roll(b_uv, 1, 1), axis=2) / np.linalg.norm(corners - np.roll(corners, 1, 1), axis=2))
    growth = grown_harmonic(a, b, cap_material="")
    # At the middle frame, as rendered: a face whose corners took UVs from different islands
    # spans the map, its UV edges far longer than B's own map would make them.
    bpy.context.scene.frame_set((START + END) // 2)
    evaluated = growth.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    mesh.calc_loop_triangles()
    tris = mesh.loop_triangles
    points = np.array([[mesh.vertices[v].co for v in t.vertices] for t in tris])
    mesh_uv = np.array([[mesh.uv_layers.active.data[loop].uv for loop in t.loops] for t in tris])
    evaluated.to_mesh_clear()
    edges = np.linalg.norm(points - np.roll(points, 1, 1), axis=2)
    uv_edges = np.linalg.norm(mesh_uv - np.roll(mesh_uv, 1, 1), axis=2)
    area = 0.5 * np.linalg.norm(np.cross(points[:, 1] - points[:, 0], points[:, 2] - points[:, 0]), axis=1)
    spanning = (uv_edges > 8 * scale * edges + 1e-3).any(axis=1)
    assert area[spanning].sum() < 0.01 * area.sum(), area[spanning].sum() / area.sum()


def test_cap_corners_at_one_position_are_looked_up_once_in_their_order():
    from coremorph.blender import looks

    rows = np.array([[1.0, 2, 3], [0, 0, 1], [1, 2, 3], [-1, 5, 0], [0, 0, 1], [1, 2, 3]])
    first, inverse = looks._distinct_rows(rows)
    assert first.tolist() == [0, 1, 3]  # first occurrences, in the rows' order
    assert inverse.tolist() == [0, 1, 0, 2, 1, 0]
    assert np.array_equal(rows[first][inverse], rows)
