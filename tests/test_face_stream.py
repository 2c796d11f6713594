"""Streamed composites, in this process and on a Dask LocalCluster: the same answer as the
in-process composite, faces read by the workers, a killed worker survived, a corrupt face
failing alone."""

import os
import signal

import numpy as np
import pytest

from coremorph.faces import composite as face_composite
from coremorph.faces.stream import composite_stream

from coremorph.faces import space as face_space

from coremorph.faces import synthetic
from coremorph.faces.sums import FaceSums
from coremorph.io.face_files import write_face_file

N_FACES = 60


def _size(vertices):
    return float(np.linalg.norm(np.ptp(vertices, axis=0)))


def _same_composite(a, b):
    """Vertices within 1e-9 of the size, texture within 1 grey level, landmarks alike."""
    size = _size(a.vertices)
    assert np.abs(a.vertices - b.vertices).max() <= 1e-9 * size
    assert np.abs(a.texture.astype(int) - b.texture.astype(int)).max() <= 1
    for name in a.landmarks:
        assert np.allclose(a.landmarks[name], b.landmarks[name], atol=1e-9 * size, equal_nan=True)
    assert np.allclose(a.weights, b.weights) and list(a.names) == list(b.names)
    assert np.allclose(np.asarray(a.placed), np.asarray(b.placed))


@pytest.fixture(scope="module")
def face_files(tmp_path_factory):
    """60 synthetic faces on disk (OBJ, MTL, PNG, landmarks JSON), and the same faces as read back."""
    from coremorph.io.face_files import read_face_file

    d = tmp_path_factory.mktemp("faces")
    paths = []
    for k in range(N_FACES):
        path = str(d / f"subject{k:02d}.obj")
        write_face_file(path, synthetic.face(k, strength=1.2))
        paths.append(path)
    return paths, [read_face_file(p) for p in paths]


@pytest.fixture(scope="module")
def in_process(face_files):
    paths, faces = face_files
    names = [os.path.splitext(os.path.basename(p))[0] for p in paths]
    return face_composite.composite(faces, names=names)


@pytest.fixture(scope="module")
def client():
    import distributed
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_streaming_in_process_matches_the_composite(face_files, in_process):
    paths, faces = face_files
    names = in_process.names
    streamed = composite_stream(faces[:12], names=names[:12], keep=["remeshed", "warped_textures"])
    whole = face_composite.composite(faces[:12], names=names[:12])
    _same_composite(whole, streamed)
    assert np.abs(whole.remeshed - streamed.remeshed).max() == 0
    assert all(np.array_equal(a, b) for a, b in zip(whole.warped_textures, streamed.warped_textures))


def test_a_stream_keeps_nothing_per_face_unless_asked(face_files):
    paths, _ = face_files
    r = composite_stream(paths[:4])
    assert r.remeshed is None and r.warped_textures == []
    assert len(r.aligned_landmarks) == 4 and r.names == ["subject00", "subject01", "subject02", "subject03"]
    with pytest.raises(ValueError, match="kept no remeshed faces"):
        face_space.shape_space(r)
    with pytest.raises(ValueError, match="kept no remeshed faces"):
        face_space.group_composite(r, [0, 1])


def test_weights_and_groups_stream_in_one_pass(face_files):
    paths, faces = face_files
    w = np.linspace(0.5, 2.0, 10)
    whole = face_composite.composite(faces[:10], weights=w, names=[f"s{k}" for k in range(10)])
    streamed = composite_stream(paths[:10], weights=w, names=[f"s{k}" for k in range(10)],
                                        groups={"high": ["s1", "s4", "s7"], "low": [0, 2]})
    size = _size(whole.vertices)
    assert np.abs(whole.vertices - streamed.vertices).max() <= 1e-6 * size  # the files hold 9 digits
    for label, members in (("high", [1, 4, 7]), ("low", [0, 2])):
        shape, tex = face_space.group_composite(whole, members)
        assert np.abs(streamed.groups[label][0] - shape).max() <= 1e-6 * size
        assert np.abs(streamed.groups[label][1].astype(int) - tex).max() <= 1


