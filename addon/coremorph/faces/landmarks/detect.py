"""Automatic iBUG 68 landmarks for face photographs.

The detector is face-api (SSD MobileNet v1 for faces, a 68-point net for landmarks), run in
Node.js by server.js: one Node process serves every image of a call. Around the
raw model this module adds
- a second landmark pass on a square crop re-centred on the first estimate, at three crop
  sizes, each averaged with the pass on its mirror image;
- fallbacks for faces that fill the frame: the detector on the image padded with grey,
  OpenCV's Haar cascade (Debian: opencv-data), and last a box from the image itself;
- one confidence per face: the face detector's score for it; for a box from a fallback, the
  detector's score for a face in a crop re-centred on its landmarks, twice the face's size,
  so that a fallback box that shows no face scores low and is dropped.

Needs Node.js (Debian: nodejs) and the npm packages pinned in tools/landmarks
(scripts/setup.sh installs both); without them every call raises DetectorUnavailable, a
ValueError that says what to install.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from typing import List, Optional, Sequence

import numpy as np


SERVER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "server.js")
# The lockfile's folder in a checkout; the add-on is linked into Blender from there.
PACKAGE_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), *[".."] * 4, "tools", "landmarks"))
MODULES_ENV, NODE_ENV = "COREMORPH_NODE_MODULES", "COREMORPH_NODE"
HAAR_CASCADE = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml"

MIN_CONFIDENCE = 0.5  # faces scoring below this are dropped
PAD_FOR_FULL_FRAME = 0.5  # each side, × the longer side: a face that fills the image becomes smaller
SCORE_CONTEXT = 2.0  # the confidence crop is this many times the face's box
# The re-centred box: its side is this many times the landmarks' extent, its centre their
# bounding box's shifted down by BOX_SHIFT × the extent. Calibrated so that the box matches
# the detector's own boxes on photographs (jaw to brows, the forehead above the brows).
BOX_SCALE, BOX_SHIFT = 1.16, -0.08
SECOND_PASS_SCALES = (0.92, 1.0, 1.08)  # the re-centred crop's sides for the second pass


def _mirror_order() -> np.ndarray:
    """For each iBUG 68 point, the index of its mirror image (itself on the midline)."""
    from ..templates import IBUG68_TEMPLATE

    index = {n: i for i, n in enumerate(IBUG68_TEMPLATE.landmarks)}
    order = np.arange(len(index))
    for a, b in IBUG68_TEMPLATE.mirror_pairs:
        order[index[a]], order[index[b]] = index[b], index[a]
    return order


MIRROR = _mirror_order()


class DetectorUnavailable(ValueError):
    """Node.js or the npm packages of the landmark detector are missing."""


@dataclass
class DetectedFace:
    """One face: its 68 points (pixels, x right, y down), the confidence in [0, 1], the
    square box [cx, cy, side] the last landmark pass saw, and where the face was first found
    ("detector", "padded", "haar" or "frame")."""

    points: np.ndarray
    confidence: float
    box: tuple
    source: str

    @property
    def size(self) -> float:
        return float(self.box[2])


def node_modules() -> str:
    """The node_modules folder holding face-api and TensorFlow.js."""
    return os.environ.get(MODULES_ENV) or os.path.join(PACKAGE_DIR, "node_modules")


def availability() -> Optional[str]:
    """None when the detector can run, else what is missing and how to install it."""
    if _node() is None:
        return ("automatic landmarks need Node.js, which is not installed (Debian: apt-get install nodejs npm; "
                "then scripts/setup.sh)")
    face_api = os.path.join(node_modules(), "@vladmandic", "face-api", "model")
    if not os.path.isdir(face_api):
        return (f"automatic landmarks need the npm packages of tools/landmarks, not found in {node_modules()} "
                f"(run scripts/setup.sh, or npm ci in tools/landmarks; {MODULES_ENV} names another folder)")
    return None


def _node() -> Optional[str]:
    named = os.environ.get(NODE_ENV)
    if named:
        return named if os.path.isfile(named) and os.access(named, os.X_OK) else None
    return shutil.which("node") or shutil.which("nodejs")


class Detector:
    """A running detector process: `with Detector() as d: faces = d.detect(image)`."""

    def __init__(self):
        missing = availability()
        if missing:
            raise DetectorUnavailable(missing)
        self._log = tempfile.TemporaryFile()
        try:
            self._proc = subprocess.Popen([_node(), SERVER, node_modules()], stdin=subprocess.PIPE,
                                          stdout=subprocess.PIPE, stderr=self._log)
        except OSError as exc:
            self._log.close()
            raise DetectorUnavailable(f"could not start Node.js ({_node()}): {exc}") from None
        self.info = self._answer("start")
        self._cascade = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self) -> None:
        if self._proc.poll() is None:
            try:
                self._proc.stdin.write(b'{"op":"quit"}\n')
                self._proc.stdin.close()
                self._proc.wait(timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                self._proc.kill()
                self._proc.wait()
        self._log.close()

    def _answer(self, what: str) -> dict:
        line = self._proc.stdout.readline()
        if not line:
            self._log.seek(0)
            tail = self._log.read().decode("utf-8", "replace").strip().splitlines()[-3:]
            raise RuntimeError(f"the landmark detector stopped during {what}: {' | '.join(tail) or 'no message'}")
        answer = json.loads(line)
        if "error" in answer:
            raise RuntimeError(f"the landmark detector failed during {what}: {answer['error']}")
        return answer

    def _ask(self, request: dict, payload: bytes = b"") -> dict:
        self._proc.stdin.write((json.dumps(request) + "\n").encode() + payload)
        self._proc.stdin.flush()
        return self._answer(request["op"])

    def set_image(self, image: np.ndarray) -> None:
        rgb = np.ascontiguousarray(checked_image(image)[..., :3])
        self._ask({"op": "image", "width": rgb.shape[1], "height": rgb.shape[0]}, rgb.tobytes())

    def boxes(self, pad: float = 0.0, min_confidence: float = MIN_CONFIDENCE):
        """The detector's faces in the current image: [(x, y, w, h), score]."""
        found = self._ask({"op": "faces", "pad": pad, "min_confidence": min_confidence})["faces"]
        return [(tuple(f["box"]), float(f["score"])) for f in found]

    def landmarks(self, squares, mirrored: bool = False) -> List[np.ndarray]:
        """68 points for each square crop [cx, cy, side] of the current image; mirrored: the
        mean of the crop's points and of its mirror image's (renumbered), which cancels much of
        the net's left-right bias."""
        if not len(squares):
            return []
        boxes = [list(map(float, s)) for s in squares]
        out = [np.asarray(p, float) for p in self._ask({"op": "landmarks", "boxes": boxes})["landmarks"]]
        if mirrored:
            flipped = self._ask({"op": "landmarks", "boxes": boxes, "flip": True})["landmarks"]
            out = [(p + np.asarray(f, float)[MIRROR]) / 2 for p, f in zip(out, flipped)]
        return out

    def landmarks_at_scales(self, squares) -> List[np.ndarray]:
        """The mean of the mirrored passes on each crop scaled by each of SECOND_PASS_SCALES:
        the net's points move with the crop's framing, and the mean over framings scatters
        less from face to face."""
        k = len(SECOND_PASS_SCALES)
        scaled = [(cx, cy, side * f) for cx, cy, side in squares for f in SECOND_PASS_SCALES]
        found = self.landmarks(scaled, mirrored=True)
        return [np.mean(found[i * k:(i + 1) * k], axis=0) for i in range(len(squares))]

    def scores(self, squares) -> List[float]:
        if not len(squares):
            return []
        out = self._ask({"op": "score", "boxes": [list(map(float, s)) for s in squares], "context": SCORE_CONTEXT})
        return [float(s) for s in out["scores"]]

    def detect(self, image: np.ndarray, all_faces: bool = True, min_confidence: float = MIN_CONFIDENCE,
               refine: bool = True) -> List[DetectedFace]:
        """Every face found in image ((H, W, 3|4) uint8), the largest first."""
        self.set_image(image)
        h, w = image.shape[:2]
        for source, candidates in self._candidates(w, h, gray_of(image), min_confidence):
            faces = self._faces_from(candidates, source, min_confidence, refine)
            if faces:
                faces.sort(key=lambda f: -f.size)
                return faces if all_faces else faces[:1]
        return []

    def _candidates(self, width, height, gray, min_confidence):
        """(source, [(square box, detector score or None)]) from each way of finding a face,
        tried in turn."""
        yield "detector", [(_square(b), s) for b, s in self.boxes(0.0, min_confidence)]
        yield "padded", [(_square(b), s) for b, s in self.boxes(PAD_FOR_FULL_FRAME, min_confidence)]
        yield "haar", [(_square(b), None) for b in self._haar(gray)]
        side = min(width, height)
        yield "frame", [((width / 2, height / 2, side), None)]

    def _faces_from(self, candidates, source, min_confidence, refine) -> List[DetectedFace]:
        if not candidates:
            return []
        points = self.landmarks([c for c, _ in candidates])
        if refine:
            points = self.landmarks_at_scales([recentred_box(p) for p in points])
        final = [recentred_box(p) for p in points]
        # A box the detector did not propose is scored in a crop re-centred on its landmarks.
        unscored = [k for k, (_, s) in enumerate(candidates) if s is None]
        confidence = [s for _, s in candidates]
        for k, s in zip(unscored, self.scores([final[k] for k in unscored])):
            confidence[k] = s
        faces = [DetectedFace(p, float(c), tuple(float(x) for x in b), source)
                 for p, b, c in zip(points, final, confidence) if c >= min_confidence]
        return _distinct(faces)

    def _haar(self, gray):
        try:
            import cv2  # Debian: python3-opencv; the cascade comes with opencv-data
        except ImportError:
            return []
        if self._cascade is None:
            if not os.path.isfile(HAAR_CASCADE):
                return []
            self._cascade = cv2.CascadeClassifier(HAAR_CASCADE)
        scale = 640.0 / max(gray.shape)
        small = cv2.resize(gray, None, fx=min(scale, 1.0), fy=min(scale, 1.0), interpolation=cv2.INTER_AREA)
        found = self._cascade.detectMultiScale(small, scaleFactor=1.1, minNeighbors=5, minSize=(40, 40))
        return [tuple(float(v) / min(scale, 1.0) for v in box) for box in found]


