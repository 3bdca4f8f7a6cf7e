#!/usr/bin/env python3
"""The Python module ocio_tonemap, installed in build/venv next to PyOpenColorIO 2.6.

usage (tests/py/python_module.sh): test_python_module.py SOURCE_DIR CLI WORKDIR

- measure() equals `ocio-tonemap analyze IN --json --look L` (the same keys; every number to
  1e-9 relative) for seven looks, on a real photograph, a synthetic HDR ramp and a frame with
  NaN, +-Inf, negative and zero pixels (the input policy); float16, Fortran-ordered, RGBA and
  strided views give the same numbers as the float32 array they hold.
- its numbers against the formulas, computed here in numpy: the log-average (Reinhard 2002
  eq. 1), the photographic scale a / Lw (eq. 2), Ward 1994's m (eq. 6), Normalize's 1 / p99.9.
- set_exposure() on a PyOpenColorIO 2.6 processor of ocio/config.ocio, then applyRGB (clipped
  to [0, 1] as a display does), equals `ocio-tonemap apply --engine ocio --display linear`
  (OCIO 2.1) within 1e-5, for every look.
- write_grades() writes analyze --write-grades' files; look_processor(grades=) through them equals
  `apply --engine ocio` for Histogram adjustment, whose curve is the image's own.
- the processor cache: two look_processor()s keep their own values; set_exposure raises on a
  processor without the property (gamma look; OPTIMIZATION_DRAFT where it strips it).
- errors: one line naming the look / the dtype / the shape; the GIL is released while measuring.
- tmqi() equals `ocio-tonemap score --json` for uint8, uint16 and float LDR arrays; its errors.
- README's "Use it from Python" block runs.
"""
import json
import math
import os
import re
import subprocess
import sys
import threading
import time

import numpy as np
import PyOpenColorIO as OCIO

import ocio_tonemap

SRC, CLI, WORK = sys.argv[1:4]
sys.path.insert(0, os.path.join(SRC, "tests", "consumer"))
import pfm  # noqa: E402  (oiiotool --dumpdata reader: this OpenImageIO writes no PFM)
CONFIG = os.path.join(SRC, "ocio", "config.ocio")
LOOKS = ["Photographic key 0.18", "Photographic key 0.5", "Photographic burn-out white 4",
         "Photographic per-channel", "Ward 1994", "Normalize", "Gamma 2.2"]
# Rec.709 luminance weights (SMPTE RP 177, as README "Operators")
W709 = np.array([0.2126390, 0.7151687, 0.0721923])
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def write_pfm(path, rgb):
    h, w, _ = rgb.shape
    with open(path, "wb") as f:
        f.write(f"PF\n{w} {h}\n-1.0\n".encode())
        f.write(np.ascontiguousarray(rgb[::-1], dtype="<f4").tobytes())


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        assert float(f.readline()) < 0
        return np.frombuffer(f.read(w * h * 12), dtype="<f4").reshape(h, w, 3)[::-1].copy()


def read_image(path):
    w, h, v = pfm.read_oiio(path)
    return np.array(v, dtype=np.float32).reshape(h, w, 3)


def same(a, b, path=""):
    """Equal structure; numbers to 1e-9 relative; returns the first difference or None."""
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            return f"{path}: keys {sorted(set(a) ^ set(b))} in only one"
        for k in a:
            d = same(a[k], b[k], f"{path}.{k}")
            if d:
                return d
        return None
    if isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or a is None or b is None:
        return None if a == b else f"{path}: {a!r} != {b!r}"
    if isinstance(a, int) and isinstance(b, int):
        return None if a == b else f"{path}: {a} != {b}"
    return None if rel(float(a), float(b)) <= 1e-9 else f"{path}: {a!r} != {b!r}"


def pytest_approx(v, tol=1e-6):
    """A list equal to any list of the same length within `tol` relative, element by element."""
    class Approx(list):
        def __eq__(self, other):
            return len(self) == len(other) and all(rel(a, b) <= tol for a, b in zip(self, other))
    return Approx(v)


def analyze(path, look):
    r = subprocess.run([CLI, "analyze", path, "--json", "--look", look, "--config", CONFIG],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)["look"]


