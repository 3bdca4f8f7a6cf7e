#!/usr/bin/env python3
"""The OCIO 2.5+ merge kit (scripts/ociom.sh): `ociomergeconfigs` with our .ociom into the newest
built-in ACES studio and CG configs and into the ACES 1.3 studio config v1.0.0 (OCIO 2.1 form).
ociocheck 2.6 passes; no role is added; the merge is named as make-config --base names it; every view of the base gives the same pixels before and after; our views
are active and give sRGB(0.18/1.18) for grey 0.18; on the v1.0.0 base they match
`make-config --base` pixel for pixel, and on the newest ones within K_GENERATION_TOLERANCE.

usage: ociom_merge.py VENV SOURCE_DIR BUILD_DIR CLI WORKDIR
Exit 77 (ctest SKIP) when the venv with the OpenColorIO wheel is missing.
"""
import os
import subprocess
import sys

K_GREY = 0.42694          # sRGB(0.18 / 1.18)
K_GREY_TOLERANCE = 5e-5   # the half-domain LUT's 3e-5 display-linear through the sRGB slope (1.3)
# Same base, same OCIO, same ops: the same pixels up to float reassociation of the merge's
# reference-space matrices
K_SAME_BASE_TOLERANCE = 1e-6
# The newest ACES configs (2.x) define the un-tone-mapped path and the displays with their own
# matrices and curves; measured: 0 on [0, 1] (ociom_merge.py prints it)
K_GENERATION_TOLERANCE = 1e-5


