#!/usr/bin/env bash
# Installs the Debian packages coremorph needs, only when some are missing.
# Runs apt-get update once before installing (a fresh machine has no package lists).
# Extra packages for optional jobs can be named as arguments (scripts/fuzz.sh adds clang).
set -euo pipefail
PACKAGES=(
  build-essential cmake ccache pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libopencv-dev libtet1.5-dev
  pybind11-dev python3-dev python3-numpy python3-scipy python3-pytest python3-fonttools python3-opencv python3-dask python3-distributed python3-psutil
  libgtest-dev googletest
  blender fonts-dejavu-core fonts-liberation2 fonts-freefont-ttf
  libcgal-demo python3-skimage
  "$@"
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} Debian packages are installed"
  exit 0
fi
sudo=()
if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
echo "setup: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
