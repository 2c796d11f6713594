#!/usr/bin/env python3
"""Benchmarks. They print figures and ratios to their targets; tests never assert timings.

    scripts/bench.py grow2d     two ~10,000-vertex polygons: morph_polygons + 60 frames
    scripts/bench.py regions    region growth: single-contour pairs (traced silhouettes, glyphs) with 61
                                frames (median) next to flubber (npm) in the same run, two word pairs,
                                the 10k + 10k pair, and every ordered pair of [A-Za-z0-9] of DejaVu Sans
    scripts/bench.py fronts     the real-outline test pairs: one morph + 30 frames each (median),
                                next to flubber (npm) on the same pairs when node has it
    scripts/bench.py grow3d     harmonic morph_meshes vs CGAL's Booleans on two ~100,000-triangle
                                meshes and CGAL's sample creatures; perimeter and projection on
                                the first; the time to write the result into Blender
    scripts/bench.py composite  15 faces of ~36k vertices with 2048² textures, whole and with holes
    scripts/bench.py heads      a pair of closed 50k-vertex heads through the sphere domain
    scripts/bench.py facespace  one frame of a 45k-vertex Composite with face, PC and region keys
    scripts/bench.py photos     15 photographs at 1024² with the 68-point template
    scripts/bench.py stream     streamed composites of 100, 300 and 1,000 faces (~45k vertices,
                                1024² textures) on a Dask LocalCluster: peak RSS per worker, and
                                faces per second with 1 and 2 workers
"""

import argparse
import os
import platform
import re
import resource
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))

import coremorph  # noqa: E402


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def run_blender_bench(script_name, pattern):
    """Runs scripts/SCRIPT in background Blender; the regex match of its report, or None."""
    import re
    import subprocess

    script = os.path.join(ROOT, "scripts", script_name)
    run = subprocess.run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python", script],
                         capture_output=True, text=True)
    found = re.search(pattern, run.stdout)
    if not found:
        print(f"{script_name} failed:\n" + run.stdout[-3000:] + run.stderr[-2000:])
    return found


def wavy_disk(n, radius, waves, amplitude, offset, phase=0.0, squash=1.0):
    th = np.linspace(0, 2 * np.pi, n, endpoint=False) + phase
    r = radius * (1 + amplitude * np.sin(waves * th))
    return np.c_[r * np.cos(th) + offset[0], squash * r * np.sin(th) + offset[1]]


def bench_grow2d(repeat):
    a = wavy_disk(10000, 1.0, 7, 0.15, (0, 0))
    b = wavy_disk(10000, 1.0, 5, 0.2, (0.5, 0), phase=0.3, squash=0.8)
    times = np.linspace(0, 1, 60)
    targets_ms = {"perimeter": 50.0, "midpoint": 50.0, "projection": 50.0, "harmonic": 200.0}
    print(f"grow2d: source {len(a)} and target {len(b)} vertices, 60 frames, best of {repeat}")
    print(f"{'method':<11} {'interp':<7} {'K':>6} {'morph ms':>9} {'60 frames ms':>13} {'total ms':>9} {'vs target':>10}")
    for method, target_ms in targets_ms.items():
        for interp in ("linear", "spline"):
            morph_t = best_of(lambda: coremorph.morph_polygons(a, b, method=method, interpolation=interp), repeat)
            m = coremorph.morph_polygons(a, b, method=method, interpolation=interp)
            sample_t = best_of(lambda: m.sample(times), repeat)
            total = best_of(lambda: coremorph.morph_polygons(a, b, method=method, interpolation=interp).sample(times), repeat)
            print(f"{method:<11} {interp:<7} {m.vertex_count:>6} {morph_t * 1e3:>9.1f} {sample_t * 1e3:>13.1f} "
                  f"{total * 1e3:>9.1f} {total * 1e3 / target_ms:>6.2f}x of {target_ms:.0f}")


