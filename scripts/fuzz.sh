#!/usr/bin/env bash
# Runs one fuzz target for SECONDS: scripts/fuzz.sh TARGET SECONDS [libFuzzer flags…]
#   native targets (libFuzzer + ASan + UBSan, built with clang 14 in build-fuzz/):
#     polygon_morph  region_morph  mesh_morph  mesh_reader  face_warp
#     polygon_pairs  mesh_pairs   (near-identical and many-sliver pairs)
#   Python file readers (scripts/fuzz_readers.py, a mutation fuzzer on the seed files):
#     svg  polygon_json  landmarks_json  picked_points  textured_obj
# The growing corpus and any crash files go to out/fuzz/TARGET/; seeds come from
# native/fuzz/corpus/TARGET/. A crash file becomes a regression input in
# native/fuzz/regressions/TARGET/ (replayed by ctest) before it is fixed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
target=${1:?usage: scripts/fuzz.sh TARGET SECONDS}
seconds=${2:?usage: scripts/fuzz.sh TARGET SECONDS}
shift 2
work="$root/out/fuzz/$target"
mkdir -p "$work/corpus"

case "$target" in
  svg|polygon_json|landmarks_json|picked_points|textured_obj)
    exec /usr/bin/python3 scripts/fuzz_readers.py "$target" "$seconds" "$work" ;;
  polygon_morph|polygon_pairs|region_morph|mesh_morph|mesh_pairs|mesh_reader|face_warp) ;;
  *) echo "fuzz: unknown target '$target'" >&2; exit 2 ;;
esac

scripts/setup.sh clang-14 libclang-rt-14-dev >/dev/null
COREMORPH_PRESET=fuzz scripts/build.sh  # CMakePresets.json
# The inputs are small, so one run should never need more than a few hundred MB or seconds.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
exec "$root/build-fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/" "$@" "$work/corpus" "native/fuzz/corpus/$target"
