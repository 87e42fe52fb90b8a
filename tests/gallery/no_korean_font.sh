#!/usr/bin/env bash
# The gallery on a machine without a font that has Hangul (fontconfig shown DejaVu alone): drawn
# by default, the Korean images and page are left out with a warning and the English written;
# asked for (--language ko), it fails (exit 1) saying which font to install, and writes no image.
# Usage: no_korean_font.sh SHADELAB_BINARY SOURCE_DIR
set -euo pipefail
shadelab=$1
source_dir=$2
dejavu=$(fc-list -f '%{file}\n' 'DejaVu Sans' | head -1)
if [[ -z $dejavu ]]; then echo "DejaVu Sans not installed: skipping"; exit 77; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/fonts.conf" <<CONF
<?xml version="1.0"?>
<!DOCTYPE fontconfig SYSTEM "fonts.dtd">
<fontconfig><dir>$(dirname "$dejavu")</dir><cachedir>$work/cache</cachedir></fontconfig>
CONF
export FONTCONFIG_FILE=$work/fonts.conf
failed=0
out=$("$shadelab" gallery -o "$work/default" --scenes "$source_dir/scenes/gallery" --only 10-42 --language en 2>&1) || true
[[ -f $work/default/fig10-42.png ]] || { echo "--language en wrote no fig10-42.png without a Korean font: $out"; failed=1; }
if out=$("$shadelab" gallery -o "$work/both" --scenes "$source_dir/scenes/gallery" --only 10-42 2>&1); then
    grep -q "warning: no installed font has Hangul" <<<"$out" || { echo "no warning: $out"; failed=1; }
    [[ -f $work/both/fig10-42.png && ! -e $work/both/fig10-42.ko.png && ! -e $work/both/index.en.html ]] ||
        { echo "the default run's files: $(ls "$work/both")"; failed=1; }
    grep -q '<html lang="en">' "$work/both/index.html" || { echo "index.html is not English"; failed=1; }
else
    echo "the default run failed without a Korean font: $out"; failed=1
fi
if out=$("$shadelab" gallery -o "$work/ko" --scenes "$source_dir/scenes/gallery" --only 10-42 --language ko 2>&1); then
    echo "--language ko succeeded without a Korean font"; failed=1
else
    code=$?
    [[ $code == 1 ]] || { echo "--language ko: exit $code, expected 1"; failed=1; }
    grep -q "fonts-noto-cjk" <<<"$out" || { echo "the error names no font to install: $out"; failed=1; }
    [[ ! -e $work/ko/fig10-42.ko.png ]] || { echo "an image was written"; failed=1; }
fi
if [[ $failed == 0 ]]; then echo "1 passed, 0 failed"; else echo "0 passed, 1 failed"; fi
exit $failed
