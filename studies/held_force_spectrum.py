#!/usr/bin/env python3
"""Where the held barge's force noise lives in frequency.

Reads the series CSV of studies/pressure_schemes' held case
(OUT/SCHEME/held/still_water_series.csv; columns time, barge_Fy) and prints,
for each file and each window:
  - the mean of Fy over the weight and its standard deviation in % of it;
  - the share of Fy's variance in frequency bands (Hann-windowed periodogram);
  - the standard deviation after a first-order low-pass of time constant tau
    (y' = (y - z) / tau, exact for piecewise-constant input), with the phase
    lag atan(2 pi tau / T) it puts on a motion of the barge's roll period
    T = 0.70 s (docs/pressure.md).
A low-pass here is computed after the run: it changes nothing the body felt.
`body.NAME.force_filter` is the same filter inside the coupling.

Usage: held_force_spectrum.py SERIES.csv [SERIES.csv ...] [--tau 0.001,0.002,0.005]
                              [--labels a,b,...] [--png FILE]
--png also plots each series' spectrum over the settled window: the share of
Fy's variance per octave, in % of the weight squared, against frequency.
Needs numpy, and matplotlib for --png (Debian's python3-numpy and
python3-matplotlib: run with /usr/bin/python3).
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # csv_table.py, beside this script
import csv_table  # noqa: E402

WEIGHT = 500.0 * 0.3 * 0.1 * 9.81  # rho_b B H g of the section-3.1 barge [N/m]
WINDOWS = [(1.0, 3.0), (3.0, 7.0)]  # the early window; the settled one
BANDS = [(0, 2), (2, 10), (10, 50), (50, 200), (200, math.inf)]
ROLL_PERIOD = 0.70
REPORTED_TAU = 0.002  # pressure_schemes' held "lp" cells (kHeldLowPass there)


def low_pass(t, y, tau):
    z = np.empty_like(y)
    z[0] = y[0]
    for i in range(1, len(y)):
        a = 1.0 - math.exp(-(t[i] - t[i - 1]) / tau)
        z[i] = z[i - 1] + a * (y[i] - z[i - 1])
    return z


def read_series(path):
    """(time, barge_Fy) of a held run's series CSV; exit 2 naming the file if
    it cannot be read or lacks those columns."""
    try:
        rows = csv_table.read_table(path, ("time", "barge_Fy"), "held-barge series",
                                    "run pressure_schemes --case held first")
    except csv_table.TableError as e:
        print("held_force_spectrum.py: %s" % e, file=sys.stderr)
        sys.exit(2)
    return np.array([float(r["time"]) for r in rows]), np.array([float(r["barge_Fy"]) for r in rows])


def periodogram(t, y):
    """Hann-windowed periodogram of y about its mean, scaled so that its bins
    above zero frequency add up to y's variance; and the bins' frequencies."""
    y = y - y.mean()
    p = np.abs(np.fft.rfft(y * np.hanning(len(y)))) ** 2
    f = np.fft.rfftfreq(len(y), float(np.median(np.diff(t))))
    return f, p * (y.var() / p[1:].sum())


def band_shares(t, y):
    f, p = periodogram(t, y)
    total = p[1:].sum()
    return [p[(f >= a) & (f < b) & (f > 0)].sum() / total for a, b in BANDS]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("series", nargs="+")
    ap.add_argument("--tau", default="0.001,0.002,0.005", help="low-pass time constants [s], comma-separated")
    ap.add_argument("--labels", default="", help="names for the series in the table and plot, comma-separated")
    ap.add_argument("--png", default="", help="also plot the settled spectra to this file")
    a = ap.parse_args()
    labels = [x for x in a.labels.split(",") if x] or a.series
    if len(labels) != len(a.series):
        ap.error("--labels: %d names for %d series" % (len(labels), len(a.series)))
    taus = [float(x) for x in a.tau.split(",") if x]
    head = "| series | window | mean / W | std % | " + " | ".join(
        "%g-%s Hz" % (lo, "" if math.isinf(hi) else "%g" % hi) for lo, hi in BANDS) + " | " + " | ".join(
        "std %%, tau %g ms (lag %.1f deg)" % (1e3 * tau, math.degrees(math.atan(2 * math.pi * tau / ROLL_PERIOD)))
        for tau in taus) + " |"
    series = [(label, read_series(path)) for path, label in zip(a.series, labels)]  # every file before any output
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    spectra = []
    for label, (t, fy) in series:
        filtered = [low_pass(t, fy, tau) for tau in taus]
        for lo, hi in WINDOWS:
            m = (t > lo) & (t <= hi)
            if m.sum() < 16:
                continue
            shares = band_shares(t[m], fy[m])
            cells = [label, "(%g, %g] s" % (lo, hi), "%.4f" % (fy[m].mean() / WEIGHT), "%.2f" % (100 * fy[m].std() / WEIGHT)]
            cells += ["%.0f %%" % (100 * s) for s in shares]
            cells += ["%.2f" % (100 * z[m].std() / WEIGHT) for z in filtered]
            print("| " + " | ".join(cells) + " |")
            if (lo, hi) == WINDOWS[-1]:
                spectra.append((label, octave_spectrum(t[m], fy[m])))
    if a.png:
        plot(spectra, a.png)


def octave_spectrum(t, y):
    """Fy's variance per octave band, in (% of the weight)^2, at the bands' centres."""
    f, p = periodogram(t, y / WEIGHT * 100.0)
    edges = 0.25 * 2.0 ** np.arange(0, 12)
    centres, power = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (f >= lo) & (f < hi)
        if sel.any():
            centres.append(math.sqrt(lo * hi))
            power.append(p[sel].sum())
    return np.array(centres), np.array(power)


def plot(spectra, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for label, (f, p) in spectra:
        ax.loglog(f, p, marker="o", label=label)
    corner = 1.0 / (2 * math.pi * REPORTED_TAU)
    ax.axvline(corner, color="0.5", ls="--", lw=1)
    ax.text(corner * 1.1, ax.get_ylim()[0] * 3, "%g-ms low-pass corner" % (1e3 * REPORTED_TAU), color="0.4", fontsize=8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("variance of Fy per octave [(% of weight)^2]")
    ax.set_title("Held barge, settled window (3, 7] s, l0 = 0.01 m, dt = 1 ms")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print("wrote " + png)


if __name__ == "__main__":
    main()
