"""Determinism is a guarantee: the same inputs and options give the same output bytes in every
process and under every COREMORPH_THREADS. Every case of determinism_cases runs in separate
processes (threads 1, 2 and 8, and 8 once more), and every array of its result must hash the same."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import coremorph
from coremorph import composite_stream
import determinism_cases
from determinism_cases import CASES, digest

# (label, COREMORPH_THREADS): the first run is the one the others are compared with.
RUNS = (("1 thread", "1"), ("2 threads", "2"), ("8 threads", "8"), ("8 threads again", "8"))


@pytest.fixture(scope="module")
def digests():
    """{run label: {case: {array: digest}}}, the runs in parallel processes."""
    package = os.path.dirname(os.path.abspath(coremorph.__file__))
    script = os.path.abspath(determinism_cases.__file__)
    procs = {}
    for label, threads in RUNS:
        env = {**os.environ, "COREMORPH_THREADS": threads, "COREMORPH_ADDON_DIR": os.path.dirname(package)}
        procs[label] = subprocess.Popen([sys.executable, script, *CASES], env=env, stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True)
    out = {}
    for label, proc in procs.items():
        stdout, stderr = proc.communicate(timeout=900)
        assert proc.returncode == 0, f"the run with {label} failed:\n{stderr}"
        result = json.loads(stdout)
        assert (result["threads"], result["package"]) == (dict(RUNS)[label], package)
        out[label] = result["cases"]
    return out


def test_digests_see_dtype_shape_and_bytes():
    a = np.arange(6, dtype=np.float64).reshape(2, 3)
    assert digest(a) == digest(a.copy()) == digest(np.asfortranarray(a))
    assert len({digest(a), digest(a.reshape(3, 2)), digest(a.astype(np.float32)), digest(a + 1e-16 * a.max()),
                digest(np.nextafter(a, 10))}) == 5
    assert digest({"n": 0.1}) != digest({"n": 0.1 + 2 ** -56})


@pytest.mark.parametrize("case", list(CASES))
def test_the_same_bytes_in_every_process_and_thread_count(digests, case):
    runs = {label: digests[label][case] for label, _ in RUNS}
    for label, arrays in runs.items():
        assert "error" not in arrays, f"{case} raised with {label}:\n{arrays['error']}"
    (first_label, first), *others = runs.items()
    assert len(first) >= 4, f"{case} gave too little to compare: {sorted(first)}"
    differing = {label: sorted(k for k in set(first) | set(arrays) if first.get(k) != arrays.get(k))
                 for label, arrays in others}
    differing = {label: keys for label, keys in differing.items() if keys}
    assert not differing, f"{case}: bytes that differ from the run with {first_label}: {differing}"


def test_a_cluster_composite_gives_the_same_bytes_on_any_cluster(tmp_path):
    """A Dask composite merges its chunks' sums in a tree fixed by their order: one worker or
    three, whichever chunk ends first, the bytes are the same."""
    distributed = pytest.importorskip("distributed")
    from coremorph.faces import composite as face_composite
    from coremorph.faces import synthetic
    from coremorph.io.face_files import write_face_file

    paths = []
    for k in range(12):
        paths.append(str(tmp_path / f"subject{k:02d}.obj"))
        write_face_file(paths[-1], synthetic.face(k, strength=1.2))
    runs = []
    for workers in (1, 3):
        with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=False,
                                      dashboard_address=None) as cluster, distributed.Client(cluster) as client:
            r = composite_stream(paths, client=client, weights=np.linspace(1, 2, 12), chunk_size=2, pca=3,
                                         groups={"even": list(range(0, 12, 2))})
        arrays = {"vertices": r.vertices, "texture": r.texture, "coverage": r.coverage, "pca": r.shape_pca.components,
                  "group vertices": r.groups["even"][0], "group texture": r.groups["even"][1]}
        runs.append({name: digest(value) for name, value in arrays.items()})
    assert runs[0] == runs[1], [name for name in runs[0] if runs[0][name] != runs[1][name]]
