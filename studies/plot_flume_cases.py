#!/usr/bin/python3
"""The seed's Fig. 12 and the per-case records of a Table 1 sweep (studies/flume_sweep):

    plot_flume_cases.py OUT [--body passive_solid|equation_of_motion] [--prototype 4.5]

OUT is the folder given to flume_sweep --out (it holds case_K/ folders and,
after --collect, flume_sweep.csv). Writes into OUT:

- fig12_snapshots.png: the particles around the breakwater at low and high
  tide for the wave of --prototype (default the seed's 4.5 s), body model
  --body, at the snapshot of the window (flume_sweep.csv's window_start_s ..
  window_end_s) where the roll is largest, and half a period later;
  fluid coloured by pressure, the body black, walls grey.
- gauges.png: the free surface at 4, 5 and 6 m over time, one panel per
  Table 1 wave, with and without the body, the analysis window shaded.
- motion.png: the breakwater's roll against time and its centre's orbit
  (x - x0, y - y0) over the window, every body case of the sweep.

Cases missing from OUT are left out and listed. Runs under Debian's
/usr/bin/python3 with matplotlib, h5py and numpy (the snapshots are read
with python/mps2d). Exit 2 with a message naming the file when the table or
a case folder is missing or malformed.
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
sys.path.insert(0, HERE)  # csv_table.py, beside this script

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import csv_table  # noqa: E402
import mps2d  # noqa: E402

NEEDED = ["case", "tide", "period_s", "prototype_period_s", "body", "window_start_s", "window_end_s"]
LABEL = {"none": "no body", "passive_solid": "passive solid", "equation_of_motion": "equations of motion"}


def fail(msg):
    print(f"plot_flume_cases.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_table(out):
    try:
        return csv_table.read_table(os.path.join(out, "flume_sweep.csv"), NEEDED, "flume_sweep",
                                    f"run flume_sweep --collect {out} first")
    except csv_table.TableError as e:
        fail(str(e))


def case_dir(out, row):
    return os.path.join(out, "case_" + row["case"])


def series(out, row):
    d = case_dir(out, row)
    try:
        return mps2d.load_series(d)
    except (OSError, mps2d.io.RunNotFound) as e:
        fail(f"{d}: {e}")


def fig12(out, rows, body, prototype, missing):
    picks = [r for r in rows if r["body"] == body and abs(float(r["prototype_period_s"]) - prototype) < 1e-9]
    picks.sort(key=lambda r: r["tide"] != "low")
    if not picks:
        missing.append(f"fig12: no {body} case at Tp = {prototype} s")
        return
    fig, axes = plt.subplots(len(picks), 2, figsize=(12, 2.4 * len(picks) + 0.6), squeeze=False)
    for i, r in enumerate(picks):
        s = series(out, r)
        t, th = s["time"], s["breakwater_theta"]
        ta, tb, T = float(r["window_start_s"]), float(r["window_end_s"]), float(r["period_s"])
        win = (t >= ta) & (t <= tb - 0.5 * T)
        if not win.any():
            missing.append(f"fig12: case {r['case']} has no samples in its window")
            continue
        t_max = float(t[win][np.argmax(np.abs(th[win]))])
        for j, when in enumerate((t_max, t_max + 0.5 * T)):
            snap = mps2d.nearest_snapshot(case_dir(out, r), when)
            p, k = snap["position"], snap["kind"]
            ax = axes[i][j]
            box = (p[:, 0] > 3.0) & (p[:, 0] < 7.0)
            fl = box & (k == 0)
            sc = ax.scatter(p[fl, 0], p[fl, 1], c=snap["pressure"][fl] / 1000.0, s=1.2, cmap="viridis",
                            vmin=0.0, vmax=12.0, linewidths=0)
            wl = box & ((k == 1) | (k == 2))
            ax.scatter(p[wl, 0], p[wl, 1], c="0.6", s=1.0, linewidths=0)
            bd = box & (k == 3)
            ax.scatter(p[bd, 0], p[bd, 1], c="k", s=1.5, linewidths=0)
            ang = float(np.interp(snap["time"], t, th)) * 180.0 / math.pi
            ax.set_title(f"{r['tide']} tide, T = {r['period_s']} s (Tp {r['prototype_period_s']} s), "
                         f"t = {snap['time']:.2f} s, roll {ang:+.1f} deg", fontsize=9)
            ax.set_aspect("equal")
            ax.set_xlim(3.0, 7.0)
            ax.set_ylim(0.3, 1.3)
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
        fig.colorbar(sc, ax=axes[i].tolist(), label="pressure [kPa]", shrink=0.8)
    fig.suptitle(f"Fig. 12: the breakwater ({LABEL[body]}) at both tides, Tp = {prototype} s; "
                 "roll > 0 leans the top toward the waves (-x)", fontsize=10)
    png = os.path.join(out, "fig12_snapshots.png")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"wrote {png}")


def gauges(out, rows, missing):
    waves = sorted({(r["tide"], float(r["prototype_period_s"])) for r in rows}, key=lambda w: (w[0] != "low", w[1]))
    fig, axes = plt.subplots(len(waves), 1, figsize=(11, 2.3 * len(waves)), squeeze=False, sharex=True)
    for ax, (tide, tp) in zip(axes[:, 0], waves):
        for r in rows:
            if r["tide"] != tide or float(r["prototype_period_s"]) != tp:
                continue
            if not os.path.isdir(case_dir(out, r)):
                missing.append(f"gauges: case {r['case']}")
                continue
            s = series(out, r)
            style = {"none": "-", "passive_solid": "--", "equation_of_motion": ":"}[r["body"]]
            ax.plot(s["time"], s["gauge_g6"], style, color="tab:red", lw=0.8, label=f"6 m, {LABEL[r['body']]}")
            if r["body"] == "none":
                ax.plot(s["time"], s["gauge_g5"], "-", color="0.4", lw=0.8, label="5 m, no body (incident)")
            ax.plot(s["time"], s["gauge_g4"], style, color="tab:blue", lw=0.8, label=f"4 m, {LABEL[r['body']]}")
            ax.axvspan(float(r["window_start_s"]), float(r["window_end_s"]), color="0.9", zorder=-1)
        ax.set_ylabel("eta [m]")
        ax.set_title(f"{tide} tide, Tp = {tp} s", fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=3)
    axes[-1, 0].set_xlabel("t [s] (shaded: the analysis window)")
    fig.tight_layout()
    png = os.path.join(out, "gauges.png")
    fig.savefig(png, dpi=80)
    plt.close(fig)
    print(f"wrote {png}")


def motion(out, rows, missing):
    bodies = [r for r in rows if r["body"] != "none"]
    if not bodies:
        missing.append("motion: no body case")
        return
    fig, (a_roll, a_orbit) = plt.subplots(1, 2, figsize=(13, 4.5), gridspec_kw={"width_ratios": [2, 1]})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, r in enumerate(sorted(bodies, key=lambda r: int(r["case"]))):
        if not os.path.isdir(case_dir(out, r)):
            missing.append(f"motion: case {r['case']}")
            continue
        s = series(out, r)
        t = s["time"]
        c = colours[i % len(colours)]
        style = "-" if r["body"] == "passive_solid" else "--"
        lab = f"{r['tide']}, Tp {r['prototype_period_s']}, {LABEL[r['body']]}"
        a_roll.plot(t, s["breakwater_theta"] * 180.0 / math.pi, style, color=c, lw=0.8, label=lab)
        ta, tb = float(r["window_start_s"]), float(r["window_end_s"])
        w = (t >= ta) & (t <= tb)
        a_orbit.plot(s["breakwater_x"][w] - s["breakwater_x"][0], s["breakwater_y"][w] - s["breakwater_y"][0],
                     style, color=c, lw=0.8)
    a_roll.set_xlabel("t [s]")
    a_roll.set_ylabel("roll [deg] (> 0: top toward the waves)")
    a_roll.grid(True, alpha=0.3)
    a_roll.legend(fontsize=6, ncol=2)
    a_orbit.set_xlabel("x - x0 [m]")
    a_orbit.set_ylabel("y - y0 [m]")
    a_orbit.set_title("orbit of the centre over the window", fontsize=9)
    a_orbit.set_aspect("equal", adjustable="datalim")
    a_orbit.grid(True, alpha=0.3)
    fig.tight_layout()
    png = os.path.join(out, "motion.png")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"wrote {png}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--body", default="passive_solid", choices=["passive_solid", "equation_of_motion"])
    ap.add_argument("--prototype", type=float, default=4.5)
    a = ap.parse_args()
    rows = read_table(a.out)
    missing = []
    fig12(a.out, rows, a.body, a.prototype, missing)
    gauges(a.out, rows, missing)
    motion(a.out, rows, missing)
    for m in missing:
        print(f"  left out: {m}")


if __name__ == "__main__":
    main()
