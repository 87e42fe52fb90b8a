#!/usr/bin/env bash
# The .deb on a clean Debian 12: a minimal bookworm root made by mmdebstrap (from Debian's
# mirror), the package installed into it with apt (which fetches its Depends), then, inside it,
# `shadelab gallery`, `shadelab info` and a render through the gl backend (Mesa's llvmpipe).
# Needs root (chroot) and the network to Debian's mirror; skips (77) without either unless
# SHADELAB_REQUIRE_DEB is set.  Usage: clean_debian.sh PACKAGE.deb
set -euo pipefail
if [[ $# -ne 1 || ! -f $1 ]]; then echo "usage: clean_debian.sh PACKAGE.deb"; exit 2; fi
deb=$(realpath "$1")
skip() {
    if [[ -n ${SHADELAB_REQUIRE_DEB:-} ]]; then echo "SHADELAB_REQUIRE_DEB is set but $1"; exit 1; fi
    echo "skipping: $1"; exit 77
}
[[ $(id -u) -eq 0 ]] || skip "chroot needs root"
command -v mmdebstrap > /dev/null || skip "mmdebstrap is not installed"
root=$(mktemp -d)
cleanup() {
    mountpoint -q "$root/proc" && umount "$root/proc"
    rm -rf --one-file-system "$root"
}
trap cleanup EXIT
echo "a clean Debian 12 in $root"
mmdebstrap --variant=apt --quiet bookworm "$root" http://deb.debian.org/debian ||
    skip "mmdebstrap could not make a bookworm root (is Debian's mirror reachable?)"
cp "$deb" "$root/tmp/shadelab.deb"
mount -t proc proc "$root/proc"
chroot "$root" /bin/sh -ec '
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq /tmp/shadelab.deb > /tmp/apt.log 2>&1 || { tail -20 /tmp/apt.log; exit 1; }
    echo "installed: $(dpkg-query -W -f="\${Package} \${Version}" shadelab)"
    cd /tmp
    shadelab gallery -o /tmp/gallery --only 10-29,10-50 2> /tmp/gallery.log || { cat /tmp/gallery.log; exit 1; }
    test -s /tmp/gallery/fig10-50.png && test -s /tmp/gallery/index.html
    shadelab info > /tmp/info.txt
    grep -q "GL renderer" /tmp/info.txt
    shadelab render /usr/share/shadelab/scenes/shading.json -o /tmp/gl.png --backend gl
    test -s /tmp/gl.png
    test -f /usr/share/man/man1/shadelab-render.1
'
echo "1 passed, 0 failed"
