#!/usr/bin/env bash
# Installs the Debian packages shadelab needs to build and test. Idempotent: packages that
# are already installed are skipped, and nothing is done when all of them are present.
# Usage: scripts/install-deps.sh        (as root, or with sudo available)
#        scripts/install-deps.sh fuzz   also clang and its libFuzzer runtime (make fuzz)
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
)

if [[ ${1:-} == fuzz ]]; then
    packages+=(clang libclang-rt-dev)  # make fuzz: clang's libFuzzer, ASan and UBSan runtimes
fi

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
    echo "install-deps: all ${#packages[@]} packages present"
    exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
