"""Figures of the automatic landmarks (docs/landmarks.md): on rendered built-in faces whose
true iBUG 68 points are known, the share of faces found, the median point error (% of the
pupil distance) and the time per image, raw model against coremorph's passes; faces that fill
the frame; the sharpness of a 15-face composite from detected (and registered) against true
landmarks; and on photographs that ship with packages here (face-api's samples, scikit-image's
astronaut and camera), the faces found, the sharpness of their composite before and after
registration, and a consistency proxy for the point error (no reference points exist for them):
how far the points found on transformed copies of a photograph, mapped back, lie from those
found on the photograph itself.

    PYTHONPATH=addon /usr/bin/python3 scripts/bench_landmarks.py [--picture docs/landmarks.png]
        [--sections rendered photographs consistency]
"""

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon"))

from coremorph import _native  # noqa: E402

from coremorph.faces.landmarks import detect as ld

from coremorph.faces import photos as photo_composite

from coremorph.faces import rendered as rf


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
    found = [d.detect(im)[0].points for im in images]
    t = time.perf_counter()
    registered = ld.registered(images, found, range(len(images)))
    seconds = (time.perf_counter() - t) / len(images)
    s_true = rf.hull_sharpness(true.image, true.landmarks)
    for name, marks in (("detected", found), ("registered", registered)):
        auto = photo_composite.composite_images(images, marks)
        own, fixed = (rf.hull_sharpness(auto.image, hull) / s_true for hull in (auto.landmarks, true.landmarks))
        e = np.median([rf.point_errors(m, p.points) for m, p in zip(marks, photos)])
        print(f"composite of {len(images)}, {name}: sharpness ratio {own:.3f} in its hull, {fixed:.3f} in the true "
              f"composite's hull, median point error {e:.1f} %")
    print(f"registration: {seconds:.3f} s per face")
    return auto, true


# Photographs shipped by packages here, with the faces in each counted by eye.
PHOTOGRAPHS = {f"sample{k}.jpg": n for k, n in zip(range(1, 7), (3, 3, 3, 4, 5, 4))}
SKIMAGE = "/usr/lib/python3/dist-packages/skimage/data"  # Debian: python3-skimage
PHOTOGRAPHS.update({"astronaut.png": 1, "camera.png": 1})


def photograph_images():
    """(name, faces counted by eye, image) for each of PHOTOGRAPHS."""
    demo = os.path.join(ld.node_modules(), "@vladmandic", "face-api", "demo")
    for name, count in PHOTOGRAPHS.items():
        yield name, count, ld.read_photo(os.path.join(demo if name.startswith("sample") else SKIMAGE, name))


def photographs(d):
    faces, total, crops = 0, 0, []
    for name, count, image in photograph_images():
        t = time.perf_counter()
        found = d.detect(image)
        print(f"{name} ({image.shape[1]}x{image.shape[0]}): {len(found)} of {count} faces, confidences "
              f"{', '.join(f'{f.confidence:.2f}' for f in found)}, {time.perf_counter() - t:.2f} s")
        faces, total = faces + min(len(found), count), total + count
        crops += [face_crop(image, f.points) for f in found if name != "camera.png"]  # camera: a profile
    print(f"photographs: {faces} of {total} faces found")
    images, marks = [c for c, _ in crops], [m for _, m in crops]
    registered = ld.registered(images, marks, range(len(images)))
    before, after = (photo_composite.composite_images(images, m) for m in (marks, registered))
    hull = before.landmarks
    print(f"composite of the {len(images)} photographed faces: registered / detected sharpness "
          f"{rf.hull_sharpness(after.image, hull) / rf.hull_sharpness(before.image, hull):.3f} (in the hull of the "
          f"detected composite)")


# The consistency proxy. Points are in face-api's continuous pixel coordinates (pixel i spans
# [i, i + 1]); each copy comes with the map of its points back into the photograph's frame.
ROTATION = 10  # degrees, each way
SCALES = (0.7, 1.4)
BLUR_SIGMA, NOISE_SIGMA, JPEG_QUALITY, NOISE_SEED = 1.0, 3.0, 60, 7
MATCH_LIMIT = 100.0  # % of the pupil distance: a copy's face farther than this is another face or a miss


def copies(image):
    """[(name, copy, back)]: transformed copies of a photograph; back maps a copy's 68 points
    to the photograph's frame (and renumbers them left for right after a mirror)."""
    import cv2  # Debian: python3-opencv

    h, w = image.shape[:2]
    out = [("mirror (points renumbered left for right)", np.ascontiguousarray(image[:, ::-1]),
            lambda p: np.c_[w - p[:, 0], p[:, 1]][ld.MIRROR])]
    for k in SCALES:
        size = (round(k * w), round(k * h))
        scaled = cv2.resize(image, size, interpolation=cv2.INTER_AREA if k < 1 else cv2.INTER_CUBIC)
        out.append((f"rescaled {k}×", scaled, lambda p, f=np.divide(size, (w, h)): p / f))
    for degrees in (ROTATION, -ROTATION):
        out.append((f"rotated {degrees:+d}°", *rotated(image, degrees)))
    out.append((f"blur σ {BLUR_SIGMA:g} px, noise σ {NOISE_SIGMA:g}, JPEG quality {JPEG_QUALITY}", degraded(image),
                lambda p: p))
    return out