def _flubber_ms(pairs, repeat, options, frames):
    """Per pair, flubber's best of `repeat` for one interpolator and `frames` frames (ms), and its
    version; (None, None) without node and `npm install --prefix out/flubber flubber`."""
    import json
    import shutil
    import subprocess
    import tempfile

    modules = os.path.join(ROOT, "out", "flubber", "node_modules")
    if not (shutil.which("node") and os.path.isdir(os.path.join(modules, "flubber"))):
        return None, None
    env = {**os.environ, "NODE_PATH": modules}
    version = subprocess.run(["node", "-e", "console.log(require('flubber/package.json').version)"],
                             capture_output=True, text=True, env=env).stdout.strip()
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as fh:
        json.dump([[np.asarray(a).tolist(), np.asarray(b).tolist()] for a, b in pairs], fh)
    try:
        run = subprocess.run(["node", os.path.join(ROOT, "scripts", "bench_js", "flubber_pairs.js"), fh.name, str(repeat),
                              options, str(frames)], capture_output=True, text=True, env=env)
    finally:
        os.unlink(fh.name)
    if run.returncode != 0:
        print("flubber failed:", run.stderr[-2000:])
        return None, version
    return json.loads(run.stdout), version


FLUBBER_ARRAYS = '{"string": false, "maxSegmentLength": 1e308}'  # arrays, no points added: like for like


def bench_regions(repeat):
    import string

    from coremorph.io.glyphs import glyph_contours, text_contours

    sys.path.insert(0, os.path.join(ROOT, "tests"))
    from real_outlines import glyph_pairs, traced_pairs

    times = np.linspace(0, 1, 61)
    # One morph + 61 frames, best of `repeat`, on single-contour pairs: traced silhouettes and glyphs.
    pairs = {**{n: p for n, p in traced_pairs().items() if n.startswith("traced")}, **glyph_pairs()}
    def grown_ms(a, b):  # one morph and its frames, best of `repeat`
        return best_of(lambda: coremorph.morph_regions(a, b).sample(times), repeat) * 1e3
    ours = [grown_ms([a], [b]) for a, b in pairs.values()]
    verts = [coremorph.morph_regions([a], [b]).vertex_count for a, b in pairs.values()]
    threads = os.environ.get("COREMORPH_THREADS") or str(os.cpu_count())
    os.environ["COREMORPH_THREADS"] = "1"  # read by every parallel loop: the same pairs on one thread
    alone = [grown_ms([a], [b]) for a, b in pairs.values()]
    os.environ["COREMORPH_THREADS"] = threads
    theirs, version = _flubber_ms(list(pairs.values()), repeat, FLUBBER_ARRAYS, 61)
    print(f"regions: {len(pairs)} single-contour pairs (traced silhouettes and glyphs of tests/real_outlines.py), "
          f"one morph + 61 frames, best of {repeat}")
    print(f"region growth: median {np.median(ours):.2f} ms (quartiles {np.percentile(ours, 25):.2f} … "
          f"{np.percentile(ours, 75):.2f}, slowest {max(ours):.1f}) on {threads} threads, "
          f"{np.median(alone):.2f} ms on one; {np.median(verts):.0f} vertices per morph (median), "
          f"{np.median(ours) / 2:.2f}x of the 2 ms target")
    if theirs is None:
        print("flubber: not measured (needs node and `npm install --prefix out/flubber flubber`)")
    else:
        print(f"flubber {version}, arrays of points: median {np.median(theirs):.2f} ms in the same run; "
              f"region growth takes {np.median(ours) / np.median(theirs):.2f}x flubber's time at the median")
    for a, b in (("CAT", "DOG"), ("hello", "world")):
        A, B = text_contours(a), text_contours(b)
        word, m = grown_ms(A, B), coremorph.morph_regions(A, B)
        print(f"{a}→{b} (DejaVu Sans): {word:.2f} ms with 61 frames (best of {repeat}), {m.vertex_count} vertices, "
              f"{word / 6:.2f}x of the 6 ms target")
    a = wavy_disk(10000, 1.0, 7, 0.15, (0, 0))
    b = wavy_disk(10000, 1.0, 5, 0.2, (0.5, 0), phase=0.3, squash=0.8)
    frames = np.linspace(0, 1, 60)
    big = best_of(lambda: coremorph.morph_regions([a], [b]).sample(frames), repeat) * 1e3
    m = coremorph.morph_regions([a], [b])
    print(f"10k + 10k: {big:.1f} ms with 60 frames (best of {repeat}), {m.vertex_count} vertices, "
          f"{m.info.mesh_triangles} mesh triangles, {big / 60:.2f}x of the 60 ms target")
    chars = string.ascii_uppercase + string.ascii_lowercase + string.digits
    glyphs = {c: glyph_contours(c) for c in chars}
    each = []
    for x in chars:
        for y in chars:
            if x != y:
                t0 = time.perf_counter()
                coremorph.morph_regions(glyphs[x], glyphs[y]).sample(frames)
                each.append((time.perf_counter() - t0) * 1e3)
    print(f"all {len(each)} ordered glyph pairs of [A-Za-z0-9] in DejaVu Sans, once each with 60 frames: median "
          f"{np.median(each):.2f} ms (quartiles {np.percentile(each, 25):.2f} … {np.percentile(each, 75):.2f}, "
          f"slowest {max(each):.0f})")


