#!/usr/bin/env python3
"""Benchmarks. They print figures and ratios to their targets; tests never assert timings.

    scripts/bench.py grow2d     two ~10,000-vertex polygons: morph_polygons + 60 frames
"""

import argparse
import os
import platform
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


def wavy_disk(n, radius, waves, amplitude, offset, phase=0.0, squash=1.0):
    th = np.linspace(0, 2 * np.pi, n, endpoint=False) + phase
    r = radius * (1 + amplitude * np.sin(waves * th))
    return np.c_[r * np.cos(th) + offset[0], squash * r * np.sin(th) + offset[1]]


def bench_grow2d(repeat):
    a = wavy_disk(10000, 1.0, 7, 0.15, (0, 0))
    b = wavy_disk(10000, 1.0, 5, 0.2, (0.5, 0), phase=0.3, squash=0.8)
    times = np.linspace(0, 1, 60)
    target_ms = 50.0
    print(f"grow2d: source {len(a)} and target {len(b)} vertices, 60 frames, best of {repeat}")
    print(f"{'method':<11} {'interp':<7} {'K':>6} {'morph ms':>9} {'60 frames ms':>13} {'total ms':>9} {'vs 50 ms':>9}")
    for method in ("perimeter", "midpoint", "projection"):
        for interp in ("linear", "spline"):
            morph_t = best_of(lambda: coremorph.morph_polygons(a, b, method=method, interpolation=interp), repeat)
            m = coremorph.morph_polygons(a, b, method=method, interpolation=interp)
            sample_t = best_of(lambda: m.sample(times), repeat)
            total = best_of(lambda: coremorph.morph_polygons(a, b, method=method, interpolation=interp).sample(times), repeat)
            print(f"{method:<11} {interp:<7} {m.vertex_count:>6} {morph_t * 1e3:>9.1f} {sample_t * 1e3:>13.1f} "
                  f"{total * 1e3:>9.1f} {total * 1e3 / target_ms:>8.2f}x")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bench", choices=["grow2d"])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    {"grow2d": bench_grow2d}[args.bench](args.repeat)


if __name__ == "__main__":
    main()
