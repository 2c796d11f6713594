#!/usr/bin/env bash
# Sets up, builds, then runs the demo in background Blender: a letter C grows into a G, and a
# sphere grows a horn. Writes out/demo_2d.blend, out/demo_3d.blend and Cycles contact sheets
# out/demo_2d.png and out/demo_3d.png.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/setup.sh
scripts/build.sh
mkdir -p out
blender -b --factory-startup --python-exit-code 1 --python scripts/demo_blender.py -- --out out
blender -b --factory-startup --python-exit-code 1 --python scripts/demo3d_blender.py -- --out out
echo "demo: wrote out/demo_2d.blend, out/demo_2d.png, out/demo_3d.blend and out/demo_3d.png"
