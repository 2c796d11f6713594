#!/usr/bin/env bash
# The newer-Blender stage of scripts/test.sh: the checkout built and its Blender suite run in
# Debian 13 (Blender 4.3) and sid (Blender 5.2) chroots, then the extension package made,
# validated by Blender 5.2, and installed and run in a bare Debian 13 chroot.
#   scripts/newer_blenders.sh            everything
#   scripts/newer_blenders.sh --prepare  only make or update the chroots (network-bound: test.sh
#                                        runs it in the background while it compiles)
# The chroots and their ccaches live in /var/cache/coremorph (scripts/chroot.sh); a warm run
# only compiles what changed.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
log=${COREMORPH_LOG_DIR:-$root/build-chroots}
mkdir -p "$log"

prepare() {
  # The two trixie chroots one after the other: they share one apt download directory.
  (scripts/chroot.sh trixie ensure build blender-tests package &&
    scripts/chroot.sh trixie-bare ensure blender) >"$log/ensure-trixie.log" 2>&1 &
  local trixie=$! rc=0
  scripts/chroot.sh sid ensure build blender-tests >"$log/ensure-sid.log" 2>&1 || rc=1
  wait "$trixie" || rc=1
  [ $rc -eq 0 ] || tail -n 20 "$log"/ensure-*.log
  return $rc
}

if [ "${1:-}" = "--prepare" ]; then
  prepare
  exit
fi
stage_start=$(date +%s)
prepare || exit 1
status=0
# Both chroots build at once, one compile job each, so that neither starves the other; each
# prints its suite when it is done.
SECONDS=0
pids=()
for name in trixie sid; do
  COREMORPH_JOBS=1 scripts/chroot.sh "$name" run scripts/chroot_suite.sh >"$log/suite-$name.log" 2>&1 &
  pids+=($!)
done
for i in 0 1; do
  name=$([ $i -eq 0 ] && echo trixie || echo sid)
  wait "${pids[$i]}" || { status=1; echo "newer Blenders: $name failed"; }
  grep -E '^(== |FAILED|ERROR|[0-9]+ (passed|failed))' "$log/suite-$name.log"
done
echo "newer Blenders: the chroot suites took ${SECONDS}s"

echo "== extension package"
scripts/package_addon.sh >"$log/package.log" 2>&1 || { tail -n 30 "$log/package.log"; exit 1; }
grep "bundle_libs\|^wrote" "$log/package.log"
zip=$(sed -n 's/^wrote \(dist\/[^ ]*\.zip\).*/\1/p' "$log/package.log")
echo "== blender --command extension validate (Blender 5.2, sid)"
scripts/chroot.sh sid run blender --command extension validate "/src/$zip" 2>&1 | grep 'TOML\|FATAL'
[ "${PIPESTATUS[0]}" -eq 0 ] || status=1
scripts/bare_chroot_test.sh "$zip" || status=1
echo "newer Blenders: the stage took $(($(date +%s) - stage_start))s"
exit $status
