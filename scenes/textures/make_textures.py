#!/usr/bin/env python3
"""Writes the scenes' textures (standard library only): `python3 make_textures.py`.

checker.png  256×256 RGB, an 8×8 board of 32-texel cells, codes 0 and 255: the notes' aliasing
             test (a minified board must read linear 0.5, sRGB code 188).
globe.png    256×128 RGB, equirectangular: hue along u (longitude), value along v, dark grid
             lines every 1/16 in u and 1/8 in v; row 0 is the +y pole.
"""
import colorsys
import struct
import zlib


def write_png(path, width, height, rows):
    raw = b"".join(b"\x00" + bytes(row) for row in rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def checker():
    rows = []
    for y in range(256):
        row = []
        for x in range(256):
            v = 255 if (x // 32 + y // 32) % 2 else 0
            row += [v, v, v]
        rows.append(row)
    write_png("checker.png", 256, 256, rows)


def globe():
    w, h = 256, 128
    rows = []
    for y in range(h):
        row = []
        for x in range(w):
            u, v = (x + 0.5) / w, (y + 0.5) / h
            r, g, b = colorsys.hsv_to_rgb(u, 0.75, 0.35 + 0.6 * (1 - abs(2 * v - 1)))
            if x % (w // 16) == 0 or y % (h // 8) == 0:
                r, g, b = r * 0.2, g * 0.2, b * 0.2
            row += [round(255 * c) for c in (r, g, b)]
        rows.append(row)
    write_png("globe.png", w, h, rows)


if __name__ == "__main__":
    checker()
    globe()
