#!/usr/bin/python3
"""Maps of the stability sweep (studies/stability_map):

    plot_stability_map.py OUT      # OUT as given to stability_map --out / --collect

reads OUT/stability_map.csv (written by stability_map --collect) and writes,
for each tank period T, OUT/stability_map_T<T>.png: one panel per body
model + integrator (rows) and time step (columns: Courant number or fixed
dt), density ratio (y) against the tank amplitude A0 (x), each run a square
coloured by its outcome class and labelled with the check that fired and
the time it fired (s). Runs under Debian's /usr/bin/python3 with
matplotlib. Exit 2 with a message naming the file when the table is
missing or malformed.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # csv_table.py, beside this script

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

import csv_table  # noqa: E402

NEEDED = ["model", "integrator", "density_ratio", "amplitude_m", "period_s", "step", "courant", "dt_s", "outcome",
          "check", "end_s", "l0_m", "end_time_s"]
COLOURS = {"stable": "#4caf50", "diverged": "#e53935", "capsized": "#fb8c00", "left_tank": "#8e24aa",
           "timeout": "#9e9e9e", "crash": "#212121"}
SHORT = {"body_kick": "kick", "energy_jump": "E", "courant": "C", "non_finite": "NaN", "pressure_solve": "PPE",
         "dt_min": "dtmin", "particle_escaped": "esc", "integrator": "int", "other": "?", "capsize": "cap",
         "centre_outside_tank": "out", "wall_time_limit": "T/O", "incomplete": "inc", "no_result": "nores"}


def die(msg):
    print(f"plot_stability_map.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read(path):
    try:
        rows = csv_table.read_table(path, NEEDED, "stability_map", "run stability_map --collect first")
    except csv_table.TableError as e:
        die(str(e))
    for i, r in enumerate(rows):
        if r["outcome"] not in COLOURS:
            die(f"{path}: row {i + 2}: unknown outcome '{r['outcome']}'")
        try:
            for k in ("density_ratio", "amplitude_m", "period_s"):
                float(r[k])
        except ValueError:
            die(f"{path}: row {i + 2}: a non-numeric {k} '{r[k]}'")
    return rows


def body(r):
    return r["model"] + (":" + r["integrator"] if r["integrator"] else "")


def step(r):
    return f"C = {r['courant']}" if r["step"] == "courant" else f"dt = {r['dt_s']} s"


def label(r):
    if r["outcome"] == "stable":
        return ""
    c = r["check"]
    s = SHORT.get(c, "sig" + c[len("signal_"):] if c.startswith("signal_") else c)
    return f"{s}\n{float(r['end_s']):.2g}" if r["end_s"] else s


def main():
    if len(sys.argv) != 2:
        die("usage: plot_stability_map.py OUT (the folder of stability_map.csv)")
    out = sys.argv[1]
    rows = read(os.path.join(out, "stability_map.csv"))
    bodies = list(dict.fromkeys(body(r) for r in rows))
    steps = list(dict.fromkeys(step(r) for r in rows))
    dens = sorted({float(r["density_ratio"]) for r in rows})
    amps = sorted({float(r["amplitude_m"]) for r in rows})
    periods = sorted({float(r["period_s"]) for r in rows})
    flume = any(r.get("forcing") == "wavemaker" for r in rows)  # forced by waves (stability_map --scene)
    written = []
    for T in periods:
        sub = [r for r in rows if float(r["period_s"]) == T]
        fig, axes = plt.subplots(len(bodies), len(steps), squeeze=False,
                                 figsize=(max(6.5, 1.2 + 0.8 * len(amps) * len(steps)), 1.2 + 0.42 * len(dens) * len(bodies)),
                                 sharex=True, sharey=True)
        for i, b in enumerate(bodies):
            for j, s in enumerate(steps):
                ax = axes[i][j]
                for r in sub:
                    if body(r) != b or step(r) != s:
                        continue
                    x, y = amps.index(float(r["amplitude_m"])), dens.index(float(r["density_ratio"]))
                    ax.add_patch(plt.Rectangle((x - 0.45, y - 0.45), 0.9, 0.9, color=COLOURS[r["outcome"]]))
                    ax.text(x, y, label(r), ha="center", va="center", fontsize=6,
                            color="white" if r["outcome"] != "stable" else "black")
                ax.set_xlim(-0.5, len(amps) - 0.5)
                ax.set_ylim(-0.5, len(dens) - 0.5)
                ax.set_xticks(range(len(amps)))
                ax.set_xticklabels([f"{a:g}" for a in amps], fontsize=7)
                ax.set_yticks(range(len(dens)))
                ax.set_yticklabels([f"{d:g}" for d in dens], fontsize=7)
                if i == 0:
                    ax.set_title(s, fontsize=8)
                if j == 0:
                    ax.set_ylabel(b.replace("equation_of_motion:", "EoM ") + "\nrho_b / rho", fontsize=7)
                if i == len(bodies) - 1:
                    ax.set_xlabel("wave height H [m]" if flume else "tank amplitude A0 [m]", fontsize=7)
        r0 = rows[0]
        fig.suptitle(f"{'Wave flume' if flume else 'Oscillating tank'}, T = {T:g} s: outcome by density ratio and "
                     f"{'wave height' if flume else 'amplitude'}\n"
                     f"(l0 = {r0['l0_m']} m, {r0['end_time_s']} s; label: check fired, time s)", fontsize=9)
        fig.legend(handles=[Patch(color=c, label=k) for k, c in COLOURS.items()], loc="lower center",
                   ncol=len(COLOURS), fontsize=7, frameon=False)
        fig.tight_layout(rect=(0, 0.05, 1, 0.95))
        path = os.path.join(out, f"stability_map_T{T:g}.png")
        fig.savefig(path, dpi=130)
        plt.close(fig)
        written.append(path)
    print("wrote " + ", ".join(written))
    print("labels: check that fired and its time [s]: " +
          ", ".join(f"{v} = {k}" for k, v in SHORT.items()))


if __name__ == "__main__":
    main()
