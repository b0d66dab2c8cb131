#!/usr/bin/env python3
"""Where the held barge's force noise lives in frequency (issue 10).

Reads the series CSV of benchmarks/pressure_schemes' held case
(OUT/SCHEME/held/still_water_series.csv; columns time, barge_Fy) and prints,
for each file and each window:
  - the mean of Fy over the weight and its standard deviation in % of it;
  - the share of Fy's variance in frequency bands (Hann-windowed periodogram);
  - the standard deviation after a first-order low-pass of time constant tau
    (y' = (y - z) / tau, exact for piecewise-constant input), with the phase
    lag atan(2 pi tau / T) it puts on a motion of the barge's roll period
    T = 0.70 s (docs/pressure.md, fifth round).
A low-pass here is computed after the run: it changes nothing the body felt.
`body.NAME.force_filter` is the same filter inside the coupling.

Usage: held_force_spectrum.py SERIES.csv [SERIES.csv ...] [--tau 0.001,0.002,0.005]
Needs numpy (Debian's python3-numpy: run with /usr/bin/python3).
"""
import argparse
import math

import numpy as np

WEIGHT = 500.0 * 0.3 * 0.1 * 9.81  # rho_b B H g of the section-3.1 barge [N/m]
WINDOWS = [(1.0, 3.0), (3.0, 7.0)]  # the window; the settled one
BANDS = [(0, 2), (2, 10), (10, 50), (50, 200), (200, math.inf)]
ROLL_PERIOD = 0.70


def low_pass(t, y, tau):
    z = np.empty_like(y)
    z[0] = y[0]
    for i in range(1, len(y)):
        a = 1.0 - math.exp(-(t[i] - t[i - 1]) / tau)
        z[i] = z[i - 1] + a * (y[i] - z[i - 1])
    return z


def band_shares(t, y):
    y = y - y.mean()
    dt = float(np.median(np.diff(t)))
    p = np.abs(np.fft.rfft(y * np.hanning(len(y)))) ** 2
    f = np.fft.rfftfreq(len(y), dt)
    total = p[1:].sum()
    return [p[(f >= a) & (f < b) & (f > 0)].sum() / total for a, b in BANDS]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("series", nargs="+")
    ap.add_argument("--tau", default="0.001,0.002,0.005", help="low-pass time constants [s], comma-separated")
    a = ap.parse_args()
    taus = [float(x) for x in a.tau.split(",") if x]
    head = "| series | window | mean / W | std % | " + " | ".join(
        "%g-%s Hz" % (lo, "" if math.isinf(hi) else "%g" % hi) for lo, hi in BANDS) + " | " + " | ".join(
        "std %%, tau %g ms (lag %.1f deg)" % (1e3 * tau, math.degrees(math.atan(2 * math.pi * tau / ROLL_PERIOD)))
        for tau in taus) + " |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for path in a.series:
        d = np.genfromtxt(path, delimiter=",", names=True)
        t, fy = d["time"], d["barge_Fy"]
        filtered = [low_pass(t, fy, tau) for tau in taus]
        for lo, hi in WINDOWS:
            m = (t > lo) & (t <= hi)
            if m.sum() < 16:
                continue
            shares = band_shares(t[m], fy[m])
            cells = [path, "(%g, %g] s" % (lo, hi), "%.4f" % (fy[m].mean() / WEIGHT), "%.2f" % (100 * fy[m].std() / WEIGHT)]
            cells += ["%.0f %%" % (100 * s) for s in shares]
            cells += ["%.2f" % (100 * z[m].std() / WEIGHT) for z in filtered]
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
