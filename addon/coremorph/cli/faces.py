"""The face commands: `composite` (scans), `composite2d` (photographs) and `facespace`."""

from __future__ import annotations

import sys

import numpy as np

from ..faces import templates
from ..faces.composite import composite
from ..faces.photos import DEFAULT_IMAGE_WARP, WARPS
from ..faces.stream import composite_stream
from .progress import ProgressLine


def add_parsers(sub) -> None:
    _add_composite(sub)
    _add_composite2d(sub)
    _add_facespace(sub)


def _add_scan_inputs(parser) -> None:
    """The face scans and their landmarks, as `composite` and `facespace` both take them."""
    parser.add_argument("faces", nargs="+", metavar="FACE.obj")
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--landmarks", nargs="+", default=None, help="one landmark file (JSON, .pp or .pts) per face")
    parser.add_argument("--reference", type=int, default=0)
    parser.add_argument("--template", default=None,
                        help='"default", "ibug68" (68 points p00–p67, as .pts files number them) or a JSON file '
                             '{"landmarks": [...], "segments": [[a, b], ...]}')


def _add_composite(sub) -> None:
    cp = sub.add_parser("composite", help="average face of textured face scans",
                        description="Average face mesh and texture of FACE.obj files with UVs and a .mtl "
                        "texture (report ch. 7). Landmarks come from --landmarks or FACE.landmarks.json. "
                        "Writes DIR/composite.obj/.mtl/.png and DIR/remeshed_XX.obj (streamed: with --keep-remeshed).")
    _add_scan_inputs(cp)
    cp.add_argument("--weights", default=None, help="comma-separated weights, one per face")
    cp.add_argument("--supermesh", default=None, help="OBJ with UVs (and a .landmarks.json beside it)")
    cp.add_argument("--keep-remeshed", action="store_true", help="streaming: also write remeshed_XX.obj")
    _add_stream_options(cp)
    cp.set_defaults(run=_composite)


def _add_composite2d(sub) -> None:
    c2 = sub.add_parser("composite2d", help="average face of photographs",
                        description="Average of face photographs (report Fig. 7.9): their landmarks are "
                        "aligned, each image is warped onto the mean landmarks, and the warped images are "
                        "averaged. Landmarks come from --landmarks or IMAGE.pts beside each image; an image with "
                        "neither gets detected ones (as `landmarks` does; DIR/detected/STEM.pts). Writes "
                        "DIR/composite.png, DIR/composite.pts and DIR/warped_XX.png.")
    c2.add_argument("images", nargs="+", metavar="IMAGE")
    c2.add_argument("--out", required=True, help="output directory")
    c2.add_argument("--landmarks", nargs="+", default=None,
                    help="one landmark file (.pts, JSON or .pp) per image, or 'auto': detect them for every image")
    c2.add_argument("--reference", type=int, default=0, help="the image whose size and frame the composite keeps")
    c2.add_argument("--weights", default=None, help="comma-separated weights, one per image")
    c2.add_argument("--template", default=None, help='"default", "ibug68" (the default for 68 points) or a JSON file')
    c2.add_argument("--warp", choices=WARPS, default=DEFAULT_IMAGE_WARP,
                    help="piecewise affine on the landmarks' triangulation (sharper), or Beier–Neely on the template's segments")
    c2.set_defaults(run=_composite2d)


def _add_facespace(sub) -> None:
    fs = sub.add_parser("facespace", help="PCA, trait groups or symmetry over face scans",
                        description="Builds the composite of FACE.obj files (as `composite` does), then: "
                        "pca writes ±3σ shapes per component and pca.json (explained variance); traits "
                        "writes the high and low group composites of each trait in --scores; symmetrize "
                        "writes the composite (or --face I) averaged with its mirror image.")
    fs.add_argument("action", choices=["pca", "traits", "symmetrize"])
    _add_scan_inputs(fs)
    fs.add_argument("--components", type=int, default=None, help="pca: number of components (default faces − 1)")
    fs.add_argument("--scores", default=None, help="traits: CSV with a face column (file stems) and trait columns")
    fs.add_argument("--k", type=int, default=None, help="traits: faces per group (default a third)")
    fs.add_argument("--face", type=int, default=None, help="symmetrize: one input instead of the composite")
    _add_stream_options(fs)
    fs.set_defaults(run=_facespace)


def _streaming(args) -> bool:
    return bool(args.stream or args.workers or args.scheduler)


