"""Photograph composites: landmarks aligned, every image warped onto their mean, averaged."""

import os
import subprocess
import sys

import numpy as np
import pytest

from coremorph.testing import measure

from coremorph.faces import photos as photo_composite

from coremorph.faces import synthetic
from coremorph.io.landmarks import read_pts, write_pts

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INNER = slice(17, 68)  # brows, nose, eyes and lips: the inner face


@pytest.fixture(scope="module")
def photos():
    return [synthetic.photo(seed, 512) for seed in range(10)]


def test_identical_inputs_return_the_input_exactly(photos):
    image, marks = photos[0]
    for warp in photo_composite.WARPS:
        r = photo_composite.composite_images([image] * 3, [marks] * 3, warp=warp)
        np.testing.assert_array_equal(r.image, image)
        np.testing.assert_allclose(r.landmarks, marks, atol=1e-9)


def blob(shape, centre, sigma=1.5):
    ys, xs = np.mgrid[:shape[0], :shape[1]]
    dark = np.exp(-((xs - centre[0]) ** 2 + (ys - centre[1]) ** 2) / (2 * sigma ** 2))
    return np.repeat((255 * (1 - dark))[..., None], 3, axis=2).astype(np.uint8)


@pytest.mark.parametrize("warp", photo_composite.WARPS)
def test_each_warp_puts_the_landmarks_on_the_mean_within_a_pixel(photos, warp):
    images, marks = zip(*photos[:4])
    r = photo_composite.composite_images(images, marks, warp=warp)
    worst = 0.0
    for i in (1, 2, 3):
        for k in (8, 19, 24, 30, 36, 39, 42, 45, 48, 51, 54, 57):  # clear of the image border
            src = blob(images[i].shape, marks[i][k])
            out = photo_composite._warp(src, marks[i], r.landmarks, 512, 512, warp, r.template, photo_composite.DEFAULT_WARP)
            darkness = 255.0 - out[..., 0]
            x, y = np.round(r.landmarks[k]).astype(int)
            win = darkness[y - 6:y + 7, x - 6:x + 7]
            ys, xs = np.mgrid[y - 6:y + 7, x - 6:x + 7]
            centroid = np.array([(xs * win).sum(), (ys * win).sum()]) / win.sum()
            worst = max(worst, float(np.linalg.norm(centroid - r.landmarks[k])))
    assert worst <= 1.0, f"{warp}: a landmark lands {worst:.2f} px from the mean"


def similarity_aligned_mean(images, marks, target):
    """Each image moved by the similarity of its landmarks alone, then averaged."""
    from coremorph import _native

    frame = np.array([(0, 0), (511, 0), (0, 511), (511, 511)], float)
    moved = [_native.warp_image_triangles(im, photo_composite.apply_2d(photo_composite.similarity_2d(target, m), frame),
                                          frame, np.array([[0, 1, 2], [1, 3, 2]]), width=512, height=512) for im, m in zip(images, marks)]
    return np.mean(np.stack(moved).astype(float), axis=0)


def test_the_composite_is_sharper_than_plain_and_aligned_means(photos):
    images, marks = zip(*photos)
    r = photo_composite.composite_images(images, marks)
    inner = r.landmarks[INNER]
    plain = np.mean(np.stack(images).astype(float), axis=0)
    field = photo_composite.composite_images(images, marks, warp="beier_neely")
    sharp = {"one face": measure.mean_gradient(images[0], inner), "composite": measure.mean_gradient(r.image, inner),
             "beier-neely": measure.mean_gradient(field.image, inner), "plain mean": measure.mean_gradient(plain, inner),
             "similarity mean": measure.mean_gradient(similarity_aligned_mean(images, marks, r.landmarks), inner)}
    print(sharp)
    assert sharp["composite"] > 1.5 * sharp["plain mean"], sharp
    assert sharp["composite"] > 1.1 * sharp["similarity mean"], sharp
    assert sharp["composite"] >= 0.98 * sharp["beier-neely"], sharp  # the default is at least as sharp
    assert sharp["composite"] < sharp["one face"]  # an average is smoother than any one face


