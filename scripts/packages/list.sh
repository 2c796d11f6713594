#!/usr/bin/env bash
# Prints the Debian packages of the named lists for one suite, one a line, sorted:
#   scripts/packages/list.sh SUITE LIST ...     e.g. list.sh trixie build blender-tests
# A list line is a package name; one ending in [suite ...] is kept only for those suites.
set -euo pipefail
suite=$1
shift
here=$(dirname "$0")
for list in "$@"; do
  awk -v s="$suite" '{ sub(/#.*/, "") } NF == 0 { next }
    match($0, /\[[^]]*\]/) {
      n = split(substr($0, RSTART + 1, RLENGTH - 2), names, " "); keep = 0
      for (i = 1; i <= n; i++) if (names[i] == s) keep = 1
      if (!keep) next
    }
    { print $1 }' "$here/$list.list"
done | sort -u
