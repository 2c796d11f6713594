#!/usr/bin/env bash
# The extension package as a user of a plain system gets it: in a Debian 13 chroot that has
# only Blender 4.3 and what Blender depends on (no -dev packages, no scipy), installs the zip
# with `blender --command extension install-file`, enables it, checks with ldd that each
# _native finds every library outside glibc, libstdc++ and libgcc in the package, and runs a
# 2D growth, a 3D growth and a composite (scripts/smoke_blender.py) in the installed extension.
#   scripts/bare_chroot_test.sh dist/coremorph-<version>-linux-x86_64.zip
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
zip=${1:?usage: bare_chroot_test.sh ZIP}
case "$zip" in /*) zip=${zip#"$root"/} ;; esac
scripts/chroot.sh trixie-bare ensure blender >/dev/null
scripts/chroot.sh trixie-bare run /bin/bash -c '
set -euo pipefail
zip=/src/$1
# python3-numpy-dev is numpy'"'"'s C headers, which Debian'"'"'s numpy depends on; no other -dev package.
dev=$(dpkg-query -W -f "\${Package}\n" | grep -- "-dev$" | grep -vx python3-numpy-dev || true)
if [ -n "$dev" ]; then echo "bare: -dev packages installed: $dev" >&2; exit 1; fi
if python3 -c "import scipy" 2>/dev/null; then echo "bare: scipy is importable" >&2; exit 1; fi
rm -rf /root/.config/blender
echo "== bare: blender --command extension install-file -r user_default -e $(basename "$zip")"
blender --command extension install-file -r user_default -e "$zip" 2>&1 | grep -v "^$" | tail -n 3
ext=$(ls -d /root/.config/blender/*/extensions/user_default/coremorph)
allowed="^(linux-vdso|ld-linux-x86-64|libc|libm|libmvec|libpthread|libdl|librt|libstdc\+\+|libgcc_s)\.so"
for module in "$ext"/_native.cpython-*.so; do
  abi=cp$(basename "$module" | sed "s/.*cpython-\([0-9]*\)-.*/\1/")
  listing=$(ldd "$module")
  outside=$(awk -v pkg="$ext/" "\$2 == \"=>\" && index(\$3, pkg) != 1 { print \$1 }" <<<"$listing" | grep -Ev "$allowed" || true)
  if grep -q "not found" <<<"$listing" || [ -n "$outside" ]; then
    echo "bare: $abi: libraries outside the package: $outside $(grep "not found" <<<"$listing" || true)" >&2
    exit 1
  fi
  inside=$(grep -c "$ext/_libs/$abi/" <<<"$listing" || true)
  system=$(awk "\$2 == \"=>\" { print \$1 }" <<<"$listing" | grep -E "$allowed" | tr "\n" " ")
  echo "ldd $abi: $inside libraries from _libs/$abi; from the system: $system"
done
echo "== bare: the installed extension in Blender $(blender --version 2>/dev/null | head -n1 | cut -d" " -f2)"
blender -b --python-exit-code 1 --python /src/scripts/smoke_blender.py -- --extension bl_ext.user_default.coremorph 2>&1 |
  grep "^smoke:\|Error\|error" 
' bare "$zip"
