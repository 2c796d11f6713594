"""Image files through _native.read_image / write_image (stb): formats, channels, errors.
OpenCV's Python module, a different decoder, checks what ours writes and writes what ours reads."""

import cv2
import numpy as np
import pytest

from coremorph import _native


def _picture(h, w, c, seed=0):
    rng = np.random.default_rng(seed)
    # Smooth content, so that JPEG's error stays small and measurable.
    y, x = np.mgrid[0:h, 0:w]
    base = np.stack([(x * 255 // max(w - 1, 1)), (y * 255 // max(h - 1, 1)), ((x + y) * 127 // max(h + w - 2, 1))], -1)
    if c == 4:
        base = np.concatenate([base, rng.integers(0, 256, (h, w, 1))], -1)
    return base.astype(np.uint8)


@pytest.mark.parametrize("channels", [3, 4])
def test_png_round_trip_is_exact_and_opencv_reads_the_same_pixels(tmp_path, channels):
    image = _picture(37, 53, channels)
    path = str(tmp_path / "a.png")
    _native.write_image(path, image)
    np.testing.assert_array_equal(_native.read_image(path), image)
    theirs = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    code = cv2.COLOR_BGRA2RGBA if channels == 4 else cv2.COLOR_BGR2RGB
    np.testing.assert_array_equal(cv2.cvtColor(theirs, code), image)


def test_jpeg_is_written_with_a_small_error(tmp_path):
    image = _picture(64, 80, 3)
    path = str(tmp_path / "a.JPG")
    _native.write_image(path, image)
    back = _native.read_image(path)
    assert back.shape == image.shape and back.dtype == np.uint8
    assert np.abs(back.astype(int) - image).mean() < 2.0
    theirs = cv2.cvtColor(cv2.imread(path), cv2.COLOR_BGR2RGB)
    assert np.abs(theirs.astype(int) - back).max() <= 2  # two decoders of one file agree


def test_gray_becomes_rgb_and_16_bit_is_scaled(tmp_path):
    gray = _picture(20, 30, 3)[..., 0]
    cv2.imwrite(str(tmp_path / "g.png"), gray)
    rgb = _native.read_image(str(tmp_path / "g.png"))
    assert rgb.shape == (20, 30, 3)
    for k in range(3):
        np.testing.assert_array_equal(rgb[..., k], gray)
    wide = gray.astype(np.uint16) * 257
    cv2.imwrite(str(tmp_path / "w.png"), cv2.cvtColor(wide, cv2.COLOR_GRAY2BGR))
    np.testing.assert_array_equal(_native.read_image(str(tmp_path / "w.png"))[..., 1], gray)


def test_bad_files_and_names_are_value_errors_naming_the_file(tmp_path):
    junk = tmp_path / "junk.png"
    junk.write_bytes(b"not an image at all")
    with pytest.raises(ValueError, match="junk.png: cannot read image"):
        _native.read_image(str(junk))
    with pytest.raises(ValueError, match="missing.png: cannot read image"):
        _native.read_image(str(tmp_path / "missing.png"))
    with pytest.raises(ValueError, match=r"a\.tiff: cannot write images of type '\.tiff'"):
        _native.write_image(str(tmp_path / "a.tiff"), _picture(4, 4, 3))
    with pytest.raises(ValueError, match="cannot write image"):
        _native.write_image(str(tmp_path / "no" / "dir.png"), _picture(4, 4, 3))
    with pytest.raises(ValueError):
        _native.write_image(str(tmp_path / "two.png"), np.zeros((4, 4, 2), np.uint8))