def test_partial_sums_merge_in_any_order(face_files):
    _, faces = face_files
    ref = composite_stream(faces[:6], pca=3, keep=["remeshed"])
    # The same six faces summed as ((0 1) (2 3)) (4 5) and as 5 (4 (3 (2 (1 0)))).
    from coremorph.faces import sums as face_stream
    from coremorph.faces import templates
    from coremorph.faces.inputs import DEFAULT_WARP

    plan = face_stream.StreamPlan("t", faces[0], 0, templates.resolve(None), None,
                                  DEFAULT_WARP, None, True, (0, 0), frozenset(), (), 64)
    parts = [face_stream.run_faces(plan, [(i, faces[i], 1.0, f"face{i}")]) for i in range(6)]
    tree = parts[0].merge(parts[1]).merge(parts[2].merge(parts[3])).merge(parts[4].merge(parts[5]))
    chain = parts[0]
    for p in parts[1:]:
        chain = p.merge(chain)
    for s in (tree, chain):
        assert isinstance(s, FaceSums) and sorted(s.faces) == list(range(6))
        assert np.abs(s.vertices / s.weight - ref.vertices).max() < 1e-12 * _size(ref.vertices)
        space = s.sketch.space(3)
        assert np.allclose(space.explained, ref.shape_pca.explained, atol=1e-12)


def test_pca_sketch_beyond_its_rank_keeps_the_leading_components():
    rng = np.random.default_rng(3)
    basis = np.linalg.qr(rng.normal(size=(300, 5)))[0].T
    x = (rng.normal(size=(200, 5)) * [9, 5, 3, 2, 1]) @ basis + 0.01 * rng.normal(size=(200, 300))
    exact = face_space.pca(x, 5)
    sketch = face_space.ShapeSketch.of(x[0], 12)
    for row in x[1:]:
        sketch = sketch.merge(face_space.ShapeSketch.of(row, 12))
    assert len(sketch.rows) <= 24
    got = sketch.space(5)
    assert np.allclose(got.explained, exact.explained, rtol=1e-3)
    assert np.all(np.abs(np.abs(np.sum(got.components * exact.components, axis=1)) - 1) < 1e-4)


def test_the_cluster_gives_the_in_process_answer(face_files, in_process, client):
    paths, _ = face_files
    seen = []
    streamed = composite_stream(paths, client=client, pca=N_FACES - 1, progress=seen.append)
    _same_composite(in_process, streamed)
    exact = face_space.shape_space(in_process)
    got = streamed.shape_pca
    assert np.abs(exact.explained - got.explained).max() <= 1e-6
    # Up to sign, for the components whose variance stands clear of rounding.
    clear = exact.explained > 1e-6
    dots = np.abs(np.sum(exact.components[clear] * got.components[clear], axis=1))
    assert np.all(np.abs(dots - 1) < 1e-6)
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) > 2
    assert streamed.failed == []


def test_a_killed_worker_is_survived(face_files, in_process):
    import distributed
    paths, _ = face_files
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    with distributed.Client(cluster) as c:
        before = set(c.run(os.getpid).values())
        killed = []

        def kill_a_busy_worker(fraction):
            if killed:
                return
            busy = [addr for addr, tasks in c.processing().items() if tasks]
            pids = c.run(os.getpid)
            if busy:
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed.append(pids[busy[0]])

        streamed = composite_stream(paths, client=c, chunk_size=2, progress=kill_a_busy_worker)
        after = set(c.run(os.getpid).values())
    cluster.close()
    assert killed and killed[0] in before and killed[0] not in after
    _same_composite(in_process, streamed)


def test_a_corrupt_face_fails_alone_by_name(face_files, client, tmp_path):
    paths, faces = face_files
    bad = tmp_path / "broken.obj"
    bad.write_text("v 0 0 0\nv 1 0\nf 1 2 3\n")
    (tmp_path / "broken.landmarks.json").write_text('{"landmarks": {}}')
    some = paths[:5] + [str(bad)] + paths[5:8]
    streamed = composite_stream(some, client=client)
    assert [name for name, _ in streamed.failed] == ["broken"]
    assert "a vertex needs three coordinates (line 2)" in streamed.failed[0][1]
    rest = face_composite.composite(faces[:8], names=[f"subject{k:02d}" for k in range(8)])
    _same_composite(rest, streamed)
    with pytest.raises(ValueError, match="broken"):
        composite_stream(some, client=client, strict=True)


def test_stream_inputs_are_checked(face_files, client):
    paths, faces = face_files
    with pytest.raises(ValueError, match="on a cluster, faces are file paths"):
        composite_stream(faces[:3], client=client)
    with pytest.raises(ValueError, match="keep: unknown"):
        composite_stream(paths[:3], keep=["textures"])
    with pytest.raises(TypeError, match="pca"):  # the in-memory composite takes no streaming options
        face_composite.composite(faces[:3], pca=2)
    with pytest.raises(ValueError, match="group 'g': unknown face"):
        composite_stream(paths[:3], groups={"g": ["nobody", "subject00"]})
    with pytest.raises(ValueError, match="allow 1 to 2"):
        composite_stream(paths[:3], pca=3)
