#!/usr/bin/python3
"""Fig. 13 of the seed from the Table 1 sweep (studies/flume_sweep):

    plot_flume_sweep.py OUT        # OUT as given to flume_sweep --out / --collect

reads OUT/flume_sweep.csv (written by flume_sweep --collect) and writes
OUT/transmissivity.png: the transmissivity of eq 25 (height with the body /
incident height at 5 m without it x 100 %) against the prototype period,
at 6.0 m (behind the breakwater, the transmitted wave) and at 4.0 m (in
front of it), one line per tide and body model. Rows whose transmissivity
is not finite (no no-body case of the wave collected, or a window too short
for the heights) are left out and listed. Runs under Debian's
/usr/bin/python3 with matplotlib. Exit 2 with a message naming the file
when the table is missing or malformed.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NEEDED = ["tide", "prototype_period_s", "body", "transmissivity_4m_pct", "transmissivity_6m_pct", "l0_m",
          "duration_s"]
MODELS = {"passive_solid": ("passive solid", "o"), "equation_of_motion": ("equations of motion", "s")}
TIDES = {"low": "tab:blue", "high": "tab:red"}


def read(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"plot_flume_sweep.py: {path}: {e.strerror} (run flume_sweep --collect first)", file=sys.stderr)
        sys.exit(2)
    if not rows or any(k not in rows[0] for k in NEEDED):
        print(f"plot_flume_sweep.py: {path}: not a flume_sweep table (needs columns {', '.join(NEEDED)})",
              file=sys.stderr)
        sys.exit(2)
    return rows


def number(s):
    try:
        x = float(s)
    except ValueError:
        return math.nan
    return x


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    out = sys.argv[1]
    rows = read(os.path.join(out, "flume_sweep.csv"))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    skipped = []
    for ax, where, col in ((axes[0], "6.0 m (behind)", "transmissivity_6m_pct"),
                           (axes[1], "4.0 m (in front)", "transmissivity_4m_pct")):
        for tide, colour in TIDES.items():
            for model, (label, marker) in MODELS.items():
                pts = []
                for r in rows:
                    if r["tide"] != tide or r["body"] != model:
                        continue
                    kt = number(r[col])
                    if math.isfinite(kt):
                        pts.append((number(r["prototype_period_s"]), kt))
                    elif col == "transmissivity_6m_pct":
                        skipped.append(f"{tide} tide, Tp = {r['prototype_period_s']} s, {model}")
                pts.sort()
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=colour,
                            linestyle="-" if model == "passive_solid" else "--", label=f"{tide} tide, {label}")
        ax.set_title(f"at {where}")
        ax.set_xlabel("prototype wave period [s]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("transmissivity (eq 25) [%]")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Floating breakwater, Table 1 waves (l0 = {rows[0]['l0_m']} m, {rows[0]['duration_s']} s per case)")
    fig.tight_layout()
    png = os.path.join(out, "transmissivity.png")
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")
    for s in skipped:
        print(f"  left out (no finite transmissivity): {s}")


if __name__ == "__main__":
    main()