def test_bad_photo_input_is_named(photos):
    image, marks = photos[0]
    with pytest.raises(ValueError, match="image 1: landmarks must be \\(68, 2\\)"):
        photo_composite.composite_images([image, image], [marks, marks[:60]], template="ibug68")
    with pytest.raises(ValueError, match="lies far outside the image"):
        photo_composite.composite_images([image, image], [marks, marks / 512.0 * 5000])
    with pytest.raises(ValueError, match="unknown warp 'affine'"):
        photo_composite.composite_images([image], [marks], warp="affine")
    with pytest.raises(ValueError, match="one set per image"):
        photo_composite.composite_images([image, image], [marks])


def test_trait_groups_of_photographs(photos):
    images, marks = zip(*photos[:4])
    r = photo_composite.composite_images(images, marks)
    np.testing.assert_array_equal(r.group([2]), r.warped[2])
    with pytest.raises(ValueError, match="face indices"):
        r.group([7])


def test_the_cli_composites_photographs_with_pts_files(tmp_path, photos):
    from coremorph import _native

    paths, pts = [], []
    for k, (image, marks) in enumerate(photos[:3]):
        paths.append(str(tmp_path / f"face{k}.png"))
        _native.write_image(paths[-1], image)
        pts.append(str(tmp_path / f"face{k}.pts"))
        write_pts(pts[-1], marks)
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.environ.get("COREMORPH_ADDON_DIR", os.path.join(ROOT, "addon")))
    r = subprocess.run([sys.executable, "-m", "coremorph", "composite2d", *paths, "--landmarks", *pts, "--out", str(out)],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert _native.read_image(str(out / "composite.png")).shape == (512, 512, 3)
    assert read_pts(str(out / "composite.pts")).shape == (68, 2)
    assert (out / "warped_02.png").is_file()


def test_the_adaptive_beier_neely_field_matches_the_exact_one(photos):
    """The default field is sampled where it bends; against one exact sample per pixel
    (field_step=1), on a picture whose colours are its own coordinates."""
    from coremorph import _native
    from coremorph.faces.templates import IBUG68_TEMPLATE

    segs = IBUG68_TEMPLATE.segment_indices()
    y, x = np.mgrid[:256, :256]
    coords = np.dstack([x, y, np.zeros_like(x)]).astype(np.uint8)
    (_, a), (_, b) = photos[0], photos[1]
    src = [(*a[i] / 2, *a[j] / 2) for i, j in segs]  # the 512² landmarks on a 256² picture
    dst = [(*b[i] / 2, *b[j] / 2) for i, j in segs]
    exact = _native.warp_image(coords, src, dst, width=256, height=256, warp=photo_composite.DEFAULT_WARP,
                               field_step=1).astype(float)
    adaptive = _native.warp_image(coords, src, dst, width=256, height=256, warp=photo_composite.DEFAULT_WARP).astype(float)
    inside = np.all((exact[..., :2] > 1) & (exact[..., :2] < 254), axis=2)  # not clamped at the border
    error = np.hypot(*(adaptive - exact)[..., :2].transpose(2, 0, 1))[inside]
    assert error.max() <= 1.5 and error.mean() <= 0.1, (error.max(), error.mean())  # px, through 8-bit rounding


def test_source_points_follow_the_triangle_warp_back_into_the_image(photos):
    (_, source), (_, target) = photos[0], photos[1]
    size = 256
    source, target = source * size / 512, target * size / 512
    ys, xs = np.mgrid[:size, :size]
    ramp = np.dstack([xs, ys, np.zeros_like(xs)]).astype(np.uint8)  # each pixel holds its own (x, y)
    warped = photo_composite._warp(ramp, source, target, size, size, "triangles", None, None)
    points = np.random.default_rng(3).integers(0, size, size=(400, 2)).astype(float)
    back = photo_composite.source_points(source, target, size, size, points)
    inside = np.all((back >= 0) & (back <= size - 1), axis=1)  # the warp clamps beyond the image
    assert inside.sum() > 300
    seen = warped[points[:, 1].astype(int), points[:, 0].astype(int), :2].astype(float)
    assert np.abs(seen - back)[inside].max() <= 0.75  # the ramp's rounding and nothing more
    np.testing.assert_allclose(photo_composite.source_points(source, target, size, size, target), source, atol=1e-9)
    with pytest.raises(ValueError, match="outside the 256×256 frame"):
        photo_composite.source_points(source, target, size, size, [[-5.0, 3.0]])
