#!/usr/bin/env python3
"""PFM helpers of tests/consumer/run.sh (standard library only).
pfm.py synthetic OUT.pfm      an HDR test image: luminance 1e-3 .. 1e3 (6 decades) in x,
                              hue and saturation in y (every value positive, Rec.709)
pfm.py compare A B T          exit 1 unless every channel differs by at most T (absolute);
                              A and B are PFM, or any image oiiotool reads (EXR)
pfm.py convert IN OUT.pfm     RGB of an image oiiotool reads, as PFM (this OIIO writes no PFM)
"""
import math
import re
import struct
import subprocess
import sys


def read_oiio(path):
    """RGB floats, rows top to bottom, through `oiiotool --dumpdata` (9 significant digits)."""
    out = subprocess.run(["oiiotool", "--dumpdata", path], check=True, capture_output=True, text=True).stdout
    m = re.search(r":\s+(\d+) x\s+(\d+), (\d+) channel", out)
    w, h, nc = map(int, m.groups())
    vals = []
    for line in out.splitlines():
        if line.lstrip().startswith("Pixel ("):
            vals += [float(v) for v in line.split(":", 1)[1].split()[:3]]
    if len(vals) != w * h * 3 or nc < 3:
        sys.exit(f"FAIL: {path}: expected {w}x{h} RGB from oiiotool --dumpdata")
    return w, h, vals


def read(path):
    if not path.endswith(".pfm"):
        return read_oiio(path)
    with open(path, "rb") as f:
        magic = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        if magic != b"PF" or scale >= 0:
            sys.exit(f"FAIL: {path}: not a little-endian RGB PFM")
        data = f.read()
    vals = struct.unpack(f"<{w * h * 3}f", data[: w * h * 12])
    rows = [vals[(h - 1 - y) * 3 * w:(h - y) * 3 * w] for y in range(h)]  # PFM: bottom to top
    return w, h, [v for r in rows for v in r]


def write(path, w, h, rows):  # rows top to bottom, each a list of 3w floats
    with open(path, "wb") as f:
        f.write(f"PF\n{w} {h}\n-1.0\n".encode())
        for row in reversed(rows):
            f.write(struct.pack(f"<{3 * w}f", *row))


def synthetic(path, w=96, h=40):
    rows = []
    for y in range(h):
        hue = 2 * math.pi * y / h
        sat = 0.8 * (y % 5) / 4
        row = []
        for x in range(w):
            lum = 10 ** (-3 + 6 * x / (w - 1))
            c = [1 + sat * math.cos(hue + k * 2 * math.pi / 3) for k in range(3)]
            y_c = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
            row += [lum * v / y_c for v in c]
        rows.append(row)
    write(path, w, h, rows)


def compare(a, b, tol):
    wa, ha, va = read(a)
    wb, hb, vb = read(b)
    if (wa, ha) != (wb, hb):
        sys.exit(f"FAIL: {a} is {wa}x{ha}, {b} is {wb}x{hb}")
    worst = max(abs(x - y) if (x == x and y == y) else math.inf for x, y in zip(va, vb))
    print(f"{a.rsplit('/', 1)[-1]} vs {b.rsplit('/', 1)[-1]}: max |diff| {worst:.3g} (tolerance {tol})")
    if not worst <= tol:
        sys.exit("FAIL")


if __name__ == "__main__":
    if sys.argv[1] == "synthetic":
        synthetic(sys.argv[2])
    elif sys.argv[1] == "convert":
        w, h, v = read(sys.argv[2])
        write(sys.argv[3], w, h, [v[y * 3 * w:(y + 1) * 3 * w] for y in range(h)])
    elif sys.argv[1] == "compare":
        compare(sys.argv[2], sys.argv[3], float(sys.argv[4]))
    else:
        sys.exit(__doc__)
