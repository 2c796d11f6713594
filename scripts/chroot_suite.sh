#!/usr/bin/env bash
# Runs inside a chroot of scripts/chroot.sh (the checkout at /src): builds _native with the
# chroot's compilers and libraries into /build, then runs the Blender suite in the chroot's
# Blender against a copy of the add-on that links the checkout's sources. Nothing is written
# into the checkout.
#   scripts/chroot_suite.sh          _native and the Blender suite (in trixie, first the 3D solid-growth tests)
#   scripts/chroot_suite.sh --full   also the C++ suite (ctest) and the Python API suite
#   scripts/chroot_suite.sh --build-only   _native only (scripts/package_addon.sh)
set -uo pipefail
mode=${1:-}
build=/build
status=0
tests=OFF target=_native
if [ "$mode" = "--full" ]; then tests=ON target=; fi
# No link-time optimisation: ccache cannot keep an LTO link, so every run would redo it, and
# the module's own code is only the thin bindings.
COREMORPH_BUILD_DIR=$build COREMORPH_TARGET=$target CCACHE_BASEDIR=/src \
  scripts/build.sh -DCOREMORPH_TESTS=$tests -DCOREMORPH_MODULE_DIR=$build/addon/coremorph \
  -DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF || exit 1
[ "$mode" = "--build-only" ] && exit 0
pkg=$build/addon/coremorph
find "$pkg" -maxdepth 1 -xtype l -delete  # links to files the checkout no longer has
for f in /src/addon/coremorph/*; do
  case "$(basename "$f")" in _native*.so|__pycache__) ;; *) ln -sfn "$f" "$pkg/$(basename "$f")" ;; esac
done
export COREMORPH_ADDON_DIR=$build/addon PYTHONDONTWRITEBYTECODE=1
if [ "$mode" = "--full" ]; then
  echo "== ctest (C++)"
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" || status=1
  echo "== pytest (Python API and CLI)"
  /usr/bin/python3 -m pytest -q -p no:cacheprovider tests || status=1
elif [ "$(. /etc/os-release; echo "${VERSION_CODENAME:-}")" = trixie ]; then
  # Debian 13's build is the extension's Python 3.13 module: its 3D field solves and volume
  # tables are where a newer compiler or library has given other numbers than Debian 12's.
  echo "== pytest (3D solid growth)"
  /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/test_solid_growth.py || status=1
fi
echo "== pytest inside Blender $(blender --version 2>/dev/null | head -n1 | cut -d' ' -f2) ($(. /etc/os-release; echo "$PRETTY_NAME"))"
blender -b --factory-startup --python-exit-code 1 --python blender_tests/run.py -- -q -p no:cacheprovider || status=1
exit $status
