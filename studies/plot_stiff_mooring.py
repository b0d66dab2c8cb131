#!/usr/bin/python3
"""Work-precision diagram of studies/stiff_mooring: RMS error of heave and
roll against the reference run, against the wall time of the body's ODE
(replay) and against the integrator's right-hand-side evaluations.

usage: /usr/bin/python3 studies/plot_stiff_mooring.py OUTDIR
reads OUTDIR/stiff_mooring.csv, writes OUTDIR/stiff_mooring.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    with open(out + "/stiff_mooring.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["completed"] == "1"]
    groups = {}
    for r in rows:
        key = r["scheme"] + (" reuse" if r["setting"].endswith("_reuse") else "")
        groups.setdefault(key, []).append(r)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    panels = [("replay_wall_s", "rms_heave_m", "ODE wall time (replay) [s]", "RMS heave error [m]"),
              ("rhs_evals", "rms_heave_m", "right-hand-side evaluations (coupled)", "RMS heave error [m]"),
              ("replay_wall_s", "rms_roll_rad", "ODE wall time (replay) [s]", "RMS roll error [rad]")]
    for ax, (xk, yk, xl, yl) in zip(axes, panels):
        for key, rs in sorted(groups.items()):
            pts = sorted((float(r[xk]), max(float(r[yk]), 1e-18), r["setting"]) for r in rs)
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=key)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Stiff tendons (T = dt/20): error against reference (rk4, h = 1e-6 s) vs work")
    fig.tight_layout()
    fig.savefig(out + "/stiff_mooring.png", dpi=120)
    print("wrote " + out + "/stiff_mooring.png")


if __name__ == "__main__":
    main()
