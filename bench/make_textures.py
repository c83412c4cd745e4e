#!/usr/bin/env python3
"""Writes the textured benchmark's two maps (Python's standard library only):
bricks.png, a 512x512 sRGB colour map of bricks and mortar, and
bricks_normal.png, the matching tangent-space normal map (glTF convention:
+x right, +y up the image, +z out), bricks bevelled toward their mortar."""
import math
import os
import random
import struct
import zlib

SIZE = 512
BRICK_W, BRICK_H, MORTAR = 128, 64, 6
BEVEL = 10.0


def write_png(path, rows):
    raw = b"".join(b"\x00" + bytes(row) for row in rows)
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def height(x, y):
    """Brick height in [0, 1]: 0 in the mortar, rising over BEVEL pixels."""
    row = y // BRICK_H
    bx = (x + (BRICK_W // 2 if row % 2 else 0)) % BRICK_W
    by = y % BRICK_H
    d = min(bx, BRICK_W - 1 - bx, by, BRICK_H - 1 - by) - MORTAR / 2
    return max(0.0, min(1.0, d / BEVEL))


def main():
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "textures")
    os.makedirs(here, exist_ok=True)
    rng = random.Random(7)
    tint = {}
    colour, normal = [], []
    for y in range(SIZE):
        crow, nrow = [], []
        for x in range(SIZE):
            h = height(x, y)
            row = y // BRICK_H
            key = (row, (x + (BRICK_W // 2 if row % 2 else 0)) // BRICK_W % (SIZE // BRICK_W))
            if key not in tint:
                tint[key] = rng.uniform(0.8, 1.15)
            if h > 0:
                k = tint[key] * (0.95 + 0.05 * math.sin(x * 0.31) * math.sin(y * 0.53))
                c = (178 * k, 74 * k, 52 * k)
            else:
                g = 165 + 10 * math.sin(x * 0.7 + y * 0.4)
                c = (g, g, g * 0.95)
            crow += [max(0, min(255, int(v))) for v in c]
            # Slopes by central differences (wrapping: the map tiles); image y runs down.
            dx = (height((x + 1) % SIZE, y) - height((x - 1) % SIZE, y)) / 2
            dy = (height(x, (y - 1) % SIZE) - height(x, (y + 1) % SIZE)) / 2
            n = (-dx * 4, -dy * 4, 1.0)
            length = math.sqrt(sum(v * v for v in n))
            nrow += [int(round((v / length * 0.5 + 0.5) * 255)) for v in n]
        colour.append(crow)
        normal.append(nrow)
    write_png(os.path.join(here, "bricks.png"), colour)
    write_png(os.path.join(here, "bricks_normal.png"), normal)


if __name__ == "__main__":
    main()