def images():
    out = {}
    # synthetic: luminance 1e-3 .. 1e3 in x, hue and saturation in y
    x = np.logspace(-3, 3, 160)
    hue = np.linspace(0, 2 * np.pi, 48, endpoint=False)[:, None, None]
    sat = (0.2 * (np.arange(48) % 5))[:, None, None]
    c = 1 + sat * np.cos(hue + np.arange(3) * 2 * np.pi / 3)
    c = c / (c @ W709)[..., None]
    out["synthetic"] = (x[None, :, None] * c).astype(np.float32)
    # the input policy: NaN, +Inf, -Inf, negative and zero pixels in the same ramp
    p = out["synthetic"].copy()
    p[3, 5] = [np.nan, 1, 1]
    p[7, 9] = [np.inf, 0, 0]
    p[8, 10] = [-np.inf, 2, 2]
    p[9, 11] = [-1, -2, -3]
    p[10, 12] = [0, 0, 0]
    out["policy"] = p
    real = os.path.join(SRC, "..", "shared", "hdr", "openexr-images", "ScanLines", "MtTamWest.exr")
    if os.path.isfile(real):
        crop = os.path.join(WORK, "real.exr")  # 320 x 240: sky, hills and shadows
        subprocess.run(["oiiotool", real, "--ch", "R,G,B", "--cut", "320x240+600+200", "-d", "float", "-o", crop],
                       check=True)
        out["MtTamWest"] = read_image(crop)
    else:
        print("(no ../shared/hdr: the real photograph is skipped)")
    return out


def log_average(rgb, delta):
    """Reinhard 2002 eq. 1 under the input policy, in double precision: pixels with a NaN or an
    Inf channel are left out, Y <= 0 counts as 0."""
    v = rgb.reshape(-1, 3).astype(np.float64)
    keep = np.isfinite(v).all(axis=1)
    y = np.maximum(v[keep] @ W709, 0.0)
    return math.exp(np.mean(np.log(delta + y)))


