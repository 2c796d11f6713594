#!/usr/bin/env bash
# Installs the Debian packages coremorph needs, only when some are missing.
# Runs apt-get update once before installing (a fresh machine has no package lists).
# Extra packages for optional jobs can be named as arguments (scripts/fuzz.sh adds clang).
# The packages are listed in scripts/packages/*.list, one a line.
set -euo pipefail
suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")
# A Node.js from elsewhere serves the landmark detector as well as Debian's: NodeSource's nodejs
# package holds npm and conflicts with Debian's npm.
have=()
command -v node >/dev/null && have+=(nodejs)
command -v npm >/dev/null && have+=(npm)
# The lists in scripts/packages/ (the chroots of scripts/chroot.sh read the same files).
mapfile -t PACKAGES < <("$(dirname "$0")/packages/list.sh" "$suite" build blender-tests tests tools package |
  grep -vxF -f <(printf '%s\n' "${have[@]}"))
PACKAGES+=("$@")
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} Debian packages are installed"
  exec "$(dirname "$0")/setup_npm.sh"
fi
sudo=()
if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
echo "setup: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
exec "$(dirname "$0")/setup_npm.sh"
