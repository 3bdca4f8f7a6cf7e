#!/usr/bin/env python3
"""Quality against speed: TMQI (ocio-tonemap score) of every operator of ours, global and
--local, and of the pfstmo operators installed here, with the time each takes at 4K.

usage: quality.py CLI SHARED_HDR WORK OUT_MD OUT_PNG [--quick]
  (scripts/quality.sh runs it; OUT_PNG needs matplotlib, skipped without it)

- TMQI: each method on each real image that pfstmo takes as it is (no zero, negative, NaN or
  Inf pixel, Rec.709, one resolution), at its size, written as an 8-bit PNG, scored against
  the image by `ocio-tonemap score` (within 5e-6 of the authors' code, tests/test_tmqi.cpp).
- Time: the same command on a 3840 x 2160 half EXR (MtTamWest resized) to a half EXR (so that
  no PNG encoder is timed: ImageMagick's, behind pfsout, is far slower than OIIO's), end to
  end, and its processing time: end to end less the same tool's own pass-through of the file
  (an oiiotool copy for us, `pfsin | pfsoutexr` for pfstools), best of RUNS runs.
- pfstmo at its defaults, display-encoded as its manual pages say: `pfsgamma -g 2.2` after
  drago03, durand02, mantiuk06, reinhard02, reinhard05 and pattanaik00; none after fattal02,
  mai11 and mantiuk08, whose results are display-encoded already.
"""
import json
import os
import shutil
import subprocess
import sys
import time

CLI, SHARED, WORK, OUT_MD, OUT_PNG = sys.argv[1:6]
QUICK = "--quick" in sys.argv[6:]
RUNS = 1 if QUICK else 2
IMAGES = ["ScanLines/MtTamWest.exr", "ScanLines/Cannon.exr", "Tiles/GoldenGate.exr"]
OURS = [("gamma", []), ("normalize", []), ("ward94", []), ("ward94 --local", ["--local"]),
        ("reinhard", []), ("reinhard --local", ["--local"]), ("drago", []), ("fattal", []), ("night", [])]
PFS = [("drago03", True), ("durand02", True), ("fattal02", False), ("mai11", False), ("mantiuk06", True),
       ("mantiuk08", False), ("reinhard02", True), ("reinhard05", True), ("pattanaik00", True)]


def sh(cmd):
    r = subprocess.run(cmd, shell=True, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"quality.py: failed ({r.returncode}): {cmd}\n{r.stderr}")
    return r.stdout


def timed(cmd):
    best = float("inf")
    for _ in range(RUNS):
        t0 = time.perf_counter()
        sh(cmd)
        best = min(best, time.perf_counter() - t0)
    return best


def ours_cmd(name, extra, src, out):
    op = name.split()[0]
    return f"'{CLI}' -q apply '{src}' -o '{out}' --operator {op} {' '.join(extra)}"


def pfs_cmd(tmo, gamma, src, out):
    g = " | pfsgamma -g 2.2" if gamma else ""
    writer = "pfsoutexr" if out.endswith(".exr") else "pfsout"
    return f"pfsin '{src}' | pfstmo_{tmo}{g} | {writer} '{out}'"


def score(src, ldr):
    return json.loads(sh(f"'{CLI}' -q score '{src}' '{ldr}' --json 2>/dev/null"))