def _load_faces(args):
    """The FACE.obj inputs (with landmarks) of `composite` and `facespace`, and the template.
    A streamed run gets the paths, read one at a time (on a cluster, by the workers)."""
    import os

    from ..io.face_files import read_face_file

    if args.landmarks and len(args.landmarks) != len(args.faces):
        raise ValueError(f"--landmarks: give one file per face ({len(args.faces)}), got {len(args.landmarks)}")
    template = templates.resolve(args.template)
    landmarks = args.landmarks or [None] * len(args.faces)
    if _streaming(args):
        inputs = [(p, lm) if lm else p for p, lm in zip(args.faces, landmarks)]
    else:
        inputs = [read_face_file(p, lm) for p, lm in zip(args.faces, landmarks)]
    names = [os.path.splitext(os.path.basename(p))[0] for p in args.faces]
    return inputs, names, template


class _Cluster:
    """The Dask client of --scheduler ADDRESS, or of a LocalCluster of --workers N; else None."""

    def __init__(self, args):
        self.args, self.cluster, self.client = args, None, None

    def __enter__(self):
        if not (self.args.scheduler or self.args.workers):
            return None
        try:
            import distributed
        except ImportError:
            raise ValueError("--scheduler and --workers need Dask (Debian: python3-distributed)") from None
        if self.args.scheduler:
            self.client = distributed.Client(self.args.scheduler)
        else:
            if self.args.workers < 1:
                raise ValueError(f"--workers must be at least 1, got {self.args.workers}")
            self.cluster = distributed.LocalCluster(n_workers=self.args.workers, threads_per_worker=1,
                                                    processes=True, dashboard_address=":0")
            self.client = distributed.Client(self.cluster)
        return self.client

    def __exit__(self, *exc):
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def _run_composite(args, inputs, names, template, supermesh=None, weights=None, **stream_options):
    bar = ProgressLine(args.command)
    try:
        if not _streaming(args):
            return composite(inputs, reference=args.reference, weights=weights, template=template,
                             supermesh=supermesh, progress=bar, names=names)
        with _Cluster(args) as client:
            result = composite_stream(inputs, reference=args.reference, weights=weights, template=template,
                                      supermesh=supermesh, progress=bar, names=names, client=client,
                                      strict=args.strict, **stream_options)
    finally:
        bar.done()
    for name, message in result.failed:
        print(f"coremorph {args.command}: skipped {name}: {message}", file=sys.stderr)
    return result


def _add_stream_options(parser) -> None:
    group = parser.add_argument_group("streaming", "faces one at a time, in bounded memory; on a Dask cluster the "
                                      "workers read the files themselves. A face that fails is skipped and named.")
    group.add_argument("--stream", action="store_true", help="stream the faces in this process")
    where = group.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None, metavar="N", help="stream on a local Dask cluster of N workers")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS", help="stream on the Dask cluster at ADDRESS")
    group.add_argument("--strict", action="store_true", help="stop at the first face that fails instead of skipping it")


def _composite(args) -> int:
    import json
    import os

    from ..io.face_files import read_supermesh_file
    from ..io.textured_obj import write_textured_obj

    inputs, names, template = _load_faces(args)
    supermesh = None
    if args.supermesh:
        supermesh = args.supermesh if _streaming(args) else read_supermesh_file(args.supermesh)
    keep = ["remeshed"] if args.keep_remeshed else []
    result = _run_composite(args, inputs, names, template, supermesh, _weights(args),
                            **({"keep": keep} if _streaming(args) else {}))
    os.makedirs(args.out, exist_ok=True)
    write_textured_obj(os.path.join(args.out, "composite.obj"), result.vertices, result.triangles, result.uvs,
                       result.texture, name="composite")
    for i, r in enumerate(result.remeshed if result.remeshed is not None else []):
        write_textured_obj(os.path.join(args.out, f"remeshed_{i:02d}.obj"), r, result.triangles, result.uvs)
    with open(os.path.join(args.out, "composite.landmarks.json"), "w", encoding="utf-8") as fh:
        json.dump({"landmarks": {k: [float(x) for x in v] for k, v in result.landmarks.items()}}, fh, indent=1)
    with open(os.path.join(args.out, "composite.report.json"), "w", encoding="utf-8") as fh:
        faces = [{"name": n, "placed": float(p), "in_holes": float(h)} for n, p, h in zip(result.names, result.placed, result.in_holes)]
        for face, flipped, distortion in zip(faces, result.sphere_flipped, result.sphere_distortion):  # closed inputs
            face.update(sphere_flipped=int(flipped), sphere_distortion=float(distortion))
        json.dump({"faces": faces, "uncovered_vertices": int(np.count_nonzero(result.coverage == 0))}, fh, indent=1)
    print(f"{args.out}: composite of {len(result.names)} faces, {len(result.vertices)} vertices, "
          f"texture {result.texture.shape[1]}x{result.texture.shape[0]}", file=sys.stderr)
    holed = [f"{n} {100 * h:.1f}%" for n, h in zip(result.names, result.in_holes) if h > 0]
    if holed:
        print(f"supermesh share filled in holes: {', '.join(holed)}", file=sys.stderr)
    return 0


