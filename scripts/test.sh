#!/usr/bin/env bash
# Runs every test suite. Sets up and builds first when needed. Each suite prints its own
# summary; the exit status is non-zero if any suite failed.
#
#   scripts/test.sh             the C++ suite under ASan + UBSan (its own build tree), then
#                               ctest, then pytest (API and CLI) beside pytest inside Blender
#   scripts/test.sh --sanitize  ASan + UBSan only: ctest, then pytest with the sanitizer
#                               runtime preloaded and a sanitized _native module
#   scripts/test.sh --fast      without the sanitizer stage
# Then (not with --sanitize) the newer-Blender stage, scripts/newer_blenders.sh: the Blender
# suite in Debian 13's Blender 4.3 and sid's 5.2 (chroots cached in /var/cache/coremorph), the
# extension package, and its install and run in a bare chroot. COREMORPH_NEWER_BLENDERS=0 skips
# it. Its chroots are made or updated in the background while the stages here compile.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
mode=${1:-all}

scripts/setup.sh || exit 1
status=0

jobs=$(nproc)

sanitized_build() {
  # The sanitize preset (CMakePresets.json). vptr checks are off: CGAL's arrangement (DCEL)
  # iterators downcast by design and flood it.
  COREMORPH_PRESET=sanitize scripts/build.sh -DCOREMORPH_PYTHON="$1"
}

sanitized_ctest() {
  echo "== ctest under ASan + UBSan"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$root/build-sanitize" --output-on-failure -j"$jobs" || status=1
}

if [ "$mode" = "--sanitize" ]; then
  sanitized_build ON || exit 1
  sanitized_ctest
  # The package, with the sanitized module beside links to the real Python sources.
  pkg="$root/build-sanitize/addon/coremorph"
  for f in "$root"/addon/coremorph/*; do
    case "$(basename "$f")" in _native*.so) ;; *) ln -sfn "$f" "$pkg/$(basename "$f")" ;; esac
  done
  echo "== pytest with the sanitizer runtime preloaded"
  # Leak checks are off: the interpreter itself keeps memory until exit.
  COREMORPH_ADDON_DIR="$root/build-sanitize/addon" \
    LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)" \
    ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    /usr/bin/python3 -m pytest -q -p no:cacheprovider tests || status=1
  exit $status
fi

newer=${COREMORPH_NEWER_BLENDERS:-1}
if [ "$newer" != 0 ]; then
  mkdir -p "$root/build-chroots"
  scripts/newer_blenders.sh --prepare >"$root/build-chroots/prepare.log" 2>&1 &
  prepare_pid=$!
fi

if [ "$mode" != "--fast" ]; then
  sanitized_build OFF || status=1
  [ $status -eq 0 ] && sanitized_ctest
fi

scripts/build.sh || exit 1
echo "== ctest (C++)"
ctest --test-dir "$root/build" --output-on-failure -j"$jobs" || status=1
# The Blender suite runs beside the Python suite (each is mostly one process on one core); its
# output follows the Python suite's.
mkdir -p "$root/build/test-logs"
blender_log=$root/build/test-logs/blender.log
blender -b --factory-startup --python-exit-code 1 --python blender_tests/run.py -- -q >"$blender_log" 2>&1 &
blender_pid=$!
echo "== pytest (Python API and CLI)"
/usr/bin/python3 -m pytest -q -p no:cacheprovider tests || status=1
echo "== pytest inside Blender (add-on)"
wait "$blender_pid" || status=1
cat "$blender_log"
if [ "$newer" != 0 ]; then
  echo "== newer Blenders (Debian 13 and sid chroots, extension package)"
  wait "$prepare_pid" || { status=1; tail -n 20 "$root/build-chroots/prepare.log"; }
  scripts/newer_blenders.sh || status=1
fi
exit $status
