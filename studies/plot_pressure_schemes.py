#!/usr/bin/env python3
"""Plots of studies/pressure_schemes runs (docs/pressure.md).

Usage: /usr/bin/python3 studies/plot_pressure_schemes.py OUT [OUT ...] [--schemes A,B,...] [--png-dir DIR]
       [--dambreak-title TEXT] [--dambreak-xlim T0,T1]

Each OUT is a pressure_schemes output folder (OUT/SCHEME/CASE/*_series.csv);
several folders are merged (schemes run in separate invocations). Writes
into --png-dir (default: the first OUT):
  pressure_dambreak.png  wall pressure at Lobovsky et al.'s sensor 1 against
                         their measured run (data/reference/lobovsky2014)
  pressure_held.png      the held barge's hull force Fy / weight against time
  pressure_slosh.png     the first sloshing mode's amplitude against time
                         (least-squares fit of cos(n pi x / L), n = 0..3, over
                         the gauges, as the benchmark does) on a log scale
Exit 2 with a message naming the file when an input is missing or malformed.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RHO_DAMBREAK, G, H = 997.0, 9.81, 0.3
WEIGHT = 500.0 * 0.3 * 0.1 * G  # the section-3.1 barge [N/m]
TANK = 0.7  # sloshing tank length [m]
HERE = os.path.dirname(os.path.abspath(__file__))
EXPERIMENT = os.path.join(HERE, "..", "data", "reference", "lobovsky2014", "sensor1_run_fig18.dat")


def die(msg):
    print(f"plot_pressure_schemes.py: {msg}", file=sys.stderr)
    sys.exit(2)


def series(path, columns):
    """The named columns of a run's series CSV as arrays."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        die(f"{path}: {e.strerror}")
    if not rows or any(c not in rows[0] for c in columns):
        die(f"{path}: not a series with columns {', '.join(columns)}")
    try:
        return {c: np.array([float(r[c]) for r in rows]) for c in columns}
    except ValueError as e:
        die(f"{path}: {e}")


def find(outs, schemes, case, stem):
    """(scheme, path) of every scheme's run of a case, in the order given."""
    found = {}
    for out in outs:
        for s in sorted(os.listdir(out)):
            p = os.path.join(out, s, case, f"{stem}_series.csv")
            if os.path.isfile(p) and (not schemes or s in schemes):
                found.setdefault(s, p)
    order = schemes if schemes else sorted(found)
    return [(s, found[s]) for s in order if s in found]


def experiment():
    t, p = [], []
    try:
        with open(EXPERIMENT) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                a, b = line.split()[:2]
                t.append(float(a))
                p.append(float(b))
    except OSError as e:
        die(f"{EXPERIMENT}: {e.strerror}")
    return np.array(t), np.array(p)


def finish(fig, ax, png, xlabel, ylabel, title):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def plot_dambreak(runs, png, title, xlim):
    te, pe = experiment()
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(te, pe, color="k", lw=0.8, label="experiment (Lobovsky et al. 2014, one run)")
    for s, path in runs:
        d = series(path, ["time", "probe_s1"])
        ax.plot(d["time"] * math.sqrt(G / H), d["probe_s1"] / (RHO_DAMBREAK * G * H), lw=0.9, label=s)
    ax.axhspan(2.56, 4.46, color="0.85", zorder=0, label="experiment's peak, 2.5-97.5 % of 100 runs")
    ax.set_xlim(*xlim)
    ax.set_ylim(-0.2, 11.5)
    finish(fig, ax, png, "t sqrt(g/H)", "P / (rho g H) at sensor 1 (3 mm)", title)