def bench_fronts(repeat):
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    from real_outlines import real_pairs

    pairs = {n: p for n, p in real_pairs().items() if coremorph.morph_polygons(*p).info.core_components == 1}
    times = np.linspace(0, 1, 30)
    ours = [best_of(lambda: coremorph.morph_polygons(a, b).sample(times), repeat) * 1e3 for a, b in pairs.values()]
    print(f"fronts: {len(pairs)} single-core pairs of tests/real_outlines.py (traced, jagged, combs, glyphs), "
          f"one morph + 30 frames, best of {repeat}")
    print(f"harmonic outline morph: median {np.median(ours):.1f} ms, quartiles {np.percentile(ours, 25):.1f} … "
          f"{np.percentile(ours, 75):.1f} ms, slowest {max(ours):.0f} ms")
    regions = [best_of(lambda: coremorph.morph_regions([a], [b]).sample(times), repeat) * 1e3 for a, b in pairs.values()]
    print(f"region growth (the 2D default of grow2d and Blender): median {np.median(regions):.1f} ms, quartiles "
          f"{np.percentile(regions, 25):.1f} … {np.percentile(regions, 75):.1f} ms, slowest {max(regions):.0f} ms")
    # Arrays without added points is like for like with our output; the defaults (SVG path
    # strings, points added along segments longer than 10) are how flubber's README calls it.
    for label, options in (("arrays of points, no points added", FLUBBER_ARRAYS), ("its defaults: SVG path strings", "{}")):
        theirs, version = _flubber_ms(list(pairs.values()), repeat, options, 30)
        if theirs is None:
            print("flubber: not measured (needs node and `npm install --prefix out/flubber flubber`)")
            break
        print(f"flubber {version}, {label}: median {np.median(theirs):.1f} ms; at the median the outline morph takes "
              f"{np.median(ours) / np.median(theirs):.2f}x and region growth {np.median(regions) / np.median(theirs):.2f}x "
              f"flubber's time")


def grow3d_pairs():
    """The benchmark's pair (a UV sphere and a torus of ~100k triangles each) and, where Debian's
    libcgal-demo is installed, CGAL's sample creatures as tests/solids3d.py fits them."""
    from coremorph.testing import primitives

    sys.path.insert(0, os.path.join(ROOT, "tests"))
    import solids3d

    pairs = {"sphere + torus (the benchmark's pair)": (primitives.uv_sphere(1.0, rings=158, segments=316),
                                                      primitives.torus(0.9, 0.45, center=(0.5, 0.1, 0.2), rings=316,
                                                                       segments=158))}
    cgal = solids3d.cgal_pairs()
    for name in ("bunny → armadillo", "bear → bear_bis", "triceratops → elephant", "ball → hand"):
        found = [k for k in cgal if k.startswith(name)]
        if found:
            pairs[name] = cgal[found[0]]
    return pairs


def _wall_and_cpu(fn):
    """(wall seconds, processor seconds of this process and of the children it reaped meanwhile)."""
    def cpu():
        own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime

    c0, t0 = cpu(), time.perf_counter()
    fn()
    return time.perf_counter() - t0, cpu() - c0


