#!/usr/bin/env python3
"""Pareto chart of error against speed from docs/benchmarks.csv (written by bench engines).
usage: plot_bench.py CSV PNG"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
look = "Photographic key 0.18"
pts = [r for r in rows if r["look"] == look]
fig, ax = plt.subplots(figsize=(8, 5), dpi=110)
for r in pts:
    x, y = float(r["mpix_all"]), max(float(r["max10"]), 1e-5)
    ax.scatter(x, y, s=30)
    ax.annotate(r["path"], (x, y), fontsize=7, xytext=(4, 3), textcoords="offset points")
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("throughput, Mpix/s (all threads)")
ax.set_ylabel("max error, 10-bit sRGB code values")
ax.set_title("Speed against accuracy: %s (lower right is better)" % look)
ax.axhline(0.5, color="grey", lw=0.8, ls="--")
ax.text(ax.get_xlim()[0], 0.55, " half a 10-bit code", fontsize=7, color="grey")
fig.tight_layout()
fig.savefig(sys.argv[2])
print("wrote", sys.argv[2])
