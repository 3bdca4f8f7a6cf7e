#!/usr/bin/env python3
"""Histogram adjustment against its authors' code: ocio-tonemap's ward97 beside Radiance's pcond.

pcond (Ward Larson, Rushmeier & Piatko 1997's own implementation; Radiance, src/px/pcond*.c, not in
Debian) runs on each picture with the same view (VIEW= -vtv -vh 60 -vv V, V matching the aspect) and
the same display (100 cd/m^2, range 100); `pcond -x MAP` writes its curve at its 100 bin centres.
For both ceilings (pcond's default, the linear one, and `-s`, the human one) this compares:
  - the curve: at every bin centre Lw of pcond's map, pcond's display value against ours
    (analyze --json "curves"), display-linear;
  - the picture: pcond's output against `apply --operator ward97 --display linear --gamut none`, RGB,
    each channel clipped to [0, 1] as a display shows it.
The two differ where the paper leaves room (see src/operators/ward97/ward97.h): pcond's point
samples are random (drand48, unseeded), ours a regular grid; its foveal boxes are pfilt's.

usage: pcond_parity.py OCIO_TONEMAP PCOND_BIN_DIR WORK_DIR [IMAGE ...] [--shared DIR] [--check]
  PCOND_BIN_DIR holds pcond and pfilt (pcond runs pfilt to average the foveal boxes); "" takes
  $OTM_PCOND_DIR.
  Without images: the built-in scenes, written by `ocio-tonemap scenes`. --shared DIR adds the
  real photographs of DIR (../shared/hdr/openexr-images) where it exists. Every picture goes to
  both tools as Radiance HDR (oiiotool converts others; 179 lm/W for both).
  --check: exit 1 unless both pick the same mode (histogram or linear scale) but where the
  scene's range is within 1 % of the display's (a borderline that sampling decides), every curve
  is within CURVE_TOL and every picture's mean within MEAN_TOL.
Exit 77 (skipped) when pcond, pfilt or oiiotool is absent.
"""
import glob
import json
import re
import math
import os
import shutil
import subprocess
import sys

CURVE_TOL = 0.03   # display-linear, at any bin centre (sampling differences; see above)
MEAN_TOL = 0.01    # display-linear, mean absolute over the picture's RGB


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def size_of(path):
    out = run(["oiiotool", "--info", path]).stdout
    dims = out.split(":", 1)[1].split(",")[0].split("x")
    return int(dims[0]), int(dims[1])


def our_curve(cli, hdr, ceiling, work):
    """Our display value as a function of Lw (cd/m^2), from analyze --json's adaptive values;
    whether it is the linear scale; and the scene's range over the display's."""
    env = dict(os.environ)
    j = json.loads(run([cli, "analyze", hdr, "--json"], env=env).stdout)
    c = j["curves"]["ward97"]
    if ceiling != "human":
        # analyze resolves at the defaults (human); the linear ceiling through a one-frame stats file
        d = os.path.join(work, "stats_" + os.path.basename(hdr))
        seq = os.path.join(d, "f.1.hdr")
        os.makedirs(d, exist_ok=True)
        shutil.copy(hdr, seq)
        run([cli, "-q", "analyze", os.path.join(d, "f.%d.hdr"), "--frames", "1", "--stats-dir", d,
             "--operator", "ward97", "--ceiling", ceiling])
        a = json.load(open(os.path.join(d, "frame_1.json")))["target"]
    else:
        a = c["adaptive"]
    nits = 179.0  # Radiance pictures: 179 lm/W (as pcond's WHTEFFICACY)
    lwa = nits / (2.0 ** a["scale_stops"])
    lo, hi = a["range_lo_stops"] * math.log(2), a["range_hi_stops"] * math.log(2)
    P, black = a["brightness"], a["black_weight"]
    ld_max, ld_min = 100.0, 1.0

    def value(lw):
        b = math.log(lw / lwa)
        if b <= lo:
            ld = black * ld_min + (ld_min - black * ld_min) * math.exp(b - lo)
        elif b >= hi:
            ld = ld_max
        else:
            x = 100 * (b - lo) / (hi - lo)
            i = min(int(x), 99)
            p = P[i] * (1 - (x - i)) + P[i + 1] * (x - i)
            ld = math.exp(math.log(ld_min) + p * (math.log(ld_max) - math.log(ld_min)))
        return min(max((ld - black * ld_min) / (ld_max - black * ld_min), 0.0), 1.0)

    return value, black == 0, c["explain"]


def mean_abs_diff(a, b):
    # As a display shows them: each channel clipped to [0, 1] (pcond's linear scale leaves lights
    # above display white unbounded, ours caps their luminance at white)
    out = run(["oiiotool", a, "-ch", "R,G,B", "--clamp:min=0:max=1", b, "-ch", "R,G,B", "--clamp:min=0:max=1",
               "--absdiff", "--printstats"]).stdout
    for line in out.splitlines():
        if "Stats Avg" in line:
            vals = [float(v) for v in line.split(":")[1].split()[:3]]
            return sum(vals) / 3.0
    raise RuntimeError("no stats from oiiotool for " + a)


