#!/usr/bin/env bash
# Runs every test suite: ctest (C++), pytest (Python API and CLI), pytest inside Blender.
# Sets up and builds first when needed. Each suite prints its own summary; the exit status is
# non-zero if any suite failed. `scripts/test.sh --sanitize` runs the C++ suite under ASan and
# UBSan instead (a separate, slower build).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

if [ "${1:-}" = "--sanitize" ]; then
  # The C++ suite under AddressSanitizer and UndefinedBehaviorSanitizer, in its own build tree.
  # vptr checks are off: CGAL's arrangement (DCEL) iterators downcast by design and flood it.
  scripts/setup.sh || exit 1
  flags="-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  COREMORPH_BUILD_DIR="$root/build-sanitize" COREMORPH_BUILD_TYPE=Release scripts/build.sh \
    -DCOREMORPH_PYTHON=OFF -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" || exit 1
  echo "== ctest under ASan + UBSan"
  ASAN_OPTIONS=detect_leaks=1 ctest --test-dir "$root/build-sanitize" --output-on-failure -j2
  exit $?
fi

scripts/setup.sh || exit 1
scripts/build.sh || exit 1
build=${COREMORPH_BUILD_DIR:-$root/build}

status=0
echo "== ctest (C++)"
ctest --test-dir "$build" --output-on-failure -j2 || status=1
echo "== pytest (Python API and CLI)"
/usr/bin/python3 -m pytest -q -p no:cacheprovider tests || status=1
echo "== pytest inside Blender (add-on)"
blender -b --factory-startup --python-exit-code 1 --python blender_tests/run.py -- -q || status=1
exit $status
