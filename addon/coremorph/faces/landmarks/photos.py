"""Landmarks for a photo composite: the files given or found beside each image, and detected
points for the images that have none, registered to the composite of the group."""

from __future__ import annotations

import os
import warnings
from typing import List, Optional, Sequence

import numpy as np

from ...io.landmarks import read_landmarks, sidecar_path, write_pts
from ..templates import IBUG68_TEMPLATE
from . import register
from .detect import detect_landmarks

AUTO = "auto"  # a landmark source that asks for detection


def landmarks_for_photos(images: Sequence[str], given: Optional[Sequence[str]], out_dir: Optional[str] = None):
    """One landmark source per image for a photo composite: `given` files (one per image), or
    the file beside each image; the detector for images that have none (all of them for
    given == ["auto"]). Detected points are returned as arrays, never written beside an image
    (out_dir/STEM.pts, when given). Returns (landmarks, names of the detected images with
    their confidences). Raises ValueError naming images with no face."""
    force = list(given or []) == [AUTO]
    if given and not force and len(given) != len(images):
        raise ValueError(f"--landmarks: give one file per image ({len(images)}), got {len(given)}, or 'auto'")
    marks: List = list(given) if given and not force else [None if force else sidecar_path(p) for p in images]
    todo = [i for i, m in enumerate(marks) if m is None]
    detected = []
    if todo:
        faces = detect_landmarks([images[i] for i in todo])
        missed = [images[i] for i, f in zip(todo, faces) if not f]
        if missed:
            raise ValueError(f"no face found in {', '.join(os.path.basename(m) for m in missed)} "
                             f"(put landmarks beside it as IMAGE.pts)")
        for i, found in zip(todo, faces):
            marks[i] = found[0].points
            detected.append((os.path.basename(images[i]), found[0].confidence))
        marks = registered(images, marks, todo)
        for i in todo if out_dir else ():
            os.makedirs(out_dir, exist_ok=True)
            write_pts(os.path.join(out_dir, os.path.splitext(os.path.basename(images[i]))[0] + ".pts"), marks[i])
    return marks, detected


def registered(images: Sequence, marks: Sequence, detected: Sequence[int]) -> list:
    """marks with the detected ones (at indices `detected`) registered to the composite of the
    group (faces.landmarks.register); hand-made ones that read as iBUG 68 points join the group but do
    not move. Without OpenCV's Python module the detected points stay as found, with a warning."""
    if not register.available():
        warnings.warn("detected landmarks are not registered to the other faces: OpenCV's Python module "
                      "is missing (Debian: python3-opencv)")
        return list(marks)
    moving = set(detected)
    group = [(i, marks[i] if i in moving else _ibug68(marks[i])) for i in range(len(marks))]
    group = [(i, p) for i, p in group if p is not None]
    moved = register.register_to_group([images[i] for i, _ in group], [p for _, p in group],
                                                [i in moving for i, _ in group])
    out = list(marks)
    for (i, _), p in zip(group, moved):
        if i in moving:
            out[i] = p
    return out


def _ibug68(mark) -> Optional[np.ndarray]:
    """(68, 2) points from a landmark file in the iBUG 68 layout, else None."""
    try:
        named = read_landmarks(str(mark))
        return np.array([np.asarray(named[n], float)[:2] for n in IBUG68_TEMPLATE.landmarks])
    except (ValueError, KeyError, OSError):
        return None
