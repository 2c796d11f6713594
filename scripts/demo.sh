#!/usr/bin/env bash
# Sets up, builds, then runs the demo in background Blender: a letter C grows into a G.
# Writes out/demo_2d.blend and a Cycles contact sheet out/demo_2d.png.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/setup.sh
scripts/build.sh
mkdir -p out
blender -b --factory-startup --python-exit-code 1 --python scripts/demo_blender.py -- --out out
echo "demo: wrote out/demo_2d.blend and out/demo_2d.png"