def main():
    os.makedirs(WORK, exist_ok=True)
    have_pfs = shutil.which("pfstmo_drago03") is not None
    methods = [("ours", n, e) for n, e in OURS] + ([("pfstmo", t, g) for t, g in PFS] if have_pfs else [])
    images = IMAGES[:1] if QUICK else IMAGES
    # Step 1: every method on every image, scored
    rows = {}
    for kind, name, arg in methods:
        label = name if kind == "ours" else f"pfstmo_{name}"
        rows[label] = {"kind": kind, "scores": {}}
        for rel in images:
            src = os.path.join(SHARED, rel)
            out = os.path.join(WORK, f"{os.path.basename(rel)[:-4]}_{label.replace(' ', '_')}.png")
            sh(ours_cmd(name, arg, src, out) if kind == "ours" else pfs_cmd(name, arg, src, out))
            rows[label]["scores"][rel] = score(src, out)
    # Step 2: the times at 4K, and each tool's pass-through
    big = os.path.join(WORK, "MtTamWest_3840x2160.exr")
    if not os.path.exists(big):
        sh(f"oiiotool '{os.path.join(SHARED, IMAGES[0])}' --ch R,G,B --resize 3840x2160 -d half -o '{big}'")
    out = os.path.join(WORK, "big.exr")
    through = {"ours": timed(f"oiiotool '{big}' -o '{out}'"),
               "pfstmo": timed(f"pfsin '{big}' | pfsoutexr '{out}'") if have_pfs else 0.0}
    for kind, name, arg in methods:
        label = name if kind == "ours" else f"pfstmo_{name}"
        t = timed(ours_cmd(name, arg, big, out) if kind == "ours" else pfs_cmd(name, arg, big, out))
        rows[label]["end_to_end"] = t
        rows[label]["processing"] = max(t - through[kind], 0.0)
    for r in rows.values():
        qs = [s["tmqi"] for s in r["scores"].values()]
        r["mean"] = sum(qs) / len(qs)
    # Step 3: the table
    order = sorted(rows, key=lambda k: -rows[k]["mean"])
    lines = ["| method | mean TMQI | " + " | ".join(f"{os.path.basename(i)[:-4]} Q (S, N)" for i in images)
             + " | 4K end to end, s | 4K processing, s |",
             "|---|---|" + "---|" * len(images) + "---|---|"]
    for k in order:
        r = rows[k]
        cells = [f"{r['scores'][i]['tmqi']:.4f} ({r['scores'][i]['structural_fidelity']:.3f}, "
                 f"{r['scores'][i]['naturalness']:.3f})" for i in images]
        lines.append(f"| {'**' + k + '**' if r['kind'] == 'ours' else k} | {r['mean']:.4f} | " + " | ".join(cells)
                     + f" | {r['end_to_end']:.2f} | {r['processing']:.2f} |")
    md = [
        "# Quality against speed",
        "",
        f"Generated by `scripts/quality.sh{' --quick' if QUICK else ''}` on {time.strftime('%Y-%m-%d', time.gmtime())}"
        f" ({os.cpu_count()} cores); every number below comes from that one run.",
        "",
        "TMQI (Yeganeh & Wang 2013; `ocio-tonemap score`, Q in 0..1, higher is better; S structural fidelity, "
        "N statistical naturalness) of each method's 8-bit PNG against the scene, on the real images pfstmo "
        "takes as they are (" + ", ".join(os.path.basename(i) for i in images) + "). Ours in bold, at their "
        "defaults (`apply --operator NAME [--local]`); pfstmo at its defaults, display-encoded as its manual "
        "pages say (`pfsgamma -g 2.2` after drago03, durand02, mantiuk06, reinhard02, reinhard05, pattanaik00).",
        "",
        f"Time: the same command on a 3840 x 2160 half EXR (MtTamWest resized) to a half EXR (no PNG encoder "
        f"timed), best of {RUNS}; processing is end to end less the tool's own pass-through of the file (an "
        f"oiiotool copy, {through['ours']:.2f} s, for us; `pfsin | pfsoutexr`, {through['pfstmo']:.2f} s, for "
        "pfstools), floored at 0.01 s in the chart; 0.00 means no more than the pass-through, within its "
        "run-to-run spread.",
        "",
    ] + lines + [
        "",
        "![TMQI against processing time at 4K](quality.png)",
        "",
        "TMQI scores fidelity to the scene's structure and the naturalness of brightness and contrast; it "
        "does not score night vision (the night model's loss of colour and acuity), nor glare. "
        "`apply --operator auto --auto-score` picks by it (engine/quality.h).",
        "",
    ]
    with open(OUT_MD, "w") as f:
        f.write("\n".join(md))
    # Step 4: the chart, where matplotlib is there
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("quality.py: no matplotlib: chart skipped")
        return 0
    fig, ax = plt.subplots(figsize=(8, 5), dpi=110)
    for k, r in rows.items():
        x = max(r["processing"], 0.01)
        ax.scatter(x, r["mean"], s=36, marker="o" if r["kind"] == "ours" else "s",
                   color="tab:blue" if r["kind"] == "ours" else "tab:gray")
        ax.annotate(k, (x, r["mean"]), fontsize=7, xytext=(4, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("processing time at 3840 x 2160, s (end to end less pass-through; log)")
    ax.set_ylabel("mean TMQI Q (" + ", ".join(os.path.basename(i)[:-4] for i in images) + ")")
    ax.set_title("Quality against speed: ours (circles) and pfstmo (squares)")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(OUT_PNG)
    return 0


if __name__ == "__main__":
    sys.exit(main())