def main():
    venv, src, build, cli, work = sys.argv[1:6]
    python = os.path.join(venv, "bin", "python")
    if os.environ.get("OTM_IN_VENV") != "1":
        if not os.path.exists(python):
            print("SKIP: no venv with the OpenColorIO wheel at", venv, "(scripts/setup.sh --venv makes it)")
            return 77
        env = dict(os.environ, OTM_IN_VENV="1", OCIO_LOGGING_LEVEL="none")
        return subprocess.call([python, __file__] + sys.argv[1:], env=env)

    import PyOpenColorIO as OCIO

    kit = os.path.join(work, "kit")
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, OTM_BUILD=build, OTM_VENV=venv)
    r = subprocess.run(["bash", os.path.join(src, "scripts", "ociom.sh"), kit], env=env, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout + r.stderr)
        print("FAIL: ociom.sh")
        return 1
    ociom = r.stdout.strip().splitlines()[-1]
    text = open(ociom).read()
    print("kit:", ociom)

    # The reference: make-config --base on the v1.0.0 studio config (OCIO 2.1 form)
    studio21 = os.path.join(work, "studio21.ocio")
    with open(studio21, "w") as f:
        f.write(OCIO.Config.CreateFromFile("ocio://studio-config-v1.0.0_aces-v1.3_ocio-v2.1").serialize())
    ref_dir = os.path.join(work, "with_base")
    r = subprocess.run([cli, "-q", "make-config", ref_dir, "--base", studio21], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout + r.stderr)
        print("FAIL: make-config --base")
        return 1
    ref = OCIO.Config.CreateFromFile(os.path.join(ref_dir, "config.ocio"))
    # The merged config is named as make-config --base names it: the base's name and our suffix
    suffix = ref.getName()[len(OCIO.Config.CreateFromFile(studio21).getName()):]
    latest_name = OCIO.Config.CreateFromFile("ocio://studio-config-latest").getName()
    if not suffix.startswith("_ocio-tonemap-v") or "name: " + latest_name + suffix not in text:
        print("FAIL: the kit does not name its merge %s%s (make-config --base's suffix)" % (latest_name, suffix))
        return 1
    # Our tone-mapping views: those of our own config's sRGB display that apply a look
    own = OCIO.Config.CreateFromFile(os.path.join(src, "ocio", "config.ocio"))
    expected_views = sum(1 for v in own.getViews("sRGB") if own.getDisplayViewLooks("sRGB", v))

    pixels = []
    for i in range(48):
        v = 2.0 ** (-10 + 16 * i / 47.0)
        pixels += [v, v, v, v * 0.9, v * 0.4, v * 0.1, v * 0.05, v * 0.3, v]

    def through(cfg, d, v, px=None):
        t = OCIO.DisplayViewTransform(src="ACEScg", display=d, view=v)
        return list(cfg.getProcessor(t).getDefaultCPUProcessor().applyRGB(list(px if px is not None else pixels)))

    def clamp(x):
        # What a display shows. The newest configs' Rec.1886 display passes negative values (out of
        # Rec.709 gamut: a saturated ACEScg blue) where v1.0.0 clips them: a base difference
        return min(1.0, max(0.0, x))

    failures = 0
    for tag, base, tolerance in (("studio-latest", "ocio://studio-config-latest", K_GENERATION_TOLERANCE),
                                 ("cg-latest", "ocio://cg-config-latest", K_GENERATION_TOLERANCE),
                                 ("studio21", studio21, K_SAME_BASE_TOLERANCE)):
        f = os.path.join(kit, tag + ".ociom")
        with open(f, "w") as o:
            o.write(text.replace("base: ocio://studio-config-latest", "base: " + base)
                    .replace("name: " + latest_name + suffix, "name: " + OCIO.Config.CreateFromFile(base).getName() + suffix))
        out = os.path.join(kit, tag + ".ocio")
        r = subprocess.run([os.path.join(venv, "bin", "ociomergeconfigs"), f, "--out", out, "--validate"],
                           cwd=kit, capture_output=True, text=True)
        if r.returncode != 0 or not os.path.exists(out):
            print(r.stdout + r.stderr)
            print("FAIL: ociomergeconfigs", tag)
            failures += 1
            continue
        r = subprocess.run([os.path.join(venv, "bin", "ociocheck"), "--iconfig", out], capture_output=True, text=True)
        if r.returncode != 0 or "ERROR" in r.stdout + r.stderr or "passed" not in r.stdout + r.stderr:
            print(r.stdout + r.stderr)
            print("FAIL: ociocheck 2.6 on", tag)
            failures += 1
        b = OCIO.Config.CreateFromFile(base)
        m = OCIO.Config.CreateFromFile(out)
        # Only additions: every base view's pixels unchanged, every base look unchanged
        n = 0
        for d in b.getDisplaysAll():
            for vt in (OCIO.VIEW_DISPLAY_DEFINED, OCIO.VIEW_SHARED):
                for v in b.getViews(vt, d):
                    if through(b, d, v) != through(m, d, v):
                        print("FAIL: %s: base view %s / %s changed" % (tag, d, v))
                        failures += 1
                    n += 1
        if m.getName() != b.getName() + suffix or (tag == "studio21" and m.getName() != ref.getName()):
            print("FAIL: %s: the merge is named %s; expected %s" % (tag, m.getName(), b.getName() + suffix))
            failures += 1
        added_roles = set(m.getRoleNames()) - set(b.getRoleNames())
        if added_roles:
            print("FAIL: %s: the merge added roles the base lacks: %s" % (tag, sorted(added_roles)))
            failures += 1
        for l in b.getLookNames():
            if str(b.getLook(l)) != str(m.getLook(l)):
                print("FAIL: %s: base look %s changed" % (tag, l))
                failures += 1
        # Ours: active, one tone scale, the same pixels as make-config --base
        ours = [v for v in m.getViews("sRGB - Display") if v.startswith("ocio-tonemap ")]
        worst = 0.0
        for d in m.getDisplaysAll():
            for v in m.getViews(OCIO.VIEW_DISPLAY_DEFINED, d):
                if v.startswith("ocio-tonemap "):
                    a, c = through(m, d, v), through(ref, d, v)
                    worst = max(worst, max(abs(clamp(x) - clamp(y)) for x, y in zip(a, c)))
        grey = through(m, "sRGB - Display", "ocio-tonemap Photographic key 0.18", [0.18, 0.18, 0.18])
        print("%s: %d base views unchanged; %d of our views active on sRGB - Display; vs make-config --base: "
              "worst %.3g; grey 0.18 -> %s" % (tag, n, len(ours), worst, grey))
        if len(ours) != expected_views or worst > tolerance or any(abs(g - K_GREY) > K_GREY_TOLERANCE for g in grey):
            print("FAIL:", tag)
            failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
