#!/usr/bin/env bash
# Configures and builds the native library, its tests and the _native module (placed in
# addon/coremorph/). Uses ccache when present and two jobs, as the machine has two cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${COREMORPH_BUILD_DIR:-$root/build}
type=${COREMORPH_BUILD_TYPE:-Release}
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths below the checkout are hashed relative to it, so fresh clones (CI) hit the cache.
  export CCACHE_BASEDIR="$root"
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="$type" \
  -DPython_EXECUTABLE=/usr/bin/python3.11 "${launcher[@]}" "$@" >/dev/null
cmake --build "$build" -j2
