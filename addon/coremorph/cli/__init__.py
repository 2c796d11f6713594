"""Command line: `python3 -m coremorph grow2d SOURCE TARGET --method M --frames N --out OUT.json`.

One module per wing adds its commands: growth (grow2d, grow3d), faces (composite, composite2d,
facespace) and landmarks. Bad input exits with status 2 and a one-line error on stderr.
"""

from __future__ import annotations

import argparse
import sys

from .. import __version__
from . import faces, growth, landmarks


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="coremorph", description="Core-based growth morphs and face composites.")
    parser.add_argument("--version", action="version", version=f"coremorph {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    growth.add_parsers(sub)
    faces.add_parsers(sub)
    landmarks.add_parser(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (ValueError, OSError) as exc:
        print(f"coremorph {args.command}: error: {exc}", file=sys.stderr)
        return 2
