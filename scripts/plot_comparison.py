#!/usr/bin/python3
"""Figures of the floating-body comparison (studies/compare_bodies):

    plot_comparison.py OUT          # OUT as given to compare_bodies --out

writes OUT/roll_histories.png (the seed's Fig. 10: roll of every run
overlaid), OUT/snapshots.png (Fig. 9: particles coloured by pressure at a
few times, passive solid above, equation of motion below) and, when
OUT/sweep.csv exists, OUT/error_vs_runtime.png (error on a log axis against
wall time, one line per model). Runs under Debian's /usr/bin/python3.

OUT without summary.csv or sweep.csv is not a comparison: when it is one
ordinary run, this says so and plots it with mps2d.plot_run (its series
groups, see python/mps2d/plot.py); otherwise it exits with status 2.
Exit status 1 when the comparison had no figure to draw.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import mps2d  # noqa: E402
except ImportError:  # not installed: the package next to this script
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))
    import mps2d  # noqa: E402


def roll_column(run):
    """The roll column of the comparison's body (barge; else the run's first body)."""
    bodies = mps2d.section_names(run)["body"]
    name = "barge" if "barge" in bodies or not bodies else bodies[0]
    return name + "_theta"


def runs(out):
    with open(os.path.join(out, "summary.csv")) as fh:
        return [r for r in csv.DictReader(fh) if r.get("particles") not in (None, "failed")]


def roll_histories(out, rows):
    fig, ax = plt.subplots(figsize=(10, 4))
    for r in rows:
        run = os.path.join(out, r["run"])
        s = mps2d.load_series(run)
        ax.plot(s["time"], np.degrees(s[roll_column(run)]), lw=1.0, label=r["run"])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("roll angle [deg]")
    ax.set_title("Barge in the oscillating tank (A0 = 0.01 m, T = 1 s): roll history")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    path = os.path.join(out, "roll_histories.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def snapshots(out, names, times=(2.0, 5.0, 8.0)):
    fig, axes = plt.subplots(len(names), len(times), figsize=(4 * len(times), 2.6 * len(names)), squeeze=False)
    for i, name in enumerate(names):
        for j, t in enumerate(times):
            g = mps2d.nearest_snapshot(os.path.join(out, name), t)
            x, p, kind = g["position"], g["pressure"], g["kind"]
            m = kind != 2
            ax = axes[i][j]
            sc = ax.scatter(x[m, 0], x[m, 1], c=p[m], s=1.5, cmap="jet", vmin=0, vmax=3000)
            b = kind == 3
            ax.scatter(x[b, 0], x[b, 1], s=1.5, c="k")
            ax.set_xlim(-0.05, 0.75)
            ax.set_ylim(-0.05, 0.45)
            ax.set_aspect("equal")
            ax.set_title(f"{name}, t = {g['time']:.2f} s", fontsize=9)
    fig.colorbar(sc, ax=axes, label="pressure [Pa]", shrink=0.8)
    path = os.path.join(out, "snapshots.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def error_vs_runtime(out):
    with open(os.path.join(out, "sweep.csv")) as fh:
        rows = [r for r in csv.DictReader(fh)]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    drawn = False
    for model in sorted({r["model"] for r in rows}):
        pts = [(float(r["wall_s"]), float(r["rms_error_deg"]), r["l0"], r["dt"]) for r in rows
               if r["model"] == model and r["rms_error_deg"] not in ("nan", "", "failed") and float(r["rms_error_deg"]) > 0]
        pts.sort()
        if not pts:
            continue
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=model)
        drawn = True
        for w, e, l0, dt in pts:
            ax.annotate(f"l0={float(l0)*1000:g}mm\ndt={float(dt):.0e}", (w, e), fontsize=6)
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("RMS roll error vs finest run [deg]")
    ax.set_title("Error against run time")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "error_vs_runtime.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out = sys.argv[1]
    has_summary = os.path.exists(os.path.join(out, "summary.csv"))  # absent after --sweep-only
    has_sweep = os.path.exists(os.path.join(out, "sweep.csv"))
    if not has_summary and not has_sweep:
        try:
            mps2d.find_run(out)
        except mps2d.RunNotFound as e:
            print(f"plot_comparison.py: {out}: no comparison here (no summary.csv or sweep.csv from "
                  f"studies/compare_bodies), and no run either: {e}", file=sys.stderr)
            return 2
        print(f"plot_comparison.py: {out} is one run, not a comparison (no summary.csv or sweep.csv): "
              "plotting its series with mps2d.plot_run", file=sys.stderr)
        for p in mps2d.plot_run(out):
            print("wrote", p)
        return 0
    written = []
    if has_summary:
        rows = runs(out)
        if not rows:
            print(f"plot_comparison.py: {out}/summary.csv lists no completed run: no roll or snapshot figure",
                  file=sys.stderr)
        else:
            written.append(roll_histories(out, rows))
            names = [r["run"] for r in rows if r["run"] in ("passive_solid", "eom_cvode_bdf")] or [rows[0]["run"]]
            written.append(snapshots(out, names))
    if has_sweep:
        p = error_vs_runtime(out)
        if p:
            written.append(p)
        else:
            print(f"plot_comparison.py: {out}/sweep.csv has no finite positive error: no error figure",
                  file=sys.stderr)
    if not written:
        print(f"plot_comparison.py: {out}: no figure written", file=sys.stderr)
        return 1
    print("wrote", ", ".join(os.path.basename(p) for p in written), "in", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
