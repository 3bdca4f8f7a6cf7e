#!/usr/bin/env python3
"""scripts/release.sh: the artefacts and their names, SHA256SUMS, and each .ocioz loaded by the
OCIO 2.6 wheel giving the same pixels as its folder config on every view of every display.

usage: release_dist.py VENV SOURCE_DIR BUILD_DIR WORKDIR PROJECT_VERSION OCIO_PROFILE
Exit 77 (ctest SKIP) when the venv with the OpenColorIO wheel is missing.
"""
import os
import subprocess
import sys

# An archive holds the folder's files byte for byte and the same OCIO reads both: the pixels
# are identical (no tolerance)
K_ARCHIVE_TOLERANCE = 0.0
# Grey 0.18 through our landing view, sRGB-encoded: sRGB(0.18/1.18) = 0.42694; the half-domain
# LUT's 3e-5 display-linear error through the sRGB curve's slope (about 1.3) at 0.15
K_GREY = 0.42694
K_GREY_TOLERANCE = 5e-5


def srgb(x):
    return 12.92 * x if x <= 0.0031308 else 1.055 * x ** (1 / 2.4) - 0.055


def main():
    venv, src, build, work, version, profile = sys.argv[1:7]
    python = os.path.join(venv, "bin", "python")
    if os.environ.get("OTM_IN_VENV") != "1":
        if not os.path.exists(python):
            print("SKIP: no venv with the OpenColorIO wheel at", venv, "(scripts/setup.sh --venv makes it)")
            return 77
        env = dict(os.environ, OTM_IN_VENV="1")
        return subprocess.call([python, __file__] + sys.argv[1:], env=env)

    import PyOpenColorIO as OCIO

    failures = 0
    dist = os.path.join(work, "dist")
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, OTM_BUILD=build, OTM_VENV=venv)
    r = subprocess.run(["bash", os.path.join(src, "scripts", "release.sh"), dist], env=env,
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout + r.stderr)
        print("FAIL: release.sh exited", r.returncode)
        return 1
    ours = "ocio-tonemap-config-v%s_ocio-v%s" % (version, profile)
    merged = ["%s-config-v1.0.0_aces-v1.3_ocio-v2.1_ocio-tonemap-v%s" % (k, version) for k in ("studio", "cg")]
    # The newest built-in ACES configs through the ociomergeconfigs kit
    merged += ["%s_ocio-tonemap-v%s" % (OCIO.Config.CreateFromFile("ocio://%s-config-latest" % k).getName(), version)
               for k in ("studio", "cg")]
    kit = os.path.join(dist, ours + "_ociom", ours + ".ociom")
    if not os.path.exists(kit):
        print("FAIL: dist/%s_ociom/%s.ociom is missing" % (ours, ours))
        failures += 1
    for name in [ours] + merged:
        for f in (name, name + ".ocioz", name + ".tar.gz"):
            if not os.path.exists(os.path.join(dist, f)):
                print("FAIL: dist/%s is missing" % f)
                failures += 1
    r = subprocess.run(["sha256sum", "--quiet", "-c", "SHA256SUMS"], cwd=dist, capture_output=True, text=True)
    listed = open(os.path.join(dist, "SHA256SUMS")).read()
    if r.returncode != 0 or (ours + ".ocioz") not in listed or (ours + "/config.ocio") not in listed:
        print(r.stdout + r.stderr)
        print("FAIL: SHA256SUMS")
        failures += 1
    else:
        print("SHA256SUMS: %d files, all OK" % len(listed.splitlines()))

    # Pixels: a ramp over 16 stops in grey and in colour, in the scene-linear role's space
    pixels = []
    for i in range(64):
        v = 2.0 ** (-10 + 16 * i / 63.0)
        pixels += [v, v, v, v * 0.9, v * 0.4, v * 0.1]
    for name in [ours] + merged:
        folder = OCIO.Config.CreateFromFile(os.path.join(dist, name, "config.ocio"))
        archive = OCIO.Config.CreateFromFile(os.path.join(dist, name + ".ocioz"))
        worst, n = 0.0, 0
        for d in folder.getDisplaysAll():
            for vt in (OCIO.VIEW_DISPLAY_DEFINED, OCIO.VIEW_SHARED):
                for v in folder.getViews(vt, d):
                    out = []
                    for c in (folder, archive):
                        t = OCIO.DisplayViewTransform(src=OCIO.ROLE_SCENE_LINEAR, display=d, view=v)
                        out.append(list(c.getProcessor(t).getDefaultCPUProcessor().applyRGB(list(pixels))))
                    if out[0] == pixels and "Raw" not in v:
                        print("FAIL: %s / %s left the pixels unchanged" % (d, v))
                        failures += 1
                    worst = max(worst, max(abs(a - b) for a, b in zip(*out)))
                    n += 1
        print("%s: .ocioz vs folder, %d views, worst difference %g" % (name, n, worst))
        if worst > K_ARCHIVE_TOLERANCE or n == 0:
            print("FAIL: %s.ocioz differs from its folder" % name)
            failures += 1

    # Our view in the merged archive: grey 0.18 gives sRGB(0.18/1.18), one tone scale
    archive = OCIO.Config.CreateFromFile(os.path.join(dist, merged[0] + ".ocioz"))
    t = OCIO.DisplayViewTransform(src="ACEScg", display="sRGB - Display", view="ocio-tonemap Photographic key 0.18")
    px = archive.getProcessor(t).getDefaultCPUProcessor().applyRGB([0.18, 0.18, 0.18])
    print("merged archive, grey 0.18 through 'ocio-tonemap Photographic key 0.18':", px)
    if abs(srgb(0.18 / 1.18) - K_GREY) > 1e-5 or any(abs(p - K_GREY) > K_GREY_TOLERANCE for p in px):
        print("FAIL: expected", K_GREY)
        failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
