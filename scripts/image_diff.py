#!/usr/bin/env python3
"""Largest per-channel difference between the PNGs of two folders.

  scripts/image_diff.py BEFORE_DIR AFTER_DIR

Compares every PNG of BEFORE_DIR with the one of the same name in
AFTER_DIR, pixel by pixel, and prints each file's largest difference (in
1/255 steps) and the number of channels that differ, then the largest over
all. Standard library only: 8-bit RGB/RGBA/grey PNGs, non-interlaced, as
illum writes them (PNG 1.2, sections 4 and 6: zlib stream, per-row filters).
"""
import os
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat = 8, b""
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and interlace == 0, path
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    raw = zlib.decompress(idat)
    stride = w * channels
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:  # Paeth
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, b"".join(rows)


def main():
    before, after = sys.argv[1], sys.argv[2]
    worst = 0
    for name in sorted(os.listdir(before)):
        if not name.endswith(".png"):
            continue
        w0, h0, a = read_png(os.path.join(before, name))
        w1, h1, b = read_png(os.path.join(after, name))
        if (w0, h0) != (w1, h1) or len(a) != len(b):
            print(f"{name}: sizes differ")
            worst = 255
            continue
        diffs = [abs(x - y) for x, y in zip(a, b) if x != y]
        largest = max(diffs, default=0)
        worst = max(worst, largest)
        print(f"{name}: max {largest}, {len(diffs)} channels differ")
    print(f"largest difference: {worst}/255")


if __name__ == "__main__":
    main()