def main(argv):
    check = "--check" in argv
    argv = [a for a in argv if a != "--check"]
    shared = None
    if "--shared" in argv:
        i = argv.index("--shared")
        shared = argv[i + 1]
        del argv[i:i + 2]
    if len(argv) < 4:
        print(__doc__)
        return 2
    cli, bindir, work = argv[1], argv[2] or os.environ.get("OTM_PCOND_DIR", ""), argv[3]
    images = argv[4:]
    pcond = os.path.join(bindir, "pcond")
    if not (os.access(pcond, os.X_OK) and os.access(os.path.join(bindir, "pfilt"), os.X_OK)):
        print("skipped: no pcond and pfilt in " + bindir + " (Radiance; see docs/histogram.md)")
        return 77
    if not shutil.which("oiiotool"):
        print("skipped: no oiiotool")
        return 77
    os.makedirs(work, exist_ok=True)
    if not images:
        run([cli, "-q", "scenes", "-o", work])
        for n in ["sunlit_interior", "overcast", "lights", "night_street"]:
            hdr = os.path.join(work, n + ".hdr")
            run(["oiiotool", os.path.join(work, n + ".exr"), "-ch", "R,G,B", "-o", hdr])
            images.append(hdr)
    if shared and os.path.isdir(shared):
        images += [os.path.join(shared, "ScanLines", n + ".exr") for n in ("Desk", "StillLife", "Tree", "Cannon",
                                                                          "MtTamWest")]
    converted = []
    for img in images:
        if img.endswith(".hdr"):
            converted.append(img)
            continue
        hdr = os.path.join(work, os.path.splitext(os.path.basename(img))[0] + ".hdr")
        run(["oiiotool", img, "-ch", "R,G,B", "-o", hdr])
        converted.append(hdr)
    images = converted
    env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
    ok = True
    print("| picture | ceiling | pcond | ours | curve max diff | picture mean diff |")
    print("|---|---|---|---|---|---|")
    for hdr in images:
        w, h = size_of(hdr)
        vv = 2 * math.degrees(math.atan(math.tan(math.radians(30)) * h / w))
        base = os.path.join(work, os.path.splitext(os.path.basename(hdr))[0])
        with open(hdr, "rb") as f:
            data = f.read()
        first = data.index(b"\n") + 1
        viewed = base + "_view.hdr"
        with open(viewed, "wb") as f:
            f.write(data[:first] + ("VIEW= -vtv -vh 60 -vv %.6f\n" % vv).encode() + data[first:])
        for ceiling, flags in (("linear", []), ("human", ["-s"])):
            mp, out = base + "_" + ceiling + ".map", base + "_" + ceiling + "_pcond.hdr"
            with open(out, "wb") as f:
                subprocess.run([pcond] + flags + ["-x", mp, viewed], stdout=f, check=True, env=env)
            linear = b"EXPOSURE=" in open(out, "rb").read(4096)
            value, our_linear, explain = our_curve(cli, hdr, ceiling, work)
            worst = 0.0
            for line in open(mp):
                lw, ld = (float(v) for v in line.split())
                if linear:
                    # pcond's linear map (putmapping) writes 179/Ldmax k Lw, clamped to [Ldmin, Ldmax]
                    if ld <= 1.0 or ld >= 100.0:
                        continue
                    theirs = ld / 179.0
                else:
                    theirs = (ld - 1.0) / 99.0
                worst = max(worst, abs(value(lw) - theirs))
            ours = base + "_" + ceiling + "_ours.exr"
            run([cli, "-q", "apply", hdr, "-o", ours, "--operator", "ward97", "--ceiling", ceiling,
                 "--display", "linear", "--gamut", "none"])
            mean = mean_abs_diff(out, ours)
            mode = lambda lin: "linear" if lin else "histogram"
            print("| %s | %s | %s | %s | %.4f | %.4f |" % (os.path.basename(hdr), ceiling, mode(linear),
                                                           mode(our_linear), worst, mean))
            m = re.search(r"(?:histogram of|the scene's) ([0-9.e+-]+) decades (?:onto|fit) the display's ([0-9.e+-]+)",
                          explain)
            borderline = m is not None and abs(float(m.group(1)) / float(m.group(2)) - 1) < 0.01
            if linear != our_linear:
                if not borderline:
                    ok = False
                continue  # the curves of two modes are not comparable
            if worst > CURVE_TOL or mean > MEAN_TOL:
                ok = False
    if check and not ok:
        print("FAILED: a curve beyond %g or a picture beyond %g display-linear" % (CURVE_TOL, MEAN_TOL))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