def main():
    print("PyOpenColorIO", OCIO.__version__, "ocio_tonemap", ocio_tonemap.__version__)
    check(OCIO.__version__.startswith("2.6"), "PyOpenColorIO is 2.6")
    imgs = images()
    config = OCIO.Config.CreateFromFile(CONFIG)

    for name, rgb in imgs.items():
        path = os.path.join(WORK, name + ".pfm")
        write_pfm(path, rgb)
        for look in LOOKS:
            m = ocio_tonemap.measure(rgb, look=look, config=CONFIG)
            d = same(m, analyze(path, look))
            check(d is None, f"{name} / {look}: measure == analyze --json --look ({d or 'equal'})")
            if not m["adaptive"]:
                check(m["viewer_exposure_stops"] == 0.0, f"{name} / {look}: not adaptive, 0 stops")
                continue
            s = m["stats"]
            la = log_average(rgb, s["delta"])
            check(rel(la, s["log_average"]) < 2e-6,
                  f"{name} / {look}: log-average {s['log_average']:.9g} vs numpy {la:.9g} (eq. 1, 2e-6)")
            if look.startswith("Photographic key"):
                key = float(look.split()[-1])
                want = math.log2(key / s["log_average"])   # Reinhard 2002 eq. 2: a / Lw
                check(rel(m["scale_stops"], want) < 1e-12 or abs(m["scale_stops"] - want) < 1e-12,
                      f"{name} / {look}: exposure log2(a/Lw) = {want:.12g}")
            if look == "Ward 1994":
                lwa = s["log_average"] * m["nits_per_unit"]
                mw = (1 / 100) * ((1.219 + 50 ** 0.4) / (1.219 + lwa ** 0.4)) ** 2.5  # Ward 1994 eq. 6
                want = math.log2(mw * m["nits_per_unit"])
                check(abs(m["scale_stops"] - want) < 1e-9, f"{name} / {look}: exposure log2(m nits) = {want:.12g}")
            if look == "Normalize":
                v = rgb.reshape(-1, 3).astype(np.float64)
                y = v[np.isfinite(v).all(axis=1)] @ W709
                p999 = np.percentile(y[y > 0], 99.9)
                check(rel(m["robust_max"], p999) < 2e-6, f"{name} / {look}: p99.9 {m['robust_max']:.9g} vs numpy {p999:.9g}")
                check(abs(m["scale_stops"] + math.log2(m["robust_max"])) < 1e-12, f"{name} / {look}: exposure -log2(p99.9)")
            # What set_exposure takes: the look's exposure minus the grade file's in effect
            check(abs(m["viewer_exposure_stops"] - (m["scale_stops"] - m["grade_scale_stops"])) < 1e-12,
                  f"{name} / {look}: viewer_exposure_stops = scale - grade")

        # layouts and half floats give the numbers of the float32 array they hold
        look = "Photographic key 0.18"
        base = ocio_tonemap.measure(rgb, look=look, config=CONFIG)
        rgba = np.concatenate([rgb, np.full(rgb.shape[:2] + (1,), 0.5, np.float32)], axis=2)
        wide = np.zeros(rgb.shape[:2] + (7,), np.float32)
        wide[..., 2:5] = rgb
        for what, arr in (("Fortran order", np.asfortranarray(rgb)), ("RGBA", rgba), ("strided view", wide[..., 2:5])):
            d = same(ocio_tonemap.measure(arr, look=look, config=CONFIG), base)
            check(d is None, f"{name}: {what} == contiguous ({d or 'equal'})")
        h16 = rgb.astype(np.float16)
        d = same(ocio_tonemap.measure(h16, look=look, config=CONFIG),
                 ocio_tonemap.measure(h16.astype(np.float32), look=look, config=CONFIG))
        check(d is None, f"{name}: float16 == its float32 values ({d or 'equal'})")

    # set_exposure + applyRGB in OCIO 2.6 against the CLI (OCIO 2.1), display-linear
    for name in [n for n in imgs if n != "policy"]:
        rgb, path = imgs[name], os.path.join(WORK, name + ".pfm")
        for look in LOOKS:
            m = ocio_tonemap.measure(rgb, look=look, config=CONFIG)
            cpu = ocio_tonemap.look_processor(config, look, "Linear Rec.709", "Display Linear")
            if m["adaptive"]:
                ocio_tonemap.set_exposure(cpu, m["viewer_exposure_stops"])
            out = np.ascontiguousarray(rgb).copy()
            cpu.applyRGB(out)
            cli_out = os.path.join(WORK, f"{name}_cli.exr")
            subprocess.run([CLI, "apply", path, "-o", cli_out, "--engine", "ocio", "--look", look, "--config", CONFIG,
                            "--display", "linear", "--depth", "float"], check=True, capture_output=True)
            # the CLI's --gamut clip (the default) is what every OCIO display does: clip to [0, 1]
            err = float(np.max(np.abs(np.clip(out, 0, 1) - read_image(cli_out))))
            check(err <= 1e-5, f"{name} / {look}: applyRGB (OCIO 2.6) vs CLI apply --engine ocio: {err:.3g} (1e-5)")

    # a big-endian array gives the numbers of the native array it holds (not its bytes read as native)
    rgb = imgs["synthetic"]
    swapped = rgb.astype(rgb.dtype.newbyteorder(">" if sys.byteorder == "little" else "<"))
    d = same(ocio_tonemap.measure(swapped, look="Photographic key 0.18", config=CONFIG),
             ocio_tonemap.measure(rgb, look="Photographic key 0.18", config=CONFIG))
    t1, _ = ocio_tonemap.tonemap(swapped, operator="reinhard")
    t2, _ = ocio_tonemap.tonemap(rgb, operator="reinhard")
    check(d is None and np.array_equal(t1, t2), f"non-native byte order: measure and tonemap read the values ({d or 'equal'})")
    try:
        ocio_tonemap._core.tonemap(swapped, "reinhard", {}, "linear", None, 0)
        check(False, "the extension refuses a non-native array given to it directly")
    except TypeError as e:
        check("not in the machine's byte order" in str(e), f"the extension refuses a non-native array: {e}")

    # write_grades + look_processor(grades=) in OCIO 2.6 against the CLI's plugin (OCIO 2.1), for
    # the look whose curve is the image's own: the files as analyze --write-grades writes them
    look = "Histogram adjustment"
    for name in [n for n in imgs if n != "policy"]:
        rgb, path = imgs[name], os.path.join(WORK, name + ".pfm")
        gdir = os.path.join(WORK, name + "_grades")
        written = ocio_tonemap.write_grades(rgb, gdir, config=CONFIG, source=name)
        cli_dir = os.path.join(WORK, name + "_cli_grades")
        subprocess.run([CLI, "analyze", path, "--write-grades", cli_dir, "--config", CONFIG], check=True,
                       capture_output=True)
        names = sorted(os.path.basename(f) for f in written)
        check(names == sorted(os.listdir(cli_dir)) and "histogram_adjustment_curve.clf" in names,
              f"{name}: write_grades writes analyze --write-grades' files ({len(names)})")
        cpu = ocio_tonemap.look_processor(config, look, "Linear Rec.709", "Display Linear", grades=gdir)
        out = np.ascontiguousarray(rgb).copy()
        cpu.applyRGB(out)
        cli_out = os.path.join(WORK, f"{name}_hist_cli.exr")
        subprocess.run([CLI, "apply", path, "-o", cli_out, "--engine", "ocio", "--look", look, "--config", CONFIG,
                        "--display", "linear", "--depth", "float"], check=True, capture_output=True)
        err = float(np.max(np.abs(np.clip(out, 0, 1) - read_image(cli_out))))
        neutral = ocio_tonemap.look_processor(config, look, "Linear Rec.709", "Display Linear")
        plain = np.ascontiguousarray(rgb).copy()
        neutral.applyRGB(plain)
        moved = float(np.max(np.abs(np.clip(plain, 0, 1) - read_image(cli_out))))
        # the file's 1112-entry curve against the plugin's 4041: 5e-5 (docs/histogram.md)
        check(err <= 5e-5 and moved > 1e-2, f"{name} / {look}: look_processor(grades=) (OCIO 2.6) vs CLI apply "
              f"--engine ocio: {err:.3g} (5e-5); the neutral grades differ by {moved:.3g}")

    # a grades folder written again for another image is read again (OCIO's file cache cleared)
    rgb = imgs["synthetic"]
    other = (rgb * np.float32(16.0)).copy()
    other[:, : rgb.shape[1] // 2] *= np.float32(0.01)
    gdir, fresh = os.path.join(WORK, "rewritten_grades"), os.path.join(WORK, "fresh_grades")
    ocio_tonemap.write_grades(rgb, gdir, config=CONFIG)
    first = np.ascontiguousarray(rgb).copy()
    ocio_tonemap.look_processor(config, look, grades=gdir).applyRGB(first)
    ocio_tonemap.write_grades(other, gdir, config=CONFIG)
    ocio_tonemap.write_grades(other, fresh, config=CONFIG)
    again, want = other.copy(), other.copy()
    ocio_tonemap.look_processor(config, look, grades=gdir).applyRGB(again)
    ocio_tonemap.look_processor(config, look, grades=fresh).applyRGB(want)
    check(np.array_equal(again, want), "look_processor(grades=) reads a folder written again for another image")

    # the processor cache: look_processor()s are independent; the cached getProcessor() is not
    look = "Photographic key 0.18"
    a = ocio_tonemap.look_processor(config, look)
    b = ocio_tonemap.look_processor(config, look)
    ocio_tonemap.set_exposure(a, 1.5)
    ocio_tonemap.set_exposure(b, -2.0)
    kind = OCIO.DynamicPropertyType.DYNAMIC_PROPERTY_GRADING_PRIMARY
    ea = a.getDynamicProperty(kind).getGradingPrimary().exposure.master
    eb = b.getDynamicProperty(kind).getGradingPrimary().exposure.master
    check((ea, eb) == (1.5, -2.0), f"look_processor()s keep their own exposure ({ea}, {eb})")
    lt = OCIO.LookTransform(src="Linear Rec.709", dst="Display Linear", looks=look)
    p1 = config.getProcessor(lt).getDefaultCPUProcessor()
    ocio_tonemap.set_exposure(p1, 3.0)
    p2 = config.getProcessor(lt).getDefaultCPUProcessor()
    e2 = p2.getDynamicProperty(kind).getGradingPrimary().exposure.master
    print(f"note: with the default processor cache, a second getProcessor() carries {e2} (set on the first: 3.0)")

    try:
        ocio_tonemap.set_exposure(ocio_tonemap.look_processor(config, "Gamma 2.2", "Linear Rec.709", "Display Linear"), 1)
        check(False, "set_exposure on a gamma look raises")
    except ocio_tonemap.Error as e:
        check("GradingPrimary" in str(e) and "\n" not in str(e), f"set_exposure on a gamma look: {e}")
    draft = ocio_tonemap.look_processor(config, look, optimization=OCIO.OPTIMIZATION_DRAFT)
    if draft.hasDynamicProperty(kind):
        print("note: OCIO", OCIO.__version__, "keeps the dynamic property under OPTIMIZATION_DRAFT")
    else:
        try:
            ocio_tonemap.set_exposure(draft, 1)
            check(False, "set_exposure on a DRAFT processor raises")
        except ocio_tonemap.Error as e:
            check("OPTIMIZATION_DRAFT" in str(e), "set_exposure on an OPTIMIZATION_DRAFT processor raises")

    # float64 arrays: the float32 array's numbers (the image is float either way)
    m32 = ocio_tonemap.measure(imgs["synthetic"], look=look, config=CONFIG)
    m64 = ocio_tonemap.measure(imgs["synthetic"].astype(np.float64), look=look, config=CONFIG)
    check(same(m32, m64) is None, f"measure() of float64 is float32's: {same(m32, m64)}")

    # errors: one line naming what is wrong, in Python's words (no CLI flag names)
    rgb = imgs["synthetic"]
    open(os.path.join(WORK, "a_file"), "w").close()
    for what, call, exc, needle in (
            ("unknown look", lambda: ocio_tonemap.measure(rgb, look="Not ours", config=CONFIG), ValueError,
             "look: unknown look 'Not ours'"),
            ("int32", lambda: ocio_tonemap.measure(rgb.astype(np.int32), look=look, config=CONFIG), TypeError, "int32"),
            ("2 channels", lambda: ocio_tonemap.measure(rgb[..., :2], look=look, config=CONFIG), ValueError, "2"),
            ("missing config", lambda: ocio_tonemap.measure(rgb, look=look, config="/nonexistent.ocio"), ValueError, "nonexistent"),
            ("nits_per_unit", lambda: ocio_tonemap.measure(rgb, look="Ward 1994", config=CONFIG, nits_per_unit=-1), ValueError, "nits_per_unit"),
            ("write_grades into a file", lambda: ocio_tonemap.write_grades(rgb, os.path.join(WORK, "a_file"), config=CONFIG),
             ValueError, "a_file")):
        try:
            call()
            check(False, f"{what}: raises")
        except exc as e:
            check(needle in str(e) and "\n" not in str(e) and not str(e).startswith("--"),
                  f"{what}: {type(e).__name__}: {e}")
    try:
        ocio_tonemap.measure(rgb, look="Not ours", config=CONFIG)
    except ocio_tonemap.Error:
        check(True, "an unknown look raises ocio_tonemap.Error")

    # the GIL: another Python thread runs while measure() works
    big = np.random.default_rng(1).random((1024, 1024, 3), dtype=np.float32)
    span, ticks = {}, []

    def work():
        span["t0"] = time.perf_counter()
        ocio_tonemap.measure(big, look="Normalize", config=CONFIG, threads=1)
        span["t1"] = time.perf_counter()

    t = threading.Thread(target=work)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
    t.join()
    t0, t1 = span["t0"], span["t1"]
    inside = sum(1 for x in ticks if t0 + 0.2 * (t1 - t0) < x < t1 - 0.2 * (t1 - t0))
    check(inside > 100, f"the GIL is released while measuring ({inside} loop turns of another thread during "
                        f"{1e3 * (t1 - t0):.0f} ms)")

    # The temporal adapter (a live host's shot): the stops to set, frame by frame. Defaults: up
    # 1 s, down 1/3 s (Unity HDRP), 24 fps; Pattanaik's step A += (G - A)(1 - exp(-dt / t0))
    ad = ocio_tonemap.ExposureAdapter()
    e1, e2 = ad.update(1.0), ad.update(2.0)
    e3 = ad.update(1.0, dt=0.5)   # falls: 1/3 s
    e4 = ad.update(-3.0)          # 4 stops below the last target: a cut
    k = 1 - math.exp(-1 / 24)
    check(e1 == 1.0 and abs(e2 - (1 + k)) < 1e-12
          and abs(e3 - (e2 + (1.0 - e2) * (1 - math.exp(-1.5)))) < 1e-12 and e4 == -3.0 and ad.last_was_cut,
          f"ExposureAdapter: {e1}, {e2} = 1 + {k}, {e3}, cut to {e4}")
    # Every adaptive value of a frame, by key (a frame-stats file's "target"): a scalar and a curve
    # take the exposure's step (rising: 1 s), node by node; None holds
    ad = ocio_tonemap.ExposureAdapter()
    t0 = ad.update_target({"scale_stops": 0.0, "lwmax_stops": 8.0, "nodes": [0.0, 1.0]})
    t1 = ad.update_target({"scale_stops": 1.0, "lwmax_stops": 9.0, "nodes": [1.0, None]})
    check(t0 == {"scale_stops": 0.0, "lwmax_stops": 8.0, "nodes": [0.0, 1.0]}
          and abs(t1["scale_stops"] - k) < 1e-12 and abs(t1["lwmax_stops"] - (8 + k)) < 1e-12
          and abs(t1["nodes"][0] - k) < 1e-12 and t1["nodes"][1] == 1.0,
          f"ExposureAdapter.update_target: {t0}, {t1} (k = {k})")
    try:
        ad.update_target({"exposure_stops": 0.0})
        check(False, "update_target with 0.2's exposure_stops raises")
    except ocio_tonemap.Error as e:
        check(str(e).startswith("update_target: exposure_stops: renamed scale_stops"), f"update_target exposure_stops: {e}")
    try:
        ad.update_target({"scale_stops": 0.0, "lwmax_stops": "x"})
        check(False, "update_target with a string raises")
    except ocio_tonemap.Error as e:
        check(str(e) == "update_target: lwmax_stops is not a number, None or a list of them", f"update_target: {e}")
    try:
        ocio_tonemap.ExposureAdapter(fps=0)
        check(False, "ExposureAdapter(fps=0) raises")
    except ocio_tonemap.Error as e:
        check(str(e) == "fps: 0 is out of range; expected 0 < fps <= 1000", f"ExposureAdapter(fps=0): {e}")

    # tmqi() is `ocio-tonemap score HDR LDR --json`: the same numbers for uint8, uint16 and float
    # LDR arrays and float16/32/64 HDR arrays holding the same values
    for name, rgb in images().items():
        hdr_path = os.path.join(WORK, f"tmqi_{name}.pfm")
        ldr_path = os.path.join(WORK, f"tmqi_{name}.png")
        write_pfm(hdr_path, rgb)
        subprocess.run([CLI, "-q", "apply", hdr_path, "-o", ldr_path], check=True)
        r = subprocess.run([CLI, "-q", "score", hdr_path, ldr_path, "--json"], capture_output=True, text=True)
        check(r.returncode == 0, f"score {name}: {r.stderr.strip()}")
        cli = json.loads(r.stdout)
        codes = np.rint(read_image(ldr_path)).astype(np.uint8)  # --dumpdata gives an 8-bit file's codes
        for label, hdr, ldr in [("float32 / uint8", rgb, codes),
                                ("float64 / uint16", rgb.astype(np.float64), codes.astype(np.uint16) * 257),
                                ("float32 / float", rgb, codes.astype(np.float32) / 255)]:
            t = ocio_tonemap.tmqi(hdr, ldr)
            keys = ["tmqi", "structural_fidelity", "naturalness", "brightness", "contrast"]
            worst = max(rel(t[k], cli[k]) for k in keys)
            check(worst < 1e-6 and t["structural_fidelity_per_scale"] == pytest_approx(cli["structural_fidelity_per_scale"])
                  and t["nan_count"] == cli["nan_count"] and 0 <= t["tmqi"] <= 1,
                  f"tmqi({label}) on {name} is score --json (worst {worst:.2g}; Q {t['tmqi']:.6f})")
    try:
        ocio_tonemap.tmqi(np.ones((20, 20, 3), np.float32), np.ones((20, 21, 3), np.uint8))
        check(False, "tmqi with different sizes raises")
    except ValueError as e:
        check(str(e) == "ldr: 20 x 21 pixels, but hdr has 20 x 20; TMQI compares images of one size", f"tmqi sizes: {e}")
    try:
        ocio_tonemap.tmqi(np.ones((20, 20, 3), np.int32), np.ones((20, 20, 3), np.uint8))
        check(False, "tmqi with int32 raises")
    except TypeError as e:
        check(str(e) == "hdr: dtype int32 is not supported; expected float16, float32 or float64", f"tmqi dtype: {e}")

    # Nothing to measure (all NaN, all +Inf, all 0): no measurement, the grade kept (0 stops)
    for label, v in [("NaN", np.nan), ("+Inf", np.inf), ("0", 0.0)]:
        m = ocio_tonemap.measure(np.full((8, 8, 3), v, np.float32), look="Photographic key 0.18", config=CONFIG)
        check(m["measured"] is False and m["viewer_exposure_stops"] == 0.0 and m["scale_stops"] is None,
              f"measure() of an all-{label} image: measured {m['measured']}, viewer_exposure_stops {m['viewer_exposure_stops']}")
    cpu = ocio_tonemap.look_processor(OCIO.Config.CreateFromFile(CONFIG), "Photographic key 0.18")
    for bad in (1000.0, -127.0, float("nan")):
        try:
            ocio_tonemap.set_exposure(cpu, bad)
            check(False, f"set_exposure({bad}) raises")
        except ocio_tonemap.Error as e:
            check(str(e) == f"stops: {bad:g} is out of range; expected -126 <= stops <= 126 (2^126: beyond it the "
                  "float scale overflows or flushes to 0)", f"set_exposure({bad}): {e}")

    # Calibration: a file's (read_calibration), given to measure(), gives analyze's numbers for
    # Ward 1994 on that file; with none given the default is used and said to be assumed
    hdr, exr = os.path.join(WORK, "cal.hdr"), os.path.join(WORK, "cal.exr")
    src = imgs["synthetic"]
    write_pfm(os.path.join(WORK, "cal.pfm"), src)
    for path, attrib in ((hdr, []), (exr, ["--attrib:type=float", "whiteLuminance", "250"])):
        subprocess.run(["oiiotool", os.path.join(WORK, "cal.pfm")] + attrib + ["-o", path], check=True)
    c = ocio_tonemap.read_calibration(hdr)
    check(c == {"nits_per_unit": 179.0, "source": "Radiance 179 lm/W"}, f"read_calibration(.hdr): {c}")
    c = ocio_tonemap.read_calibration(exr)
    check(c == {"nits_per_unit": 250.0, "source": "whiteLuminance 250 cd/m^2"}, f"read_calibration(.exr): {c}")
    try:
        ocio_tonemap.read_calibration(os.path.join(WORK, "absent.exr"))
        check(False, "read_calibration of a missing file raises")
    except ocio_tonemap.Error as e:
        check(str(e) == f"read_calibration: {WORK}/absent.exr: no such file", f"read_calibration missing: {e}")
    for path in (hdr, exr):
        w, h, vals = pfm.read_oiio(path)
        pix = np.array(vals, np.float32).reshape(h, w, 3)
        cal = ocio_tonemap.read_calibration(path)["nits_per_unit"]
        m = ocio_tonemap.measure(pix, look="Ward 1994", config=CONFIG, nits_per_unit=cal)
        want = analyze(path, "Ward 1994")
        check(abs(m["scale_stops"] - want["scale_stops"]) < 1e-6 and m["nits_per_unit"] == want["nits_per_unit"] == cal,
              f"Ward 1994 on {os.path.basename(path)} with its calibration: {m['scale_stops']:.9f} stops, "
              f"analyze {want['scale_stops']:.9f}")
        d = ocio_tonemap.measure(pix, look="Ward 1994", config=CONFIG)
        check(abs(d["scale_stops"] - want["scale_stops"]) > 0.05 and d["uses_absolute_luminance"] is True
              and "assumed: 'Ward 1994' works in absolute luminance" in d["calibration"],
              f"Ward 1994 on {os.path.basename(path)} without: {d['scale_stops']:.4f} stops, {d['calibration']}")
    # The source colour space, converted with the config (ACEScg numbers measure as the Rec.709 image)
    ap1 = np.ascontiguousarray(src.copy())
    OCIO.Config.CreateFromFile(CONFIG).getProcessor("Linear Rec.709", "ACEScg").getDefaultCPUProcessor().applyRGB(ap1)
    for look in ("Photographic key 0.18", "Ward 1994", "Normalize"):
        want = ocio_tonemap.measure(src, look=look, config=CONFIG)["scale_stops"]
        got = ocio_tonemap.measure(ap1, look=look, config=CONFIG, source_colorspace="ACEScg")["scale_stops"]
        check(abs(got - want) < 1e-5, f"{look}: ACEScg with source_colorspace= measures {got:.7f}, Rec.709 {want:.7f}")
    try:
        ocio_tonemap.measure(src, look="Photographic key 0.18", config=CONFIG, source_colorspace="Nope")
        check(False, "an unknown colorspace raises")
    except ocio_tonemap.Error as e:
        check(str(e) == "source_colorspace: 'Nope' is not a colour space of the config", f"unknown colorspace: {e}")

    # An image that needs more than 126 stops is refused, as apply --engine ocio and analyze --look refuse it
    tiny = np.full((16, 16, 3), 1e-40, np.float32)
    try:
        ocio_tonemap.measure(tiny, look="Normalize", config=CONFIG)
        check(False, "measure() of a 1e-40 image through Normalize raises")
    except ocio_tonemap.Error as e:
        check(str(e).startswith("look 'Normalize': the image needs an exposure of 132.877 stops, beyond the 126 a float "
                                "OCIO chain applies"), f"measure() beyond 126 stops: {e}")
    tiny_path = os.path.join(WORK, "tiny.pfm")
    write_pfm(tiny_path, tiny)
    r = subprocess.run([CLI, "analyze", tiny_path, "--json", "--look", "Normalize", "--config", CONFIG],
                       capture_output=True, text=True)
    check(r.returncode == 1 and r.stderr.startswith("ocio-tonemap: look 'Normalize': the image needs an exposure of "
                                                    "132.877 stops"), f"analyze --look beyond 126 stops: {r.stderr.strip()}")

    # tonemap() is `apply --operator NAME --display linear` on the same pixels (the same engine):
    # every operator at its defaults and ward97 with an option, to float precision
    rgb = images()["synthetic"]
    pfm_in = os.path.join(WORK, "tonemap_in.pfm")
    write_pfm(pfm_in, rgb)
    for op, opts, flags in [("reinhard", {}, []), ("drago", {}, []), ("ward97", {}, []),
                            ("ward97", {"ceiling": "linear", "ldmax": 200.0}, ["--ceiling", "linear", "--ldmax", "200"]),
                            ("reinhard", {"key": 0.5, "white": "max"}, ["--key", "0.5", "--white", "max"])]:
        out_path = os.path.join(WORK, f"tonemap_{op}.exr")
        subprocess.run([CLI, "-q", "apply", pfm_in, "-o", out_path, "--operator", op, "--display", "linear",
                        "--nits-per-unit", "100"] + flags, check=True)
        want = read_image(out_path)
        got, info = ocio_tonemap.tonemap(rgb, operator=op, nits_per_unit=100, **opts)
        worst = float(np.max(np.abs(got - want)))
        check(got.shape == rgb.shape and got.dtype == np.float32 and worst <= 1e-6 and info["operator"] == op
              and info["scale"] > 0 and "scale_stops" in info["target"],
              f"tonemap({op}, {opts}) is apply --operator {op} {' '.join(flags)} (worst {worst:.2g})")
    flagged, _ = ocio_tonemap.tonemap(rgb, operator="ward97", mesopic=np.True_, acuity=np.False_, nits_per_unit=1.0)
    plain, _ = ocio_tonemap.tonemap(rgb, operator="ward97", nits_per_unit=1.0)
    check(float(np.max(np.abs(flagged - plain))) > 1e-3, "tonemap(mesopic=np.True_) is the flag (a dim frame: the night blend)")
    got, info = ocio_tonemap.tonemap(rgb, operator="ward97")
    check(len(info["target"]["brightness"]) == 101 and "foveal boxes" in info["explain"]
          and info["calibration"].startswith("default"),
          f"tonemap(ward97): its curve in target, {info['explain'][:60]}..., {info['calibration']}")
    enc, _ = ocio_tonemap.tonemap(rgb, operator="ward97", display="srgb")
    check(np.all(np.isfinite(enc)) and enc.min() >= 0 and enc.max() <= 1 and float(np.max(enc - got)) > 0.01,
          "tonemap(display='srgb') is encoded: finite, in [0, 1], above the linear values")
    for kwargs, text in [({"operator": "ward97", "ldmax": 0.0}, "ldmax: 0 is out of range; expected 1e-6 <= ldmax <= 1e6 cd/m^2"),
                         ({"operator": "ward97", "ceiling": "eye"}, "ceiling: unknown ceiling 'eye'; expected human or linear"),
                         ({"operator": "durand"}, "operator: unknown operator 'durand'; expected gamma, normalize, "
                          "ward94, reinhard, night, drago, fattal, ward97"),
                         ({"display": "hdr"}, "display: unknown display 'hdr'; expected srgb, gamma or linear"),
                         ({"operator": "ward97", "ldmx": 200}, "ldmx: not an option of operator 'ward97'; expected gamma, "
                          "delta, nits_per_unit, fov, local, ceiling, ldmax, ldrange, mesopic, acuity"),
                         ({"operator": "ward97", "nits_per_unit": -1.0},
                          "nits_per_unit: -1 is out of range; expected 0 < nits_per_unit <= 1e9 cd/m^2")]:
        try:
            ocio_tonemap.tonemap(rgb, **kwargs)
            check(False, f"tonemap({kwargs}) raises")
        except ValueError as e:
            check(str(e) == text, f"tonemap({kwargs}): {e}")

    # README "Use it from Python" runs as written
    text = open(os.path.join(SRC, "README.md")).read()
    sec = text.split("## Use it from Python", 1)[1].split("\n## ", 1)[0]
    code = re.findall(r"```python\n(.*?)```", sec, re.S)[0]
    ns = {}
    exec(compile(code, "README.md (Use it from Python)", "exec"), ns)
    m, out = ns["m"], ns["out"]
    check(abs(m["scale_stops"] - math.log2(0.18 / m["stats"]["log_average"])) < 1e-12
          and np.all(np.isfinite(out)) and out.min() >= 0 and out.max() <= 1,
          "README example: exposure log2(0.18/Lw), output finite in [0, 1]")

    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
