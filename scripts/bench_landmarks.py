"""Figures of the automatic landmarks (docs/landmarks.md): on rendered built-in faces whose
true iBUG 68 points are known, the share of faces found, the median point error (% of the
pupil distance) and the time per image, raw model against coremorph's passes; faces that fill
the frame; the sharpness of a 15-face composite from detected against true landmarks; and the
faces found in the photographs that ship with face-api.

    PYTHONPATH=addon /usr/bin/python3 scripts/bench_landmarks.py [--picture docs/landmarks.png]
"""

import argparse
import glob
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon"))

from coremorph import _native, landmark_detect as ld, photo_composite, rendered_faces as rf  # noqa: E402


def raw_model(d, image):
    """face-api as it comes: its box, one landmark pass."""
    d.set_image(image)
    boxes = d.boxes()
    if not boxes:
        return None
    (box, _), = sorted(boxes, key=lambda b: -b[0][2] * b[0][3])[:1]
    return d.landmarks([ld._square(box)])[0]


def rendered(d, photos):
    for name, run in (("raw model", lambda im: raw_model(d, im)),
                      ("coremorph", lambda im: (d.detect(im, all_faces=False) or [None])[0])):
        errors, found, seconds = [], 0, []
        for p in photos:
            t = time.perf_counter()
            got = run(p.image)
            seconds.append(time.perf_counter() - t)
            pts = getattr(got, "points", got)
            if pts is not None:
                found += 1
                errors.append(rf.point_errors(pts, p.points))
        e = np.concatenate(errors)
        print(f"| rendered faces, {name} | {found}/{len(photos)} | {np.median(e):.1f} % | {np.median(seconds):.2f} s |")


def tight(d, photos):
    crops = []
    for p in photos:
        (x0, y0), (x1, y1) = p.points.min(0).astype(int) + 4, p.points.max(0).astype(int) - 4
        crops.append((np.ascontiguousarray(p.image[y0:y1, x0:x1]), p.points - (x0, y0)))
    raw = sum(raw_model(d, c) is not None for c, _ in crops)
    faces = [d.detect(c) for c, _ in crops]
    e = np.concatenate([rf.point_errors(f[0].points, t) for f, (_, t) in zip(faces, crops) if f])
    print(f"| tight crops (face fills the frame), raw model | {raw}/{len(crops)} | | |")
    print(f"| tight crops, coremorph | {sum(map(bool, faces))}/{len(crops)} | {np.median(e):.1f} % | |")


def sharpness(d, photos):
    images = [p.image for p in photos]
    true = photo_composite.composite_images(images, [p.points for p in photos])
    auto = photo_composite.composite_images(images, [d.detect(im)[0].points for im in images])
    s_true, s_auto = rf.hull_sharpness(true.image, true.landmarks), rf.hull_sharpness(auto.image, auto.landmarks)
    print(f"composite of {len(images)}: sharpness from true landmarks {s_true:.3f}, from detected {s_auto:.3f}, "
          f"ratio {s_auto / s_true:.3f}")
    return auto, true


def photographs(d):
    demo = os.path.join(ld.node_modules(), "@vladmandic", "face-api", "demo")
    for path in sorted(glob.glob(os.path.join(demo, "sample*.jpg"))):
        t = time.perf_counter()
        faces = d.detect(ld.read_photo(path))
        print(f"{os.path.basename(path)}: {len(faces)} faces, confidences "
              f"{', '.join(f'{f.confidence:.2f}' for f in faces)}, {time.perf_counter() - t:.1f} s")


def picture(path, d, photos, composites):
    """Detected (red) and true (green) points on four rendered faces, and the composites from
    detected (top) and true (bottom) landmarks."""
    import cv2  # Debian: python3-opencv (drawing only)

    tiles = []
    for p in photos[:4]:
        im = cv2.resize(np.ascontiguousarray(p.image[..., ::-1]), None, fx=2, fy=2, interpolation=cv2.INTER_CUBIC)
        for (x, y), (a, b) in zip(p.points, d.detect(p.image)[0].points):
            cv2.circle(im, (int(2 * x), int(2 * y)), 3, (60, 220, 60), -1)
            cv2.circle(im, (int(2 * a), int(2 * b)), 3, (40, 40, 230), -1)
        tiles.append(im)
    comps = [cv2.resize(np.ascontiguousarray(c.image[..., ::-1]), None, fx=2, fy=2, interpolation=cv2.INTER_CUBIC)
             for c in composites]
    cv2.imwrite(path, np.hstack([np.vstack(tiles[:2]), np.vstack(tiles[2:]), np.vstack(comps)]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=40)
    parser.add_argument("--picture", default=None)
    args = parser.parse_args()
    photos = rf.test_photos(args.count, size=320)
    with ld.Detector() as d:
        print("| inputs | faces found | median point error (% pupil distance) | time per image |")
        print("|---|---|---|---|")
        rendered(d, photos)
        tight(d, photos[:15])
        composites = sharpness(d, photos[:15])
        photographs(d)
        if args.picture:
            picture(args.picture, d, photos, composites)


if __name__ == "__main__":
    main()
