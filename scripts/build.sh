#!/usr/bin/env bash
# Configures and builds with a CMake preset (CMakePresets.json): COREMORPH_PRESET=default (the
# library, its tests and the _native module in addon/coremorph/), sanitize or fuzz. Extra
# arguments go to the configure step. Uses ccache when present and one job per core.
#   COREMORPH_BUILD_DIR  another build tree (the chroots and the package build use their own)
#   COREMORPH_TARGET     build only this target (e.g. _native)
#   COREMORPH_JOBS       parallel jobs (default: one per core)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
preset=${COREMORPH_PRESET:-default}
build=${COREMORPH_BUILD_DIR:-$root/$(case "$preset" in default) echo build ;; *) echo "build-$preset" ;; esac)}
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths below the checkout are hashed relative to it, so fresh clones (CI) hit the cache.
  export CCACHE_BASEDIR="$root"
fi
cmake -S "$root" -B "$build" --preset "$preset" "${launcher[@]}" "$@" >/dev/null
cmake --build "$build" -j"${COREMORPH_JOBS:-$(nproc)}" ${COREMORPH_TARGET:+--target "$COREMORPH_TARGET"}
