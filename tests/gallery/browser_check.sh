#!/usr/bin/env bash
# Loads the gallery's index.html from a local file in headless Chromium and checks that every
# image on the page decoded (the page's own script counts them into <body data-decoded>), that
# the page wrote nothing to the console (no errors, no warnings), and that its Korean is there.
# Skips (exit 77) when Chromium is absent, unless SHADELAB_REQUIRE_BROWSER is set.
# Usage: browser_check.sh SHADELAB_BINARY SOURCE_DIR
set -euo pipefail
shadelab=$1
source_dir=$2
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z $browser ]]; then
    if [[ -n ${SHADELAB_REQUIRE_BROWSER:-} ]]; then
        echo "SHADELAB_REQUIRE_BROWSER is set but no chromium is installed"; exit 1
    fi
    echo "chromium not installed: skipping the browser check"; exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$shadelab" gallery -o "$work/gallery" --scenes "$source_dir/scenes/gallery" 2>/dev/null
expected=$(grep -o '<img ' "$work/gallery/index.html" | wc -l)
dom=$("$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
      --disable-background-networking --disable-component-update --disable-sync \
      --user-data-dir="$work/profile" --virtual-time-budget=10000 --enable-logging=stderr --v=0 --dump-dom \
      "file://$work/gallery/index.html" 2>"$work/console.txt")
decoded=$(grep -o 'data-decoded="[0-9]*/[0-9]*"' <<<"$dom" | head -1 | sed 's/.*="\(.*\)"/\1/')
echo "images decoded: ${decoded:-none} (the page has $expected)"
console=$(grep -c 'CONSOLE' "$work/console.txt" || true)
echo "console messages: $console"
grep 'CONSOLE' "$work/console.txt" | head -5 || true
korean=$(grep -c '그림 10-42' <<<"$dom" || true)
echo "Korean headings found: $korean"
[[ $decoded == "$expected/$expected" ]] && [[ $expected -gt 30 ]] && [[ $console == 0 ]] && [[ $korean -gt 0 ]] &&
    echo "1 passed, 0 failed" && exit 0
echo "0 passed, 1 failed"
exit 1
