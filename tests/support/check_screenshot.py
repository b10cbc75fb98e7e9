"""A screenshot is not blank: decodes the PNG (8-bit grey, RGB or RGBA, non-interlaced) with the
standard library and counts the pixels that differ from the most common colour (the page's
background): at least 2 % of them must.

    check_screenshot.py shot.png
"""
import struct
import sys
import zlib
from collections import Counter


def pixels(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"check_screenshot: {path} is not a PNG file")
    pos, idat, head = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            head = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, colour, _, _, interlace = head
    if depth != 8 or interlace or colour not in (0, 2, 6):
        raise SystemExit(f"check_screenshot: unsupported PNG (depth {depth}, colour type {colour}, interlace {interlace})")
    bpp = {0: 1, 2: 3, 6: 4}[colour]
    raw, stride = zlib.decompress(idat), w * bpp
    prev, rows, at = bytearray(stride), [], 0
    for _ in range(h):
        f, line = raw[at], bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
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
        rows.append(bytes(line))
        prev = line
    return w, h, [r[i:i + bpp] for r in rows for i in range(0, stride, bpp)]


w, h, px = pixels(sys.argv[1])
background, count = Counter(px).most_common(1)[0]
share = 1.0 - count / len(px)
if share < 0.02:
    raise SystemExit(f"check_screenshot: {sys.argv[1]} ({w} x {h}) is blank: {share:.1%} of its pixels differ from the background")
print(f"check_screenshot: ok ({w} x {h}, {share:.1%} of the pixels drawn)")