def bench_grow3d(repeat):
    from coremorph import _native
    pairs = grow3d_pairs()
    print(f"grow3d: harmonic morph_meshes (the 3D default) against CGAL's corefine_and_compute_boolean_operations "
          f"(4 outputs) on the same pair, alternating, best of {repeat}")
    print("CPU: the processor time of the best harmonic run, its TetGen children's included (the machine's other "
          f"load inflates it less than the wall time); load average {os.getloadavg()[0]:.2f} at the start")
    print("| pair | triangles | Booleans | harmonic | ratio | target | harmonic CPU |")
    print("|---|---|---|---|---|---|---|")
    for name, (a, b) in pairs.items():
        booleans, harmonic = [], []
        for _ in range(repeat):  # alternating, so that other load on the machine hits both alike
            booleans.append(_native.testing.boolean_operations_seconds(a, b))
            harmonic.append(_wall_and_cpu(lambda: coremorph.morph_meshes(a, b)))
        base, (ours, cpu) = min(booleans), min(harmonic)
        if name.startswith("sphere + torus") or name.startswith("bunny"):
            target = f"≤ 4× ({'met' if ours <= 4 * base else 'missed'})"
        elif base < 0.05:
            target = f"≤ 1 s ({'met' if ours <= 1.0 else 'missed'})"
        else:
            target = ""
        print(f"| {name} | {len(a[1]):,} + {len(b[1]):,} | {base * 1e3:,.0f} ms | {ours * 1e3:,.0f} ms | "
              f"{ours / base:.1f}× | {target} | {cpu * 1e3:,.0f} ms |", flush=True)
    print(f"load average {os.getloadavg()[0]:.2f} at the end")
    a, b = next(iter(pairs.values()))
    baseline = min(_native.testing.boolean_operations_seconds(a, b) for _ in range(repeat))
    for method in ("perimeter", "projection"):
        t = best_of(lambda: coremorph.morph_meshes(a, b, method=method), repeat)
        print(f"benchmark pair, morph_meshes {method:<10}: {t * 1e3:.0f} ms = {t / baseline:.2f}x the Booleans "
              f"(target <= 1.5x)")
    pattern = r"BAKE method=(\w+) vertices=(\d+) keys_per_piece=(\[[^]]*\]) seconds=([\d.]+)"
    found = run_blender_bench("bench_bake_blender.py", pattern)
    if not found:
        return
    for line in re.finditer(pattern, found.string):
        method, v, keys, secs = line.groups()
        target = " (target < 1000 ms)" if method == "perimeter" else ""
        print(f"Blender write, {method}: {v} vertices, shape keys per piece {keys}: {float(secs) * 1e3:.0f} ms{target}")


def bench_composite(repeat):
    from coremorph.faces import composite as face_composite
    from coremorph.faces import synthetic

    print("composite: building 15 faces of ~36k vertices with 2048x2048 textures ...")
    images = None
    for template in ("default", "ibug68"):
        inputs = [synthetic.face(seed, subdivisions=9, texture_size=2048, template=template) for seed in range(15)]
        segments = len(face_composite.face_templates.resolve(template).segments)
        if images is None:
            print(f"  {len(inputs[0]['vertices'])} vertices, {len(inputs[0]['triangles'])} triangles per face")
            images = [f["image"] for f in inputs]
        t_check = best_of(lambda: [face_composite._native_face(f, face_composite.face_templates.resolve(template), "face", True)
                                   for f in inputs], repeat)
        t_comp = best_of(lambda: face_composite.composite(inputs, template=template), repeat)
        goal = 1.5 if template == "default" else 2.5
        print(f"composite, {template} template ({segments} segments): {t_comp * 1e3:.0f} ms (target < {goal} s); "
              f"input checks in Python {t_check * 1e3:.0f} ms ({100 * t_check / t_comp:.0f} %)")
        if template == "default":
            # the same faces as scans: 1 to 6 holes each (eyes, nostrils, hairline, a notch)
            holed = [synthetic.punch_holes(f, synthetic.SCAN_HOLES[:1 + k % 6]) for k, f in enumerate(inputs)]
            t_holes = best_of(lambda: face_composite.composite(holed, template=template), repeat)
            print(f"composite of the same faces with 1-6 holes each: {t_holes * 1e3:.0f} ms, "
                  f"{100 * (t_holes / t_comp - 1):+.0f} % (target <= +20 %)")
    t_avg = best_of(lambda: np.mean(np.stack(images), axis=0).astype(np.uint8), repeat)
    print(f"plain per-pixel average of the 15 images (numpy): {t_avg * 1e3:.0f} ms")


