#!/usr/bin/env python3
"""Writes docs/images/animate_strip.png: six frames of `irad animate` on
builtin:animated-cornell-box side by side (t = 0.5, 1.25, 2, 2.75, 3.5 s and 4 s), each the
superposition of the last H = l_max frames at 24 fps, M = 32 paths per frame, 192 x 192.
Standard library only (the PNGs irad writes are read and the strip written with zlib).

    python3 docs/images/make_animate_strip.py [build/bin/irad]
"""
import struct
import subprocess
import sys
import tempfile
import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent
FPS, SIZE, GAP = 24, 192, 4
FRAMES = [12, 30, 48, 66, 84, 96]  # t = k / 24 s


def read_png(path):
    """8-bit RGB or RGBA, non-interlaced (what stb_image_write gives): rows of RGB bytes."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, (path, header)
    bpp = 3 if colour == 2 else 4
    raw, stride, rows, prev = zlib.decompress(idat), width * bpp, [], bytearray(width * bpp)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line[x * bpp + k] for x in range(width) for k in range(3)))
        prev = line
    return width, height, rows


def write_png(path, width, height, rows):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b"".join(b"\0" + row for row in rows)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
                     chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main():
    irad = sys.argv[1] if len(sys.argv) > 1 else "build/bin/irad"
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([irad, "animate", "builtin:animated-cornell-box", "--width", str(SIZE), "--height", str(SIZE),
                        "--paths-per-frame", "32", "--fps", str(FPS), "--frames", str(FRAMES[-1] + 1),
                        "-o", tmp + "/f_%04d.exr", "--png", tmp + "/f_%04d.png"], check=True)
        tiles = [read_png(Path(tmp) / ("f_%04d.png" % k)) for k in FRAMES]
    width = len(tiles) * SIZE + (len(tiles) - 1) * GAP
    gap = b"\xff" * (3 * GAP)
    rows = [gap.join(tile[2][y] for tile in tiles) for y in range(SIZE)]
    write_png(HERE / "animate_strip.png", width, SIZE, rows)
    print("wrote", HERE / "animate_strip.png", "frames", FRAMES, "at", FPS, "fps")


if __name__ == "__main__":
    main()
