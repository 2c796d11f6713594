#!/usr/bin/env bash
# Makes a compiled module carry its shared libraries, for the extension package:
#   scripts/bundle_libs.sh MODULE LIBDIR RPATH
# copies every library that `ldd MODULE` resolves, except glibc's, libstdc++ and libgcc_s
# (which every Linux that runs Blender has), into LIBDIR under its soname, gives each copy the
# RUNPATH $ORIGIN (a RUNPATH serves only its own object's needs, so every copy needs one) and
# MODULE the RUNPATH RPATH. Run it where MODULE was built: ldd resolves with that system's
# libraries. Fails if a library is not found.
set -euo pipefail
module=$1 libdir=$2 rpath=$3
system='^(linux-vdso|ld-linux-x86-64|libc|libm|libmvec|libpthread|libdl|librt|libutil|libresolv|libstdc\+\+|libgcc_s)\.so'
listing=$(ldd "$module")
if grep -q "not found" <<<"$listing"; then
  echo "bundle_libs: $module: $(grep "not found" <<<"$listing" | tr -s ' \t' ' ')" >&2
  exit 1
fi
mkdir -p "$libdir"
count=0
while read -r soname path; do
  [[ "$soname" =~ $system ]] && continue
  cp -L "$path" "$libdir/$soname"
  chmod u+w "$libdir/$soname"
  patchelf --set-rpath '$ORIGIN' "$libdir/$soname"
  count=$((count + 1))
done < <(awk '$2 == "=>" && $3 ~ /^\// { print $1, $3 }' <<<"$listing")
patchelf --set-rpath "$rpath" "$module"
echo "bundle_libs: $(basename "$module"): $count libraries in $libdir ($(du -sh "$libdir" | cut -f1))"