def plot_held(runs, png):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    t_end = 3.0
    lo, hi = 0.99, 1.01
    for s, path in runs:
        d = series(path, ["time", "barge_Fy"])
        ax.plot(d["time"], d["barge_Fy"] / WEIGHT, lw=0.6, label=s)
        t_end = max(t_end, d["time"][-1])
        # The y-range from t >= 1 s only: the start's transient (the water
        # leaving its lattice) would otherwise flatten the noise being shown.
        shown = d["barge_Fy"][d["time"] >= 1.0] / WEIGHT
        if shown.size:
            lo, hi = min(lo, shown.min()), max(hi, shown.max())
    ax.axhspan(0.99, 1.01, color="0.85", zorder=0, label="goal: +-1 % of the weight")
    ax.axvline(3.0, color="0.5", lw=0.8, ls="--")  # the early window (1, 3] s ends, the settled one begins
    ax.set_xlim(1.0, t_end)
    pad = 0.05 * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    finish(fig, ax, png, "t [s]", "hull force Fy / weight", "The barge held at its draft in still water (equation of motion)")


def first_mode(d, gauges):
    xs = np.array([float(g[len("gauge_g"):]) / 100.0 for g in gauges])
    A = np.stack([np.cos(n * math.pi * xs / TANK) for n in range(4)], axis=1)
    eta = np.stack([d[g] for g in gauges], axis=1)
    coef, *_ = np.linalg.lstsq(A, eta.T, rcond=None)
    return coef[1]


def plot_slosh(runs, png):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for s, path in runs:
        with open(path, newline="") as f:
            header = next(csv.reader(f))
        gauges = [c for c in header if c.startswith("gauge_g")]
        if len(gauges) < 5:
            die(f"{path}: fewer than five gauge columns")
        d = series(path, ["time"] + gauges)
        ax.plot(d["time"], np.abs(first_mode(d, gauges)), lw=0.7, label=s)
    t = np.linspace(0, 7, 50)
    w = 2 * math.pi / 1.013
    ax.plot(t, 0.0255 * np.exp(-0.005 * w * t), "k--", lw=0.8, label="damping ratio 0.005 (the goal)")
    ax.set_yscale("log")
    ax.set_ylim(1e-4, 0.05)
    finish(fig, ax, png, "t [s]", "|first-mode amplitude| [m]", "Free sloshing, 0.7 m tank, water 0.3 m, 4 cm initial step")


def main(argv):
    outs, schemes, png_dir = [], [], None
    dambreak_title = "Dam-break wall pressure, H = 0.3 m, l0 = 0.01 m"
    dambreak_xlim = (2.0, 7.2)
    it = iter(argv)
    for a in it:
        if a == "--schemes":
            schemes = next(it, "").split(",")
        elif a == "--png-dir":
            png_dir = next(it, None)
        elif a == "--dambreak-title":
            dambreak_title = next(it, None)
            if dambreak_title is None:
                die("--dambreak-title needs a text")
        elif a == "--dambreak-xlim":
            try:
                t0, t1 = (float(v) for v in next(it, "").split(","))
            except ValueError:
                die("--dambreak-xlim needs two numbers T0,T1")
            if not t0 < t1:
                die(f"--dambreak-xlim {t0},{t1}: T0 must be below T1")
            dambreak_xlim = (t0, t1)
        elif a.startswith("-"):
            die(f"unknown option {a}\n{__doc__}")
        else:
            outs.append(a)
    if not outs:
        die(f"give at least one pressure_schemes output folder\n{__doc__}")
    for out in outs:
        if not os.path.isdir(out):
            die(f"{out}: no such folder (run pressure_schemes --out {out} first)")
    png_dir = png_dir or outs[0]
    os.makedirs(png_dir, exist_ok=True)
    wrote = []
    for case, stem, fn, name in [("dambreak", "lobovsky", lambda r, p: plot_dambreak(r, p, dambreak_title, dambreak_xlim), "pressure_dambreak.png"),
                                 ("held", "still_water", plot_held, "pressure_held.png"),
                                 ("slosh", "sloshing", plot_slosh, "pressure_slosh.png")]:
        runs = find(outs, schemes, case, stem)
        if runs:
            fn(runs, os.path.join(png_dir, name))
            wrote.append(name)
    if not wrote:
        die(f"no dambreak, held or slosh runs under {', '.join(outs)}")
    print(f"wrote {', '.join(wrote)} in {png_dir}")


if __name__ == "__main__":
    main(sys.argv[1:])
