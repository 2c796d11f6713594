#!/usr/bin/env bash
# Debian chroots for testing in newer Blenders: Debian 13 (trixie, Blender 4.3) and sid
# (Blender 5.2), built with debootstrap from the archive this machine's apt uses.
#
#   scripts/chroot.sh NAME ensure [LIST ...]   make the chroot if missing, then install the
#                                              packages of scripts/packages/LIST.list
#   scripts/chroot.sh NAME run COMMAND ...     run COMMAND inside, as root, in /src
#
# NAME is a suite (trixie, sid) or SUITE-FLAVOUR (trixie-bare: a second trixie chroot that only
# ever gets Blender). The chroots, their apt downloads and one ccache directory per chroot live
# under $COREMORPH_CACHE (default /var/cache/coremorph), outside the checkout, so that a warm CI
# run reuses them; a chroot is made once and only gains packages afterwards. Inside, the
# checkout is bind-mounted at /src, the shared folder beside it at /shared, its ccache at
# /ccache; /proc and /dev are bound from the host and unmounted on exit.
#
# Sid's Release file is often past its Valid-Until date (the archive re-signs it only when sid
# changes), and apt then refuses it; the chroots are therefore configured with
# Acquire::Check-Valid-Until=false (see docs/blender.md). The signatures are still checked.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
name=${1:?usage: chroot.sh NAME ensure|run ...}
action=${2:?usage: chroot.sh NAME ensure|run ...}
shift 2
suite=${name%%-*}
cache=${COREMORPH_CACHE:-/var/cache/coremorph}
dir=$cache/chroots/$name
# The archive this machine's apt uses (deb822 or one-line sources), or Debian's own.
mirror=${COREMORPH_MIRROR:-$(sed -n 's/^URIs: *\(http[^ ]*debian\)\/*$/\1/p; s/^deb \(http[^ ]*debian\)\/* .*/\1/p' \
  /etc/apt/sources.list.d/*.sources /etc/apt/sources.list 2>/dev/null | grep -v security | head -n1 || true)}
mirror=${mirror:-http://deb.debian.org/debian}

[ "$(id -u)" -eq 0 ] || { echo "chroot: needs root (debootstrap, mount, chroot)" >&2; exit 1; }

mounted=()
cleanup() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -R "${mounted[$i]}" 2>/dev/null || umount -l "${mounted[$i]}" || true; done
}
trap cleanup EXIT
bind() {  # bind HOSTDIR CHROOTDIR
  mkdir -p "$dir$2"
  mountpoint -q "$dir$2" && return 0
  mount --rbind "$1" "$dir$2"
  mount --make-rslave "$dir$2"
  mounted+=("$dir$2")
}

packages() { "$root/scripts/packages/list.sh" "$suite" "$@"; }

make_base() {
  local base=$cache/chroots/base-$suite
  if [ ! -e "$base/.coremorph-base" ]; then
    echo "chroot: debootstrap $suite from $mirror"
    rm -rf "$base.tmp"
    mkdir -p "$cache/chroots"
    debootstrap --variant=minbase "$suite" "$base.tmp" "$mirror" >"$cache/chroots/debootstrap-$suite.log" 2>&1 ||
      { tail -n 20 "$cache/chroots/debootstrap-$suite.log"; exit 1; }
    # Sid's InRelease may be past Valid-Until; signatures are still verified.
    echo 'Acquire::Check-Valid-Until "false";' >"$base.tmp/etc/apt/apt.conf.d/99coremorph"
    # No daemons start inside (postinst scripts ask policy-rc.d).
    printf '#!/bin/sh\nexit 101\n' >"$base.tmp/usr/sbin/policy-rc.d" && chmod +x "$base.tmp/usr/sbin/policy-rc.d"
    touch "$base.tmp/.coremorph-base"
    mv "$base.tmp" "$base"
  fi
  echo "chroot: copy base-$suite to $name"
  rm -rf "$dir.tmp"
  cp -a "$base" "$dir.tmp"
  mv "$dir.tmp" "$dir"
}

ensure() {
  [ -e "$dir/.coremorph-base" ] || make_base
  local want have
  want=$(packages "$@")
  have=$(cat "$dir/.coremorph-packages" 2>/dev/null || true)
  if [ -n "$want" ] && [ -n "$(comm -23 <(echo "$want") <(echo "$have"))" ]; then
    echo "chroot: $name: installing $(comm -23 <(echo "$want") <(echo "$have") | tr '\n' ' ')"
    cp /etc/resolv.conf "$dir/etc/resolv.conf"
    bind /proc /proc
    bind /dev /dev
    mkdir -p "$cache/apt-archives/$suite/partial"
    bind "$cache/apt-archives/$suite" /var/cache/apt/archives
    chroot "$dir" apt-get -qq update
    # shellcheck disable=SC2086
    DEBIAN_FRONTEND=noninteractive chroot "$dir" apt-get install -y -qq --no-install-recommends $want \
      >"$dir/.coremorph-apt.log" 2>&1 || { tail -n 30 "$dir/.coremorph-apt.log"; exit 1; }
    sort -u <(echo "$want") <(echo "$have") | sed '/^$/d' >"$dir/.coremorph-packages"
  fi
}

run() {
  [ -e "$dir/.coremorph-base" ] || { echo "chroot: no chroot $name (run: chroot.sh $name ensure LIST)" >&2; exit 1; }
  bind /proc /proc
  bind /dev /dev
  bind "$root" /src
  # The project's shared test data, where the tests look for it (beside the checkout).
  if [ -d "$root/../shared" ]; then bind "$root/../shared" /shared; fi
  mkdir -p "$cache/ccache/$name"
  bind "$cache/ccache/$name" /ccache
  chroot "$dir" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 \
    CCACHE_DIR=/ccache CCACHE_MAXSIZE=2G CI="${CI:-}" COREMORPH_JOBS="${COREMORPH_JOBS:-}" \
    /bin/sh -c 'cd /src && exec "$@"' sh "$@"
}

# One user of a chroot at a time (two CI stages, or CI and a developer).
mkdir -p "$cache/chroots"
exec 9>"$cache/chroots/$name.lock"
flock 9
case "$action" in
  ensure) ensure "$@" ;;
  run) run "$@" ;;
  *) echo "chroot: unknown action $action" >&2; exit 2 ;;
esac
