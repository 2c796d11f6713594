#!/usr/bin/env bash
# Sets up, builds, then runs the demo in background Blender: a letter C grows into a G, words
# grow into words, a sphere grows a horn, and six built-in faces are averaged. Writes
# out/demo_2d, out/demo_words, out/demo_3d and out/demo_composite, each as a .blend and a
# Cycles render (.png).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/setup.sh
scripts/build.sh
mkdir -p out
blender -b --factory-startup --python-exit-code 1 --python scripts/demo_blender.py -- --out out
blender -b --factory-startup --python-exit-code 1 --python scripts/demo_words_blender.py -- --out out
blender -b --factory-startup --python-exit-code 1 --python scripts/demo3d_blender.py -- --out out
blender -b --factory-startup --python-exit-code 1 --python scripts/demo_faces_blender.py -- --out out
echo "demo: wrote out/demo_2d, out/demo_words, out/demo_3d and out/demo_composite (.blend and .png)"
