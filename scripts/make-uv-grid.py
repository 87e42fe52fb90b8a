#!/usr/bin/env python3
"""Writes scenes/textures/uv-grid.png: a 256 × 256 texture test image (no dependencies).

8 × 8 cells, each a hue that changes along s (left to right) and a brightness that changes along
t (bottom to top), alternate cells lighter, thin dark lines between them, and an arrow in the
lower-left cell pointing to +s with a bar towards +t: a render shows at once whether a mapping is
upright, mirrored, stretched, and how far mipmapping blurs it.
Usage: scripts/make-uv-grid.py [OUT]
"""
import colorsys
import struct
import sys
import zlib

N, CELLS = 256, 8
C = N // CELLS


def pixel(x, y):  # y counts from the top of the image; t from the bottom
    i, j = x // C, (N - 1 - y) // C
    u, v = x % C, (N - 1 - y) % C
    if u == 0 or v == 0:
        return (40, 40, 48)
    if i == 0 and j == 0:  # the marker: an arrow along +s and a bar along +t
        if (4 <= v <= 7 and 4 <= u <= 22) or (abs(v - 6) <= 26 - u and 20 <= u <= 27 and 1 <= v <= 11):
            return (250, 250, 250)
        if 4 <= u <= 7 and 4 <= v <= 24:
            return (250, 250, 250)
    h = i / CELLS
    l = 0.30 + 0.45 * j / (CELLS - 1)
    s = 0.55 if (i + j) % 2 else 0.85
    r, g, b = colorsys.hls_to_rgb(h, l, s)
    return (int(255 * r + 0.5), int(255 * g + 0.5), int(255 * b + 0.5))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "scenes/textures/uv-grid.png"
    raw = b"".join(b"\0" + bytes(c for x in range(N) for c in pixel(x, y)) for y in range(N))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", N, N, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(out, "wb") as f:
        f.write(png)


if __name__ == "__main__":
    main()
