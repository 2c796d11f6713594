"""The `landmarks` command, and the detected landmarks `composite2d` uses where an image has
no landmark file beside it."""

from __future__ import annotations

import json
import os
import sys
from typing import Optional

from ..faces.landmarks import detect as landmark_detect
from ..io.landmarks import write_pts


def add_parser(sub) -> None:
    lm = sub.add_parser("landmarks", help="detect iBUG 68 landmarks in face photographs",
                        description="Writes DIR/STEM.pts (iBUG 68 points) for the most prominent (largest) face "
                        "in each image, or with --all every face as DIR/STEM_K.pts (K = 0, 1, … largest first), and "
                        "DIR/landmarks.json with each face's confidence, box and how it was found. An image with "
                        "no face is named on stderr and gets no file; the exit status is 1 then. Existing .pts "
                        "files are kept unless --overwrite. Needs Node.js and the npm packages of tools/landmarks "
                        "(scripts/setup.sh installs them).")
    lm.add_argument("images", nargs="+", metavar="IMAGE")
    lm.add_argument("--out", required=True, help="output directory")
    lm.add_argument("--all", action="store_true", help="every face of an image, not only the largest")
    lm.add_argument("--min-confidence", type=float, default=landmark_detect.MIN_CONFIDENCE,
                    help="drop faces scoring below this (0–1)")
    lm.add_argument("--overwrite", action="store_true", help="replace .pts files that exist in DIR")
    lm.set_defaults(run=run)


def _face_doc(face, path: Optional[str]) -> dict:
    return {"file": path and os.path.basename(path), "confidence": round(face.confidence, 4), "source": face.source,
            "box": [round(v, 2) for v in face.box]}


def run(args) -> int:
    if not 0.0 <= args.min_confidence <= 1.0:
        raise ValueError(f"--min-confidence must lie in [0, 1], got {args.min_confidence}")
    for path in args.images:
        if not os.path.isfile(path):
            raise ValueError(f"{path}: no such image file")
    os.makedirs(args.out, exist_ok=True)
    report, missed = {}, []
    with landmark_detect.Detector() as detector:
        for path in args.images:
            faces = detector.detect(landmark_detect.read_photo(path), all_faces=args.all,
                                    min_confidence=args.min_confidence)
            stem = os.path.splitext(os.path.basename(path))[0]
            if not faces:
                missed.append(path)
                print(f"{path}: no face found", file=sys.stderr)
            docs = []
            for k, face in enumerate(faces):
                target = os.path.join(args.out, f"{stem}_{k}.pts" if args.all else f"{stem}.pts")
                if os.path.exists(target) and not args.overwrite:
                    print(f"{path}: kept the existing {target} (--overwrite replaces it)", file=sys.stderr)
                    docs.append(_face_doc(face, None))
                    continue
                write_pts(target, face.points)
                docs.append(_face_doc(face, target))
                print(f"{path}\t{target}\tconfidence {face.confidence:.3f}\t({face.source})")
            report[path] = docs
    with open(os.path.join(args.out, "landmarks.json"), "w", encoding="utf-8") as fh:
        json.dump({"images": report}, fh, indent=1)
    found = len(args.images) - len(missed)
    print(f"{args.out}: faces in {found} of {len(args.images)} images", file=sys.stderr)
    return 0 if not missed else 1
