#!/usr/bin/env python3
"""Share of pixels that differ between two PNG screenshots inside a region.

usage: png_region_diff.py A.png B.png X0,Y0,X1,Y1 [X0,Y0,X1,Y1 ...]
The region is the bounding box of the boxes given (CSS pixels = image pixels at a device
pixel ratio of 1), clamped to the image. A pixel differs when a colour channel differs by
more than 24 of 255. Prints the share [0, 1]. Decodes 8-bit RGB/RGBA, non-interlaced PNGs
(what Chromium writes) with the standard library only.
"""
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                sys.exit(f"{path}: only 8-bit RGB/RGBA non-interlaced PNGs are read")
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, bpp, rows


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    wa, ha, ba, A = read_png(sys.argv[1])
    wb, hb, bb, B = read_png(sys.argv[2])
    if (wa, ha) != (wb, hb):
        sys.exit("the screenshots differ in size")
    boxes = [[int(v) for v in s.split(",")] for s in sys.argv[3:]]
    x0 = max(0, min(b[0] for b in boxes))
    y0 = max(0, min(b[1] for b in boxes))
    x1 = min(wa - 1, max(b[2] for b in boxes))
    y1 = min(ha - 1, max(b[3] for b in boxes))
    if x1 < x0 or y1 < y0:
        sys.exit("the region lies outside the image")
    differ = total = 0
    for y in range(y0, y1 + 1):
        ra, rb = A[y], B[y]
        for x in range(x0, x1 + 1):
            pa, pb = ra[x * ba:x * ba + 3], rb[x * bb:x * bb + 3]
            total += 1
            differ += any(abs(pa[k] - pb[k]) > 24 for k in range(3))
    print(f"{differ / total:.4f}")


main()
