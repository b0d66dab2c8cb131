#!/usr/bin/env python3
"""Cost per step against particle count, log-log, from bench_fluid --csv.

Usage: /usr/bin/python3 benchmarks/plot_scaling.py bench.csv out.png
(Debian's python3-matplotlib.) One line per solver (and thread count), the
N^1 line through each solver's smallest case beside it, and the least-squares
exponent of each line in the legend.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    series = {}
    with open(src, newline="") as f:
        for row in csv.DictReader(f):
            key = "%s, %s thread(s)" % (row["solver"], row["threads"])
            n = float(row["particles"])
            per_step = float(row["wall_s"]) / float(row["steps"])
            series.setdefault(key, []).append((n, per_step))
    if not series:
        sys.exit("plot_scaling: %s has no rows" % src)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for key, pts in sorted(series.items()):
        pts.sort()
        xs = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        if len(pts) >= 2:
            lx = [math.log(x) for x in xs]
            ly = [math.log(y) for y in ys]
            mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
            slope = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)
            label = "%s: N^%.2f" % (key, slope)
        else:
            label = key
        line, = ax.loglog(xs, ys, "o-", label=label)
        ax.loglog(xs, [ys[0] * x / xs[0] for x in xs], "--", color=line.get_color(), alpha=0.5,
                  label="N^1 through the first point")
    ax.set_xlabel("particles N")
    ax.set_ylabel("wall time per step [s]")
    ax.set_title("Dam break, l0 = 0.02 ... 0.0025 m (bench_fluid --l0)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
