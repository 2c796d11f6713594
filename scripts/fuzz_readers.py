#!/usr/bin/env python3
"""A mutation fuzzer for coremorph's Python file readers (no atheris in Debian).

    fuzz_readers.py TARGET SECONDS WORKDIR

Targets: svg, polygon_json, polygon_text, landmarks_json, picked_points, textured_obj.
Each run writes the mutated bytes to a file and calls the reader. The reader may return, or
raise a ValueError whose message names the file; any other exception, or a ValueError that
does not name the file, is a finding, saved to WORKDIR/finding-<hash>. Inputs that produce a
new outcome (a new error message shape, or a new result shape) join the corpus, a cheap stand-in
for coverage. Prints executions, executions per second and findings; exits 1 on any finding.
"""
from __future__ import annotations

import hashlib
import os
import random
import re
import sys
import tempfile
import time
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "addon"))

from coremorph.io.landmarks import read_landmarks  # noqa: E402
from coremorph.io.polygons import read_polygon  # noqa: E402
from coremorph.io.svg import read_svg_polygon  # noqa: E402
from coremorph.io.textured_obj import read_textured_obj  # noqa: E402

SEEDS = {
    "svg": (".svg", read_svg_polygon, [
        b'<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 L 10 0 L 10 10 Z"/></svg>',
        b'<svg><path d="M0,0 C 1,2 3,4 5,0 Q 6 6 0 5 A 2 3 30 1 0 -1 -1 z"/></svg>',
        b'<svg><g><path d="m 1 1 h 5 v 5 H 1 V 2 l 1 1 s 1 1 2 2 t 3 3 Z"/></g>'
        b'<polygon points="0,0 4,0 2,3"/></svg>',
        b'<svg><polyline points="0 0 1 0 1 1"/><rect x="0" y="0" width="3" height="2"/></svg>',
    ]),
    "polygon_json": (".json", read_polygon, [
        b'{"points": [[0, 0], [1, 0], [1, 1]]}', b'[[0, 0], [2, 0], [2, 2], [0, 2]]',
        b'{"points": [[0, 0], [1e308, 0], [NaN, 1]]}',
    ]),
    "polygon_text": (".txt", read_polygon, [b"0 0\n1 0\n1 1\n# comment\n", b"0,0\n2.5,0\n2.5,1e3\n"]),
    "landmarks_json": (".json", read_landmarks, [
        b'{"landmarks": {"eye_l": [0, 0, 0], "eye_r": [1, 0, 0.5]}}',
        b'{"landmarks": {"a": [1, 2, 3], "a": [1, 2, 3]}}',
    ]),
    "picked_points": (".pp", read_landmarks, [
        b'<!DOCTYPE PickedPoints><PickedPoints><DocumentData><DataFileName name="f.obj"/></DocumentData>'
        b'<point x="1" y="2" z="3" active="1" name="nose_tip"/><point x="0" y="0" z="0" name="chin"/></PickedPoints>',
    ]),
    "textured_obj": (".obj", read_textured_obj, [
        b"mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n",
        b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf -1 -2 -3\n",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nf 1/1/1 2/1/1 3//1\n",
    ]),
}

TOKENS = [b"nan", b"inf", b"-inf", b"1e400", b"-0", b"99999999999", b"-1", b"0", b".", b"e", b",", b" ",
          b"\n", b"[", b"]", b"{", b"}", b'"', b":", b"<", b">", b"/", b"M", b"L", b"C", b"Q", b"A", b"Z",
          b"z", b"H", b"V", b"f", b"v", b"vt", b"//", b"mtllib", b"\xff\xfe", b"\x00", b"points",
          b"landmarks", b"<point", b"name=", b"x=", b"<path d=", b"&#0;", b"<!ENTITY"]


def mutate(data: bytes, corpus, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(6)
        pos = rng.randint(0, len(b))
        if op == 0 and b:
            b[min(pos, len(b) - 1)] ^= 1 << rng.randrange(8)
        elif op == 1:
            b[pos:pos] = bytes([rng.randrange(256)])
        elif op == 2 and b:
            del b[pos:pos + rng.randint(1, 8)]
        elif op == 3:
            b[pos:pos] = rng.choice(TOKENS)
        elif op == 4 and b:
            n = rng.randint(1, 16)
            b[pos:pos] = b[max(0, pos - n):pos] * rng.randint(1, 3)
        else:
            other = rng.choice(corpus)
            cut = rng.randint(0, len(other))
            b = b[:pos] + other[cut:cut + rng.randint(1, 32)] + b[pos:]
    return bytes(b[:4096])


def outcome(result) -> str:
    if isinstance(result, dict):
        return "ok:" + ",".join(f"{k}{getattr(v, 'shape', None)}" for k, v in sorted(result.items()))
    if isinstance(result, dict) or hasattr(result, "shape"):
        return f"ok:{getattr(result, 'shape', None)}"
    return "ok"


def main(argv) -> int:
    if len(argv) != 4 or argv[1] not in SEEDS:
        print(__doc__, file=sys.stderr)
        return 2
    target, seconds, work = argv[1], float(argv[2]), argv[3]
    suffix, reader, seeds = SEEDS[target]
    os.makedirs(work, exist_ok=True)
    rng = random.Random(0x5EED)
    corpus, seen = list(seeds), set()
    findings = executions = 0
    kinds = set()
    tmpdir = tempfile.mkdtemp(prefix=f"coremorph_fuzz_{target}_", dir="/dev/shm" if os.access("/dev/shm", os.W_OK) else None)
    path = os.path.join(tmpdir, "input" + suffix)
    start = time.monotonic()
    while time.monotonic() - start < seconds:
        data = mutate(rng.choice(corpus), corpus, rng) if executions >= len(seeds) else seeds[executions]
        with open(path, "wb") as fh:
            fh.write(data)
        executions += 1
        try:
            key = outcome(reader(path))
        except ValueError as exc:
            if path not in str(exc):
                key = None
                problem = f"ValueError that does not name the file: {exc}"
            else:
                key = "ValueError:" + re.sub(r"[0-9]+|'[^']*'|\"[^\"]*\"", "#", str(exc).replace(path, "F"))[:60]
        except Exception as exc:  # anything else is a finding
            key = None
            problem = "".join(traceback.format_exception_only(type(exc), exc)).strip()
        if key is None:
            findings += 1
            name = os.path.join(work, "finding-" + hashlib.sha1(data).hexdigest()[:12])
            with open(name, "wb") as fh:
                fh.write(data)
            kind = re.sub(r"[0-9]+", "#", problem)[:80]
            if kind not in kinds:
                kinds.add(kind)
                print(f"finding: {problem[:300]}\n  input: {name}", file=sys.stderr)
            continue
        if key not in seen and len(corpus) < 5000:
            seen.add(key)
            corpus.append(data)
    elapsed = time.monotonic() - start
    os.remove(path) if os.path.exists(path) else None
    os.rmdir(tmpdir)
    print(f"fuzz {target}: {executions} executions in {elapsed:.0f} s ({executions / elapsed:.0f}/s), "
          f"{len(seen)} outcomes, corpus {len(corpus)}, findings {findings}")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
