#!/usr/bin/env bash
# Runs every test suite: ctest (C++), pytest (Python API and CLI), pytest inside Blender.
# Sets up and builds first when needed. Each suite prints its own summary; the exit status is
# non-zero if any suite failed.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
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