def recentred_box(points: np.ndarray):
    """The square crop [cx, cy, side] of a face, from its 68 points."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    extent = float(max(hi - lo))
    cx, cy = (lo + hi) / 2
    return (float(cx), float(cy + BOX_SHIFT * extent), BOX_SCALE * extent)


def _square(box):
    x, y, w, h = box
    return (x + w / 2, y + h / 2, max(w, h))


def _distinct(faces: List[DetectedFace]) -> List[DetectedFace]:
    """Faces whose boxes overlap by more than half are one face: the most confident stays."""
    kept: List[DetectedFace] = []
    for f in sorted(faces, key=lambda f: -f.confidence):
        if all(_iou(f.box, k.box) < 0.5 for k in kept):
            kept.append(f)
    return kept


def _iou(a, b) -> float:
    (ax, ay, s), (bx, by, t) = a, b
    w = max(0.0, min(ax + s / 2, bx + t / 2) - max(ax - s / 2, bx - t / 2))
    h = max(0.0, min(ay + s / 2, by + t / 2) - max(ay - s / 2, by - t / 2))
    return w * h / (s * s + t * t - w * h)


def checked_image(image) -> np.ndarray:
    arr = np.asarray(image)
    if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] not in (3, 4) or min(arr.shape[:2]) < 16:
        raise ValueError(f"a photograph must be an (H, W, 3|4) uint8 array of at least 16×16 pixels, got "
                         f"{arr.dtype} {arr.shape}")
    return arr


def gray_of(image: np.ndarray) -> np.ndarray:
    return np.clip(image[..., :3] @ np.array([0.299, 0.587, 0.114]), 0, 255).astype(np.uint8)


def detect_landmarks(images: Sequence, all_faces: bool = False, min_confidence: float = MIN_CONFIDENCE,
                     refine: bool = True) -> List[List[DetectedFace]]:
    """The faces of each image ((H, W, 3|4) uint8 arrays or file paths), the largest first:
    only the largest with all_faces False. An image with no face gets []. One Node process
    serves them all. Raises DetectorUnavailable when Node or the npm packages are missing."""
    with Detector() as detector:
        return [detector.detect(read_photo(im), all_faces, min_confidence, refine) for im in images]


def read_photo(image) -> np.ndarray:
    """(H, W, 3) uint8 from an array or an image file (any format OpenCV reads)."""
    if isinstance(image, (str, os.PathLike)):
        from ... import _native

        if not os.path.isfile(image):
            raise ValueError(f"{image}: no such image file")
        image = _native.read_image(str(image))
    return np.ascontiguousarray(checked_image(image)[..., :3])
