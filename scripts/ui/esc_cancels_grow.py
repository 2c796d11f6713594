"""Esc cancels a 3D Growth Morph in a real window (not part of the test suites: it needs a display).

    xvfb-run -a blender --factory-startup --enable-event-simulate --python scripts/ui/esc_cancels_grow.py

Two 360k-triangle spheres are grown with INVOKE_DEFAULT (the modal operator); Esc is sent
0.3 s later, and the objects left in the file are written to /tmp/coremorph_esc.log.
"""
import sys, time
sys.path.insert(0, __import__("os").path.join(__import__("os").path.dirname(__import__("os").path.abspath(__file__)), "..", "..", "addon"))
import bpy
import coremorph
from coremorph.testing import primitives
bpy.ops.wm.read_homefile(use_empty=True)
coremorph.register()

def mesh_object(name, mesh):
    v, f = mesh
    me = bpy.data.meshes.new(name); me.from_pydata(v.tolist(), [], f.tolist())
    o = bpy.data.objects.new(name, me); bpy.context.scene.collection.objects.link(o); return o

a = mesh_object("A", primitives.uv_sphere(1.0, rings=300, segments=600))
b = mesh_object("B", primitives.uv_sphere(1.0, center=(0.8, 0.1, 0), rings=300, segments=600))
state = {"step": 0, "t": 0}
log = open("/tmp/coremorph_esc.log", "w")

def tick():
    win = bpy.context.window_manager.windows[0]
    area = next(a for a in win.screen.areas if a.type == "VIEW_3D") if any(a.type == "VIEW_3D" for a in win.screen.areas) else win.screen.areas[0]
    s = state["step"]
    if s == 0:
        for o in bpy.context.view_layer.objects: o.select_set(True)
        bpy.context.view_layer.objects.active = b
        with bpy.context.temp_override(window=win, area=area):
            r = bpy.ops.coremorph.grow("INVOKE_DEFAULT")
        log.write(f"invoke -> {r}, objects {len(bpy.data.objects)}\n"); log.flush()
        state["step"] = 1; state["t"] = time.time()
        return 0.3
    if s == 1:
        win.event_simulate(type="ESC", value="PRESS")
        win.event_simulate(type="ESC", value="RELEASE")
        log.write("sent ESC\n"); log.flush()
        state["step"] = 2
        return 3.0
    log.write(f"after: objects {len(bpy.data.objects)} names {[o.name for o in bpy.data.objects]}\n"); log.close()
    bpy.ops.wm.quit_blender()
    return None

bpy.app.timers.register(tick, first_interval=1.0)