def bench_heads(repeat):
    from coremorph.faces import composite as face_composite
    from coremorph.testing import primitives
    from coremorph.faces import synthetic

    sphere = primitives.uv_sphere(1.0, rings=160, segments=320)
    pair = [synthetic.head(seed, sphere=sphere, texture_size=1024) for seed in range(2)]
    print(f"heads: a pair of closed heads of {len(pair[0]['vertices'])} vertices, {len(pair[0]['triangles'])} triangles, "
          f"1024x1024 textures, best of {repeat}")
    t_map = best_of(lambda: coremorph._native.sphere_map((pair[0]["vertices"], pair[0]["triangles"])), repeat)
    t_mesh = best_of(lambda: face_composite.composite(pair, texture=False), repeat)
    t_all = best_of(lambda: face_composite.composite(pair), repeat)
    r = face_composite.composite(pair)
    print(f"sphere map of one head: {t_map * 1e3:.0f} ms; flipped {r.sphere_flipped}, "
          f"worst |ln area ratio| {max(r.sphere_distortion):.2f}")
    print(f"composite through the sphere domain: mesh {t_mesh * 1e3:.0f} ms, mesh and texture {t_all * 1e3:.0f} ms "
          f"(target < 3 s)")


def bench_photos(repeat):
    from coremorph.faces import photos as photo_composite
    from coremorph.faces import synthetic

    photos = [synthetic.photo(seed, 1024) for seed in range(15)]
    images, marks = zip(*photos)
    print(f"photos: 15 photographs at 1024x1024, 68 landmarks (63 segments), best of {repeat}")
    t_avg = best_of(lambda: np.mean(np.stack(images), axis=0).astype(np.uint8), repeat)
    for warp, target in (("triangles", 1.0), ("beier_neely", None)):
        t = best_of(lambda: photo_composite.composite_images(images, marks, warp=warp), repeat if warp == "triangles" else 1)
        goal = f" (target < {target:.0f} s)" if target else ""
        print(f"composite_images, {warp:<11}: {t * 1e3:.0f} ms{goal}; {t / t_avg:.1f}x the plain per-pixel mean ({t_avg * 1e3:.0f} ms)")


def bench_facespace(repeat):
    found = run_blender_bench("bench_facespace_blender.py",
                              r"FACESPACE vertices=(\d+) keys=(\d+) nonzero=(\d+) median_ms=([\d.]+) build_s=([\d.]+)")
    if not found:
        return
    v, k, nz, ms, build = found.groups()
    print(f"facespace: Composite of 15 faces, {v} vertices, {k} shape keys ({nz} non-zero); built in {build} s")
    print(f"evaluating one frame after a slider moves: {ms} ms median of 20 (target < 16 ms)")


def bench_large3d(repeat):
    """5M and 2M triangles: time, progress reports and peak memory, each in a fresh process
    (ru_maxrss is a high-water mark)."""
    import subprocess

    code = """
import resource, sys, time
sys.path.insert(0, {addon!r})
import coremorph
from coremorph.testing.primitives import uv_sphere
rings, segments = {rings}, {segments}
a = uv_sphere(1.0, rings=rings, segments=segments)
b = uv_sphere(1.0, center=(0.8, 0.1, 0.05), rings=rings, segments=segments)
calls = []
t = time.perf_counter()
m = coremorph.morph_meshes(a, b, method={method!r}, progress=calls.append)
dt = time.perf_counter() - t
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(f"{{{method!r}:>10}} {{len(a[1]) + len(b[1]):>10}} {{dt:>8.1f}} {{len(calls):>9}} {{peak:>12.0f}}")
"""
    print("large3d: two overlapping UV spheres, one run each")
    print(f"{'method':>10} {'triangles':>10} {'time s':>8} {'progress':>9} {'peak RSS MB':>12}")
    for method, sizes in (("perimeter", ((500, 1000), (790, 1580))), ("harmonic", ((500, 1000),))):
        for rings, segments in sizes:
            subprocess.run([sys.executable, "-c", code.format(addon=os.path.join(ROOT, "addon"), rings=rings,
                                                              segments=segments, method=method)], check=True)