def rotated(image, degrees):
    """image rotated about its centre on a grey canvas that holds all of it, and the back map."""
    import cv2  # Debian: python3-opencv

    h, w = image.shape[:2]
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    a = np.array([[c, s], [-s, c]])
    corners = np.array([[0, 0], [w, 0], [0, h], [w, h]]) @ a.T
    shift = -corners.min(axis=0)
    w2, h2 = np.ceil(corners.max(axis=0) + shift).astype(int)
    # q = a p + shift, for OpenCV, whose pixel centres are at integers: offset shift + a ½ - ½.
    matrix = np.hstack([a, (shift + a @ (0.5, 0.5) - 0.5)[:, None]])
    copy = cv2.warpAffine(image, matrix, (int(w2), int(h2)), flags=cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_CONSTANT, borderValue=(128, 128, 128))
    inverse = np.linalg.inv(a)
    return copy, lambda p: (p - shift) @ inverse.T


def degraded(image):
    """image blurred, with seeded Gaussian noise, through a JPEG round trip."""
    import cv2  # Debian: python3-opencv

    noise = np.random.default_rng(NOISE_SEED).normal(0.0, NOISE_SIGMA, image.shape)
    noisy = np.clip(cv2.GaussianBlur(image, (0, 0), BLUR_SIGMA) + noise, 0, 255).astype(np.uint8)
    _, jpeg = cv2.imencode(".jpg", np.ascontiguousarray(noisy[..., ::-1]), [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
    return np.ascontiguousarray(cv2.imdecode(jpeg, cv2.IMREAD_COLOR)[..., ::-1])


def consistency(d):
    """For each face found on a photograph, the mean distance of the points found on each copy
    (mapped back) from the points found on the photograph, in % of that face's pupil distance
    there. A proxy, not an error: it shows jitter and failures, not a bias the copies share."""
    distances, faces = {}, 0
    for name, _, image in photograph_images():
        reference = [f.points for f in d.detect(image)]
        faces += len(reference)
        for copy_name, copy, back in copies(image):
            found = [back(f.points) for f in d.detect(copy)]
            for ref in reference:
                near = min((rf.point_errors(p, ref).mean() for p in found), default=np.inf)
                distances.setdefault(copy_name, []).append((near, name))
    print(f"\nconsistency on the {faces} faces found on the photographs (no reference points: not an error)")
    print("| copy of each photograph | faces found again | median over faces of the mean point distance "
          "(% pupil distance) | 90th percentile | largest |")
    print("|---|---|---|---|---|")
    for copy_name, rows in list(distances.items()) + [("all copies", sum(distances.values(), []))]:
        kept = sorted((near, name) for near, name in rows if near <= MATCH_LIMIT)
        near = np.array([n for n, _ in kept])
        print(f"| {copy_name} | {len(kept)}/{len(rows)} | {np.median(near):.1f} % | "
              f"{np.percentile(near, 90):.1f} % | {near[-1]:.1f} % ({kept[-1][1]}) |")


def face_crop(image, points, size=320):
    """A square of 2.2 face boxes around a face, resized to size², and its points."""
    import cv2  # Debian: python3-opencv

    cx, cy, side = ld.recentred_box(points)
    k = size / (2.2 * side)
    matrix = np.array([[k, 0, size / 2 - k * cx], [0, k, size / 2 - k * cy]])
    crop = cv2.warpAffine(image, matrix, (size, size), flags=cv2.INTER_AREA, borderMode=cv2.BORDER_REPLICATE)
    return crop, points * k + matrix[:, 2]


def picture(path, d, photos, composites):
    """Detected (red) and true (green) points on four rendered faces, and the composites from
    detected (top) and true (bottom) landmarks."""
    import cv2  # Debian: python3-opencv (drawing only)

    tiles = []
    for p in photos[:4]:
        im = cv2.resize(np.ascontiguousarray(p.image[..., :3]), None, fx=2, fy=2, interpolation=cv2.INTER_CUBIC)
        for (x, y), (a, b) in zip(p.points, d.detect(p.image)[0].points):
            cv2.circle(im, (int(2 * x), int(2 * y)), 3, (60, 220, 60), -1)
            cv2.circle(im, (int(2 * a), int(2 * b)), 3, (230, 40, 40), -1)
        tiles.append(im)
    comps = [cv2.resize(np.ascontiguousarray(c.image[..., :3]), None, fx=2, fy=2, interpolation=cv2.INTER_CUBIC)
             for c in composites]
    _native.write_image(path, np.ascontiguousarray(np.hstack([np.vstack(tiles[:2]), np.vstack(tiles[2:]), np.vstack(comps)])))


SECTIONS = ["rendered", "photographs", "consistency"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=40)
    parser.add_argument("--picture", default=None)
    parser.add_argument("--sections", nargs="+", choices=SECTIONS, default=SECTIONS)
    args = parser.parse_args()
    with ld.Detector() as d:
        if "rendered" in args.sections:
            photos = rf.test_photos(args.count, size=320)
            print("| inputs | faces found | median point error (% pupil distance) | time per image |")
            print("|---|---|---|---|")
            rendered(d, photos)
            tight(d, photos[:15])
            composites = sharpness(d, photos[:15])
            if args.picture:
                picture(args.picture, d, photos, composites)
        if "photographs" in args.sections:
            photographs(d)
        if "consistency" in args.sections:
            consistency(d)


if __name__ == "__main__":
    main()
