#!/usr/bin/env bash
# Writes dist/coremorph-<version>-linux-x86_64.zip for Preferences > Add-ons > Install.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/build.sh
version=$(/usr/bin/python3 -c 'import sys; sys.path.insert(0, "addon"); import coremorph; print(coremorph.__version__)')
mkdir -p dist
zip="dist/coremorph-$version-linux-x86_64.zip"
rm -f "$zip"
(cd addon && /usr/bin/python3 - "$root/$zip" <<'PY'
import os, sys, zipfile
with zipfile.ZipFile(sys.argv[1], "w", zipfile.ZIP_DEFLATED) as z:
    for base, dirs, files in os.walk("coremorph"):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        for f in files:
            z.write(os.path.join(base, f))
PY
)
echo "wrote $zip"
