#!/usr/bin/env python3
"""The config in the newest OCIO: ociocheck 2.6 passes with no warning, and PyOpenColorIO 2.6
gives the same pixels as OCIO 2.1 (C++) for every look, with the same dynamic exposure.

usage: ocio26_parity.py VENV CONFIG TEST_CONFIG_BINARY WORKDIR
Exit 77 (ctest SKIP) when the venv with opencolorio 2.6 is missing.
"""
import array
import os
import subprocess
import sys

# OCIO 2.1 and 2.6 run the same ops in float; the CPU renderers may differ in the last bits
# (fast pow/exp approximations differ by version). Tolerance in sRGB-encoded output values:
K_TOLERANCE = 2e-5  # measured 7.9e-6 (Histogram adjustment); 0.005 of an 8-bit code


def main():
    venv, config, test_bin, work = sys.argv[1:5]
    python = os.path.join(venv, "bin", "python")
    if os.environ.get("OTM_IN_VENV") != "1":
        if not os.path.exists(python):
            print("SKIP: no venv with opencolorio 2.6 at", venv, "(scripts/setup.sh --venv makes it)")
            return 77
        env = dict(os.environ, OTM_IN_VENV="1")
        return subprocess.call([python, __file__] + sys.argv[1:], env=env)

    import PyOpenColorIO as OCIO

    print("PyOpenColorIO", OCIO.__version__)
    if not OCIO.__version__.startswith("2.6"):
        print("FAIL: expected OCIO 2.6, got", OCIO.__version__)
        return 1

    # ociocheck of 2.6, on the config and on its Blender-named twin beside it
    for checked in (config, os.path.join(os.path.dirname(config), "config_blender.ocio")):
        r = subprocess.run([os.path.join(venv, "bin", "ociocheck"), "--iconfig", checked],
                           capture_output=True, text=True)
        out = r.stdout + r.stderr
        if r.returncode != 0 or "ERROR" in out or "WARNING" in out or "passed" not in out:
            print(out)
            print("FAIL: ociocheck 2.6 on", checked)
            return 1
        print("ociocheck 2.6:", os.path.basename(checked), "passed, no warnings")

    # OCIO 2.1 reference outputs
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, OTM_OCIO21_REFERENCE_DIR=work)
    r = subprocess.run([test_bin, "--gtest_filter=Reference.WriteOcio21Outputs"], env=env,
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        return 1

    cfg = OCIO.Config.CreateFromFile(config)
    cfg.setProcessorCacheFlags(OCIO.PROCESSOR_CACHE_OFF)
    worst, compared = 0.0, 0
    with open(os.path.join(work, "meta.txt")) as meta:
        rows = [line.rstrip("\n").split("\t") for line in meta if line.strip()]
    for inp, w, h, look, exposure, outname, grades in rows:
        src = array.array("f")
        with open(os.path.join(work, inp), "rb") as f:
            src.frombytes(f.read())
        ref = array.array("f")
        with open(os.path.join(work, outname), "rb") as f:
            ref.frombytes(f.read())
        lt = OCIO.LookTransform(src="Linear Rec.709", dst="sRGB Display", looks=look)
        if grades == "-":
            cpu = cfg.getProcessor(lt).getDefaultCPUProcessor()
        else:  # a look with a curve: the one 2.1's plugin set, through OTM_GRADES
            os.environ["OTM_GRADES"] = os.path.join(work, grades)
            try:
                graded = OCIO.Config.CreateFromFile(config)  # the environment is read at load
            finally:
                del os.environ["OTM_GRADES"]
            graded.setProcessorCacheFlags(OCIO.PROCESSOR_CACHE_OFF)
            cpu = graded.getProcessor(lt).getDefaultCPUProcessor()
        if cpu.hasDynamicProperty(OCIO.DYNAMIC_PROPERTY_GRADING_PRIMARY):
            dp = cpu.getDynamicProperty(OCIO.DYNAMIC_PROPERTY_GRADING_PRIMARY)
            v = dp.getGradingPrimary()
            v.exposure = OCIO.GradingRGBM(0.0, 0.0, 0.0, float(exposure))
            dp.setGradingPrimary(v)
        got = cpu.applyRGBA(list(src))
        if got is None:
            got = src
        look_worst = 0.0
        for i in range(len(ref)):
            if i % 4 == 3:
                continue
            a = min(max(ref[i], 0.0), 1.0)
            b = min(max(got[i], 0.0), 1.0)
            look_worst = max(look_worst, abs(a - b))
        print("%-6s %-32s exposure %+8.4f: max |2.6 - 2.1| = %.2e" % (inp[:-4], look, float(exposure), look_worst))
        worst = max(worst, look_worst)
        compared += 1
        if look_worst > K_TOLERANCE:
            print("FAIL: %s on %s differs by %.3g > %.3g" % (look, inp, look_worst, K_TOLERANCE))
            return 1
    print("%d look/image pairs: OCIO 2.6 equals OCIO 2.1 within %.1e (worst %.2e)" % (compared, K_TOLERANCE, worst))
    return 0 if compared >= 16 else 1


if __name__ == "__main__":
    sys.exit(main())
