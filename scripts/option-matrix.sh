#!/usr/bin/env bash
# The build options' matrix (docs/building.md): every combination of SHADELAB_WITH_GL,
# _BUILD_CLI, _BUILD_GALLERY, _BUILD_VIEWER and _BUILD_TESTS configures, and makes the targets
# it names and no others; then one of them, GL off with the tools and tests on (and without the
# SIMD kernels, to build in minutes), is built and its tests run.
# The package's tests are left out of that run (make test runs them).
# Usage: scripts/option-matrix.sh [WORK_DIR]      (make test-options)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-$src/build-options}
jobs=$(nproc 2> /dev/null || echo 2)
mkdir -p "$work"
fail=0
n=0
has() { grep -qE "^\.\.\. $2( |$)" "$1"; }
for mask in $(seq 0 31); do
    gl=$(( mask & 1 ? 1 : 0 )); cli=$(( mask & 2 ? 1 : 0 )); gallery=$(( mask & 4 ? 1 : 0 ))
    viewer=$(( mask & 8 ? 1 : 0 )); tests=$(( mask & 16 ? 1 : 0 ))
    dir=$work/configure
    rm -rf "$dir"
    if ! cmake -S "$src" -B "$dir" -DSHADELAB_WITH_GL=$gl -DSHADELAB_BUILD_CLI=$cli -DSHADELAB_BUILD_GALLERY=$gallery \
           -DSHADELAB_BUILD_VIEWER=$viewer -DSHADELAB_BUILD_TESTS=$tests > "$work/log.txt" 2>&1; then
        echo "GL=$gl CLI=$cli GALLERY=$gallery VIEWER=$viewer TESTS=$tests: does not configure"; tail -5 "$work/log.txt"; fail=1; continue
    fi
    cmake --build "$dir" --target help > "$work/targets.txt"  # (the Makefile generator's list: "... NAME")
    bad=0
    expect() {  # expect NAME WANTED
        local got=0
        has "$work/targets.txt" "$1" && got=1
        if [[ $got != "$2" ]]; then
            echo "GL=$gl CLI=$cli GALLERY=$gallery VIEWER=$viewer TESTS=$tests: target $1 $([[ $got == 1 ]] && echo present || echo missing)"
            fail=1
            bad=1
        fi
    }
    expect shadelab_core 1
    expect shadelab $cli
    expect shadelab_gallery $gallery
    expect shadelab-view $(( viewer && gl ))
    expect unit_tests $tests
    expect gl_tests $(( tests && gl ))
    expect cli_tests $(( tests && cli ))
    expect gallery_tests $(( tests && cli && gallery ))
    expect view_tests $(( tests && cli && viewer && gl ))
    expect web_tests $(( tests && cli ))
    if [[ $bad == 0 ]]; then n=$((n + 1)); fi
done
rm -rf "$work/configure"
echo "option matrix: $n of 32 combinations configure with the targets they name"
# One combination built and tested: the one whose tests did not link before (GL off).
dir=$work/gl-off
cmake -S "$src" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DSHADELAB_WITH_GL=OFF -DSHADELAB_WITH_HIGHWAY=OFF -DSHADELAB_WITH_TBB=ON \
      -DSHADELAB_WITH_EMBREE=ON -DSHADELAB_BUILD_CLI=ON -DSHADELAB_BUILD_GALLERY=ON -DSHADELAB_BUILD_TESTS=ON \
      -DSHADELAB_BUILD_SHARED=OFF > /dev/null
cmake --build "$dir" -j "$jobs" > "$work/build.txt" 2>&1 || { tail -30 "$work/build.txt"; exit 1; }
ctest --test-dir "$dir" -j "$jobs" --output-on-failure -LE package > "$work/test.txt" 2>&1 || { grep -E "Failed|\*\*\*" "$work/test.txt" | head -30; exit 1; }
grep -E "tests passed|tests failed" "$work/test.txt" || true
exit $fail
