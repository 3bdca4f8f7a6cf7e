#!/usr/bin/env python3
"""The temporal benchmark's test shot and its figures (scripts/temporal_bench.sh runs both).

  temporal_shot.py make DIR          writes DIR/shot.NNNN.pfm (frames 1..150, 256x144, 24 fps) and
                                     DIR/shot.csv (per frame: lighting gain, reference patch luminance)
  temporal_shot.py figures DIR ...   reads the exposures of each method (NAME=FILE, one exposure in
                                     stops per line, frame order) and prints the figures table

The shot (numpy only; seeded, so every run writes the same frames):
  frames   1-60   a static scene: a log-normal texture (the room), 5 % per-frame multiplicative
                  noise on every pixel, and a bright disc (a light, 16-64x the room, radius 24 px)
                  that blinks at random and moves across the frame: the per-frame log-average
                  jumps by up to about +-0.3 stops while the room's lighting does not change
  frames  61-120  the same, while the room's lighting ramps up two stops (2.5 s at 24 fps)
  frames 121-150  a cut to another room four stops darker than the ramp's end, same noise and light
A 12x12 px grey patch in the corner (no noise, not lit by the disc) has luminance 0.18 x the
lighting gain: a method's applied scale is recovered from its output there.
"""
import csv
import math
import os
import sys

import numpy as np

W, H, FRAMES, FPS = 256, 144, 150, 24
RAMP = (61, 120)   # frames of the two-stop ramp (inclusive)
CUT = 121          # the cut frame
PATCH = (slice(4, 16), slice(4, 16))  # rows, columns of the reference patch
STATIC = (5, 60)   # frames whose lighting is constant (for the flicker figure)


def write_pfm(path, rgb):
    """Little-endian colour PFM, bottom row first (the PFM convention)."""
    h, w, _ = rgb.shape
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        f.write(np.ascontiguousarray(rgb[::-1], dtype="<f4").tobytes())


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        c = 3 if kind == b"PF" else 1
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    return data.reshape(h, w, c)[::-1]


def gain(frame):
    """The room's lighting: 1, a two-stop ramp, then the cut four stops below the ramp's end."""
    if frame < RAMP[0]:
        return 1.0
    if frame <= RAMP[1]:
        return 2.0 ** (2.0 * (frame - RAMP[0] + 1) / (RAMP[1] - RAMP[0] + 1))
    return 4.0 / 16.0


def make(out):
    os.makedirs(out, exist_ok=True)
    rng = np.random.default_rng(18)
    yy, xx = np.mgrid[0:H, 0:W]
    rooms = []
    for seed in (1, 2):
        r = np.random.default_rng(seed)
        tex = np.exp(r.normal(0.0, 0.8, (H // 8, W // 8)))
        tex = np.kron(tex, np.ones((8, 8)))  # 8x8 px tiles
        tint = r.uniform(0.8, 1.2, 3)
        rooms.append(0.18 * tex[..., None] * tint / np.exp(0.0))
    rows = []
    for frame in range(1, FRAMES + 1):
        g = gain(frame)
        room = rooms[0 if frame < CUT else 1] * g
        noise = 1.0 + 0.05 * rng.standard_normal((H, W, 1))
        img = room * noise
        # The light: blinks (off, or 16x..64x the room's mean), moves across the frame
        on = rng.random() < 0.5
        if on:
            level = 0.18 * g * 2.0 ** rng.uniform(4.0, 6.0)
            cx = 40 + (frame * 3) % (W - 80)
            cy = 72 + 30 * math.sin(frame / 7.0)
            disc = (xx - cx) ** 2 + (yy - cy) ** 2 <= 24 ** 2
            img[disc] = level
        img[PATCH] = 0.18 * g
        write_pfm(os.path.join(out, "shot.%04d.pfm" % frame), img.astype(np.float32))
        rows.append((frame, g, 0.18 * g, int(on)))
    with open(os.path.join(out, "shot.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["frame", "gain", "patch_luminance", "light_on"])
        w.writerows(rows)


def patch_exposure(pfm, patch_luminance):
    """A Reinhard-family output's applied exposure, log2(s), from the patch: Ld = L / (1 + L)
    (the patch is far below any burn-out white: the white term changes Ld by < 1e-4 here)."""
    ld = float(np.mean(read_pfm(pfm)[PATCH][..., :3]))
    return math.log2(ld / (1.0 - ld) / patch_luminance)


def settle(e, ref, cut, tol=0.1):
    """Frames from the cut (1: the cut frame itself) until the exposure is within tol stops of
    the new shot's level `ref` and stays there to the end of the shot; None if it never does."""
    inside = np.abs(e[cut - 1:] - ref) < tol
    for k in range(len(inside)):
        if np.all(inside[k:]):
            return k + 1
    return None


def figures(args):
    methods = []
    for a in args:
        name, path = a.split("=", 1)
        methods.append((name, np.loadtxt(path)))
    per_frame = methods[0][1]
    s0, s1 = STATIC
    ramp_slope = -2.0 / (RAMP[1] - RAMP[0] + 1)  # stops per frame of the per-frame exposure
    base = None
    print("| method | flicker (std. dev. of the frame-to-frame change, stops) | vs per-frame | ramp lag (frames) "
          "| frames to settle after the cut (within 0.1 stops of the new level, to the end) |")
    print("|---|---|---|---|---|")
    for name, e in methods:
        flicker = float(np.std(np.diff(e[s0 - 1:s1])))
        base = base or flicker
        # Lag: how far behind the per-frame exposure the method runs in the ramp
        lo, hi = RAMP[0] + 20, RAMP[1] - 15  # the steady part of the ramp (frames 81-105)
        # (less the method's own offset from the per-frame exposure on the static frames)
        offset = float(np.mean(e[s0 - 1:s1] - per_frame[s0 - 1:s1]))
        lag = (float(np.mean(e[lo - 1:hi] - per_frame[lo - 1:hi])) - offset) / -ramp_slope
        # The new shot's level: the mean per-frame exposure after the cut, with the method's offset
        st = settle(e, float(np.mean(per_frame[CUT - 1:])) + offset, CUT)
        print("| %s | %.4f | %.3f | %+.1f (%.2f s) | %s |" % (name, flicker, flicker / base, lag, lag / FPS,
                                                              "%d" % st if st else "> %d" % (FRAMES - CUT + 1)))


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "make":
        make(sys.argv[2])
    elif len(sys.argv) >= 3 and sys.argv[1] == "patch":
        # patch CSV OUT_PATTERN [FIRST]: the applied exposure of each frame's output, one per line
        # (FIRST: the output number of frame 1; pfsout numbers from 0)
        rows = list(csv.DictReader(open(sys.argv[2])))
        first = int(sys.argv[4]) if len(sys.argv) > 4 else 1
        for r in rows:
            out = sys.argv[3] % (int(r["frame"]) - 1 + first)
            print("%.9f" % patch_exposure(out, float(r["patch_luminance"])))
    elif len(sys.argv) >= 3 and sys.argv[1] == "figures":
        figures(sys.argv[2:])
    else:
        sys.exit(__doc__)
