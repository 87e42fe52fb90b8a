#!/usr/bin/env bash
# Installs the Debian packages shadelab needs to build and test. Idempotent: packages that
# are already installed are skipped, and nothing is done when all of them are present.
# Usage: scripts/install-deps.sh        (as root, or with sudo available)
#        scripts/install-deps.sh fuzz   also clang and its libFuzzer runtime (make fuzz)
#        scripts/install-deps.sh web    also what the browser build needs (make web, docs/web.md):
#                                       emscripten, Chromium, fonttools, Node; Dear ImGui's source
#                                       (Debian's source package, into .cache/imgui: a deb-src entry
#                                       is added to APT's sources if none is there) and
#                                       playwright-core from npm (into .cache/node)
#        scripts/install-deps.sh bench  also Blender (make bench's Cycles anchor for the path tracer)
set -euo pipefail

packages=(
    build-essential cmake pkg-config   # compiler and build system (CMake >= 3.25)
    libglm-dev                         # vector / matrix math
    libtbb-dev                         # the CPU renderer's worker pool (oneTBB)
    libhwy-dev                         # the CPU renderer's SIMD kernels (Highway, run-time dispatch)
    libembree-dev                      # shadow rays: Embree 3's BVH (occlusion.h)
    nlohmann-json3-dev                 # scene files
    libpng-dev                         # PNG writing, and PNG textures
    libjpeg-dev                        # JPEG textures (libjpeg-turbo)
    libstb-dev                         # PNG reading in the tests (stb_image, in libstb.so)
    libtinyobjloader-dev               # Wavefront OBJ meshes
    libtinygltf-dev                    # glTF 2.0 models
    libcli11-dev                       # command line
    libfmt-dev                         # formatting (gcc 12 has no std::format)
    gettext                            # the message catalogue: msgfmt compiles po/ko.po, xgettext finds the strings (docs/i18n.md)
    libgtest-dev                       # tests
    libepoxy-dev                       # GL function loading (gl, gl-fixed backends)
    libegl-dev libegl-mesa0            # EGL, Mesa's implementation (headless, surfaceless)
    libgl1-mesa-dri                    # Mesa's drivers, llvmpipe among them: GL without a GPU
    python3 python3-jsonschema         # tests: probe --json against its schema
    libcairo2-dev libpango1.0-dev      # the gallery: plots and text
    fonts-dejavu-core fonts-noto-cjk   # the gallery's fonts (Latin, and the chapter's Korean)
    glmark2-data                       # make bench: the Stanford bunny (/usr/share/glmark2/models/bunny.obj)
    libglfw3-dev libimgui-dev          # shadelab-view: the window and its panels (GLFW 3, Dear ImGui 1.86)
    xvfb xauth xdotool                 # shadelab-view's tests: an X server without a screen, and real input
    help2man dpkg-dev                  # the package: man pages from --help, the .deb's dependencies
    mmdebstrap                         # make test-deb: a clean Debian 12 root to install the .deb in
)

if [[ ${1:-} == fuzz ]]; then
    packages+=(clang libclang-rt-dev)  # make fuzz: clang's libFuzzer, ASan and UBSan runtimes
fi
if [[ ${1:-} == bench ]]; then
    packages+=(blender python3-numpy)  # make bench: Cycles on the Cornell box (../shared/tools/cycles-anchor)
fi
if [[ ${1:-} == web ]]; then
    packages+=(
        emscripten                     # C++ to WebAssembly (3.1.6), with WebGL 2 and GLFW in JavaScript
        chromium                       # the page's test: headless, WebGL 2 on SwiftShader
        fonttools                      # pyftsubset: the page's fonts, cut to the glyphs it shows
    )
    command -v node > /dev/null || packages+=(nodejs)  # the page's test driver (playwright-core)
    command -v npm > /dev/null || packages+=(npm)
fi

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
if ((${#missing[@]} == 0)); then
    echo "install-deps: all ${#packages[@]} packages present"
else
    echo "install-deps: installing ${missing[*]}"
    $sudo apt-get update -qq
    $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [[ ${1:-} == web ]]; then
    cache="$(cd "$(dirname "$0")/.." && pwd)/.cache"
    # Dear ImGui's sources (libimgui-dev has its headers only): the same version, from Debian.
    if [[ ! -f $cache/imgui/imgui.cpp ]]; then
        if ! apt-get source --print-uris -qq imgui > /dev/null 2>&1; then
            echo "install-deps: adding a deb-src entry for bookworm main (/etc/apt/sources.list.d/shadelab-deb-src.sources)"
            printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' |
                $sudo tee /etc/apt/sources.list.d/shadelab-deb-src.sources > /dev/null
            $sudo apt-get update -qq
        fi
        version=$(dpkg-query -W -f='${source:Version}' libimgui-dev)  # the headers' own version
        work=$(mktemp -d)
        trap 'rm -rf "$work"' EXIT
        if ! (cd "$work" && apt-get source -qq "imgui=$version" > "$work/log.txt" 2>&1); then
            echo "install-deps: apt-get source imgui=$version failed:"; tail -5 "$work/log.txt"; exit 1
        fi
        mkdir -p "$cache"
        rm -rf "$cache/imgui"
        mv "$work"/imgui-*/ "$cache/imgui"
        echo "install-deps: Dear ImGui's source in $cache/imgui"
    fi
    # playwright-core, which drives Chromium in the page's test.
    if [[ ! -f $cache/node/node_modules/playwright-core/package.json ]]; then
        mkdir -p "$cache/node"
        npm install --prefix "$cache/node" --no-audit --no-fund --silent playwright-core@1.66.0
        echo "install-deps: playwright-core in $cache/node"
    fi
fi
