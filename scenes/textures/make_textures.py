#!/usr/bin/env python3
"""Writes the scenes' textures (standard library only): `python3 make_textures.py`.

checker.png  256×256 RGB, an 8×8 board of 32-texel cells, codes 0 and 255: the notes' aliasing
             test (a minified board must read linear 0.5, sRGB code 188).
globe.png    256×128 RGB, equirectangular: hue along u (longitude), value along v, dark grid
             lines every 1/16 in u and 1/8 in v; row 0 is the +y pole.
bumps_normal.png  128×128 RGB, a tangent-space normal map of a 4×4 grid of round bumps
             (height h = cos² of the distance to a cell's centre inside radius 0.4 of a cell,
             0.35 cells high): n = normalize(−∂h/∂x, −∂h/∂y_up, 1), encoded (n + 1)/2, green up
             the image as glTF's maps are.
bumps_height.png  128×128 RGB, the bumps' height itself (grey, 1 at a bump's top): the same
             relief as a bump map.
bumps_ao.png 128×128 RGB, the bumps' ambient occlusion in R: 1 on a bump's top, down to 0.45
             at its foot and 0.7 on the flat between them.
leaf.png     128×128 RGBA, a leaf for an alpha cut-out: opaque (alpha 255) inside its outline,
             |x| < 0.42·(1 − y²)^0.7 about the vertical midrib plus a short stalk, transparent
             (alpha 0) outside; green, darker along the midrib and six veins.
worn_mr.png  128×128 RGB, glTF's metallic-roughness packing: roughness in G (vertical stripes,
             0.15 to 0.85), metallic in B (1 on the left half, 0 on the right).
"""
import math
import colorsys
import struct
import zlib


def write_png(path, width, height, rows, alpha=False):
    raw = b"".join(b"\x00" + bytes(row) for row in rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", width, height, 8, 6 if alpha else 2, 0, 0, 0)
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


def bump_height(x, y, n):
    """The bumps' height at texel (x, y) of an n×n map, in cells."""
    cell = n / 4
    cx, cy = (x % cell) / cell - 0.5, (y % cell) / cell - 0.5
    r = math.hypot(cx, cy) / 0.4
    return 0.35 * math.cos(0.5 * math.pi * r) ** 2 if r < 1 else 0.0


def bumps():
    n = 128
    normal_rows, height_rows, ao_rows = [], [], []
    for y in range(n):
        normal_row, height_row, ao_row = [], [], []
        for x in range(n):
            # Central differences in cells per cell (a cell is n/4 texels).
            step = 4 / n
            dx = (bump_height(x + 0.5, y, n) - bump_height(x - 0.5, y, n)) / step
            dy_down = (bump_height(x, y + 0.5, n) - bump_height(x, y - 0.5, n)) / step
            nx, ny, nz = -dx, dy_down, 1.0  # y up the image: -dh/dy_up = +dh/dy_down
            length = math.sqrt(nx * nx + ny * ny + nz * nz)
            normal_row += [round(255 * (c / length + 1) / 2) for c in (nx, ny, nz)]
            h = bump_height(x, y, n) / 0.35
            height_row += [round(255 * h)] * 3
            foot = h > 0 or bump_height(x + 3, y, n) > 0 or bump_height(x - 3, y, n) > 0
            ao = 0.45 + 0.55 * h if foot else 0.7
            ao_row += [round(255 * ao), 0, 0]
        normal_rows.append(normal_row)
        height_rows.append(height_row)
        ao_rows.append(ao_row)
    write_png("bumps_normal.png", n, n, normal_rows)
    write_png("bumps_height.png", n, n, height_rows)
    write_png("bumps_ao.png", n, n, ao_rows)


def worn():
    n = 128
    rows = []
    for y in range(n):
        row = []
        for x in range(n):
            roughness = 0.15 + 0.7 * ((x // 16) % 8) / 7
            metallic = 1.0 if x < n // 2 else 0.0
            row += [0, round(255 * roughness), round(255 * metallic)]
        rows.append(row)
    write_png("worn_mr.png", n, n, rows)


def leaf():
    n = 128
    rows = []
    for j in range(n):
        row = []
        for i in range(n):
            x, y = 2 * (i + 0.5) / n - 1, 2 * (j + 0.5) / n - 1
            blade = y < 0.85 and abs(x) < 0.42 * max(0.0, 1 - ((y + 0.1) / 0.95) ** 2) ** 0.7
            stalk = 0.8 <= y < 0.98 and abs(x) < 0.03
            vein = abs(x) < 0.02 or any(abs(y + 0.7 * abs(x) - k) < 0.02 for k in (-0.5, -0.1, 0.3))
            shade = 0.55 if vein else 1.0
            opaque = blade or stalk
            row += [round(60 * shade), round(150 * shade), round(40 * shade), 255 if opaque else 0]
        rows.append(row)
    write_png("leaf.png", n, n, rows, alpha=True)


if __name__ == "__main__":
    checker()
    globe()
    bumps()
    worn()
    leaf()