def _weights(args):
    if not args.weights:
        return None
    try:
        return [float(w) for w in args.weights.split(",")]
    except ValueError:
        raise ValueError(f"--weights must be comma-separated numbers, got {args.weights!r}") from None


def _composite2d(args) -> int:
    import os

    from .. import _native
    from ..faces import photos
    from ..io.landmarks import write_pts
    from ..faces.landmarks.photos import landmarks_for_photos

    paths, detected = landmarks_for_photos(args.images, args.landmarks, os.path.join(args.out, "detected"))
    if detected:
        print(f"detected landmarks (written to {os.path.join(args.out, 'detected')}) for: "
              + ", ".join(f"{n} ({c:.2f})" for n, c in detected), file=sys.stderr)
    names = [os.path.splitext(os.path.basename(p))[0] for p in args.images]
    result = photos.composite_images(args.images, paths, weights=_weights(args), reference=args.reference,
                                              template=args.template, warp=args.warp, names=names)
    os.makedirs(args.out, exist_ok=True)
    _native.write_image(os.path.join(args.out, "composite.png"), result.image)
    write_pts(os.path.join(args.out, "composite.pts"), result.landmarks)
    for i, im in enumerate(result.warped):
        _native.write_image(os.path.join(args.out, f"warped_{i:02d}.png"), im)
    print(f"{args.out}: composite of {len(result.warped)} photographs, {result.image.shape[1]}x{result.image.shape[0]}, "
          f"{len(result.landmarks)} landmarks ({args.warp} warp)", file=sys.stderr)
    return 0


def _facespace(args) -> int:
    import json
    import os

    from ..faces import space as face_space
    from ..io.textured_obj import write_textured_obj

    inputs, names, template = _load_faces(args)
    if args.action == "traits" and not args.scores:
        raise ValueError("facespace traits needs --scores S.csv")
    stream_options = {}
    if _streaming(args):  # what the action needs comes from the one pass over the faces
        if args.action == "pca":
            stream_options["pca"] = args.components or len(inputs) - 1
        elif args.action == "traits":
            scores = face_space.read_scores(args.scores, names)
            stream_options["groups"] = face_space.trait_group_sets(scores, names, k=args.k)
        elif args.face is not None:
            stream_options["keep"] = ["remeshed"]
    result = _run_composite(args, inputs, names, template, **stream_options)
    os.makedirs(args.out, exist_ok=True)
    write = lambda name, v, tex=None: write_textured_obj(os.path.join(args.out, name + ".obj"), v, result.triangles,
                                                         result.uvs, tex, name=name)
    if args.action == "pca":
        space = face_space.shape_space(result, args.components)
        for k, (sd, comp) in enumerate(zip(space.stddev, space.components)):
            for sign, label in ((3, "plus3sd"), (-3, "minus3sd")):
                write(f"pc{k + 1:02d}_{label}", result.vertices + sign * sd * comp.reshape(-1, 3))
        doc = {"explained_variance_ratio": [float(e) for e in space.explained],
               "stddev": [float(s) for s in space.stddev]}
        with open(os.path.join(args.out, "pca.json"), "w", encoding="utf-8") as fh:
            json.dump(doc, fh, indent=1)
        for k, e in enumerate(space.explained):
            print(f"PC{k + 1}: {100 * e:.1f}% of the variance", file=sys.stderr)
    elif args.action == "traits":
        scores = face_space.read_scores(args.scores, names)
        doc = {}
        for trait, table in scores.items():
            high, low = face_space.trait_groups(table, names, k=args.k)
            for label, group in (("high", high), ("low", low)):
                streamed = result.groups.get(f"{trait}_{label}")
                shape, tex = streamed if streamed is not None else face_space.group_composite(result, group)
                write(f"{trait}_{label}", shape, tex)
            used = set(result.names)  # a face a stream skipped is in no group composite
            doc[trait] = {"high": [names[i] for i in high if names[i] in used],
                          "low": [names[i] for i in low if names[i] in used]}
            print(f"{trait}: high {', '.join(doc[trait]['high'])}; low {', '.join(doc[trait]['low'])}", file=sys.stderr)
        with open(os.path.join(args.out, "traits.json"), "w", encoding="utf-8") as fh:
            json.dump(doc, fh, indent=1)
    else:  # symmetrize
        label = "composite" if args.face is None else names[args.face]
        if args.face is not None and label not in result.names:
            raise ValueError(f"--face {args.face}: {label} could not be used")
        shape = result.vertices if args.face is None else result.remeshed[result.names.index(label)]
        write(f"{label}_symmetric", face_space.symmetrize(result, shape), result.texture if args.face is None else None)
    return 0
