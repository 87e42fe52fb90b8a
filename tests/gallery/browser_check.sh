#!/usr/bin/env bash
# Loads each of the gallery's pages (index.html, Korean; index.en.html, English) from a local
# file in headless Chromium and checks that every image on it decoded (the page's own script
# counts them into <body data-decoded>), that the page wrote nothing to the console (no errors,
# no warnings), and that it is in its language: the Korean page's headings Korean, the English
# page's English with no Korean in its text but the name of the other page's language.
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
passed=0 failed=0
# page, a heading it must show, and what must not be in its text (a grep -P pattern)
for spec in "index.html|그림 10-42|Figure 10-42" "index.en.html|Figure 10-42|[\x{AC00}-\x{D7A3}]"; do
    IFS='|' read -r page heading absent <<<"$spec"
    expected=$(grep -o '<img ' "$work/gallery/$page" | wc -l)
    dom=$("$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
          --disable-background-networking --disable-component-update --disable-sync \
          --user-data-dir="$work/profile-$page" --virtual-time-budget=10000 --enable-logging=stderr --v=0 --dump-dom \
          "file://$work/gallery/$page" 2>"$work/console-$page.txt")
    decoded=$(grep -o 'data-decoded="[0-9]*/[0-9]*"' <<<"$dom" | head -1 | sed 's/.*="\(.*\)"/\1/')
    echo "$page: images decoded: ${decoded:-none} (the page has $expected)"
    console=$(grep -c 'CONSOLE' "$work/console-$page.txt" || true)
    echo "$page: console messages: $console"
    grep 'CONSOLE' "$work/console-$page.txt" | head -5 || true
    found=$(grep -c "$heading" <<<"$dom" || true)
    echo "$page: \"$heading\" found: $found"
    # The page's text (its markup and the other language's name left out).
    text=$(sed -e 's/<[^>]*>//g' -e 's/한국어//g' <<<"$dom")
    stray=$(grep -cP "$absent" <<<"$text" || true)
    echo "$page: lines with \"$absent\": $stray"
    if [[ $decoded == "$expected/$expected" ]] && [[ $expected -gt 30 ]] && [[ $console == 0 ]] && [[ $found -gt 0 ]] && [[ $stray == 0 ]]; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
    fi
done
echo "$passed passed, $failed failed"
[[ $failed == 0 ]]
