#!/usr/bin/env bash
# Writes dist/coremorph-<version>-linux-x86_64.zip: one package for Blender 4.2 LTS to 5.2 on
# Linux x86-64, installable as an extension (blender --command extension install-file, or
# Preferences > Get Extensions > Install from Disk). It holds _native for CPython 3.11 (official
# Blender 4.2-5.0, Debian 12's Blender), built here, and for 3.13 (official 5.1-5.2, Debian 13's
# Blender), built in the Debian 13 chroot of scripts/chroot.sh. Each module brings the shared
# libraries it needs in coremorph/_libs/<abi>/ (apart per ABI: the two Debian releases have
# libraries of the same soname), found through $ORIGIN rpaths; only glibc, libstdc++ and
# libgcc_s come from the system.
#
# Both modules are built with pybind11 2.13 (the chroot's headers): numpy 2 changed the array
# descriptor that pybind11 before 2.12 reads, and newer official Blenders ship numpy 2.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cache=${COREMORPH_CACHE:-/var/cache/coremorph}
stage=$root/build-package
version=$(/usr/bin/python3 -c 'import re; print(re.search(r"^version = \"(.*)\"", open("addon/coremorph/blender_manifest.toml").read(), re.M).group(1))')

scripts/chroot.sh trixie ensure build package
# pybind11's config finds its headers relative to itself: a private copy keeps the chroot's
# other headers off the include path.
pybind=$cache/pybind11-trixie
chroot_dir=$cache/chroots/trixie
if [ ! -e "$pybind/.copied" ] || [ "$chroot_dir/usr/include/pybind11/detail/common.h" -nt "$pybind/.copied" ]; then
  rm -rf "$pybind" && mkdir -p "$pybind/include" "$pybind/lib/cmake"
  cp -a "$chroot_dir/usr/include/pybind11" "$pybind/include/"
  cp -a "$chroot_dir/usr/lib/cmake/pybind11" "$pybind/lib/cmake/"
  touch "$pybind/.copied"
fi

echo "== package: _native for CPython 3.11 (Debian 12)"
COREMORPH_BUILD_DIR=$root/build-cp311 COREMORPH_TARGET=_native scripts/build.sh -DCOREMORPH_TESTS=OFF \
  -DCOREMORPH_MODULE_DIR="$root/build-cp311/module" -Dpybind11_DIR="$pybind/lib/cmake/pybind11" \
  -DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF  # as in the chroots (scripts/chroot_suite.sh)
echo "== package: _native for CPython 3.13 (Debian 13 chroot)"
scripts/chroot.sh trixie run scripts/chroot_suite.sh --build-only

pkg=$stage/zip/coremorph
rm -rf "$stage/zip" && mkdir -p "$pkg"
# The sources as committed or edited, without compiled modules and caches.
(cd addon/coremorph && find . -type d -name __pycache__ -prune -o -type f ! -name '_native*.so' -print) |
  while read -r f; do mkdir -p "$pkg/$(dirname "$f")" && cp "addon/coremorph/$f" "$pkg/$f"; done
cp "$root"/build-cp311/module/_native.cpython-311-*.so "$pkg/"
cp "$cache"/chroots/trixie/build/addon/coremorph/_native.cpython-313-*.so "$pkg/"
scripts/bundle_libs.sh "$pkg"/_native.cpython-311-*.so "$pkg/_libs/cp311" '$ORIGIN/_libs/cp311'
scripts/chroot.sh trixie run scripts/bundle_libs.sh /src/build-package/zip/coremorph/_native.cpython-313-x86_64-linux-gnu.so \
  /src/build-package/zip/coremorph/_libs/cp313 '$ORIGIN/_libs/cp313'

mkdir -p dist
zip="dist/coremorph-$version-linux-x86_64.zip"
rm -f "$zip"
# The manifest at the zip's root, as `blender --command extension build` writes it. Entries are
# sorted and dated 1980, so that the same files give the same zip.
(cd "$pkg" && /usr/bin/python3 - "$root/$zip" <<'PY'
import os, sys, zipfile
names = sorted(os.path.join(b, f)[2:] for b, _, fs in os.walk(".") for f in fs)
with zipfile.ZipFile(sys.argv[1], "w", zipfile.ZIP_DEFLATED) as z:
    for name in names:
        info = zipfile.ZipInfo(name, (1980, 1, 1, 0, 0, 0))
        info.external_attr = (0o755 if name.endswith(".so") or ".so." in name else 0o644) << 16
        info.compress_type = zipfile.ZIP_DEFLATED
        with open(name, "rb") as f:
            z.writestr(info, f.read())
PY
)
echo "wrote $zip ($(du -h "$zip" | cut -f1))"
