#!/usr/bin/env bash
# Fetches third-party test models from Debian packages into a cache folder (not committed):
#   assimp-testmodels      glTF 2.0, PLY, STL and OBJ files (BSD-3-clause; a few MIT)
#   python-kivy-examples   Blender's Suzanne as OBJ with normals (MIT)
#   castle-game-engine-doc Suzanne as glTF with a KHR_lights_punctual light (GPL-2+ / LGPL-2+)
#   glmark2-data           the Stanford bunny (installed by install-deps.sh; read in place)
# The packages are downloaded with `apt-get download` (no installation) and only the model
# files are kept. Idempotent: a package already unpacked is not fetched again.
# Usage: scripts/fetch-test-models.sh [CACHE]     (default: .cache/models, or $SHADELAB_MODELS)
set -euo pipefail

cache=${1:-${SHADELAB_MODELS:-.cache/models}}
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fetch() {  # package, then tar patterns of what to keep
    local pkg=$1; shift
    if [[ -e "$cache/.$pkg" ]]; then return; fi
    echo "fetch-test-models: $pkg"
    (cd "$work" && apt-get download "$pkg" >/dev/null 2>&1) ||
        { echo "fetch-test-models: cannot download $pkg (apt-get update first?)" >&2; exit 1; }
    dpkg-deb --fsys-tarfile "$work"/"$pkg"_*.deb | tar -x -C "$cache" --wildcards "$@"
    rm -f "$work"/"$pkg"_*.deb
    touch "$cache/.$pkg"
}

fetch assimp-testmodels './usr/share/assimp/models/glTF2/*' './usr/share/assimp/models/PLY/*' \
    './usr/share/assimp/models/STL/*' './usr/share/assimp/models/OBJ/*'
fetch python-kivy-examples './usr/share/kivy-examples/3Drendering/monkey.obj'
fetch castle-game-engine-doc \
    './usr/share/doc/castle-game-engine-doc/examples/viewport_and_scenes/shader_override/data/monkey.*'
echo "fetch-test-models: models in $cache"
