"""Cancelling long native calls: the work stops at its next progress report and nothing is returned."""

import time

import numpy as np
import pytest

import coremorph
from coremorph.testing.primitives import uv_sphere


def big_pair():
    a = uv_sphere(1.0, rings=160, segments=320)
    b = (a[0] + [0.8, 0.1, 0.05], a[1])
    return a, b


@pytest.mark.parametrize("method, pieces", [("harmonic", 3), ("perimeter", 2)])
def test_a_job_runs_to_completion_with_progress(method, pieces):
    a, b = big_pair()
    job = coremorph.NativeJob(coremorph.morph_meshes, a, b, method=method)
    job.start()
    morph = job.wait(120)
    assert len(morph.pieces) == pieces and job.fraction == 1.0


@pytest.mark.parametrize("method", ["harmonic", "perimeter"])
def test_cancel_stops_the_native_work_early_and_raises_cancelled(method):
    """Harmonic growth reports after each stage (Mesh_3 reports nothing), perimeter growth
    during corefinement: either stops at its next report."""
    a, b = big_pair()
    t0 = time.perf_counter()
    coremorph.morph_meshes(a, b, method=method)
    full = time.perf_counter() - t0

    job = coremorph.NativeJob(coremorph.morph_meshes, a, b, method=method).start()
    while job.fraction < 0.15 and not job.done():
        time.sleep(0.002)
    t1 = time.perf_counter()
    job.cancel()
    with pytest.raises(coremorph.Cancelled):
        job.wait(120)
    assert job.result is None
    stopped_after = time.perf_counter() - t1
    assert stopped_after < full, f"cancel took {stopped_after:.2f} s, the whole morph {full:.2f} s"


def test_a_progress_callback_that_raises_stops_the_composite_too():
    from coremorph.faces import synthetic

    faces = [synthetic.face(s) for s in range(3)]

    def stop(fraction):
        if fraction > 0.2:
            raise coremorph.Cancelled("stop")

    with pytest.raises(coremorph.Cancelled):
        coremorph.composite(faces, progress=stop)