def _peak_rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def bench_stream(repeat):
    """Each run has its own LocalCluster, as ru_maxrss is a process's high-water mark. The faces
    are 12 distinct files on disk, cycled: the workers read every one from the file system."""
    import subprocess
    import tempfile

    import distributed

    from coremorph.faces import composite as face_composite

    from coremorph.faces import synthetic
    from coremorph.io.face_files import write_face_file

    pool_dir = tempfile.mkdtemp(prefix="coremorph-bench-stream-")
    pool = []
    for seed in range(12):
        path = os.path.join(pool_dir, f"subject{seed:02d}.obj")
        face = synthetic.face(seed, subdivisions=10, texture_size=1024)
        write_face_file(path, face)
        pool.append(path)
    size_mb = sum(os.path.getsize(os.path.join(pool_dir, f)) for f in os.listdir(pool_dir)) / len(pool) / 1e6
    print(f"stream: {len(face['vertices'])} vertices, {len(face['triangles'])} triangles, 1024x1024 texture per face; "
          f"{size_mb:.1f} MB of files per face")

    def run(n, workers):
        paths = [pool[k % len(pool)] for k in range(n)]
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
        with distributed.Client(cluster) as client:
            t0 = time.perf_counter()
            result = coremorph.composite_stream(paths, client=client, names=[f"f{k}" for k in range(n)])
            dt = time.perf_counter() - t0
            rss = sorted(client.run(_peak_rss_mb).values())
        cluster.close()
        assert len(result.names) == n and not result.failed
        return dt, rss

    # Baseline in this run: the in-process composite, every face in memory, in a fresh process.
    code = f"""
import sys, time, resource
sys.path.insert(0, {os.path.join(ROOT, 'addon')!r})
from coremorph.faces import composite as face_composite
from coremorph.io.face_files import read_face_file
pool = {pool!r}
faces = [read_face_file(pool[k % len(pool)]) for k in range(100)]
t = time.perf_counter()
face_composite.composite(faces)
print(time.perf_counter() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""
    base_t, base_rss = (float(x) for x in subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                                                         text=True).stdout.split())
    print(f"baseline: in-process composite of 100 faces held in memory: {base_t:.1f} s (without reading), "
          f"peak RSS {base_rss:.0f} MB")
    print(f"{'faces':>6} {'workers':>8} {'time s':>8} {'faces/s':>8} {'peak RSS per worker MB':>24}")
    rows = {}
    for n, workers in ((100, 1), (100, 2), (300, 2), (1000, 2)):
        dt, rss = run(n, workers)
        rows[(n, workers)] = (dt, rss)
        print(f"{n:>6} {workers:>8} {dt:>8.1f} {n / dt:>8.2f} {' / '.join(f'{r:.0f}' for r in rss):>24}")
    peak = {n: max(rows[(n, 2)][1]) for n in (100, 300, 1000)}
    growth = peak[1000] / peak[100] - 1
    print(f"peak RSS per worker from 100 to 1,000 faces: {peak[100]:.0f} → {peak[1000]:.0f} MB ({100 * growth:+.0f} %, "
          f"target within ±20 %); {peak[1000] / base_rss:.2f}x the in-process baseline's RSS at 100 faces")
    one, two = 100 / rows[(100, 1)][0], 100 / rows[(100, 2)][0]
    print(f"scaling at 100 faces: {one:.2f} faces/s on 1 worker, {two:.2f} on 2: efficiency {100 * two / (2 * one):.0f} %")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    benches = {"grow2d": bench_grow2d, "regions": bench_regions, "fronts": bench_fronts, "grow3d": bench_grow3d, "large3d": bench_large3d, "composite": bench_composite, "heads": bench_heads,
               "facespace": bench_facespace, "photos": bench_photos, "stream": bench_stream}
    parser.add_argument("bench", choices=list(benches))
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    benches[args.bench](args.repeat)


if __name__ == "__main__":
    main()
