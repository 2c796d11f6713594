#!/usr/bin/env bash
# Links addon/coremorph into the user's Blender add-ons folder (build first: scripts/build.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
version=$(blender -b --factory-startup --python-expr 'import bpy,sys; print("V=%d.%d" % bpy.app.version[:2])' 2>/dev/null | sed -n 's/^V=//p')
dest="${XDG_CONFIG_HOME:-$HOME/.config}/blender/$version/scripts/addons"
mkdir -p "$dest"
ln -sfn "$root/addon/coremorph" "$dest/coremorph"
echo "linked $dest/coremorph -> $root/addon/coremorph"
echo "enable it in Blender: Edit > Preferences > Add-ons > search 'coremorph'"
