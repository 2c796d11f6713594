#!/usr/bin/env bash
# Installs the npm packages of the landmark detector (tools/landmarks) from its lockfile, only
# when they are missing or the lockfile changed. scripts/setup.sh runs it last.
set -euo pipefail
dir="$(cd "$(dirname "$0")/.." && pwd)/tools/landmarks"
stamp="$dir/node_modules/.coremorph-lock"
if cmp -s "$dir/package-lock.json" "$stamp"; then
  echo "setup: the landmark detector's npm packages are installed"
  exit 0
fi
command -v npm >/dev/null || { echo "setup: npm is missing (Debian: apt-get install npm)" >&2; exit 1; }
echo "setup: installing the landmark detector's npm packages (tools/landmarks)"
(cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
cp "$dir/package-lock.json" "$stamp"
